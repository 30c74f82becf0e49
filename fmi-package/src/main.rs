//! `fmi-package [--manifest-path Cargo.toml] [--out dist] [--binary MODEL:PLATFORM=PATH]…
//! PACKAGE…`: builds each model package (`cargo build --release`; its cdylib is the model's
//! binary, its build script generates the model's files with `fmi_export_build::generate_dir`)
//! and writes `<out>/<Model>.fmu` (FMI 2.0) and `<out>/fmi3/<Model>.fmu` (FMI 3.0), the latter
//! where every binary of the model exports FMI 3.0's API. Each holds the generated description,
//! documentation, terminals and icon, the binaries in the platform folders of their Rust
//! targets, the commit it was built from and the licences of every crate in its binaries. The
//! same sources give the same bytes.

use clap::Parser;
use fmi_package::binary::{self, Binary};
use fmi_package::cargo;
use fmi_package::licenses::{self, Inventory};
use fmi_package::release::Release;
use fmi_package::{archive, report, Error, Version};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(about = "Builds models exported with fmi-export and zips each into .fmu files")]
struct Args {
    /// The packages of the models, each with a cdylib named as the model.
    #[arg(required = true)]
    packages: Vec<String>,
    /// The Cargo.toml of their workspace, or of any package in it.
    #[arg(long, default_value = "Cargo.toml")]
    manifest_path: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "dist")]
    out: PathBuf,
    /// A binary built elsewhere: `MODEL:PLATFORM=PATH`, PLATFORM an FMI 2.0 platform name or a
    /// Rust target, e.g. `PneumaticSpring:win64=build/PneumaticSpring.dll`. May be repeated.
    #[arg(long = "binary", value_name = "MODEL:PLATFORM=PATH")]
    binaries: Vec<String>,
    /// The licence texts of crates that ship none, in `<name>-<version>/` each, besides those
    /// the packager supplies; by default `licenses/` of the workspace.
    #[arg(long)]
    licence_texts: Option<PathBuf>,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmi-package: error: {}", report(&e));
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<(), Error> {
    let dir = args.manifest_path.parent().filter(|d| d.is_dir());
    let meta = cargo::metadata(dir.unwrap_or(Path::new(".")))?;
    let root = &meta.workspace_root;
    let packages: Vec<&str> = args.packages.iter().map(String::as_str).collect();
    let build = cargo::build(&meta, &packages)?;
    let given = args.binaries.iter().map(|b| Binary::given(b));
    let given = given.collect::<Result<Vec<_>, _>>()?;
    let binaries: Vec<Vec<Binary>> = build
        .libraries
        .iter()
        .map(|lib| binary::of(&lib.model, lib.path.clone(), &given))
        .collect();
    let theirs = args.licence_texts.unwrap_or_else(|| root.join("licenses"));
    let supplements = [theirs.as_path(), Path::new(licenses::TEXTS)];
    let all_targets = binary::targets(binaries.iter().flatten());
    let inventory = Inventory::new(&meta, &packages, &all_targets, &supplements)?;
    let release = Release::of(root)?;
    for (lib, binaries) in build.libraries.iter().zip(&binaries) {
        let model = build.interface(&lib.model)?;
        let crates = inventory.crates(&lib.package, &binary::targets(binaries))?;
        let docs = release.fmu(&model, &crates)?;
        for version in binary::versions(binaries) {
            let dir = folder(&args.out, version)?;
            let path = dir.join(format!("{}.fmu", model.name));
            archive::write_fmu(&path, &model, version, binaries, &docs, &[])?;
            println!("fmi-package: wrote {}", path.display());
        }
    }
    Ok(())
}

/// [`Version::dir`] of `out`, made where it is not yet.
fn folder(out: &Path, version: Version) -> Result<PathBuf, Error> {
    let dir = version.dir(out);
    std::fs::create_dir_all(&dir).map_err(|source| Error::CreateDir {
        path: dir.clone(),
        source,
    })?;
    Ok(dir)
}
