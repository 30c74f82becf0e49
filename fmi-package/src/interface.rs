//! A model's interface as `fmi_export_build::generate_dir` generates it, owned: taken from the
//! generated table of a crate the caller links ([`From<&ModelInfo>`]) or read from the build
//! script's `OUT_DIR` ([`Interface::read`]), for a packager that links no model.

use crate::error::Error;
use fmi_export::ModelInfo;
use std::path::Path;

/// What an `.fmu` holds of a model besides its binaries.
#[derive(Clone, Debug, PartialEq)]
pub struct Interface {
    /// The model's name and modelIdentifier.
    pub name: String,
    /// The GUID, which each binary of the model carries (FMI 3.0's `instantiationToken`).
    pub guid: String,
    /// The FMI 2.0 modelDescription.xml.
    pub model_description: String,
    /// The FMI 3.0 modelDescription.xml.
    pub model_description_fmi3: String,
    /// documentation/index.html.
    pub documentation: String,
    /// terminalsAndIcons/terminalsAndIcons.xml, for a model that declares terminals or an icon.
    pub terminals_and_icons: Option<String>,
    /// The icon as PNG and as SVG, for a model that declares one.
    pub icon: Option<(Vec<u8>, String)>,
}

impl From<&ModelInfo> for Interface {
    fn from(info: &ModelInfo) -> Self {
        Interface {
            name: info.name.into(),
            guid: info.guid.into(),
            model_description: info.model_description.into(),
            model_description_fmi3: info.model_description_fmi3.into(),
            documentation: info.documentation.into(),
            terminals_and_icons: info.terminals_and_icons.map(String::from),
            icon: info.icon.as_ref().map(|i| (i.png.to_vec(), i.svg.into())),
        }
    }
}

impl Interface {
    /// The interface of `model` from the files `generate_dir` wrote into `out_dir`
    /// (`<model>.xml`, `.fmi3.xml`, `.html`, `.terminals.xml`, `.icon.png`, `.icon.svg`; the
    /// last three empty where not declared); the GUID is the FMI 2.0 description's.
    pub fn read(out_dir: &Path, model: &str) -> Result<Self, Error> {
        let file = |ext: &str| out_dir.join(format!("{model}.{ext}"));
        let bytes = |ext: &str| {
            let path = file(ext);
            std::fs::read(&path).map_err(|source| Error::Read { path, source })
        };
        let text = |ext: &str| {
            String::from_utf8(bytes(ext)?).map_err(|source| Error::NotUtf8 {
                what: file(ext).display().to_string(),
                source,
            })
        };
        let model_description = text("xml")?;
        let (png, svg) = (bytes("icon.png")?, text("icon.svg")?);
        Ok(Interface {
            name: model.into(),
            guid: guid(&model_description, model)?,
            model_description,
            model_description_fmi3: text("fmi3.xml")?,
            documentation: text("html")?,
            terminals_and_icons: Some(text("terminals.xml")?).filter(|t| !t.is_empty()),
            icon: (!png.is_empty()).then_some((png, svg)),
        })
    }

    /// Whether `out_dir` holds the generated files of `model`.
    pub fn is_in(out_dir: &Path, model: &str) -> bool {
        ["xml", "fmi3.xml", "html"]
            .iter()
            .all(|ext| out_dir.join(format!("{model}.{ext}")).is_file())
    }
}

/// The `guid` attribute of an FMI 2.0 description.
fn guid(model_description: &str, model: &str) -> Result<String, Error> {
    let doc = roxmltree::Document::parse(model_description).map_err(|source| Error::Xml {
        what: format!("{model}'s modelDescription.xml"),
        source,
    })?;
    let guid = doc.root_element().attribute("guid");
    guid.map(String::from)
        .ok_or_else(|| Error::NoGuid(model.into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generated_files_read_as_the_table_that_includes_them() {
        let dir = tempfile::tempdir().unwrap();
        let xml =
            r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" version="1.2"/>"#;
        let files: [(&str, &[u8]); 6] = [
            ("xml", xml.as_bytes()),
            ("fmi3.xml", b"<fmiModelDescription fmiVersion=\"3.0\"/>"),
            ("html", b"<html><body></body></html>"),
            ("terminals.xml", b""),
            ("icon.png", b"PNG"),
            ("icon.svg", b"<svg/>"),
        ];
        for (ext, body) in files {
            std::fs::write(dir.path().join(format!("M.{ext}")), body).unwrap();
        }
        assert!(Interface::is_in(dir.path(), "M") && !Interface::is_in(dir.path(), "N"));
        let read = Interface::read(dir.path(), "M").unwrap();
        assert_eq!(read.guid, "{g}");
        assert_eq!(
            read.terminals_and_icons, None,
            "an empty file: none declared"
        );
        assert_eq!(read.icon, Some((b"PNG".to_vec(), "<svg/>".into())));
        let e = Interface::read(dir.path(), "N").unwrap_err().to_string();
        assert!(e.contains("N.xml"), "{e}");
    }
}
