//! The integration state, apart from the method that advances it: everything the next step
//! needs to continue exactly as an uninterrupted run would. This is what a solver serializes
//! (with its tolerances); the method's caches are made again from it.

use super::dense::Dense;
use super::eval::{Layout, Solution};
use super::iteration::Factored;
use super::jacobian::Jacobian;
use super::step_control::History;
use crate::SolverError;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// The state of a [`super::GglSolver`]: take it with [`super::GglSolver::state`], continue from
/// it with [`super::GglSolver::from_state`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GglState {
    pub(super) t: f64,
    pub(super) y: Solution,
    /// ż: from the consistent-acceleration solve after each call, from the collocation
    /// polynomial between internal steps (there only used to linearize).
    pub(super) zdot: DVector<f64>,
    /// The controller's next step; None until the first call chooses one.
    pub(super) proposal: Option<f64>,
    pub(super) control: History,
    /// The last step's collocation polynomial: the next one's Newton starting guess.
    pub(super) predictor: Dense,
    /// J, with where it was taken; kept across steps while Newton contracts well.
    pub(super) jacobian: Jacobian,
    /// The iteration matrices made from `jacobian`: for which step, how many solves they served.
    pub(super) matrices: Factored,
    /// The forces at the settled point, to measure the inputs' jump from (see `start`).
    pub(super) reference: Reference,
    /// ∫ g dt since t0 of the system's quadrature integrands.
    pub(super) quad: DVector<f64>,
}

impl GglState {
    /// At (t, y), before any step: nothing proposed, predicted, linearized or settled.
    pub(super) fn new(t: f64, y: Solution, quadratures: usize) -> Self {
        let lay = Layout {
            n: y.q.len(),
            m: y.lambda1.len(),
        };
        Self {
            t,
            y,
            zdot: DVector::zeros(lay.n),
            proposal: None,
            control: History::new(),
            predictor: Dense::new(lay.size()),
            jacobian: Jacobian::new(lay),
            matrices: Factored::NONE,
            reference: Reference::new(lay.n),
            quad: DVector::zeros(quadratures),
        }
    }

    /// The sizes q and λ1 give.
    pub(super) fn layout(&self) -> Layout {
        Layout {
            n: self.y.q.len(),
            m: self.y.lambda1.len(),
        }
    }

    /// The layout, when every vector and matrix has the sizes it gives (a decoded state may
    /// hold any).
    pub(super) fn check(&self) -> Result<Layout, SolverError> {
        let lay = self.layout();
        let (n, m) = (lay.n, lay.m);
        let fits = self.y.z.len() == n
            && self.y.lambda2.len() == m
            && self.zdot.len() == n
            && self.predictor.fits(lay.size())
            && self.jacobian.fits(lay)
            && self.reference.fits(n);
        if fits {
            Ok(lay)
        } else {
            Err(SolverError::Invalid(format!(
                "a state whose vectors and matrices do not all fit n = {n}, m = {m}"
            )))
        }
    }
}

/// h(t, q, z) as the last consistent-acceleration solve saw it, with the inputs of then: the
/// reference for the inputs' jump, held (in the state) until a step moves the state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct Reference {
    forces: DVector<f64>,
    held: bool,
}

impl Reference {
    /// None held yet, for n coordinates.
    pub fn new(n: usize) -> Self {
        Self {
            forces: DVector::zeros(n),
            held: false,
        }
    }

    /// Holds the forces at the settled point.
    pub fn hold(&mut self, forces: &DVector<f64>) {
        self.forces.copy_from(forces);
        self.held = true;
    }

    /// The state moved: the forces no longer belong to it.
    pub fn release(&mut self) {
        self.held = false;
    }

    /// The forces while they belong to the state.
    pub fn forces(&self) -> Option<&DVector<f64>> {
        self.held.then_some(&self.forces)
    }

    /// Forces of n entries (a decoded state may hold any).
    pub fn fits(&self, n: usize) -> bool {
        self.forces.len() == n
    }
}
