//! A master's view of one scalar variable, for FMI 2.0 and 3.0 alike, and the two XML helpers
//! both descriptions' readers use.

use crate::error::{Error, Result};

/// Base type of a scalar variable; enumerations keep their items (name, value).
#[derive(Debug, Clone, PartialEq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration(Vec<(String, i32)>),
}

impl VarType {
    /// The XML element name, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration(_) => "Enumeration",
        }
    }
}

/// Where an FMI 3.0 scalar lives: element `index` (from 0) of the variable with value reference
/// `vr`, which holds `len` values (1 for a scalar).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    pub vr: u32,
    pub index: usize,
    pub len: usize,
}

/// One scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    /// The value reference the master uses: the FMU's in FMI 2.0; in FMI 3.0 the scalar's
    /// position in [`ModelDescription::variables`](super::ModelDescription::variables), the FMU's being in `element`.
    pub vr: u32,
    /// FMI 3.0 only: the FMU's variable and element behind `vr`.
    pub element: Option<Element>,
    /// `input`, `output`, `parameter`, `calculatedParameter`, `local`, `independent`.
    pub causality: String,
    pub kind: VarType,
    /// The declared unit, `None` when there is none.
    pub unit: Option<String>,
    /// The declared start value as a number (a Boolean's as 1 or 0), `None` when there is none
    /// or it is no number.
    pub start: Option<f64>,
}

/// Element `index` of a `start` attribute (FMI 3.0 lists an array's values, space-separated)
/// as a number.
pub(super) fn start(attribute: Option<&str>, index: usize) -> Option<f64> {
    match attribute?.split_whitespace().nth(index)? {
        "true" => Some(1.0),
        "false" => Some(0.0),
        number => number.parse().ok(),
    }
}

pub(super) fn child<'a>(
    node: roxmltree::Node<'a, 'a>,
    tag: &str,
) -> Option<roxmltree::Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}

/// The attribute's value, an error naming the element when it is missing.
pub(super) fn required(node: roxmltree::Node, attribute: &'static str) -> Result<String> {
    node.attribute(attribute)
        .map(str::to_string)
        .ok_or_else(|| Error::MissingAttribute {
            element: node.tag_name().name().to_string(),
            attribute,
        })
}

/// `error` as the reason variable `name` cannot be read.
pub(super) fn of_variable(name: &str, error: Error) -> Error {
    Error::Variable {
        name: name.to_string(),
        source: Box::new(error),
    }
}
