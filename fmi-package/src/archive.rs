//! The `.fmu` (and any other zip) archives, written deterministically: fixed order, fixed time
//! stamps, fixed permissions, forward slashes.

use crate::binary::{Binary, Platform};
use crate::error::Error;
use crate::interface::Interface;
use crate::version::Version;
use std::io::{Read, Seek, Write};
use std::path::Path;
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

/// What the packager adds to a model's generated documentation: a section of `index.html`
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
/// added, its terminals and icon, `binaries`, each at
/// `binaries/<platform folder>/<model>.<extension>` of its target, and the `extra` files (such
/// as reference results).
pub fn write_fmu(
    path: &Path,
    model: &Interface,
    version: Version,
    binaries: &[Binary],
    docs: &Documentation,
    extra: &[Entry],
) -> Result<(), Error> {
    let mut entries = vec![Entry::file(
        "modelDescription.xml",
        version.model_description(model),
    )];
    entries.extend(docs.entries(&model.documentation)?);
    entries.extend(graphics(model, version));
    entries.extend(extra.iter().cloned());
    for binary in binaries {
        let platform = Platform::of(&binary.target).map_err(Error::Platform)?;
        let name = format!(
            "binaries/{}/{}",
            version.folder(&platform),
            platform.binary(&model.name)
        );
        if entries.iter().any(|e| e.name == name) {
            return Err(Error::TwoBinaries {
                fmu: path.into(),
                member: name,
            });
        }
        entries.push(Entry {
            name,
            bytes: binary.read(model, version)?,
            executable: true,
        });
    }
    write_zip(path, entries)
}

/// The model's terminals and icon where it declares them: `terminalsAndIcons/` (FMI 3.0, and
/// FMI 2.0.4's back-port), and for FMI 2.0 the icon also as `model.png`, where FMI 2.0 tools
/// look for it.
fn graphics(model: &Interface, version: Version) -> Vec<Entry> {
    let dir = |name: &str| format!("terminalsAndIcons/{name}");
    let mut entries: Vec<Entry> = model
        .terminals_and_icons
        .iter()
        .map(|xml| Entry::file(dir("terminalsAndIcons.xml"), xml.as_str()))
        .collect();
    if let Some((png, svg)) = &model.icon {
        entries.push(Entry::file(dir("icon.png"), png.as_slice()));
        entries.push(Entry::file(dir("icon.svg"), svg.as_str()));
        if version == Version::Fmi2 {
            entries.push(Entry::file("model.png", png.as_slice()));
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

/// [`read_member`] as UTF-8 text.
pub fn read_text(zip: impl Read + Seek, archive: &Path, name: &str) -> Result<String, Error> {
    let bytes = read_member(zip, archive, name)?;
    String::from_utf8(bytes).map_err(|source| Error::NotUtf8 {
        what: format!("{}: {name}", archive.display()),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model of one variable-free description, its binary a file with the GUID and both APIs.
    fn model(dir: &Path) -> (Interface, std::path::PathBuf) {
        let model = Interface {
            name: "M".into(),
            guid: "{1234}".into(),
            model_description: "<fmiModelDescription/>".into(),
            model_description_fmi3: "<fmiModelDescription/>".into(),
            documentation: "<html><body></body></html>".into(),
            terminals_and_icons: None,
            icon: Some((b"PNG".to_vec(), "<svg/>".into())),
        };
        let file = dir.join("lib");
        std::fs::write(&file, "ELF {1234} fmi2DoStep fmi3DoStep").unwrap();
        (model, file)
    }

    /// The member names of the `.fmu` of `model` written with a binary for each of `targets`.
    fn names(dir: &Path, version: Version, targets: &[&str]) -> Result<Vec<String>, Error> {
        let (model, file) = model(dir);
        let path = dir.join("M.fmu");
        let binaries: Vec<Binary> = targets
            .iter()
            .map(|t| Binary {
                target: t.to_string(),
                path: file.clone(),
            })
            .collect();
        let docs = Documentation::default();
        write_fmu(&path, &model, version, &binaries, &docs, &[])?;
        let zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        Ok(zip.file_names().map(|n| n.unwrap().into_owned()).collect())
    }

    #[test]
    fn each_binary_lies_in_its_targets_folder_of_each_version() {
        let dir = tempfile::tempdir().unwrap();
        let targets = ["x86_64-unknown-linux-gnu", "aarch64-apple-darwin"];
        let binaries = |v| {
            let all = names(dir.path(), v, &targets).unwrap();
            all.into_iter()
                .filter(|n| n.starts_with("binaries/"))
                .collect::<Vec<_>>()
        };
        let fmi2 = ["binaries/darwin64/M.dylib", "binaries/linux64/M.so"];
        assert_eq!(binaries(Version::Fmi2), fmi2);
        let fmi3 = [
            "binaries/aarch64-darwin/M.dylib",
            "binaries/x86_64-linux/M.so",
        ];
        assert_eq!(binaries(Version::Fmi3), fmi3);
        let two = ["x86_64-apple-darwin", "aarch64-apple-darwin"];
        let e = names(dir.path(), Version::Fmi2, &two).unwrap_err();
        let e = e.to_string();
        assert!(
            e.ends_with("two binaries for binaries/darwin64/M.dylib"),
            "{e}"
        );
    }

    #[test]
    fn the_icon_is_fmi2s_model_png_too_and_the_documentation_its_page() {
        let dir = tempfile::tempdir().unwrap();
        let host = [fmi_platform::HOST];
        let fmi2 = names(dir.path(), Version::Fmi2, &host).unwrap();
        let fmi3 = names(dir.path(), Version::Fmi3, &host).unwrap();
        for name in ["modelDescription.xml", "documentation/index.html"] {
            assert!(
                fmi2.contains(&name.into()) && fmi3.contains(&name.into()),
                "{name}"
            );
        }
        assert!(fmi2.contains(&"model.png".into()) && !fmi3.contains(&"model.png".into()));
        assert!(fmi3.contains(&"terminalsAndIcons/icon.svg".into()));
    }

    #[test]
    fn a_binary_without_the_guid_or_the_versions_api_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let (model, file) = model(dir.path());
        let binary = Binary::host(file.clone());
        std::fs::write(&file, "ELF {1234} fmi2DoStep").unwrap();
        assert!(binary.read(&model, Version::Fmi2).is_ok());
        assert!(binary.exports(Version::Fmi2) && !binary.exports(Version::Fmi3));
        let e = binary.read(&model, Version::Fmi3).unwrap_err().to_string();
        assert!(e.ends_with("does not export fmi3DoStep"), "{e}");
        std::fs::write(&file, "ELF {9999} fmi2DoStep").unwrap();
        let e = binary.read(&model, Version::Fmi2).unwrap_err().to_string();
        assert!(
            e.contains("is stale: it does not carry M's GUID {1234}"),
            "{e}"
        );
    }
}
