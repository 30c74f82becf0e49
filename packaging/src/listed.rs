//! The project's FMUs as its root manifest lists them (`[workspace.metadata] fmus`, in packaging
//! order): each a workspace package whose cdylib is a model's binary, and its [`Role`], which
//! says where `dist/` puts it. Everything else the packaging needs of a model it reads from the
//! model's build.

use crate::Error;
use fmi_package::cargo::Metadata;
use serde::Deserialize;

/// Whether an FMU is one of the interface contract's two (in `dist/`), a signal source that
/// closes a system file around them or a stand-in that shows the contract lets one model be
/// swapped for another (both in `dist/extra/`, so that `dist/*.fmu` is the contract's two), or
/// a model of someone else's exported with the same crates (`dist/examples/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    Contract,
    Source,
    SwapIn,
    Example,
}

/// One line of the list: the package whose cdylib is the FMU's binary, and its role.
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Listed {
    pub package: String,
    pub role: Role,
}

/// The part of `[workspace.metadata]` that is the packaging's.
#[derive(Deserialize)]
struct Workspace {
    fmus: Vec<Listed>,
}

/// The FMUs the workspace of `meta` lists.
pub fn listed(meta: &Metadata) -> Result<Vec<Listed>, Error> {
    let workspace = Workspace::deserialize(&meta.metadata).map_err(Error::List)?;
    Ok(workspace.fmus)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(metadata: serde_json::Value) -> Result<Vec<Listed>, Error> {
        let meta = serde_json::json!({"packages": [], "workspace_root": "/", "metadata": metadata});
        listed(&serde_json::from_value(meta).unwrap())
    }

    #[test]
    fn the_list_reads_in_its_order_and_refuses_an_unknown_role() {
        let list = serde_json::json!({"fmus": [
            {"package": "B", "role": "swap-in"}, {"package": "A", "role": "contract"}]});
        let read = of(list).unwrap();
        let names: Vec<_> = read.iter().map(|l| (l.package.as_str(), l.role)).collect();
        assert_eq!(names, [("B", Role::SwapIn), ("A", Role::Contract)]);
        let wrong = of(serde_json::json!({"fmus": [{"package": "A", "role": "main"}]}));
        let e = wrong.unwrap_err();
        assert!(crate::report(&e).contains("unknown variant `main`"), "{e}");
        assert!(of(serde_json::Value::Null).is_err(), "no list");
    }
}
