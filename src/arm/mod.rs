//! The flexible bar and rigid base of the FlexibleArm (paper II-A to II-C).
//!
//! - [`params`]: contract parameters `arm.*`, `base.*`, `gravity`.
//! - [`modes`]: assumed modes psi_r (II-B).
//! - [`integrals`]: coefficient integrals of eqs. 9–16, once, by Gauss–Legendre quadrature.
//! - [`equations`]: M(q) zdot = h(q, z) + Q, re-derived from eqs. 1–5 (see its doc).
//! - [`constraint`]: the scalar root constraint, eq. 18.

pub mod constraint;
pub mod equations;
pub mod integrals;
pub mod locked;
pub mod modes;
pub mod params;
