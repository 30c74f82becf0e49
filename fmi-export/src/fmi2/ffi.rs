//! The C side of every FMI 2.0 co-simulation function, generic over the model.
//!
//! Each entry point: checks its pointers, checks the call against the state machine, catches
//! panics, and reports failures through the importer's logger. [`crate::export_fmi2!`] defines the
//! exported `fmi2…` symbols on top of these.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the FMI function of the same name and must be
//! called with pointers as the FMI 2.0 standard defines them for it (NULL is checked where the
//! standard lets a careless master pass it); the exported wrappers pass the importer's through.
#![allow(clippy::missing_safety_doc)]

use super::state::Call;
use crate::abi::{self, guarded, slice, slice_mut, str_arg, Failure};
use crate::instance::Instance;
use crate::logger::Logger;
use crate::uri::file_uri_to_path;
use crate::{Error, Experiment, Model, VarType};
pub use fmi_sys::fmi2 as sys;
use std::ffi::c_char;

/// `fmi2GetTypesPlatform`: the standard's "default".
pub fn types_platform() -> *const c_char {
    sys::fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`: "2.0".
pub fn version() -> *const c_char {
    sys::fmi2Version.as_ptr().cast()
}

/// `fmi2Instantiate`: NULL on any error, reported through the logger when there is one.
pub unsafe fn instantiate<M: Model>(
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    guid: sys::fmi2String,
    resource_location: sys::fmi2String,
    functions: *const sys::fmi2CallbackFunctions,
    logging_on: sys::fmi2Boolean,
) -> sys::fmi2Component {
    // SAFETY: the importer passes NULL or a valid callback struct.
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    let name = str_arg(instance_name, "instanceName").unwrap_or("?");
    let logger = || {
        let categories = M::info().log_categories;
        Logger::new(
            functions.logger,
            functions.componentEnvironment,
            name,
            categories,
        )
    };
    abi::instantiate::<M>("fmi2Instantiate", logger, logging_on != 0, |logger| {
        check_instantiate::<M>(instance_name, fmu_type, guid)?;
        let resources =
            str_arg(resource_location, "fmuResourceLocation").and_then(file_uri_to_path);
        Ok(resources
            .inspect_err(|e| {
                logger.warning(&format!(
                    "fmi2Instantiate: {e}; continuing without resources"
                ))
            })
            .ok())
    })
}

fn check_instantiate<M: Model>(
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    guid: sys::fmi2String,
) -> Result<(), Error> {
    str_arg(instance_name, "instanceName")?;
    if fmu_type != sys::fmi2Type_fmi2CoSimulation {
        return Err(Error::NotCoSimulation {
            model: M::info().name,
            fmu_type,
        });
    }
    let guid = str_arg(guid, "fmuGUID")?;
    if guid != M::info().guid {
        return Err(Error::WrongGuid {
            argument: "fmuGUID",
            given: guid.into(),
            guid: M::info().guid,
        });
    }
    Ok(())
}

/// `fmi2SetupExperiment`: the start time, and the tolerance and stop time where defined, which
/// the model sees in its [`Context`](crate::Context).
pub unsafe fn setup_experiment<M: Model>(
    c: sys::fmi2Component,
    tolerance: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::SetupExperiment, |instance| {
        let experiment = Experiment {
            tolerance,
            start_time,
            stop_time,
        };
        Ok(instance.setup_experiment(experiment)?)
    })
}

/// `fmi2EnterInitializationMode`: builds the model, so a bad parameter is reported here.
pub unsafe fn enter_initialization_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::EnterInitializationMode, |instance| {
        Ok(instance.enter_initialization_mode()?)
    })
}

/// `fmi2GetReal`, `fmi2GetInteger`, `fmi2GetBoolean`, converting from the stored `f64`.
pub unsafe fn get<M: Model, T>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut T,
    ty: VarType,
    convert: fn(f64) -> T,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::Get, |instance| {
        // SAFETY: the importer passes `n` references and room for `n` values.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        let out = unsafe { slice_mut(value, n, "value") }?;
        Ok(instance.get(vrs, ty, &mut |i, v| out[i] = convert(v))?)
    })
}

/// `fmi2SetReal`, `fmi2SetInteger`, `fmi2SetBoolean`, converting to the stored `f64`.
pub unsafe fn set<M: Model, T: Copy>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const T,
    ty: VarType,
    convert: fn(T) -> f64,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::Set, |instance| {
        // SAFETY: the importer passes `n` references and `n` values.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        let values = unsafe { slice(value, n, "value") }?;
        Ok(instance.set(vrs, values, ty, convert)?)
    })
}

/// `fmi2DoStep`: `fmi2OK`, `fmi2Discard` (the step ended early, see
/// `fmi2LastSuccessfulTime`) or `fmi2Error`.
pub unsafe fn do_step<M: Model>(c: sys::fmi2Component, t: f64, h: f64) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::DoStep, |instance| Ok(instance.do_step(t, h)?))
}

/// `fmi2GetDirectionalDerivative`: `dv_unknown = J · dv_known` over the given references.
pub unsafe fn get_directional_derivative<M: Model>(
    c: sys::fmi2Component,
    unknown: *const u32,
    n_unknown: usize,
    known: *const u32,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::GetDirectionalDerivative, |instance| {
        // SAFETY: the importer passes arrays of the stated lengths.
        let unknowns = unsafe { slice(unknown, n_unknown, "vUnknown_ref") }?;
        let knowns = unsafe { slice(known, n_known, "vKnown_ref") }?;
        let dv_known = unsafe { slice(dv_known, n_known, "dvKnown") }?;
        let dv_unknown = unsafe { slice_mut(dv_unknown, n_unknown, "dvUnknown") }?;
        Ok(instance.directional_derivative(unknowns, knowns, dv_known, dv_unknown)?)
    })
}

/// `fmi2GetRealOutputDerivatives`: orders up to the declared `maxOutputDerivativeOrder`.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    order: *const sys::fmi2Integer,
    value: *mut f64,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::GetRealOutputDerivatives, |instance| {
        // SAFETY: the importer passes `n` references, orders and places for values.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        let orders = unsafe { slice(order, n, "order") }?;
        let out = unsafe { slice_mut(value, n, "value") }?;
        Ok(instance.output_derivatives(vrs, orders, out)?)
    })
}

/// `fmi2SetRealInputDerivatives`, where `canInterpolateInputs` is declared.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    order: *const sys::fmi2Integer,
    value: *const f64,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::SetRealInputDerivatives, |instance| {
        // SAFETY: the importer passes `n` references, orders and values.
        let vrs = unsafe { slice(vr, n, "vr") }?;
        let orders = unsafe { slice(order, n, "order") }?;
        let values = unsafe { slice(value, n, "value") }?;
        Ok(instance.set_input_derivatives(vrs, orders, values)?)
    })
}

/// `fmi2GetStatus` and friends: only `fmi2LastSuccessfulTime` and `fmi2Terminated` apply to a
/// synchronous FMU; the other kinds are answered with `fmi2Discard`, as the standard says.
pub unsafe fn get_status<M: Model, T>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut T,
    answer: fn(&Instance<M>, sys::fmi2StatusKind) -> Option<T>,
) -> sys::fmi2Status {
    guarded::<M, Call>(c, Call::GetStatus, |instance| {
        // SAFETY: the importer passes a place for the value (checked for NULL).
        let out = unsafe { value.as_mut() }.ok_or(Error::Null("value"))?;
        match answer(instance, kind) {
            Some(v) => {
                *out = v;
                Ok(())
            }
            None => Err(Failure::quiet_discard()),
        }
    })
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
pub fn real_status<M: Model>(instance: &Instance<M>, kind: sys::fmi2StatusKind) -> Option<f64> {
    (kind == sys::fmi2StatusKind_fmi2LastSuccessfulTime).then(|| instance.time())
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the models never end a run).
pub fn boolean_status<M: Model>(
    _: &Instance<M>,
    kind: sys::fmi2StatusKind,
) -> Option<sys::fmi2Boolean> {
    (kind == sys::fmi2StatusKind_fmi2Terminated).then_some(sys::fmi2False as sys::fmi2Boolean)
}

/// The status kinds with no answer for this type.
pub fn no_status<M: Model, T>(_: &Instance<M>, _: sys::fmi2StatusKind) -> Option<T> {
    None
}
