//! Packages this workspace's FMUs (debug builds, as tests run) into a temporary folder, and
//! edits copies of them, so that the master is tested through real `.fmu` files.
#![allow(dead_code)]

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Folder holding `PneumaticActuator.fmu` and `FlexibleArm.fmu`, built once per test process.
/// The binaries are release builds, as packaged: a debug FlexibleArm takes some 30 ms per step,
/// too slow for runs of several simulated seconds (the master itself is tested in debug).
pub fn dist() -> &'static Path {
    static DIST: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIST.get_or_init(|| {
        let profile = "release";
        let fmus = fmus::all();
        let mut cargo = std::process::Command::new(env!("CARGO"));
        cargo.args(["build", "-q"]);
        for f in &fmus {
            cargo.args(["-p", f.package]);
        }
        cargo.arg("--release");
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .unwrap()
            .to_path_buf();
        assert!(
            cargo.current_dir(&root).status().unwrap().success(),
            "FMU build failed"
        );
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join("target"));
        let dir = tempfile::tempdir().unwrap();
        let host = fmi_platform::Platform::host().unwrap();
        for f in &fmus {
            let so = target.join(profile).join(host.cdylib(f.package));
            let entries = vec![
                (
                    "modelDescription.xml".to_string(),
                    f.info.model_description.as_bytes().to_vec(),
                ),
                (
                    format!("binaries/{}/{}", host.fmi2(), host.binary(f.info.name)),
                    std::fs::read(&so).unwrap(),
                ),
            ];
            write_zip(&dir.path().join(format!("{}.fmu", f.info.name)), &entries);
        }
        dir
    })
    .path()
}

pub fn actuator() -> PathBuf {
    dist().join("PneumaticActuator.fmu")
}

pub fn arm() -> PathBuf {
    dist().join("FlexibleArm.fmu")
}

fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// A copy of `fmu` in `dir` whose modelDescription.xml went through `edit`.
pub fn edited(fmu: &Path, dir: &Path, edit: impl Fn(&str) -> String) -> PathBuf {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut entries = Vec::new();
    for i in 0..archive.len() {
        let mut file = archive.by_index(i).unwrap();
        let mut bytes = Vec::new();
        file.read_to_end(&mut bytes).unwrap();
        let name = file.name().unwrap().to_string();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let changed = edit(&xml);
            assert_ne!(changed, xml, "the edit changed nothing");
            bytes = changed.into_bytes();
        }
        entries.push((name, bytes));
    }
    let out = dir.join(fmu.file_name().unwrap());
    write_zip(&out, &entries);
    out
}

/// A scenario from TOML text.
pub fn scenario(text: &str) -> cosim::Scenario {
    cosim::Scenario::parse(text, "test").unwrap()
}
