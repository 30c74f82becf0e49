//! The `.fmu` and `.ssp` zip archives, written deterministically: fixed order, fixed time stamps,
//! fixed permissions, forward slashes.

use fmi_export::ModelInfo;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// One archive member: its path inside the zip, its bytes, whether it is executable.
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
        if self == Version::Fmi2 {
            return Ok(fmi2);
        }
        Ok(match fmi2 {
            "linux64" => "x86_64-linux",
            "linux32" => "x86-linux",
            "win64" => "x86_64-windows",
            "win32" => "x86-windows",
            "darwin64" => "x86_64-darwin",
            _ => return Err(format!("platform {fmi2:?} has no FMI 3.0 name here")),
        })
    }
}

/// Writes `path` with the model's description (of `version`), documentation and `binaries`
/// (FMI 2.0 platform name, file).
pub fn write_fmu(
    path: &Path,
    info: &ModelInfo,
    version: Version,
    binaries: &[(String, PathBuf)],
) -> Result<(), String> {
    let mut entries = vec![
        Entry::file("modelDescription.xml", version.model_description(info)),
        Entry::file("documentation/index.html", info.documentation),
    ];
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
