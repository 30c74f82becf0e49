//! The FMI version of an `.fmu`: which description it holds, how its platform folders are
//! named, and which API its binaries must export.

use crate::interface::Interface;
use fmi_platform::Platform;
use std::path::{Path, PathBuf};

/// FMI 2.0 or FMI 3.0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    /// Both, in packaging order.
    pub const ALL: [Version; 2] = [Version::Fmi2, Version::Fmi3];

    /// The model's modelDescription.xml of this version.
    pub fn model_description(self, model: &Interface) -> &str {
        match self {
            Version::Fmi2 => &model.model_description,
            Version::Fmi3 => &model.model_description_fmi3,
        }
    }

    /// Where the files of this version go in the output folder `out`: `out` itself for FMI 2.0,
    /// `out/fmi3` for FMI 3.0.
    pub fn dir(self, out: &Path) -> PathBuf {
        match self {
            Version::Fmi2 => out.to_path_buf(),
            Version::Fmi3 => out.join("fmi3"),
        }
    }

    /// The folder under `binaries/` of a binary for `platform`: FMI 2.0 names it by system and
    /// word size (`linux64`), FMI 3.0 by architecture and system (`x86_64-linux`).
    pub fn folder(self, platform: &Platform) -> String {
        match self {
            Version::Fmi2 => platform.fmi2(),
            Version::Fmi3 => platform.fmi3(),
        }
    }

    /// An entry point every binary of this version exports, found by name in a library of any
    /// platform (`export_fmi2!` and `export_fmi3!` define them).
    pub fn entry_point(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2DoStep",
            Version::Fmi3 => "fmi3DoStep",
        }
    }
}
