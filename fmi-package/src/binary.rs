//! A model's binaries: each the library built for one Rust target, checked before it is zipped,
//! so that an `.fmu` cannot hold a library built from another interface or without the FMI
//! version's API.

use crate::error::Error;
use crate::interface::Interface;
use crate::version::Version;
pub use fmi_platform::{rust_target, Platform, HOST};
use std::path::PathBuf;

/// A library of a model: the Rust target it is built for (as [`rust_target`] gives it) and its
/// file.
#[derive(Clone, Debug, PartialEq)]
pub struct Binary {
    pub target: String,
    pub path: PathBuf,
}

impl Binary {
    /// The library built here, for the host.
    pub fn host(path: PathBuf) -> Self {
        Binary {
            target: HOST.into(),
            path,
        }
    }

    /// `MODEL:PLATFORM=PATH`, a binary built elsewhere: the model it is of and the binary,
    /// PLATFORM an FMI 2.0 platform name or a Rust target (`PneumaticSpring:win64=…dll`).
    pub fn given(spec: &str) -> Result<(String, Binary), Error> {
        let bad = || Error::BinaryArgument(spec.into());
        let (target, path) = spec.split_once('=').ok_or_else(bad)?;
        let (model, platform) = target.split_once(':').ok_or_else(bad)?;
        let target = rust_target(platform).map_err(|platform| Error::BinaryPlatform {
            argument: spec.into(),
            platform,
        })?;
        let path = PathBuf::from(path);
        Ok((model.to_string(), Binary { target, path }))
    }

    /// The bytes, refused when missing, when they do not carry the model's GUID (built from
    /// another interface) or do not export the API of `version`.
    pub fn read(&self, model: &Interface, version: Version) -> Result<Vec<u8>, Error> {
        let bytes = std::fs::read(&self.path).map_err(|source| Error::MissingBinary {
            model: model.name.clone(),
            path: self.path.clone(),
            source,
        })?;
        if !contains(&bytes, &model.guid) {
            return Err(Error::StaleBinary {
                path: self.path.clone(),
                model: model.name.clone(),
                guid: model.guid.clone(),
            });
        }
        if !contains(&bytes, version.entry_point()) {
            return Err(Error::NotExported {
                path: self.path.clone(),
                entry_point: version.entry_point(),
            });
        }
        Ok(bytes)
    }

    /// Whether the library exports the API of `version` (a missing one does not).
    pub fn exports(&self, version: Version) -> bool {
        let bytes = std::fs::read(&self.path).unwrap_or_default();
        contains(&bytes, version.entry_point())
    }
}

/// The binaries of `model`: its library `built` here, for the host, and those `given` for it
/// (each with the model it is of, as [`Binary::given`] reads them).
pub fn of(model: &str, built: PathBuf, given: &[(String, Binary)]) -> Vec<Binary> {
    let given = given.iter().filter(|(m, _)| m == model);
    std::iter::once(Binary::host(built))
        .chain(given.map(|(_, b)| b.clone()))
        .collect()
}

/// The FMI versions a model of `binaries` is packaged in: FMI 2.0, whose API each binary must
/// export (refused when read), and FMI 3.0 where every binary exports its API.
pub fn versions(binaries: &[Binary]) -> Vec<Version> {
    let fmi3 = binaries.iter().all(|b| b.exports(Version::Fmi3));
    std::iter::once(Version::Fmi2)
        .chain(fmi3.then_some(Version::Fmi3))
        .collect()
}

/// The Rust targets of `binaries`, each once, in their order.
pub fn targets<'a>(binaries: impl IntoIterator<Item = &'a Binary>) -> Vec<&'a str> {
    let mut targets = Vec::new();
    for binary in binaries {
        if !targets.contains(&binary.target.as_str()) {
            targets.push(binary.target.as_str());
        }
    }
    targets
}

fn contains(bytes: &[u8], text: &str) -> bool {
    bytes.windows(text.len()).any(|w| w == text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_given_binary_names_its_model_and_its_target() {
        let (model, binary) = Binary::given("M:win64=build/M.dll").unwrap();
        assert_eq!(model, "M");
        assert_eq!(binary.target, "x86_64-pc-windows-msvc");
        assert_eq!(binary.path, PathBuf::from("build/M.dll"));
        let e = Binary::given("M=x").unwrap_err().to_string();
        assert!(e.contains("expected MODEL:PLATFORM=PATH"), "{e}");
    }
}
