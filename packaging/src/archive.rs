//! The `.fmu` zip archive, written deterministically: fixed order, fixed time stamps, fixed
//! permissions, forward slashes.

use flexarm::fmi2::ModelInfo;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Writes `path` with the model's description, documentation and `binaries` (platform, file).
pub fn write_fmu(
    path: &Path,
    info: &ModelInfo,
    binaries: &[(String, PathBuf)],
) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            info.model_description.as_bytes().to_vec(),
        ),
        (
            "documentation/index.html".into(),
            info.documentation.as_bytes().to_vec(),
        ),
    ];
    for (platform, file) in binaries {
        let bytes = read_binary(file, info)?;
        let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("so");
        entries.push((format!("binaries/{platform}/{}.{ext}", info.name), bytes));
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    for (name, bytes) in entries {
        let mode = if name.starts_with("binaries/") {
            0o755
        } else {
            0o644
        };
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(&bytes).map_err(|e| e.to_string())?;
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
