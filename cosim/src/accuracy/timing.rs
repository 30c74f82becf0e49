//! The timing floor of a max-norm error: the reference against itself, shifted in time.
//!
//! At an end-stop impact the rod force changes within microseconds (the contact's stiffness,
//! and the seal friction's jump of 2 (Kc + alpha) where the rebounding piston's velocity
//! crosses zero, eq. 45). A run that is right in everything but the moment of the impact is
//! then off at the samples around it by what the reference itself differs from its own shifted
//! copy. That difference, for shifts from 1 to 100 µs, is the floor below which no
//! max-norm `rod.force` error can fall unless the run times the impact as closely.

use super::{range, reference_at};
use crate::reference::{ReferenceResults, ReferenceSample};
use crate::{Error, Scenario};
use physics::arm::types::Parameters;

/// The shifts tabulated (s).
pub const SHIFTS: [f64; 7] = [1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 5e-5, 1e-4];
/// Sampling interval of the reference inside the windows (s): the smallest shift.
const FINE: f64 = 1e-6;
/// A window starts this long before a contact begins ...
const BEFORE: f64 = 2e-3;
/// ... and ends this long after it (the rebound and the friction's reversals).
const AFTER: f64 = 1e-2;

/// The largest change of the reference's rod.force over one shift, within the impact windows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// s
    pub shift: f64,
    /// N
    pub rod_force: f64,
    /// Where the rod.force change is largest (s, the earlier of the two times).
    pub at: f64,
}

/// The times at which the reference's piston reaches an end stop (`stroke`), between two of
/// its samples (the later one).
fn contacts(reference: &ReferenceResults, stroke: f64) -> Vec<f64> {
    let inside = |s: &ReferenceSample| s.piston_position <= 0.0 || s.piston_position >= stroke;
    reference
        .samples
        .windows(2)
        .filter(|w| !inside(&w[0]) && inside(&w[1]))
        .map(|w| w[1].time)
        .collect()
}

/// Windows around each contact, within (0, `stop`], increasing and more than one sample
/// apart (so that their sample times increase).
fn windows(contacts: &[f64], stop: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for &t in contacts {
        let (a, b) = ((t - BEFORE).max(FINE), (t + AFTER).min(stop));
        match out.last_mut() {
            Some(last) if a <= last.1 + FINE => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// The fine sample times of one window.
fn grid((a, b): (f64, f64)) -> Vec<f64> {
    // Within 1e-6 of a sample index counts as on it (k FINE in floating point).
    let (first, last) = (
        (a / FINE - 1e-6).ceil() as u64,
        (b / FINE + 1e-6).floor() as u64,
    );
    (first..=last).map(|k| k as f64 * FINE).collect()
}

/// The reference of `scenario` sampled every microsecond around each end-stop contact of
/// `reference` (its grid run), and the largest change over each of [`SHIFTS`].
pub fn floor(scenario: &Scenario, reference: &ReferenceResults) -> Result<Vec<Shift>, Error> {
    let stroke = Parameters::default().cylinder.stroke;
    let grids: Vec<Vec<f64>> = windows(&contacts(reference, stroke), scenario.stop_time)
        .into_iter()
        .map(grid)
        .collect();
    let times: Vec<f64> = grids.iter().flatten().copied().collect();
    if times.is_empty() {
        return Ok(Vec::new());
    }
    let fine = reference_at(scenario, &times)?;
    // Sample 0 is t = 0; window k's samples follow in order.
    let mut parts = Vec::new();
    let mut next = 1;
    for g in &grids {
        parts.push(&fine.samples[next..next + g.len()]);
        next += g.len();
    }
    Ok(SHIFTS.iter().map(|&s| largest_change(&parts, s)).collect())
}

/// The largest change over `shift` within any one of `parts` (each sampled every `FINE`).
fn largest_change(parts: &[&[ReferenceSample]], shift: f64) -> Shift {
    let n = (shift / FINE).round() as usize;
    let mut out = Shift {
        shift,
        rod_force: 0.0,
        at: 0.0,
    };
    for part in parts {
        for (a, b) in part.iter().zip(part.iter().skip(n)) {
            let force = (b.rod_force - a.rod_force).abs();
            if force > out.rod_force {
                out.rod_force = force;
                out.at = a.time;
            }
        }
    }
    out
}

/// The markdown section of the coupling-error page.
pub fn table(rows: &[Shift], reference: &ReferenceResults) -> String {
    let force = range(reference, |s| s.rod_force);
    let mut s = format!(
        "## The timing floor

The reference against itself, shifted in time, around the end-stop impacts (from {} ms before
each contact begins to {} ms after, sampled every {} µs; `cosim::accuracy::timing`): how far
off a run is at the samples there when it is right in everything but the moment of the impact,
which it reaches that much early or late. A run that times an impact δ early or late and has a
sample where the force changes fastest is off there by the row of δ, however right the rest.

| shift | largest rod.force change (% of {force:.0} N range) | at t |
|---|---|---|
",
        BEFORE * 1e3,
        AFTER * 1e3,
        FINE * 1e6,
    );
    for r in rows {
        s += &format!(
            "| {:.0} µs | {:.1} N ({:.2} %) | {:.6} s |\n",
            r.shift * 1e6,
            r.rod_force,
            100.0 * r.rod_force / force,
            r.at
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_around_contacts_merge_when_they_overlap_and_stay_in_the_run() {
        let w = windows(&[0.001, 0.005, 0.5], 0.505);
        assert_eq!(w, vec![(FINE, 0.005 + AFTER), (0.5 - BEFORE, 0.505)]);
        // Windows less than a sample apart are one (their grids would share a time).
        let end = 0.1 + AFTER;
        let w = windows(&[0.1, end + BEFORE + 0.5 * FINE], 1.0);
        assert_eq!(w.len(), 1);
        let g = grid(w[0]);
        assert!(g.windows(2).all(|p| p[1] > p[0]));
        let g = grid((0.5 - BEFORE, 0.5 - BEFORE + 3.5 * FINE));
        assert_eq!(g.len(), 4);
        assert!((g[0] - (0.5 - BEFORE)).abs() < 1e-12);
    }
}
