//! The command line: parse ([`args`]), hand to the library, print. One
//! file per command under [`commands`], each short: it resolves its
//! arguments, calls the library, and hands the report to a sink.

pub mod args;
pub mod commands;

pub use args::*;

use crate::error::Error;
use crate::sink;
use crate::sink::rerun::RecordingTarget;
use std::path::Path;

/// Tell the user where the recording is and how to open it (on stderr, so
/// that --json and --csv stay clean).
pub(crate) fn announce(target: &RecordingTarget) {
    match target {
        RecordingTarget::File(path) => eprintln!(
            "recording: {}  (open it with: rerun {})",
            path.display(),
            path.display()
        ),
        RecordingTarget::Spawn => eprintln!("recording: streamed to the Rerun viewer"),
    }
}

/// A progress bar with an ETA on stderr: drawn only on a terminal, and
/// never with --quiet.
pub(crate) fn progress_bar(samples: u64, quiet: bool) -> indicatif::ProgressBar {
    progress_bar_of(samples, "samples", quiet)
}

/// [`progress_bar`] counting `unit`s.
pub(crate) fn progress_bar_of(n: u64, unit: &str, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {unit}  {{elapsed}} elapsed  ETA {{eta}}"
        ))
        .expect("the template is valid"),
    );
    bar
}

/// The most worker threads `--threads` takes.
pub const MAX_THREADS: usize = 256;

/// A worker-thread count in 1..=[`MAX_THREADS`]: past a few per core
/// threads only cost memory (100,000 exhausted it and hung), and 0 is no
/// pool at all.
pub(crate) fn check_threads(n: usize) -> Result<usize, crate::error::InputError> {
    if (1..=MAX_THREADS).contains(&n) {
        return Ok(n);
    }
    Err(crate::error::InputError {
        origin: crate::error::Origin::CommandLine,
        field: "--threads".into(),
        problem: format!("is {n}"),
        allowed: format!(
            "1 <= N <= {MAX_THREADS} (leave it out for one per core: {} here)",
            rayon::current_num_threads()
        ),
    })
}

/// Run `work` on `threads` worker threads (rayon's pool of one per core
/// when None).
pub(crate) fn in_pool<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> T + Send,
) -> Result<T, Error> {
    match threads {
        None => Ok(work()),
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(check_threads(n)?)
            .build()
            .map_err(|e| Error::Usage(format!("--threads {n}: {e}")))?
            .install(work)),
    }
}

/// Every file a command writes, by its flag: two on one path would leave
/// only the one written last, with exit 0.
fn file_outputs(command: &Command) -> Vec<(&'static str, &Path)> {
    fn rows(r: &args::RowFiles) -> Vec<(&'static str, Option<&Path>)> {
        vec![
            ("--rows", r.rows.as_deref()),
            ("--arrow", r.arrow.as_deref()),
        ]
    }
    let (summary, others): (&OutputArgs, Vec<(&'static str, Option<&Path>)>) = match command {
        Command::Plot(_) | Command::Validate(_) => return Vec::new(),
        Command::Land(a) => (&a.output, vec![("--rrd", a.recording.rrd.as_deref())]),
        Command::Table(a) => (&a.output, vec![("--rrd", a.rrd.as_deref())]),
        Command::Sweep(a) => (&a.output, vec![("--rrd", a.rrd.as_deref())]),
        Command::Sensitivity(a) => (&a.output, Vec::new()),
        Command::Batch(a) => (&a.output, rows(&a.outputs)),
        Command::Merge(a) => (&a.output, rows(&a.merged)),
        Command::Pareto(a) => (&a.output, vec![("--svg", a.svg.as_deref())]),
        Command::Envelope(a) => (&a.output, vec![("--rows", a.rows.as_deref())]),
    };
    std::iter::once(("-o", summary.output.as_deref()))
        .chain(others)
        .filter_map(|(flag, path)| path.map(|p| (flag, p)))
        .collect()
}

/// Run a parsed command. `Ok(code)` is the exit code of a run that went
/// through: 0, or 1 when a validation check failed.
pub fn run(cli: &Cli) -> Result<i32, Error> {
    let output = match &cli.command {
        Command::Plot(_) => None,
        Command::Land(a) => Some(&a.output),
        Command::Table(a) => Some(&a.output),
        Command::Sweep(a) => Some(&a.output),
        Command::Sensitivity(a) => Some(&a.output),
        Command::Validate(a) => Some(&a.output),
        Command::Batch(a) => Some(&a.output),
        Command::Merge(a) => Some(&a.output),
        Command::Pareto(a) => Some(&a.output),
        Command::Envelope(a) => Some(&a.output),
    };
    output.map_or(Ok(()), OutputArgs::check)?;
    sink::check_distinct(&file_outputs(&cli.command))?;
    match &cli.command {
        // A run whose figures are not a landing (LandingRun::problems) is
        // reported, and fails like a failed validation.
        Command::Land(a) => commands::land::run(a).map(|clean| if clean { 0 } else { 1 }),
        Command::Table(a) => commands::table::run(a).map(|_| 0),
        Command::Sweep(a) => commands::sweep::run(a).map(|_| 0),
        Command::Sensitivity(a) => commands::sensitivity::run(a).map(|_| 0),
        Command::Validate(a) => commands::validate::run(a).map(|pass| if pass { 0 } else { 1 }),
        Command::Batch(a) => commands::batch::run(a).map(|landed| if landed { 0 } else { 1 }),
        Command::Merge(a) => commands::merge::run(a).map(|landed| if landed { 0 } else { 1 }),
        Command::Plot(a) => commands::plot::run(a).map(|_| 0),
        Command::Pareto(a) => commands::pareto::run(a).map(|_| 0),
        Command::Envelope(a) => commands::envelope::run(a).map(|landed| if landed { 0 } else { 1 }),
    }
}
