//! The `.fmu` and `.ssp` zip archives, written deterministically: fixed order, fixed time stamps,
//! fixed permissions, forward slashes.

use crate::error::Error;
use fmi_export::ModelInfo;
pub use fmi_platform::{rust_target, Platform, HOST};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// One archive member: its path inside the zip, its bytes, whether it is executable.
#[derive(Clone)]
pub struct Entry {
    pub name: String,
    pub bytes: Vec<u8>,
    pub executable: bool,
}

impl Entry {
    pub fn file(name: impl Into<String>, bytes: impl Into<Vec<u8>>) -> Self {
        Entry {
            name: name.into(),
            bytes: bytes.into(),
            executable: false,
        }
    }
}

/// The FMI version of an archive: which modelDescription it holds and how its binaries' platform
/// folders are named.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    fn model_description(self, info: &ModelInfo) -> &'static str {
        match self {
            Version::Fmi2 => info.model_description,
            Version::Fmi3 => info.model_description_fmi3,
        }
    }

    /// The folder under `binaries/` of a binary for `platform`: FMI 2.0 names it by system and
    /// word size (`linux64`), FMI 3.0 by architecture and system (`x86_64-linux`).
    fn folder(self, platform: &Platform) -> String {
        match self {
            Version::Fmi2 => platform.fmi2(),
            Version::Fmi3 => platform.fmi3(),
        }
    }
}

/// What the packaging adds to a model's generated documentation: a section of `index.html`
/// (put before its `</body>`) and more files, named relative to `documentation/`.
#[derive(Default)]
pub struct Documentation {
    pub section: String,
    pub files: Vec<Entry>,
}

impl Documentation {
    /// `documentation/…`: `index.html` (`page` with the section) and the files.
    pub fn entries(&self, page: &str) -> Result<Vec<Entry>, Error> {
        let (head, tail) = page.rsplit_once("</body>").ok_or(Error::PageWithoutBody)?;
        let html = format!("{head}{}</body>{tail}", self.section);
        let files = self.files.iter().map(|f| Entry {
            name: format!("documentation/{}", f.name),
            ..f.clone()
        });
        Ok(
            std::iter::once(Entry::file("documentation/index.html", html))
                .chain(files)
                .collect(),
        )
    }
}

/// Writes `path` with the model's description (of `version`), its documentation with `docs`
/// added, its terminals and icon, `binaries` (the Rust target each is built for, as
/// [`rust_target`] gives it; the file), each at `binaries/<platform folder>/<model>.<extension>`
/// of its target, and the `extra` files (such as [`crate::references`]).
pub fn write_fmu(
    path: &Path,
    info: &ModelInfo,
    version: Version,
    binaries: &[(String, PathBuf)],
    docs: &Documentation,
    extra: &[Entry],
) -> Result<(), Error> {
    let mut entries = vec![Entry::file(
        "modelDescription.xml",
        version.model_description(info),
    )];
    entries.extend(docs.entries(info.documentation)?);
    entries.extend(graphics(info, version));
    entries.extend(extra.iter().cloned());
    for (target, file) in binaries {
        let platform = Platform::of(target).map_err(Error::Platform)?;
        let name = format!(
            "binaries/{}/{}",
            version.folder(&platform),
            platform.binary(info.name)
        );
        if entries.iter().any(|e| e.name == name) {
            return Err(Error::TwoBinaries {
                fmu: path.into(),
                member: name,
            });
        }
        entries.push(Entry {
            name,
            bytes: read_binary(file, info)?,
            executable: true,
        });
    }
    write_zip(path, entries)
}

/// The model's terminals and icon where it declares them: `terminalsAndIcons/` (FMI 3.0, and
/// FMI 2.0.4's back-port), and for FMI 2.0 the icon also as `model.png`, where FMI 2.0 tools
/// look for it.
fn graphics(info: &ModelInfo, version: Version) -> Vec<Entry> {
    let dir = |name: &str| format!("terminalsAndIcons/{name}");
    let mut entries: Vec<Entry> = info
        .terminals_and_icons
        .map(|xml| Entry::file(dir("terminalsAndIcons.xml"), xml))
        .into_iter()
        .collect();
    if let Some(icon) = &info.icon {
        entries.push(Entry::file(dir("icon.png"), icon.png));
        entries.push(Entry::file(dir("icon.svg"), icon.svg));
        if version == Version::Fmi2 {
            entries.push(Entry::file("model.png", icon.png));
        }
    }
    entries
}

/// Writes the zip `path` with `entries`, sorted by name.
pub fn write_zip(path: &Path, mut entries: Vec<Entry>) -> Result<(), Error> {
    entries.sort_by(|a, b| a.name.cmp(&b.name));
    let write = |source| Error::Write {
        path: path.into(),
        source,
    };
    let zip_error = |source| Error::Zip {
        path: path.into(),
        source,
    };
    let file = std::fs::File::create(path).map_err(write)?;
    let mut zip = ZipWriter::new(file);
    for entry in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(if entry.executable { 0o755 } else { 0o644 });
        zip.start_file(entry.name.as_str(), options)
            .map_err(zip_error)?;
        zip.write_all(&entry.bytes).map_err(write)?;
    }
    zip.finish().map_err(zip_error)?;
    Ok(())
}

/// The bytes of the member `name` of the zip archive `zip`, read from `archive` (for the
/// messages).
pub fn read_member(zip: impl Read + Seek, archive: &Path, name: &str) -> Result<Vec<u8>, Error> {
    let mut zip = zip::ZipArchive::new(zip).map_err(|source| Error::Zip {
        path: archive.into(),
        source,
    })?;
    let mut file = zip.by_name(name).map_err(|source| Error::ZipMember {
        archive: archive.into(),
        member: name.into(),
        source,
    })?;
    let mut out = Vec::new();
    file.read_to_end(&mut out)
        .map_err(|source| Error::ReadMember {
            archive: archive.into(),
            member: name.into(),
            source,
        })?;
    Ok(out)
}

/// The binary's bytes, refused when missing or when it does not carry the model's GUID.
fn read_binary(file: &Path, info: &ModelInfo) -> Result<Vec<u8>, Error> {
    let bytes = std::fs::read(file).map_err(|source| Error::MissingBinary {
        model: info.name.into(),
        path: file.into(),
        source,
    })?;
    let guid = info.guid.as_bytes();
    if !bytes.windows(guid.len()).any(|w| w == guid) {
        return Err(Error::StaleBinary {
            path: file.into(),
            model: info.name.into(),
            guid: info.guid.into(),
        });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_binary_lies_in_its_targets_folder_of_each_version() {
        let info = fmus::all()[0].info;
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("lib");
        std::fs::write(&file, info.guid).unwrap();
        let names = |version, targets: &[&str]| {
            let path = dir.path().join("M.fmu");
            let binaries: Vec<(String, PathBuf)> = targets
                .iter()
                .map(|t| (t.to_string(), file.clone()))
                .collect();
            write_fmu(
                &path,
                info,
                version,
                &binaries,
                &Documentation::default(),
                &[],
            )?;
            let zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
            let all = zip.file_names().map(|n| n.unwrap().into_owned());
            Ok::<_, Error>(
                all.filter(|n| n.starts_with("binaries/"))
                    .collect::<Vec<_>>(),
            )
        };
        let targets = ["x86_64-unknown-linux-gnu", "aarch64-apple-darwin"];
        let name = info.name;
        assert_eq!(
            names(Version::Fmi2, &targets).unwrap(),
            [
                format!("binaries/darwin64/{name}.dylib"),
                format!("binaries/linux64/{name}.so")
            ]
        );
        assert_eq!(
            names(Version::Fmi3, &targets).unwrap(),
            [
                format!("binaries/aarch64-darwin/{name}.dylib"),
                format!("binaries/x86_64-linux/{name}.so")
            ]
        );
        let e = names(
            Version::Fmi2,
            &["x86_64-apple-darwin", "aarch64-apple-darwin"],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.ends_with(&format!("two binaries for binaries/darwin64/{name}.dylib")),
            "{e}"
        );
    }
}
