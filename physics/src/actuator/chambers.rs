//! Chamber and cushion volumes (eqs. 33-34 split at the cushions) and their pressures from
//! the first law (eqs. 29-36, polytropic exponent n), as an ODE for the stiff integrator.
//!
//! Eqs. 37-44 as printed are inconsistent (eq. 38 lacks the dead volume, eq. 44 mixes areas),
//! so the cushions are re-derived from eq. 29 for four control volumes. At each end the
//! chamber is split into the port-side volume (index `a`, connected to the valve) and the
//! annulus that the cushion traps (index `c`), in proportion to the areas they cover:
//!
//! ```text
//! cap end: V1a = A_c (X + Delta),          V1c = (A_p - A_c)(X + Delta)
//! rod end: V2a = (A_c - A_r)(L - X + Delta), V2c = (A_p - A_c)(L - X + Delta)
//! ```
//!
//! so `V1a + V1c` and `V2a + V2c` are eqs. 33 and 34. An internal orifice joins `a` and `c`:
//! the cushion needle always, the cushion check valve for flow into the trapped side, and
//! the open gap `A_p - A_c` (the annulus between spear and bore), which a C1 smoothstep over
//! [`CUSHION_TRANSITION`] closes as the spear enters the cushion bore (cap end engaged for
//! `X < cushion_length`, rod end for `X > L - cushion_length`). The model therefore always
//! has four pressures, continuous at engagement and release, and the two of one chamber are
//! equal (up to the small drop across the open gap) while its cushion is not engaged.
//!
//! First law per volume (eq. 29 with eqs. 30-32; the paper's eqs. 35-36 with k -> n):
//! `dp/dt = n/V (R T0 mdot_in - p dV/dt)`; like the paper, every flow carries the enthalpy
//! `cp T0` (exact for n = 1, the isothermal case of assumption A4).

use super::flow::FlowFunction;
use super::smooth::smoothstep;
use super::types::Parameters;
use super::valve::{check_valve_area, port_flows};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use solvers::StiffOde;
use std::f64::consts::FRAC_PI_4;

/// Length over which the open gap closes as a cushion engages, m (assumed: 1 mm of spear
/// entry, the chamfer of a typical cushion spear).
pub const CUSHION_TRANSITION: f64 = 1e-3;
/// Smallest gas column behind the piston, m: keeps volumes positive if the piston input
/// leaves the stroke by the whole dead length (0.1 mm, far below any realistic dead length).
pub const MIN_GAS_LENGTH: f64 = 1e-4;

/// Index of a pressure in the state vector and of its mass in the quadratures.
pub const P1A: usize = 0;
pub const P1C: usize = 1;
pub const P2A: usize = 2;
pub const P2C: usize = 3;
/// Indices of the supply and exhaust masses in the quadratures.
pub const SUPPLY: usize = 4;
pub const EXHAUST: usize = 5;
/// Number of pressures (stiff states) and of quadratures (4 masses, supply, exhaust).
pub const STATES: usize = 4;
pub const QUADRATURES: usize = 6;

/// Areas derived from the diameters, m^2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Piston area A_p.
    pub a_p: f64,
    /// Rod area A_r.
    pub a_r: f64,
    /// Cushion spear/bore area A_c.
    pub a_c: f64,
    /// Open-gap area between trapped annulus and port side when not engaged: A_p - A_c.
    pub a_gap: f64,
    stroke: f64,
    dead_length: f64,
    cushion_length: f64,
}

impl Geometry {
    pub fn new(p: &Parameters) -> Self {
        let a_p = FRAC_PI_4 * p.cylinder.bore * p.cylinder.bore;
        let a_c = FRAC_PI_4 * p.cushion.diameter * p.cushion.diameter;
        Self {
            a_p,
            a_r: FRAC_PI_4 * p.cylinder.rod_diameter * p.cylinder.rod_diameter,
            a_c,
            a_gap: a_p - a_c,
            stroke: p.cylinder.stroke,
            dead_length: p.cylinder.dead_length,
            cushion_length: p.cushion.length,
        }
    }

    /// The areas the four volumes cover on the piston faces, in state order (the rod-side
    /// ones positive too).
    pub fn face_areas(&self) -> [f64; STATES] {
        [
            self.a_c,
            self.a_p - self.a_c,
            self.a_c - self.a_r,
            self.a_p - self.a_c,
        ]
    }

    /// Gas column lengths at both ends and their derivatives with respect to X.
    fn lengths(&self, x: f64) -> [(f64, f64); 2] {
        let column = |l: f64, dl: f64| {
            if l > MIN_GAS_LENGTH {
                (l, dl)
            } else {
                (MIN_GAS_LENGTH, 0.0)
            }
        };
        [
            column(x + self.dead_length, 1.0),
            column(self.stroke - x + self.dead_length, -1.0),
        ]
    }

    /// Volumes (m^3) and their rates (m^3/s) at position `x` and velocity `v`.
    pub fn volumes(&self, x: f64, v: f64) -> ([f64; STATES], [f64; STATES]) {
        let [(l1, d1), (l2, d2)] = self.lengths(x);
        let a = self.face_areas();
        (
            [a[0] * l1, a[1] * l1, a[2] * l2, a[3] * l2],
            [a[0] * d1 * v, a[1] * d1 * v, a[2] * d2 * v, a[3] * d2 * v],
        )
    }

    /// Opening (0..1) of the gap at the cap end and at the rod end.
    pub fn gap_openings(&self, x: f64) -> [f64; 2] {
        let lc = self.cushion_length;
        [
            smoothstep((x - lc) / CUSHION_TRANSITION),
            smoothstep((self.stroke - lc - x) / CUSHION_TRANSITION),
        ]
    }
}

/// Flow from the port side (pressure `pa`) into the trapped side (`pc`) of one cushion:
/// needle and open gap both ways, plus the cushion check valve (area `valve_effective_area`)
/// into the trapped side.
fn cushion_flow(
    params: &Parameters,
    geom: &Geometry,
    flow: &FlowFunction,
    pa: f64,
    pc: f64,
    opening: f64,
) -> f64 {
    let always = params.cushion.effective_area + opening * geom.a_gap;
    let area = check_valve_area(always + params.valve.effective_area, always, pa, pc);
    flow.mass_flow(area, pa, pc)
}

/// The four pressures as a stiff ODE over one step with the valve command held and the
/// piston moving at constant acceleration, `X(t) = x0 + v t + a t²/2` (a = 0 unless the
/// master interpolates the piston's inputs). The quadratures are the four masses (net
/// inflow) and the supply and exhaust masses, whose sums balance exactly.
pub struct ChamberOde<'a> {
    pub params: &'a Parameters,
    pub geom: &'a Geometry,
    pub flow: &'a FlowFunction,
    pub command: f64,
    pub x0: f64,
    pub v: f64,
    pub a: f64,
}

impl ChamberOde<'_> {
    /// Net mass inflow of every volume and the valve's supply and exhaust flows, kg/s.
    pub fn mass_flows(&self, x: f64, p: &[f64; STATES]) -> [f64; QUADRATURES] {
        let ports = port_flows(self.params, self.flow, self.command, p[P1A], p[P2A]);
        let [s1, s2] = self.geom.gap_openings(x);
        let c1 = cushion_flow(self.params, self.geom, self.flow, p[P1A], p[P1C], s1);
        let c2 = cushion_flow(self.params, self.geom, self.flow, p[P2A], p[P2C], s2);
        [
            ports.port1 - c1,
            c1,
            ports.port2 - c2,
            c2,
            ports.supply,
            ports.exhaust,
        ]
    }
}

impl StiffOde<STATES, QUADRATURES> for ChamberOde<'_> {
    fn rhs(
        &self,
        t: f64,
        y: &SVector<f64, STATES>,
        dy: &mut SVector<f64, STATES>,
        dq: &mut SVector<f64, QUADRATURES>,
    ) {
        let x = self.x0 + t * (self.v + 0.5 * self.a * t);
        let (vol, rate) = self.geom.volumes(x, self.v + self.a * t);
        let p: [f64; STATES] = (*y).into();
        let flows = self.mass_flows(x, &p);
        let n = self.params.gas.polytropic_exponent;
        let rt = self.params.gas.r * self.params.gas.temperature;
        for i in 0..STATES {
            dy[i] = n / vol[i] * (rt * flows[i] - p[i] * rate[i]);
        }
        *dq = SVector::from(flows);
    }

    fn admissible(&self, y: &SVector<f64, STATES>) -> bool {
        y.iter().all(|p| p.is_finite() && *p > 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn split_volumes_sum_to_eqs_33_34() {
        let p = Parameters::default();
        let g = Geometry::new(&p);
        let (a_p, a_r) = (
            FRAC_PI_4 * p.cylinder.bore.powi(2),
            FRAC_PI_4 * p.cylinder.rod_diameter.powi(2),
        );
        for x in [0.0, 0.01, 0.05, 0.1] {
            let (v, r) = g.volumes(x, 0.3);
            assert_relative_eq!(
                v[P1A] + v[P1C],
                a_p * (x + p.cylinder.dead_length),
                max_relative = 1e-14
            );
            assert_relative_eq!(
                v[P2A] + v[P2C],
                (a_p - a_r) * (p.cylinder.stroke - x + p.cylinder.dead_length),
                max_relative = 1e-14
            );
            assert_relative_eq!(r[P1A] + r[P1C], a_p * 0.3, max_relative = 1e-14);
            assert_relative_eq!(r[P2A] + r[P2C], -(a_p - a_r) * 0.3, max_relative = 1e-14);
        }
    }

    #[test]
    fn gaps_close_inside_the_cushions() {
        let p = Parameters::default();
        let g = Geometry::new(&p);
        assert_eq!(g.gap_openings(0.5 * p.cylinder.stroke), [1.0, 1.0]);
        assert_eq!(g.gap_openings(p.cushion.length)[0], 0.0);
        assert_eq!(g.gap_openings(p.cylinder.stroke - p.cushion.length)[1], 0.0);
        assert_eq!(
            g.gap_openings(p.cushion.length + CUSHION_TRANSITION)[0],
            1.0
        );
    }

    #[test]
    fn mass_flows_balance() {
        let p = Parameters::default();
        let g = Geometry::new(&p);
        let f = FlowFunction::new(p.gas.kappa, p.gas.r, p.gas.temperature);
        for u in [-1.0, -0.3, 0.0, 0.6] {
            let ode = ChamberOde {
                params: &p,
                geom: &g,
                flow: &f,
                command: u,
                x0: 0.01,
                v: 0.0,
                a: 0.0,
            };
            let q = ode.mass_flows(0.01, &[1.5e5, 2.9e5, 2.2e5, 1.1e5]);
            let net: f64 = q[..STATES].iter().sum();
            let scale: f64 = q.iter().map(|v| v.abs()).sum();
            assert!(
                (net - q[SUPPLY] + q[EXHAUST]).abs() <= 1e-15 * scale,
                "{q:?}"
            );
        }
    }
}
