//! The models' types and defaults come from the FMUs' declarations
//! (`modelDescription/<Model>.toml`): one place for every variable's name, unit, default and
//! meaning.

fn main() {
    fmi_export_build::generate_types(std::path::Path::new("../modelDescription"));
}
