//! The linkage as the arm's equations see it: functions of θ6 alone (piston position X and its
//! derivatives, links 2–5 reduced to θ6), evaluated by the closed-form position analysis of
//! [`super::mechanism`] or, on the working range, by an interpolation table of it.
//!
//! Why a table: every stage evaluation of the solver needs the linkage at a new θ6, and the
//! closed form (a circle intersection, half a dozen `atan2`/`sin`/`cos` and the Jacobians of four
//! links) costs more than the flexible bar's equations at 4 modes. X(θ6), J(θ6) and V(θ6) are
//! analytic on the working range (the linkage stays far from toggle, transmission angles ≥ 50°),
//! so a piecewise Chebyshev interpolant reproduces them to round-off, and its derivatives
//! X', X'', J', V' are those of the interpolant itself: the generalized force −(½ J' θ̇6² + V')
//! and the rod's virtual work F X' stay exactly consistent with the energies ½ J θ̇6², V and the
//! work F ΔX, so the energy balance is not disturbed. `new` checks the table against the closed
//! form on a grid finer than its nodes and refines it until it agrees; outside the table (beyond
//! `mechanism.strokeMargin` past an end stop) the closed form is used.

use super::mechanism::{Mechanism, Pose, Reduced};
use crate::error::Error;
use serde::{Deserialize, Serialize};
use solvers::chebyshev::{Chebyshev, Jet2};

/// The linkage at one theta6: piston kinematics and links 2–5 reduced to theta6.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Linkage {
    /// theta6 (rad) this was evaluated at.
    pub theta6: f64,
    /// X (m).
    pub x: f64,
    /// dX/dtheta6 (m/rad).
    pub dx: f64,
    /// d2X/dtheta6^2 (m/rad2).
    pub d2x: f64,
    /// J(theta6) of links 2–5 (kg.m2).
    pub j: f64,
    /// dJ/dtheta6 (kg.m2/rad).
    pub dj: f64,
    /// Gravity potential V of links 2–5 (J).
    pub v: f64,
    /// dV/dtheta6 (N.m/rad).
    pub dv: f64,
}

impl Linkage {
    /// By the closed-form position analysis.
    pub fn exact(mechanism: &Mechanism, theta6: f64) -> Result<Self, Error> {
        let pose = mechanism.pose(theta6)?;
        Ok(Self::new(&pose, mechanism.reduce(&pose)))
    }

    fn new(pose: &Pose, reduced: Reduced) -> Self {
        Self {
            theta6: pose.theta6,
            x: pose.x,
            dx: pose.dx_dtheta6,
            d2x: pose.d2x_dtheta6,
            j: reduced.j,
            dj: reduced.dj_dtheta6,
            v: reduced.v,
            dv: reduced.dv_dtheta6,
        }
    }

    /// Links 2–5 reduced to theta6.
    pub fn reduced(&self) -> Reduced {
        Reduced {
            j: self.j,
            dj_dtheta6: self.dj,
            v: self.v,
            dv_dtheta6: self.dv,
        }
    }

    /// The seven quantities, in a fixed order (for comparisons).
    fn quantities(&self) -> [f64; 7] {
        [self.x, self.dx, self.d2x, self.j, self.dj, self.v, self.dv]
    }
}

/// Interpolated functions: X, J, V (with their derivatives from the interpolant).
const FUNCTIONS: usize = 3;
/// Nodes of each piece: polynomials of degree 8.
const NODES: usize = 9;
/// Pieces of the first attempt; doubled until the table agrees with the closed form.
const FIRST_PIECES: usize = 16;
/// More pieces than this are not tried: the closed form is then used everywhere.
const MAX_PIECES: usize = 64;
/// Test points per piece in the check (between and beyond the interpolation nodes).
const CHECK_POINTS: usize = 3 * NODES;
/// Largest error accepted for values, first and second derivatives, relative to each
/// quantity's largest magnitude on the range: far below the solver's tolerances. The values
/// reach round-off; differentiating a piece of degree d amplifies round-off by up to about
/// d² times the inverse half-width per derivative, which sets the other two bounds.
const AGREEMENT: [f64; 3] = [1e-12, 1e-10, 1e-8];
/// Derivative order of each entry of [`Linkage::quantities`].
const ORDER: [usize; 7] = [0, 1, 2, 0, 1, 0, 1];

/// The linkage interpolated on the working range of θ6.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkageTable(Chebyshev<NODES>);

impl LinkageTable {
    /// A table over `mechanism.theta6_range()` that agrees with the closed form, or None when
    /// no table up to `MAX_PIECES` does (the closed form then serves every θ6).
    pub fn new(mechanism: &Mechanism) -> Option<Self> {
        let mut pieces = FIRST_PIECES;
        while pieces <= MAX_PIECES {
            let table = Self::fit(mechanism, pieces).ok()?;
            if table.agrees(mechanism, pieces).ok()? {
                return Some(table);
            }
            pieces *= 2;
        }
        None
    }

    fn fit(mechanism: &Mechanism, pieces: usize) -> Result<Self, Error> {
        let fit = Chebyshev::fit(
            mechanism.theta6_range(),
            pieces,
            FUNCTIONS,
            |theta6, out| {
                let l = Linkage::exact(mechanism, theta6)?;
                out.copy_from_slice(&[l.x, l.j, l.v]);
                Ok::<(), Error>(())
            },
        )?;
        Ok(Self(fit))
    }

    /// Every quantity within its `AGREEMENT` of the closed form on an even grid over the range.
    fn agrees(&self, mechanism: &Mechanism, pieces: usize) -> Result<bool, Error> {
        let (lo, hi) = self.0.interval();
        let points = pieces * CHECK_POINTS;
        let mut worst = [0.0_f64; 7];
        let mut scale = [0.0_f64; 7];
        for i in 0..=points {
            let theta6 = (lo + (hi - lo) * i as f64 / points as f64).min(hi);
            let exact = Linkage::exact(mechanism, theta6)?.quantities();
            let table = self.linkage(theta6).map(|l| l.quantities());
            let Some(table) = table else {
                return Ok(false);
            };
            for k in 0..7 {
                worst[k] = worst[k].max((table[k] - exact[k]).abs());
                scale[k] = scale[k].max(exact[k].abs());
            }
        }
        Ok((0..7).all(|k| worst[k] <= AGREEMENT[ORDER[k]] * scale[k]))
    }

    /// The linkage at θ6, or None outside the table.
    pub fn linkage(&self, theta6: f64) -> Option<Linkage> {
        let mut out: [Jet2; FUNCTIONS] = [[0.0; 3]; FUNCTIONS];
        if !self.0.eval(theta6, &mut out) {
            return None;
        }
        let [x, j, v] = out;
        Some(Linkage {
            theta6,
            x: x[0],
            dx: x[1],
            d2x: x[2],
            j: j[0],
            dj: j[1],
            v: v[0],
            dv: v[1],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::types::Parameters;

    fn mechanism() -> Mechanism {
        let c = Parameters::default();
        Mechanism::new(c.mechanism, c.cylinder.stroke)
            .and_then(|m| m.with_gravity(c.gravity))
            .expect("default mechanism")
    }

    /// Between the nodes and over the whole range, not only on the check grid of `new`.
    #[test]
    fn the_table_reproduces_the_closed_form() {
        let m = mechanism();
        let table = LinkageTable::new(&m).expect("the default linkage is tabulated");
        let (lo, hi) = m.theta6_range();
        let (mut worst, mut scale) = ([0.0_f64; 7], [0.0_f64; 7]);
        for i in 0..=7919 {
            let theta6 = (lo + (hi - lo) * i as f64 / 7919.0).min(hi);
            let t = table.linkage(theta6).expect("inside").quantities();
            let e = Linkage::exact(&m, theta6).expect("assembles").quantities();
            for k in 0..7 {
                worst[k] = worst[k].max((t[k] - e[k]).abs());
                scale[k] = scale[k].max(e[k].abs());
            }
        }
        let relative: Vec<f64> = (0..7).map(|k| worst[k] / scale[k]).collect();
        let shown: Vec<String> = relative.iter().map(|r| format!("{r:.1e}")).collect();
        println!("largest differences X, X', X'', J, J', V, V' relative to their range: {shown:?}");
        for k in 0..7 {
            assert!(relative[k] < AGREEMENT[ORDER[k]], "{relative:?}");
        }
    }

    /// The interpolant's derivatives are its own: central differences of X, J and V.
    #[test]
    fn derivatives_are_those_of_the_interpolated_values() {
        let table = LinkageTable::new(&mechanism()).expect("tabulated");
        let h = 1e-5;
        for theta6 in [-0.4, -0.1, 0.05, 0.3] {
            let at = |t: f64| table.linkage(t).expect("inside");
            let (a, c, b) = (at(theta6 - h), at(theta6), at(theta6 + h));
            let fd = |f: fn(&Linkage) -> f64| (f(&b) - f(&a)) / (2.0 * h);
            assert!((fd(|l| l.x) - c.dx).abs() < 1e-9 * c.dx.abs());
            assert!((fd(|l| l.dx) - c.d2x).abs() < 1e-6 * c.dx.abs());
            assert!((fd(|l| l.j) - c.dj).abs() < 1e-8 * c.j.abs());
            assert!((fd(|l| l.v) - c.dv).abs() < 1e-8 * c.v.abs().max(c.dv.abs()));
        }
    }

    #[test]
    fn outside_the_working_range_there_is_no_table_value() {
        let m = mechanism();
        let table = LinkageTable::new(&m).expect("tabulated");
        let (lo, hi) = m.theta6_range();
        assert!(table.linkage(lo - 1e-6).is_none() && table.linkage(hi + 1e-6).is_none());
        assert!(table.linkage(lo).is_some() && table.linkage(hi).is_some());
    }
}
