//! The 3-position closed-centre proportional valve and the two free-return meter-out needle
//! valves between it and the ports (paper III-A).

use super::flow::FlowFunction;
use super::smooth::smoothstep;
use super::types::Parameters;

/// Pressure difference over which a check valve goes from closed to free, Pa. An ideal
/// check valve switches the area at zero difference, which leaves a kink (slope jump by
/// the area ratio) in the flow exactly where closed volumes settle: Newton's method stalls
/// on it. Blending the areas by a C1 smoothstep over +-50 Pa makes the flow C1 (it is
/// linear in the difference there, see [`FlowFunction`]); 50 Pa is far below the cracking
/// pressure of real check valves (~10 kPa), so the valve is still "free".
pub const CHECK_VALVE_BAND: f64 = 50.0;

/// Effective area of a path whose area is `forward` for flow from `pa` to `pb` and
/// `reverse` the other way, blended over [`CHECK_VALVE_BAND`].
pub fn check_valve_area(forward: f64, reverse: f64, pa: f64, pb: f64) -> f64 {
    let s = smoothstep(0.5 + 0.5 * (pa - pb) / CHECK_VALVE_BAND);
    reverse + s * (forward - reverse)
}

/// Cd A of two orifices in series, `1/sqrt(1/a^2 + 1/b^2)`: exact for incompressible
/// orifices (equal mass flow, pressure drops add with `dp ~ (mdot/A)^2`), an approximation
/// for compressible flow. Zero when either is closed.
pub fn series_area(a: f64, b: f64) -> f64 {
    if a <= 0.0 || b <= 0.0 {
        0.0
    } else {
        a * b / (a * a + b * b).sqrt()
    }
}

/// Mass flow into a chamber at `p_chamber` from a valve line at `p_line` through a valve
/// opening `open` and a free-return needle `needle`: inflow passes the check valve freely
/// (area `open`), outflow passes needle and valve in series. The branch follows the sign of
/// the pressure difference (blended over [`CHECK_VALVE_BAND`]); the flow is 0 at equal
/// pressures and C1 in the pressures.
pub fn meter_out_flow(
    flow: &FlowFunction,
    open: f64,
    needle: f64,
    p_line: f64,
    p_chamber: f64,
) -> f64 {
    let area = check_valve_area(open, series_area(open, needle), p_line, p_chamber);
    flow.mass_flow(area, p_line, p_chamber)
}

/// Flows at the valve, kg/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PortFlows {
    /// Into chamber 1 through port 1 (negative: out).
    pub port1: f64,
    /// Into chamber 2 through port 2.
    pub port2: f64,
    /// Drawn from the supply (negative: backflow into it).
    pub supply: f64,
    /// Vented to the atmosphere (negative: air drawn in).
    pub exhaust: f64,
}

/// Port flows for spool command `u` in [-1, 1] and port-side chamber pressures `p1`, `p2`.
///
/// `u > 0`: port 1 to supply, port 2 to exhaust, open areas `|u| valve_effective_area`;
/// `u < 0`: the reverse; `u = 0`: both blocked (closed centre).
pub fn port_flows(params: &Parameters, flow: &FlowFunction, u: f64, p1: f64, p2: f64) -> PortFlows {
    let open = u.abs() * params.valve.effective_area;
    let (ps, pa) = (params.supply.pressure, params.ambient.pressure);
    let (n1, n2) = (params.needle1.effective_area, params.needle2.effective_area);
    if u > 0.0 {
        let port1 = meter_out_flow(flow, open, n1, ps, p1);
        let port2 = meter_out_flow(flow, open, n2, pa, p2);
        PortFlows {
            port1,
            port2,
            supply: port1,
            exhaust: -port2,
        }
    } else if u < 0.0 {
        let port1 = meter_out_flow(flow, open, n1, pa, p1);
        let port2 = meter_out_flow(flow, open, n2, ps, p2);
        PortFlows {
            port1,
            port2,
            supply: port2,
            exhaust: -port1,
        }
    } else {
        PortFlows::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn setup() -> (Parameters, FlowFunction) {
        let p = Parameters::default();
        let f = FlowFunction::new(p.gas.kappa, p.gas.r, p.gas.temperature);
        (p, f)
    }

    #[test]
    fn series_area_of_a_3_4_5_triangle() {
        assert_relative_eq!(series_area(3.0, 4.0), 2.4, epsilon = 1e-15);
        assert_eq!(series_area(0.0, 4.0), 0.0);
        assert_eq!(series_area(3.0, 0.0), 0.0);
    }

    #[test]
    fn meter_out_flow_is_c1_through_zero() {
        let (p, f) = setup();
        let (open, needle, pc) = (p.valve.effective_area, p.needle1.effective_area, 2e5);
        let q = |dp: f64| meter_out_flow(&f, open, needle, pc + dp, pc);
        // One-sided slopes agree (a kink would differ by the area ratio, ~3.5).
        let d = 1e-3;
        for x in [-CHECK_VALVE_BAND, 0.0, CHECK_VALVE_BAND] {
            let (l, r) = ((q(x) - q(x - d)) / d, (q(x + d) - q(x)) / d);
            assert!(
                (l - r).abs() < 1e-2 * l.abs().max(r.abs()),
                "slope jump at {x}: {l} {r}"
            );
        }
        // Beyond the band: the free area in, the series area out.
        let dp = 2.0 * CHECK_VALVE_BAND;
        assert_eq!(q(dp), f.mass_flow(open, pc + dp, pc));
        assert_eq!(q(-dp), f.mass_flow(series_area(open, needle), pc - dp, pc));
    }

    #[test]
    fn closed_centre_blocks_both_ports() {
        let (p, f) = setup();
        assert_eq!(port_flows(&p, &f, 0.0, 1e5, 3e5), PortFlows::default());
    }

    #[test]
    fn extend_fills_1_and_vents_2_through_needle() {
        let (p, f) = setup();
        let (p1, p2) = (1.5e5, 2.5e5);
        let q = port_flows(&p, &f, 0.5, p1, p2);
        let open = 0.5 * p.valve.effective_area;
        assert_relative_eq!(
            q.port1,
            f.mass_flow(open, p.supply.pressure, p1),
            epsilon = 0.0
        );
        let out = series_area(open, p.needle2.effective_area);
        assert_relative_eq!(
            q.port2,
            -f.mass_flow(out, p2, p.ambient.pressure),
            epsilon = 0.0
        );
        assert!(q.port1 > 0.0 && q.port2 < 0.0);
        assert_eq!((q.supply, q.exhaust), (q.port1, -q.port2));
    }

    #[test]
    fn retract_mirrors_extend() {
        let (mut p, f) = setup();
        p.needle2.effective_area = p.needle1.effective_area;
        let a = port_flows(&p, &f, 0.7, 1.2e5, 2.2e5);
        let b = port_flows(&p, &f, -0.7, 2.2e5, 1.2e5);
        assert_eq!(
            (a.port1, a.port2, a.supply, a.exhaust),
            (b.port2, b.port1, b.supply, b.exhaust)
        );
    }

    #[test]
    fn backflow_into_supply_counts_negative() {
        let (p, f) = setup();
        let q = port_flows(&p, &f, 1.0, 3.5e5, 1e5);
        assert!(q.supply < 0.0 && q.port1 == q.supply);
        let out = series_area(p.valve.effective_area, p.needle1.effective_area);
        assert_relative_eq!(
            q.port1,
            -f.mass_flow(out, 3.5e5, p.supply.pressure),
            epsilon = 0.0
        );
    }

    #[test]
    fn continuous_in_pressure_and_command() {
        let (p, f) = setup();
        let ps = p.supply.pressure;
        let below = port_flows(&p, &f, 1.0, ps * (1.0 - 1e-12), 1e5).port1;
        let above = port_flows(&p, &f, 1.0, ps * (1.0 + 1e-12), 1e5).port1;
        let near = port_flows(&p, &f, 1.0, ps * (1.0 - 1e-8), 1e5).port1;
        assert!(below > 0.0 && above < 0.0 && below < 1e-3 * near && -above < 1e-3 * near);
        let tiny = port_flows(&p, &f, 1e-12, 1e5, 3e5);
        assert!(tiny.port1.abs() < 1e-12 && tiny.port2.abs() < 1e-12);
    }
}
