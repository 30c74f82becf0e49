//! Every variable's current value, indexed by value reference.

use super::variables::ModelInfo;
use serde::{Deserialize, Serialize};

/// Values of all variables; Integer, Boolean and Enumeration values are stored as exact `f64`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values(Vec<f64>);

impl Values {
    /// Every variable at its start value (0 for those without one).
    pub fn from_starts(info: &ModelInfo) -> Self {
        Values(
            info.variables
                .iter()
                .map(|v| v.start.unwrap_or(0.0))
                .collect(),
        )
    }

    /// The number of values (one per variable).
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are no values (a model without variables).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The value of `vr`.
    pub fn get(&self, vr: u32) -> f64 {
        self.0[vr as usize]
    }

    /// Stores `value` as the value of `vr`.
    pub fn set(&mut self, vr: u32, value: f64) {
        self.0[vr as usize] = value;
    }

    /// A Boolean value.
    pub fn get_bool(&self, vr: u32) -> bool {
        self.get(vr) != 0.0
    }

    /// Integer and Enumeration values.
    pub fn get_int(&self, vr: u32) -> i32 {
        self.get(vr) as i32
    }

    /// Copies `vrs` from `other` (used to restore outputs after a failed step).
    pub fn copy_from(&mut self, other: &Values, vrs: &[u32]) {
        for &vr in vrs {
            self.set(vr, other.get(vr));
        }
    }
}
