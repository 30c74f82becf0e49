//! A safe wrapper of one FMI 2.0 or 3.0 co-simulation instance: every call goes through the C
//! API ([`calls::Calls`], one implementation per version) and every status but OK and Warning
//! becomes an [`Error::Call`] carrying the FMU's last log message.

mod calls;
mod v2;
mod v3;

use super::description::FmiVersion;
use super::logger::Log;
use super::Fmu;
use crate::error::{Error, Result, Status};
use calls::{Call, Calls};
use std::ffi::{c_void, CString};

/// One instantiated FMU. Dropping it frees the instance (before its log, which the FMU may
/// still write to while freed).
pub struct Instance {
    fmu: Fmu,
    name: String,
    calls: Box<dyn Calls>,
    log: Box<Log>,
}

/// A saved FMU state (`fmi2GetFMUstate`, `fmi3GetFMUState`), freed with `Instance::free_state`.
pub struct State(*mut c_void);

impl Instance {
    /// `fmi2Instantiate` or `fmi3InstantiateCoSimulation`, by the FMU's version, named `name`.
    pub fn new(fmu: &Fmu, name: &str) -> Result<Self> {
        let log = Box::new(Log::default());
        let cname = CString::new(name).map_err(|_| Error::InstanceName {
            name: name.to_string(),
        })?;
        let (calls, function): (Option<Box<dyn Calls>>, _) = match fmu.description().fmi_version {
            FmiVersion::V2 => (
                v2::V2::new(fmu, &cname, &log).map(|c| Box::new(c) as _),
                "fmi2Instantiate",
            ),
            FmiVersion::V3 => (
                v3::V3::new(fmu, &cname, &log).map(|c| Box::new(c) as _),
                "fmi3InstantiateCoSimulation",
            ),
        };
        let Some(calls) = calls else {
            return Err(Error::Call {
                instance: name.to_string(),
                call: function.into(),
                status: Status::Null,
                log: log.last(),
            });
        };
        Ok(Instance {
            fmu: fmu.clone(),
            name: name.to_string(),
            calls,
            log,
        })
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    /// Every message the instance logged so far.
    pub fn log_messages(&self) -> Vec<String> {
        self.log.messages()
    }

    /// OK for OK and Warning, else an error naming the call (`function(args)`) and the status.
    fn check(&self, call: Call, args: impl FnOnce() -> String) -> Result<()> {
        match call.status {
            0 | 1 => Ok(()),
            code => Err(Error::Call {
                instance: self.name.clone(),
                call: format!("{}{}", call.function, args()),
                status: Status::Code {
                    prefix: self.calls.prefix(),
                    code,
                },
                log: self.log.last(),
            }),
        }
    }

    /// Start time of the experiment, without tolerance and stop time (FMI 3.0: passed on in
    /// `enter_initialization`).
    pub fn setup(&self, start: f64) -> Result<()> {
        self.check(self.calls.setup(start), String::new)
    }

    pub fn enter_initialization(&self) -> Result<()> {
        self.check(self.calls.enter_initialization(), String::new)
    }

    pub fn exit_initialization(&self) -> Result<()> {
        self.check(self.calls.exit_initialization(), String::new)
    }

    /// The value reference of a variable, an error naming the FMU when it is not declared.
    pub fn vr(&self, name: &str) -> Result<u32> {
        self.fmu
            .description()
            .variable(name)
            .map(|v| v.vr)
            .ok_or_else(|| Error::NoVariable {
                fmu: self.fmu.label().to_string(),
                name: name.to_string(),
            })
    }

    /// Reals (`fmi2GetReal`, `fmi3GetFloat64`) of several value references into `out`.
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), out.len(), "one value per reference");
        let call = self.calls.get_reals(vrs, out);
        self.check(call, || format!("({})", self.names(vrs)))
    }

    /// Reals (`fmi2SetReal`, `fmi3SetFloat64`) of several value references.
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let call = self.calls.set_reals(vrs, values);
        self.check(call, || format!("({} = {values:?})", self.names(vrs)))
    }

    /// First derivatives of outputs (`fmi2GetRealOutputDerivatives`,
    /// `fmi3GetOutputDerivatives`).
    pub fn output_rates(&self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let call = self.calls.output_rates(vrs, values);
        self.check(call, || format!("({})", self.names(vrs)))
    }

    /// First derivatives of inputs over the next step (`fmi2SetRealInputDerivatives`; FMI 3.0
    /// has none: an error).
    pub fn set_input_rates(&self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let call = self.calls.set_input_rates(vrs, values);
        self.check(call, || format!("({} = {values:?})", self.names(vrs)))
    }

    /// One real by name.
    pub fn get_real(&self, name: &str) -> Result<f64> {
        let mut v = [f64::NAN];
        let call = self.calls.get_reals(&[self.vr(name)?], &mut v);
        self.check(call, || format!("({name})"))?;
        Ok(v[0])
    }

    /// One real by name.
    pub fn set_real(&self, name: &str, value: f64) -> Result<()> {
        let call = self.calls.set_reals(&[self.vr(name)?], &[value]);
        self.check(call, || format!("({name} = {value})"))
    }

    /// An integer (also an enumeration) by name.
    pub fn set_integer(&self, name: &str, value: i32) -> Result<()> {
        let call = self.calls.set_integer(self.vr(name)?, value);
        self.check(call, || format!("({name} = {value})"))
    }

    /// A Boolean by name.
    pub fn set_boolean(&self, name: &str, value: bool) -> Result<()> {
        let call = self.calls.set_boolean(self.vr(name)?, value);
        self.check(call, || format!("({name} = {value})"))
    }

    /// One step from `t` by `h`; the master never rolls back behind `t` without a saved state.
    pub fn do_step(&self, t: f64, h: f64) -> Result<()> {
        let call = self.calls.do_step(t, h);
        self.check(call, || format!("(t = {t}, h = {h})"))
    }

    /// A new saved state, or `reuse` overwritten.
    pub fn get_state(&self, reuse: Option<State>) -> Result<State> {
        let mut p = reuse.map_or(std::ptr::null_mut(), |s| s.0);
        let call = self.calls.get_state(&mut p);
        self.check(call, String::new)?;
        Ok(State(p))
    }

    /// Back to a state saved by `get_state`.
    pub fn set_state(&self, state: &State) -> Result<()> {
        self.check(self.calls.set_state(state.0), String::new)
    }

    /// Frees a state saved by `get_state`.
    pub fn free_state(&self, state: State) -> Result<()> {
        let mut p = state.0;
        self.check(self.calls.free_state(&mut p), String::new)
    }

    /// Variable names of value references, for messages.
    fn names(&self, vrs: &[u32]) -> String {
        let vars = &self.fmu.description().variables;
        let name = |vr: &u32| {
            vars.iter()
                .find(|v| v.vr == *vr && v.kind == super::VarType::Real)
                .map_or(format!("#{vr}"), |v| v.name.clone())
        };
        vrs.iter().map(name).collect::<Vec<_>>().join(", ")
    }
}
