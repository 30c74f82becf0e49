//! How a solver serializes: its tolerances and its state, the method made again from them on
//! the way back ([`GglSolver::from_state`]), so the bytes hold no caches.

use super::solver::GglSolver;
use super::state::GglState;
use super::system::Tolerances;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The serialized form, by reference (`S = &GglState`) or owned.
#[derive(Serialize, Deserialize)]
struct Stored<S> {
    tolerances: Tolerances,
    state: S,
}

impl Serialize for GglSolver {
    fn serialize<Se: Serializer>(&self, serializer: Se) -> Result<Se::Ok, Se::Error> {
        let stored = Stored {
            tolerances: self.tolerances(),
            state: self.state(),
        };
        stored.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for GglSolver {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let Stored { tolerances, state } = Stored::<GglState>::deserialize(deserializer)?;
        GglSolver::from_state(state, tolerances).map_err(D::Error::custom)
    }
}
