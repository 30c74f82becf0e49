//! The packaging tool from outside: byte-identical archives from the same inputs, and clear
//! errors for a missing or stale binary. It packages stand-in binaries in a private target folder
//! (`--no-build`), so these tests build nothing.

use std::path::Path;
use std::process::{Command, Output};

fn package(target: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_packaging"))
        .env("CARGO_TARGET_DIR", target)
        .args(["--no-build", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("packaging runs")
}

/// A stand-in shared library that carries each model's GUID, as a real build does.
fn fake_binaries(target: &Path, with_guid: bool) {
    std::fs::create_dir_all(target.join("release")).unwrap();
    for fmu in packaging::fmus() {
        let body = if with_guid {
            format!("ELF...{}...", fmu.info.guid)
        } else {
            "ELF, another interface".into()
        };
        std::fs::write(
            target
                .join("release")
                .join(format!("lib{}.so", fmu.package)),
            body,
        )
        .unwrap();
    }
}

fn entry_names<R: std::io::Read + std::io::Seek>(zip: &zip::ZipArchive<R>) -> Vec<String> {
    zip.file_names()
        .map(|n| n.expect("UTF-8 entry name").into_owned())
        .collect()
}

#[test]
fn the_same_inputs_give_byte_identical_fmus() {
    let dir = tempfile::tempdir().unwrap();
    fake_binaries(dir.path(), true);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert!(package(dir.path(), &a, &[]).status.success());
    std::thread::sleep(std::time::Duration::from_millis(1100)); // a different wall-clock second
    assert!(package(dir.path(), &b, &[]).status.success());
    for fmu in packaging::fmus() {
        let name = fmu_path(&fmu);
        let (x, y) = (
            std::fs::read(a.join(&name)).unwrap(),
            std::fs::read(b.join(&name)).unwrap(),
        );
        assert_eq!(x, y, "{name} differs between two runs");
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(x)).unwrap();
        let names = entry_names(&zip);
        assert!(names.contains(&"modelDescription.xml".to_string()));
        assert!(names.contains(&format!("binaries/linux64/{}.so", fmu.info.name)));
        assert!(
            names.iter().all(|n| !n.contains('\\')),
            "forward slashes only: {names:?}"
        );
        let mut xml = String::new();
        std::io::Read::read_to_string(&mut zip.by_name("modelDescription.xml").unwrap(), &mut xml)
            .unwrap();
        assert_eq!(xml, fmu.info.model_description);
    }
    for (ssp, members) in SYSTEMS {
        let (x, y) = (
            std::fs::read(a.join(ssp)).unwrap(),
            std::fs::read(b.join(ssp)).unwrap(),
        );
        assert_eq!(x, y, "{ssp} differs between two runs");
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(x)).unwrap();
        let mut names = entry_names(&zip);
        names.sort();
        let mut want = vec!["SystemStructure.ssd".to_string()];
        want.extend(members.iter().map(|m| format!("resources/{m}.fmu")));
        want.sort();
        assert_eq!(names, want);
        for (m, path) in members.iter().zip(member_paths(members)) {
            let mut inner = Vec::new();
            std::io::Read::read_to_end(
                &mut zip.by_name(&format!("resources/{m}.fmu")).unwrap(),
                &mut inner,
            )
            .unwrap();
            assert_eq!(inner, std::fs::read(a.join(path)).unwrap(), "{ssp}: {m}");
        }
    }
}

/// Each system file and the FMUs it holds.
const SYSTEMS: [(&str, &[&str]); 3] = [
    (
        "FlexibleArmSystem.ssp",
        &["PneumaticActuator", "FlexibleArm"],
    ),
    (
        "PaperExperiment.ssp",
        &["ValveSchedule", "PneumaticActuator", "FlexibleArm"],
    ),
    (
        "extra/SpringDamperSystem.ssp",
        &["SpringDamperActuator", "FlexibleArm"],
    ),
];

/// Where the packaging puts an FMU: the contract's in the output folder, the others in `extra/`.
fn fmu_path(fmu: &fmus::Fmu) -> String {
    match fmu.role {
        fmus::Role::Contract => format!("{}.fmu", fmu.info.name),
        fmus::Role::Example => format!("examples/{}.fmu", fmu.info.name),
        fmus::Role::SwapIn | fmus::Role::Source => {
            format!("extra/{}.fmu", fmu.info.name)
        }
    }
}

fn member_paths(members: &[&str]) -> Vec<String> {
    let all = fmus::all();
    members
        .iter()
        .map(|m| fmu_path(all.iter().find(|f| f.info.name == *m).unwrap()))
        .collect()
}

#[test]
fn a_missing_or_stale_binary_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let missing = package(dir.path(), &out, &[]);
    assert!(!missing.status.success());
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("missing"),
        "{}",
        String::from_utf8_lossy(&missing.stderr)
    );
    fake_binaries(dir.path(), false);
    let stale = package(dir.path(), &out, &[]);
    assert!(!stale.status.success());
    assert!(String::from_utf8_lossy(&stale.stderr).contains("stale"));
}

#[test]
fn binaries_of_other_platforms_are_added_and_checked() {
    let dir = tempfile::tempdir().unwrap();
    fake_binaries(dir.path(), true);
    let fmu = &fmus::all()[0];
    let dll = dir.path().join(format!("{}.dll", fmu.info.name));
    std::fs::write(&dll, format!("MZ...{}", fmu.info.guid)).unwrap();
    let spec = format!("{}:win64={}", fmu.info.name, dll.display());
    let out = dir.path().join("out");
    assert!(package(dir.path(), &out, &["--binary", &spec])
        .status
        .success());
    let zip = zip::ZipArchive::new(
        std::fs::File::open(out.join(format!("{}.fmu", fmu.info.name))).unwrap(),
    )
    .unwrap();
    assert!(entry_names(&zip).contains(&format!("binaries/win64/{}.dll", fmu.info.name)));
    std::fs::write(&dll, "MZ, stale").unwrap();
    assert!(!package(dir.path(), &out, &["--binary", &spec])
        .status
        .success());
}
