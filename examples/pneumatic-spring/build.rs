//! modelDescription.xml, documentation and the Rust variable table from the declaration.

fn main() {
    fmi_export_build::generate_dir(std::path::Path::new("modelDescription"));
}
