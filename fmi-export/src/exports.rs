//! The exported functions FMI 2.0 and FMI 3.0 have in the same shape, for
//! [`export_fmi2!`](crate::export_fmi2) and [`export_fmi3!`](crate::export_fmi3): each called
//! inside their module, where `M`, `Call`, `sys` and `abi` are in scope.

/// Inside an export macro: ties the exported function `$name` to the header's `$ty` (both
/// `Option<unsafe extern "C" fn …>`), so that a wrong signature does not build.
#[doc(hidden)]
#[macro_export]
macro_rules! __checked {
    ($name:ident : $ty:ident) => {
        const _: sys::$ty = Some($name);
    };
}

/// Inside an export macro: `FreeInstance`, `ExitInitializationMode`, `Terminate`, `Reset` and
/// the six FMU-state functions, under the names the version gives them, each tied to its
/// `…TYPE` from the version's header.
#[doc(hidden)]
#[macro_export]
macro_rules! __shared_exports {
    (
        instance: $c:ty, state: $s:ty, byte: $b:ty, status: $st:ty,
        $free:ident: $free_t:ident, $exit:ident: $exit_t:ident, $terminate:ident: $terminate_t:ident, $reset:ident: $reset_t:ident,
        $get:ident: $get_t:ident, $set:ident: $set_t:ident, $free_state:ident: $free_state_t:ident,
        $size:ident: $size_t:ident, $serialize:ident: $serialize_t:ident, $deserialize:ident: $deserialize_t:ident
    ) => {
        #[no_mangle]
        pub unsafe extern "C" fn $free(c: $c) {
            abi::free_instance::<M, Call>(Call::FreeInstance, c)
        }
        $crate::__checked!($free: $free_t);

        #[no_mangle]
        pub unsafe extern "C" fn $exit(c: $c) -> $st {
            abi::exit_initialization_mode::<M, Call>(Call::ExitInitializationMode, c)
        }
        $crate::__checked!($exit: $exit_t);

        #[no_mangle]
        pub unsafe extern "C" fn $terminate(c: $c) -> $st {
            abi::terminate::<M, Call>(Call::Terminate, c)
        }
        $crate::__checked!($terminate: $terminate_t);

        #[no_mangle]
        pub unsafe extern "C" fn $reset(c: $c) -> $st {
            abi::reset::<M, Call>(Call::Reset, c)
        }
        $crate::__checked!($reset: $reset_t);

        #[no_mangle]
        pub unsafe extern "C" fn $get(c: $c, state: *mut $s) -> $st {
            abi::get_fmu_state::<M, Call>(Call::FmuState, c, state)
        }
        $crate::__checked!($get: $get_t);

        #[no_mangle]
        pub unsafe extern "C" fn $set(c: $c, state: $s) -> $st {
            abi::set_fmu_state::<M, Call>(Call::FmuState, c, state)
        }
        $crate::__checked!($set: $set_t);

        #[no_mangle]
        pub unsafe extern "C" fn $free_state(c: $c, state: *mut $s) -> $st {
            abi::free_fmu_state::<M, Call>(Call::FmuState, c, state)
        }
        $crate::__checked!($free_state: $free_state_t);

        #[no_mangle]
        pub unsafe extern "C" fn $size(c: $c, state: $s, size: *mut usize) -> $st {
            abi::serialized_fmu_state_size::<M, Call>(Call::FmuState, c, state, size)
        }
        $crate::__checked!($size: $size_t);

        #[no_mangle]
        pub unsafe extern "C" fn $serialize(c: $c, state: $s, bytes: *mut $b, size: usize) -> $st {
            abi::serialize_fmu_state::<M, Call>(Call::FmuState, c, state, bytes.cast(), size)
        }
        $crate::__checked!($serialize: $serialize_t);

        #[no_mangle]
        pub unsafe extern "C" fn $deserialize(
            c: $c,
            bytes: *const $b,
            size: usize,
            state: *mut $s,
        ) -> $st {
            abi::deserialize_fmu_state::<M, Call>(Call::FmuState, c, bytes.cast(), size, state)
        }
        $crate::__checked!($deserialize: $deserialize_t);
    };
}
