//! The Rust core of the Python package `flexarm`: an FMU pair opened once, and runs of the
//! co-simulation master (`cosim::run`) with the GIL released, so that threads and Dask workers
//! simulate in parallel.

use cosim::{Error, Scenario, Scheme};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyString};
use std::collections::BTreeMap;
use std::path::PathBuf;

create_exception!(
    _core,
    SimulationError,
    PyRuntimeError,
    "A run or an FMU failed; for an FMU call, `fmu`, `call`, `status` and `log` say which and why."
);

/// The two FMUs, unpacked, loaded and checked against the contract once; each run instantiates
/// them afresh, so one pair serves any number of runs.
#[pyclass(frozen, name = "Fmus")]
struct PyFmus {
    fmus: cosim::Fmus,
    /// The files, whose modelDescription.xml the Python side reads for declared ranges.
    paths: (PathBuf, PathBuf),
}

#[pymethods]
impl PyFmus {
    #[new]
    fn new(py: Python<'_>, actuator: PathBuf, arm: PathBuf) -> PyResult<Self> {
        let fmus = py
            .detach(|| cosim::Fmus::open(&actuator, &arm))
            .map_err(|e| simulation_error(py, e))?;
        Ok(PyFmus {
            fmus,
            paths: (actuator, arm),
        })
    }

    /// (actuator, arm): the files the pair was opened from.
    #[getter]
    fn paths(&self) -> (PathBuf, PathBuf) {
        self.paths.clone()
    }
}

/// What a run returns to Python: column names, the samples column after column as native
/// f64 bytes, and the run's cost (steps, FMU steps, steps accepted above the adaptive scheme's
/// tolerance, wall time s).
type Run = (Vec<String>, Py<PyBytes>, (usize, usize, usize, f64));

/// Runs a scenario (TOML text; the paper's when absent) with parameter overrides per FMU and
/// optional scheme, macro step and stop time.
#[pyfunction]
#[pyo3(signature = (fmus, scenario=None, actuator=None, arm=None, scheme=None, macro_step=None, stop_time=None))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    fmus: &PyFmus,
    scenario: Option<(String, String)>,
    actuator: Option<&Bound<'_, PyDict>>,
    arm: Option<&Bound<'_, PyDict>>,
    scheme: Option<String>,
    macro_step: Option<f64>,
    stop_time: Option<f64>,
) -> PyResult<Run> {
    let fail = |e: Error| simulation_error(py, e);
    let mut s = match scenario {
        Some((text, origin)) => Scenario::parse(&text, &origin).map_err(fail)?,
        None => Scenario::paper(),
    };
    s.actuator.parameters.extend(overrides(actuator)?);
    s.arm.parameters.extend(overrides(arm)?);
    if let Some(h) = macro_step {
        s = s.with_macro_step(h).map_err(fail)?;
    }
    if let Some(t) = stop_time {
        s = s.with_stop_time(t).map_err(fail)?;
    }
    let scheme = match scheme {
        Some(name) => name.parse::<Scheme>().map_err(fail)?,
        None => s.scheme,
    };
    let results = py.detach(|| cosim::run(&s, &fmus.fmus, scheme));
    if let Some(e) = results.error {
        return Err(fail(e));
    }
    let mut bytes = Vec::with_capacity(8 * results.columns.len() * results.len());
    for v in results.data.iter().flatten() {
        bytes.extend_from_slice(&v.to_ne_bytes());
    }
    let st = results.stats;
    Ok((
        results.columns,
        PyBytes::new(py, &bytes).unbind(),
        (st.steps, st.fmu_steps, st.forced, st.wall_time),
    ))
}

/// A dict of parameter name → bool, int, float or str, as a scenario's `[*.parameters]`.
fn overrides(d: Option<&Bound<'_, PyDict>>) -> PyResult<BTreeMap<String, toml::Value>> {
    let Some(d) = d else {
        return Ok(BTreeMap::new());
    };
    d.iter()
        .map(|(k, v)| {
            let name: String = k.extract()?;
            let value = if v.is_instance_of::<PyBool>() {
                toml::Value::Boolean(v.extract()?)
            } else if v.is_instance_of::<PyString>() {
                toml::Value::String(v.extract()?)
            } else if v.is_instance_of::<PyFloat>() {
                toml::Value::Float(v.extract()?)
            } else if let Ok(n) = v.extract::<i64>() {
                toml::Value::Integer(n)
            } else if let Ok(x) = v.extract::<f64>() {
                toml::Value::Float(x)
            } else {
                return Err(PyTypeError::new_err(format!(
                    "parameter `{name}`: {} is not a bool, int, float or str",
                    v.repr()?
                )));
            };
            Ok((name, value))
        })
        .collect()
}

/// The master's error as a `SimulationError` with its whole chain of messages; an FMU call's
/// also as attributes.
fn simulation_error(py: Python<'_>, e: Error) -> PyErr {
    let err = SimulationError::new_err(cosim::report(&e));
    if let Error::Import(fmi_import::Error::Call {
        instance,
        call,
        status,
        log,
    }) = e
    {
        let value = err.value(py);
        for (name, text) in [
            ("fmu", instance),
            ("call", call),
            ("status", status.to_string()),
            ("log", log),
        ] {
            // Setting an attribute on a fresh exception instance cannot fail.
            let _ = value.setattr(name, text);
        }
    }
    err
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFmus>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("DIST", concat!(env!("CARGO_MANIFEST_DIR"), "/../dist"))?;
    Ok(())
}
