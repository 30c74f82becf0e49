//! The arm and the pneumatics as ONE system in GGL form, integrated by one Radau IIA solver.
//!
//! # Formulation, and why
//!
//! The GGL solver integrates `M(q) q' = M z - F' lambda2`, `M(q) z' = h(t, q, z) - F' lambda1`
//! with its constraints. Any first-order ODE `p' = g(t, q, z, p)` fits that form without
//! touching the solver: append coordinates `a` with unit mass, no constraint and no force on
//! them, and let their velocities be the states, `z_a = p`. Then `z_a' = h_a = g` is the ODE
//! itself, and `q_a' = z_a` only carries the time integral of p along (harmless, smooth, and
//! never read). The four pressures (port side and cushion annulus at each end) are such
//! velocities, scaled to bar ([`PRESSURE_UNIT`]) so the solver's common absolute tolerance
//! suits them. Every Radau stage therefore sees the arm and the gas at the same instant:
//! the pneumatics get X(theta6) and dX/dtheta6 theta6dot, the arm gets the rod force
//! F = F_p(p) - F_dv(Xdot) (eq. 46 with the ambient term, eq. 45 regularised, see
//! [`super::friction`]), and the Newton iteration couples both through the full Jacobian.
//! The alternative, a `first_order()` extension of the solver, would do the same with
//! fewer unknowns (no q_a), but lives outside this crate.
//!
//! The gas masses do not feed back (the pressures are the states, as in the actuator), so
//! they are solver quadratures: the Radau weights at the stages keep the linear balance
//! `sum of volume inflows = supply - exhaust`, which holds for every state, to round-off.

use nalgebra::{DMatrix, DVector, SVector};
use physics::actuator::chambers::{ChamberOde, Geometry, QUADRATURES, STATES};
use physics::actuator::flow::FlowFunction;
use physics::actuator::force::pressure_force;
use physics::actuator::types::Parameters as ActuatorParams;
use physics::arm::equations::BASE;
use physics::arm::system::{ArmSystem, Linkage};
use physics::force_law::ForceLaw;
use solvers::ggl::GglSystem;
use solvers::StiffOde;

/// Unit of the pressure states inside the solver, Pa (1 bar): pressures of a few bar become
/// O(1) numbers, like the arm's states in rad and m.
pub const PRESSURE_UNIT: f64 = 1e5;

/// Quadrature indices: the arm's dissipated energy (structural damping and end stops, J) ...
pub const Q_DISSIPATED: usize = 0;
/// ... the work of the rod force on the piston, ∫ F Xdot dt (J) ...
pub const Q_ROD_WORK: usize = 1;
/// ... the work of the seal friction, ∫ F_dv Xdot dt (J) ...
pub const Q_FRICTION_WORK: usize = 2;
/// ... then the net inflows of the four volumes, the supply and the exhaust mass (kg), in
/// the actuator's quadrature order (`chambers::P1A` ... `chambers::EXHAUST`).
pub const Q_MASSES: usize = 3;
/// Number of quadratures.
pub const QUADRATURE_COUNT: usize = Q_MASSES + QUADRATURES;

/// The gas side: parameters and the derived constants of the actuator model.
#[derive(Clone, Debug)]
pub struct Pneumatics {
    pub params: ActuatorParams,
    pub geom: Geometry,
    pub flow: FlowFunction,
}

impl Pneumatics {
    pub fn new(params: ActuatorParams) -> Self {
        Self {
            geom: Geometry::new(&params),
            flow: FlowFunction::new(params.gas.kappa, params.gas.r, params.gas.temperature),
            params,
        }
    }

    /// Gas mass of each volume if its pressure and volume are `p` at `x` (isothermal at the
    /// inflow temperature, as the actuator starts), kg.
    pub fn masses(&self, x: f64, p: &[f64; STATES]) -> [f64; STATES] {
        let (vol, _) = self.geom.volumes(x, 0.0);
        let rt = self.params.gas.r * self.params.gas.temperature;
        std::array::from_fn(|i| p[i] * vol[i] / rt)
    }
}

/// Everything at one point (q, z): the piston, the gas and the rod.
#[derive(Clone, Copy, Debug, Default)]
pub struct Point {
    pub linkage: Linkage,
    /// Xdot (m/s).
    pub velocity: f64,
    /// Pa, state order.
    pub pressures: [f64; STATES],
    /// F_dv (N).
    pub friction: f64,
    /// F = F_p - F_dv (N).
    pub rod_force: f64,
}

/// Arm-sized copies of the point and of what the arm returns (no allocation per call).
#[derive(Clone, Debug)]
struct Scratch {
    q: DVector<f64>,
    z: DVector<f64>,
    h: DVector<f64>,
    mass: DMatrix<f64>,
    fq: DMatrix<f64>,
}

/// Arm (bar, base, linkage, end stops) plus the four pressures; see the module documentation.
#[derive(Clone, Debug)]
pub struct CoupledSystem {
    pub arm: ArmSystem,
    pub gas: Pneumatics,
    /// Valve spool command, -1..1, held by the caller between schedule changes.
    pub command: f64,
    /// Number of arm coordinates; the pressures follow them.
    n: usize,
    scratch: Scratch,
}

impl CoupledSystem {
    pub fn new(arm: ArmSystem, gas: Pneumatics) -> Self {
        let n = arm.coordinates();
        let m = arm.constraints();
        Self {
            arm,
            gas,
            command: 0.0,
            n,
            scratch: Scratch {
                q: DVector::zeros(n),
                z: DVector::zeros(n),
                h: DVector::zeros(n),
                mass: DMatrix::zeros(n, n),
                fq: DMatrix::zeros(m, n),
            },
        }
    }

    /// Number of arm coordinates (the first entries of q and z).
    pub fn arm_coordinates(&self) -> usize {
        self.n
    }

    /// q and z of the coupled system for the arm's (q, z) and the pressures (Pa).
    pub fn state(
        &self,
        q_arm: &[f64],
        z_arm: &[f64],
        p: &[f64; STATES],
    ) -> (DVector<f64>, DVector<f64>) {
        let q = DVector::from_iterator(self.n + STATES, q_arm.iter().copied().chain([0.0; STATES]));
        let z = DVector::from_iterator(
            self.n + STATES,
            z_arm
                .iter()
                .copied()
                .chain(p.iter().map(|p| p / PRESSURE_UNIT)),
        );
        (q, z)
    }

    /// Copies the arm's part of (q, z) into the scratch and evaluates the point there.
    pub fn point(&mut self, q: &DVector<f64>, z: &DVector<f64>) -> Point {
        let n = self.n;
        self.scratch.q.copy_from(&q.rows(0, n));
        self.scratch.z.copy_from(&z.rows(0, n));
        let linkage = self.arm.linkage(q[BASE]).unwrap_or(Linkage {
            x: f64::NAN,
            dx: f64::NAN,
            ..Linkage::default()
        });
        let velocity = linkage.dx * z[BASE];
        let pressures: [f64; STATES] = std::array::from_fn(|i| z[n + i] * PRESSURE_UNIT);
        let p = &self.gas.params;
        let friction = p
            .friction
            .force_regularised(velocity, super::friction::SIGN_BAND);
        let rod_force = pressure_force(&self.gas.geom, &pressures, p.ambient.pressure) - friction;
        Point {
            linkage,
            velocity,
            pressures,
            friction,
            rod_force,
        }
    }

    /// Pressure rates (Pa/s) and mass flows (kg/s, quadrature order) at the point.
    fn gas_rates(&self, pt: &Point) -> (SVector<f64, STATES>, SVector<f64, QUADRATURES>) {
        let ode = ChamberOde {
            params: &self.gas.params,
            geom: &self.gas.geom,
            flow: &self.gas.flow,
            command: self.command,
            x0: pt.linkage.x,
            v: pt.velocity,
            a: 0.0,
        };
        let mut dp = SVector::zeros();
        let mut flows = SVector::zeros();
        ode.rhs(0.0, &SVector::from(pt.pressures), &mut dp, &mut flows);
        (dp, flows)
    }
}

impl GglSystem for CoupledSystem {
    fn dim(&self) -> usize {
        self.n + STATES
    }

    fn constraints(&self) -> usize {
        self.arm.constraints()
    }

    /// diag(M_arm(q), I): the pressure coordinates have unit mass.
    fn mass_matrix(&mut self, q: &DVector<f64>, m: &mut DMatrix<f64>) {
        let n = self.n;
        self.scratch.q.copy_from(&q.rows(0, n));
        self.arm
            .mass_matrix(&self.scratch.q, &mut self.scratch.mass);
        m.fill_with_identity();
        m.view_mut((0, 0), (n, n)).copy_from(&self.scratch.mass);
    }

    /// The arm's forces with the rod force of this point, then the pressure rates (eqs. 29-36).
    fn forces(&mut self, t: f64, q: &DVector<f64>, z: &DVector<f64>, h: &mut DVector<f64>) {
        let n = self.n;
        let pt = self.point(q, z);
        self.arm.law = ForceLaw::held(pt.rod_force);
        let s = &mut self.scratch;
        self.arm.forces(t, &s.q, &s.z, &mut s.h);
        h.rows_mut(0, n).copy_from(&s.h);
        let (dp, _) = self.gas_rates(&pt);
        for i in 0..STATES {
            h[n + i] = dp[i] / PRESSURE_UNIT;
        }
    }

    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        self.scratch.q.copy_from(&q.rows(0, self.n));
        self.arm.constraint(&self.scratch.q, f);
    }

    /// The arm's F with zero columns for the pressures.
    fn constraint_jacobian(&mut self, q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        let n = self.n;
        let s = &mut self.scratch;
        s.q.copy_from(&q.rows(0, n));
        self.arm.constraint_jacobian(&s.q, &mut s.fq);
        fq.fill(0.0);
        fq.columns_mut(0, n).copy_from(&s.fq);
    }

    fn constraint_curvature(
        &mut self,
        q: &DVector<f64>,
        z: &DVector<f64>,
        c: &mut DVector<f64>,
    ) -> bool {
        let n = self.n;
        let s = &mut self.scratch;
        s.q.copy_from(&q.rows(0, n));
        s.z.copy_from(&z.rows(0, n));
        self.arm.constraint_curvature(&s.q, &s.z, c)
    }

    fn quadratures(&self) -> usize {
        QUADRATURE_COUNT
    }

    fn quadrature_integrands(
        &mut self,
        _t: f64,
        q: &DVector<f64>,
        z: &DVector<f64>,
        g: &mut DVector<f64>,
    ) {
        let pt = self.point(q, z);
        let s = &self.scratch;
        g[Q_DISSIPATED] = self.arm.dissipated_power(s.q.as_slice(), s.z.as_slice());
        g[Q_ROD_WORK] = pt.rod_force * pt.velocity;
        g[Q_FRICTION_WORK] = pt.friction * pt.velocity;
        let (_, flows) = self.gas_rates(&pt);
        g.rows_mut(Q_MASSES, QUADRATURES).copy_from(&flows);
    }
}
