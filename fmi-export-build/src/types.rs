//! The model's own Rust types from its declaration, plain Rust with no FMI type: one struct each
//! for the parameters, the inputs and the outputs, a field per variable (grouped by the first
//! part of its name: `friction.Kv` is `parameters.friction.kv`), one enum per enumeration, and
//! each variable's name as a constant. The FMU adapter's exhaustive conversion to and from the
//! FMI values is [`convert`].

use crate::declaration::{camel, ident, Spec, Var, VarSpec};
use crate::fmt_real;
use std::fmt::Write;

/// The three structs, by the causalities their fields have.
const KINDS: [Kind; 3] = [
    Kind {
        name: "Parameters",
        module: "parameters",
        causalities: &["parameter"],
        default: true,
        what: "The parameters",
    },
    Kind {
        name: "Inputs",
        module: "inputs",
        causalities: &["input"],
        default: true,
        what: "The inputs",
    },
    Kind {
        name: "Outputs",
        module: "outputs",
        causalities: &["output", "calculatedParameter"],
        default: false,
        what: "What the model computes: the outputs and the calculated parameters",
    },
];

/// One of the generated structs.
struct Kind {
    /// The struct's name.
    name: &'static str,
    /// The module of its groups' structs.
    module: &'static str,
    /// The causalities of its variables.
    causalities: &'static [&'static str],
    /// Whether it has a `Default` (the start values).
    default: bool,
    /// The first words of its doc comment.
    what: &'static str,
}

impl Kind {
    fn vars<'a>(&self, spec: &'a Spec) -> Vec<&'a VarSpec> {
        let holds = |v: &&VarSpec| self.causalities.contains(&v.causality.as_str());
        spec.variables.iter().filter(holds).collect()
    }
}

/// A struct's fields: a variable, or a group of the variables whose names begin alike.
enum Field<'a> {
    Var(&'a VarSpec),
    Group(&'a str, Vec<&'a VarSpec>),
}

/// The fields of `vars`, in declaration order (a group where its first member is).
fn fields<'a>(vars: &[&'a VarSpec]) -> Vec<Field<'a>> {
    let mut out: Vec<Field<'a>> = Vec::new();
    for v in vars {
        match v.name.split_once('.') {
            None => out.push(Field::Var(v)),
            Some((group, _)) => match out.iter_mut().find_map(|f| match f {
                Field::Group(g, members) if *g == group => Some(members),
                _ => None,
            }) {
                Some(members) => members.push(v),
                None => out.push(Field::Group(group, vec![v])),
            },
        }
    }
    out
}

/// The Rust field name of a name's last part: `rodDiameter` → `rod_diameter`, `Kv` → `kv`.
fn snake(name: &str) -> String {
    let last = name.rsplit('.').next().unwrap_or(name);
    ident(last).to_ascii_lowercase()
}

/// A variable's scalar type, as the generated code handles it.
#[derive(Clone, Copy)]
enum Scalar<'a> {
    Real,
    Integer,
    Boolean,
    /// Of the enumeration type named.
    Enumeration(&'a str),
}

impl<'a> Scalar<'a> {
    fn of(v: &'a VarSpec) -> Self {
        match v.ty.as_deref().unwrap_or("Real") {
            "Integer" => Scalar::Integer,
            "Boolean" => Scalar::Boolean,
            "Enumeration" => Scalar::Enumeration(v.declared_type.as_deref().unwrap_or_default()),
            _ => Scalar::Real,
        }
    }

    /// The Rust type.
    fn rust(self) -> &'a str {
        match self {
            Scalar::Real => "f64",
            Scalar::Integer => "i32",
            Scalar::Boolean => "bool",
            Scalar::Enumeration(t) => t,
        }
    }

    /// The `Value` variant that carries it (an enumeration by its item's value).
    fn variant(self) -> &'static str {
        match self {
            Scalar::Real => "Real",
            Scalar::Integer | Scalar::Enumeration(_) => "Integer",
            Scalar::Boolean => "Boolean",
        }
    }

    /// `expr` as the payload of its [`Self::variant`].
    fn payload(self, expr: &str) -> String {
        match self {
            Scalar::Enumeration(_) => format!("{expr} as i32"),
            _ => expr.to_string(),
        }
    }

    /// `expr` as the `f64` the FMI values hold.
    fn to_f64(self, expr: &str) -> String {
        match self {
            Scalar::Real => expr.to_string(),
            Scalar::Integer => format!("f64::from({expr})"),
            Scalar::Boolean => format!("f64::from(u8::from({expr}))"),
            Scalar::Enumeration(_) => format!("f64::from({expr} as i32)"),
        }
    }
}

/// The Rust type of a variable (its scalar type, an array for a sized one).
fn rust_type(v: &VarSpec) -> String {
    let scalar = Scalar::of(v).rust();
    match v.size {
        Some(n) => format!("[{scalar}; {n}]"),
        None => scalar.to_string(),
    }
}

/// The literal of one start value.
fn literal(v: &VarSpec, value: &toml::Value) -> String {
    match (Scalar::of(v), value) {
        (Scalar::Real, toml::Value::Integer(i)) => fmt_real(*i as f64),
        (Scalar::Real, toml::Value::Float(f)) => fmt_real(*f),
        (Scalar::Enumeration(t), toml::Value::String(s)) => format!("{t}::{}", camel(s)),
        (_, value) => value.to_string(),
    }
}

/// The start value of `v` as a Rust expression.
fn start(v: &VarSpec) -> String {
    match &v.start {
        Some(toml::Value::Array(items)) => {
            let items: Vec<String> = items.iter().map(|x| literal(v, x)).collect();
            format!("[{}]", items.join(", "))
        }
        Some(value) => literal(v, value),
        None => String::new(),
    }
}

/// Declared text in a doc comment, its brackets escaped: rustdoc would read
/// `gauge.position[i]` as a link.
fn doc_text(s: &str) -> String {
    s.replace('[', "\\[").replace(']', "\\]")
}

/// The doc comment of a field: name, unit, meaning, default and its source.
fn doc(v: &VarSpec, indent: &str) -> String {
    let unit = v.unit.as_deref().unwrap_or("1");
    let what = doc_text(&v.description);
    let mut d = format!("{indent}/// `{}` ({unit}): {what}", v.name);
    if v.start.is_some() {
        let _ = write!(d, "\n{indent}///\n{indent}/// Default `{}`", start(v));
        if let Some(source) = &v.source {
            let _ = write!(d, ": {}", doc_text(source));
        }
        d.push('.');
    }
    d
}

const DERIVE: &str =
    "#[derive(Clone, Copy, Debug, PartialEq, ::serde::Serialize, ::serde::Deserialize)]";

/// The types file of a model crate: `types_<Model>.rs`.
pub(crate) fn types(spec: &Spec) -> String {
    let mut r = format!(
        "// Generated by fmi-export-build from modelDescription/{}.toml; do not edit.\n",
        spec.model_name
    );
    names(&mut r, spec);
    enums(&mut r, spec);
    value(&mut r);
    for kind in &KINDS {
        structs(&mut r, spec, kind);
    }
    r
}

/// Each variable's declared name as a constant, for messages that name it.
fn names(r: &mut String, spec: &Spec) {
    r.push_str("/// The declared name of every variable (an array's without the index).\n#[allow(dead_code)]\npub mod name {\n");
    for v in &spec.variables {
        let _ = writeln!(
            r,
            "    /// `{}`.\n    pub const {}: &str = {:?};",
            v.name,
            ident(&v.name),
            v.name
        );
    }
    r.push_str("}\n");
}

/// A value by name, for `get` and `set`.
fn value(r: &mut String) {
    r.push_str(
        "/// A variable's value, for access by name (an enumeration by its item's value).\n\
         #[derive(Clone, Copy, Debug, PartialEq)]\npub enum Value {\n    /// A `Real`.\n    Real(f64),\n    \
         /// An `Integer` or the value of an `Enumeration` item.\n    Integer(i32),\n    /// A `Boolean`.\n    Boolean(bool),\n}\n\
         /// Why `set` refused a name or a value.\n#[derive(Clone, Debug, PartialEq)]\npub enum SetError {\n    \
         /// The struct has no variable of this name.\n    Unknown(String),\n    \
         /// The value is not of the variable's type, or no item of its enumeration.\n    Type(&'static str),\n}\n\
         impl ::std::fmt::Display for SetError {\n    fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {\n        \
         match self {\n            SetError::Unknown(name) => write!(f, \"`{name}` is no variable here\"),\n            \
         SetError::Type(name) => write!(f, \"`{name}` takes no such value\"),\n        }\n    }\n}\n\
         impl ::std::error::Error for SetError {}\n",
    );
}

/// One Rust enum per enumeration type, its discriminants the modelDescription's values.
fn enums(r: &mut String, spec: &Spec) {
    let mut done: Vec<&str> = Vec::new();
    for v in spec.variables.iter().filter(|v| !v.items.is_empty()) {
        let t = v.declared_type.as_deref().unwrap_or_default();
        if done.contains(&t) {
            continue;
        }
        done.push(t);
        let _ = writeln!(r, "/// The items of `{t}`, valued as in the modelDescription.\n#[derive(Clone, Copy, Debug, PartialEq, Eq, ::serde::Serialize, ::serde::Deserialize)]\npub enum {t} {{");
        for (i, [item, what]) in v.items.iter().enumerate() {
            let _ = writeln!(
                r,
                "    /// `{item}`: {}\n    {} = {},",
                doc_text(what),
                camel(item),
                i + 1
            );
        }
        let _ = writeln!(r, "}}\nimpl {t} {{\n    /// The item valued `value`, `None` for a value that is none.\n    pub fn from_value(value: i32) -> Option<Self> {{\n        match value {{");
        for (i, [item, _]) in v.items.iter().enumerate() {
            let _ = writeln!(r, "            {} => Some(Self::{}),", i + 1, camel(item));
        }
        r.push_str("            _ => None,\n        }\n    }\n}\n");
    }
}

/// The struct of `kind` and its groups' structs, with `Default`, `get` and `set`.
fn structs(r: &mut String, spec: &Spec, kind: &Kind) {
    let vars = kind.vars(spec);
    let fields = fields(&vars);
    let (name, module) = (kind.name, kind.module);
    let _ = writeln!(
        r,
        "/// {} of `{}`, as declared.\n{DERIVE}\npub struct {name} {{",
        kind.what, spec.model_name
    );
    for f in &fields {
        match f {
            Field::Var(v) => {
                let _ = writeln!(
                    r,
                    "{}\n    pub {}: {},",
                    doc(v, "    "),
                    snake(&v.name),
                    rust_type(v)
                );
            }
            Field::Group(g, _) => {
                let _ = writeln!(
                    r,
                    "    /// `{g}.*`.\n    pub {}: {module}::{},",
                    snake(g),
                    camel(g)
                );
            }
        }
    }
    r.push_str("}\n");
    let _ = writeln!(r, "/// The groups of [`{name}`].\npub mod {module} {{\n    #[allow(unused_imports)]\n    use super::*;");
    for f in &fields {
        if let Field::Group(g, members) = f {
            let _ = writeln!(
                r,
                "    /// `{g}.*` of [`{name}`].\n    {DERIVE}\n    pub struct {} {{",
                camel(g)
            );
            for v in members {
                let _ = writeln!(
                    r,
                    "{}\n        pub {}: {},",
                    doc(v, "        "),
                    snake(&v.name),
                    rust_type(v)
                );
            }
            r.push_str("    }\n");
        }
    }
    r.push_str("}\n");
    if kind.default {
        default(r, kind, &fields);
    }
    access(r, kind, &vars);
}

/// `Default`: the start values, of the struct and of each group.
fn default(r: &mut String, kind: &Kind, fields: &[Field]) {
    let mut top = Vec::new();
    for f in fields {
        match f {
            Field::Var(v) => top.push(format!("{}: {}", snake(&v.name), start(v))),
            Field::Group(g, members) => {
                let ty = format!("{}::{}", kind.module, camel(g));
                let inner: Vec<String> = members
                    .iter()
                    .map(|v| format!("{}: {}", snake(&v.name), start(v)))
                    .collect();
                impl_default(r, &ty, &inner);
                top.push(format!("{}: {ty}::default()", snake(g)));
            }
        }
    }
    impl_default(r, kind.name, &top);
}

fn impl_default(r: &mut String, ty: &str, fields: &[String]) {
    let _ = writeln!(
        r,
        "impl Default for {ty} {{\n    /// The declared start values.\n    fn default() -> Self {{\n        Self {{ {} }}\n    }}\n}}",
        fields.join(", ")
    );
}

/// The Rust place of `v` in its struct: `friction.kv`, `gravity`.
fn place(v: &VarSpec) -> String {
    match v.name.split_once('.') {
        Some((group, _)) => format!("{}.{}", snake(group), snake(&v.name)),
        None => snake(&v.name),
    }
}

/// The scalar names of `v` with their Rust places (`arm.q[2]` is `arm.q[1]`).
fn scalars(v: &VarSpec) -> Vec<(String, String)> {
    match v.size {
        None => vec![(v.name.clone(), place(v))],
        Some(n) => (0..n)
            .map(|i| {
                (
                    format!("{}[{}]", v.name, i + 1),
                    format!("{}[{i}]", place(v)),
                )
            })
            .collect(),
    }
}

/// `NAMES`, `get` and `set` by declared (scalar) name.
fn access(r: &mut String, kind: &Kind, vars: &[&VarSpec]) {
    let all: Vec<(&VarSpec, String, String)> = vars
        .iter()
        .flat_map(|v| scalars(v).into_iter().map(move |(n, p)| (*v, n, p)))
        .collect();
    let names: Vec<String> = all.iter().map(|(_, n, _)| format!("{n:?}")).collect();
    if all.is_empty() {
        let _ = writeln!(r, "impl {} {{\n    /// Every scalar variable's name: none.\n    pub const NAMES: [&'static str; 0] = [];\n    /// None: there is no variable here.\n    pub fn get(&self, _name: &str) -> Option<Value> {{\n        None\n    }}\n    /// Refuses every name: there is no variable here.\n    pub fn set(&mut self, name: &str, _value: Value) -> Result<(), SetError> {{\n        Err(SetError::Unknown(name.to_string()))\n    }}\n}}", kind.name);
        return;
    }
    let _ = writeln!(r, "#[allow(dead_code)]\nimpl {} {{\n    /// Every scalar variable's name, in declaration order.\n    pub const NAMES: [&'static str; {}] = [{}];", kind.name, names.len(), names.join(", "));
    r.push_str("    /// The value of the scalar variable `name`.\n    pub fn get(&self, name: &str) -> Option<Value> {\n        Some(match name {\n");
    for (v, n, p) in &all {
        let scalar = Scalar::of(v);
        let value = scalar.payload(&format!("self.{p}"));
        let _ = writeln!(
            r,
            "            {n:?} => Value::{}({value}),",
            scalar.variant()
        );
    }
    r.push_str("            _ => return None,\n        })\n    }\n");
    r.push_str("    /// Sets the scalar variable `name` (its range is the model's to check).\n    pub fn set(&mut self, name: &str, value: Value) -> Result<(), SetError> {\n        match (name, value) {\n");
    for (v, n, p) in &all {
        let scalar = Scalar::of(v);
        let value = match scalar {
            Scalar::Enumeration(t) => format!("{t}::from_value(x).ok_or(SetError::Type({n:?}))?"),
            _ => "x".to_string(),
        };
        let _ = writeln!(
            r,
            "            ({n:?}, Value::{}(x)) => self.{p} = {value},",
            scalar.variant()
        );
    }
    r.push_str("            (n, _) => {\n                return Err(match Self::NAMES.iter().find(|s| **s == n) {\n                    Some(s) => SetError::Type(s),\n                    None => SetError::Unknown(n.to_string()),\n                })\n            }\n        }\n        Ok(())\n    }\n}\n");
}

/// The FMU adapter's conversions, `<Model>.convert.rs`: the parameters and inputs from the FMI
/// values, every output into them. It names the model's types `types::…`: the adapter's module
/// that includes it brings the model crate's types module into scope as `types`. Both sides are
/// generated from one declaration, and the model builds its `Outputs` field by field, so an output
/// it forgets does not compile.
pub(crate) fn convert(spec: &Spec, vars: &[Var]) -> String {
    let mut r = format!(
        "// Generated by fmi-export-build from modelDescription/{}.toml; do not edit.\n",
        spec.model_name
    );
    let vr = |scalar: &str| vars.iter().find(|v| v.name == scalar).map_or(0, |v| v.vr);
    for kind in KINDS.iter().filter(|k| k.default) {
        let fields = fields(&kind.vars(spec));
        let _ = writeln!(r, "/// {} as set in `values`.\n#[allow(dead_code, unused_variables)]\npub fn {}(values: &::fmi_export::Values) -> types::{} {{\n    types::{} {{", kind.what, kind.module, kind.name, kind.name);
        for f in &fields {
            match f {
                Field::Var(v) => {
                    let _ = writeln!(r, "        {}: {},", snake(&v.name), read(v, &vr));
                }
                Field::Group(g, members) => {
                    let _ = writeln!(
                        r,
                        "        {}: types::{}::{} {{",
                        snake(g),
                        kind.module,
                        camel(g)
                    );
                    for v in members {
                        let _ = writeln!(r, "            {}: {},", snake(&v.name), read(v, &vr));
                    }
                    r.push_str("        },\n");
                }
            }
        }
        r.push_str("    }\n}\n");
    }
    let outputs = &KINDS[2];
    let _ = writeln!(r, "/// Writes every one of {} into `values`.\n#[allow(dead_code)]\npub fn write_outputs(values: &mut ::fmi_export::Values, o: &types::Outputs) {{", outputs.what.to_lowercase());
    for v in outputs.vars(spec) {
        for (scalar, place) in scalars(v) {
            let x = Scalar::of(v).to_f64(&format!("o.{place}"));
            let _ = writeln!(r, "    values.set({}, {x});", vr(&scalar));
        }
    }
    r.push_str("}\n");
    r
}

/// The expression that reads `v` from `values` (an enumeration's start item for a value that is
/// no item, which the declared range excludes).
fn read(v: &VarSpec, vr: &impl Fn(&str) -> u32) -> String {
    let one = |scalar: &str, start: Option<&toml::Value>| match Scalar::of(v) {
        Scalar::Real => format!("values.get({})", vr(scalar)),
        Scalar::Integer => format!("values.get_int({})", vr(scalar)),
        Scalar::Boolean => format!("values.get_bool({})", vr(scalar)),
        Scalar::Enumeration(t) => format!(
            "types::{t}::from_value(values.get_int({})).unwrap_or(types::{})",
            vr(scalar),
            start.map(|s| literal(v, s)).unwrap_or_default()
        ),
    };
    match v.size {
        None => one(&v.name, v.start.as_ref()),
        Some(n) => {
            let starts = match &v.start {
                Some(toml::Value::Array(a)) => a.iter().map(Some).collect(),
                _ => vec![None; n],
            };
            let items: Vec<String> = (1..=n)
                .zip(starts)
                .map(|(i, s)| one(&format!("{}[{i}]", v.name), s))
                .collect();
            format!("[{}]", items.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::declaration::{expand, test_spec};
    use crate::units::Units;

    const TABLES: &str = r#"
[[variable]]
name = "friction.Kv"
causality = "parameter"
unit = "N.s/m"
start = 250.0
source = "paper"
description = "viscous"
[[variable]]
name = "gauge.position"
causality = "parameter"
unit = "m"
size = 2
start = [0.1, 0.2]
description = "gauges at x[i]"
[[variable]]
name = "mode"
causality = "parameter"
type = "Enumeration"
declaredType = "Mode"
items = [["slow", "s"], ["fastOne", "f"]]
start = "fastOne"
description = "mode"
[[variable]]
name = "rod.force"
causality = "output"
unit = "N"
description = "force"
"#;

    #[test]
    fn names_become_snake_case_fields() {
        assert_eq!(snake("cylinder.rodDiameter"), "rod_diameter");
        assert_eq!(snake("friction.Kv"), "kv");
        assert_eq!(snake("gas.R"), "r");
        assert_eq!(snake("gravity"), "gravity");
    }

    #[test]
    fn groups_arrays_enums_and_defaults() {
        let t = types(&test_spec("M", "m", TABLES));
        assert!(t.contains("pub friction: parameters::Friction,"), "{t}");
        assert!(t.contains("pub kv: f64,"), "{t}");
        assert!(t.contains("pub position: [f64; 2],"), "{t}");
        assert!(t.contains("gauges at x\\[i\\]"), "{t}");
        assert!(t.contains("pub mode: Mode,"), "{t}");
        assert!(t.contains("Default `250.0`: paper."), "{t}");
        assert!(t.contains("Self { kv: 250.0 }"), "{t}");
        assert!(t.contains("Self { position: [0.1, 0.2] }"), "{t}");
        assert!(t.contains("mode: Mode::FastOne"), "{t}");
        assert!(t.contains("\"gauge.position[2]\" => Value::Real(self.gauge.position[1]),"));
        assert!(t.contains("pub const FRICTION_KV: &str = \"friction.Kv\";"));
        // Outputs have no default: the model builds every one.
        assert!(!t.contains("impl Default for Outputs"));
    }

    #[test]
    fn the_conversion_reads_every_parameter_and_writes_every_output() {
        let spec = test_spec("M", "m", TABLES);
        let vars = expand(&spec, &Units::of(&[]).unwrap()).unwrap();
        let c = convert(&spec, &vars);
        assert!(c.contains("kv: values.get(0),"), "{c}");
        assert!(
            c.contains("position: [values.get(1), values.get(2)],"),
            "{c}"
        );
        assert!(c.contains(
            "mode: types::Mode::from_value(values.get_int(3)).unwrap_or(types::Mode::FastOne),"
        ));
        assert!(c.contains("values.set(4, o.rod.force);"), "{c}");
    }
}
