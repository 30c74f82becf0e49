//! [`export_fmi3!`](crate::export_fmi3): the exported `fmi3…` symbols of one model's shared
//! library.

/// Defines every function of the FMI 3.0 API for `$model`: the common functions and those of
/// co-simulation; those of Model Exchange, Scheduled Execution, Event Mode, Configuration Mode
/// and clocks too (importers such as FMPy load them all), which refuse with an error (their
/// instantiation functions return NULL). Each is a thin wrapper over [`crate::fmi3::ffi`] or
/// [`crate::abi`], and ties each to its `fmi3…TYPE` from the standard's headers (bindgen, via
/// `fmi-sys`), so a wrong signature does not build. It may stand beside
/// [`export_fmi2!`](crate::export_fmi2) in the same library: the two share no symbol.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use $crate::abi;
            use $crate::fmi3::ffi::{self, sys};
            use $crate::fmi3::state::Call;
            use $crate::VarType;
            use ::std::ffi::c_char;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                ffi::version()
            }
            $crate::__checked!(fmi3GetVersion: fmi3GetVersionTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: sys::fmi3Instance, on: bool, n: usize, categories: *const sys::fmi3String) -> sys::fmi3Status {
                abi::set_debug_logging::<M, Call>(Call::SetDebugLogging, c, on, n, categories)
            }
            $crate::__checked!(fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: sys::fmi3String,
                token: sys::fmi3String,
                resources: sys::fmi3String,
                _visible: bool,
                logging_on: bool,
                event_mode_used: bool,
                _early_return_allowed: bool,
                _required_intermediate: *const u32,
                n_required_intermediate: usize,
                environment: sys::fmi3InstanceEnvironment,
                log_message: sys::fmi3LogMessageCallback,
                _intermediate_update: sys::fmi3IntermediateUpdateCallback,
            ) -> sys::fmi3Instance {
                ffi::instantiate::<M>(name, token, resources, logging_on, event_mode_used, n_required_intermediate, environment, log_message)
            }
            $crate::__checked!(fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(name: sys::fmi3String, _token: sys::fmi3String, _resources: sys::fmi3String, _visible: bool, _logging_on: bool, environment: sys::fmi3InstanceEnvironment, log_message: sys::fmi3LogMessageCallback) -> sys::fmi3Instance {
                ffi::instantiate_other::<M>("fmi3InstantiateModelExchange", name, environment, log_message)
            }
            $crate::__checked!(fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: sys::fmi3String,
                _token: sys::fmi3String,
                _resources: sys::fmi3String,
                _visible: bool,
                _logging_on: bool,
                environment: sys::fmi3InstanceEnvironment,
                log_message: sys::fmi3LogMessageCallback,
                _clock_update: sys::fmi3ClockUpdateCallback,
                _lock: sys::fmi3LockPreemptionCallback,
                _unlock: sys::fmi3UnlockPreemptionCallback,
            ) -> sys::fmi3Instance {
                ffi::instantiate_other::<M>("fmi3InstantiateScheduledExecution", name, environment, log_message)
            }
            $crate::__checked!(fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(c: sys::fmi3Instance, tolerance_defined: bool, tolerance: f64, start: f64, stop_defined: bool, stop: f64) -> sys::fmi3Status {
                ffi::enter_initialization_mode::<M>(c, tolerance_defined.then_some(tolerance), start, stop_defined.then_some(stop))
            }
            $crate::__checked!(fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *mut f64, n_values: usize) -> sys::fmi3Status {
                ffi::get::<M, f64>(c, vr, n, values, n_values, VarType::Real, |v| v)
            }
            $crate::__checked!(fmi3GetFloat64: fmi3GetFloat64TYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *const f64, n_values: usize) -> sys::fmi3Status {
                ffi::set::<M, f64>(c, vr, n, values, n_values, VarType::Real, |v| v)
            }
            $crate::__checked!(fmi3SetFloat64: fmi3SetFloat64TYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *mut i32, n_values: usize) -> sys::fmi3Status {
                ffi::get::<M, i32>(c, vr, n, values, n_values, VarType::Integer, |v| v as i32)
            }
            $crate::__checked!(fmi3GetInt32: fmi3GetInt32TYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *const i32, n_values: usize) -> sys::fmi3Status {
                ffi::set::<M, i32>(c, vr, n, values, n_values, VarType::Integer, f64::from)
            }
            $crate::__checked!(fmi3SetInt32: fmi3SetInt32TYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *mut i64, n_values: usize) -> sys::fmi3Status {
                ffi::get::<M, i64>(c, vr, n, values, n_values, VarType::Enumeration, |v| v as i64)
            }
            $crate::__checked!(fmi3GetInt64: fmi3GetInt64TYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *const i64, n_values: usize) -> sys::fmi3Status {
                ffi::set::<M, i64>(c, vr, n, values, n_values, VarType::Enumeration, |v| v as f64)
            }
            $crate::__checked!(fmi3SetInt64: fmi3SetInt64TYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *mut bool, n_values: usize) -> sys::fmi3Status {
                ffi::get::<M, bool>(c, vr, n, values, n_values, VarType::Boolean, |v| v != 0.0)
            }
            $crate::__checked!(fmi3GetBoolean: fmi3GetBooleanTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: sys::fmi3Instance, vr: *const u32, n: usize, values: *const bool, n_values: usize) -> sys::fmi3Status {
                ffi::set::<M, bool>(c, vr, n, values, n_values, VarType::Boolean, |v| f64::from(u8::from(v)))
            }
            $crate::__checked!(fmi3SetBoolean: fmi3SetBooleanTYPE);

            $crate::__fmi3_no_variables!(Get, "Float32", fmi3GetFloat32: fmi3GetFloat32TYPE, *mut f32, usize);
            $crate::__fmi3_no_variables!(Set, "Float32", fmi3SetFloat32: fmi3SetFloat32TYPE, *const f32, usize);
            $crate::__fmi3_no_variables!(Get, "Int8", fmi3GetInt8: fmi3GetInt8TYPE, *mut i8, usize);
            $crate::__fmi3_no_variables!(Set, "Int8", fmi3SetInt8: fmi3SetInt8TYPE, *const i8, usize);
            $crate::__fmi3_no_variables!(Get, "UInt8", fmi3GetUInt8: fmi3GetUInt8TYPE, *mut u8, usize);
            $crate::__fmi3_no_variables!(Set, "UInt8", fmi3SetUInt8: fmi3SetUInt8TYPE, *const u8, usize);
            $crate::__fmi3_no_variables!(Get, "Int16", fmi3GetInt16: fmi3GetInt16TYPE, *mut i16, usize);
            $crate::__fmi3_no_variables!(Set, "Int16", fmi3SetInt16: fmi3SetInt16TYPE, *const i16, usize);
            $crate::__fmi3_no_variables!(Get, "UInt16", fmi3GetUInt16: fmi3GetUInt16TYPE, *mut u16, usize);
            $crate::__fmi3_no_variables!(Set, "UInt16", fmi3SetUInt16: fmi3SetUInt16TYPE, *const u16, usize);
            $crate::__fmi3_no_variables!(Get, "UInt32", fmi3GetUInt32: fmi3GetUInt32TYPE, *mut u32, usize);
            $crate::__fmi3_no_variables!(Set, "UInt32", fmi3SetUInt32: fmi3SetUInt32TYPE, *const u32, usize);
            $crate::__fmi3_no_variables!(Get, "UInt64", fmi3GetUInt64: fmi3GetUInt64TYPE, *mut u64, usize);
            $crate::__fmi3_no_variables!(Set, "UInt64", fmi3SetUInt64: fmi3SetUInt64TYPE, *const u64, usize);
            $crate::__fmi3_no_variables!(Get, "String", fmi3GetString: fmi3GetStringTYPE, *mut sys::fmi3String, usize);
            $crate::__fmi3_no_variables!(Set, "String", fmi3SetString: fmi3SetStringTYPE, *const sys::fmi3String, usize);
            $crate::__fmi3_no_variables!(Get, "Binary", fmi3GetBinary: fmi3GetBinaryTYPE, *mut usize, *mut sys::fmi3Binary, usize);
            $crate::__fmi3_no_variables!(Set, "Binary", fmi3SetBinary: fmi3SetBinaryTYPE, *const usize, *const sys::fmi3Binary, usize);
            $crate::__fmi3_no_variables!(Get, "Clock", fmi3GetClock: fmi3GetClockTYPE, *mut bool);
            $crate::__fmi3_no_variables!(Set, "Clock", fmi3SetClock: fmi3SetClockTYPE, *const bool);

            $crate::__shared_exports!(
                instance: sys::fmi3Instance, state: sys::fmi3FMUState, byte: sys::fmi3Byte, status: sys::fmi3Status,
                fmi3FreeInstance: fmi3FreeInstanceTYPE, fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE,
                fmi3Terminate: fmi3TerminateTYPE, fmi3Reset: fmi3ResetTYPE,
                fmi3GetFMUState: fmi3GetFMUStateTYPE, fmi3SetFMUState: fmi3SetFMUStateTYPE, fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
                fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE, fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
                fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE
            );

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: sys::fmi3Instance,
                unknowns: *const u32,
                n_unknowns: usize,
                knowns: *const u32,
                n_knowns: usize,
                seed: *const f64,
                n_seed: usize,
                sensitivity: *mut f64,
                n_sensitivity: usize,
            ) -> sys::fmi3Status {
                ffi::get_directional_derivative::<M>(c, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity)
            }
            $crate::__checked!(fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(c: sys::fmi3Instance, vr: *const u32, n: usize, orders: *const i32, values: *mut f64, n_values: usize) -> sys::fmi3Status {
                ffi::get_output_derivatives::<M>(c, vr, n, orders, values, n_values)
            }
            $crate::__checked!(fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: sys::fmi3Instance,
                t: f64,
                h: f64,
                _no_set_state_prior: bool,
                event_handling_needed: *mut bool,
                terminate_simulation: *mut bool,
                early_return: *mut bool,
                last_successful_time: *mut f64,
            ) -> sys::fmi3Status {
                ffi::do_step::<M>(c, t, h, event_handling_needed, terminate_simulation, early_return, last_successful_time)
            }
            $crate::__checked!(fmi3DoStep: fmi3DoStepTYPE);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: sys::fmi3Instance) -> sys::fmi3Status {
                abi::unsupported::<M, Call>(Call::EnterStepMode, c, "Event Mode (hasEventMode), so entering Step Mode from it,")
            }
            $crate::__checked!(fmi3EnterStepMode: fmi3EnterStepModeTYPE);

            $crate::__fmi3_unsupported!(fmi3EnterEventMode: fmi3EnterEventModeTYPE, "Event Mode (hasEventMode)");
            $crate::__fmi3_unsupported!(fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE, "Event Mode (hasEventMode)");
            $crate::__fmi3_unsupported!(fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE, "Event Mode (hasEventMode)", *mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64);
            $crate::__fmi3_unsupported!(fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE, "Configuration Mode (no structural parameters)");
            $crate::__fmi3_unsupported!(fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE, "Configuration Mode (no structural parameters)");
            $crate::__fmi3_unsupported!(fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE, "providesAdjointDerivatives", *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize);
            $crate::__fmi3_unsupported!(fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE, "providesPerElementDependencies", u32, *mut usize);
            $crate::__fmi3_unsupported!(fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE, "providesPerElementDependencies", u32, *mut usize, *mut u32, *mut usize, *mut sys::fmi3DependencyKind, usize);
            $crate::__fmi3_unsupported!(fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE, "Clocks (none declared)", *const u32, usize, *mut f64, *mut sys::fmi3IntervalQualifier);
            $crate::__fmi3_unsupported!(fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE, "Clocks (none declared)", *const u32, usize, *mut u64, *mut u64, *mut sys::fmi3IntervalQualifier);
            $crate::__fmi3_unsupported!(fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE, "Clocks (none declared)", *const u32, usize, *mut f64);
            $crate::__fmi3_unsupported!(fmi3GetShiftFraction: fmi3GetShiftFractionTYPE, "Clocks (none declared)", *const u32, usize, *mut u64, *mut u64);
            $crate::__fmi3_unsupported!(fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE, "Clocks (none declared)", *const u32, usize, *const f64);
            $crate::__fmi3_unsupported!(fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE, "Clocks (none declared)", *const u32, usize, *const u64, *const u64);
            $crate::__fmi3_unsupported!(fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE, "Clocks (none declared)", *const u32, usize, *const f64);
            $crate::__fmi3_unsupported!(fmi3SetShiftFraction: fmi3SetShiftFractionTYPE, "Clocks (none declared)", *const u32, usize, *const u64, *const u64);
            $crate::__fmi3_unsupported!(fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE, "Model Exchange");
            $crate::__fmi3_unsupported!(fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE, "Model Exchange", bool, *mut bool, *mut bool);
            $crate::__fmi3_unsupported!(fmi3SetTime: fmi3SetTimeTYPE, "Model Exchange", f64);
            $crate::__fmi3_unsupported!(fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE, "Model Exchange", *const f64, usize);
            $crate::__fmi3_unsupported!(fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE, "Model Exchange", *mut f64, usize);
            $crate::__fmi3_unsupported!(fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE, "Model Exchange", *mut f64, usize);
            $crate::__fmi3_unsupported!(fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE, "Model Exchange", *mut f64, usize);
            $crate::__fmi3_unsupported!(fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE, "Model Exchange", *mut f64, usize);
            $crate::__fmi3_unsupported!(fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE, "Model Exchange", *mut usize);
            $crate::__fmi3_unsupported!(fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE, "Model Exchange", *mut usize);
            $crate::__fmi3_unsupported!(fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE, "Scheduled Execution", u32, f64);
        }
    };
}

/// Inside [`export_fmi3!`]: getting or setting a type no variable has; every reference is
/// unknown.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($call:ident, $name:literal, $fn:ident : $fty:ident $(, $t:ty)*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(c: sys::fmi3Instance, vr: *const u32, n: usize $(, _: $t)*) -> sys::fmi3Status {
            abi::no_variables::<M, Call>(Call::$call($name), c, vr, n, $name)
        }
        $crate::__checked!($fn: $fty);
    };
}

/// Inside [`export_fmi3!`]: a function of a capability the FMU does not declare.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($fn:ident : $fty:ident, $what:literal $(, $t:ty)*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fn(c: sys::fmi3Instance $(, _: $t)*) -> sys::fmi3Status {
            abi::unsupported::<M, Call>(Call::Unsupported(&stringify!($fn)[4..]), c, $what)
        }
        $crate::__checked!($fn: $fty);
    };
}
