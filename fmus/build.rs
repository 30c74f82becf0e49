//! Each FMU's modelDescription.xml, documentation, Rust variable table and conversion, from its
//! one declaration in `modelDescription/<Model>.toml` (see the crate `fmi-export-build`), and
//! the types of the models that live in this crate (the swap-in and the signal source).

fn main() {
    let dir = std::path::Path::new("../modelDescription");
    fmi_export_build::generate_dir(dir);
    fmi_export_build::generate_types(dir);
}
