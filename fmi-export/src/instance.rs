//! One FMU instance in safe Rust, for FMI 2.0 and 3.0 alike: values, model, state machine, time,
//! FMU states. The C entry points (`fmi2::ffi`, `fmi3::ffi`) check pointers and call sequence,
//! then call these methods.

use crate::fmu_state::{Snapshot, SnapshotRegistry};
use crate::instance_core::{resolution, Core, Stale};
use crate::logger::Logger;
use crate::state::State;
use crate::values::Values;
use crate::variables::{Causality, SetPhase, VarType, Variable};
use crate::{Context, Error, Experiment, Model, StepError};
use std::path::PathBuf;

/// One FMU instance: the values, the model built from them, the call-sequence state, the
/// time, the logger and the FMU states it handed out.
pub struct Instance<M: Model> {
    /// The model's [`ModelInfo::marker`](crate::ModelInfo::marker): tells a corrupted or
    /// foreign `fmi2Component` (another model's instance too) from one of ours.
    magic: u64,
    pub(crate) logger: Logger,
    pub(crate) core: Core,
    model: Option<M>,
    /// The outputs before the current step or update, to restore them if it fails; the values
    /// before an `fmi2Set…` of inputs, to restore them if the model refuses them.
    saved: Values,
    outputs: Vec<u32>,
    pub(crate) snapshots: SnapshotRegistry<M>,
    /// Where the FMU's `resources/` folder is, when the importer told us.
    pub resources: Option<PathBuf>,
}

impl<M: Model> Instance<M> {
    /// A new instance at the start values, in `Instantiated`.
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> Self {
        let info = M::info();
        let values = Values::from_starts(info);
        let outputs = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.vr)
            .collect();
        Instance {
            magic: info.marker,
            logger,
            core: Core::instantiated(values.clone()),
            model: None,
            saved: values,
            outputs,
            snapshots: SnapshotRegistry::default(),
            resources,
        }
    }

    /// Whether this memory holds a live instance of this model (the marker is the GUID's).
    pub fn is_valid(&self) -> bool {
        self.magic == M::info().marker
    }

    /// Marks the memory as no longer an instance, just before it is freed.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Where the instance is in the call sequence.
    pub fn state(&self) -> State {
        self.core.state
    }

    /// The current communication point.
    pub fn time(&self) -> f64 {
        self.core.time
    }

    /// The model, once built in Initialization Mode.
    pub fn model(&self) -> Option<&M> {
        self.model.as_ref()
    }

    /// `fmi2SetupExperiment`: the start time, the tolerance and the stop time.
    pub fn setup_experiment(&mut self, experiment: Experiment) -> Result<(), Error> {
        let Experiment {
            tolerance,
            start_time,
            stop_time,
        } = experiment;
        if !start_time.is_finite() {
            return Err(Error::StartTime(start_time));
        }
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(Error::Tolerance(tol));
        }
        if let Some(stop) = stop_time.filter(|s| !(s.is_finite() && *s >= start_time)) {
            return Err(Error::StopTime {
                stop,
                start: start_time,
            });
        }
        self.core.time = start_time;
        self.core.experiment = experiment;
        Ok(())
    }

    /// Enters Initialization Mode and builds the model from the values set so far, so that a bad
    /// parameter is reported at once.
    pub fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        self.core.state = State::InitializationMode;
        self.core.stale = Stale::Everything;
        self.refresh()
    }

    /// Leaves Initialization Mode with the model up to date; on error the instance is in `Error`.
    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        self.refresh()
            .inspect_err(|_| self.core.state = State::Error)?;
        self.core.state = State::StepComplete;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) {
        self.core.state = State::Terminated;
    }

    /// Back to the state after `fmi2Instantiate`, start values restored; FMU states stay valid.
    pub fn reset(&mut self) {
        self.core = Core::instantiated(Values::from_starts(M::info()));
        self.model = None;
    }

    /// Brings the model up to date with the values set since it last ran, and checks that every
    /// output is finite. After an error the outputs of the last good point are kept, for the
    /// importer to inspect.
    fn refresh(&mut self) -> Result<(), Error> {
        if self.core.stale == Stale::Nothing
            || matches!(self.core.state, State::Instantiated | State::Error)
        {
            return Ok(());
        }
        self.saved.copy_from(&self.core.values, &self.outputs);
        let result = self.update().and_then(|()| self.check_outputs());
        if result.is_err() {
            self.core.values.copy_from(&self.saved, &self.outputs);
        }
        result?;
        self.core.stale = Stale::Nothing;
        Ok(())
    }

    fn update(&mut self) -> Result<(), Error> {
        let ctx = Context::new(
            &self.logger,
            self.resources.as_deref(),
            self.core.experiment,
            self.core.time,
        );
        if self.core.state == State::InitializationMode {
            self.model = Some(M::initialize(&mut self.core.values, &ctx)?);
            return Ok(());
        }
        let model = self.model.as_mut().ok_or(Error::NotInitialized)?;
        Ok(model.update_outputs(&mut self.core.values, &ctx)?)
    }

    fn variable(&self, vr: u32, ty: VarType) -> Result<&'static Variable, Error> {
        let v = M::info().variable(vr).ok_or(Error::UnknownReference(vr))?;
        let same = v.ty == ty || (ty == VarType::Integer && v.ty == VarType::Enumeration);
        if !same {
            return Err(Error::WrongType {
                name: v.name,
                vr,
                is: v.ty,
                not: ty,
            });
        }
        Ok(v)
    }

    /// `fmi2Get…`: the values of `vrs`, the model brought up to date first.
    pub fn get(
        &mut self,
        vrs: &[u32],
        ty: VarType,
        out: &mut dyn FnMut(usize, f64),
    ) -> Result<(), Error> {
        for &vr in vrs {
            self.variable(vr, ty)?;
        }
        self.refresh()?;
        for (i, &vr) in vrs.iter().enumerate() {
            out(i, self.core.values.get(vr));
        }
        Ok(())
    }

    /// `fmi2Set…`: all values are checked before any is stored, so a rejected call changes nothing.
    pub fn set<T: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        ty: VarType,
        convert: fn(T) -> f64,
    ) -> Result<(), Error> {
        let phase = match self.core.state {
            State::Instantiated | State::InitializationMode => SetPhase::BeforeStart,
            _ => SetPhase::Running,
        };
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = self.variable(vr, ty)?;
            if !v.settable(phase) {
                return Err(Error::NotSettable {
                    name: v.name,
                    causality: v.causality,
                    variability: v.variability,
                });
            }
            let value = convert(value);
            v.check(value)?;
            check_kind(v, value)?;
        }
        // `saved` holds outputs only; the inputs and parameters set here have other indices.
        self.saved.copy_from(&self.core.values, vrs);
        for (&vr, &value) in vrs.iter().zip(values) {
            self.core.values.set(vr, convert(value));
        }
        if vrs.is_empty() {
            return Ok(());
        }
        if phase == SetPhase::BeforeStart {
            self.core.stale = Stale::Everything;
            return Ok(());
        }
        // Inputs while running are checked by the model at once, so that a refused one is
        // refused here and the instance goes on with the inputs it had.
        if let Some(Err(e)) = self
            .model
            .as_ref()
            .map(|m| m.check_inputs(&self.core.values))
        {
            self.core.values.copy_from(&self.saved, vrs);
            return Err(e.into());
        }
        self.core.stale = self.core.stale.max_with_inputs();
        Ok(())
    }

    /// `fmi2DoStep`: any finite h > 0. A failed step leaves the outputs as they were and the
    /// instance in `Error`; a discarded one leaves it in `StepFailed` at the time the model
    /// reached, its outputs there. A step too short to integrate (`instance_core::resolution`)
    /// advances the time and holds the model, which integrates the time held with the next
    /// longer step. A step whose end lies beyond the largest double is discarded at its start.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let now = self.core.time;
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::StepSize(h));
        }
        if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(Error::StepStart { t, now });
        }
        if !(t + h).is_finite() {
            // No double holds the step's end, so no time could report it (the instance's time
            // had become infinite, and the FMU refused its own state): as a step longer than one
            // call's work, it ends at the time reached, its start, the model untouched.
            self.core.time = t;
            self.core.state = State::StepFailed;
            return Err(Error::BeyondDouble { t, h });
        }
        let held = self.core.held;
        if held + h < resolution(t - held) {
            self.core.held = held + h;
            self.core.time = t + h;
            self.core.state = State::StepComplete;
            return Ok(());
        }
        self.integrate(t, h)
    }

    /// The model's step from the time it is at, `t` less the time held, to `t + h`.
    fn integrate(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let (start, span, end) = (t - self.core.held, self.core.held + h, t + h);
        let ctx = Context::new(
            &self.logger,
            self.resources.as_deref(),
            self.core.experiment,
            start,
        );
        let model = self.model.as_mut().ok_or(Error::NotInitialized)?;
        self.saved.copy_from(&self.core.values, &self.outputs);
        let result = match model.do_step(&mut self.core.values, start, span, &ctx) {
            Ok(()) => self.check_outputs(),
            Err(StepError::Error(e)) => Err(Error::Model(e)),
            Err(discard) => Err(Error::Discarded {
                t,
                end,
                source: discard,
            }),
        };
        match result {
            Ok(()) => {
                self.finish_step(end, 0.0, State::StepComplete);
                Ok(())
            }
            Err(Error::Discarded {
                source: StepError::Discard { reached, source },
                ..
            }) => {
                // The communication point does not go back behind the one the step began at;
                // what the model did not integrate of the time held stays held.
                let time = reached.max(t);
                self.finish_step(time, time - reached, State::StepFailed);
                Err(Error::Discarded {
                    t,
                    end,
                    source: StepError::Discard {
                        reached: time,
                        source,
                    },
                })
            }
            Err(e) => {
                self.core.values.copy_from(&self.saved, &self.outputs);
                self.core.state = State::Error;
                Err(Error::StepFailed {
                    t,
                    source: Box::new(e),
                })
            }
        }
    }

    fn finish_step(&mut self, time: f64, held: f64, state: State) {
        self.core.stale = Stale::Nothing;
        self.core.time = time;
        self.core.held = held;
        self.core.state = state;
    }

    fn check_outputs(&self) -> Result<(), Error> {
        match self
            .outputs
            .iter()
            .find(|&&vr| !self.core.values.get(vr).is_finite())
        {
            Some(&vr) => Err(Error::NotFinite {
                name: M::info().variables[vr as usize].name,
                value: self.core.values.get(vr),
            }),
            None => Ok(()),
        }
    }

    /// `fmi2GetDirectionalDerivative`: dv_unknown = J · dv_known.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), Error> {
        let info = M::info();
        if !info.provides_directional_derivative {
            return Err(Error::NoDirectionalDerivatives);
        }
        for &vr in unknowns.iter().chain(knowns) {
            self.variable(vr, VarType::Real)?;
        }
        self.refresh()?;
        let model = self.model.as_ref().ok_or(Error::NotInitialized)?;
        for (i, &u) in unknowns.iter().enumerate() {
            let mut sum = 0.0;
            for (&k, &dk) in knowns.iter().zip(dv_known) {
                let partial = model.partial_derivative(&self.core.values, u, k).ok_or(
                    Error::NoPartialDerivative {
                        unknown: info.variables[u as usize].name,
                        known: info.variables[k as usize].name,
                    },
                )?;
                sum += partial * dk;
            }
            dv_unknown[i] = sum;
        }
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: every value checked before any is given to the model.
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), Error> {
        if !M::info().can_interpolate_inputs {
            return Err(Error::NoInputInterpolation);
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let v = self.variable(vr, VarType::Real)?;
            if v.causality != Causality::Input {
                return Err(Error::NotAnInput(v.name));
            }
            if order < 1 || !value.is_finite() {
                return Err(Error::InvalidInputDerivative {
                    name: v.name,
                    order,
                    value,
                });
            }
        }
        let model = self.model.as_mut().ok_or(Error::InputDerivativesTooEarly)?;
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            model.set_input_derivative(vr, order as u32, value)?;
        }
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: the `orders[i]`-th time derivative of output `vrs[i]`.
    pub fn output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), Error> {
        let max = M::info().max_output_derivative_order;
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = self.variable(vr, VarType::Real)?;
            if v.causality != Causality::Output {
                return Err(Error::NotAnOutput(v.name));
            }
            if order < 1 || order as u32 > max {
                return Err(Error::OutputDerivativeOrder {
                    name: v.name,
                    order,
                    max,
                });
            }
        }
        self.refresh()?;
        let model = self.model.as_ref().ok_or(Error::NotInitialized)?;
        for (i, (&vr, &order)) in vrs.iter().zip(orders).enumerate() {
            out[i] = model
                .output_derivative(&self.core.values, vr, order as u32)
                .ok_or(Error::NoOutputDerivative {
                    name: M::info().variables[vr as usize].name,
                    order,
                })?;
        }
        Ok(())
    }

    /// Everything the instance needs to go on from here (`fmi2GetFMUstate`).
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            core: self.core.clone(),
            model: self.model.clone(),
        }
    }

    /// Goes back to the snapshot behind `state`, one this instance handed out
    /// (`fmi2SetFMUstate`); the snapshot stays as it is, for the next rollback.
    pub fn restore(&mut self, state: *mut Snapshot<M>) -> Result<(), Error> {
        let snapshot = self.snapshots.get(state)?;
        self.core = snapshot.core.clone();
        self.model = snapshot.model.clone();
        Ok(())
    }
}

/// Integer, Boolean and Enumeration values must be what their type allows.
fn check_kind(v: &Variable, value: f64) -> Result<(), Error> {
    let ok = match v.ty {
        VarType::Real => true,
        VarType::Integer | VarType::Enumeration => value.fract() == 0.0,
        VarType::Boolean => value == 0.0 || value == 1.0,
    };
    if ok {
        Ok(())
    } else {
        Err(Error::NotOfType {
            name: v.name,
            value,
            ty: v.ty,
        })
    }
}
