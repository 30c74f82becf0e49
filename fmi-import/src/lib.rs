//! An importer of FMI 2.0 and 3.0 co-simulation FMUs, for any model: it unzips a `.fmu` into a
//! temporary folder, reads its modelDescription.xml ([`ModelDescription`]), opens its shared
//! library for this platform through fmi-sys' `Fmi2Binding` or `Fmi3Binding` (libloading), by
//! the FMU's FMI version, and calls it ([`Instance`]: one set of calls for both versions),
//! every status checked: what fails is an [`Error`] naming the file, the variable or the call,
//! with the FMU's log message.

mod description;
mod description3;
mod error;
mod instance;
mod logger;
mod variable;

pub use description::{FmiVersion, ModelDescription};
pub use error::{Error, Result, Status};
pub use instance::{Instance, State};
pub use variable::{Element, VarType, Variable};

use fmi_platform::Platform;
use fmi_sys::fmi2::Fmi2Binding;
use fmi_sys::fmi3::Fmi3Binding;
use std::path::Path;
use std::sync::Arc;

/// The library, opened with the binding of its FMI version (one per FMU, so their sizes do
/// not matter).
#[allow(clippy::large_enum_variant)]
enum Binding {
    V2(Fmi2Binding),
    V3(Fmi3Binding),
}

/// An unpacked, loaded FMU; cheap to clone (instances hold a clone, so the library stays loaded
/// and the folder stays on disk while any instance lives).
#[derive(Clone)]
pub struct Fmu(Arc<Loaded>);

/// Field order matters: the library is unloaded before its folder is removed.
struct Loaded {
    label: String,
    description: ModelDescription,
    binding: Binding,
    folder: tempfile::TempDir,
}

impl Fmu {
    /// Unzips `path` and loads its binary for this platform.
    pub fn open(path: &Path) -> Result<Self> {
        let label = path.display().to_string();
        Self::load(path, &label).map_err(|e| Error::Load {
            fmu: label,
            source: Box::new(e),
        })
    }

    /// [`Fmu::open`] but for the file's name in its errors.
    fn load(path: &Path, label: &str) -> Result<Self> {
        let file = std::fs::File::open(path).map_err(Error::Open)?;
        let folder = tempfile::tempdir().map_err(Error::TempDir)?;
        zip::ZipArchive::new(file)
            .and_then(|mut z| z.extract(folder.path()))
            .map_err(Error::Zip)?;
        let xml = std::fs::read_to_string(folder.path().join("modelDescription.xml"))
            .map_err(Error::ReadDescription)?;
        let description = ModelDescription::read(&xml)?;
        // The platform this master was built for, whose binary it can load.
        let host = Platform::host().map_err(Error::Platform)?;
        let platform = match description.fmi_version {
            FmiVersion::V2 => host.fmi2(),
            FmiVersion::V3 => host.fmi3(),
        };
        let binary = Path::new("binaries")
            .join(&platform)
            .join(host.binary(&description.model_identifier));
        let library = folder.path().join(&binary);
        if !library.is_file() {
            return Err(Error::NoBinary { platform, binary });
        }
        // SAFETY: loading a shared library runs its initializers; an FMU is trusted code by the
        // nature of FMI. Missing FMI functions are reported when called.
        let opened = match description.fmi_version {
            FmiVersion::V2 => unsafe { Fmi2Binding::new(&library) }.map(Binding::V2),
            FmiVersion::V3 => unsafe { Fmi3Binding::new(&library) }.map(Binding::V3),
        };
        let binding = opened.map_err(|source| Error::Library { library, source })?;
        Ok(Fmu(Arc::new(Loaded {
            label: label.to_string(),
            description,
            binding,
            folder,
        })))
    }

    /// The path it was opened from, for messages.
    pub fn label(&self) -> &str {
        &self.0.label
    }

    pub fn description(&self) -> &ModelDescription {
        &self.0.description
    }

    /// The FMI 2.0 binding, for an FMI 2.0 FMU.
    pub(crate) fn v2(&self) -> Option<&Fmi2Binding> {
        match &self.0.binding {
            Binding::V2(b) => Some(b),
            Binding::V3(_) => None,
        }
    }

    /// The FMI 3.0 binding, for an FMI 3.0 FMU.
    pub(crate) fn v3(&self) -> Option<&Fmi3Binding> {
        match &self.0.binding {
            Binding::V3(b) => Some(b),
            Binding::V2(_) => None,
        }
    }

    /// Absolute path of the unpacked `resources` folder with a trailing separator (FMI 3.0
    /// section 2.3.1).
    pub fn resources_path(&self) -> String {
        let path = self.0.folder.path().join("resources");
        format!("{}{}", path.display(), std::path::MAIN_SEPARATOR)
    }

    /// `file:` URI of the unpacked `resources` folder (FMI 2.0 section 2.1.5).
    pub fn resources_uri(&self) -> String {
        let path = self.0.folder.path().join("resources");
        let encoded: String = path
            .to_string_lossy()
            .chars()
            .map(|c| match c {
                ' ' => "%20".to_string(),
                '%' => "%25".to_string(),
                c => c.to_string(),
            })
            .collect();
        format!("file://{encoded}")
    }

    /// A new co-simulation instance named `name`.
    pub fn instantiate(&self, name: &str) -> Result<Instance> {
        Instance::new(self, name)
    }
}
