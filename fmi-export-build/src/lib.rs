//! The build-time half of `fmi-export`: one declaration per model, `<Model>.toml`, turned into
//! - `<Model>.xml`: the FMI 2.0 modelDescription.xml (ModelStructure derived, GUID inserted),
//! - `<Model>.fmi3.xml`: the FMI 3.0 one (arrays with `<Dimension>`, the GUID as
//!   `instantiationToken`),
//! - `<Model>.html`: documentation/index.html (every variable with unit, default and meaning, and
//!   the model's version, authors and licence),
//! - `<Model>.rs`: the Rust side (variable table, value-reference constants, GUID, both texts),
//! - `<Model>.terminals.xml`, `<Model>.icon.svg`, `<Model>.icon.png`: the terminals and the icon
//!   (`[[terminal]]`, each variable's `terminal`, `[icon]`),
//!
//! so the XML, the value references and the GUID cannot drift apart. The GUID is a hash of
//! everything a master relies on (names, value references of both versions, types, causality,
//! variability, units, start values, bounds, dependencies, capabilities) and of nothing else, so
//! it changes when the interface changes and only then (descriptions, version and authors may
//! change freely).
//!
//! The `author`, `version`, `copyright` and `license` of both descriptions come from the Cargo
//! package whose build script calls [`generate_dir`] ([`Package`]): one place for each.
//!
//! Call [`generate_dir`] from a model crate's `build.rs`. What fails is an [`Error`], its cause
//! kept as its source; [`report`] writes the whole chain.

#![warn(missing_docs)]

mod declaration;
mod error;
mod html;
mod icon;
mod package;
mod rust;
mod shared;
mod terminals;
mod types;
mod units;
mod xml2;
mod xml3;
mod xmlw;

use declaration::Var;
pub use declaration::{Experiment, Spec, TerminalSpec, VarSpec};
pub use error::{report, Error};
pub use html::escape;
pub use icon::{IconSpec, Kind, Shape};
pub use package::Package;
pub use units::{DisplayUnit, UnitSpec, BASE_UNITS};

use sha2::{Digest, Sha256};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use units::Units;

/// Everything generated for one model.
#[derive(Debug)]
pub struct Generated {
    /// The FMI 2.0 modelDescription.xml.
    pub xml: String,
    /// The FMI 3.0 modelDescription.xml.
    pub xml3: String,
    /// documentation/index.html.
    pub html: String,
    /// The Rust table (`include!`d by the model's crate).
    pub rust: String,
    /// The FMU adapter's conversions between the FMI values and the model's types.
    pub convert: String,
    /// terminalsAndIcons/terminalsAndIcons.xml, for a model with an icon or terminals.
    pub terminals: Option<String>,
    /// The icon as SVG and as PNG, for a model that declares one.
    pub icon: Option<(String, Vec<u8>)>,
}

/// The log categories of every model (name, meaning), stated here once: the modelDescription
/// lists them and the runtime's logger finds them in `ModelInfo::log_categories` by position:
/// errors, warnings, calls, the model's own messages.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    (
        "logStatusError",
        "errors: bad input, illegal call sequence, failed steps",
    ),
    ("logStatusWarning", "warnings, and steps that stopped early"),
    ("logCalls", "every FMI function call (debug logging)"),
    (
        "logModel",
        "what the model reports while it runs (debug logging)",
    ),
];

/// Generates everything for one declaration of a model that `package` builds.
pub fn generate(spec: &Spec, package: &Package) -> Result<Generated, Error> {
    let units = Units::of(&spec.units)?;
    let vars = declaration::expand(spec, &units)?;
    terminals::check(spec)?;
    let guid = guid(spec, &vars, &units)?;
    Ok(Generated {
        xml: xml2::xml(spec, package, &vars, &units, &guid)?,
        xml3: xml3::xml(spec, package, &vars, &units, &guid)?,
        html: html::html(spec, package, &vars, &guid),
        rust: rust::rust(spec, &vars, &units, &guid)?,
        convert: types::convert(spec, &vars),
        terminals: terminals::xml(spec)?,
        icon: spec.icon.as_ref().map(icon::draw).transpose()?,
    })
}

/// Reads and checks the declaration in `path`.
pub fn read(path: &Path) -> Result<Spec, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.into(),
        source,
    })?;
    toml::from_str(&text).map_err(|source| Error::Parse {
        path: path.into(),
        source,
    })
}

/// The declarations (`*.toml`) in `dir`, sorted by file name.
pub fn declarations(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Read {
        path: dir.into(),
        source,
    })?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    Ok(paths)
}

/// For `build.rs`: every declaration in `dir` to `<Model>.xml`, `<Model>.html`, `<Model>.rs`,
/// `<Model>.terminals.xml` and `<Model>.icon.{svg,png}` (empty where not declared) in cargo's
/// `OUT_DIR`, with the version, authors and licence of the build script's package;
/// tells cargo to rerun when `dir` changes. A declaration that does not check, or a package
/// without authors or licence, fails the build with its message (the [`report`] of its
/// [`Error`]).
pub fn generate_dir(dir: &Path) {
    let out = out_dir();
    println!("cargo:rerun-if-changed={}", dir.display());
    let package = Package::from_cargo_env().unwrap_or_else(|e| fail(&e));
    for path in declarations(dir).unwrap_or_else(|e| fail(&e)) {
        let spec = read(&path).unwrap_or_else(|e| fail(&e));
        let g = generate(&spec, &package).unwrap_or_else(|e| fail_in(&path, &e));
        let name = &spec.model_name;
        let files = [
            ("xml", &g.xml),
            ("fmi3.xml", &g.xml3),
            ("html", &g.html),
            ("rs", &g.rust),
            ("convert.rs", &g.convert),
        ];
        for (ext, body) in files {
            write(&out.join(format!("{name}.{ext}")), body.as_bytes());
        }
        let terminals = g.terminals.as_deref().unwrap_or_default();
        write(
            &out.join(format!("{name}.terminals.xml")),
            terminals.as_bytes(),
        );
        let (svg, png) = g.icon.unwrap_or_default();
        write(&out.join(format!("{name}.icon.svg")), svg.as_bytes());
        write(&out.join(format!("{name}.icon.png")), &png);
    }
}

/// For `build.rs` of a model crate that knows no FMI: each declaration's types,
/// `types_<Model>.rs` in `OUT_DIR`: the structs `Parameters`, `Inputs` (with `Default`, the start
/// values) and `Outputs`, a field per variable with its unit, meaning and default's source as
/// its doc, `get` and `set` by name; one enum per enumeration; each variable's name as a
/// constant (`name::FRICTION_KV`). The crate needs `serde` (FMU states serialize the model).
pub fn generate_types(dir: &Path) {
    let out = out_dir();
    println!("cargo:rerun-if-changed={}", dir.display());
    for path in declarations(dir).unwrap_or_else(|e| fail(&e)) {
        let spec = read(&path).unwrap_or_else(|e| fail(&e));
        Units::of(&spec.units)
            .and_then(|units| declaration::expand(&spec, &units))
            .unwrap_or_else(|e| fail_in(&path, &e));
        write(
            &out.join(format!("types_{}.rs", spec.model_name)),
            types::types(&spec).as_bytes(),
        );
    }
}

/// Fails the build script with `error`'s [`report`].
fn fail(error: &Error) -> ! {
    panic!("{}", report(error))
}

/// Fails the build script with `error`'s [`report`], found in the declaration `path`.
fn fail_in(path: &Path, error: &Error) -> ! {
    panic!("{}: {}", path.display(), report(error))
}

fn out_dir() -> PathBuf {
    PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR for build scripts"))
}

fn write(path: &Path, body: &[u8]) {
    std::fs::write(path, body).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn fmt_real(x: f64) -> String {
    format!("{x:?}")
}

fn guid(spec: &Spec, vars: &[Var], units: &Units) -> Result<String, Error> {
    let mut canon = format!(
        "{}|dd={}|init={:?}|od={}|ii={}|",
        spec.model_name,
        spec.provides_directional_derivative,
        spec.initial_inputs,
        spec.max_output_derivative_order,
        spec.can_interpolate_inputs
    );
    for v in vars {
        let _ = write!(
            canon,
            "{}|{}|{}|{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?};",
            v.vr,
            v.name,
            v.ty,
            v.causality,
            v.variability,
            v.unit,
            v.start,
            v.min,
            v.max,
            v.depends_on,
            v.declared_type,
            v.items.iter().map(|i| &i[0]).collect::<Vec<_>>()
        );
    }
    // The definition of each unit used that is not the built-in one of its name.
    for u in shared::used_units(vars) {
        if !units.is_built_in(u) {
            let d = units.get(u)?;
            let _ = write!(
                canon,
                "unit|{u}|{:?}|{:?}|{:?};",
                d.exponents, d.factor, d.offset
            );
        }
    }
    // The FMI 3.0 value references, its instantiationToken being this GUID too.
    for a in declaration::arrays(spec, vars) {
        let _ = write!(canon, "fmi3|{}|{};", a.name, a.vr());
    }
    let d = Sha256::digest(canon.as_bytes());
    let h: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    Ok(format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    ))
}
