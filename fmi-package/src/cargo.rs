//! cargo, as the packager runs it in a workspace: `cargo build` of the model packages, whose
//! messages say where each library is and where the build scripts wrote the generated files,
//! and `cargo metadata`, what each package's manifest states.

use crate::binary::Platform;
use crate::error::Error;
use crate::interface::Interface;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// What `cargo metadata` says of one package.
#[derive(Deserialize)]
pub struct Package {
    pub name: String,
    pub version: String,
    /// The id cargo's messages name it by.
    pub id: String,
    pub license: Option<String>,
    pub license_file: Option<PathBuf>,
    #[serde(default)]
    pub authors: Vec<String>,
    pub repository: Option<String>,
    /// `None` for a path dependency.
    pub source: Option<String>,
    pub manifest_path: PathBuf,
    pub targets: Vec<Target>,
}

/// A library, binary or test of a package.
#[derive(Deserialize)]
pub struct Target {
    pub name: String,
    pub kind: Vec<String>,
}

/// `cargo metadata` of a workspace: every package it builds from, and its root.
#[derive(Deserialize)]
pub struct Metadata {
    pub packages: Vec<Package>,
    pub workspace_root: PathBuf,
}

/// `cargo metadata` of the workspace that `dir` is in.
pub fn metadata(dir: &Path) -> Result<Metadata, Error> {
    let mut cmd = command(dir);
    cmd.args(["metadata", "--locked", "--format-version", "1"]);
    serde_json::from_str(&run(cmd)?).map_err(Error::Metadata)
}

/// A model package's shared library as the build made it for the host.
pub struct Library {
    pub package: String,
    /// The library's name, the modelIdentifier.
    pub model: String,
    pub path: PathBuf,
}

/// What one `cargo build` of model packages made.
pub struct Build {
    pub libraries: Vec<Library>,
    /// The `OUT_DIR` of every build script it ran (or found fresh).
    out_dirs: Vec<PathBuf>,
}

impl Build {
    /// The interface of `model`, from the build script's `OUT_DIR` that holds its generated
    /// files.
    pub fn interface(&self, model: &str) -> Result<Interface, Error> {
        let dir = self.out_dirs.iter().find(|d| Interface::is_in(d, model));
        let dir = dir.ok_or_else(|| Error::NoInterface(model.into()))?;
        Interface::read(dir, model)
    }
}

/// What of cargo's JSON messages the packager reads.
#[derive(Deserialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
enum Message {
    CompilerArtifact {
        package_id: String,
        filenames: Vec<PathBuf>,
    },
    BuildScriptExecuted {
        out_dir: PathBuf,
    },
    #[serde(other)]
    Other,
}

/// `cargo build --release` of `packages` together in the workspace of `meta` (so their crates
/// get the features one build gives them), each of which builds a cdylib for the host.
pub fn build(meta: &Metadata, packages: &[&str]) -> Result<Build, Error> {
    let mut cmd = command(&meta.workspace_root);
    cmd.args(["build", "--release", "--locked"]);
    cmd.arg("--message-format=json-render-diagnostics");
    for p in packages {
        cmd.args(["-p", p]);
    }
    let out = cmd
        .stderr(Stdio::inherit())
        .output()
        .map_err(Error::RunCargo)?;
    if !out.status.success() {
        return Err(Error::Build(out.status));
    }
    let mut made = Vec::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let message = serde_json::from_str(line);
        made.push(message.map_err(|e| Error::BuildMessage(line.into(), e))?);
    }
    let libraries = packages.iter().map(|p| library(meta, p, &made));
    Ok(Build {
        libraries: libraries.collect::<Result<_, _>>()?,
        out_dirs: made
            .into_iter()
            .filter_map(|m| match m {
                Message::BuildScriptExecuted { out_dir } => Some(out_dir),
                _ => None,
            })
            .collect(),
    })
}

/// The host library of `package` among what the build `made`.
fn library(meta: &Metadata, package: &str, made: &[Message]) -> Result<Library, Error> {
    let found = meta.packages.iter().find(|p| p.name == package);
    let found = found.ok_or_else(|| Error::NoPackage(package.into()))?;
    let no_library = || Error::NoLibrary(package.into());
    let lib = found
        .targets
        .iter()
        .find(|t| t.kind.iter().any(|k| k == "cdylib"));
    let model = lib.ok_or_else(no_library)?.name.clone();
    let file = Platform::host().map_err(Error::Platform)?.cdylib(&model);
    let path = made.iter().find_map(|m| match m {
        Message::CompilerArtifact {
            package_id,
            filenames,
        } if *package_id == found.id => filenames.iter().find(|f| f.ends_with(&file)).cloned(),
        _ => None,
    });
    Ok(Library {
        package: package.into(),
        model,
        path: path.ok_or_else(no_library)?,
    })
}

/// cargo (the one that runs the packager, where it does), in `dir`.
pub fn command(dir: &Path) -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.current_dir(dir);
    cmd
}

/// What `cmd` printed, or what it said on failing.
pub fn run(mut cmd: Command) -> Result<String, Error> {
    let out = cmd.output().map_err(Error::RunCargo)?;
    if !out.status.success() {
        return Err(Error::Cargo {
            command: format!("{cmd:?}"),
            stderr: String::from_utf8_lossy(&out.stderr).trim().into(),
        });
    }
    String::from_utf8(out.stdout).map_err(|source| Error::NotUtf8 {
        what: format!("the output of {cmd:?}"),
        source,
    })
}
