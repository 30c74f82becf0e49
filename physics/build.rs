//! The models' defaults are the start values of the FMUs' declarations
//! (`modelDescription/<Model>.toml`): one place for every documented default.

fn main() {
    fmi_export_build::generate_defaults(std::path::Path::new("../modelDescription"));
}
