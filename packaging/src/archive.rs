//! The `.fmu` and `.ssp` zip archives, written deterministically: fixed order, fixed time stamps,
//! fixed permissions, forward slashes.

use fmi_export::ModelInfo;
use std::io::Write;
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

    /// The platform folder for an FMI 2.0 platform name (`linux64`, `win64`, …): FMI 3.0 names
    /// it by architecture and system (`x86_64-linux`, `x86_64-windows`, …).
    fn platform(self, fmi2: &str) -> Result<&str, String> {
        match self {
            Version::Fmi2 => Ok(fmi2),
            Version::Fmi3 => Ok(platform(fmi2)?.1),
        }
    }
}

/// The platforms a binary may be packaged for: the FMI 2.0 name, the FMI 3.0 one, and the Rust
/// target it is built for (whose dependencies its licences list).
const PLATFORMS: [(&str, &str, &str); 5] = [
    ("linux64", "x86_64-linux", "x86_64-unknown-linux-gnu"),
    ("linux32", "x86-linux", "i686-unknown-linux-gnu"),
    ("win64", "x86_64-windows", "x86_64-pc-windows-msvc"),
    ("win32", "x86-windows", "i686-pc-windows-msvc"),
    ("darwin64", "x86_64-darwin", "x86_64-apple-darwin"),
];

fn platform(fmi2: &str) -> Result<(&'static str, &'static str, &'static str), String> {
    PLATFORMS
        .into_iter()
        .find(|p| p.0 == fmi2)
        .ok_or_else(|| format!("platform {fmi2:?} is none of {:?}", PLATFORMS.map(|p| p.0)))
}

/// The Rust target of a binary for the FMI 2.0 platform `fmi2` (`linux64`: x86_64-unknown-linux-gnu).
pub fn rust_target(fmi2: &str) -> Result<&'static str, String> {
    Ok(platform(fmi2)?.2)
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
    pub fn entries(&self, page: &str) -> Result<Vec<Entry>, String> {
        let (head, tail) = page
            .rsplit_once("</body>")
            .ok_or("documentation/index.html has no </body>")?;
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
/// added, its terminals and icon, `binaries` (FMI 2.0 platform name, file) and the `extra` files
/// (such as [`crate::references`]).
pub fn write_fmu(
    path: &Path,
    info: &ModelInfo,
    version: Version,
    binaries: &[(String, PathBuf)],
    docs: &Documentation,
    extra: &[Entry],
) -> Result<(), String> {
    let mut entries = vec![Entry::file(
        "modelDescription.xml",
        version.model_description(info),
    )];
    entries.extend(docs.entries(info.documentation)?);
    entries.extend(graphics(info, version));
    entries.extend(extra.iter().cloned());
    for (platform, file) in binaries {
        let bytes = read_binary(file, info)?;
        let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("so");
        let platform = version.platform(platform)?;
        entries.push(Entry {
            name: format!("binaries/{platform}/{}.{ext}", info.name),
            bytes,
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
pub fn write_zip(path: &Path, mut entries: Vec<Entry>) -> Result<(), String> {
    entries.sort_by(|a, b| a.name.cmp(&b.name));
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    for entry in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(if entry.executable { 0o755 } else { 0o644 });
        zip.start_file(entry.name.as_str(), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(&entry.bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// The binary's bytes, refused when missing or when it does not carry the model's GUID.
fn read_binary(file: &Path, info: &ModelInfo) -> Result<Vec<u8>, String> {
    let bytes = std::fs::read(file).map_err(|e| {
        format!(
            "binary of {} missing: {}: {e} (build it, or drop --no-build)",
            info.name,
            file.display()
        )
    })?;
    let guid = info.guid.as_bytes();
    if !bytes.windows(guid.len()).any(|w| w == guid) {
        return Err(format!(
            "{} is stale: it does not carry {}'s GUID {} (rebuild it)",
            file.display(),
            info.name,
            info.guid
        ));
    }
    Ok(bytes)
}
