//! Loading a `.fmu`: unzip it into a temporary folder, parse its modelDescription.xml, open its
//! shared library for this platform through fmi-sys' `Fmi2Binding` (libloading).

mod description;
mod instance;
mod logger;

pub use description::{ModelDescription, VarType, Variable};
pub use instance::{Instance, State};

use crate::error::{Error, Result};
use fmi_sys::fmi2::Fmi2Binding;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// FMI 2.0 platform folder and library extension of this build.
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
const PLATFORM: (&str, &str) = ("linux64", "so");
#[cfg(all(target_os = "macos", target_pointer_width = "64"))]
const PLATFORM: (&str, &str) = ("darwin64", "dylib");
#[cfg(all(target_os = "windows", target_pointer_width = "64"))]
const PLATFORM: (&str, &str) = ("win64", "dll");

/// An unpacked, loaded FMU; cheap to clone (instances hold a clone, so the library stays loaded
/// and the folder stays on disk while any instance lives).
#[derive(Clone)]
pub struct Fmu(Arc<Loaded>);

/// Field order matters: the library is unloaded before its folder is removed.
struct Loaded {
    label: String,
    description: ModelDescription,
    binding: Fmi2Binding,
    folder: tempfile::TempDir,
}

impl Fmu {
    /// Unzips `path` and loads its binary for this platform.
    pub fn open(path: &Path) -> Result<Self> {
        let label = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|e| Error::Io(format!("{label}: {e}")))?;
        let folder =
            tempfile::tempdir().map_err(|e| Error::Io(format!("temporary folder: {e}")))?;
        zip::ZipArchive::new(file)
            .and_then(|mut z| z.extract(folder.path()))
            .map_err(|e| Error::Load(format!("{label}: not a readable zip archive: {e}")))?;
        let xml_path = folder.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| Error::Load(format!("{label}: modelDescription.xml: {e}")))?;
        let description = ModelDescription::parse(&xml, &label)?;
        let library = binary(folder.path(), &description.model_identifier);
        if !library.is_file() {
            return Err(Error::Load(format!(
                "{label} has no binary for {}: {} missing",
                PLATFORM.0,
                library
                    .strip_prefix(folder.path())
                    .unwrap_or(&library)
                    .display()
            )));
        }
        // SAFETY: loading a shared library runs its initializers; an FMU is trusted code by the
        // nature of FMI. Missing FMI functions are reported when called.
        let binding = unsafe { Fmi2Binding::new(&library) }
            .map_err(|e| Error::Load(format!("{label}: {}: {e}", library.display())))?;
        Ok(Fmu(Arc::new(Loaded {
            label,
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

    pub(crate) fn binding(&self) -> &Fmi2Binding {
        &self.0.binding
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

fn binary(folder: &Path, id: &str) -> PathBuf {
    folder
        .join("binaries")
        .join(PLATFORM.0)
        .join(format!("{id}.{}", PLATFORM.1))
}
