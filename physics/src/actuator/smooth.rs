//! The C1 blend that the cushions' gaps and the check valves switch with.

/// C1 smoothstep: 0 for `s <= 0`, 1 for `s >= 1`, `3 s^2 - 2 s^3` between.
pub fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_is_c1() {
        assert_eq!(
            (
                smoothstep(-1.0),
                smoothstep(0.0),
                smoothstep(1.0),
                smoothstep(2.0)
            ),
            (0.0, 0.0, 1.0, 1.0)
        );
        let h = 1e-7;
        for s in [0.0, 1.0] {
            let left = (smoothstep(s) - smoothstep(s - h)) / h;
            let right = (smoothstep(s + h) - smoothstep(s)) / h;
            assert!(left.abs() < 1e-6 && right.abs() < 1e-6);
        }
    }
}
