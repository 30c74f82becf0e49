//! Equations of motion of the rigid base and the flexible bar, M(q) zdot = h(q, z) + Q
//! (paper eqs. 6–8 and 20), re-derived with Lagrange's equations from eqs. 1–5.
//!
//! Coordinates q = (theta6, theta, q_1..q_n), z = qdot. An arm point is at
//! r_p = r0 e(theta6) + (x + u) e(theta) + v e(theta + 90°), e(a) = (cos a, sin a), with
//! v = sum psi_r q_r (eq. 2) and the foreshortening u = -1/2 sum q_r q_s int_0^x psi_r' psi_s'.
//! Gravity acts along −Y; the base's mass centre is at r6G e(theta6).
//!
//! Truncation: T and V keep every term up to second order in (q, qdot), counting theta,
//! theta6 and their rates as order zero, exactly the terms that the integrals 9–16 describe.
//! With phi = theta − theta6, A = mu L^2 r0 / 2 − q'Jq / 2, B = b'q, N = M − H,
//! w6 = theta6dot, w = thetadot:
//!
//! ```text
//! T = 1/2 (I6 + mu L r0^2) w6^2 + (A cos phi − B sin phi) w6 w + w6 (b cos phi − Jq sin phi)'qdot
//!     + 1/2 (I0 + q'Nq) w^2 + w a'qdot + 1/2 qdot'M qdot
//! V = 1/2 q'Kq + (mu L r0 + m6 r6G) g0 sin theta6 + (mu g0 L^2/2 − q'Gq/2) sin theta
//!     + g'q cos theta
//! ```
//!
//! The equations follow from this T and V exactly (checked against `derivation/arm_lagrange.py`),
//! so with Q = 0 and no damping T + V is conserved exactly by the continuous equations. With
//! S = A sin phi + B cos phi and W = b sin phi + Jq cos phi, the velocity terms c = −h_vel are
//!
//! ```text
//! c_theta6 = −w^2 S − 2 w W'qdot − qdot'J qdot sin phi
//! c_theta  = w6^2 S + 2 w q'N qdot
//! c_q      = w6^2 W − w^2 N q
//! ```
//!
//! Where this differs from the printed eqs. 6–8, and why:
//! - Eq. 6 multiplies the coupling terms 1/2 (mu L^2 r0 − q'Jq) cos phi and −b'q sin phi by
//!   theta6ddot; they belong to thetaddot (the off-diagonal mass term, symmetric with eq. 7).
//!   Its velocity terms carry theta6dot where the arm's own rate thetadot belongs (the base feels
//!   the arm's centripetal force, w^2 S), and the mass coupling −(Jq)' qddot sin phi is missing.
//! - Eq. 7's q'(M − H) qdot theta6ddot is a slip for the inertia term q'(M − H) q thetaddot; the
//!   −q'J qdot theta6dot cos phi term cancels exactly in a consistent derivation.
//! - Eq. 8's J q theta6dot thetadot cos phi is J q theta6dot^2 cos phi, and the coupling
//!   −Jq theta6ddot sin phi is missing.
//! - Gravity: with angles from +X (the contract) the generalised forces are
//!   −(mu L r0 + m6 r6G) g0 cos theta6, −(mu g0 L^2/2 − q'Gq/2) cos theta + g'q sin theta and
//!   G q sin theta − g cos theta; the printed sin/cos pairs correspond to angles from the vertical.
//! - The rod force of eq. 6 enters through the caller's Q (the mechanism maps it onto theta6).
//!
//! Damping: −C qdot on the modal equations, C = M_red Phi diag(2 zeta omega_k) Phi' M_red with
//! the locked-base modes (see [`super::locked`]), so every locked-base mode has damping ratio
//! `arm.dampingRatio`; it dissipates qdot'C qdot.

use super::integrals::Coefficients;
use super::params::MAX_MODES;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Index of theta6 in q and z.
pub const BASE: usize = 0;
/// Index of theta in q and z.
pub const FRAME: usize = 1;
/// Index of q_1 in q and z.
pub const FIRST_MODE: usize = 2;

/// Rigid base (link 6) data that enters the equations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseInertia {
    /// I6 about the pivot (kg.m2).
    pub inertia: f64,
    /// m6 (kg).
    pub mass: f64,
    /// r6G (m), along theta6.
    pub center_of_mass: f64,
}

/// M(q), h(q, z) and the energies, from precomputed coefficients; no allocation per call.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ArmEquations {
    c: Coefficients,
    base: BaseInertia,
    /// M − H of eqs. 11 and 12.
    n_mat: DMatrix<f64>,
    /// Modal damping matrix C (n x n).
    damping: DMatrix<f64>,
}

/// Configuration-dependent quantities shared by M and h (fixed-size, on the stack).
struct Terms {
    sin_phi: f64,
    cos_phi: f64,
    /// A = mu L^2 r0 / 2 − q'Jq / 2
    a: f64,
    /// B = b'q
    b: f64,
    /// q'(M − H)q
    qnq: f64,
    jq: [f64; MAX_MODES],
    nq: [f64; MAX_MODES],
}

impl ArmEquations {
    /// Builds the equations; `damping` is the n x n matrix C (zeros for none).
    pub fn new(c: Coefficients, base: BaseInertia, damping: DMatrix<f64>) -> Self {
        let n_mat = &c.m - &c.h;
        Self {
            c,
            base,
            n_mat,
            damping,
        }
    }

    /// Number of modes n.
    pub fn modes(&self) -> usize {
        self.c.modes()
    }

    /// Number of coordinates n + 2.
    pub fn dim(&self) -> usize {
        self.modes() + FIRST_MODE
    }

    /// The coefficients the equations were built from.
    pub fn coefficients(&self) -> &Coefficients {
        &self.c
    }

    fn terms(&self, q: &[f64]) -> Terms {
        let n = self.modes();
        let e = &q[FIRST_MODE..FIRST_MODE + n];
        let (sin_phi, cos_phi) = (q[FRAME] - q[BASE]).sin_cos();
        let mut jq = [0.0; MAX_MODES];
        let mut nq = [0.0; MAX_MODES];
        for r in 0..n {
            for (s, es) in e.iter().enumerate() {
                jq[r] += self.c.j[(r, s)] * es;
                nq[r] += self.n_mat[(r, s)] * es;
            }
        }
        let qjq: f64 = (0..n).map(|r| e[r] * jq[r]).sum();
        Terms {
            sin_phi,
            cos_phi,
            a: self.first_moment() * self.c.r0 - 0.5 * qjq,
            b: (0..n).map(|r| self.c.b[r] * e[r]).sum(),
            qnq: (0..n).map(|r| e[r] * nq[r]).sum(),
            jq,
            nq,
        }
    }

    /// mu L^2 / 2, the rigid arm's first mass moment about its root.
    fn first_moment(&self) -> f64 {
        0.5 * self.c.mu * self.c.length * self.c.length
    }

    /// mu L r0 + m6 r6G: the first mass moment about the pivot that rotates with theta6.
    fn base_moment(&self) -> f64 {
        self.c.mu * self.c.length * self.c.r0 + self.base.mass * self.base.center_of_mass
    }

    /// Fills the (n+2) x (n+2) mass matrix M(q) (eq. 20).
    pub fn mass_matrix(&self, q: &[f64], out: &mut DMatrix<f64>) {
        let t = self.terms(q);
        self.fill_mass(&t, out);
    }

    fn fill_mass(&self, t: &Terms, out: &mut DMatrix<f64>) {
        let n = self.modes();
        let c = &self.c;
        out[(BASE, BASE)] = self.base.inertia + c.mu * c.length * c.r0 * c.r0;
        let m01 = t.a * t.cos_phi - t.b * t.sin_phi;
        out[(BASE, FRAME)] = m01;
        out[(FRAME, BASE)] = m01;
        out[(FRAME, FRAME)] = c.i0 + t.qnq;
        for r in 0..n {
            let p = c.b[r] * t.cos_phi - t.jq[r] * t.sin_phi;
            out[(BASE, FIRST_MODE + r)] = p;
            out[(FIRST_MODE + r, BASE)] = p;
            out[(FRAME, FIRST_MODE + r)] = c.a[r];
            out[(FIRST_MODE + r, FRAME)] = c.a[r];
            for s in 0..n {
                out[(FIRST_MODE + r, FIRST_MODE + s)] = c.m[(r, s)];
            }
        }
    }

    /// Fills h(q, z) of eq. 20 without the caller's Q: velocity terms, elastic, gravity, damping.
    pub fn forces(&self, q: &[f64], z: &[f64], out: &mut [f64]) {
        let t = self.terms(q);
        self.fill_forces(&t, q, z, out);
    }

    /// M(q) and h(q, z) together, sharing the configuration terms.
    pub fn evaluate(&self, q: &[f64], z: &[f64], mass: &mut DMatrix<f64>, h: &mut [f64]) {
        let t = self.terms(q);
        self.fill_mass(&t, mass);
        self.fill_forces(&t, q, z, h);
    }

    fn fill_forces(&self, t: &Terms, q: &[f64], z: &[f64], out: &mut [f64]) {
        let n = self.modes();
        let c = &self.c;
        let (w6, w) = (z[BASE], z[FRAME]);
        let ed = &z[FIRST_MODE..FIRST_MODE + n];
        let s_term = t.a * t.sin_phi + t.b * t.cos_phi;
        let (mut w_qd, mut qd_j_qd, mut q_n_qd) = (0.0, 0.0, 0.0);
        for r in 0..n {
            let wr = c.b[r] * t.sin_phi + t.jq[r] * t.cos_phi;
            w_qd += wr * ed[r];
            q_n_qd += t.nq[r] * ed[r];
            let jqd_r: f64 = (0..n).map(|s| c.j[(r, s)] * ed[s]).sum();
            qd_j_qd += ed[r] * jqd_r;
            out[FIRST_MODE + r] = -(w6 * w6 * wr - w * w * t.nq[r]);
        }
        out[BASE] = w * w * s_term + 2.0 * w * w_qd + qd_j_qd * t.sin_phi;
        out[FRAME] = -(w6 * w6 * s_term + 2.0 * w * q_n_qd);
        self.add_negative_potential_gradient(q, out);
        for r in 0..n {
            let damping: f64 = (0..n).map(|s| self.damping[(r, s)] * ed[s]).sum();
            out[FIRST_MODE + r] -= damping;
        }
    }

    /// Adds −dV/dq to `out`: dV/dq_r = (K q)_r − (G q)_r sin theta + g_r cos theta, and so on.
    fn add_negative_potential_gradient(&self, q: &[f64], out: &mut [f64]) {
        let n = self.modes();
        let c = &self.c;
        let e = &q[FIRST_MODE..FIRST_MODE + n];
        let (sin_t, cos_t) = q[FRAME].sin_cos();
        let mut qgq = 0.0;
        let mut gq = 0.0;
        for r in 0..n {
            let (mut kq, mut gmq) = (0.0, 0.0);
            for (s, es) in e.iter().enumerate() {
                kq += c.k[(r, s)] * es;
                gmq += c.g_mat[(r, s)] * es;
            }
            qgq += e[r] * gmq;
            gq += c.g_vec[r] * e[r];
            out[FIRST_MODE + r] -= kq - gmq * sin_t + c.g_vec[r] * cos_t;
        }
        let rigid = c.g0 * self.first_moment() - 0.5 * qgq;
        out[FRAME] -= rigid * cos_t - gq * sin_t;
        out[BASE] -= self.base_moment() * c.g0 * q[BASE].cos();
    }

    /// The gradient dV/dq of the potential energy (elastic plus gravity), length n + 2.
    pub fn potential_gradient(&self, q: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        self.add_negative_potential_gradient(q, out);
        out.iter_mut().for_each(|o| *o = -*o);
    }

    /// Kinetic energy 1/2 z'M(q)z of the arm (translation, eq. 3) and the base (J).
    pub fn kinetic_energy(&self, q: &[f64], z: &[f64]) -> f64 {
        let t = self.terms(q);
        let n = self.modes();
        let c = &self.c;
        let (w6, w) = (z[BASE], z[FRAME]);
        let ed = &z[FIRST_MODE..FIRST_MODE + n];
        let mut sum = (self.base.inertia + c.mu * c.length * c.r0 * c.r0) * w6 * w6
            + 2.0 * (t.a * t.cos_phi - t.b * t.sin_phi) * w6 * w
            + (c.i0 + t.qnq) * w * w;
        for r in 0..n {
            let p = c.b[r] * t.cos_phi - t.jq[r] * t.sin_phi;
            sum += 2.0 * (w6 * p + w * c.a[r]) * ed[r];
            sum += ed[r] * (0..n).map(|s| c.m[(r, s)] * ed[s]).sum::<f64>();
        }
        0.5 * sum
    }

    /// Potential energy (J): elastic (eq. 4) plus gravity of arm and base, zero at Y = 0.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let n = self.modes();
        let c = &self.c;
        let e = &q[FIRST_MODE..FIRST_MODE + n];
        let (sin_t, cos_t) = q[FRAME].sin_cos();
        let (mut elastic, mut qgq, mut gq) = (0.0, 0.0, 0.0);
        for r in 0..n {
            gq += c.g_vec[r] * e[r];
            for s in 0..n {
                elastic += 0.5 * e[r] * c.k[(r, s)] * e[s];
                qgq += e[r] * c.g_mat[(r, s)] * e[s];
            }
        }
        let rigid = c.g0 * self.first_moment() - 0.5 * qgq;
        elastic + self.base_moment() * c.g0 * q[BASE].sin() + rigid * sin_t + gq * cos_t
    }

    /// Power dissipated by the modal damping, qdot'C qdot (W).
    pub fn dissipated_power(&self, z: &[f64]) -> f64 {
        let n = self.modes();
        let ed = &z[FIRST_MODE..FIRST_MODE + n];
        (0..n)
            .map(|r| ed[r] * (0..n).map(|s| self.damping[(r, s)] * ed[s]).sum::<f64>())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::super::modes::AssumedModes;
    use super::super::types::ModeFamily;
    use super::*;
    use nalgebra::DVector;
    use serde_json::Value;

    const FIXTURE: &str = include_str!("../../tests/fixtures/arm_equations.json");

    fn vector(v: &Value) -> Vec<f64> {
        v.as_array()
            .expect("array")
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect()
    }

    fn matrix(v: &Value) -> DMatrix<f64> {
        let rows: Vec<Vec<f64>> = v.as_array().expect("array").iter().map(vector).collect();
        DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    }

    fn from_fixture(case: &Value) -> ArmEquations {
        let f = |k: &str| case[k].as_f64().expect(k);
        let b = vector(&case["b"]);
        let mut c = Coefficients::zero(b.len(), f("mu"), f("length"), f("r0"), f("g0"));
        c.i0 = f("i0");
        c.b = DVector::from_vec(b);
        c.a = DVector::from_vec(vector(&case["a"]));
        c.g_vec = DVector::from_vec(vector(&case["g_vec"]));
        c.j = matrix(&case["j"]);
        c.m = matrix(&case["m"]);
        c.h = matrix(&case["h_mat"]);
        c.g_mat = matrix(&case["g_mat"]);
        c.k = matrix(&case["k"]);
        let base = BaseInertia {
            inertia: f("base_inertia"),
            mass: f("base_mass"),
            center_of_mass: f("base_center_of_mass"),
        };
        ArmEquations::new(c, base, matrix(&case["damping"]))
    }

    /// M, h, T and V agree with the sympy derivation (derivation/arm_lagrange.py).
    #[test]
    fn matches_sympy_fixture() {
        let fixture: Value = serde_json::from_str(FIXTURE).expect("fixture parses");
        let cases = fixture["cases"].as_array().expect("cases");
        assert!(!cases.is_empty());
        for case in cases {
            let eq = from_fixture(case);
            let (q, z) = (vector(&case["q"]), vector(&case["z"]));
            let dim = eq.dim();
            let mut m = DMatrix::zeros(dim, dim);
            let mut h = vec![0.0; dim];
            eq.evaluate(&q, &z, &mut m, &mut h);
            let m_ref = matrix(&case["mass_matrix"]);
            let h_ref = vector(&case["h"]);
            let m_scale = m_ref.amax();
            let h_scale = h_ref.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
            for i in 0..dim {
                assert!(
                    (h[i] - h_ref[i]).abs() < 1e-10 * h_scale,
                    "h[{i}] {} vs {}",
                    h[i],
                    h_ref[i]
                );
                for j in 0..dim {
                    let (a, b) = (m[(i, j)], m_ref[(i, j)]);
                    assert!((a - b).abs() < 1e-10 * m_scale, "M[{i}{j}] {a} vs {b}");
                }
            }
            let t_ref = case["kinetic"].as_f64().expect("kinetic");
            let v_ref = case["potential"].as_f64().expect("potential");
            assert!((eq.kinetic_energy(&q, &z) - t_ref).abs() < 1e-10 * t_ref.abs());
            assert!((eq.potential_energy(&q) - v_ref).abs() < 1e-10 * v_ref.abs().max(1.0));
        }
    }

    fn physical(n: usize, zeta_matrix: f64) -> ArmEquations {
        let (mu, ei, l, r0, g0) = (0.2694, 43.76, 1.5, 0.12, 9.81);
        let modes = AssumedModes::new(ModeFamily::Clamped, n, l);
        let c = Coefficients::compute(&modes, mu, ei, l, r0, g0);
        let base = BaseInertia {
            inertia: 2e-3,
            mass: 0.4,
            center_of_mass: 0.06,
        };
        let damping = DMatrix::from_fn(n, n, |i, j| if i == j { zeta_matrix } else { 0.0 });
        ArmEquations::new(c, base, damping)
    }

    fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
        let q: Vec<f64> = (0..n + 2)
            .map(|i| [1.3, 0.4, 0.03, -0.01, 0.004, -0.002][i % 6])
            .collect();
        let z: Vec<f64> = (0..n + 2)
            .map(|i| [2.0, -1.5, 0.5, 0.8, -0.3, 0.2][i % 6])
            .collect();
        (q, z)
    }

    /// Along the motion M zdot = h + Q, d(T + V)/dt = z'Q − qdot'C qdot (power balance), by a
    /// central difference of the energy along the flow.
    #[test]
    fn power_balance_holds() {
        let n = 4;
        let eq = physical(n, 0.3);
        let (q, z) = state(n);
        let dim = n + 2;
        let force = [0.7, -0.2, 0.1, 0.05, -0.02, 0.01];
        let mut m = DMatrix::zeros(dim, dim);
        let mut h = vec![0.0; dim];
        eq.evaluate(&q, &z, &mut m, &mut h);
        let rhs = DVector::from_fn(dim, |i, _| h[i] + force[i]);
        let zdot = m.clone().lu().solve(&rhs).expect("regular M");
        let energy = |s: f64| {
            let qs: Vec<f64> = (0..dim).map(|i| q[i] + s * z[i]).collect();
            let zs: Vec<f64> = (0..dim).map(|i| z[i] + s * zdot[i]).collect();
            eq.kinetic_energy(&qs, &zs) + eq.potential_energy(&qs)
        };
        // Central differences with one Richardson step: error O(ds^4).
        let central = |ds: f64| (energy(ds) - energy(-ds)) / (2.0 * ds);
        let ds = 1e-4;
        let rate = (4.0 * central(ds / 2.0) - central(ds)) / 3.0;
        let work: f64 = (0..dim).map(|i| z[i] * force[i]).sum();
        let expected = work - eq.dissipated_power(&z);
        assert!(
            (rate - expected).abs() < 1e-7 * (1.0 + expected.abs()),
            "{rate} vs {expected}"
        );
    }

    /// T = 1/2 z'M z with M from mass_matrix, and potential_gradient is dV/dq (differences).
    #[test]
    fn energies_are_consistent_with_matrix_and_gradient() {
        let n = 3;
        let eq = physical(n, 0.0);
        let (q, z) = state(n);
        let dim = n + 2;
        let mut m = DMatrix::zeros(dim, dim);
        eq.mass_matrix(&q, &mut m);
        let zv = DVector::from_column_slice(&z);
        let t = 0.5 * zv.dot(&(&m * &zv));
        assert!((t - eq.kinetic_energy(&q, &z)).abs() < 1e-13 * t);
        let mut grad = vec![0.0; dim];
        eq.potential_gradient(&q, &mut grad);
        for i in 0..dim {
            let d = 1e-6;
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += d;
            qm[i] -= d;
            let fd = (eq.potential_energy(&qp) - eq.potential_energy(&qm)) / (2.0 * d);
            assert!(
                (fd - grad[i]).abs() < 1e-6 * (1.0 + grad[i].abs()),
                "{i}: {fd} vs {}",
                grad[i]
            );
        }
    }

    /// A rigid arm at rest (q = 0) pointing along +X: the root torque is the weight's moment.
    #[test]
    fn rigid_arm_at_rest_has_weight_moment() {
        let eq = physical(2, 0.0);
        let mut h = vec![0.0; 4];
        eq.forces(&[0.0, 0.0, 0.0, 0.0], &[0.0; 4], &mut h);
        let (mu, l, g) = (0.2694, 1.5, 9.81);
        assert!((h[FRAME] + mu * g * l * l / 2.0).abs() < 1e-12);
        assert!((h[BASE] + (mu * l * 0.12 + 0.4 * 0.06) * g).abs() < 1e-12);
    }

    /// Timing, printed: evaluate M and h for 4 modes (run with --release --nocapture to measure).
    #[test]
    fn evaluation_time_is_printed() {
        let n = 4;
        let eq = physical(n, 0.1);
        let (q, z) = state(n);
        let mut m = DMatrix::zeros(n + 2, n + 2);
        let mut h = vec![0.0; n + 2];
        let reps = 20_000;
        let start = std::time::Instant::now();
        for _ in 0..reps {
            eq.evaluate(std::hint::black_box(&q), &z, &mut m, &mut h);
        }
        let per_call = start.elapsed().as_secs_f64() / reps as f64;
        println!("M and h for {n} modes: {:.0} ns per call", per_call * 1e9);
        assert!(h.iter().all(|v| v.is_finite()));
    }
}
