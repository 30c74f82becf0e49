//! Who made a model, its version and its licence: the `author`, `version`, `copyright` and
//! `license` of the modelDescription, taken from the Cargo package whose build script generates
//! it, so they are stated once, in its `Cargo.toml` (or its workspace's).

use crate::error::Error;

/// The Cargo package that builds a model, as its `Cargo.toml` states it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Package {
    /// `version`: the model's version.
    pub version: String,
    /// `authors`: who made the model, also its copyright holders.
    pub authors: Vec<String>,
    /// `license`: an SPDX expression such as `MIT`.
    pub license: String,
}

impl Package {
    /// The package of the running build script, from the variables cargo sets for it.
    pub fn from_cargo_env() -> Result<Self, Error> {
        let var = |name: &str| std::env::var(name).unwrap_or_default();
        Self::from_cargo(
            &var("CARGO_PKG_NAME"),
            &var("CARGO_PKG_VERSION"),
            &var("CARGO_PKG_AUTHORS"),
            &var("CARGO_PKG_LICENSE"),
        )
    }

    /// A package from cargo's `CARGO_PKG_…` values (`authors` separated by `:`). An FMU must say
    /// who made it and under which licence, so empty `authors` or `license` are refused.
    pub fn from_cargo(
        name: &str,
        version: &str,
        authors: &str,
        license: &str,
    ) -> Result<Self, Error> {
        let authors: Vec<String> = authors
            .split(':')
            .map(str::trim)
            .filter(|a| !a.is_empty())
            .map(String::from)
            .collect();
        let missing = |field| Error::PackageField {
            package: name.into(),
            field,
        };
        if authors.is_empty() {
            return Err(missing("authors"));
        }
        if license.is_empty() {
            return Err(missing("license"));
        }
        Ok(Package {
            version: version.into(),
            authors,
            license: license.into(),
        })
    }

    /// The `author` attribute: the authors as declared.
    pub fn author(&self) -> String {
        self.authors.join(", ")
    }

    /// The `copyright` attribute: `Copyright (c)` and the authors' names, without their e-mail
    /// addresses.
    pub fn copyright(&self) -> String {
        let names: Vec<&str> = self
            .authors
            .iter()
            .map(|a| a.split('<').next().unwrap_or(a).trim())
            .collect();
        format!("Copyright (c) {}", names.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_copyright_names_the_authors_without_their_addresses() {
        let p = Package {
            version: "1.2.0".into(),
            authors: vec!["Ann Example <ann@example.org>".into(), "Bo".into()],
            license: "MIT".into(),
        };
        assert_eq!(p.author(), "Ann Example <ann@example.org>, Bo");
        assert_eq!(p.copyright(), "Copyright (c) Ann Example, Bo");
        let cargo = Package::from_cargo("m", "1.2.0", "Ann Example <ann@example.org>:Bo", "MIT");
        assert_eq!(cargo.unwrap(), p);
    }

    #[test]
    fn a_package_without_authors_or_licence_is_refused() {
        let e = Package::from_cargo("m", "1.0.0", "", "MIT").unwrap_err();
        assert!(
            matches!(
                e,
                Error::PackageField {
                    field: "authors",
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string()
                .contains("m's Cargo.toml declares no `authors`"),
            "{e}"
        );
        let e = Package::from_cargo("m", "1.0.0", "Ann", "").unwrap_err();
        assert!(e.to_string().contains("`license`"), "{e}");
    }
}
