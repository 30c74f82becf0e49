use crate::ggl::{GglSolver, GglSystem, Tolerances};
use nalgebra::{DMatrix, DVector};

/// The linked springs of `LinkedSprings` with a third mass on a very stiff spring to mass 2
/// (stiff frequency ~1e5 rad/s, against ~10 rad/s of the slow mode).
struct StiffTrio {
    m: [f64; 3],
    k1: f64,
    k2: f64,
    ks: f64,
    d: f64,
}

impl StiffTrio {
    fn energy(&self, q: &DVector<f64>, z: &DVector<f64>) -> f64 {
        let kin: f64 = (0..3).map(|i| 0.5 * self.m[i] * z[i] * z[i]).sum();
        kin + 0.5
            * (self.k1 * q[0] * q[0] + self.k2 * q[1] * q[1] + self.ks * (q[2] - q[1]).powi(2))
    }
    fn stiff_omega(&self) -> f64 {
        (self.ks * (1.0 / self.m[2] + 1.0 / (self.m[0] + self.m[1]))).sqrt()
    }
    fn slow_omega(&self) -> f64 {
        ((self.k1 + self.k2) / self.m.iter().sum::<f64>()).sqrt()
    }
}

impl GglSystem for StiffTrio {
    fn dim(&self) -> usize {
        3
    }
    fn constraints(&self) -> usize {
        1
    }
    fn mass_matrix(&mut self, _q: &DVector<f64>, m: &mut DMatrix<f64>) {
        m.fill(0.0);
        for i in 0..3 {
            m[(i, i)] = self.m[i];
        }
    }
    fn forces(&mut self, _t: f64, q: &DVector<f64>, _z: &DVector<f64>, h: &mut DVector<f64>) {
        let spring = self.ks * (q[2] - q[1]);
        h[0] = -self.k1 * q[0];
        h[1] = -self.k2 * q[1] + spring;
        h[2] = -spring;
    }
    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        f[0] = q[0] - q[1] - self.d;
    }
    fn constraint_jacobian(&mut self, _q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        fq.fill(0.0);
        fq[(0, 0)] = 1.0;
        fq[(0, 1)] = -1.0;
    }
}

#[test]
fn stiff_spring_stays_stable_with_large_steps() {
    let mut sys = StiffTrio {
        m: [1.0, 3.0, 0.5],
        k1: 40.0,
        k2: 24.0,
        ks: 5e9,
        d: 0.2,
    };
    let amp = 0.1;
    let x1e = sys.k2 * sys.d / (sys.k1 + sys.k2);
    let q0 = DVector::from_vec(vec![x1e + amp, x1e + amp - sys.d, x1e + amp - sys.d]);
    let tol = Tolerances {
        rtol: 1e-6,
        atol: 1e-6,
    };
    let mut s = GglSolver::new(&mut sys, 0.0, q0, DVector::zeros(3), tol).expect("start");
    let e0 = sys.energy(s.q(), s.z());
    // Quasi-static stretch that accelerates mass 3 with the slow mode: m3 ω² amp / ks.
    let quasi_static = sys.m[2] * sys.slow_omega().powi(2) * amp / sys.ks;
    let (dt, calls) = (1e-3, 2000);
    let (mut worst_slow, mut worst_stretch) = (0.0f64, 0.0f64);
    for k in 1..=calls {
        let t = k as f64 * dt;
        s.advance_to(&mut sys, t).expect("step");
        let (q, z) = (s.q(), s.z());
        assert!(
            sys.energy(q, z) <= e0 * (1.0 + 1e-9),
            "energy grew at t = {t}"
        );
        worst_stretch = worst_stretch.max((q[2] - q[1]).abs());
        worst_slow = worst_slow.max((q[0] - x1e - amp * (sys.slow_omega() * t).cos()).abs());
    }
    let mean_h = calls as f64 * dt / s.stats().steps as f64;
    println!(
        "stiff: ω_s h = {:.0}, worst slow error {worst_slow:e}, worst stretch {worst_stretch:e}, {:?}",
        sys.stiff_omega() * mean_h,
        s.stats()
    );
    assert!(
        sys.stiff_omega() * mean_h > 20.0,
        "steps resolve the stiff mode: mean h {mean_h}"
    );
    // An excited or amplified stiff mode would stretch the spring beyond the quasi-static value.
    assert!(
        worst_stretch <= 2.0 * quasi_static,
        "stiff spring stretched to {worst_stretch:e}"
    );
    // Slow mode against the rigid limit (its stiff correction is O(ω²/ω_s²) ~ 1e-8).
    assert!(worst_slow < 1e-5, "slow mode error {worst_slow}");
}
