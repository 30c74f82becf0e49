//! The reference's time series: one sample per output time, named as the contract names the
//! FMU variables (plus the reference's own energy and mass bookkeeping).

use physics::arm::params::MAX_MODES;
use solvers::Stats;

/// Everything recorded at one output time, SI units, absolute pressures.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReferenceSample {
    pub time: f64,
    /// The valve command in force after this time.
    pub valve_command: f64,
    pub base_angle: f64,
    pub base_angular_velocity: f64,
    pub piston_position: f64,
    pub piston_velocity: f64,
    pub rod_force: f64,
    pub friction_force: f64,
    pub chamber1_pressure: f64,
    pub chamber2_pressure: f64,
    pub cushion1_pressure: f64,
    pub cushion2_pressure: f64,
    pub tip_deflection: f64,
    /// q_r of eq. 2 (m); 0 above `arm.modes`.
    pub q: [f64; MAX_MODES],
    /// All gas in the cylinder (kg): initial masses plus the integrated inflows.
    pub gas_mass: f64,
    /// Net mass drawn from the supply since t = 0 (kg).
    pub supply_mass: f64,
    /// Net mass vented since t = 0 (kg).
    pub exhaust_mass: f64,
    /// Kinetic energy of arm, base and links (J).
    pub energy_kinetic: f64,
    /// Elastic, gravitational and end-stop spring energy (J).
    pub energy_potential: f64,
    /// Energy taken out by structural damping and end stops since t = 0 (J).
    pub energy_dissipated: f64,
    /// ∫ rod.force · piston.velocity dt since t = 0 (J).
    pub rod_work: f64,
    /// ∫ friction.force · piston.velocity dt since t = 0 (J, the seals' dissipation).
    pub friction_work: f64,
}

/// Column names of [`ReferenceSample::row`], contract names where the FMUs have the quantity.
pub const COLUMNS: [&str; 21 + MAX_MODES] = [
    "time",
    "valve.command",
    "base.angle",
    "base.angularVelocity",
    "piston.position",
    "piston.velocity",
    "rod.force",
    "friction.force",
    "chamber1.pressure",
    "chamber2.pressure",
    "cushion1.pressure",
    "cushion2.pressure",
    "tip.deflection",
    "arm.q[1]",
    "arm.q[2]",
    "arm.q[3]",
    "arm.q[4]",
    "arm.q[5]",
    "arm.q[6]",
    "arm.q[7]",
    "arm.q[8]",
    "gas.mass",
    "supply.mass",
    "exhaust.mass",
    "energy.kinetic",
    "energy.potential",
    "energy.dissipated",
    "rod.work",
    "friction.work",
];

impl ReferenceSample {
    /// The values in [`COLUMNS`] order.
    pub fn row(&self) -> [f64; COLUMNS.len()] {
        let head = [
            self.time,
            self.valve_command,
            self.base_angle,
            self.base_angular_velocity,
            self.piston_position,
            self.piston_velocity,
            self.rod_force,
            self.friction_force,
            self.chamber1_pressure,
            self.chamber2_pressure,
            self.cushion1_pressure,
            self.cushion2_pressure,
            self.tip_deflection,
        ];
        let tail = [
            self.gas_mass,
            self.supply_mass,
            self.exhaust_mass,
            self.energy_kinetic,
            self.energy_potential,
            self.energy_dissipated,
            self.rod_work,
            self.friction_work,
        ];
        let mut row = [0.0; COLUMNS.len()];
        let values = head.iter().chain(&self.q).chain(&tail);
        for (slot, v) in row.iter_mut().zip(values) {
            *slot = *v;
        }
        row
    }
}

/// The result of [`super::run_reference`].
#[derive(Clone, Debug, Default)]
pub struct ReferenceResults {
    /// At t = 0 and at every output time up to and including the stop time.
    pub samples: Vec<ReferenceSample>,
    /// The solver's work counters over the run.
    pub stats: Stats,
}

impl ReferenceResults {
    /// One named series per column of [`COLUMNS`].
    pub fn columns(&self) -> Vec<(&'static str, Vec<f64>)> {
        let rows: Vec<_> = self.samples.iter().map(ReferenceSample::row).collect();
        COLUMNS
            .iter()
            .enumerate()
            .map(|(j, name)| (*name, rows.iter().map(|r| r[j]).collect()))
            .collect()
    }
}
