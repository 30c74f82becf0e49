//! Values carried with their first two derivatives with respect to θ6, the mechanism's coordinate.
//!
//! Raven's method writes every loop vector as a length times a unit vector `e(angle)`; the
//! derivatives of such a term follow from `d e(a)/da = e⊥(a)` and `d e⊥(a)/da = -e(a)`.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Unit vector at angle `a` from +X.
pub fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// `unit(a)` turned 90° counter-clockwise: its derivative with respect to `a`.
pub fn unit_perp(a: f64) -> Vector2<f64> {
    Vector2::new(-a.sin(), a.cos())
}

/// z component of the planar cross product.
pub fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The acute angle (0 … π/2) between the lines along `a` and `b`: a transmission angle.
pub fn acute_angle(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    cross(a, b).abs().atan2(a.dot(b).abs())
}

/// A scalar and its first two derivatives with respect to θ6.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Jet {
    pub value: f64,
    pub d1: f64,
    pub d2: f64,
}

impl Jet {
    /// The coordinate θ6 itself.
    pub fn coordinate(theta6: f64) -> Self {
        Self {
            value: theta6,
            d1: 1.0,
            d2: 0.0,
        }
    }

    /// The same jet plus a constant (a fixed angle between two lines of one link).
    pub fn shifted(self, offset: f64) -> Self {
        Self {
            value: self.value + offset,
            ..self
        }
    }
}

/// A point and its first two derivatives with respect to θ6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointJet {
    pub p: Vector2<f64>,
    pub d1: Vector2<f64>,
    pub d2: Vector2<f64>,
}

impl PointJet {
    /// A point that does not move (a ground pin).
    pub fn fixed(p: Vector2<f64>) -> Self {
        Self {
            p,
            d1: Vector2::zeros(),
            d2: Vector2::zeros(),
        }
    }

    /// This point plus `length · e(angle)`: a point on a link that turns by `angle`.
    pub fn offset(&self, length: f64, angle: Jet) -> Self {
        let (e, e_perp) = (unit(angle.value), unit_perp(angle.value));
        Self {
            p: self.p + length * e,
            d1: self.d1 + length * angle.d1 * e_perp,
            d2: self.d2 + length * (angle.d2 * e_perp - angle.d1 * angle.d1 * e),
        }
    }

    /// The vector from `origin` to this point.
    pub fn minus(&self, origin: &PointJet) -> Self {
        Self {
            p: self.p - origin.p,
            d1: self.d1 - origin.d1,
            d2: self.d2 - origin.d2,
        }
    }

    /// Length of this vector, with derivatives.
    pub fn norm(&self) -> Jet {
        let rho = self.p.norm();
        let u = self.p / rho;
        let along = u.dot(&self.d1);
        Jet {
            value: rho,
            d1: along,
            d2: u.dot(&self.d2) + (self.d1.norm_squared() - along * along) / rho,
        }
    }

    /// Direction angle of this vector from +X, with derivatives.
    pub fn angle(&self) -> Jet {
        let rho2 = self.p.norm_squared();
        let turn = cross(&self.p, &self.d1);
        Jet {
            value: self.p.y.atan2(self.p.x),
            d1: turn / rho2,
            d2: cross(&self.p, &self.d2) / rho2 - 2.0 * turn * self.p.dot(&self.d1) / (rho2 * rho2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-link curve with known angle laws: norm and angle derivatives against central
    /// differences.
    #[test]
    fn norm_and_angle_derivatives_match_finite_differences() {
        let curve = |t: f64| {
            let first = Jet {
                value: 0.3 + 0.7 * t + 0.2 * t * t,
                d1: 0.7 + 0.4 * t,
                d2: 0.4,
            };
            let second = Jet {
                value: -1.0 + 2.0 * t,
                d1: 2.0,
                d2: 0.0,
            };
            PointJet::fixed(Vector2::new(0.1, -0.2))
                .offset(0.3, first)
                .offset(0.05, second)
        };
        let h = 1e-4;
        for &t in &[0.0, 0.4, 1.1] {
            for f in [PointJet::norm as fn(&PointJet) -> Jet, PointJet::angle] {
                let (m, c, p) = (f(&curve(t - h)), f(&curve(t)), f(&curve(t + h)));
                let d1 = (p.value - m.value) / (2.0 * h);
                let d2 = (p.value - 2.0 * c.value + m.value) / (h * h);
                assert!((c.d1 - d1).abs() < 1e-7, "d1 {} vs {}", c.d1, d1);
                assert!((c.d2 - d2).abs() < 1e-5, "d2 {} vs {}", c.d2, d2);
            }
        }
    }
}
