//! The packaging tool from outside: byte-identical archives from the same inputs, each file's
//! licences those of exactly the crates `cargo tree` lists for its binaries, and clear errors for
//! a missing or stale binary. It packages stand-in binaries in a private target folder
//! (`--no-build`, `--no-references`: they cannot run), beside the generated files of a debug
//! build of every FMU the root manifest lists, as a release build leaves them.

use fmi_package::binary::{Binary, Platform, HOST};
use fmi_package::cargo::{self, Build};
use fmi_package::{Interface, Version};
use packaging::{Listed, Role};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn package(target: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_packaging"))
        .env("CARGO_TARGET_DIR", target)
        .args(["--no-build", "--no-references", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("packaging runs")
}

/// The platform of the libraries the packaging builds here.
fn host() -> Platform {
    Platform::host().unwrap()
}

/// The names a library that exports both FMI versions' APIs holds.
const ENTRY_POINTS: &str = "fmi2DoStep fmi3DoStep";

/// One FMU the root manifest lists, as a debug build made it.
struct Built {
    listed: Listed,
    model: Interface,
    /// Whether its library exports FMI 3.0's API.
    fmi3: bool,
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

/// Every FMU the root manifest lists, built (debug) once: its interface is a release build's.
fn built() -> &'static [Built] {
    static BUILT: OnceLock<Vec<Built>> = OnceLock::new();
    BUILT.get_or_init(|| {
        let meta = cargo::metadata(root()).unwrap();
        let listed = packaging::listed(&meta).unwrap();
        let packages: Vec<&str> = listed.iter().map(|l| l.package.as_str()).collect();
        let mut build = cargo::command(root());
        build.args(["build", "-q", "--locked"]);
        build.args(packages.iter().flat_map(|p| ["-p", p]));
        assert!(build.status().expect("cargo runs").success());
        let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from);
        let target = target.unwrap_or_else(|| root().join("target"));
        let made = Build::earlier(&meta, &packages, &target.join("debug")).unwrap();
        let each = listed.into_iter().zip(&made.libraries);
        each.map(|(listed, lib)| Built {
            listed,
            model: made.interface(&lib.model).unwrap(),
            fmi3: Binary::host(lib.path.clone()).exports(Version::Fmi3),
        })
        .collect()
    })
}

/// The generated files of every listed model, where a release build's script writes them.
fn fake_interfaces(target: &Path) {
    let out = target.join("release/build/stand-in/out");
    std::fs::create_dir_all(&out).unwrap();
    for m in built().iter().map(|b| &b.model) {
        let (png, svg) = m.icon.clone().unwrap_or_default();
        let terminals = m.terminals_and_icons.as_deref().unwrap_or_default();
        let files: [(&str, &[u8]); 6] = [
            ("xml", m.model_description.as_bytes()),
            ("fmi3.xml", m.model_description_fmi3.as_bytes()),
            ("html", m.documentation.as_bytes()),
            ("terminals.xml", terminals.as_bytes()),
            ("icon.png", &png),
            ("icon.svg", svg.as_bytes()),
        ];
        for (ext, body) in files {
            std::fs::write(out.join(format!("{}.{ext}", m.name)), body).unwrap();
        }
    }
}

/// A stand-in shared library that carries each model's GUID and exports, as a real build does,
/// beside the generated files.
fn fake_binaries(target: &Path, with_guid: bool) {
    fake_interfaces(target);
    for fmu in built() {
        // FMI 3.0's API only where the model's library exports it.
        let exports = if fmu.fmi3 { ENTRY_POINTS } else { "fmi2DoStep" };
        let body = if with_guid {
            format!("ELF...{}...{exports}", fmu.model.guid)
        } else {
            format!("ELF, another interface {exports}")
        };
        let library = host().cdylib(&fmu.model.name);
        std::fs::write(target.join("release").join(library), body).unwrap();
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
    for fmu in built() {
        let name = fmu_path(fmu);
        let (x, y) = (
            std::fs::read(a.join(&name)).unwrap(),
            std::fs::read(b.join(&name)).unwrap(),
        );
        assert_eq!(x, y, "{name} differs between two runs");
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(x)).unwrap();
        let names = entry_names(&zip);
        assert!(names.contains(&"modelDescription.xml".to_string()));
        let binary = format!(
            "binaries/{}/{}",
            host().fmi2(),
            host().binary(&fmu.model.name)
        );
        assert!(names.contains(&binary), "{binary} in {names:?}");
        assert!(
            names.iter().all(|n| !n.contains('\\')),
            "forward slashes only: {names:?}"
        );
        let mut xml = String::new();
        std::io::Read::read_to_string(&mut zip.by_name("modelDescription.xml").unwrap(), &mut xml)
            .unwrap();
        assert_eq!(xml, fmu.model.model_description);
        says_its_version_and_source(&mut zip, &fmu.model.name, &name);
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
        names.retain(|n| !n.starts_with("documentation/"));
        want.sort();
        assert_eq!(names, want, "and documentation/ only");
        let system = ssp.trim_end_matches(".ssp").rsplit('/').next().unwrap();
        says_its_version_and_source(&mut zip, system, ssp);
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

/// `documentation/version.txt` names the file and its version and the commit of the workspace
/// (no clock), and `index.html` points to it and to the licences.
fn says_its_version_and_source<R: Read + std::io::Seek>(
    zip: &mut zip::ZipArchive<R>,
    name: &str,
    file: &str,
) {
    let text = read(zip, "documentation/version.txt");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let source = fmi_package::provenance::Source::of(root);
    let want = format!("{name} {}\nsource: {source}\n", env!("CARGO_PKG_VERSION"));
    assert!(text.starts_with(&want), "{file}: {text}");
    let page = read(zip, "documentation/index.html");
    for link in ["href=\"version.txt\"", "href=\"licenses/license.txt\""] {
        assert!(page.contains(link), "{file}: index.html links {link}");
    }
}

fn read<R: Read + std::io::Seek>(zip: &mut zip::ZipArchive<R>, name: &str) -> String {
    let mut text = String::new();
    zip.by_name(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .read_to_string(&mut text)
        .unwrap();
    text
}

/// A crate as `cargo tree` prints it (`{p}`): name and version.
fn crate_of(line: &str) -> Option<(String, String)> {
    let mut words = line.split_whitespace();
    let name = words.next()?;
    let version = words.next()?.strip_prefix('v')?;
    Some((name.to_string(), version.to_string()))
}

/// The crates `cargo tree` lists for `package`'s library on `target`: its normal dependencies,
/// for the target, itself included.
fn tree_for(package: &str, target: &str) -> BTreeSet<(String, String)> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "tree", "--locked", "-p", package, "-e", "normal", "--target", target,
        ])
        .args(["--prefix", "none", "--format", "{p}"])
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(crate_of)
        .collect()
}

/// [`tree_for`] the host, where the packaging builds.
fn tree(package: &str) -> BTreeSet<(String, String)> {
    tree_for(package, HOST)
}

/// The crates `documentation/licenses/license.txt` lists (`- name version: …`), each but the
/// workspace's with its folder of licence files in the archive, and the workspace's LICENSE.
fn listed<R: Read + std::io::Seek>(zip: &mut zip::ZipArchive<R>) -> BTreeSet<(String, String)> {
    let index = read(zip, "documentation/licenses/license.txt");
    assert!(
        index.ends_with(include_str!("../../LICENSE")),
        "ends with LICENSE"
    );
    let names = entry_names(zip);
    let mut crates = BTreeSet::new();
    for line in index.lines().filter_map(|l| l.strip_prefix("- ")) {
        let (id, texts) = line.split_once(": ").unwrap();
        let (name, version) = id.split_once(' ').unwrap();
        let (name, version) = (name.to_string(), version.to_string());
        if !texts.contains("this project's crate") {
            let folder = format!("documentation/licenses/{name}-{version}/");
            assert!(
                names.iter().any(|n| n.starts_with(&folder)),
                "{folder} holds its licence"
            );
        }
        crates.insert((name, version));
    }
    crates
}

#[test]
fn each_file_carries_the_licences_of_exactly_the_crates_in_its_binaries() {
    let dir = tempfile::tempdir().unwrap();
    fake_binaries(dir.path(), true);
    let out = dir.path().join("out");
    let run = package(dir.path(), &out, &[]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let fmus = built();
    let trees: Vec<_> = fmus.iter().map(|f| tree(&f.listed.package)).collect();
    for (fmu, crates) in fmus.iter().zip(&trees) {
        assert!(crates.iter().any(|(n, _)| n == "fmi-export"), "{crates:?}");
        let name = fmu_path(fmu);
        let fmi3 = fmu.fmi3.then(|| out.join("fmi3").join(&name));
        for file in std::iter::once(out.join(&name)).chain(fmi3) {
            let mut zip = zip::ZipArchive::new(std::fs::File::open(&file).unwrap()).unwrap();
            assert_eq!(&listed(&mut zip), crates, "{}", file.display());
        }
    }
    for (ssp, members) in SYSTEMS {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(out.join(ssp)).unwrap()).unwrap();
        let union: BTreeSet<_> = fmus
            .iter()
            .zip(&trees)
            .filter(|(f, _)| members.contains(&f.model.name.as_str()))
            .flat_map(|(_, t)| t.iter().cloned())
            .collect();
        assert_eq!(listed(&mut zip), union, "{ssp}");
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

/// Where the packaging puts an FMU: the contract's in the output folder, the others in `extra/`
/// and `examples/`.
fn fmu_path(fmu: &Built) -> String {
    let name = &fmu.model.name;
    match fmu.listed.role {
        Role::Contract => format!("{name}.fmu"),
        Role::Example => format!("examples/{name}.fmu"),
        Role::SwapIn | Role::Source => format!("extra/{name}.fmu"),
    }
}

fn member_paths(members: &[&str]) -> Vec<String> {
    let named = |m: &&str| built().iter().find(|f| f.model.name == *m).unwrap();
    members.iter().map(|m| fmu_path(named(m))).collect()
}

#[test]
fn a_missing_or_stale_binary_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    fake_interfaces(dir.path());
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
    let fmu = &built()[0];
    let dll = dir.path().join(format!("{}.dll", fmu.model.name));
    std::fs::write(&dll, format!("MZ...{}{ENTRY_POINTS}", fmu.model.guid)).unwrap();
    let spec = format!("{}:win64={}", fmu.model.name, dll.display());
    let out = dir.path().join("out");
    assert!(package(dir.path(), &out, &["--binary", &spec])
        .status
        .success());
    let mut zip = zip::ZipArchive::new(
        std::fs::File::open(out.join(format!("{}.fmu", fmu.model.name))).unwrap(),
    )
    .unwrap();
    assert!(entry_names(&zip).contains(&format!("binaries/win64/{}.dll", fmu.model.name)));
    let mut both = tree(&fmu.listed.package);
    let windows = tree_for(&fmu.listed.package, "x86_64-pc-windows-msvc");
    assert_ne!(
        windows, both,
        "the targets' crates differ, so the test tells them apart"
    );
    both.extend(windows);
    assert_eq!(
        listed(&mut zip),
        both,
        "the licences of both binaries' crates"
    );
    std::fs::write(&dll, "MZ, stale").unwrap();
    assert!(!package(dir.path(), &out, &["--binary", &spec])
        .status
        .success());
    // FMI 3.0's tuple is no platform a binary is given for: a Rust target or FMI 2.0's name is.
    let spec = format!("{}:x86_64-windows={}", fmu.model.name, dll.display());
    let unknown = package(dir.path(), &out, &["--binary", &spec]);
    assert!(!unknown.status.success());
    let stderr = String::from_utf8_lossy(&unknown.stderr);
    assert!(stderr.contains(r#"platform "x86_64-windows""#), "{stderr}");
}
