//! What a system file of this project says of itself, as each FMU does
//! ([`fmi_package::release`]): its version (the workspace's), the source, its FMUs and the
//! licences of every crate in them.

use crate::error::Error;
use fmi_export::ModelInfo;
use fmi_export_build::{escape, Package};
use fmi_package::archive::Entry;
use fmi_package::licenses::Crate;
use fmi_package::release::{version, Release};

/// The documentation of the system file `name` of `members`: `index.html`, `version.txt` and
/// `licenses/` of `crates`, every crate of its FMUs.
pub fn documentation(
    release: &Release,
    name: &str,
    members: &[&ModelInfo],
    crates: &[&Crate],
) -> Result<Vec<Entry>, Error> {
    let name = format!("{name} {}", workspace_package().version);
    let fmus: Vec<String> = members
        .iter()
        .map(|m| {
            let v = version(m.model_description);
            format!("resources/{0}.fmu ({0} {v})", m.name)
        })
        .collect();
    let lines = [format!("FMUs: {}", fmus.join(", "))];
    let built = format!("{name}, packaged from {}", release.html_source());
    let docs = release.documentation(&name, &lines, &built, crates)?;
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{0}</title></head><body>\n<h1>{0}</h1>\n<p>An SSP 1.0 system of {1}; each FMU's documentation is inside it.</p>\n</body></html>\n",
        escape(&name),
        escape(&fmus.join(", "))
    );
    Ok(docs.entries(&page)?)
}

/// The workspace's package, as the packaging was built with it: the version, authors and
/// licence that the system files state (the FMUs' descriptions state their own).
pub fn workspace_package() -> Package {
    Package::from_cargo(
        env!("CARGO_PKG_NAME"),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_AUTHORS"),
        env!("CARGO_PKG_LICENSE"),
    )
    .expect("the workspace's Cargo.toml states authors and licence")
}
