//! Generates each FMU's modelDescription.xml, documentation and Rust variable table from its one
//! declaration in `modelDescription/<Model>.toml` (see `modelDescription/generator.rs`).

#[path = "modelDescription/generator.rs"]
mod generator;

use std::path::{Path, PathBuf};

fn main() {
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-changed=modelDescription");
    let mut specs: Vec<PathBuf> = std::fs::read_dir("modelDescription")
        .expect("modelDescription/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    specs.sort();
    for path in specs {
        if let Err(e) = generate(&path, &out) {
            panic!("{}: {e}", path.display());
        }
    }
}

fn generate(path: &Path, out: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let spec: generator::Spec = toml::from_str(&text).map_err(|e| e.to_string())?;
    let g = generator::generate(&spec)?;
    let name = &spec.model_name;
    let write = |ext: &str, body: &str| {
        std::fs::write(out.join(format!("{name}.{ext}")), body).map_err(|e| e.to_string())
    };
    write("xml", &g.xml)?;
    write("html", &g.html)?;
    write("rs", &g.rust)
}
