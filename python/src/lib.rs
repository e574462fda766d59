//! touchdown's Python package, native half (`touchdown._touchdown`).
//!
//! Thin on purpose: each function takes the command's arguments as the
//! command line spells them (the Python half turns keyword arguments into
//! flags), parses them with the CLI's own parser, runs the command's
//! library half with the GIL released, and hands back the report as the
//! JSON `--json` prints and the samples or rows as pyarrow tables through
//! the Arrow C stream interface (no copy). A damper law written in Python
//! enters as the crate's custom law, its callback taking the GIL each step.

use arrow::ffi_stream::FFI_ArrowArrayStream;
use arrow::record_batch::{RecordBatch, RecordBatchIterator};
use clap::Parser;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::panic::AssertUnwindSafe;
use std::sync::{Arc, Mutex};
use touchdown::cli::commands;
use touchdown::cli::{BindingLaw, Cli, Command as CliCommand};
use touchdown::damper::custom::{Command, CustomInput, CustomSettings, LawHook};
use touchdown::error::Error;

/// What a Python law is shown at each step's start.
#[pyclass(frozen, name = "StrutState", module = "touchdown")]
struct StrutState {
    /// Stroke (m): 0 at first contact, positive in compression.
    #[pyo3(get)]
    stroke: f64,
    /// Stroke rate (m/s), positive while the strut compresses.
    #[pyo3(get)]
    stroke_rate: f64,
    /// The body's own velocity along the strut at the hip (m/s), toward
    /// the foot: what a skyhook damps.
    #[pyo3(get)]
    body_rate: f64,
    /// Time since the first sample (s).
    #[pyo3(get)]
    time: f64,
    /// The MR device's field-off coefficient (N s/m).
    #[pyo3(get)]
    c_min: f64,
    /// The MR device's field-on coefficient for this strut (N s/m).
    #[pyo3(get)]
    c_max: f64,
}

#[pymethods]
impl StrutState {
    fn __repr__(&self) -> String {
        format!(
            "StrutState(stroke={}, stroke_rate={}, body_rate={}, time={}, c_min={}, c_max={})",
            self.stroke, self.stroke_rate, self.body_rate, self.time, self.c_min, self.c_max
        )
    }
}

/// Unwinds a landing out of a Python law that raised; the error itself
/// waits in the hook's slot.
struct LawRaised;

/// A Python callable as the crate's custom law.
struct PyLaw {
    function: Py<PyAny>,
    /// The first exception the callable raised, for the caller to re-raise.
    raised: Arc<Mutex<Option<PyErr>>>,
}

thread_local! {
    /// Whether this thread keeps its Python thread state between calls.
    static KEPT: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Keep the calling thread's Python thread state alive after the law
/// returns. Attaching from a thread Python did not start (a campaign's
/// worker) creates a thread state and detaching deletes it again: measured
/// 5 us a call, 15x the call itself. One more `PyGILState_Ensure` that is
/// never released keeps it (the GIL is still released on every return);
/// the interpreter frees it when it finalizes.
fn keep_thread_state(_py: Python<'_>) {
    KEPT.with(|kept| {
        if !kept.replace(true) {
            // SAFETY: the thread is attached (we hold `_py`), so this only
            // counts one more holder of its thread state.
            unsafe { pyo3::ffi::PyGILState_Ensure() };
        }
    });
}

impl LawHook for PyLaw {
    fn command(&self, input: &CustomInput) -> f64 {
        let outcome = Python::attach(|py| -> PyResult<f64> {
            keep_thread_state(py);
            let state = StrutState {
                stroke: input.strut.stroke,
                stroke_rate: input.strut.stroke_rate,
                body_rate: input.strut.body_rate,
                time: input.time_s,
                c_min: input.c_min_ns_per_m,
                c_max: input.c_max_ns_per_m,
            };
            self.function.call1(py, (state,))?.extract::<f64>(py)
        });
        match outcome {
            Ok(value) => value,
            Err(e) => {
                let mut slot = self.raised.lock().unwrap_or_else(|p| p.into_inner());
                slot.get_or_insert(e);
                drop(slot);
                // No panic message: the landing stops and the caller raises.
                std::panic::resume_unwind(Box::new(LawRaised))
            }
        }
    }
}

/// The custom law a Python call hands in, and where its exception lands.
struct Binding {
    law: Option<BindingLaw>,
    raised: Arc<Mutex<Option<PyErr>>>,
}

impl Binding {
    fn new(law: Option<(Py<PyAny>, String)>, alone: bool) -> PyResult<Self> {
        let raised = Arc::new(Mutex::new(None));
        let law = match law {
            None => None,
            Some((function, command)) => {
                let command = match command.as_str() {
                    "coefficient" => Command::Coefficient,
                    "force" => Command::Force,
                    other => {
                        return Err(PyValueError::new_err(format!(
                            "Law(returns={other:?}): a law returns \"coefficient\" (N s/m) or \
                             \"force\" (N)"
                        )));
                    }
                };
                Some(BindingLaw {
                    settings: CustomSettings {
                        hook: Arc::new(PyLaw {
                            function,
                            raised: raised.clone(),
                        }),
                        command,
                    },
                    alone,
                })
            }
        };
        Ok(Binding { law, raised })
    }

    /// Run `work` without the GIL; a law's exception comes back as itself
    /// (its traceback kept), an input error as a ValueError with the
    /// message the command line prints.
    fn run<T: Send>(
        &self,
        py: Python<'_>,
        work: impl FnOnce() -> Result<T, Error> + Send,
    ) -> PyResult<T> {
        let outcome = py.detach(|| std::panic::catch_unwind(AssertUnwindSafe(work)));
        match outcome {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(e)) => Err(PyValueError::new_err(e.to_string())),
            Err(payload) => match self.raised.lock().unwrap_or_else(|p| p.into_inner()).take() {
                // rayon carries a worker's payload across as it was.
                Some(e) if payload.is::<LawRaised>() => Err(e),
                _ => std::panic::resume_unwind(payload),
            },
        }
    }
}

/// The command line `argv` (without the program's name) as parsed by the
/// CLI's own parser; its message when it does not parse.
fn parse(argv: Vec<String>) -> PyResult<CliCommand> {
    let line = std::iter::once("touchdown".to_string()).chain(argv);
    match Cli::try_parse_from(line) {
        Ok(cli) => Ok(cli.command),
        Err(e) => {
            let text = e.render().to_string();
            let text = text.strip_prefix("error: ").unwrap_or(&text);
            Err(PyValueError::new_err(text.trim_end().to_string()))
        }
    }
}

/// A batch as a pyarrow Table, through the C stream interface.
fn to_pyarrow(py: Python<'_>, batch: RecordBatch) -> PyResult<Py<PyAny>> {
    let schema = batch.schema();
    let reader = RecordBatchIterator::new([Ok(batch)], schema);
    let mut stream = Box::new(FFI_ArrowArrayStream::new(Box::new(reader)));
    let address = std::ptr::addr_of_mut!(*stream) as usize;
    let pyarrow = py.import("pyarrow")?;
    // pyarrow moves the stream out of the struct (leaving it released),
    // so dropping the box after is safe.
    let reader = pyarrow
        .getattr("RecordBatchReader")?
        .call_method1("_import_from_c", (address,))?;
    Ok(reader.call_method0("read_all")?.unbind())
}

fn arrow_error(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// What `land` hands the Python half: the report's JSON, each law's name
/// and samples table, the recording's path if one was written.
type Landing = (String, Vec<(String, Py<PyAny>)>, Option<String>);

/// Land the command line `argv` names, with a Python law if given.
#[pyfunction]
#[pyo3(signature = (argv, law=None, alone=false))]
fn land(
    py: Python<'_>,
    argv: Vec<String>,
    law: Option<(Py<PyAny>, String)>,
    alone: bool,
) -> PyResult<Landing> {
    let CliCommand::Land(mut args) = parse([vec!["land".into()], argv].concat())? else {
        unreachable!("parsed as land")
    };
    let binding = Binding::new(law, alone)?;
    args.custom = binding.law.clone();
    let (landed, recorded) = binding.run(py, || {
        let landed = commands::land::land(&args)?;
        let recorded = commands::land::record(&landed, &args.recording)?;
        Ok((landed, recorded))
    })?;
    let json = touchdown::sink::json(&landed.report);
    let batches: Vec<RecordBatch> = match &landed.samples {
        commands::land::Samples::OneDof(traces) => traces
            .iter()
            .map(touchdown::sink::arrow::trace_batch)
            .collect::<Result<_, _>>(),
        commands::land::Samples::ThreeD { frames, .. } => frames
            .iter()
            .map(|f| touchdown::sink::arrow::frames_batch(f))
            .collect::<Result<_, _>>(),
    }
    .map_err(arrow_error)?;
    let traces = landed
        .kinds
        .iter()
        .zip(batches)
        .map(|(k, b)| Ok((k.name().to_string(), to_pyarrow(py, b)?)))
        .collect::<PyResult<_>>()?;
    let recording = recorded.and_then(|t| match t {
        touchdown::sink::rerun::RecordingTarget::File(p) => Some(p.display().to_string()),
        touchdown::sink::rerun::RecordingTarget::Spawn => None,
    });
    Ok((json, traces, recording))
}

/// A campaign: (its summary's JSON, its rows).
#[pyfunction]
#[pyo3(signature = (argv, law=None, alone=false))]
fn batch(
    py: Python<'_>,
    argv: Vec<String>,
    law: Option<(Py<PyAny>, String)>,
    alone: bool,
) -> PyResult<(String, Py<PyAny>)> {
    let CliCommand::Batch(mut args) = parse([vec!["batch".into()], argv].concat())? else {
        unreachable!("parsed as batch")
    };
    let binding = Binding::new(law, alone)?;
    args.custom = binding.law.clone();
    let (_, _, rows) = binding.run(py, || commands::batch::landed(&args))?;
    let summary = touchdown::campaign::summary::summarise(&rows)
        .ok_or_else(|| PyValueError::new_err("the campaign landed no rows"))?;
    let table = touchdown::sink::arrow::campaign_batch(&rows).map_err(arrow_error)?;
    Ok((touchdown::sink::json(&summary), to_pyarrow(py, table)?))
}

/// An envelope: (its report's JSON, its rows).
#[pyfunction]
#[pyo3(signature = (argv, law=None, alone=false))]
fn envelope(
    py: Python<'_>,
    argv: Vec<String>,
    law: Option<(Py<PyAny>, String)>,
    alone: bool,
) -> PyResult<(String, Py<PyAny>)> {
    let CliCommand::Envelope(mut args) = parse([vec!["envelope".into()], argv].concat())? else {
        unreachable!("parsed as envelope")
    };
    let binding = Binding::new(law, alone)?;
    args.custom = binding.law.clone();
    let (e, rows) = binding.run(py, || commands::envelope::landed(&args))?;
    let report = touchdown::study::envelope::EnvelopeReport::new(&e, &rows);
    let table = touchdown::sink::arrow::serde_batch(&rows).map_err(arrow_error)?;
    Ok((touchdown::sink::json(&report), to_pyarrow(py, table)?))
}

/// The study's Table 2: (its report's JSON, its rows as `table --csv`).
#[pyfunction]
fn table(py: Python<'_>, argv: Vec<String>) -> PyResult<(String, Py<PyAny>)> {
    let CliCommand::Table(args) = parse([vec!["table".into()], argv].concat())? else {
        unreachable!("parsed as table")
    };
    let binding = Binding::new(None, false)?;
    let report = binding.run(py, || {
        let (vehicle, scenarios, report) = commands::table::landed(&args)?;
        if let Some(path) = &args.rrd {
            let target = touchdown::sink::rerun::RecordingTarget::File(path.clone());
            commands::table::record(&vehicle, &scenarios, &target)?;
        }
        Ok(report)
    })?;
    let rows = touchdown::sink::arrow::columns_batch(
        &touchdown::sink::columns::TABLE_2,
        &report.scenarios,
    )
    .map_err(arrow_error)?;
    Ok((touchdown::sink::json(&report), to_pyarrow(py, rows)?))
}

/// touchdown's native half: the commands as functions of their flags.
#[pymodule]
fn _touchdown(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<StrutState>()?;
    m.add_function(wrap_pyfunction!(land, m)?)?;
    m.add_function(wrap_pyfunction!(batch, m)?)?;
    m.add_function(wrap_pyfunction!(envelope, m)?)?;
    m.add_function(wrap_pyfunction!(table, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
