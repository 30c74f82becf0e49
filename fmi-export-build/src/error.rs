//! What can go wrong in reading and checking a declaration and generating from it: one variant
//! per failure, with the names and values that make it, and the error it comes from as its
//! [`source`](std::error::Error::source). A variant's message is its own part only; [`report`]
//! writes the whole chain, as the build scripts show it.

use std::path::PathBuf;

/// Why a declaration could not be read, checked or generated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A declaration (or the folder of declarations) could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A declaration is no valid TOML, or has keys or values a declaration has not.
    #[error("{} is no valid declaration", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the TOML reader said, with line and column.
        source: toml::de::Error,
    },
    /// The Cargo package that builds the model does not state `authors` or `license`.
    #[error("{package}'s Cargo.toml declares no `{field}`: the modelDescription states it")]
    PackageField {
        /// The package's name.
        package: String,
        /// `authors` or `license`.
        field: &'static str,
    },
    /// A variable's causality is none of FMI's.
    #[error("{variable}: unknown causality {causality:?}")]
    UnknownCausality {
        /// The variable.
        variable: String,
        /// What it declares.
        causality: String,
    },
    /// An array of no elements.
    #[error("{variable}: size must be at least 1")]
    ZeroSize {
        /// The variable.
        variable: String,
    },
    /// A String variable, which the runtime does not carry.
    #[error(
        "{variable}: String variables are not supported by fmi-export (a model's variables are \
         Real, Integer, Boolean or Enumeration)"
    )]
    StringVariable {
        /// The variable.
        variable: String,
    },
    /// A variable's type is none of those known.
    #[error("{variable}: unknown type {ty:?} (known: {})", known.join(", "))]
    UnknownType {
        /// The variable.
        variable: String,
        /// What it declares.
        ty: String,
        /// The types known.
        known: Vec<&'static str>,
    },
    /// A parameter or input without a start value, or another variable with one.
    #[error(
        "{variable}: a {causality} {} a start value",
        if *needed { "needs" } else { "must not have" }
    )]
    Start {
        /// The variable.
        variable: String,
        /// Its causality.
        causality: String,
        /// Whether it needs one (it has none) or must not have one (it has one).
        needed: bool,
    },
    /// An Enumeration without its type name or items.
    #[error("{variable}: an Enumeration needs declaredType and items")]
    EnumerationIncomplete {
        /// The variable.
        variable: String,
    },
    /// A Real without a unit.
    #[error("{variable}: a Real needs a unit")]
    RealWithoutUnit {
        /// The variable.
        variable: String,
    },
    /// A displayUnit without a unit.
    #[error("{variable}: a displayUnit needs a unit")]
    DisplayUnitWithoutUnit {
        /// The variable.
        variable: String,
    },
    /// A variable's unit is refused (the source says why).
    #[error("{variable}")]
    VariableUnit {
        /// The variable.
        variable: String,
        /// Why its unit is refused.
        source: Box<Error>,
    },
    /// A variable's displayUnit is none of its unit's.
    #[error(
        "{variable}: displayUnit {display:?} is no display unit of {unit:?} (it has: {}); a \
         `[[unit]]` named {unit:?} in the declaration may give it more",
        if known.is_empty() { "none".to_string() } else { known.join(", ") }
    )]
    UnknownDisplayUnit {
        /// The variable.
        variable: String,
        /// The display unit it asks for.
        display: String,
        /// Its unit.
        unit: String,
        /// The unit's display units.
        known: Vec<String>,
    },
    /// A start array whose length is not the variable's size.
    #[error("{variable}: start array length must equal size")]
    StartLength {
        /// The variable.
        variable: String,
    },
    /// An Enumeration's start that is none of its items.
    #[error("{variable}: start {start:?} is not an item")]
    StartNoItem {
        /// The variable.
        variable: String,
        /// The start declared.
        start: String,
    },
    /// A start value of another type than the variable's.
    #[error("{variable}: start {start} does not fit type {ty}")]
    StartType {
        /// The variable.
        variable: String,
        /// The start declared.
        start: toml::Value,
        /// The variable's type.
        ty: String,
    },
    /// A `dependsOn` that names no input.
    #[error("{variable}: dependsOn {input:?} is not an input")]
    DependsOnNoInput {
        /// The output.
        variable: String,
        /// What it names.
        input: String,
    },
    /// An `initialInputs` entry that names no input.
    #[error("initialInputs: {input:?} is not an input")]
    InitialInputNoInput {
        /// What it names.
        input: String,
    },
    /// A variable called `time`, which FMI 3.0 reserves.
    #[error("{name:?} is FMI 3.0's independent variable: rename it")]
    Time {
        /// The name.
        name: &'static str,
    },
    /// A unit neither built in nor declared.
    #[error(
        "unit {unit:?} is neither built in nor declared: declare it in the model's declaration, a \
         table `[[unit]]` with `name = {unit:?}`, `baseUnit = {{ … }}` (its exponents of the SI \
         base units {}, 0 left out; optionally factor and offset) and optionally `displayUnit = \
         [{{ name, factor, offset }}, …]`, as fmi-export's README shows; built in: {}",
        base_units.join(", "),
        built_in.join(" ")
    )]
    UnknownUnit {
        /// The unit.
        unit: String,
        /// FMI's SI base units ([`BASE_UNITS`](crate::BASE_UNITS)), for how to declare it.
        base_units: &'static [&'static str],
        /// The units built in.
        built_in: Vec<String>,
    },
    /// Two `[[unit]]` tables of one name.
    #[error("unit {unit:?} declared twice")]
    UnitTwice {
        /// The unit.
        unit: String,
    },
    /// A `baseUnit` value that is no finite number.
    #[error("unit {unit:?}: baseUnit {key} = {value} is not a number")]
    BaseUnitNotNumber {
        /// The unit.
        unit: String,
        /// `factor` or `offset`.
        key: String,
        /// What it declares.
        value: toml::Value,
    },
    /// A `baseUnit` key that is no SI base unit (nor factor, offset).
    #[error(
        "unit {unit:?}: baseUnit has {key:?}, which is no base unit (its keys: the exponents of \
         {}, and factor, offset)",
        base_units.join(", ")
    )]
    NoBaseUnit {
        /// The unit.
        unit: String,
        /// FMI's SI base units ([`BASE_UNITS`](crate::BASE_UNITS)).
        base_units: &'static [&'static str],
        /// The key.
        key: String,
    },
    /// An exponent that is no integer.
    #[error("unit {unit:?}: the exponent {key} = {value} is not an integer")]
    ExponentNotInteger {
        /// The unit.
        unit: String,
        /// The base unit.
        key: String,
        /// What it declares.
        value: toml::Value,
    },
    /// A unit whose factor is 0.
    #[error("unit {unit:?}: baseUnit factor must not be 0")]
    ZeroFactor {
        /// The unit.
        unit: String,
    },
    /// A display unit whose factor is 0 or not finite, or whose offset is not finite.
    #[error(
        "unit {unit:?}: display unit {display:?} needs a finite factor other than 0 and a finite \
         offset"
    )]
    DisplayUnitScale {
        /// The unit.
        unit: String,
        /// The display unit.
        display: String,
    },
    /// Two display units of one name.
    #[error("unit {unit:?}: display unit {display:?} declared twice")]
    DisplayUnitTwice {
        /// The unit.
        unit: String,
        /// The display unit.
        display: String,
    },
    /// The crate's own `units.toml` does not read (a fault of this crate).
    #[error("fmi-export-build's units.toml")]
    BuiltInUnits(#[source] toml::de::Error),
    /// A terminal's matchingRule is none of the predefined ones.
    #[error("terminal {terminal}: matchingRule {rule:?} is none of {known:?}")]
    MatchingRule {
        /// The terminal.
        terminal: String,
        /// The rule declared.
        rule: String,
        /// The predefined rules.
        known: [&'static str; 4],
    },
    /// A terminal no variable is a member of.
    #[error("terminal {terminal}: no variable names it as its `terminal`")]
    EmptyTerminal {
        /// The terminal.
        terminal: String,
    },
    /// An array as a terminal member.
    #[error("{variable}: an array cannot be a terminal member")]
    ArrayTerminalMember {
        /// The variable.
        variable: String,
    },
    /// A variable's `terminal` that is not declared.
    #[error("{variable}: terminal {terminal:?} is not declared")]
    UndeclaredTerminal {
        /// The variable.
        variable: String,
        /// The terminal it names.
        terminal: String,
    },
    /// An icon shape with the wrong number of points, no radius, or a filled line.
    #[error(
        "icon shape {shape}: a rect has 2 points, a circle 1 and a radius > 0, a polygon 3 or \
         more, a line 2 or more and no fill"
    )]
    ShapeGeometry {
        /// The shape's number, from 1.
        shape: usize,
    },
    /// An icon shape neither filled nor stroked.
    #[error("icon shape {shape}: neither fill nor stroke")]
    ShapeUnpainted {
        /// The shape's number, from 1.
        shape: usize,
    },
    /// A colour that is not `#rrggbb`.
    #[error("icon shape {shape}: colour {colour:?} is not #rrggbb")]
    Colour {
        /// The shape's number, from 1.
        shape: usize,
        /// The colour declared.
        colour: String,
        /// The hexadecimal digits that do not read, if that is what is wrong.
        source: Option<std::num::ParseIntError>,
    },
    /// The icon's PNG could not be encoded.
    #[error("cannot encode the icon as PNG")]
    Png(#[source] png::EncodingError),
    /// The XML written is not UTF-8 (a fault of this crate).
    #[error("the XML written is not UTF-8")]
    XmlNotUtf8(#[source] std::string::FromUtf8Error),
}

/// `error` and every error beneath it ([`source`](std::error::Error::source)), joined by `: `:
/// the message a build script shows.
pub fn report(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(e) = cause {
        text.push_str(": ");
        text.push_str(&e.to_string());
        cause = e.source();
    }
    text
}
