//! The C side of the FMI 3.0 co-simulation functions that differ from FMI 2.0's, generic over the
//! model; the rest are in [`crate::abi`]. [`crate::export_fmi3!`] defines the exported `fmi3…`
//! symbols on top of both.
//!
//! FMI 3.0 addresses a declared variable, scalar or array, by one value reference of its own
//! numbering (its position in `ModelVariables`, see [`Fmi3Variable`](crate::Fmi3Variable)),
//! mapped here onto the model's scalars; an array's values are passed in order, `nValues`
//! counting them all. The independent variable `time` can be read as a Float64.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the FMI 3.0 function of the same name and must be
//! called with pointers as the standard defines them for it (NULL is checked where a careless
//! master may pass it); the exported wrappers pass the importer's through.
#![allow(clippy::missing_safety_doc)]

use super::state::Call;
use crate::abi::{self, guarded, slice, slice_mut, str_arg, Status};
use crate::logger::Logger;
use crate::{Error, Experiment, Model, VarType};
pub use fmi_sys::fmi3 as sys;
use std::ffi::c_char;
use std::path::PathBuf;

/// `fmi3GetVersion`: "3.0".
pub fn version() -> *const c_char {
    sys::fmi3Version.as_ptr().cast()
}

/// The FMI 3.0 name of a base type.
pub fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::Enumeration => "Int64",
    }
}

/// The scalars behind FMI 3.0 value references of type `ty`, in order: each scalar's FMI 2.0
/// value reference, `None` for `time` where `with_time` (reading), else `time` is refused.
fn slots<M: Model>(vrs: &[u32], ty: VarType, with_time: bool) -> Result<Vec<Option<u32>>, Error> {
    let info = M::info();
    let mut out = Vec::with_capacity(vrs.len());
    for &vr in vrs {
        if vr == info.fmi3_time_vr && ty == VarType::Real {
            if !with_time {
                return Err(Error::TimeNotSettable);
            }
            out.push(None);
            continue;
        }
        let v = info.fmi3_variable(vr).ok_or(Error::UnknownReference(vr))?;
        let declared = info.variables[v.first as usize].ty;
        if declared != ty {
            return Err(Error::WrongFmi3Type {
                name: v.name,
                vr,
                is: type_name(declared),
                not: type_name(ty),
            });
        }
        out.extend(v.scalars().map(Some));
    }
    Ok(out)
}

/// The scalars behind FMI 3.0 value references of type `ty` other than `time`, in order.
fn scalars<M: Model>(vrs: &[u32], ty: VarType) -> Result<Vec<u32>, Error> {
    Ok(slots::<M>(vrs, ty, false)?.into_iter().flatten().collect())
}

/// `scalars` of `vrs`, which must be `n_values` in all.
fn counted<M: Model>(vrs: &[u32], ty: VarType, n_values: usize) -> Result<Vec<u32>, Error> {
    let out = scalars::<M>(vrs, ty)?;
    check_count(out.len(), n_values)?;
    Ok(out)
}

fn check_count(found: usize, n_values: usize) -> Result<(), Error> {
    if found != n_values {
        return Err(Error::ValueCountMismatch { n_values, found });
    }
    Ok(())
}

/// `fmi3InstantiateCoSimulation`: NULL on any error, reported through the logger when there is
/// one. Event Mode and intermediate variables are refused (`hasEventMode`,
/// `providesIntermediateUpdate` are false); an early return is never needed.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    instance_name: sys::fmi3String,
    token: sys::fmi3String,
    resource_path: sys::fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    n_required_intermediate: usize,
    environment: sys::fmi3InstanceEnvironment,
    log_message: sys::fmi3LogMessageCallback,
) -> sys::fmi3Instance {
    let name = str_arg(instance_name, "instanceName").unwrap_or("?");
    let logger = || Logger::fmi3(log_message, environment, name, M::info().log_categories);
    abi::instantiate::<M>(
        "fmi3InstantiateCoSimulation",
        logger,
        logging_on,
        |logger| {
            str_arg(instance_name, "instanceName")?;
            let token = str_arg(token, "instantiationToken")?;
            if token != M::info().guid {
                return Err(Error::WrongGuid {
                    argument: "instantiationToken",
                    given: token.into(),
                    guid: M::info().guid,
                });
            }
            if event_mode_used {
                return Err(Error::NoEventMode);
            }
            if n_required_intermediate > 0 {
                return Err(Error::NoIntermediateUpdate);
            }
            if resource_path.is_null() {
                return Ok(None);
            }
            let resources = str_arg(resource_path, "resourcePath").map(PathBuf::from);
            Ok(resources
                .inspect_err(|e| {
                    logger.warning(&format!(
                        "fmi3InstantiateCoSimulation: {e}; continuing without resources"
                    ))
                })
                .ok())
        },
    )
}

/// `fmi3InstantiateModelExchange`, `fmi3InstantiateScheduledExecution`: NULL, with the reason
/// in the log.
pub unsafe fn instantiate_other<M: Model>(
    function: &str,
    instance_name: sys::fmi3String,
    environment: sys::fmi3InstanceEnvironment,
    log_message: sys::fmi3LogMessageCallback,
) -> sys::fmi3Instance {
    let name = str_arg(instance_name, "instanceName").unwrap_or("?");
    let message = format!("{function}: {} supports co-simulation only", M::info().name);
    Logger::fmi3(log_message, environment, name, M::info().log_categories).error(&message);
    std::ptr::null_mut()
}

/// `fmi3EnterInitializationMode`: the experiment, then the model is built, so a bad parameter
/// is reported here.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: sys::fmi3Instance,
    tolerance: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
) -> Status {
    guarded::<M, Call>(c, Call::EnterInitializationMode, |instance| {
        instance.setup_experiment(Experiment {
            tolerance,
            start_time,
            stop_time,
        })?;
        Ok(instance.enter_initialization_mode()?)
    })
}

/// `fmi3GetFloat64`, `fmi3GetInt32`, `fmi3GetInt64` (enumerations), `fmi3GetBoolean`,
/// converting from the stored `f64`.
pub unsafe fn get<M: Model, T>(
    c: sys::fmi3Instance,
    vr: *const u32,
    n: usize,
    value: *mut T,
    n_values: usize,
    ty: VarType,
    convert: fn(f64) -> T,
) -> Status {
    guarded::<M, Call>(c, Call::Get(type_name(ty)), |instance| {
        // SAFETY: the importer passes `n` references and room for `n_values` values.
        let vrs = unsafe { slice(vr, n, "valueReferences") }?;
        let out = unsafe { slice_mut(value, n_values, "values") }?;
        let slots = slots::<M>(vrs, ty, true)?;
        check_count(slots.len(), n_values)?;
        let model: Vec<u32> = slots.iter().flatten().copied().collect();
        let mut got = Vec::with_capacity(model.len());
        instance.get(&model, ty, &mut |_, v| got.push(v))?;
        let mut got = got.into_iter();
        for (o, s) in out.iter_mut().zip(&slots) {
            let v = match s {
                None => instance.time(),
                Some(_) => got.next().unwrap_or(f64::NAN),
            };
            *o = convert(v);
        }
        Ok(())
    })
}

/// `fmi3SetFloat64`, `fmi3SetInt32`, `fmi3SetInt64` (enumerations), `fmi3SetBoolean`: all
/// values are checked before any is stored.
pub unsafe fn set<M: Model, T: Copy>(
    c: sys::fmi3Instance,
    vr: *const u32,
    n: usize,
    value: *const T,
    n_values: usize,
    ty: VarType,
    convert: fn(T) -> f64,
) -> Status {
    guarded::<M, Call>(c, Call::Set(type_name(ty)), |instance| {
        // SAFETY: the importer passes `n` references and `n_values` values.
        let vrs = unsafe { slice(vr, n, "valueReferences") }?;
        let values = unsafe { slice(value, n_values, "values") }?;
        let slots = counted::<M>(vrs, ty, n_values)?;
        Ok(instance.set(&slots, values, ty, convert)?)
    })
}

/// `fmi3DoStep`: `fmi3OK` with `lastSuccessfulTime` = the step's end, `fmi3Discard` with the
/// time the model reached (the instance stays there, for the importer to read, restore a state
/// or terminate), or `fmi3Error`. Never an early return, an event or a request to terminate.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: sys::fmi3Instance,
    t: f64,
    h: f64,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    guarded::<M, Call>(c, Call::DoStep, |instance| {
        // SAFETY: the importer passes places for the four results (checked for NULL).
        let event =
            unsafe { event_handling_needed.as_mut() }.ok_or(Error::Null("eventHandlingNeeded"))?;
        let terminate =
            unsafe { terminate_simulation.as_mut() }.ok_or(Error::Null("terminateSimulation"))?;
        let early = unsafe { early_return.as_mut() }.ok_or(Error::Null("earlyReturn"))?;
        let last =
            unsafe { last_successful_time.as_mut() }.ok_or(Error::Null("lastSuccessfulTime"))?;
        let result = instance.do_step(t, h);
        (*event, *terminate, *early) = (false, false, false);
        *last = instance.time();
        Ok(result?)
    })
}

/// `fmi3GetDirectionalDerivative`: `sensitivity = J · seed` over the given references.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    c: sys::fmi3Instance,
    unknown: *const u32,
    n_unknown: usize,
    known: *const u32,
    n_known: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    guarded::<M, Call>(c, Call::GetDirectionalDerivative, |instance| {
        // SAFETY: the importer passes arrays of the stated lengths.
        let unknowns = unsafe { slice(unknown, n_unknown, "unknowns") }?;
        let knowns = unsafe { slice(known, n_known, "knowns") }?;
        let seed = unsafe { slice(seed, n_seed, "seed") }?;
        let sensitivity = unsafe { slice_mut(sensitivity, n_sensitivity, "sensitivity") }?;
        let unknowns = counted::<M>(unknowns, VarType::Real, n_sensitivity)?;
        let knowns = counted::<M>(knowns, VarType::Real, n_seed)?;
        Ok(instance.directional_derivative(&unknowns, &knowns, seed, sensitivity)?)
    })
}

/// `fmi3GetOutputDerivatives`: orders up to the declared `maxOutputDerivativeOrder`, one order
/// per value reference (for every element of an array).
pub unsafe fn get_output_derivatives<M: Model>(
    c: sys::fmi3Instance,
    vr: *const u32,
    n: usize,
    order: *const i32,
    value: *mut f64,
    n_values: usize,
) -> Status {
    guarded::<M, Call>(c, Call::GetOutputDerivatives, |instance| {
        // SAFETY: the importer passes `n` references and orders, room for `n_values` values.
        let vrs = unsafe { slice(vr, n, "valueReferences") }?;
        let orders = unsafe { slice(order, n, "orders") }?;
        let out = unsafe { slice_mut(value, n_values, "values") }?;
        let mut scalar_vrs = Vec::with_capacity(n_values);
        let mut scalar_orders = Vec::with_capacity(n_values);
        for (&vr, &order) in vrs.iter().zip(orders) {
            let each = scalars::<M>(&[vr], VarType::Real)?;
            scalar_orders.extend(std::iter::repeat_n(order, each.len()));
            scalar_vrs.extend(each);
        }
        check_count(scalar_vrs.len(), n_values)?;
        Ok(instance.output_derivatives(&scalar_vrs, &scalar_orders, out)?)
    })
}
