//! The variable table each model's declaration generates.

/// FMI 2.0 base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// One scalar variable; `vr` is also its index in [`ModelInfo::variables`].
#[derive(Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// Declared unit (Modelica-style string); `None` for non-Real variables.
    pub unit: Option<&'static str>,
    /// Start value (Integer, Boolean, Enumeration as exact f64).
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A unit and its SI base-unit exponents (kg, m, s, K, rad), as in `UnitDefinitions`.
#[derive(Debug)]
pub struct Unit {
    pub name: &'static str,
    pub base: [i32; 5],
}

impl Unit {
    /// The SI base units of [`Unit::base`], in its order (as `BaseUnit` attributes).
    pub const BASE_NAMES: [&'static str; 5] = ["kg", "m", "s", "K", "rad"];
}

/// A model's interface as the layer needs it.
#[derive(Debug)]
pub struct ModelInfo {
    pub name: &'static str,
    pub guid: &'static str,
    pub variables: &'static [Variable],
    /// Every unit of `variables`, as declared in the XML's UnitDefinitions.
    pub units: &'static [Unit],
    pub provides_directional_derivative: bool,
    /// `maxOutputDerivativeOrder`: the highest order [`super::Model::output_derivative`] answers.
    pub max_output_derivative_order: u32,
    /// `canInterpolateInputs`: [`super::Model::set_input_derivative`] is provided.
    pub can_interpolate_inputs: bool,
    /// modelDescription.xml as packaged.
    pub model_description: &'static str,
    /// documentation/index.html as packaged.
    pub documentation: &'static str,
}

impl ModelInfo {
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.get(vr as usize)
    }

    pub fn by_name(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

impl Variable {
    /// Whether `fmi2Set…` may change this variable while in `phase`.
    pub fn settable(&self, phase: SetPhase) -> bool {
        match (self.causality, phase) {
            (Causality::Input, _) => true,
            (Causality::Parameter, SetPhase::BeforeStart) => true,
            (Causality::Parameter, SetPhase::Running) => self.variability == Variability::Tunable,
            _ => false,
        }
    }

    /// Checks a value against the type and the declared bounds.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("{} = {value} is not a finite number", self.name));
        }
        let below = self.min.is_some_and(|m| value < m);
        let above = self.max.is_some_and(|m| value > m);
        if below || above {
            return Err(format!(
                "{} = {value} is outside its range [{}, {}]",
                self.name,
                self.min.map_or("-inf".into(), |m| m.to_string()),
                self.max.map_or("inf".into(), |m| m.to_string())
            ));
        }
        Ok(())
    }
}

/// Whether the instance is before the end of Initialization Mode or running.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetPhase {
    BeforeStart,
    Running,
}
