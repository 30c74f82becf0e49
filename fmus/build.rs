//! Each FMU's modelDescription.xml, documentation and Rust variable table, from its one
//! declaration in `modelDescription/<Model>.toml` (see the crate `fmi-export-build`).

fn main() {
    fmi_export_build::generate_dir(std::path::Path::new("../modelDescription"));
}
