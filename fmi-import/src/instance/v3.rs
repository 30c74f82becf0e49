//! The FMI 3.0 co-simulation calls. The master's value references are scalars
//! (`description::Element`): an array is read and written whole and the element picked out.

use super::calls::{Call, Calls};
use crate::logger::{record3, Log};
use crate::{Element, Fmu};
use fmi_sys::fmi3::{self as sys, Fmi3Binding};
use std::cell::{Cell, RefCell};
use std::ffi::{c_void, CString};

/// Distinct lists of value references whose [`Layout`] is kept: the master reads and writes
/// the same few lists every step; a caller with more gets the rest computed per call.
const LAYOUTS_KEPT: usize = 32;

/// A live `fmi3Instance`, the start time that `fmi3EnterInitializationMode` takes, and what
/// makes the calls with the master's scalar references allocation-free once warm.
pub struct V3 {
    fmu: Fmu,
    c: sys::fmi3Instance,
    start: Cell<f64>,
    layouts: RefCell<Vec<(Vec<u32>, Layout)>>,
    /// The values of a layout's variables, read or written in one call.
    values: RefCell<Vec<f64>>,
}

/// The FMU's distinct variables behind a list of the master's scalar references, the number of
/// their values, the offset of each scalar in them, and whether any is an array.
#[derive(Debug)]
struct Layout {
    refs: Vec<u32>,
    total: usize,
    offsets: Vec<usize>,
    arrays: bool,
}

impl Layout {
    fn new(elements: &[Element]) -> Self {
        let mut refs: Vec<(u32, usize)> = Vec::new();
        let mut total = 0;
        let offsets = elements
            .iter()
            .map(|e| {
                let start = match refs.iter().position(|(vr, _)| *vr == e.vr) {
                    Some(i) => refs[..i].iter().map(|(_, n)| n).sum(),
                    None => {
                        refs.push((e.vr, e.len));
                        total += e.len;
                        total - e.len
                    }
                };
                start + e.index
            })
            .collect();
        Layout {
            refs: refs.into_iter().map(|(vr, _)| vr).collect(),
            total,
            offsets,
            arrays: elements.iter().any(|e| e.len > 1),
        }
    }
}

const ERROR: u32 = sys::fmi3Status_fmi3Error;

fn call(status: sys::fmi3Status, function: &'static str) -> Call {
    Call { status, function }
}

impl V3 {
    /// `fmi3InstantiateCoSimulation`, without event mode, early return or intermediate update;
    /// `None` when the FMU returns NULL.
    pub fn new(fmu: &Fmu, name: &CString, log: &Log) -> Option<Self> {
        let token = CString::new(fmu.description().guid.clone()).ok()?;
        let resources = CString::new(fmu.resources_path()).ok()?;
        // SAFETY: all strings are valid C strings; the log is boxed by the caller and lives as
        // long as the instance.
        let c = unsafe {
            fmu.v3()?.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                log as *const Log as *mut c_void,
                Some(record3),
                None,
            )
        };
        (!c.is_null()).then(|| V3 {
            fmu: fmu.clone(),
            c,
            start: Cell::new(0.0),
            layouts: RefCell::default(),
            values: RefCell::default(),
        })
    }

    fn b(&self) -> &Fmi3Binding {
        self.fmu
            .v3()
            .expect("an FMI 3.0 instance has an FMI 3.0 binding")
    }

    /// The FMU's element behind each of the master's value references.
    fn elements(&self, vrs: &[u32]) -> Option<Vec<Element>> {
        let vars = &self.fmu.description().variables;
        vrs.iter()
            .map(|&vr| vars.get(vr as usize).and_then(|v| v.element))
            .collect()
    }

    /// `f` with the layout of `vrs` (kept for the next call with the same list) and the values
    /// buffer sized to it; `None` for a reference the FMU does not have.
    fn with_layout<R>(&self, vrs: &[u32], f: impl FnOnce(&Layout, &mut [f64]) -> R) -> Option<R> {
        let mut layouts = self.layouts.borrow_mut();
        let kept = layouts.iter().position(|(k, _)| k == vrs);
        let fresh;
        let layout = match kept {
            Some(i) => &layouts[i].1,
            None => {
                let l = Layout::new(&self.elements(vrs)?);
                if layouts.len() < LAYOUTS_KEPT {
                    layouts.push((vrs.to_vec(), l));
                    &layouts.last().expect("pushed").1
                } else {
                    fresh = l;
                    &fresh
                }
            }
        };
        let mut values = self.values.borrow_mut();
        values.clear();
        values.resize(layout.total, f64::NAN);
        Some(f(layout, &mut values))
    }

    fn get_float64(&self, vrs: &[u32], out: &mut [f64]) -> u32 {
        // SAFETY: `out` holds the values of all of `vrs`.
        unsafe {
            self.b()
                .fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        }
    }
}

// SAFETY (every call below): `c` is a live instance of this binding and every buffer holds the
// number of elements passed with it.
impl Calls for V3 {
    fn prefix(&self) -> &'static str {
        "fmi3"
    }
    fn setup(&self, start: f64) -> Call {
        self.start.set(start);
        call(sys::fmi3Status_fmi3OK, "fmi3EnterInitializationMode")
    }
    fn enter_initialization(&self) -> Call {
        let s = unsafe {
            self.b()
                .fmi3EnterInitializationMode(self.c, false, 0.0, self.start.get(), false, 0.0)
        };
        call(s, "fmi3EnterInitializationMode")
    }
    fn exit_initialization(&self) -> Call {
        let s = unsafe { self.b().fmi3ExitInitializationMode(self.c) };
        call(s, "fmi3ExitInitializationMode")
    }
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Call {
        self.with_layout(vrs, |l, all| {
            let s = self.get_float64(&l.refs, all);
            for (o, &at) in out.iter_mut().zip(&l.offsets) {
                *o = all[at];
            }
            call(s, "fmi3GetFloat64")
        })
        .unwrap_or(call(ERROR, "fmi3GetFloat64"))
    }
    /// An element of an array is set by writing the whole array, the other elements as read.
    fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Call {
        self.with_layout(vrs, |l, all| {
            if l.arrays {
                let s = self.get_float64(&l.refs, all);
                if s != sys::fmi3Status_fmi3OK {
                    return call(s, "fmi3GetFloat64");
                }
            }
            for (&v, &at) in values.iter().zip(&l.offsets) {
                all[at] = v;
            }
            let s = unsafe {
                self.b().fmi3SetFloat64(
                    self.c,
                    l.refs.as_ptr(),
                    l.refs.len(),
                    all.as_ptr(),
                    l.total,
                )
            };
            call(s, "fmi3SetFloat64")
        })
        .unwrap_or(call(ERROR, "fmi3SetFloat64"))
    }
    fn output_rates(&self, vrs: &[u32], out: &mut [f64]) -> Call {
        let Some(elements) = self.elements(vrs).filter(|e| e.iter().all(|e| e.len == 1)) else {
            return call(ERROR, "fmi3GetOutputDerivatives");
        };
        let refs: Vec<u32> = elements.iter().map(|e| e.vr).collect();
        let orders = vec![1; refs.len()];
        let s = unsafe {
            self.b().fmi3GetOutputDerivatives(
                self.c,
                refs.as_ptr(),
                refs.len(),
                orders.as_ptr(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        call(s, "fmi3GetOutputDerivatives")
    }
    /// FMI 3.0 co-simulation has no input derivatives.
    fn set_input_rates(&self, _vrs: &[u32], _values: &[f64]) -> Call {
        call(ERROR, "fmi3SetInputDerivatives (FMI 3.0 has none)")
    }
    fn set_integer(&self, vr: u32, value: i32) -> Call {
        let Some(e) = self.elements(&[vr]).and_then(|e| e.first().copied()) else {
            return call(ERROR, "fmi3SetInt32");
        };
        let var = &self.fmu.description().variables[vr as usize];
        if matches!(var.kind, crate::VarType::Enumeration(_)) {
            let v = i64::from(value);
            let s = unsafe { self.b().fmi3SetInt64(self.c, &e.vr, 1, &v, 1) };
            return call(s, "fmi3SetInt64");
        }
        let s = unsafe { self.b().fmi3SetInt32(self.c, &e.vr, 1, &value, 1) };
        call(s, "fmi3SetInt32")
    }
    fn set_boolean(&self, vr: u32, value: bool) -> Call {
        let Some(e) = self.elements(&[vr]).and_then(|e| e.first().copied()) else {
            return call(ERROR, "fmi3SetBoolean");
        };
        let s = unsafe { self.b().fmi3SetBoolean(self.c, &e.vr, 1, &value, 1) };
        call(s, "fmi3SetBoolean")
    }
    fn do_step(&self, t: f64, h: f64) -> Call {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
        let s = unsafe {
            self.b().fmi3DoStep(
                self.c,
                t,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        call(s, "fmi3DoStep")
    }
    fn get_state(&self, state: &mut *mut c_void) -> Call {
        let s = unsafe { self.b().fmi3GetFMUState(self.c, state) };
        call(s, "fmi3GetFMUState")
    }
    fn set_state(&self, state: *mut c_void) -> Call {
        let s = unsafe { self.b().fmi3SetFMUState(self.c, state) };
        call(s, "fmi3SetFMUState")
    }
    fn free_state(&self, state: &mut *mut c_void) -> Call {
        let s = unsafe { self.b().fmi3FreeFMUState(self.c, state) };
        call(s, "fmi3FreeFMUState")
    }
}

impl Drop for V3 {
    fn drop(&mut self) {
        // SAFETY: `c` is live and freed once; the binding outlives it (the `Fmu` is held).
        unsafe { self.b().fmi3FreeInstance(self.c) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_layout_reads_each_variable_once_and_finds_every_scalar_in_it() {
        let e = |vr, index, len| Element { vr, index, len };
        // A scalar, two elements of one 3-array, the scalar again.
        let l = Layout::new(&[e(7, 0, 1), e(9, 2, 3), e(9, 0, 3), e(7, 0, 1)]);
        assert_eq!(l.refs, vec![7, 9]);
        assert_eq!(l.total, 4);
        assert_eq!(l.offsets, vec![0, 3, 1, 0]);
        assert!(l.arrays);
        assert!(!Layout::new(&[e(1, 0, 1), e(2, 0, 1)]).arrays);
    }
}
