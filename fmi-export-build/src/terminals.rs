//! `terminalsAndIcons/terminalsAndIcons.xml` (FMI 3.0, 2.4.9; back-ported to FMI 2.0 by 2.0.4):
//! the icon's place and the terminals, each the group of variables that name it in their
//! `terminal` key. A terminal's members are found from the variables, so a renamed variable
//! renames its member and a terminal cannot list a variable that is not there.

use crate::declaration::{Spec, TerminalSpec};
use crate::error::Error;
use crate::xmlw::{some, Attrs, Xml};

/// The predefined matching rules (FMI 3.0, table 20).
const RULES: [&str; 4] = ["plug", "bus", "sequence", "none"];

/// The file's text, or `None` for a model with neither icon nor terminals.
pub(crate) fn xml(spec: &Spec) -> Result<Option<String>, Error> {
    if spec.icon.is_none() && spec.terminals.is_empty() {
        return Ok(None);
    }
    let mut x = Xml::document();
    x.open("fmiTerminalsAndIcons", vec![("fmiVersion", some("3.0"))]);
    if spec.icon.is_some() {
        let corners = || -> Attrs {
            ["x1", "y1", "x2", "y2"]
                .into_iter()
                .zip([-100, -100, 100, 100])
                .map(|(k, v)| (k, some(v)))
                .collect()
        };
        let mut system = corners();
        system.push(("suggestedScalingFactorTo_mm", some(0.1)));
        x.open("GraphicalRepresentation", vec![]);
        x.empty("CoordinateSystem", system);
        x.empty("Icon", corners());
        x.close("GraphicalRepresentation");
    }
    if !spec.terminals.is_empty() {
        x.open("Terminals", vec![]);
        for t in &spec.terminals {
            terminal(&mut x, spec, t)?;
        }
        x.close("Terminals");
    }
    x.close("fmiTerminalsAndIcons");
    x.finish().map(Some)
}

fn terminal(x: &mut Xml, spec: &Spec, t: &TerminalSpec) -> Result<(), Error> {
    let rule = t.matching_rule.as_deref().unwrap_or("bus");
    if !RULES.contains(&rule) {
        return Err(Error::MatchingRule {
            terminal: t.name.clone(),
            rule: rule.into(),
            known: RULES,
        });
    }
    let members: Vec<_> = spec
        .variables
        .iter()
        .filter(|v| v.terminal.as_deref() == Some(&t.name))
        .collect();
    if members.is_empty() {
        return Err(Error::EmptyTerminal {
            terminal: t.name.clone(),
        });
    }
    x.open(
        "Terminal",
        vec![
            ("name", some(&t.name)),
            ("matchingRule", some(rule)),
            ("terminalKind", t.terminal_kind.clone()),
            ("description", some(&t.description)),
        ],
    );
    for v in members {
        if v.size.is_some() {
            return Err(Error::ArrayTerminalMember {
                variable: v.name.clone(),
            });
        }
        x.empty(
            "TerminalMemberVariable",
            vec![
                ("variableName", some(&v.name)),
                ("memberName", some(&v.name)),
                ("variableKind", some("signal")),
            ],
        );
    }
    x.close("Terminal");
    Ok(())
}

/// A variable's `terminal` must be declared.
pub(crate) fn check(spec: &Spec) -> Result<(), Error> {
    for v in &spec.variables {
        if let Some(t) = &v.terminal {
            if !spec.terminals.iter().any(|d| &d.name == t) {
                return Err(Error::UndeclaredTerminal {
                    variable: v.name.clone(),
                    terminal: t.clone(),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::declaration::{test_spec, Spec};

    fn spec(extra: &str, terminal: &str) -> Spec {
        let variables = format!(
            r#"[[variable]]
name = "flange.force"
causality = "input"
unit = "N"
start = 0.0
description = "f"
{terminal}
[[variable]]
name = "flange.position"
causality = "output"
unit = "m"
description = "x"
{terminal}
{extra}"#
        );
        test_spec("M", "m", &variables)
    }

    const FLANGE: &str = "[[terminal]]\nname = \"flange\"\ndescription = \"the flange\"";

    #[test]
    fn a_terminal_holds_the_variables_that_name_it_under_their_names() {
        let s = spec(FLANGE, "terminal = \"flange\"");
        let xml = super::xml(&s).unwrap().unwrap();
        let member = |v: &str| {
            format!("<TerminalMemberVariable variableName=\"{v}\" memberName=\"{v}\" variableKind=\"signal\"/>")
        };
        assert!(xml.contains(&member("flange.force")), "{xml}");
        assert!(xml.contains(&member("flange.position")), "{xml}");
        assert!(
            xml.contains(
                "<Terminal name=\"flange\" matchingRule=\"bus\" description=\"the flange\">"
            ),
            "{xml}"
        );
        assert!(
            !xml.contains("GraphicalRepresentation"),
            "no icon declared: {xml}"
        );
    }

    #[test]
    fn an_undeclared_or_empty_terminal_is_refused() {
        let e = super::check(&spec("", "terminal = \"flange\"")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "flange.force: terminal \"flange\" is not declared"
        );
        let e = super::xml(&spec(FLANGE, "")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "terminal flange: no variable names it as its `terminal`"
        );
        let bad = format!("{FLANGE}\nmatchingRule = \"any\"");
        let e = super::xml(&spec(&bad, "terminal = \"flange\"")).unwrap_err();
        let e = e.to_string();
        assert!(
            e.starts_with("terminal flange: matchingRule \"any\""),
            "{e}"
        );
    }

    #[test]
    fn a_model_without_icon_or_terminals_has_no_file() {
        assert_eq!(super::xml(&spec("", "")).unwrap(), None);
    }
}
