//! `bernstein._core`: the Rust side of the Python package. Each call parses its keyword
//! arguments as the command line's options (the same clap definitions: one set of names,
//! one validation), runs on a worker thread with the GIL released, answers Ctrl-C
//! (KeyboardInterrupt) and reports progress to an optional callback; the results come
//! back as the command line's JSON and, for learning runs, as numpy arrays.

use std::convert::Infallible;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::Duration;

use clap::{Args, FromArgMatches};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use bernstein::experiments::learning::run::{learn, setup_within_memory};
use bernstein::experiments::settings_args::{DURATION_FIELD, OptionNames, SettingsArgs, Spelling};
use bernstein::experiments::{Cancel, CliError};
use bernstein::registry;
use bernstein::sim::TrialRecord;
use bernstein::sim::paper::ilc::check_trial_count;

/// The allocator of the command line, so that the numbers are its.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The options of a learning run (`bernstein run` without its files).
#[derive(Debug, Args)]
struct RunOptions {
    #[command(flatten)]
    settings: SettingsArgs,
    /// Number of learning trials (1 ..= 10 000).
    #[arg(long, default_value_t = 10)]
    trials: usize,
    /// The duration T [s] of the task (as `bernstein run --duration`).
    #[arg(long, value_name = "T")]
    duration: Option<f64>,
}

/// A command's options (`argv`, without the program's name) parsed by `command`; a
/// mistake is a ValueError naming the option.
fn parse(command: clap::Command, argv: &[String]) -> PyResult<clap::ArgMatches> {
    let name = command.get_name().to_string();
    command
        .no_binary_name(true)
        .disable_help_flag(true)
        .try_get_matches_from(argv)
        .map_err(|e| {
            let text = e.render().to_string();
            let line = text.lines().next().unwrap_or("").trim();
            let line = line.strip_prefix("error: ").unwrap_or(line);
            PyValueError::new_err(format!("{name}: {line}"))
        })
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(bernstein::output::short_numbers(&format!("{e:#}")))
}

/// A job for the worker thread.
type Job = Box<dyn FnOnce() + Send>;

/// Hands `job` to the one worker thread, started on first use and kept: its memory stays
/// warm from call to call (a fresh thread's allocator would touch new pages every time).
/// Calls from several Python threads run one after another. The worker runs every job in
/// a thread pool of its own (for the work spread over the cores), and a process forked
/// from this one (a `ProcessPoolExecutor`'s worker) starts its own worker and pool: the
/// parent's threads are not in the child.
fn send_to_worker(job: Job) -> PyResult<()> {
    static WORKER: Mutex<Option<(u32, mpsc::Sender<Job>)>> = Mutex::new(None);
    let gone = || PyRuntimeError::new_err("the worker thread is gone");
    let mut worker = WORKER.lock().map_err(|_| gone())?;
    let pid = std::process::id();
    if worker.as_ref().is_none_or(|(p, _)| *p != pid) {
        let pool = rayon::ThreadPoolBuilder::new()
            .build()
            .map_err(|e| PyRuntimeError::new_err(format!("no thread pool: {e}")))?;
        let (tx, rx) = mpsc::channel::<Job>();
        std::thread::spawn(move || {
            while let Ok(job) = rx.recv() {
                // A panic ends the job (its caller sees no result), not the worker.
                let _ =
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| pool.install(job)));
            }
        });
        *worker = Some((pid, tx));
    }
    let (_, sender) = worker.as_ref().ok_or_else(gone)?;
    sender.send(job).map_err(|_| gone())
}

/// Runs `work` on the worker thread while this one, with the GIL released between
/// looks, passes on its progress to `progress` and a Ctrl-C (or any Python signal
/// handler's exception) to the work as a cancellation. Returns the work's result and,
/// when it was interrupted, the exception to raise (the result is then what finished).
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Cancel, &dyn Fn(f64)) -> T + Send + 'static,
) -> PyResult<(T, Option<PyErr>)> {
    let cancel = Cancel::new();
    let done = Arc::new(AtomicU64::new(0f64.to_bits()));
    let (tx, mut rx) = mpsc::channel();
    let (c, d) = (cancel.clone(), done.clone());
    send_to_worker(Box::new(move || {
        let r = work(&c, &|p| d.store(p.to_bits(), Ordering::Relaxed));
        let _ = tx.send(r);
    }))?;
    let mut shown = -1.0;
    let mut report = || -> PyResult<()> {
        let p = f64::from_bits(done.load(Ordering::Relaxed));
        if let Some(cb) = progress
            && p != shown
        {
            shown = p;
            cb.call1((p,))?;
        }
        Ok(())
    };
    loop {
        // The receiver goes with the closure (it is not Sync) and comes back.
        let (back, got) = py.allow_threads(move || {
            let got = rx.recv_timeout(Duration::from_millis(20));
            (rx, got)
        });
        rx = back;
        match got {
            Ok(r) => {
                report()?;
                return Ok((r, None));
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err("the work stopped without a result"));
            }
        }
        let stop = py.check_signals().and_then(|()| report());
        if let Err(e) = stop {
            cancel.cancel();
            // The work stops at its next slice (a trial, a cell).
            let r = py.allow_threads(move || rx.recv());
            return match r {
                Ok(r) => Ok((r, Some(e))),
                Err(_) => Err(e),
            };
        }
    }
}

/// A 2-D array of `rows` with N columns.
fn array2<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), N])
}

/// One trial's series as a dict of arrays.
fn trial_dict<'py>(py: Python<'py>, r: &TrialRecord<4>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("trial", r.trial)?;
    d.set_item("x", array2(py, &r.x)?)?;
    d.set_item("x_dot", array2(py, &r.x_dot)?)?;
    d.set_item("q", array2(py, &r.q)?)?;
    d.set_item("q_dot", array2(py, &r.q_dot)?)?;
    d.set_item("v", array2(py, &r.v)?)?;
    d.set_item("v_next", array2(py, &r.v_next)?)?;
    Ok(d)
}

/// A learning run: `argv` are `bernstein run`'s options (settings, world, `--trials`);
/// `series`: the trials whose time series are kept, "all", "last" or "none". Returns the
/// JSON of `bernstein run --json` and a dict of numpy arrays.
#[pyfunction]
#[pyo3(signature = (argv, series, progress=None))]
fn run<'py>(
    py: Python<'py>,
    argv: Vec<String>,
    series: &str,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<RunResult<'py>> {
    let keep = match series {
        "all" | "last" | "none" => series.to_string(),
        other => {
            return Err(PyValueError::new_err(format!(
                "series: `{other}`: expected \"all\", \"last\" or \"none\""
            )));
        }
    };
    let m = parse(RunOptions::augment_args(clap::Command::new("run")), &argv)?;
    // An error of a field a keyword gave names the keyword (`kappa`).
    let names = OptionNames::of(&m, &[DURATION_FIELD], Spelling::Keyword);
    let o = RunOptions::from_arg_matches(&m).map_err(value_error)?;
    let trials = check_trial_count(o.trials).map_err(value_error)?;
    let mut settings = o.settings.load().map_err(value_error)?;
    if let Some(t) = o.duration {
        settings.task.duration = t;
    }
    let exp = setup_within_memory(&settings, (0, 0)).map_err(|mut e| {
        names.name_in(&mut e);
        value_error(e)
    })?;
    let (run, interrupted) = interruptible(py, progress, move |cancel, progress| {
        let mut kept = Vec::new();
        let run = learn::<Infallible>(exp, trials, cancel, |_, rec| {
            if keep == "all" || (keep == "last" && rec.trial == trials) {
                kept.push(rec.clone());
            }
            progress(rec.trial as f64 / trials as f64);
            Ok(())
        });
        (run, kept)
    })?;
    let (run, records) = run;
    let gravity = run.gravity().map_err(value_error)?;
    let doc = run.json(gravity.as_ref());
    let session = &run.session;
    let exp = session.setup();
    let arrays = PyDict::new(py);
    arrays.set_item("t", PyArray1::from_vec(py, exp.times()))?;
    arrays.set_item("x_d", array2(py, &exp.target_path())?)?;
    if let Ok(id) = session.ideal() {
        arrays.set_item("v_d", array2(py, &id.v)?)?;
        arrays.set_item("q_d", array2(py, &id.q)?)?;
    }
    let list = PyList::empty(py);
    for r in &records {
        list.append(trial_dict(py, r)?)?;
    }
    arrays.set_item("trials", list)?;
    let out = RunResult {
        doc: doc.to_string(),
        arrays,
    };
    match interrupted {
        None => Ok(out),
        Some(e) => Err(with_partial(py, e, out)?),
    }
}

/// What `run` returns to Python (a dict): the JSON of `bernstein run --json` and the
/// arrays (`t`, `x_d`, `v_d`, `q_d`, `trials`).
#[derive(IntoPyObject)]
struct RunResult<'py> {
    doc: String,
    arrays: Bound<'py, PyDict>,
}

/// `e` with what finished before it as its attribute `partial`.
fn with_partial<'py>(
    py: Python<'py>,
    e: PyErr,
    partial: impl IntoPyObject<'py>,
) -> PyResult<PyErr> {
    e.value(py).setattr("partial", partial)?;
    Ok(e)
}

/// One series of an experiment: its name, unit, shape and values (row-major).
type Series = (&'static str, &'static str, Vec<usize>, Vec<f64>);

/// What an experiment's run gives back across the worker thread: its JSON, summary,
/// notes, failure and series.
struct ExperimentOut {
    doc: String,
    summary: String,
    notes: Vec<String>,
    failure: Option<String>,
    series: Vec<Series>,
}

/// What `experiment` returns to Python (a dict of these names).
#[derive(IntoPyObject)]
struct ExperimentResult<'py> {
    doc: String,
    summary: String,
    notes: Vec<String>,
    failure: Option<String>,
    series: Bound<'py, PyList>,
}

/// The series as (name, unit, numpy array of its shape).
fn series_list<'py>(py: Python<'py>, series: Vec<Series>) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for (name, unit, shape, values) in series {
        let a = PyArray1::from_vec(py, values).reshape(shape)?;
        list.append((name, unit, a))?;
    }
    Ok(list)
}

/// An experiment's command line, read: its mode, the options, their names as keywords and
/// the learning settings they give.
struct Command {
    mode: &'static dyn bernstein::experiments::DynMode,
    m: clap::ArgMatches,
    names: OptionNames,
    base: bernstein::sim::Settings,
}

/// The command line `argv` of the experiment `key`.
fn command_line(key: &str, argv: &[String]) -> PyResult<Command> {
    let mode = registry::find(key)
        .filter(|m| m.cli_command().is_some())
        .ok_or_else(|| PyValueError::new_err(format!("`{key}` is not an experiment")))?;
    let command = mode
        .cli_command()
        .ok_or_else(|| PyValueError::new_err(format!("`{key}` has no command")))?;
    let m = parse(SettingsArgs::augment_args(command), argv)?;
    let names = OptionNames::of(&m, mode.option_fields(), Spelling::Keyword);
    let base = SettingsArgs::from_arg_matches(&m)
        .map_err(value_error)?
        .base_for(mode.own_settings_in(&m))
        .map_err(value_error)?;
    Ok(Command {
        mode,
        m,
        names,
        base,
    })
}

/// An experiment of the registry by its key (`reach`, `sweep`, `compare`, …), `argv` its
/// command's options with the settings' ones. Returns the JSON of `bernstein KEY --json`,
/// the summary, the notes, why it failed (if it did) and its series as numpy arrays.
#[pyfunction]
#[pyo3(signature = (key, argv, progress=None))]
fn experiment<'py>(
    py: Python<'py>,
    key: &str,
    argv: Vec<String>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<ExperimentResult<'py>> {
    let Command {
        mode,
        m,
        names,
        base,
    } = command_line(key, &argv)?;
    // What crosses back from the worker: the report's parts (the files' writers stay),
    // or why there is none (`None`: cancelled).
    let (run, interrupted) = interruptible(py, progress, move |cancel, progress| {
        let mut p = |f: f64| progress(f);
        match mode
            .parse_cli(&m)
            .and_then(|c| c.run(&base, &mut p, cancel))
        {
            Ok(run) => Ok::<ExperimentOut, Option<String>>(ExperimentOut {
                doc: run.report.json.to_string(),
                summary: run.report.summary,
                notes: run.report.notes,
                failure: run.failure,
                series: run
                    .series
                    .into_iter()
                    .map(|s| (s.name, s.unit, s.shape, s.values))
                    .collect(),
            }),
            Err(CliError::Run(bernstein::experiments::RunError::Cancelled)) => Err(None),
            Err(e) => Err(Some(format!("{:#}", names.name_cli(e)))),
        }
    })?;
    let out = match run {
        Ok(o) => ExperimentResult {
            doc: o.doc,
            summary: o.summary,
            notes: o.notes,
            failure: o.failure,
            series: series_list(py, o.series)?,
        },
        Err(None) => {
            return Err(interrupted.unwrap_or_else(|| PyRuntimeError::new_err("cancelled")));
        }
        Err(Some(e)) => return Err(value_error(e)),
    };
    match interrupted {
        // A run with partial results (the gain map) keeps what finished, as the command
        // line writes it.
        Some(e) => Err(with_partial(py, e, out)?),
        None => Ok(out),
    }
}

/// The units of work of the command `key` with `argv` that `--shard K/N` shares out, by
/// name (unit i belongs to shard K/N when i mod N = K − 1), after the settings are
/// checked; `None`: its work is not shared out.
#[pyfunction]
fn units(key: &str, argv: Vec<String>) -> PyResult<Option<Vec<String>>> {
    let Command {
        mode,
        m,
        names,
        base,
    } = command_line(key, &argv)?;
    let parsed = mode
        .parse_cli(&m)
        .map_err(|e| value_error(names.name_cli(e)))?;
    match parsed.units(&base) {
        None => Ok(None),
        Some(Ok(u)) => Ok(Some(u)),
        Some(Err(e)) => Err(value_error(names.name_cli(CliError::Run(e.into())))),
    }
}

/// Joins the JSON documents `docs` of the shares of one run of the command `key` (each
/// `--shard K/N`'s) into what one run of the whole gives: its JSON, summary, notes,
/// failure and series (as `experiment`), and `complete` (no share missing).
#[pyfunction]
fn merge<'py>(py: Python<'py>, key: &str, docs: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let key = key.to_string();
    let named: Vec<(String, String)> = docs
        .into_iter()
        .enumerate()
        .map(|(i, d)| (format!("share {}", i + 1), d))
        .collect();
    let merged = py
        .allow_threads(move || bernstein::experiments::shards::merge(&key, &named))
        .map_err(value_error)?;
    let out = ExperimentResult {
        doc: merged.report.json.to_string(),
        summary: merged.report.summary,
        notes: merged.report.notes,
        failure: merged.failure,
        series: series_list(
            py,
            merged
                .series
                .into_iter()
                .map(|s| (s.name, s.unit, s.shape, s.values))
                .collect(),
        )?,
    };
    let d = out.into_pyobject(py)?;
    d.set_item("complete", merged.complete)?;
    Ok(d)
}

/// The command `key` (`run` or an experiment's) with its options as the package parses
/// them.
fn command_of(key: &str) -> PyResult<clap::Command> {
    if key == "run" {
        return Ok(RunOptions::augment_args(clap::Command::new("run")));
    }
    registry::find(key)
        .and_then(|m| m.cli_command())
        .map(SettingsArgs::augment_args)
        .ok_or_else(|| PyValueError::new_err(format!("`{key}` is not an experiment")))
}

/// The long options of the command `key`, as the keywords name them (`noise-x`).
#[pyfunction]
fn options(key: &str) -> PyResult<Vec<String>> {
    Ok(command_of(key)?
        .get_arguments()
        .filter_map(|a| a.get_long().map(str::to_string))
        .collect())
}

/// The dotted paths of the fields of the settings the command `key` runs on, from the
/// preset `preset` or the file `config` (the default preset without either): what
/// `--set FIELD=VALUE` sets.
#[pyfunction]
#[pyo3(signature = (key, preset=None, config=None))]
fn fields(key: &str, preset: Option<&str>, config: Option<&str>) -> PyResult<Vec<String>> {
    let mode = registry::find(key).filter(|_| key != "run");
    SettingsArgs {
        preset: preset.map(str::to_string),
        config: config.map(Into::into),
        ..SettingsArgs::default()
    }
    .field_paths(mode)
    .map_err(value_error)
}

/// The built-in presets' names.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    bernstein::sim::task::presets::names()
}

/// The experiments of the registry with a command: (key, label, blurb).
#[pyfunction]
fn experiments() -> Vec<(&'static str, &'static str, &'static str)> {
    registry::modes()
        .filter(|m| m.cli_command().is_some())
        .map(|m| (m.key(), m.label(), m.blurb()))
        .collect()
}

/// CMA-ES (`bernstein::sim::tools::cmaes`, Hansen's tutorial with its defaults) on `f`:
/// a Python callable taking a numpy array and returning a float, or the name of a
/// built-in test function (`sphere`, `ellipsoid`, `rosenbrock`, evaluated in Rust with the
/// GIL released). Runs from `x0` with step size `sigma0` until a value at or below
/// `ftarget` or `max_evals` evaluations (default 1000 (n + 5)² / √λ, pycma's). Returns
/// the best point `x`, its value `f`, `evaluations` (up to the one that reached the
/// target), `generations`, `reached`, the last `mean` and `sigma`.
#[pyfunction]
#[pyo3(signature = (f, x0, sigma0, seed=1, ftarget=None, max_evals=None))]
fn cmaes<'py>(
    py: Python<'py>,
    f: &Bound<'py, PyAny>,
    x0: Vec<f64>,
    sigma0: f64,
    seed: u64,
    ftarget: Option<f64>,
    max_evals: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    use bernstein::sim::tools::cmaes::{Cmaes, minimize, test_function};
    let n = x0.len() as f64;
    let lambda = Cmaes::new(&x0, sigma0.abs().max(1e-300), seed)
        .map_err(value_error)?
        .population() as f64;
    let max_evals = max_evals.unwrap_or((1000.0 * (n + 5.0).powi(2) / lambda.sqrt()) as usize);
    let target = ftarget.unwrap_or(f64::NEG_INFINITY);
    let m = if let Ok(name) = f.extract::<String>() {
        let func = test_function(&name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "cmaes: `{name}` is not a test function (sphere, ellipsoid, rosenbrock)"
            ))
        })?;
        py.allow_threads(|| {
            minimize(
                |x| Ok::<_, Infallible>(func(x)),
                &x0,
                sigma0,
                seed,
                target,
                max_evals,
            )
        })
        .map_err(value_error)?
        .map_err(|e| -> PyErr { match e {} })?
    } else {
        if !f.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "cmaes: f must be a callable of a numpy array or a test function's name",
            ));
        }
        let call = |x: &[f64]| -> PyResult<f64> {
            py.check_signals()?;
            f.call1((PyArray1::from_slice(py, x),))?.extract::<f64>()
        };
        minimize(call, &x0, sigma0, seed, target, max_evals).map_err(value_error)??
    };
    let d = PyDict::new(py);
    d.set_item("x", PyArray1::from_vec(py, m.x))?;
    d.set_item("f", m.f)?;
    d.set_item("evaluations", m.evaluations)?;
    d.set_item("generations", m.generations)?;
    d.set_item("reached", m.reached)?;
    d.set_item("mean", PyArray1::from_vec(py, m.mean))?;
    d.set_item("sigma", m.sigma)?;
    Ok(d)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(experiment, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(experiments, m)?)?;
    m.add_function(wrap_pyfunction!(options, m)?)?;
    m.add_function(wrap_pyfunction!(fields, m)?)?;
    m.add_function(wrap_pyfunction!(cmaes, m)?)?;
    m.add_function(wrap_pyfunction!(units, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    Ok(())
}
