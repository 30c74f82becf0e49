//! The licences of what a binary is made of, for `documentation/licenses/` of each `.fmu` and
//! `.ssp`: every crate `cargo tree` lists for the binary's package (its normal dependencies for
//! the binary's target, with the features one `cargo build` of all the packaged libraries gives
//! them), each with the licence files of its own package. So a new dependency cannot be
//! forgotten, and a crate that ships no licence file, and whose texts the project has not
//! supplied from its repository (a folder `<name>-<version>/` of the supplements' folder), fails
//! the packaging with its name.

use crate::archive::Entry;
use crate::cargo::{self, Metadata, Package};
use crate::error::Error;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The licence texts this packager supplies (`fmi-package/licenses/<name>-<version>/`): those of
/// crates under every model exported with `fmi-export` that ship none.
pub const TEXTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/licenses");

/// A crate as Cargo names it.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct CrateId {
    pub name: String,
    pub version: String,
}

impl CrateId {
    /// `name-version`: its folder under `licenses/`.
    pub fn folder(&self) -> String {
        format!("{}-{}", self.name, self.version)
    }
}

/// Where a crate's licence texts are.
#[derive(Debug, PartialEq)]
pub enum Texts {
    /// One of the workspace's own crates: under the workspace's `LICENSE`.
    Workspace,
    /// Its licence files: its package's own, or the project's copies from its repository.
    Files(Vec<PathBuf>),
}

/// A crate compiled into a binary: what its `Cargo.toml` states and its licence texts.
#[derive(Debug)]
pub struct Crate {
    pub id: CrateId,
    /// The SPDX expression of its `license` field, if it has one.
    pub license: Option<String>,
    pub authors: Vec<String>,
    pub repository: Option<String>,
    pub texts: Texts,
}

/// The crates of each packaged library, for each Rust target, with their licence texts.
pub struct Inventory {
    trees: BTreeMap<(String, String), BTreeSet<CrateId>>,
    crates: BTreeMap<CrateId, Crate>,
}

impl Inventory {
    /// The crates of every package of `packages` for every target of `targets`: one `cargo tree`
    /// per target over all the packages together (as `cargo build -p …` builds them) in the
    /// workspace of `meta`, its `cargo metadata`. A crate of another origin than the workspace
    /// needs licence files in its package or in `<name>-<version>/` of the first of
    /// `supplements` that has it (such as [`TEXTS`]).
    pub fn new(
        meta: &Metadata,
        packages: &[&str],
        targets: &[&str],
        supplements: &[&Path],
    ) -> Result<Self, Error> {
        let root = &meta.workspace_root;
        let mut trees = BTreeMap::new();
        for target in targets {
            for (package, ids) in cargo_tree(root, packages, target)? {
                trees.insert((package, target.to_string()), ids);
            }
        }
        let listed: BTreeSet<CrateId> = trees.values().flatten().cloned().collect();
        let mut crates = BTreeMap::new();
        for package in &meta.packages {
            let id = CrateId {
                name: package.name.clone(),
                version: package.version.clone(),
            };
            if !listed.contains(&id) {
                continue;
            }
            if crates.contains_key(&id) {
                return Err(Error::TwoSources {
                    name: id.name,
                    version: id.version,
                });
            }
            let texts = texts(package, root, supplements)?;
            let c = Crate {
                id: id.clone(),
                license: package.license.clone(),
                authors: package.authors.clone(),
                repository: package.repository.clone(),
                texts,
            };
            crates.insert(id, c);
        }
        match listed.iter().find(|id| !crates.contains_key(*id)) {
            Some(id) => Err(Error::NotInMetadata {
                name: id.name.clone(),
                version: id.version.clone(),
            }),
            None => Ok(Inventory { trees, crates }),
        }
    }

    /// The crates compiled into `package`'s library for any of `targets`, sorted.
    pub fn crates(&self, package: &str, targets: &[&str]) -> Result<Vec<&Crate>, Error> {
        let mut ids = BTreeSet::new();
        for target in targets {
            let key = (package.to_string(), target.to_string());
            let tree = self.trees.get(&key).ok_or_else(|| Error::NoCrateList {
                package: package.into(),
                target: target.to_string(),
            })?;
            ids.extend(tree);
        }
        Ok(ids.into_iter().map(|id| &self.crates[id]).collect())
    }
}

/// `documentation/licenses/` of a file that holds `crates`: `license.txt`, the entry point
/// FMI 3.0 names, with `title`, every crate and `own` (the workspace's `LICENSE`), and each other
/// crate's licence files in `<name>-<version>/`. Entry names are relative to `documentation/`.
pub fn entries(title: &str, crates: &[&Crate], own: &str) -> Result<Vec<Entry>, Error> {
    let mut index = format!("{title}\n\n{INTRO}\n\n");
    let mut files = Vec::new();
    for c in crates {
        let license = c
            .license
            .as_deref()
            .unwrap_or("not stated in its Cargo.toml");
        let CrateId { name, version } = &c.id;
        let where_ = match &c.texts {
            Texts::Workspace => "this project's crate, under LICENSE (at the end)".to_string(),
            Texts::Files(paths) => {
                let mut names = Vec::new();
                for path in paths {
                    let file = path
                        .file_name()
                        .and_then(|f| f.to_str())
                        .unwrap_or_default();
                    let name = format!("{}/{file}", c.id.folder());
                    let bytes = std::fs::read(path).map_err(|source| Error::Read {
                        path: path.clone(),
                        source,
                    })?;
                    files.push(Entry::file(format!("licenses/{name}"), bytes));
                    names.push(name);
                }
                names.join(", ")
            }
        };
        let _ = writeln!(index, "- {name} {version}: {license}; {where_}");
        if !c.authors.is_empty() {
            let _ = writeln!(index, "    by {}", c.authors.join(", "));
        }
        if let Some(r) = &c.repository {
            let _ = writeln!(index, "    from {r}");
        }
    }
    let _ = write!(index, "\n{RULE}\nLICENSE (this project's)\n{RULE}\n\n{own}");
    files.push(Entry::file("licenses/license.txt", index));
    Ok(files)
}

const INTRO: &str =
    "Every crate compiled into its binaries, as `cargo tree -e normal` lists them for each\n\
binary's target: name, version, the licence its Cargo.toml states, where its licence files are\n\
(the folders here; a crate under two licences at the user's option, `A OR B`, ships both), its\n\
authors and repository as its Cargo.toml names them. The crates are from the Rust package\n\
registry, except this project's own, which are under the licence at the end, as are this\n\
file's modelDescription and documentation.";

const RULE: &str = "------------------------------------------------------------------------";

/// `cargo tree` of every package in `packages` for `target`: each package's crates, itself
/// included. `--no-dedupe`, so that each package's tree is whole.
fn cargo_tree(
    root: &Path,
    packages: &[&str],
    target: &str,
) -> Result<BTreeMap<String, BTreeSet<CrateId>>, Error> {
    let mut cmd = cargo::command(root);
    cmd.args(["tree", "--locked", "--edges", "normal", "--target", target]);
    cmd.args(["--prefix", "depth", "--no-dedupe", "--format", "{p}"]);
    for p in packages {
        cmd.args(["--package", p]);
    }
    let out = cargo::run(cmd)?;
    let mut trees: BTreeMap<String, BTreeSet<CrateId>> = BTreeMap::new();
    let mut current = None;
    for line in out.lines() {
        let depth_end = line.find(|c: char| !c.is_ascii_digit()).unwrap_or(0);
        let mut words = line[depth_end..].split_whitespace();
        let (Some(name), Some(version)) = (words.next(), words.next()) else {
            continue;
        };
        let Some(version) = version.strip_prefix('v').filter(|_| depth_end > 0) else {
            continue;
        };
        if &line[..depth_end] == "0" {
            current = Some(name.to_string());
        }
        let root = current.clone().ok_or(Error::TreeWithoutRoot)?;
        trees.entry(root).or_default().insert(CrateId {
            name: name.to_string(),
            version: version.to_string(),
        });
    }
    match packages.iter().find(|p| !trees.contains_key(**p)) {
        Some(p) => Err(Error::NoTree {
            package: p.to_string(),
        }),
        None => Ok(trees),
    }
}

/// The licence texts of a package: the workspace's for its own crates, else the licence files
/// in the package's folder (and its `license-file`), else the first supplied copies.
fn texts(meta: &Package, root: &Path, supplements: &[&Path]) -> Result<Texts, Error> {
    let dir = meta.manifest_path.parent().unwrap_or(root);
    if meta.source.is_none() && dir.starts_with(root) {
        return Ok(Texts::Workspace);
    }
    let mut files = licence_files(dir)?;
    if let Some(f) = &meta.license_file {
        let f = dir.join(f);
        if !files.contains(&f) {
            files.push(f);
        }
    }
    let id = format!("{}-{}", meta.name, meta.version);
    if files.is_empty() {
        let supplied = supplements.iter().map(|s| regular_files(&s.join(&id)));
        files = supplied
            .flatten()
            .find(|f| !f.is_empty())
            .unwrap_or_default();
    }
    if files.is_empty() {
        let supplement = supplements.first().map_or(root, |s| s).join(&id);
        return Err(Error::NoLicence {
            name: meta.name.clone(),
            version: meta.version.clone(),
            dir: dir.into(),
            repository: meta.repository.clone(),
            supplement: supplement.into(),
        });
    }
    Ok(Texts::Files(files))
}

/// The files of `dir` whose names say they hold a licence or a notice, sorted.
pub fn licence_files(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    const PREFIXES: [&str; 6] = [
        "license",
        "licence",
        "copying",
        "notice",
        "copyright",
        "unlicense",
    ];
    let files = regular_files(dir).map_err(|source| Error::Read {
        path: dir.into(),
        source,
    })?;
    Ok(files
        .into_iter()
        .filter(|f| {
            let name = f.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            let name = name.to_ascii_lowercase();
            PREFIXES.iter().any(|p| name.starts_with(p))
        })
        .collect())
}

fn regular_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    Ok(files)
}

#[cfg(test)]
mod tests;
