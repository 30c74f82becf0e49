//! Rod force, paper eq. 46 with the ambient term the paper omits.

use super::chambers::{Geometry, STATES};

/// Pressure force on the piston and rod, N (positive extends):
/// `F_p = sum(p_i A_i, cap side) - sum(p_i A_i, rod side) - p_amb A_r`.
///
/// Eq. 46 reads `p1 A_p - p2 (A_p - A_r)`; with absolute pressures the ambient pressure on
/// the rod's outer end must be subtracted too. Each of the four volumes pushes on the face
/// area it covers (see [`Geometry::face_areas`]), so with a cushion engaged the trapped
/// pressure acts on the annulus; this is the force whose work `F_p dX` equals the gas's
/// `sum p_i dV_i`. Unengaged (equal pressures per side) it is eq. 46 with the ambient term.
pub fn pressure_force(geom: &Geometry, p: &[f64; STATES], ambient: f64) -> f64 {
    let a = geom.face_areas();
    p[0] * a[0] + p[1] * a[1] - p[2] * a[2] - p[3] * a[3] - ambient * geom.a_r
}

/// Chamber 1 pressure that holds `force` at rest against chamber 2 pressure `p2`
/// (eq. 46 with ambient term, no friction, equal pressures per side).
pub fn holding_pressure1(geom: &Geometry, force: f64, p2: f64, ambient: f64) -> f64 {
    (force + p2 * (geom.a_p - geom.a_r) + ambient * geom.a_r) / geom.a_p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::types::Parameters;
    use approx::assert_relative_eq;

    #[test]
    fn equal_pressures_give_eq_46_with_ambient_term() {
        let g = Geometry::new(&Parameters::default());
        let (p1, p2, pa) = (2.5e5, 1.7e5, 1.0e5);
        let eq46 = p1 * g.a_p - p2 * (g.a_p - g.a_r) - pa * g.a_r;
        assert_relative_eq!(
            pressure_force(&g, &[p1, p1, p2, p2], pa),
            eq46,
            max_relative = 1e-14
        );
        // All at ambient: no net force.
        assert!(pressure_force(&g, &[pa; 4], pa).abs() < 1e-9);
        let p1 = holding_pressure1(&g, 123.0, p2, pa);
        assert_relative_eq!(
            pressure_force(&g, &[p1, p1, p2, p2], pa),
            123.0,
            max_relative = 1e-12
        );
    }
}
