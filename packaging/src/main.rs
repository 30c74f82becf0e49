//! `cargo run --release -p packaging`: builds the FMU shared libraries and writes `dist/<Model>.fmu`
//! (each contract FMU checked against `docs/contract.json` first, see [`packaging::contract`]),
//! the system files (see [`ssp`]) `dist/FlexibleArmSystem.ssp` (the valve command a system input)
//! and `dist/PaperExperiment.ssp` (closed: the ValveSchedule FMU drives the valve through the
//! paper's experiment, 10 s), and the swap-in FMUs that prove
//! the contract with their system, `dist/extra/SpringDamperActuator.fmu` and
//! `dist/extra/SpringDamperSystem.ssp`, with the signal source `dist/extra/ValveSchedule.fmu`
//! (apart, as they are not the contract's FMUs). The FMUs whose library also exports FMI 3.0
//! (all but the signal source) are written again as FMI 3.0 FMUs under `dist/fmi3/` in the same
//! layout (`binaries/x86_64-linux/` on an x86-64 Linux host), with the systems made of them
//! (`dist/fmi3/FlexibleArmSystem.ssp`, `dist/fmi3/extra/SpringDamperSystem.ssp`).
//!
//! Which FMUs there are, and where each goes, the root `Cargo.toml` lists ([`packaging::listed`]);
//! each one's interface comes from its build script's output, as `fmi-package` reads it.
//!
//! Each `.fmu` is written by the model-agnostic packager (`fmi_package::archive::write_fmu`):
//! `modelDescription.xml` and `documentation/index.html` as generated from the model's
//! declaration, and `binaries/<platform>/<Model>.<ext>`: the library built here, for the host
//! (folder and file names derived from the host's Rust target), plus any built elsewhere and
//! given with `--binary`. A binary that does not carry the model's GUID is stale (built from
//! another interface) and refused. Each `.fmu` and `.ssp` also says which commit it was built
//! from (`documentation/version.txt`, and a section of `index.html`) and carries the licences of
//! every crate in its binaries (`documentation/licenses/`, `fmi_package::licenses`). This
//! project adds the reference results of each FMU, the contract check and the system files. The
//! same sources give a byte-identical `.fmu`.

mod cases;
mod ssp;

use clap::Parser;
use fmi_export::ModelInfo;
use fmi_package::binary::{self, Binary};
use fmi_package::cargo::{self, Build, Metadata};
use fmi_package::licenses::{self, Crate, Inventory};
use fmi_package::release::Release;
use fmi_package::{archive, Interface, Version};
use packaging::references;
use packaging::{report, Error, Listed, Role};
use physics::arm::model::FlexibleArm;
use physics::arm::types::Parameters;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(about = "Builds the FMU binaries and zips them into .fmu files")]
struct Args {
    /// Output folder.
    #[arg(long, default_value = "dist")]
    out: PathBuf,
    /// Package binaries that are already built instead of running `cargo build --release`,
    /// with the files their build scripts generated (the newest where several builds left one).
    #[arg(long)]
    no_build: bool,
    /// A binary built elsewhere: `MODEL:PLATFORM=PATH`, PLATFORM an FMI 2.0 platform name or a
    /// Rust target, e.g. `PneumaticActuator:win64=build/PneumaticActuator.dll` or
    /// `PneumaticActuator:aarch64-apple-darwin=build/libPneumaticActuator.dylib`. May be repeated.
    #[arg(long = "binary", value_name = "MODEL:PLATFORM=PATH")]
    extra: Vec<String>,
    /// Leave out the reference results, which come from running the FMUs: for binaries that
    /// cannot run here.
    #[arg(long)]
    no_references: bool,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: error: {}", report(&e));
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<(), Error> {
    let meta = cargo::metadata(&workspace_root())?;
    let fmus = packaging::listed(&meta)?;
    let packages: Vec<&str> = fmus.iter().map(|f| f.package.as_str()).collect();
    let (models, binaries) = build(&args, &meta, &packages)?;
    let versions: Vec<Vec<Version>> = binaries.iter().map(|b| binary::versions(b)).collect();
    let all_targets = binary::targets(binaries.iter().flatten());
    let supplements = [Path::new(licenses::TEXTS)];
    let inventory = Inventory::new(&meta, &packages, &all_targets, &supplements)?;
    let release = Release::of(&meta.workspace_root)?;
    create_dir(&args.out)?;
    let mut shipped = Vec::new();
    let mut written = Vec::new();
    for (i, (fmu, binaries)) in fmus.iter().zip(&binaries).enumerate() {
        let crates = inventory.crates(&fmu.package, &binary::targets(binaries))?;
        let docs = release.fmu(&models[i], &crates)?;
        for &version in &versions[i] {
            let dir = folder(&args.out, fmu.role, version)?;
            let path = dir.join(format!("{}.fmu", models[i].name));
            archive::write_fmu(&path, &models[i], version, binaries, &docs, &[])?;
            written.push((i, version, path));
        }
        shipped.push((crates, docs));
    }
    let static_force = FlexibleArm::new(Parameters::default())
        .map_err(|e| Error::StaticForce(e.into()))?
        .static_force();
    let paper = (!args.no_references)
        .then(|| paper_run(&args.out))
        .transpose()?;
    // Each FMU again, with the references of a run of itself (unless left out).
    for (i, version, path) in &written {
        let model = &models[*i];
        if let Some(paper) = &paper {
            let extra = references_of(model, path, paper, static_force)?;
            let docs = &shipped[*i].1;
            archive::write_fmu(path, model, *version, &binaries[*i], docs, &extra)?;
        }
        println!("packaging: wrote {}", path.display());
        if fmus[*i].role == Role::Contract {
            check_contract(path)?;
        }
    }
    let crates: Vec<_> = shipped.into_iter().map(|(c, _)| c).collect();
    let packed = Packed {
        fmus: &fmus,
        models: &models,
        crates: &crates,
        versions: &versions,
    };
    write_systems(&args.out, &packed, &release, static_force)
}

/// The interface of each of `packages` and its binaries: the host's library, built now (or
/// earlier, `--no-build`), and those given with `--binary`.
fn build(
    args: &Args,
    meta: &Metadata,
    packages: &[&str],
) -> Result<(Vec<Interface>, Vec<Vec<Binary>>), Error> {
    let build = match args.no_build {
        true => Build::earlier(meta, packages, &target_dir(meta).join("release"))?,
        false => cargo::build(meta, packages)?,
    };
    let models = build.libraries.iter().map(|l| build.interface(&l.model));
    let models = models.collect::<Result<Vec<Interface>, _>>()?;
    let extra = args.extra.iter().map(|e| Binary::given(e));
    let extra = extra.collect::<Result<Vec<_>, _>>()?;
    let binaries = build.libraries.iter();
    let binaries = binaries.map(|l| binary::of(&l.model, l.path.clone(), &extra));
    Ok((models, binaries.collect()))
}

/// The coupled run of the paper's experiment on the contract's two FMUs just written to `out`.
fn paper_run(out: &Path) -> Result<(cosim::Scenario, cosim::Results), Error> {
    let dist = |name: &str| out.join(format!("{name}.fmu"));
    cases::paper_run(&dist("PneumaticActuator"), &dist("FlexibleArm"))
}

/// The reference files of `model`, packaged at `path`: its cases ([`cases::of`]), each with every
/// input of the model, run.
fn references_of(
    model: &Interface,
    path: &Path,
    paper: &(cosim::Scenario, cosim::Results),
    static_force: f64,
) -> Result<Vec<archive::Entry>, Error> {
    let inputs = references::declared_inputs(&model.model_description)?;
    let mut runs = Vec::new();
    for case in cases::of(&model.name, &inputs, paper, static_force)? {
        let declared = inputs.iter().map(|(n, start)| (n.as_str(), *start));
        let case = case.complete(declared)?;
        let result = references::run(path, &case)?;
        runs.push((case, result));
    }
    Ok(references::entries(&runs))
}

/// A contract FMU that breaches the contract (`docs/contract.json`) is not shipped.
fn check_contract(path: &Path) -> Result<(), Error> {
    let breaches = packaging::contract::Contract::ours()?.check_fmu(path)?;
    if breaches.is_empty() {
        return Ok(());
    }
    std::fs::remove_file(path).map_err(|source| Error::Remove {
        path: path.into(),
        source,
    })?;
    Err(Error::Breaches {
        fmu: path.into(),
        breaches,
    })
}

/// Where an FMU of `role` and its system go: FMI 3.0 ones under `fmi3/`, in the same layout.
fn folder(out: &Path, role: Role, version: Version) -> Result<PathBuf, Error> {
    let out = version.dir(out);
    let dir = match role {
        Role::Contract => out,
        // Apart, so that `dist/*.fmu` is exactly the contract's two.
        Role::SwapIn | Role::Source => out.join("extra"),
        Role::Example => out.join("examples"),
    };
    create_dir(&dir)?;
    Ok(dir)
}

/// Makes the folder `dir` and its parents, where they are not yet.
fn create_dir(dir: &Path) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|source| fmi_package::Error::CreateDir {
        path: dir.into(),
        source,
    })?;
    Ok(())
}

/// What the packaging wrote, by the list's index: each listed FMU, its interface, the crates in
/// its binaries and the FMI versions it was packaged in.
struct Packed<'a> {
    fmus: &'a [Listed],
    models: &'a [Interface],
    crates: &'a [Vec<&'a Crate>],
    versions: &'a [Vec<Version>],
}

impl Packed<'_> {
    /// The index of the model `info` describes, which a system names.
    fn find(&self, info: &ModelInfo) -> Result<usize, Error> {
        let i = self.models.iter().position(|m| m.name == info.name);
        i.ok_or_else(|| Error::NoFmu(info.name.into()))
    }

    /// The crates of every one of `members`, each once.
    fn crates_of(&self, members: &[usize]) -> Vec<&Crate> {
        let mut all: Vec<&Crate> = members
            .iter()
            .flat_map(|&i| self.crates[i].iter().copied())
            .collect();
        all.sort_by(|a, b| a.id.cmp(&b.id));
        all.dedup_by(|a, b| a.id == b.id);
        all
    }

    /// The FMI versions every one of `members` was packaged in.
    fn versions_of(&self, members: &[usize]) -> Vec<Version> {
        let all = |v: &Version| members.iter().all(|&i| self.versions[i].contains(v));
        Version::ALL.into_iter().filter(all).collect()
    }

    /// Where member `i`'s `.fmu` of `version` is.
    fn file(&self, out: &Path, i: usize, version: Version) -> Result<PathBuf, Error> {
        let dir = folder(out, self.fmus[i].role, version)?;
        Ok(dir.join(format!("{}.fmu", self.models[i].name)))
    }
}

/// The declaration of one of the project's models, as a system names it.
type Info = fn() -> &'static ModelInfo;

/// The systems: (name, valve source FMU, actuator FMU, stop time s); the arm is always the
/// FlexibleArm. FlexibleArmSystem's 6 s are the tests' scenario (valve +1, 0, −1, 0 in 1.5 s
/// phases), PaperExperiment's 10 s the paper's.
const SYSTEMS: [(&str, Option<Info>, Info, f64); 3] = [
    ("FlexibleArmSystem", None, fmus::actuator::info, 6.0),
    (
        "PaperExperiment",
        Some(fmus::valve_schedule::info),
        fmus::actuator::info,
        10.0,
    ),
    ("SpringDamperSystem", None, fmus::spring_damper::info, 6.0),
];

/// One `.ssp` per entry of [`SYSTEMS`], beside its actuator FMU, in each FMI version all its
/// FMUs are packaged in, with the licences of every crate of its FMUs. The actuator's
/// `initial.force` is the arm's `rod.staticForce` at its defaults.
fn write_systems(
    out: &Path,
    packed: &Packed,
    release: &Release,
    static_force: f64,
) -> Result<(), Error> {
    let arm = fmus::arm::info();
    for (name, source, actuator, stop_time) in SYSTEMS {
        let (source, actuator) = (source.map(|s| s()), actuator());
        let infos: Vec<_> = source.into_iter().chain([actuator, arm]).collect();
        let members = infos.iter().map(|info| packed.find(info));
        let members = members.collect::<Result<Vec<usize>, _>>()?;
        let beside = packed.fmus[packed.find(actuator)?].role;
        let crates = packed.crates_of(&members);
        let docs = packaging::system::documentation(release, name, &infos, &crates)?;
        for version in packed.versions_of(&members) {
            let parts = ssp::Parts {
                name,
                source,
                actuator,
                arm,
                stop_time,
                version,
            };
            let system = ssp::System::new(parts, static_force)?;
            let dir = folder(out, beside, version)?;
            let path = dir.join(format!("{name}.ssp"));
            let mut files = Vec::new();
            for (info, &i) in infos.iter().zip(&members) {
                files.push((info.name, packed.file(out, i, version)?));
            }
            let fmu_file = |info: &ModelInfo| {
                let file = files.iter().find(|(n, _)| *n == info.name);
                file.map(|(_, p)| p.clone()).unwrap_or_default()
            };
            system.write(&path, fmu_file, &docs)?;
            println!("packaging: wrote {}", path.display());
        }
    }
    Ok(())
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("packaging/ sits in the workspace")
        .to_path_buf()
}

fn target_dir(meta: &Metadata) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| meta.workspace_root.join("target"))
}
