//! A safe wrapper of one FMI 2.0 co-simulation instance: every call goes through the C API and
//! every non-OK status becomes an `Error` carrying the FMU's last log message.

use super::logger::{callbacks, Log};
use super::Fmu;
use crate::error::{Error, Result};
use fmi_sys::fmi2 as sys;
use std::ffi::CString;

/// One instantiated FMU. Dropping it frees the instance.
pub struct Instance {
    fmu: Fmu,
    name: String,
    c: sys::fmi2Component,
    log: Box<Log>,
    _functions: Box<sys::fmi2CallbackFunctions>,
}

/// A saved FMU state (`fmi2GetFMUstate`), freed with `Instance::free_state`.
pub struct State(sys::fmi2FMUstate);

fn status_name(s: sys::fmi2Status) -> &'static str {
    match s {
        sys::fmi2Status_fmi2OK => "fmi2OK",
        sys::fmi2Status_fmi2Warning => "fmi2Warning",
        sys::fmi2Status_fmi2Discard => "fmi2Discard",
        sys::fmi2Status_fmi2Error => "fmi2Error",
        sys::fmi2Status_fmi2Fatal => "fmi2Fatal",
        sys::fmi2Status_fmi2Pending => "fmi2Pending",
        _ => "an unknown status",
    }
}

impl Instance {
    /// `fmi2Instantiate` as a co-simulation slave named `name`.
    pub fn new(fmu: &Fmu, name: &str) -> Result<Self> {
        let log = Box::new(Log::default());
        let functions = Box::new(callbacks(&log));
        let cstr =
            |s: &str| CString::new(s).map_err(|_| Error::Load(format!("{name}: NUL in {s:?}")));
        let (cname, guid, resources) = (
            cstr(name)?,
            cstr(&fmu.description().guid)?,
            cstr(&fmu.resources_uri())?,
        );
        // SAFETY: all strings are valid C strings; the callbacks and log are boxed and live as
        // long as the instance.
        let c = unsafe {
            fmu.binding().fmi2Instantiate(
                cname.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*functions,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err(Error::Fmu {
                instance: name.to_string(),
                call: "fmi2Instantiate".into(),
                status: "NULL".into(),
                log: log.last(),
            });
        }
        Ok(Instance {
            fmu: fmu.clone(),
            name: name.to_string(),
            c,
            log,
            _functions: functions,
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

    fn check(&self, status: sys::fmi2Status, call: impl FnOnce() -> String) -> Result<()> {
        match status {
            sys::fmi2Status_fmi2OK | sys::fmi2Status_fmi2Warning => Ok(()),
            s => Err(Error::Fmu {
                instance: self.name.clone(),
                call: call(),
                status: status_name(s).into(),
                log: self.log.last(),
            }),
        }
    }

    /// `fmi2SetupExperiment` without tolerance and stop time.
    pub fn setup(&self, start: f64) -> Result<()> {
        // SAFETY: `c` is a live instance of this binding.
        let s = unsafe {
            self.fmu
                .binding()
                .fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0)
        };
        self.check(s, || "fmi2SetupExperiment".into())
    }

    pub fn enter_initialization(&self) -> Result<()> {
        // SAFETY: as in `setup`.
        let s = unsafe { self.fmu.binding().fmi2EnterInitializationMode(self.c) };
        self.check(s, || "fmi2EnterInitializationMode".into())
    }

    pub fn exit_initialization(&self) -> Result<()> {
        // SAFETY: as in `setup`.
        let s = unsafe { self.fmu.binding().fmi2ExitInitializationMode(self.c) };
        self.check(s, || "fmi2ExitInitializationMode".into())
    }

    /// The value reference of a variable, an error naming the FMU when it is not declared.
    pub fn vr(&self, name: &str) -> Result<u32> {
        self.fmu
            .description()
            .variable(name)
            .map(|v| v.vr)
            .ok_or_else(|| {
                Error::Contract(format!("{} has no variable `{name}`", self.fmu.label()))
            })
    }

    /// `fmi2GetReal` of several value references into `out`.
    pub fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), out.len(), "one value per reference");
        // SAFETY: both buffers hold `vrs.len()` elements.
        let s = unsafe {
            self.fmu
                .binding()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check(s, || format!("fmi2GetReal({})", self.names(vrs)))
    }

    /// `fmi2SetReal` of several value references.
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        // SAFETY: both buffers hold `vrs.len()` elements.
        let s = unsafe {
            self.fmu
                .binding()
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check(s, || {
            format!("fmi2SetReal({} = {values:?})", self.names(vrs))
        })
    }

    /// `fmi2GetRealOutputDerivatives` of first order.
    pub fn output_rates(&self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let orders = vec![1; vrs.len()];
        // SAFETY: the three buffers hold `vrs.len()` elements.
        let s = unsafe {
            self.fmu.binding().fmi2GetRealOutputDerivatives(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        self.check(s, || {
            format!("fmi2GetRealOutputDerivatives({})", self.names(vrs))
        })
    }

    /// `fmi2SetRealInputDerivatives` of first order.
    pub fn set_input_rates(&self, vrs: &[u32], values: &[f64]) -> Result<()> {
        assert_eq!(vrs.len(), values.len(), "one value per reference");
        let orders = vec![1; vrs.len()];
        // SAFETY: the three buffers hold `vrs.len()` elements.
        let s = unsafe {
            self.fmu.binding().fmi2SetRealInputDerivatives(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        self.check(s, || {
            format!(
                "fmi2SetRealInputDerivatives({} = {values:?})",
                self.names(vrs)
            )
        })
    }

    /// One real by name.
    pub fn get_real(&self, name: &str) -> Result<f64> {
        let mut v = [f64::NAN];
        self.get_reals(&[self.vr(name)?], &mut v)
            .map_err(|e| self.rename(e, || format!("fmi2GetReal({name})")))?;
        Ok(v[0])
    }

    /// One real by name.
    pub fn set_real(&self, name: &str, value: f64) -> Result<()> {
        self.set_reals(&[self.vr(name)?], &[value])
            .map_err(|e| self.rename(e, || format!("fmi2SetReal({name} = {value})")))
    }

    /// `fmi2SetInteger` (also for enumerations) by name.
    pub fn set_integer(&self, name: &str, value: i32) -> Result<()> {
        let vr = self.vr(name)?;
        // SAFETY: one reference, one value.
        let s = unsafe { self.fmu.binding().fmi2SetInteger(self.c, &vr, 1, &value) };
        self.check(s, || format!("fmi2SetInteger({name} = {value})"))
    }

    /// `fmi2SetBoolean` by name.
    pub fn set_boolean(&self, name: &str, value: bool) -> Result<()> {
        let vr = self.vr(name)?;
        let v = sys::fmi2Boolean::from(value);
        // SAFETY: one reference, one value.
        let s = unsafe { self.fmu.binding().fmi2SetBoolean(self.c, &vr, 1, &v) };
        self.check(s, || format!("fmi2SetBoolean({name} = {value})"))
    }

    /// `fmi2DoStep(t, h)`; the master never rolls back behind `t` without a saved state.
    pub fn do_step(&self, t: f64, h: f64) -> Result<()> {
        // SAFETY: as in `setup`.
        let s = unsafe { self.fmu.binding().fmi2DoStep(self.c, t, h, 0) };
        self.check(s, || format!("fmi2DoStep(t = {t}, h = {h})"))
    }

    /// `fmi2GetFMUstate`: a new saved state, or `reuse` overwritten.
    pub fn get_state(&self, reuse: Option<State>) -> Result<State> {
        let mut p = reuse.map_or(std::ptr::null_mut(), |s| s.0);
        // SAFETY: `p` is null or a state of this instance.
        let s = unsafe { self.fmu.binding().fmi2GetFMUstate(self.c, &mut p) };
        self.check(s, || "fmi2GetFMUstate".into())?;
        Ok(State(p))
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, state: &State) -> Result<()> {
        // SAFETY: the state came from `get_state` of this instance.
        let s = unsafe { self.fmu.binding().fmi2SetFMUstate(self.c, state.0) };
        self.check(s, || "fmi2SetFMUstate".into())
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, state: State) -> Result<()> {
        let mut p = state.0;
        // SAFETY: the state came from `get_state` of this instance.
        let s = unsafe { self.fmu.binding().fmi2FreeFMUstate(self.c, &mut p) };
        self.check(s, || "fmi2FreeFMUstate".into())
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

    fn rename(&self, e: Error, call: impl FnOnce() -> String) -> Error {
        match e {
            Error::Fmu {
                instance,
                status,
                log,
                ..
            } => Error::Fmu {
                instance,
                call: call(),
                status,
                log,
            },
            other => other,
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: `c` is live and freed once; the binding outlives it (the `Fmu` is held).
        unsafe { self.fmu.binding().fmi2FreeInstance(self.c) }
    }
}
