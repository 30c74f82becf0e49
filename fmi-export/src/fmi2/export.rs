//! [`export_fmi2!`](crate::export_fmi2): the exported `fmi2…` symbols of one model's shared library.

/// Defines every function of the FMI 2.0 co-simulation interface for `$model`, each a thin
/// wrapper over [`crate::fmi2::ffi`], and ties each to its `fmi2…TYPE` from the standard's headers
/// (bindgen, via `fmi-sys`), so a wrong signature does not build.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::abi;
            use $crate::fmi2::ffi::{self, sys};
            use $crate::fmi2::state::Call;
            use $crate::VarType;
            use ::std::ffi::c_char;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                ffi::types_platform()
            }
            $crate::__checked!(fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
                ffi::version()
            }
            $crate::__checked!(fmi2GetVersion: fmi2GetVersionTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: sys::fmi2Component, on: sys::fmi2Boolean, n: usize, categories: *const sys::fmi2String) -> sys::fmi2Status {
                abi::set_debug_logging::<M, Call>(Call::SetDebugLogging, c, on != 0, n, categories)
            }
            $crate::__checked!(fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: sys::fmi2String,
                ty: sys::fmi2Type,
                guid: sys::fmi2String,
                resources: sys::fmi2String,
                functions: *const sys::fmi2CallbackFunctions,
                _visible: sys::fmi2Boolean,
                logging_on: sys::fmi2Boolean,
            ) -> sys::fmi2Component {
                ffi::instantiate::<M>(name, ty, guid, resources, functions, logging_on)
            }
            $crate::__checked!(fmi2Instantiate: fmi2InstantiateTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(c: sys::fmi2Component, tolerance_defined: sys::fmi2Boolean, tolerance: f64, start: f64, stop_defined: sys::fmi2Boolean, stop: f64) -> sys::fmi2Status {
                ffi::setup_experiment::<M>(c, (tolerance_defined != 0).then_some(tolerance), start, (stop_defined != 0).then_some(stop))
            }
            $crate::__checked!(fmi2SetupExperiment: fmi2SetupExperimentTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::enter_initialization_mode::<M>(c)
            }
            $crate::__checked!(fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: sys::fmi2Component, vr: *const u32, n: usize, value: *mut f64) -> sys::fmi2Status {
                ffi::get::<M, f64>(c, vr, n, value, VarType::Real, |v| v)
            }
            $crate::__checked!(fmi2GetReal: fmi2GetRealTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: sys::fmi2Component, vr: *const u32, n: usize, value: *mut sys::fmi2Integer) -> sys::fmi2Status {
                ffi::get::<M, sys::fmi2Integer>(c, vr, n, value, VarType::Integer, |v| v as sys::fmi2Integer)
            }
            $crate::__checked!(fmi2GetInteger: fmi2GetIntegerTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: sys::fmi2Component, vr: *const u32, n: usize, value: *mut sys::fmi2Boolean) -> sys::fmi2Status {
                ffi::get::<M, sys::fmi2Boolean>(c, vr, n, value, VarType::Boolean, |v| sys::fmi2Boolean::from(v != 0.0))
            }
            $crate::__checked!(fmi2GetBoolean: fmi2GetBooleanTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: sys::fmi2Component, vr: *const u32, n: usize, _value: *mut sys::fmi2String) -> sys::fmi2Status {
                abi::no_variables::<M, Call>(Call::Get, c, vr, n, "String")
            }
            $crate::__checked!(fmi2GetString: fmi2GetStringTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: sys::fmi2Component, vr: *const u32, n: usize, value: *const f64) -> sys::fmi2Status {
                ffi::set::<M, f64>(c, vr, n, value, VarType::Real, |v| v)
            }
            $crate::__checked!(fmi2SetReal: fmi2SetRealTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: sys::fmi2Component, vr: *const u32, n: usize, value: *const sys::fmi2Integer) -> sys::fmi2Status {
                ffi::set::<M, sys::fmi2Integer>(c, vr, n, value, VarType::Integer, f64::from)
            }
            $crate::__checked!(fmi2SetInteger: fmi2SetIntegerTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: sys::fmi2Component, vr: *const u32, n: usize, value: *const sys::fmi2Boolean) -> sys::fmi2Status {
                ffi::set::<M, sys::fmi2Boolean>(c, vr, n, value, VarType::Boolean, |v| f64::from(u8::from(v != 0)))
            }
            $crate::__checked!(fmi2SetBoolean: fmi2SetBooleanTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: sys::fmi2Component, vr: *const u32, n: usize, _value: *const sys::fmi2String) -> sys::fmi2Status {
                abi::no_variables::<M, Call>(Call::Set, c, vr, n, "String")
            }
            $crate::__checked!(fmi2SetString: fmi2SetStringTYPE);

            $crate::__shared_exports!(
                instance: sys::fmi2Component, state: sys::fmi2FMUstate, byte: sys::fmi2Byte, status: sys::fmi2Status,
                fmi2FreeInstance: fmi2FreeInstanceTYPE, fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
                fmi2Terminate: fmi2TerminateTYPE, fmi2Reset: fmi2ResetTYPE,
                fmi2GetFMUstate: fmi2GetFMUstateTYPE, fmi2SetFMUstate: fmi2SetFMUstateTYPE, fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
                fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE, fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
                fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE
            );

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: sys::fmi2Component,
                unknown: *const u32,
                n_unknown: usize,
                known: *const u32,
                n_known: usize,
                dv_known: *const f64,
                dv_unknown: *mut f64,
            ) -> sys::fmi2Status {
                ffi::get_directional_derivative::<M>(c, unknown, n_unknown, known, n_known, dv_known, dv_unknown)
            }
            $crate::__checked!(fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: sys::fmi2Component, vr: *const u32, n: usize, order: *const sys::fmi2Integer, value: *const f64) -> sys::fmi2Status {
                ffi::set_real_input_derivatives::<M>(c, vr, n, order, value)
            }
            $crate::__checked!(fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: sys::fmi2Component, vr: *const u32, n: usize, order: *const sys::fmi2Integer, value: *mut f64) -> sys::fmi2Status {
                ffi::get_real_output_derivatives::<M>(c, vr, n, order, value)
            }
            $crate::__checked!(fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: sys::fmi2Component, t: f64, h: f64, _no_set_state_prior: sys::fmi2Boolean) -> sys::fmi2Status {
                ffi::do_step::<M>(c, t, h)
            }
            $crate::__checked!(fmi2DoStep: fmi2DoStepTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: sys::fmi2Component) -> sys::fmi2Status {
                abi::unsupported::<M, Call>(Call::CancelStep, c, "cancelling a step (fmi2DoStep is synchronous)")
            }
            $crate::__checked!(fmi2CancelStep: fmi2CancelStepTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: sys::fmi2Component, kind: sys::fmi2StatusKind, value: *mut sys::fmi2Status) -> sys::fmi2Status {
                ffi::get_status::<M, sys::fmi2Status>(c, kind, value, ffi::no_status)
            }
            $crate::__checked!(fmi2GetStatus: fmi2GetStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: sys::fmi2Component, kind: sys::fmi2StatusKind, value: *mut f64) -> sys::fmi2Status {
                ffi::get_status::<M, f64>(c, kind, value, ffi::real_status)
            }
            $crate::__checked!(fmi2GetRealStatus: fmi2GetRealStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: sys::fmi2Component, kind: sys::fmi2StatusKind, value: *mut sys::fmi2Integer) -> sys::fmi2Status {
                ffi::get_status::<M, sys::fmi2Integer>(c, kind, value, ffi::no_status)
            }
            $crate::__checked!(fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: sys::fmi2Component, kind: sys::fmi2StatusKind, value: *mut sys::fmi2Boolean) -> sys::fmi2Status {
                ffi::get_status::<M, sys::fmi2Boolean>(c, kind, value, ffi::boolean_status)
            }
            $crate::__checked!(fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: sys::fmi2Component, kind: sys::fmi2StatusKind, value: *mut sys::fmi2String) -> sys::fmi2Status {
                ffi::get_status::<M, sys::fmi2String>(c, kind, value, ffi::no_status)
            }
            $crate::__checked!(fmi2GetStringStatus: fmi2GetStringStatusTYPE);
        }
    };
}
