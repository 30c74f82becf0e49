//! The models' types and defaults come from the FMUs' declarations
//! (`modelDescription/<Model>.toml`): one place for every variable's name, unit, default and
//! meaning.

fn main() {
    let dir = std::path::Path::new("../modelDescription");
    fmi_export_build::generate_types(dir);
    fmi_export_build::generate_defaults(dir);
}
