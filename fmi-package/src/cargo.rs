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
    /// The root manifest's `[workspace.metadata]` table, as the project wrote it (null where it
    /// has none): where a project may list its models.
    #[serde(default)]
    pub metadata: serde_json::Value,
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
    /// What an earlier `cargo build` of `packages` left in `profile`, a profile's folder of the
    /// target folder (`target/release`): each package's host library there, and the generated
    /// files in its build scripts' `build/*/out/`, the newest first where several hold a model's.
    pub fn earlier(meta: &Metadata, packages: &[&str], profile: &Path) -> Result<Build, Error> {
        let host = Platform::host().map_err(Error::Platform)?;
        let libraries = packages.iter().map(|&package| {
            let model = cdylib(self::package(meta, package)?)?;
            let path = profile.join(host.cdylib(&model));
            let package = package.into();
            Ok(Library {
                package,
                model,
                path,
            })
        });
        Ok(Build {
            libraries: libraries.collect::<Result<_, Error>>()?,
            out_dirs: newest_first(&profile.join("build")),
        })
    }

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

/// The `out/` folders of the build scripts under `dir`, the most recently written first.
fn newest_first(dir: &Path) -> Vec<PathBuf> {
    let entries = std::fs::read_dir(dir).into_iter().flatten().flatten();
    let out = entries.map(|e| e.path().join("out")).filter(|o| o.is_dir());
    let mut dated: Vec<_> = out
        .map(|o| (o.metadata().and_then(|m| m.modified()).ok(), o))
        .collect();
    dated.sort_by(|a, b| b.cmp(a));
    dated.into_iter().map(|(_, o)| o).collect()
}

/// The package called `package` in `meta`.
fn package<'a>(meta: &'a Metadata, package: &str) -> Result<&'a Package, Error> {
    let found = meta.packages.iter().find(|p| p.name == package);
    found.ok_or_else(|| Error::NoPackage(package.into()))
}

/// The name of `package`'s cdylib, the model's.
fn cdylib(package: &Package) -> Result<String, Error> {
    let lib = package
        .targets
        .iter()
        .find(|t| t.kind.iter().any(|k| k == "cdylib"));
    let lib = lib.ok_or_else(|| Error::NoLibrary(package.name.clone()))?;
    Ok(lib.name.clone())
}

/// The host library of `package` among what the build `made`.
fn library(meta: &Metadata, package: &str, made: &[Message]) -> Result<Library, Error> {
    let found = self::package(meta, package)?;
    let no_library = || Error::NoLibrary(package.into());
    let model = cdylib(found)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A workspace of one model package, `p`, whose cdylib is `M`.
    fn metadata() -> Metadata {
        let meta = serde_json::json!({
            "packages": [{"name": "p", "version": "1.0.0", "id": "p 1.0.0", "license": null,
                "license_file": null, "repository": null, "source": null,
                "manifest_path": "/w/p/Cargo.toml",
                "targets": [{"name": "M", "kind": ["cdylib"]}]}],
            "workspace_root": "/w",
            "metadata": {"models": ["p"]}});
        serde_json::from_value(meta).unwrap()
    }

    #[test]
    fn an_earlier_build_gives_the_library_and_the_newest_generated_files() {
        let dir = tempfile::tempdir().unwrap();
        let write = |script: &str, guid: &str| {
            let out = dir.path().join("build").join(script).join("out");
            std::fs::create_dir_all(&out).unwrap();
            let xml = format!(r#"<fmiModelDescription fmiVersion="2.0" guid="{guid}"/>"#);
            let files = [("xml", xml.as_str()), ("fmi3.xml", ""), ("html", "")];
            let empty = [("terminals.xml", ""), ("icon.png", ""), ("icon.svg", "")];
            for (ext, body) in files.into_iter().chain(empty) {
                std::fs::write(out.join(format!("M.{ext}")), body).unwrap();
            }
        };
        write("p-old", "{old}");
        std::thread::sleep(std::time::Duration::from_millis(20));
        write("p-new", "{new}");
        let meta = metadata();
        assert_eq!(meta.metadata["models"][0], "p", "the workspace's own table");
        let build = Build::earlier(&meta, &["p"], dir.path()).unwrap();
        let host = Platform::host().unwrap();
        assert_eq!(build.libraries[0].model, "M");
        assert_eq!(build.libraries[0].path, dir.path().join(host.cdylib("M")));
        assert_eq!(build.interface("M").unwrap().guid, "{new}");
        let none = build.interface("N").unwrap_err().to_string();
        assert!(none.contains("N.xml"), "{none}");
        let unknown = Build::earlier(&meta, &["q"], dir.path()).err().unwrap();
        assert!(matches!(unknown, Error::NoPackage(p) if p == "q"));
    }
}
