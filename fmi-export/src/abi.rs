//! The C-side machinery both FMI versions share: the status codes, the guard around every entry
//! point (instance check, call-sequence check, panic boundary, logging), pointer and string
//! arguments, and the FMU-state functions, which have the same shape in FMI 2.0 and 3.0.
//!
//! # Safety
//! Every `unsafe fn` here takes the pointers of the FMI function it implements and must be called
//! with pointers as the standard defines them for it (NULL is checked where a careless master
//! may pass it); the exported wrappers pass the importer's through.
#![allow(clippy::missing_safety_doc)]

use crate::fmu_state::{self, Snapshot};
use crate::instance::Instance;
use crate::logger::Logger;
use crate::state::State;
use crate::{Error, Model};
use std::ffi::{c_char, c_void, CStr};
use std::fmt::Debug;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub use crate::status::{Status, DISCARD, ERROR, OK, WARNING};

/// A function of one FMI version's API that takes an instance, with that version's table of
/// the states that allow it.
pub trait ApiCall: Copy + Debug {
    /// The version's prefix of function names, `fmi2` or `fmi3`.
    const PREFIX: &'static str;
    /// Whether the standard allows this call in `state`.
    fn allowed_in(self, state: State) -> bool;
    /// The function's name without prefix, for messages.
    fn name(self) -> String {
        format!("{self:?}")
    }
}

/// Why a call did not return OK: the status, and the message for the log (none for a quiet
/// `Discard`, e.g. a status kind that does not apply).
pub struct Failure {
    pub(crate) status: Status,
    pub(crate) message: String,
}

impl Failure {
    /// A `Discard` that is not logged.
    pub fn quiet_discard() -> Self {
        Failure {
            status: DISCARD,
            message: String::new(),
        }
    }
}

/// The one place an [`Error`] becomes text: its [`report`](Error::report), the chain of
/// messages down to the model's, is the importer's log message.
impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure {
            status: if e.is_discard() { DISCARD } else { ERROR },
            message: e.report(),
        }
    }
}

/// What an entry point's body returns.
pub type Outcome = Result<(), Failure>;

/// The instance behind `c`, if it is one.
///
/// # Safety
/// `c` is NULL or a pointer the importer got from `fmi2Instantiate`/`fmi3Instantiate…` of this
/// library.
pub(crate) unsafe fn instance<'a, M: Model>(c: *mut c_void) -> Option<&'a mut Instance<M>> {
    let instance = unsafe { (c as *mut Instance<M>).as_mut() }?;
    instance.is_valid().then_some(instance)
}

/// Runs `body` for the instance behind `c` when `call` is allowed now, and turns its outcome,
/// or a panic, into a status and a log message.
pub unsafe fn guarded<M: Model, C: ApiCall>(
    c: *mut c_void,
    call: C,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> Status {
    // SAFETY: the importer passes what its instantiate function returned, or NULL (checked).
    let Some(instance) = (unsafe { instance::<M>(c) }) else {
        return ERROR;
    };
    if !call.allowed_in(instance.state()) {
        instance.logger.error(&format!(
            "{}{} is not allowed in state {:?}",
            C::PREFIX,
            call.name(),
            instance.state()
        ));
        return ERROR;
    }
    let name = || format!("{}{}", C::PREFIX, call.name());
    instance
        .logger
        .call(|| format!("{} at t = {}", name(), instance.time()));
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(())) => OK,
        Ok(Err(failure)) => {
            let message = format!("{}: {}", name(), failure.message);
            match failure.status {
                ERROR => instance.logger.error(&message),
                DISCARD if !failure.message.is_empty() => instance.logger.discard(&message),
                _ => {}
            }
            failure.status
        }
        Err(panic) => {
            instance.core.state = State::Error;
            instance.logger.error(&format!(
                "{}: internal error: {}",
                name(),
                panic_message(&panic)
            ));
            ERROR
        }
    }
}

thread_local! {
    /// What the last panic on this thread said, with its place (see [`quiet_panics`]).
    static LAST_PANIC: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Replaces the printing panic hook by one that keeps the message for the importer's logger:
/// an FMU must not write to the importer's stderr. The hook belongs to this library's copy of
/// the standard library, so the importer's own panics are not affected.
pub(crate) fn quiet_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            LAST_PANIC.with(|last| *last.borrow_mut() = Some(info.to_string()));
        }))
    });
}

fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    LAST_PANIC
        .with(|last| last.borrow_mut().take())
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// A slice from a C array; NULL is accepted only for an empty array.
///
/// # Safety
/// When not NULL, `p` points to `n` valid values.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &'static str) -> Result<&'a [T], Error> {
    match (n, p.is_null()) {
        (0, _) => Ok(&[]),
        (_, true) => Err(Error::Null(what)),
        // SAFETY: the caller guarantees `n` values at `p`.
        (_, false) => Ok(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

/// A writable slice from a C array; NULL is accepted only for an empty array.
///
/// # Safety
/// As [`slice()`], writable.
pub unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    what: &'static str,
) -> Result<&'a mut [T], Error> {
    match (n, p.is_null()) {
        (0, _) => Ok(&mut []),
        (_, true) => Err(Error::Null(what)),
        // SAFETY: the caller guarantees `n` writable values at `p`.
        (_, false) => Ok(unsafe { std::slice::from_raw_parts_mut(p, n) }),
    }
}

/// A string argument; NULL and invalid UTF-8 are errors naming `what`.
pub(crate) fn str_arg<'a>(p: *const c_char, what: &'static str) -> Result<&'a str, Error> {
    if p.is_null() {
        return Err(Error::Null(what));
    }
    // SAFETY: FMI strings are NUL-terminated.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Error::NotUtf8(what))
}

/// The common part of `fmi2Instantiate` and `fmi3InstantiateCoSimulation`: `check` looks at the
/// arguments and returns the resource folder; then the instance is built with debug logging as
/// asked. NULL on any error, reported through a logger from `logger`.
pub fn instantiate<M: Model>(
    function: &str,
    logger: impl Fn() -> Logger,
    logging_on: bool,
    check: impl FnOnce(&Logger) -> Result<Option<PathBuf>, Error>,
) -> *mut c_void {
    quiet_panics();
    let mut log = logger();
    let built = catch_unwind(AssertUnwindSafe(|| {
        let resources = check(&log)?;
        log.set_debug_logging(logging_on, &[])?;
        Ok::<_, Error>(resources)
    }));
    match built {
        Ok(Ok(resources)) => Box::into_raw(Box::new(Instance::<M>::new(log, resources))).cast(),
        Ok(Err(error)) => {
            logger().error(&format!("{function}: {}", error.report()));
            std::ptr::null_mut()
        }
        Err(_) => std::ptr::null_mut(),
    }
}

/// `fmi2FreeInstance`, `fmi3FreeInstance`: frees the instance and every FMU state it handed
/// out; a NULL or foreign pointer is left alone.
pub unsafe fn free_instance<M: Model, C: ApiCall>(call: C, c: *mut c_void) {
    let freed = guarded::<M, C>(c, call, |instance| {
        instance.invalidate();
        Ok(())
    });
    if freed == OK {
        // SAFETY: `c` came from Box::into_raw in `instantiate` and is valid (checked above).
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }
}

/// `fmi2SetDebugLogging`, `fmi3SetDebugLogging`: which categories the importer wants (none
/// given: all).
pub unsafe fn set_debug_logging<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    guarded::<M, C>(c, call, |instance| {
        // SAFETY: the importer passes `n` category strings.
        let names = unsafe { slice(categories, n, "categories") }?;
        let names = names
            .iter()
            .map(|&p| str_arg(p, "category"))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(instance.logger.set_debug_logging(on, &names)?)
    })
}

/// `fmi2ExitInitializationMode`, `fmi3ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model, C: ApiCall>(call: C, c: *mut c_void) -> Status {
    guarded::<M, C>(c, call, |instance| Ok(instance.exit_initialization_mode()?))
}

/// `fmi2Terminate`, `fmi3Terminate`.
pub unsafe fn terminate<M: Model, C: ApiCall>(call: C, c: *mut c_void) -> Status {
    guarded::<M, C>(c, call, |instance| {
        instance.terminate();
        Ok(())
    })
}

/// `fmi2Reset`, `fmi3Reset`: back to the instantiated state with the start values.
pub unsafe fn reset<M: Model, C: ApiCall>(call: C, c: *mut c_void) -> Status {
    guarded::<M, C>(c, call, |instance| {
        instance.reset();
        Ok(())
    })
}

/// Getting or setting a type no model variable has (FMI 2.0 String; FMI 3.0 Float32, the small
/// and unsigned integers, String, Binary, Clock): every value reference is unknown, an empty call
/// does nothing.
pub unsafe fn no_variables<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    ty: &'static str,
) -> Status {
    guarded::<M, C>(c, call, |_| {
        // SAFETY: the importer passes `n` references.
        match unsafe { slice(vr, n, "vr") }?.first() {
            Some(&vr) => Err(Error::UnknownTypedReference { ty, vr }.into()),
            None => Ok(()),
        }
    })
}

/// A function whose capability flag says it is not there.
pub unsafe fn unsupported<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    what: &'static str,
) -> Status {
    guarded::<M, C>(c, call, |_| Err(Error::Unsupported(what).into()))
}

/// `fmi2GetFMUstate`, `fmi3GetFMUState`: a new state, or the importer's existing one overwritten.
pub unsafe fn get_fmu_state<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    guarded::<M, C>(c, call, |instance| {
        // SAFETY: the importer passes a place for the state pointer (checked for NULL).
        let slot = unsafe { state.as_mut() }.ok_or(Error::Null("FMUstate"))?;
        let snapshot = instance.snapshot();
        *slot = instance.snapshots.put((*slot).cast(), snapshot).cast();
        Ok(())
    })
}

/// `fmi2SetFMUstate`, `fmi3SetFMUState`: restores a state this instance handed out.
pub unsafe fn set_fmu_state<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    state: *mut c_void,
) -> Status {
    guarded::<M, C>(c, call, |instance| Ok(instance.restore(state.cast())?))
}

/// `fmi2FreeFMUstate`, `fmi3FreeFMUState`: frees a state this instance handed out and sets `*state` to NULL.
pub unsafe fn free_fmu_state<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    guarded::<M, C>(c, call, |instance| {
        // SAFETY: the importer passes a place holding the state pointer (checked for NULL).
        let Some(slot) = (unsafe { state.as_mut() }) else {
            return Err(Error::Null("FMUstate").into());
        };
        if slot.is_null() {
            return Ok(()); // freeing NULL does nothing, as free() does
        }
        instance.snapshots.free((*slot).cast())?;
        *slot = std::ptr::null_mut();
        Ok(())
    })
}

fn serialized<M: Model>(instance: &Instance<M>, state: *mut c_void) -> Result<Vec<u8>, Error> {
    fmu_state::serialize::<M>(instance.snapshots.get(state.cast())?)
}

/// `fmi2SerializedFMUstateSize`, `fmi3SerializedFMUStateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    guarded::<M, C>(c, call, |instance| {
        // SAFETY: the importer passes a place for the size (checked for NULL).
        let size = unsafe { size.as_mut() }.ok_or(Error::Null("size"))?;
        *size = serialized(instance, state)?.len();
        Ok(())
    })
}

/// `fmi2SerializeFMUstate`, `fmi3SerializeFMUState`: into the importer's buffer of exactly that size.
pub unsafe fn serialize_fmu_state<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    guarded::<M, C>(c, call, |instance| {
        let data = serialized(instance, state)?;
        if data.len() > size {
            return Err(Error::BufferTooSmall {
                size,
                needed: data.len(),
            }
            .into());
        }
        // SAFETY: the importer passes `size` writable bytes.
        let out = unsafe { slice_mut(bytes, data.len(), "serializedState") }?;
        out.copy_from_slice(&data);
        Ok(())
    })
}

/// `fmi2DeSerializeFMUstate`, `fmi3DeserializeFMUState`: a new state from bytes, refused unless they are exactly a
/// state this model serialized (header, GUID, digest, validation).
pub unsafe fn deserialize_fmu_state<M: Model, C: ApiCall>(
    call: C,
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    guarded::<M, C>(c, call, |instance| {
        // SAFETY: the importer passes `size` bytes and a place for the state pointer.
        let data = unsafe { slice(bytes, size, "serializedState") }?;
        let slot = unsafe { state.as_mut() }.ok_or(Error::Null("FMUstate"))?;
        let snapshot: Snapshot<M> = fmu_state::deserialize(data)?;
        *slot = instance.snapshots.put((*slot).cast(), snapshot).cast();
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quiet hook runs instead of the printing one and hands the message with its place on.
    #[test]
    fn a_caught_panic_is_reported_with_its_place_and_not_printed() {
        quiet_panics();
        let panic = catch_unwind(|| panic!("boom {}", 7)).unwrap_err();
        let message = panic_message(&panic);
        assert!(message.contains("boom 7"), "{message}");
        assert!(message.contains("src/abi.rs"), "{message}");
        assert_eq!(LAST_PANIC.with(|last| last.borrow().clone()), None);
    }
}
