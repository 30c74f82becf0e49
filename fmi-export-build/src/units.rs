//! The units the declarations may use: SI base-unit exponents and display units, stated once.

/// The base units of [`base_units`], in its order (also `fmi_export::Unit::base`'s).
pub(crate) const BASE_UNITS: [&str; 5] = ["kg", "m", "s", "K", "rad"];

/// SI base-unit exponents (kg, m, s, K, rad) of every unit the models use.
pub(crate) fn base_units(unit: &str) -> Result<[i32; 5], String> {
    Ok(match unit {
        "1" => [0, 0, 0, 0, 0],
        "m" => [0, 1, 0, 0, 0],
        "m2" => [0, 2, 0, 0, 0],
        "m/s" => [0, 1, -1, 0, 0],
        "m/s2" => [0, 1, -2, 0, 0],
        "s/m" => [0, -1, 1, 0, 0],
        "kg" => [1, 0, 0, 0, 0],
        "kg/s" => [1, 0, -1, 0, 0],
        "kg/m3" => [1, -3, 0, 0, 0],
        "kg.m2" => [1, 2, 0, 0, 0],
        "N" => [1, 1, -2, 0, 0],
        "N/m" => [1, 0, -2, 0, 0],
        "N/s" => [1, 1, -3, 0, 0],
        "N/m2" => [1, -1, -2, 0, 0],
        "N.s/m" => [1, 0, -1, 0, 0],
        "N.m" => [1, 2, -2, 0, 0],
        "Pa" => [1, -1, -2, 0, 0],
        "J" => [1, 2, -2, 0, 0],
        "K" => [0, 0, 0, 1, 0],
        "J/(kg.K)" => [0, 2, -2, -1, 0],
        "rad" => [0, 0, 0, 0, 1],
        "rad/s" => [0, 0, -1, 0, 1],
        "Hz" => [0, 0, -1, 0, 0],
        "s" => [0, 0, 1, 0, 0],
        _ => {
            return Err(format!(
                "unit {unit:?} has no base-unit definition (fmi-export-build, units.rs)"
            ))
        }
    })
}

/// Display units offered per unit: (name, factor) with display = factor · value.
pub(crate) fn display_units(unit: &str) -> &'static [(&'static str, f64)] {
    match unit {
        "m" => &[("mm", 1e3)],
        "Pa" => &[("bar", 1e-5), ("MPa", 1e-6)],
        "rad" => &[("deg", 57.295_779_513_082_32)],
        "rad/s" => &[("deg/s", 57.295_779_513_082_32)],
        "m2" => &[("mm2", 1e6)],
        _ => &[],
    }
}
