//! The FlexibleArm as one constrained multibody system in GGL form (paper eqs. 22–25).
//!
//! Coordinates q = (theta6, theta, q_1..q_n) as in [`super::equations`]. The links 2–5 of the
//! driving mechanism are reduced to theta6 by virtual work ([`super::mechanism`]), so that
//!
//! ```text
//! M(q)   = M_bar(q) + J(theta6) e_0 e_0'
//! h(q,z) = h_bar(q,z) + e_0 [ −(1/2 J' theta6dot² + V') + (F + F_stop(X, Xdot)) dX/dtheta6 ]
//! f(q)   = root constraint (eq. 18, scalar), and theta6 − theta6_0 when `base.locked`
//! ```
//!
//! with X = X(theta6), Xdot = X' theta6dot. The rod force F is an input held over each step
//! (virtual work of eq. 5: F · delta X = F X' delta theta6). Structural damping and the
//! end-stop losses are the only dissipation; the solver integrates their power as a quadrature.

use super::equations::{BASE, FIRST_MODE};
pub use super::linkage::Linkage;
use super::linkage::LinkageTable;
use super::mechanism::{
    end_stop_dissipation, end_stop_force, end_stop_potential, validate_end_stop, Mechanism,
};
use super::params::MAX_MODES;
use super::FlexibleBar;
use crate::error::Error;
use crate::force_law::ForceLaw;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use solvers::ggl::{GglSolver, GglSystem};

/// Largest number of coordinates, n + 2.
pub const MAX_DIM: usize = MAX_MODES + FIRST_MODE;
/// Largest number of constraints: the root constraint and the base lock.
pub const MAX_CONSTRAINTS: usize = 2;
/// Smallest velocity scale of the angles (1/s): their absolute tolerance in rad/s is at least
/// that in rad (the base locked, or stops so soft that nothing is faster).
const RIGID_VELOCITY_SCALE: f64 = 1.0;

/// The cylinder's end stops (contract `endStop.*`, `cylinder.stroke`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EndStops {
    /// `cylinder.stroke` (m).
    pub stroke: f64,
    /// `endStop.stiffness` (N/m).
    pub stiffness: f64,
    /// `endStop.damping` (N.s/m).
    pub damping: f64,
}

impl EndStops {
    /// Checks the contract parameters.
    pub fn new(stroke: f64, stiffness: f64, damping: f64) -> Result<Self, Error> {
        validate_end_stop(stiffness, damping)?;
        Ok(Self {
            stroke,
            stiffness,
            damping,
        })
    }

    /// Force on the piston along +X (N).
    pub fn force(&self, x: f64, xdot: f64) -> f64 {
        end_stop_force(x, xdot, self.stroke, self.stiffness, self.damping)
    }

    /// Stored spring energy (J).
    pub fn potential(&self, x: f64) -> f64 {
        end_stop_potential(x, self.stroke, self.stiffness)
    }

    /// Dissipated power (W, never negative).
    pub fn dissipation(&self, x: f64, xdot: f64) -> f64 {
        end_stop_dissipation(x, xdot, self.stroke, self.stiffness, self.damping)
    }
}

/// Constrained accelerations and multipliers, affine in the rod force F:
/// zdot = free + F per_newton, lambda = lambda_free + F lambda_per_newton.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Response {
    pub free: [f64; MAX_DIM],
    pub per_newton: [f64; MAX_DIM],
    pub lambda_free: [f64; MAX_CONSTRAINTS],
    pub lambda_per_newton: [f64; MAX_CONSTRAINTS],
}

impl Response {
    /// zdot_i at rod force F.
    pub fn acceleration(&self, i: usize, rod_force: f64) -> f64 {
        self.free[i] + rod_force * self.per_newton[i]
    }

    /// lambda_k at rod force F.
    pub fn multiplier(&self, k: usize, rod_force: f64) -> f64 {
        self.lambda_free[k] + rod_force * self.lambda_per_newton[k]
    }
}

/// Scratch for [`ArmSystem::response`]; sized on use, not serialised.
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// The generalized force of one newton of rod force, e_0 X'.
    g: DVector<f64>,
    acc: DVector<f64>,
    mult: DVector<f64>,
}

/// Bar, base, mechanism and end stops with the rod force as input.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ArmSystem {
    pub bar: FlexibleBar,
    pub mechanism: Mechanism,
    pub stops: EndStops,
    /// theta6_0 (rad) when `base.locked`: the second constraint theta6 − theta6_0 = 0.
    pub locked_theta6: Option<f64>,
    /// The linkage tabulated over its working range (None: the closed form everywhere).
    table: Option<LinkageTable>,
    /// The rod force over the current step, as a law of the piston's motion, on the solver's
    /// clock; between steps the force held at the last step's end.
    pub law: ForceLaw,
    /// See [`ArmSystem::contact_frequency`].
    contact_frequency: f64,
    /// The linkage at the last theta6 asked for (every stage evaluation asks twice).
    #[serde(skip)]
    cache: Option<Linkage>,
    #[serde(skip)]
    scratch: Scratch,
}

impl ArmSystem {
    pub fn new(
        bar: FlexibleBar,
        mechanism: Mechanism,
        stops: EndStops,
        locked_theta6: Option<f64>,
    ) -> Self {
        Self {
            table: LinkageTable::new(&mechanism),
            bar,
            mechanism,
            stops,
            locked_theta6,
            law: ForceLaw::default(),
            contact_frequency: 0.0,
            cache: None,
            scratch: Scratch::default(),
        }
    }

    /// Number of coordinates n + 2.
    pub fn coordinates(&self) -> usize {
        self.bar.equations.dim()
    }

    /// The linkage at theta6: from the table where it has one, else by the closed form (cached
    /// for repeated calls at the same theta6).
    pub fn linkage(&mut self, theta6: f64) -> Result<Linkage, Error> {
        if let Some(l) = self
            .cache
            .filter(|l| l.theta6.to_bits() == theta6.to_bits())
        {
            return Ok(l);
        }
        let tabulated = self.table.as_ref().and_then(|t| t.linkage(theta6));
        let l = match tabulated {
            Some(l) => l,
            None => Linkage::exact(&self.mechanism, theta6)?,
        };
        self.cache = Some(l);
        Ok(l)
    }

    /// Generalised force on theta6 from links 2–5, the rod and the end stops at t (N.m): the rod
    /// force by its law at the piston's position and velocity, so that the solver's Newton
    /// iteration (its Jacobian by finite differences of the forces) treats the law's stiffness
    /// and damping implicitly.
    fn base_force(&self, l: &Linkage, theta6_dot: f64, t: f64) -> f64 {
        let xdot = l.dx * theta6_dot;
        l.reduced().generalized_force(theta6_dot)
            + (self.law.at(t, l.x, xdot) + self.stops.force(l.x, xdot)) * l.dx
    }

    /// Power (W) taken out by modal damping and end stops at (q, z).
    pub fn dissipated_power(&mut self, q: &[f64], z: &[f64]) -> f64 {
        let structural = self.bar.equations.dissipated_power(z);
        let (lo, hi) = self.mechanism.contact_free_range();
        if lo < q[BASE] && q[BASE] < hi {
            return structural;
        }
        match self.linkage(q[BASE]) {
            Ok(l) => structural + self.stops.dissipation(l.x, l.dx * z[BASE]),
            Err(_) => f64::NAN,
        }
    }

    /// Kinetic and potential energy (J) of bar, base, links 2–5 and end-stop spring, with the
    /// linkage `l` at q's theta6.
    pub fn energies(&self, q: &[f64], z: &[f64], l: &Linkage) -> (f64, f64) {
        let eq = &self.bar.equations;
        let kinetic = eq.kinetic_energy(q, z) + l.reduced().kinetic_energy(z[BASE]);
        let potential = eq.potential_energy(q) + l.v + self.stops.potential(l.x);
        (kinetic, potential)
    }

    /// What its parameters fix (bar, mechanism, end stops, the locked angle, the linkage
    /// table), serialized: equal for equal parameters.
    pub fn constants(&self) -> Result<Vec<u8>, Error> {
        let constants = (
            &self.bar,
            &self.mechanism,
            &self.stops,
            self.locked_theta6,
            &self.table,
        );
        postcard::to_allocvec(&constants).map_err(Error::from)
    }

    /// Sets [`ArmSystem::contact_frequency`] from the piston's effective mass at q.
    pub fn set_contact_frequency(&mut self, q: &DVector<f64>) {
        let mobility = self.piston_mobility(q).unwrap_or(0.0).max(0.0);
        self.contact_frequency = (self.stops.stiffness * mobility).sqrt();
    }

    /// sqrt(k_stop / m_eff) (rad/s): the piston ringing on an end stop, with the effective mass
    /// at the configuration given to [`ArmSystem::set_contact_frequency`] (0 before, and with
    /// the base locked).
    pub fn contact_frequency(&self) -> f64 {
        self.contact_frequency
    }

    /// 1 / m_eff: the piston's acceleration per newton along X at rest at q, g'P g with
    /// g = e_0 X' and the constrained inverse mass P = M⁻¹ − M⁻¹F'(F M⁻¹F')⁻¹F M⁻¹. None when
    /// M or F M⁻¹F' is not positive definite or the linkage has no pose.
    pub fn piston_mobility(&mut self, q: &DVector<f64>) -> Option<f64> {
        let (n, m) = (self.dim(), self.constraints());
        let mut mass = DMatrix::zeros(n, n);
        self.mass_matrix(q, &mut mass);
        let mut fq = DMatrix::zeros(m, n);
        self.constraint_jacobian(q, &mut fq);
        let mut g = DVector::zeros(n);
        g[BASE] = self.linkage(q[BASE]).ok()?.dx;
        let chol = mass.cholesky()?;
        let (mg, mf) = (chol.solve(&g), chol.solve(&fq.transpose()));
        let fg = &fq * &mg;
        let correction = (&fq * mf).cholesky()?.solve(&fg);
        Some(g.dot(&mg) - fg.dot(&correction))
    }

    /// Constrained accelerations and multipliers at the solver's state, split into the part at
    /// F = 0 and the part per newton of rod force (Q = e_0 F X'): the KKT system
    /// [M F'; F 0] [zdot; lambda] = [h + Q; −(d(F z)/dq) z] is linear in F, the solver has
    /// solved it at the present rod force (zdot, lambda1), and the part per newton reuses its
    /// factors.
    pub fn response(&mut self, solver: &mut GglSolver) -> Result<Response, Error> {
        let (n, m) = (self.dim(), self.constraints());
        let dx = self.linkage(solver.q()[BASE])?.dx;
        let mut s = std::mem::take(&mut self.scratch);
        if s.g.len() != n || s.mult.len() != m {
            s = Scratch {
                g: DVector::zeros(n),
                acc: DVector::zeros(n),
                mult: DVector::zeros(m),
            };
        }
        s.g.fill(0.0);
        s.g[BASE] = dx;
        let solved = solver.constrained_response(self, &s.g, &mut s.acc, &mut s.mult);
        // Between steps the law holds the force of the step's end.
        let f = self.law.force;
        let mut r = Response::default();
        for i in 0..n {
            r.per_newton[i] = s.acc[i];
            r.free[i] = solver.zdot()[i] - f * s.acc[i];
        }
        for k in 0..m {
            r.lambda_per_newton[k] = s.mult[k];
            r.lambda_free[k] = solver.lambda1()[k] - f * s.mult[k];
        }
        self.scratch = s;
        solved.map(|()| r).map_err(Error::from)
    }
}

impl GglSystem for ArmSystem {
    fn dim(&self) -> usize {
        self.coordinates()
    }

    fn constraints(&self) -> usize {
        1 + usize::from(self.locked_theta6.is_some())
    }

    fn mass_matrix(&mut self, q: &DVector<f64>, m: &mut DMatrix<f64>) {
        self.bar.equations.mass_matrix(q.as_slice(), m);
        m[(BASE, BASE)] += self.linkage(q[BASE]).map_or(f64::NAN, |l| l.j);
    }

    fn forces(&mut self, t: f64, q: &DVector<f64>, z: &DVector<f64>, h: &mut DVector<f64>) {
        self.bar
            .equations
            .forces(q.as_slice(), z.as_slice(), h.as_mut_slice());
        h[BASE] += match self.linkage(q[BASE]) {
            Ok(l) => self.base_force(&l, z[BASE], t),
            Err(_) => f64::NAN,
        };
    }

    /// One pass over the bar's configuration terms and one linkage pose for both.
    fn mass_and_forces(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        z: &DVector<f64>,
        m: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) {
        self.bar
            .equations
            .evaluate(q.as_slice(), z.as_slice(), m, h.as_mut_slice());
        let (j, base) = match self.linkage(q[BASE]) {
            Ok(l) => (l.j, self.base_force(&l, z[BASE], t)),
            Err(_) => (f64::NAN, f64::NAN),
        };
        m[(BASE, BASE)] += j;
        h[BASE] += base;
    }

    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        f[0] = self.bar.constraint.residual(q.as_slice());
        if let Some(theta6) = self.locked_theta6 {
            f[1] = q[BASE] - theta6;
        }
    }

    fn constraint_jacobian(&mut self, q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        let mut row = [0.0; MAX_DIM];
        let n = self.dim();
        self.bar.constraint.gradient(q.as_slice(), &mut row[..n]);
        for (j, v) in row[..n].iter().enumerate() {
            fq[(0, j)] = *v;
        }
        if self.locked_theta6.is_some() {
            fq.row_mut(1).fill(0.0);
            fq[(1, BASE)] = 1.0;
        }
    }

    fn constraint_curvature(
        &mut self,
        q: &DVector<f64>,
        z: &DVector<f64>,
        c: &mut DVector<f64>,
    ) -> bool {
        c[0] = self.bar.constraint.curvature(q.as_slice(), z.as_slice());
        if self.locked_theta6.is_some() {
            c[1] = 0.0;
        }
        true
    }

    /// For q_r the assumed mode's own frequency sqrt(K_rr / M_rr). For the angles theta6 and
    /// theta (tied by the root constraint) 1/s while the piston is free, and while it is on an
    /// end stop the frequency at which it rings there, [`ArmSystem::contact_frequency`]. So that
    /// a velocity error counts as much as the displacement error of the same energy rather than
    /// ω times more (with 1/s the angles' velocities set every step on a stop).
    fn velocity_scales(&mut self, q: &DVector<f64>, scales: &mut [f64]) {
        let (lo, hi) = self.mechanism.contact_free_range();
        let on_stop = !(lo < q[BASE] && q[BASE] < hi);
        let angles = match on_stop {
            true => self.contact_frequency.max(RIGID_VELOCITY_SCALE),
            false => RIGID_VELOCITY_SCALE,
        };
        scales[..FIRST_MODE].fill(angles);
        let c = self.bar.equations.coefficients();
        for (r, w) in scales[FIRST_MODE..].iter_mut().enumerate() {
            *w = (c.k[(r, r)] / c.m[(r, r)]).sqrt();
        }
    }

    /// One quadrature: the dissipated energy.
    fn quadratures(&self) -> usize {
        1
    }

    fn quadrature_integrands(
        &mut self,
        _t: f64,
        q: &DVector<f64>,
        z: &DVector<f64>,
        g: &mut DVector<f64>,
    ) {
        g[0] = self.dissipated_power(q.as_slice(), z.as_slice());
    }
}
