//! Reference results inside an FMU, laid out as the FMI layered standard for references (LS-Ref,
//! draft 1.0.0-alpha.1) with its experiments in the MA-HS-Experiments format:
//! [`FOLDER`] holds the manifest, `experiments.xml` and, per [`Case`], `<case>_in.csv` (every input
//! of the FMU, one row per communication point) and `<case>_out.csv` (every real output there).
//!
//! [`run`] drives the packaged FMU through the importer `fmi-import` exactly as FMPy's `simulate_fmu` does,
//! so that FMPy reproduces the results bit for bit: the inputs of row 0 set in Initialization
//! Mode, then for each k the inputs of row k set, the step from tₖ = k·h to tₖ₊₁ taken (its size
//! tₖ₊₁ − tₖ, as FMPy computes it), and the outputs read at tₖ₊₁.

use crate::error::Error;
use fmi_export_build::escape;
use fmi_import::{Fmu, Instance, ModelDescription, VarType};
use fmi_package::archive::Entry;
use std::path::Path;

/// Where the files live inside the FMU.
pub const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// One reference experiment: `steps` steps of `step` seconds from 0, each input a column of
/// `steps + 1` values (one per communication point).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub name: String,
    pub description: String,
    pub step: f64,
    pub steps: usize,
    pub inputs: Vec<(String, Vec<f64>)>,
}

/// Each input a `model_description` declares, in its order, with its start value (0 where it
/// has none): what [`Case::complete`] fills in.
pub fn declared_inputs(model_description: &str) -> Result<Vec<(String, f64)>, Error> {
    let md = ModelDescription::parse(model_description, "modelDescription.xml")
        .map_err(|e| Error::Description(Box::new(e)))?;
    let inputs = md.variables.into_iter().filter(|v| v.causality == "input");
    Ok(inputs.map(|v| (v.name, v.start.unwrap_or(0.0))).collect())
}

impl Case {
    /// A case whose inputs are functions of time, sampled at tₖ = k·`step`.
    pub fn of(
        name: &str,
        description: &str,
        step: f64,
        steps: usize,
        inputs: &[(&str, &dyn Fn(f64) -> f64)],
    ) -> Self {
        let column = |f: &dyn Fn(f64) -> f64| (0..=steps).map(|k| f(time(k, step))).collect();
        Case {
            name: name.into(),
            description: description.into(),
            step,
            steps,
            inputs: inputs
                .iter()
                .map(|(n, f)| (n.to_string(), column(*f)))
                .collect(),
        }
    }

    /// The same case with a column for each of `declared` (name, start value), in that order:
    /// those the case does not set hold their start value. An input it sets that is not declared
    /// is an error.
    pub fn complete<'a>(
        mut self,
        declared: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Self, Error> {
        let mut given = std::mem::take(&mut self.inputs);
        for (name, start) in declared {
            let column = match given.iter().position(|(n, _)| n == name) {
                Some(i) => given.remove(i).1,
                None => vec![start; self.steps + 1],
            };
            self.inputs.push((name.to_string(), column));
        }
        match given.first() {
            Some((name, _)) => Err(Error::NotAnInput {
                case: self.name.clone(),
                input: name.clone(),
            }),
            None => Ok(self),
        }
    }

    fn stop_time(&self) -> f64 {
        time(self.steps, self.step)
    }
}

/// tₖ, computed (not accumulated) as FMPy and the master do.
fn time(k: usize, step: f64) -> f64 {
    k as f64 * step
}

/// Columns of numbers, the first `time`, written as CSV with every value in its shortest form that
/// reads back to the same `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn csv(&self) -> String {
        let mut text = self.columns.join(",");
        text.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        text
    }

    /// The inputs of `case` as a table.
    fn inputs(case: &Case) -> Self {
        let mut columns = vec!["time".to_string()];
        columns.extend(case.inputs.iter().map(|(n, _)| n.clone()));
        let row = |k: usize| {
            let mut row = vec![time(k, case.step)];
            row.extend(case.inputs.iter().map(|(_, c)| c[k]));
            row
        };
        Table {
            columns,
            rows: (0..=case.steps).map(row).collect(),
        }
    }
}

/// Runs `case` on the FMU at `path`: every real output at every communication point.
pub fn run(path: &Path, case: &Case) -> Result<Table, Error> {
    let failed = |source| Error::Reference {
        fmu: path.into(),
        case: case.name.clone(),
        source: Box::new(source),
    };
    let fmu = Fmu::open(path).map_err(failed)?;
    let outputs: Vec<_> = fmu
        .description()
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.kind == VarType::Real)
        .map(|v| (v.name.clone(), v.vr))
        .collect();
    let instance = fmu.instantiate(&case.name).map_err(failed)?;
    let inputs = case
        .inputs
        .iter()
        .map(|(n, _)| instance.vr(n))
        .collect::<fmi_import::Result<Vec<_>>>()
        .map_err(failed)?;
    let mut columns = vec!["time".to_string()];
    columns.extend(outputs.iter().map(|(n, _)| n.clone()));
    let vrs: Vec<u32> = outputs.iter().map(|(_, vr)| *vr).collect();
    let rows = steps(&instance, case, &inputs, &vrs).map_err(failed)?;
    Ok(Table { columns, rows })
}

/// The time loop of [`run`]: one row of (time, outputs) per communication point.
fn steps(
    i: &Instance,
    case: &Case,
    inputs: &[u32],
    outputs: &[u32],
) -> fmi_import::Result<Vec<Vec<f64>>> {
    let mut values = vec![0.0; inputs.len()];
    let mut set = |k: usize| {
        for (v, (_, column)) in values.iter_mut().zip(&case.inputs) {
            *v = column[k];
        }
        i.set_reals(inputs, &values)
    };
    let sample = |t: f64| -> fmi_import::Result<Vec<f64>> {
        let mut row = vec![t; outputs.len() + 1];
        i.get_reals(outputs, &mut row[1..])?;
        Ok(row)
    };
    i.setup(0.0)?;
    i.enter_initialization()?;
    set(0)?;
    i.exit_initialization()?;
    let mut rows = vec![sample(0.0)?];
    for k in 0..case.steps {
        let (t, next) = (time(k, case.step), time(k + 1, case.step));
        set(k)?;
        i.do_step(t, next - t)?;
        rows.push(sample(next)?);
    }
    Ok(rows)
}

/// The files of `runs` (each case with its result), under [`FOLDER`].
pub fn entries(runs: &[(Case, Table)]) -> Vec<Entry> {
    let mut entries = vec![
        Entry::file(format!("{FOLDER}/fmi-ls-manifest.xml"), MANIFEST),
        Entry::file(format!("{FOLDER}/experiments.xml"), experiments(runs)),
    ];
    for (case, result) in runs {
        let file = |suffix: &str| format!("{FOLDER}/{}_{suffix}.csv", case.name);
        entries.push(Entry::file(file("in"), Table::inputs(case).csv()));
        entries.push(Entry::file(file("out"), result.csv()));
    }
    entries
}

/// The LS-Ref manifest: the experiments file is the one related file, its experiments to be
/// replayed and compared (role `experiment/validation`).
const MANIFEST: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest" fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref" fmi-ls:fmi-ls-version="1.0.0-alpha.1" fmi-ls:fmi-ls-description="Layered Standard providing information on related files included in an FMU.">
  <Related type="application/x-ma-hs-experiments" source="experiments.xml" role="experiment/validation" description="Runs of this FMU on given inputs: every input set before the step from each communication point, every real output read at each point"/>
</fmiReferences>
"#;

/// The MA-HS-Experiments file: one transient experiment per case, its stimuli and references.
fn experiments(runs: &[(Case, Table)]) -> String {
    let mut xml = String::from(concat!(
        r#"<?xml version="1.0" encoding="UTF-8"?>"#,
        "\n",
        r#"<Experiments xmlns="http://modelica.org/HSExperiments1/HSExperiments" name="references">"#,
        "\n",
    ));
    for (case, _) in runs {
        xml.push_str(&format!(
            concat!(
                "  <TransientExperiment name=\"{n}\" description=\"{d}\" startTime=\"0\" ",
                "stopTime=\"{stop:?}\" stepSize=\"{h:?}\">\n",
                "    <Stimuli source=\"{n}_in.csv\" type=\"text/csv\"/>\n",
                "    <References source=\"{n}_out.csv\" type=\"text/csv\"/>\n",
                "  </TransientExperiment>\n"
            ),
            n = case.name,
            d = escape(&case.description),
            stop = case.stop_time(),
            h = case.step,
        ));
    }
    xml.push_str("</Experiments>\n");
    xml
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case() -> Case {
        Case::of("c", "a <case>", 0.1, 3, &[("u", &|t| 2.0 * t)])
    }

    #[test]
    fn a_case_is_completed_in_declared_order_with_start_values() {
        let done = case().complete([("v", 7.0), ("u", 0.0)]).unwrap();
        let names: Vec<_> = done.inputs.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["v", "u"]);
        assert_eq!(done.inputs[0].1, [7.0; 4]);
        assert_eq!(done.inputs[1].1, [0.0, 0.2, 0.4, 2.0 * (3.0 * 0.1)]);
        let err = case().complete([("v", 7.0)]).unwrap_err().to_string();
        assert!(err.contains("`u` is no input"), "{err}");
    }

    #[test]
    fn the_declared_inputs_come_with_their_start_values() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" guid="{g}">
            <CoSimulation modelIdentifier="M"/><ModelVariables>
            <ScalarVariable name="p" valueReference="0" causality="parameter"><Real start="3"/></ScalarVariable>
            <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0.25"/></ScalarVariable>
            <ScalarVariable name="b" valueReference="2" causality="input"><Boolean start="true"/></ScalarVariable>
            <ScalarVariable name="w" valueReference="3" causality="input"><Real/></ScalarVariable>
            </ModelVariables></fmiModelDescription>"#;
        let want = [("u", 0.25), ("b", 1.0), ("w", 0.0)];
        let want: Vec<_> = want.iter().map(|(n, v)| (n.to_string(), *v)).collect();
        assert_eq!(declared_inputs(xml).unwrap(), want);
        assert!(declared_inputs("<unclosed").is_err());
    }

    #[test]
    fn the_files_name_each_other_and_read_back_exactly() {
        let result = Table {
            columns: vec!["time".into(), "y".into()],
            rows: (0..=3).map(|k| vec![time(k, 0.1), 1.0 / 3.0]).collect(),
        };
        let entries = entries(&[(case(), result)]);
        let text = |name: &str| {
            let e = entries
                .iter()
                .find(|e| e.name == format!("{FOLDER}/{name}"));
            String::from_utf8(e.expect(name).bytes.clone()).unwrap()
        };
        assert!(text("fmi-ls-manifest.xml").contains(r#"source="experiments.xml""#));
        let xml = text("experiments.xml");
        assert!(xml.contains(r#"description="a &lt;case&gt;""#), "{xml}");
        assert!(xml.contains(r#"source="c_in.csv""#) && xml.contains(r#"source="c_out.csv""#));
        let out = text("c_out.csv");
        let last: Vec<f64> = out
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(last, [3.0 * 0.1, 1.0 / 3.0]);
        assert_eq!(text("c_in.csv").lines().next(), Some("time,u"));
    }
}
