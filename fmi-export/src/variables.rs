//! The variable table each model's declaration generates.

/// FMI 2.0 base type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    /// `fmi2Real`, a double.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// An item of a declared enumeration, read and set as `fmi2Integer`.
    Enumeration,
}

/// FMI 2.0 causality: who sets the variable and when it is visible.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the importer before or (if tunable) during the run.
    Parameter,
    /// Computed from the parameters in Initialization Mode.
    CalculatedParameter,
    /// Set by the importer at communication points.
    Input,
    /// Computed by the model for the importer.
    Output,
    /// Internal, visible for inspection only.
    Local,
}

/// FMI 2.0 variability: when the value may change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Never.
    Constant,
    /// Only before Initialization Mode ends.
    Fixed,
    /// Also between steps (parameters).
    Tunable,
    /// Only at communication points.
    Discrete,
    /// At any time.
    Continuous,
}

/// One scalar variable; `vr` is also its index in [`ModelInfo::variables`].
#[derive(Debug)]
pub struct Variable {
    /// Structured name, e.g. `rod.force`.
    pub name: &'static str,
    /// Value reference.
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// Causality as declared.
    pub causality: Causality,
    /// Variability as declared.
    pub variability: Variability,
    /// Declared unit (Modelica-style string); `None` for non-Real variables.
    pub unit: Option<&'static str>,
    /// Start value (Integer, Boolean, Enumeration as exact f64).
    pub start: Option<f64>,
    /// Declared lower bound, enforced by `fmi2Set…`.
    pub min: Option<f64>,
    /// Declared upper bound, enforced by `fmi2Set…`.
    pub max: Option<f64>,
}

/// An FMI 3.0 variable: a scalar, or an array (`<Dimension>`) over the consecutive scalars
/// `first .. first + size` of [`ModelInfo::variables`] (the FMI 2.0 `name[1]` … `name[size]`).
/// FMI 3.0 numbers its value references on its own: each is the variable's 1-based position in
/// `ModelVariables`, after the independent variable [`ModelInfo::fmi3_time_vr`].
#[derive(Debug)]
pub struct Fmi3Variable {
    /// The name without index, e.g. `arm.q`.
    pub name: &'static str,
    /// The FMI 3.0 value reference.
    pub vr: u32,
    /// The FMI 2.0 value reference of the first scalar, its index in [`ModelInfo::variables`].
    pub first: u32,
    /// The array's length; `None` for a scalar.
    pub size: Option<u32>,
}

impl Fmi3Variable {
    /// The scalars' FMI 2.0 value references.
    pub fn scalars(&self) -> std::ops::Range<u32> {
        self.first..self.first + self.size.unwrap_or(1)
    }
}

/// A unit as `UnitDefinitions` defines it: a value in this unit is `factor · value + offset` in
/// the SI base units of [`Unit::base`].
#[derive(Debug, PartialEq)]
pub struct Unit {
    /// Modelica-style unit string, e.g. `N.s/m`.
    pub name: &'static str,
    /// The exponent of each SI base unit the unit has (none of 0), named and ordered as
    /// `<BaseUnit>`'s attributes (`fmi_export_build::BASE_UNITS`), e.g. `N`:
    /// `[("kg", 1), ("m", 1), ("s", -2)]`.
    pub base: &'static [(&'static str, i32)],
    /// `<BaseUnit>`'s `factor`: 1 for a unit of the SI base units' scale.
    pub factor: f64,
    /// `<BaseUnit>`'s `offset`: 0 but for units such as `degC`.
    pub offset: f64,
}

/// A model's interface as the layer needs it.
#[derive(Debug)]
pub struct ModelInfo {
    /// Model name and modelIdentifier.
    pub name: &'static str,
    /// The GUID: a hash of the interface, so it changes when the interface does.
    pub guid: &'static str,
    /// Tells this model's instances from any other's: [`marker`] of the GUID.
    pub marker: u64,
    /// Every variable, indexed by value reference.
    pub variables: &'static [Variable],
    /// Every unit of `variables`, as declared in the XML's UnitDefinitions.
    pub units: &'static [Unit],
    /// The declared log categories, in this order: errors, warnings, calls, the model's own.
    pub log_categories: &'static [&'static str; 4],
    /// Whether `fmi2GetDirectionalDerivative` is offered (`Model::partial_derivative`).
    pub provides_directional_derivative: bool,
    /// `maxOutputDerivativeOrder`: the highest order [`crate::Model::output_derivative`] answers.
    pub max_output_derivative_order: u32,
    /// `canInterpolateInputs`: [`crate::Model::set_input_derivative`] is provided.
    pub can_interpolate_inputs: bool,
    /// modelDescription.xml as packaged.
    pub model_description: &'static str,
    /// The FMI 3.0 variables, sorted by FMI 3.0 value reference.
    pub fmi3_variables: &'static [Fmi3Variable],
    /// The FMI 3.0 value reference of the independent variable `time`.
    pub fmi3_time_vr: u32,
    /// The FMI 3.0 modelDescription.xml as packaged.
    pub model_description_fmi3: &'static str,
    /// documentation/index.html as packaged.
    pub documentation: &'static str,
    /// terminalsAndIcons/terminalsAndIcons.xml as packaged, for a model that declares an icon or
    /// terminals.
    pub terminals_and_icons: Option<&'static str>,
    /// The icon, for a model that declares one.
    pub icon: Option<Icon>,
}

/// A model's icon, drawn from its declaration: `terminalsAndIcons/icon.png` and `icon.svg`.
#[derive(Debug)]
pub struct Icon {
    /// The PNG (also FMI 2.0's `model.png`).
    pub png: &'static [u8],
    /// The same drawing as SVG.
    pub svg: &'static str,
}

/// A 64-bit FNV-1a hash of `guid`, computed at compile time into [`ModelInfo::marker`].
pub const fn marker(guid: &str) -> u64 {
    let bytes = guid.as_bytes();
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    let mut i = 0;
    while i < bytes.len() {
        hash = (hash ^ bytes[i] as u64).wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    hash
}

impl ModelInfo {
    /// The variable with value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.get(vr as usize)
    }

    /// The FMI 3.0 variable with FMI 3.0 value reference `vr`.
    pub fn fmi3_variable(&self, vr: u32) -> Option<&'static Fmi3Variable> {
        let i = self
            .fmi3_variables
            .binary_search_by_key(&vr, |v| v.vr)
            .ok()?;
        self.fmi3_variables.get(i)
    }

    /// The FMI 3.0 variable that holds the scalar with FMI 2.0 value reference `scalar`.
    pub fn fmi3_variable_of(&self, scalar: u32) -> Option<&'static Fmi3Variable> {
        self.fmi3_variables
            .iter()
            .find(|v| v.scalars().contains(&scalar))
    }

    /// The variable named `name`.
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
}

/// Whether the instance is before the end of Initialization Mode or running.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetPhase {
    /// Instantiated or in Initialization Mode.
    BeforeStart,
    /// Stepping.
    Running,
}
