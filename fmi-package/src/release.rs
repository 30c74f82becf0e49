//! What each shipped file says of itself, under `documentation/`: its version and the source it
//! was built from (`version.txt`, and a section of `index.html`) and its licences (`licenses/`,
//! see [`crate::licenses`]). Nothing of a clock: the same commit gives the same words.

use crate::archive::{Documentation, Entry};
use crate::error::Error;
use crate::interface::Interface;
use crate::licenses::{self, Crate};
use crate::provenance::Source;
use fmi_export_build::escape;
use std::process::Command;

/// What every file of one packaging run shares: the source, the compiler, the workspace's
/// `LICENSE`.
pub struct Release {
    pub source: Source,
    /// `rustc -V` of the compiler that built the libraries here.
    pub rustc: String,
    /// The text of the workspace's `LICENSE`.
    pub license: String,
}

impl Release {
    /// The release of the workspace at `root`: its source, the compiler cargo uses, `LICENSE`.
    pub fn of(root: &std::path::Path) -> Result<Self, Error> {
        let path = root.join("LICENSE");
        let license =
            std::fs::read_to_string(&path).map_err(|source| Error::Read { path, source })?;
        Ok(Release {
            source: Source::of(root),
            rustc: rustc_version(),
            license,
        })
    }

    /// The documentation a model's `.fmu` adds to the generated page: `version.txt`, a section
    /// of `index.html` and `licenses/` of `crates`, the crates of its binaries.
    pub fn fmu(&self, model: &Interface, crates: &[&Crate]) -> Result<Documentation, Error> {
        let name = format!("{} {}", model.name, version(&model.model_description));
        let lines = [
            format!(
                "interface: GUID {} (FMI 3.0: the instantiationToken)",
                model.guid
            ),
            format!("compiler: {}", self.rustc),
        ];
        let built = format!(
            "{name}, built from {} with {}",
            self.html_source(),
            escape(&self.rustc)
        );
        self.documentation(&name, &lines, &built, crates)
    }

    /// `version.txt` (`title`, the source, `lines`), `licenses/` and the section of
    /// `index.html` that says `built` and points to both: the documentation of any file that
    /// holds `crates`.
    pub fn documentation(
        &self,
        title: &str,
        lines: &[String],
        built: &str,
        crates: &[&Crate],
    ) -> Result<Documentation, Error> {
        let mut text = format!("{title}\nsource: {}\n", self.source);
        for line in lines {
            text.push_str(line);
            text.push('\n');
        }
        text.push_str("licences: licenses/license.txt\n");
        let mut files = licenses::entries(&format!("Licences of {title}"), crates, &self.license)?;
        files.push(Entry::file("version.txt", text));
        let section = format!(
            "<h2>Version, source and licences</h2>\n<p>{built} (<a href=\"version.txt\">version.txt</a>).</p>\n<p>Licences: <a href=\"licenses/license.txt\">licenses/license.txt</a>, this project's and those of the {} crates compiled into its binaries.</p>\n",
            crates.len()
        );
        Ok(Documentation { section, files })
    }

    /// The source, as a page says it.
    pub fn html_source(&self) -> String {
        match &self.source {
            Source::Commit { id, modified } => {
                let changes = if *modified {
                    " with uncommitted changes"
                } else {
                    ""
                };
                format!("git commit <code>{}</code>{changes}", escape(id))
            }
            Source::Unknown => escape(&self.source.to_string()),
        }
    }
}

/// The `version` attribute of a model's FMI 2.0 description.
pub fn version(model_description: &str) -> String {
    let doc = roxmltree::Document::parse(model_description).ok();
    let version = doc
        .as_ref()
        .and_then(|d| d.root_element().attribute("version"));
    version.unwrap_or("(no version)").to_string()
}

fn rustc_version() -> String {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    Command::new(rustc)
        .arg("-V")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "rustc of unknown version".into())
}
