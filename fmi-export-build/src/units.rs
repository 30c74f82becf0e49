//! The units a declaration may use: those built in (`units.toml`, common units of FMI's SI base
//! units) and the model's own (its `[[unit]]` tables, in the same format), each with its base-unit
//! exponents, factor, offset and display units.

use crate::error::Error;
use serde::Deserialize;

/// FMI's SI base units, as `<BaseUnit>` names its exponent attributes (FMI 2.0 and 3.0), in the
/// schema's order: the one place of this order. The descriptions write a unit's exponents in it,
/// and the Rust table lists them in it (`fmi_export::Unit::base`).
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// The built-in units, as `[[unit]]` tables.
const BUILT_IN: &str = include_str!("units.toml");

/// One `[[unit]]` of a declaration (or of `units.toml`): a unit of the model's own, as `<UnitDefinitions>` defines
/// it (`<Unit>` with its `<BaseUnit>` and `<DisplayUnit>`s).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct UnitSpec {
    /// The unit's name, as variables give it in `unit` (`mol/s`, `degC`).
    pub name: String,
    /// `<BaseUnit>`'s attributes: the exponent of each SI base unit it has (of
    /// [`BASE_UNITS`]; left out: 0), and optionally `factor` (default 1) and `offset`
    /// (default 0), with value in base units = factor · value + offset; `{ mol = 1, s = -1 }`,
    /// `{ K = 1, offset = 273.15 }`.
    #[serde(default)]
    pub base_unit: toml::Table,
    /// The units a tool may show a value in, each `{ name, factor, offset }`.
    #[serde(default)]
    pub display_unit: Vec<DisplayUnit>,
}

/// A `<DisplayUnit>` of a unit: display value = factor · value + offset.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DisplayUnit {
    /// The display unit's name, as variables give it in `displayUnit` (`bar`, `degF`).
    pub name: String,
    /// Default 1.
    #[serde(default = "one")]
    pub factor: f64,
    /// Default 0.
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

/// A unit as `<UnitDefinitions>` defines it.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Definition {
    pub name: String,
    /// The exponents of [`BASE_UNITS`], in its order.
    pub exponents: [i32; BASE_UNITS.len()],
    /// Value in base units = factor · value + offset.
    pub factor: f64,
    pub offset: f64,
    pub display: Vec<DisplayUnit>,
}

impl Definition {
    /// `(base unit, exponent)` of each base unit the unit has, in the order of [`BASE_UNITS`].
    pub fn base(&self) -> impl Iterator<Item = (&'static str, i32)> + '_ {
        BASE_UNITS
            .into_iter()
            .zip(self.exponents)
            .filter(|(_, e)| *e != 0)
    }

    /// The display unit named `name`.
    pub fn display(&self, name: &str) -> Option<&DisplayUnit> {
        self.display.iter().find(|d| d.name == name)
    }

    fn of(spec: &UnitSpec) -> Result<Self, Error> {
        let name = &spec.name;
        let mut unit = Definition {
            name: name.clone(),
            exponents: [0; BASE_UNITS.len()],
            factor: 1.0,
            offset: 0.0,
            display: spec.display_unit.clone(),
        };
        for (key, value) in &spec.base_unit {
            let number = || match value {
                toml::Value::Float(x) if x.is_finite() => Ok(*x),
                toml::Value::Integer(i) => Ok(*i as f64),
                _ => Err(Error::BaseUnitNotNumber {
                    unit: name.clone(),
                    key: key.clone(),
                    value: value.clone(),
                }),
            };
            match key.as_str() {
                "factor" => unit.factor = number()?,
                "offset" => unit.offset = number()?,
                _ => {
                    let Some(i) = BASE_UNITS.iter().position(|b| b == key) else {
                        return Err(Error::NoBaseUnit {
                            unit: name.clone(),
                            key: key.clone(),
                            base_units: &BASE_UNITS,
                        });
                    };
                    let exponent = value.as_integer().and_then(|e| i32::try_from(e).ok());
                    unit.exponents[i] = exponent.ok_or_else(|| Error::ExponentNotInteger {
                        unit: name.clone(),
                        key: key.clone(),
                        value: value.clone(),
                    })?;
                }
            }
        }
        if unit.factor == 0.0 {
            return Err(Error::ZeroFactor { unit: name.clone() });
        }
        let mut seen: Vec<&str> = Vec::new();
        for d in &unit.display {
            if d.factor == 0.0 || !d.factor.is_finite() || !d.offset.is_finite() {
                return Err(Error::DisplayUnitScale {
                    unit: name.clone(),
                    display: d.name.clone(),
                });
            }
            if seen.contains(&d.name.as_str()) {
                return Err(Error::DisplayUnitTwice {
                    unit: name.clone(),
                    display: d.name.clone(),
                });
            }
            seen.push(&d.name);
        }
        Ok(unit)
    }
}

/// The units one declaration may use: its own `[[unit]]`s, and those built in.
pub(crate) struct Units {
    own: Vec<Definition>,
    built_in: Vec<Definition>,
}

impl Units {
    /// The units of a declaration whose `[[unit]]` tables are `declared`: one that does not
    /// check, or one declared twice, is refused.
    pub fn of(declared: &[UnitSpec]) -> Result<Self, Error> {
        let mut own: Vec<Definition> = Vec::new();
        for u in declared {
            if own.iter().any(|d| d.name == u.name) {
                return Err(Error::UnitTwice {
                    unit: u.name.clone(),
                });
            }
            own.push(Definition::of(u)?);
        }
        Ok(Units {
            own,
            built_in: built_in()?,
        })
    }

    /// The unit called `name`: the declaration's own, else the built-in one; an unknown unit is
    /// an error that says how to declare it.
    pub fn get(&self, name: &str) -> Result<&Definition, Error> {
        self.own
            .iter()
            .chain(&self.built_in)
            .find(|d| d.name == name)
            .ok_or_else(|| Error::UnknownUnit {
                unit: name.into(),
                base_units: &BASE_UNITS,
                built_in: self.built_in.iter().map(|d| d.name.clone()).collect(),
            })
    }

    /// Whether the unit called `name` is the built-in one: not declared by the model, or declared
    /// with the built-in exponents, factor and offset (display units aside). The GUID then needs
    /// no more of it than its name.
    pub fn is_built_in(&self, name: &str) -> bool {
        let own = self.own.iter().find(|d| d.name == name);
        let built_in = self.built_in.iter().find(|d| d.name == name);
        match (own, built_in) {
            (None, Some(_)) => true,
            (Some(o), Some(b)) => {
                (o.exponents, o.factor, o.offset) == (b.exponents, b.factor, b.offset)
            }
            (_, None) => false,
        }
    }
}

/// The built-in units, read from [`BUILT_IN`].
fn built_in() -> Result<Vec<Definition>, Error> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Table {
        unit: Vec<UnitSpec>,
    }
    let table: Table = toml::from_str(BUILT_IN).map_err(Error::BuiltInUnits)?;
    table.unit.iter().map(Definition::of).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::declaration::{test_spec, Spec};
    use crate::{generate, report, Generated, Package};

    /// A model `Cell` with the variables `vars` (`[[variable]]` tables) and `units` (`[[unit]]`
    /// tables).
    fn cell(vars: &str, units: &str) -> Spec {
        test_spec(
            "Cell",
            "An electrochemical cell",
            &format!("{vars}\n{units}"),
        )
    }

    fn generated(spec: &Spec) -> Result<Generated, Error> {
        generate(
            spec,
            &Package::from_cargo("cell", "1.0.0", "Ann", "MIT").unwrap(),
        )
    }

    fn output(name: &str, unit: &str, display: Option<&str>) -> String {
        let display = display.map_or(String::new(), |d| format!("displayUnit = {d:?}"));
        format!(
            "[[variable]]\nname = {name:?}\ncausality = \"output\"\nunit = {unit:?}\n{display}\n\
             description = \"what it is\"\n"
        )
    }

    const OWN: &str = r#"
        [[unit]]
        name = "mol/s"
        baseUnit = { mol = 1, s = -1 }

        [[unit]]
        name = "degC"
        baseUnit = { K = 1, offset = 273.15 }
        displayUnit = [{ name = "degF", factor = 1.8, offset = 32 }]

        [[unit]]
        name = "kJ"
        baseUnit = { kg = 1, m = 2, s = -2, factor = 1e3 }
    "#;

    fn own_vars() -> String {
        [
            output("cell.current", "A", None),
            output("cell.flow", "mol/s", None),
            output("cell.temperature", "degC", Some("degF")),
            output("cell.heat", "kJ", None),
        ]
        .concat()
    }

    #[test]
    fn a_models_own_units_and_the_new_base_units_are_defined_in_both_descriptions() {
        let g = generated(&cell(&own_vars(), OWN)).unwrap();
        for xml in [&g.xml, &g.xml3] {
            let expected = [
                r#"<Unit name="A">
      <BaseUnit A="1"/>
    </Unit>"#,
                r#"<Unit name="degC">
      <BaseUnit K="1" offset="273.15"/>
      <DisplayUnit name="degF" factor="1.8" offset="32.0"/>
    </Unit>"#,
                r#"<Unit name="kJ">
      <BaseUnit kg="1" m="2" s="-2" factor="1000.0"/>
    </Unit>"#,
                r#"<Unit name="mol/s">
      <BaseUnit s="-1" mol="1"/>
    </Unit>"#,
            ];
            let definitions = xml
                .split_once("<UnitDefinitions>")
                .and_then(|(_, rest)| rest.split_once("</UnitDefinitions>"))
                .unwrap()
                .0;
            let mut at = 0;
            for unit in expected {
                let found = definitions[at..].find(unit);
                at += found.unwrap_or_else(|| panic!("{unit} in order in {definitions}"));
            }
            assert_eq!(
                definitions.matches("<Unit ").count(),
                4,
                "only the units used"
            );
        }
        assert!(g.xml.contains(r#"unit="degC" displayUnit="degF""#));
        assert!(g
            .xml3
            .contains(r#"<Float64Type name="degC [degF]" unit="degC" displayUnit="degF"/>"#));
        for unit in [
            r#"Unit { name: "A", base: &[("A", 1)], factor: 1.0, offset: 0.0 }"#,
            r#"Unit { name: "degC", base: &[("K", 1)], factor: 1.0, offset: 273.15 }"#,
            r#"Unit { name: "kJ", base: &[("kg", 1), ("m", 2), ("s", -2)], factor: 1000.0, offset: 0.0 }"#,
            r#"Unit { name: "mol/s", base: &[("s", -1), ("mol", 1)], factor: 1.0, offset: 0.0 }"#,
        ] {
            assert!(g.rust.contains(unit), "{unit} in the Rust table");
        }
    }

    #[test]
    fn an_unknown_unit_is_refused_with_its_name_and_how_to_declare_it() {
        let e = generated(&cell(&output("cell.flow", "mol/s", None), ""))
            .err()
            .unwrap();
        assert!(
            matches!(&e, Error::VariableUnit { variable, source }
                if variable == "cell.flow" && matches!(**source, Error::UnknownUnit { .. })),
            "{e:?}"
        );
        let e = report(&e);
        assert!(
            e.starts_with(r#"cell.flow: unit "mol/s" is neither built in nor declared"#),
            "{e}"
        );
        for how in [
            "`[[unit]]`",
            r#"name = "mol/s""#,
            "baseUnit",
            "kg, m, s, A, K, mol, cd, rad",
        ] {
            assert!(e.contains(how), "{e} says {how}");
        }
    }

    #[test]
    fn a_bad_unit_declaration_is_refused() {
        let vars = output("cell.flow", "mol/s", None);
        let refused = |unit: &str| generated(&cell(&vars, unit)).err().unwrap().to_string();
        let e = refused("[[unit]]\nname = \"mol/s\"\nbaseUnit = { mole = 1, s = -1 }");
        assert!(e.contains(r#""mole", which is no base unit"#), "{e}");
        let e = refused("[[unit]]\nname = \"mol/s\"\nbaseUnit = { mol = 0.5 }");
        assert!(e.contains("mol = 0.5 is not an integer"), "{e}");
        let e = refused("[[unit]]\nname = \"mol/s\"\nbaseUnit = { mol = 1, factor = 0 }");
        assert!(e.contains("factor must not be 0"), "{e}");
        let twice = "[[unit]]\nname = \"mol/s\"\nbaseUnit = { mol = 1, s = -1 }\n";
        assert!(refused(&twice.repeat(2)).contains(r#"unit "mol/s" declared twice"#));
        let e = generated(&cell(
            &output("cell.temperature", "degC", Some("degR")),
            OWN,
        ))
        .err()
        .unwrap()
        .to_string();
        assert!(
            e.contains(r#"displayUnit "degR" is no display unit of "degC" (it has: degF)"#),
            "{e}"
        );
    }

    #[test]
    fn an_own_unit_is_in_the_guid_and_a_built_in_one_declared_alike_is_not() {
        let guid = |vars: &str, units: &str| {
            let xml = generated(&cell(vars, units)).unwrap().xml;
            let start = xml.find("guid=\"").unwrap() + 6;
            xml[start..start + 38].to_string()
        };
        let hotter = OWN.replace("273.15", "273.0");
        assert_ne!(guid(&own_vars(), OWN), guid(&own_vars(), &hotter));
        let length = output("cell.length", "m", Some("km"));
        let kilometres = r#"
            [[unit]]
            name = "m"
            baseUnit = { m = 1 }
            displayUnit = [{ name = "km", factor = 1e-3 }]
        "#;
        let g = generated(&cell(&length, kilometres)).unwrap();
        assert!(g.xml.contains(r#"<DisplayUnit name="km" factor="0.001"/>"#));
        assert_eq!(
            guid(&length, kilometres),
            guid(&output("cell.length", "m", Some("mm")), ""),
            "display units are not the interface"
        );
    }

    #[test]
    fn the_built_in_units_read_and_include_each_base_unit() {
        let units = built_in().unwrap();
        for (i, base) in BASE_UNITS.iter().enumerate() {
            let unit = units.iter().find(|u| u.name == *base).unwrap();
            let mut exponents = [0; BASE_UNITS.len()];
            exponents[i] = 1;
            assert_eq!(
                (unit.exponents, unit.factor, unit.offset),
                (exponents, 1.0, 0.0)
            );
        }
        for (i, u) in units.iter().enumerate() {
            assert!(
                units[..i].iter().all(|w| w.name != u.name),
                "{} once",
                u.name
            );
        }
    }
}
