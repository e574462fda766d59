//! The command line's arguments: clap's derive types, grouped under help
//! headings, and how each turns into a checked vehicle, scenario or
//! output. Every number a flag takes is checked against the same range as
//! its TOML key.

use crate::campaign::{self, shard::Shard};
use crate::damper::fields;
use crate::damper::{CmaxBasis, DamperKind};
use crate::description::{EngineKind, GroundModel, Scenario, Surface, Vehicle, VelocityFrame};
use crate::description::{ground, scenario, vehicle};
use crate::error::{Error, Origin};
use crate::field::{Bound, Field};
use crate::model::ModelKind;
use crate::report::ScenarioReport;
use crate::sink::rerun::RecordingTarget;
use crate::sink::{self, Destination};

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "touchdown",
    version,
    about = "Rocket boosters landing on legs: skyhook MR vs passive dampers",
    long_about = "Rocket boosters landing on legs: the study's 1-DOF MR vs passive damper model, \
                  reproduced exactly; a full 3D booster on N legs with friction; control laws, MR lag and \
                  yielding MR devices beyond the study; slopes, terrain and soil; Monte Carlo \
                  campaigns and stability envelopes.\n\nUnits: SI inside and in flags; tables print kN, cm, ms \
                  as the study does. Exit codes: 0 ok, 1 a validation check failed, 2 bad input \
                  or unwritable output.",
    after_help = "Examples:\n  \
                  touchdown land --legs 4 --tilt 10          the 3D booster, tilted, MR vs passive (writes out/*.rrd)\n  \
                  touchdown table                            the study's Table 2, reproduced\n  \
                  touchdown batch --campaign dispersed-s2 --model 3d --samples 500\n  \
                  \x20                                          a dispersed 3D Monte Carlo campaign on every core\n  \
                  touchdown envelope --envelope slope-drift  where the booster stays upright on a slope, MR vs passive"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Land one scenario with one or more damper laws (3D by default).
    Land(LandArgs),
    /// The study's Table 2: nine scenarios, MR vs passive, with reductions.
    Table(TableArgs),
    /// Passive coefficient sweep under one scenario, with the MR point.
    Sweep(SweepArgs),
    /// MR vs passive reductions over carried mass and over leg stiffness.
    Sensitivity(SensitivityArgs),
    /// The integrator's validation checks against closed forms (exit 1 on failure).
    Validate(ValidateArgs),
    /// A Monte Carlo campaign: many dispersed landings in parallel, summarised.
    Batch(BatchArgs),
    /// Merge the row files of a campaign's shards into its rows and summary.
    Merge(MergeArgs),
    /// The study's figures (and a campaign's histograms) as SVG files.
    Plot(PlotArgs),
    /// Pareto study: the passive front and every law's point, peak spring vs peak total force.
    Pareto(ParetoArgs),
    /// Landing-stability envelope: a grid over two inputs in 3D, each law, the upright region's edge.
    Envelope(EnvelopeArgs),
}

/// What `--damper` takes: any law by its name (`DamperKind`'s, so a new
/// law is a choice without an edit here), or a set of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DamperChoice {
    Law(DamperKind),
    /// mr and passive, the study's pair.
    Both,
    /// Every law on the leg's spring (all but crush).
    All,
}

const LAWS: usize = DamperKind::ALL.len();
/// Every law, then the sets.
const DAMPER_CHOICES: [DamperChoice; LAWS + 2] = {
    let mut choices = [DamperChoice::Both; LAWS + 2];
    let mut i = 0;
    while i < LAWS {
        choices[i] = DamperChoice::Law(DamperKind::ALL[i]);
        i += 1;
    }
    choices[LAWS + 1] = DamperChoice::All;
    choices
};

impl ValueEnum for DamperChoice {
    fn value_variants<'a>() -> &'a [Self] {
        &DAMPER_CHOICES
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        use clap::builder::PossibleValue;
        match self {
            DamperChoice::Law(kind) => kind.to_possible_value(),
            DamperChoice::Both => {
                Some(PossibleValue::new("both").help("mr and passive, the study's pair"))
            }
            DamperChoice::All => Some(
                PossibleValue::new("all").help("Every law on the leg's spring (all but crush)"),
            ),
        }
    }
}

impl DamperChoice {
    pub(crate) fn kinds(self) -> &'static [DamperKind] {
        match self {
            DamperChoice::Law(kind) => {
                let i = DamperKind::ALL.iter().position(|&k| k == kind);
                let i = i.expect("every law is in DamperKind::ALL");
                &DamperKind::ALL[i..=i]
            }
            DamperChoice::Both => &[DamperKind::Mr, DamperKind::Passive],
            DamperChoice::All => &DamperKind::ON_SPRING,
        }
    }

    /// The laws a list of choices names, each once, in the order given.
    pub(crate) fn resolve(choices: &[DamperChoice]) -> Vec<DamperKind> {
        let mut kinds = Vec::new();
        for k in choices.iter().flat_map(|c| c.kinds()) {
            if !kinds.contains(k) {
                kinds.push(*k);
            }
        }
        kinds
    }
}

/// Which scenario, and changes to it.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Scenario")]
pub struct ScenarioArgs {
    /// A shipped scenario id (the study's S1..S9; the flown gears' LM-V, LM-VH, LM-S6,
    /// LM-S12, LM-PAST, AP11, RETALT1) or a scenario TOML file [default: S2].
    #[arg(long, short = 's', value_name = "ID|FILE")]
    pub scenario: Option<String>,
    /// Any input of the vehicle or the scenario by its TOML key, checked
    /// against its range as in a file: `--set body.com_height_m=7`,
    /// `--set gear.pad.diameter_m=1.2`, `--set gravity_m_per_s2=moon`
    /// (repeatable; applied after the other flags).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Touchdown speed along the vehicle axis (m/s).
    #[arg(long, value_name = "M_PER_S", allow_negative_numbers = true)]
    pub velocity: Option<f64>,
    /// Tilt of the vehicle axis from vertical (deg), 0 <= tilt < 90.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub tilt: Option<f64>,
    /// Ground preset: soft, medium, hard = 2e5, 8e5, 2e6 N/m.
    #[arg(long, value_enum, conflicts_with = "ground_stiffness")]
    pub ground: Option<Surface>,
    /// Ground stiffness (N/m), instead of a preset.
    #[arg(long, value_name = "N_PER_M", allow_negative_numbers = true)]
    pub ground_stiffness: Option<f64>,
    /// Gravity (m/s^2), or where: moon (1.62), mars (3.71), earth (9.81)
    /// [default: the scenario's, Earth's].
    #[arg(
        long,
        value_name = "M_PER_S2|BODY",
        value_parser = scenario::parse_gravity,
        allow_negative_numbers = true
    )]
    pub gravity: Option<f64>,
    /// Azimuth of the tilt from leg 0 (deg); 0 puts leg 0 down first.
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        help_heading = "3D"
    )]
    pub tilt_azimuth: Option<f64>,
    /// Touchdown velocity along the vehicle axis (body) or straight down (vertical).
    #[arg(long, value_enum, help_heading = "3D")]
    pub velocity_frame: Option<VelocityFrame>,
    /// Horizontal drift speed at touchdown (m/s).
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "M_PER_S",
        allow_negative_numbers = true,
        help_heading = "3D"
    )]
    pub drift: Option<f64>,
    /// Direction of the drift from leg 0 (deg).
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        help_heading = "3D"
    )]
    pub drift_azimuth: Option<f64>,
    /// Slope of the ground, 0 to 45 deg [default: 0, flat].
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "DEG",
        help_heading = "3D"
    )]
    pub slope: Option<f64>,
    /// Which way the ground slopes down, from leg 0 (deg) [default: 0].
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "DEG",
        allow_negative_numbers = true,
        help_heading = "3D"
    )]
    pub slope_azimuth: Option<f64>,
    /// Land on a heightfield file (a `*.heights.toml`, format in
    /// docs/guide/three-d.md) [default: the scenario's terrain, or none].
    #[arg(long, value_name = "FILE", help_heading = "3D")]
    pub heightfield: Option<String>,
    /// Ground model [default: the vehicle's].
    #[arg(long, value_enum, help_heading = "3D")]
    pub ground_model: Option<GroundModel>,
    /// Friction coefficient of foot on ground [default: the vehicle's, 0.6].
    #[arg(long, allow_negative_numbers = true, help_heading = "3D")]
    pub mu: Option<f64>,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Time stepping.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Time")]
pub struct SimArgs {
    /// Time step (s) [default: the scenario's, 0.001].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Simulated time from touchdown (s) [default: the scenario's; none:
    /// the study's 3 s in 1-DOF, and a 3D landing runs until it is upright
    /// or tipped, at most 30 s].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// The engine that steps the 3D model: rapier, or touchdown's reduced
    /// step (its exact cross-check) [default: the scenario's, rapier].
    #[arg(long, value_enum, help_heading = "3D")]
    pub engine: Option<EngineKind>,
}

/// Which vehicle, and changes to it.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Vehicle")]
pub struct VehicleArgs {
    /// A shipped vehicle (booster, paper-leg, study-leg, lm, retalt1) or a vehicle TOML file
    /// [default: booster for the 3D model, study-leg for the 1-DOF model and the study's commands].
    #[arg(long, value_name = "NAME|FILE")]
    pub vehicle: Option<String>,
    /// Number of legs, overriding the vehicle's (3..16).
    #[arg(long, value_name = "N", help_heading = "3D", allow_negative_numbers = true, value_parser = leg_count)]
    pub legs: Option<usize>,
    /// Mass carried by one leg (kg).
    #[arg(long, value_name = "KG", allow_negative_numbers = true)]
    pub mass: Option<f64>,
    /// Leg (strut) spring stiffness (N/m).
    #[arg(long, value_name = "N_PER_M", allow_negative_numbers = true)]
    pub leg_stiffness: Option<f64>,
    /// `soil` ground: unloading over loading stiffness, 1 to 100 [default:
    /// the vehicle's, 4].
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "RATIO",
        allow_negative_numbers = true,
        help_heading = "3D"
    )]
    pub soil_unloading_ratio: Option<f64>,
    /// Passive damping coefficient (N s/m).
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "NS_PER_M",
        allow_negative_numbers = true,
        help_heading = "Dampers"
    )]
    pub c_passive: Option<f64>,
    /// MR field-off coefficient (N s/m).
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "NS_PER_M",
        allow_negative_numbers = true,
        help_heading = "Dampers"
    )]
    pub c_min: Option<f64>,
    /// MR field-on coefficient as a fraction of critical damping.
    #[arg(long, allow_negative_numbers = true, help_heading = "Dampers")]
    pub zeta: Option<f64>,
    /// MR field-on coefficient (N s/m); overrides --zeta and --cmax-basis.
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "NS_PER_M",
        allow_negative_numbers = true,
        help_heading = "Dampers"
    )]
    pub c_max: Option<f64>,
    /// Stiffness that critical damping refers to: k-eff (reproduces Table 2) or k (the study's printed 46,556 N s/m).
    #[arg(long, value_enum, help_heading = "Dampers")]
    pub cmax_basis: Option<CmaxBasis>,
    /// MR actuation lag: first-order time constant from commanded to delivered coefficient (ms; 0 = the study's instantaneous switching).
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "MS",
        allow_negative_numbers = true,
        help_heading = "Dampers"
    )]
    pub mr_lag_ms: Option<f64>,
    /// The MR device model: viscous (the study's), bingham, bouc-wen or spencer.
    #[arg(long, value_enum, help_heading = "Dampers")]
    pub mr_device: Option<crate::damper::DeviceKind>,
    /// Continuous skyhook: skyhook coefficient as a fraction of critical damping.
    #[arg(long, allow_negative_numbers = true, help_heading = "Dampers")]
    pub zeta_sky: Option<f64>,
    /// Force-limiting law: the strut force to stay under (N).
    #[arg(
        allow_negative_numbers = true,
        long,
        value_name = "N",
        allow_negative_numbers = true,
        help_heading = "Dampers"
    )]
    pub force_target: Option<f64>,
}

/// How to print.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Output")]
pub struct OutputArgs {
    /// Print one JSON document instead of a table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV instead of a table.
    #[arg(long)]
    pub csv: bool,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct LandArgs {
    /// The model to land with.
    #[arg(long, value_enum, default_value = "3d")]
    pub model: ModelKind,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Which damper law(s) to land with, comma-separated.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "both",
        help_heading = "Dampers"
    )]
    pub damper: Vec<DamperChoice>,
    /// With --csv: the time histories (one row per sample) of each run.
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// A binding's own law (Python's `touchdown.Law`), never a flag.
    #[arg(skip)]
    pub custom: Option<BindingLaw>,
}

/// A law handed in by a binding (the Python package): its callback, landed
/// after the laws `--damper` (or a file's `dampers`) names, or alone.
#[derive(Debug, Clone)]
pub struct BindingLaw {
    pub settings: crate::damper::custom::CustomSettings,
    pub alone: bool,
}

impl BindingLaw {
    /// A file's `dampers` as `--damper` and a binding's law change them,
    /// with the vehicle's damper settings given the binding's callback;
    /// checked as the file's own list is.
    pub(crate) fn choose(
        flags: &[DamperChoice],
        binding: Option<&BindingLaw>,
        dampers: &mut Vec<DamperKind>,
        vehicle: &mut crate::description::Vehicle,
        three_d: bool,
    ) -> Result<(), Error> {
        if flags.is_empty() && binding.is_none() {
            return Ok(());
        }
        let named = if flags.is_empty() {
            dampers.clone()
        } else {
            DamperChoice::resolve(flags)
        };
        *dampers = BindingLaw::after(binding, named);
        vehicle.damper.custom = binding.map(|b| b.settings.clone());
        crate::description::check_dampers_on(dampers, vehicle, three_d, &CLI).map_err(|e| {
            Error::Input(crate::error::InputError {
                field: "--damper".into(),
                ..e
            })
        })
    }

    /// `kinds` with the custom law after them, or the custom law alone.
    pub fn after(binding: Option<&BindingLaw>, kinds: Vec<DamperKind>) -> Vec<DamperKind> {
        match binding {
            None => kinds,
            Some(b) if b.alone => vec![DamperKind::Custom],
            Some(_) => kinds
                .into_iter()
                .filter(|&k| k != DamperKind::Custom)
                .chain([DamperKind::Custom])
                .collect(),
        }
    }
}

/// Where the Rerun recording goes.
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Recording")]
pub struct RecordingArgs {
    /// Write the Rerun recording here [default: out/<scenario>-<model>.rrd].
    #[arg(long, value_name = "PATH", conflicts_with_all = ["no_rrd", "spawn"])]
    pub rrd: Option<PathBuf>,
    /// Do not record.
    #[arg(long)]
    pub no_rrd: bool,
    /// Stream to a Rerun viewer (started if none runs) instead of a file.
    #[arg(long, conflicts_with = "no_rrd")]
    pub spawn: bool,
}

impl RecordingArgs {
    /// The target, or None with --no-rrd. The default file goes under
    /// `out/` (created), named after the scenario and model, with a short
    /// hash of the inputs when flags changed them.
    pub(crate) fn target(
        &self,
        scenario: &ScenarioReport,
        model: &str,
    ) -> Result<Option<RecordingTarget>, Error> {
        if self.no_rrd {
            return Ok(None);
        }
        if self.spawn {
            return Ok(Some(RecordingTarget::Spawn));
        }
        if let Some(path) = &self.rrd {
            return Ok(Some(RecordingTarget::File(path.clone())));
        }
        let mut name = format!("{}-{model}", scenario.id);
        if !scenario.overrides.is_empty() {
            // A fixed algorithm (std's DefaultHasher may change between
            // releases): the same flags name the same file on any build.
            use sha2::{Digest, Sha256};
            let json = serde_json::to_string(scenario).expect("reports serialise");
            name.push('-');
            name.extend(
                Sha256::digest(json.as_bytes())[..4]
                    .iter()
                    .map(|b| format!("{b:02x}")),
            );
        }
        let dir = PathBuf::from("out");
        if dir.exists() && !dir.is_dir() {
            return Err(Error::Write {
                path: dir,
                source: std::io::Error::other(
                    "it is a file, and recordings go into the folder out/ unless told: move the file away, or give --rrd PATH or --no-rrd",
                ),
            });
        }
        std::fs::create_dir_all(&dir).map_err(|source| Error::Write {
            path: dir.clone(),
            source,
        })?;
        Ok(Some(RecordingTarget::File(dir.join(format!("{name}.rrd")))))
    }
}

#[derive(Debug, Args)]
pub struct TableArgs {
    /// Also record every landing's series to this Rerun file.
    #[arg(long, value_name = "PATH")]
    pub rrd: Option<PathBuf>,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Passive coefficients to sweep (N s/m), comma-separated [default: the study's six].
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "NS_PER_M,...",
        allow_negative_numbers = true
    )]
    pub coefficients: Option<Vec<f64>>,
    /// Also record every landing's series to this Rerun file.
    #[arg(long, value_name = "PATH")]
    pub rrd: Option<PathBuf>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct SensitivityArgs {
    /// Carried masses (kg), comma-separated [default: 3000..8000 by 1000].
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "KG,...",
        allow_negative_numbers = true
    )]
    pub masses: Option<Vec<f64>>,
    /// Leg stiffnesses (N/m), comma-separated [default: 75000,100000,150000,200000,250000,300000].
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "N_PER_M,...",
        allow_negative_numbers = true
    )]
    pub stiffnesses: Option<Vec<f64>>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct BatchArgs {
    /// A shipped campaign (dispersed-s2) or a campaign TOML file.
    #[arg(long, value_name = "NAME|FILE")]
    pub campaign: String,
    /// Number of samples [default: the campaign's].
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = sample_count)]
    pub samples: Option<usize>,
    /// Random seed [default: the campaign's]; the same seed gives the same landings.
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = seed)]
    pub seed: Option<u64>,
    /// The model to land with [default: the campaign's].
    #[arg(long, value_enum)]
    pub model: Option<ModelKind>,
    /// The laws to land, comma-separated [default: the campaign's `dampers`].
    #[arg(long, value_enum, value_delimiter = ',')]
    pub damper: Vec<DamperChoice>,
    /// The engine that lands the 3D model: rapier or reduced [default: the campaign's, else rapier].
    #[arg(long, value_enum)]
    pub engine: Option<EngineKind>,
    /// Land only shard I of N (0 <= I < N) of the samples; merge the shards' --rows with `touchdown merge`.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub outputs: RowFiles,
    #[command(flatten)]
    pub workers: Workers,
    /// The summary as a table, --json or --csv.
    #[command(flatten)]
    pub output: OutputArgs,
    /// A binding's own law (Python's `touchdown.Law`), never a flag.
    #[arg(skip)]
    pub custom: Option<BindingLaw>,
}

#[derive(Debug, Args)]
pub struct EnvelopeArgs {
    /// A shipped envelope (slope-drift, lm-slope6, lm-slope12) or an envelope TOML file.
    #[arg(long, value_name = "NAME|FILE")]
    pub envelope: String,
    /// Land only shard I of N (0 <= I < N) of the grid's lines; put the
    /// shards' --rows back together with --merge.
    #[arg(
        long,
        value_name = "I/N",
        allow_hyphen_values = true,
        conflicts_with = "merge"
    )]
    pub shard: Option<Shard>,
    /// Land nothing: read the shards' row files (`--shard I/N --rows FILE`),
    /// in any order, and report them as one run.
    #[arg(long, value_name = "ROWS.csv", num_args = 1..)]
    pub merge: Vec<PathBuf>,
    /// Write one CSV row per landing (grid cells and bisection probes).
    #[arg(long, value_name = "FILE")]
    pub rows: Option<PathBuf>,
    /// Write the envelope's heat maps (SVG, MR and passive side by side)
    /// into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// The laws to land, comma-separated [default: the envelope's `dampers`].
    #[arg(long, value_enum, value_delimiter = ',')]
    pub damper: Vec<DamperChoice>,
    /// The engine that lands the grid: rapier or reduced [default: the envelope's, else rapier].
    #[arg(long, value_enum)]
    pub engine: Option<EngineKind>,
    #[command(flatten)]
    pub workers: Workers,
    /// The report as a table, --json (grid, cells and edge) or --csv (the edge).
    #[command(flatten)]
    pub output: OutputArgs,
    /// A binding's own law (Python's `touchdown.Law`), never a flag.
    #[arg(skip)]
    pub custom: Option<BindingLaw>,
}

/// How a parallel batch of landings runs: on how many threads, and
/// whether it shows its progress.
#[derive(Debug, Clone, Default, Args)]
pub struct Workers {
    /// Worker threads [default: one per core]; results do not depend on it.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = thread_count)]
    pub threads: Option<usize>,
    /// No progress bar and no timing line on stderr.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Where a campaign's rows go.
#[derive(Debug, Clone, Default, Args)]
pub struct RowFiles {
    /// Write one CSV row per landing (inputs and figures) to this file.
    #[arg(long, value_name = "FILE")]
    pub rows: Option<PathBuf>,
    /// Write the same rows as an Arrow IPC file (.arrow, Feather v2).
    #[arg(long, value_name = "FILE")]
    pub arrow: Option<PathBuf>,
}

impl RowFiles {
    /// Fail before the work, not after it, when an output (these, or the
    /// summary's `-o`) cannot be written.
    pub(crate) fn check(&self, summary: &OutputArgs) -> Result<(), Error> {
        for path in self.rows.iter().chain(&self.arrow).chain(&summary.output) {
            sink::check_writable(path)?;
        }
        Ok(())
    }

    pub(crate) fn write(&self, rows: &[campaign::LandingRow]) -> Result<(), Error> {
        // Both files or neither.
        let mut staged = sink::Staged::default();
        if let Some(path) = &self.rows {
            staged.add(path, sink::csv::campaign_rows(rows).as_bytes())?;
        }
        if let Some(path) = &self.arrow {
            staged.add(path, &sink::arrow::campaign_rows(rows)?)?;
        }
        staged.commit().map(drop)
    }
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' row files (`touchdown batch --shard I/N --rows FILE`), in any order.
    #[arg(required = true, value_name = "ROWS.csv")]
    pub files: Vec<PathBuf>,
    /// The merged rows: the same bytes one unsharded run writes.
    #[command(flatten)]
    pub merged: RowFiles,
    /// The summary as a table, --json or --csv.
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Folder to write the SVG files into (created if missing).
    #[arg(long, value_name = "DIR", default_value = "plots")]
    pub out: PathBuf,
    /// Also plot histograms of a campaign's peak leg loads from its rows
    /// (`batch --rows`, or `merge --rows`).
    #[arg(long, value_name = "ROWS.csv")]
    pub rows: Option<PathBuf>,
    /// Scenario (and changes) of Figures 2 and 3.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
}

#[derive(Debug, Args)]
pub struct ParetoArgs {
    /// The model to land with (3D: about 10 s on 2 cores).
    #[arg(long, value_enum, default_value = "1dof")]
    pub model: ModelKind,
    /// Largest stroke the peak-minimising law may use (m) [default: the vehicle's gear, else 1.5].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub stroke_limit: Option<f64>,
    /// Write the plot here [default: plots/pareto-<scenario>.svg].
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub(crate) const STROKE_LIMIT: Field = Field::new("", "--stroke-limit", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));

pub(crate) const CLI: Origin = Origin::CommandLine;

impl SimArgs {
    pub(crate) fn apply(&self, scenario: &mut Scenario, changed: &mut Vec<String>) {
        set_numbers([(&mut scenario.sim.dt_s, self.dt, scenario::DT)], changed);
        set(
            &mut scenario.sim.duration_s,
            self.duration.map(Some),
            named(&scenario::DURATION),
            changed,
        );
        set(&mut scenario.sim.engine, self.engine, "engine", changed);
    }
}

/// A count or a seed: a whole number >= 0, said so when it is not (clap
/// would otherwise take `-1` for a flag and name neither).
pub(crate) fn whole_number_u64(s: &str) -> Result<u64, String> {
    s.trim().parse::<u64>().map_err(|_| {
        let what = match s.trim().parse::<i128>() {
            Ok(n) if n < 0 => "is negative".to_string(),
            // Every flag's own range is far below 2^64.
            Ok(_) => "is too large: past any count or seed touchdown takes".to_string(),
            Err(_) => "is not a whole number".to_string(),
        };
        format!("`{s}` {what}; allowed: a whole number >= 0")
    })
}

pub(crate) fn whole_number(s: &str) -> Result<usize, String> {
    whole_number_u64(s).and_then(|n| usize::try_from(n).map_err(|_| format!("`{s}` is too large")))
}

/// A whole number for a flag whose range is `allowed`: what is wrong with
/// `s`, then that range (not "a whole number >= 0", which is the parse's).
fn whole_number_allowed(s: &str, allowed: &str) -> Result<usize, String> {
    whole_number(s).map_err(|e| with_allowed(&e, allowed))
}

/// A parse's message with its "allowed" part replaced by `allowed`.
fn with_allowed(message: &str, allowed: &str) -> String {
    let what = message
        .split_once("; allowed:")
        .map_or(message, |(what, _)| what);
    format!("{what}; allowed: {allowed}")
}

/// `--seed`: any whole number a u64 holds.
fn seed(s: &str) -> Result<u64, String> {
    whole_number_u64(s).map_err(|e| with_allowed(&e, &format!("0 <= --seed <= {}", u64::MAX)))
}

/// `--threads`: a whole number in 1..=[`super::MAX_THREADS`].
fn thread_count(s: &str) -> Result<usize, String> {
    let allowed = |n| super::check_threads(n).map_err(|e| e.allowed);
    let n = whole_number_allowed(s, &allowed(0).expect_err("0 threads is refused"))?;
    allowed(n).map_err(|allowed| format!("allowed: {allowed}"))
}

/// `--samples`: a whole number in 1..=[`crate::description::campaign::MAX_SAMPLES`]
/// (the campaign checks the range of one that parses).
fn sample_count(s: &str) -> Result<usize, String> {
    use crate::description::campaign::MAX_SAMPLES;
    whole_number_allowed(s, &format!("1 <= --samples <= {MAX_SAMPLES}"))
}

/// `--legs`: a whole number (the vehicle checks its range).
fn leg_count(s: &str) -> Result<usize, String> {
    use crate::description::vehicle::LEG_COUNT;
    // A count is finite once it parses: the range alone.
    let allowed = LEG_COUNT.allowed(&Origin::CommandLine);
    whole_number_allowed(s, allowed.trim_start_matches("finite number, "))
}

/// The scenario and vehicle a landing under `model` flies, with the flags
/// applied (the model's default vehicle unless one is named), and what the
/// flags changed.
pub fn landing(
    scenario: &ScenarioArgs,
    vehicle: &VehicleArgs,
    model: ModelKind,
) -> Result<(Scenario, Vehicle, Vec<String>), Error> {
    landing_by(scenario, vehicle, model, ThreeDWay::ModelFlag)
}

/// The same for a command that lands the 1-DOF leg only (`sweep`, `plot`,
/// `sensitivity`): what it refuses says so, not to add a `--model` it has
/// not got.
pub(crate) fn one_dof_landing(
    scenario: &ScenarioArgs,
    vehicle: &VehicleArgs,
    command: &'static str,
) -> Result<(Scenario, Vehicle, Vec<String>), Error> {
    landing_by(
        scenario,
        vehicle,
        ModelKind::OneDof,
        ThreeDWay::None(command),
    )
}

fn landing_by(
    scenario: &ScenarioArgs,
    vehicle: &VehicleArgs,
    model: ModelKind,
    way: ThreeDWay,
) -> Result<(Scenario, Vehicle, Vec<String>), Error> {
    let sets = &scenario.set;
    let soil_ratio = vehicle.soil_unloading_ratio;
    let (scenario, mut changed) = scenario.resolve()?;
    let vehicle = vehicle.resolve(model.default_vehicle(), &mut changed)?;
    let (scenario, vehicle) = apply_sets(sets, scenario, vehicle, &mut changed)?;
    if model == ModelKind::OneDof {
        flat_for_1dof(&scenario, &vehicle, way)?;
        only_1dof_inputs(&scenario, &changed, way)?;
        no_soil_on_1dof(soil_ratio, way)?;
    }
    // A direction with nothing to point: the 3D landing ignored it.
    let aimless = [
        (
            "tilt-azimuth",
            scenario.tilt_deg,
            "no tilt to aim (tilt_deg = 0)",
            "--tilt",
        ),
        (
            "slope-azimuth",
            scenario.slope_deg,
            "no slope to turn (slope_deg = 0)",
            "--slope",
        ),
        (
            "drift-azimuth",
            scenario.drift_mps,
            "no drift to aim (drift_mps = 0)",
            "--drift",
        ),
    ];
    for (flag, size, why, add) in aimless {
        if size == 0.0 && changed.iter().any(|c| c == flag) {
            return Err(Error::Usage(format!(
                "--{flag}: there is {why}; add {add}, or leave it out"
            )));
        }
    }
    if changed.iter().any(|c| c == "ground.damping_ratio")
        && vehicle.ground.resolved(&scenario).model() == GroundModel::Series
    {
        return Err(Error::Usage(
            "--set ground.damping_ratio: the ground is `series`, folded into the strut's \
             spring, which has no damping of its own; damping is the contact and soil grounds' \
             (add --ground-model contact or soil), or leave it out"
                .into(),
        ));
    }
    let vehicle = soil_ratio_on_soil(soil_ratio, &scenario, vehicle, &mut changed)?;
    Ok((scenario, vehicle, changed))
}

/// The vehicle's top-level keys: a `--set` key under one of them is the
/// vehicle's, any other the scenario's.
const VEHICLE_KEYS: [&str; 7] = [
    "name",
    "description",
    "leg",
    "body",
    "gear",
    "ground",
    "damper",
];

/// `--set KEY=VALUE`, each in turn: a numeric input by its accessor
/// ([`crate::description::inputs`]), checked against its range; any other
/// key's value replaced in the vehicle's or the scenario's TOML, which is
/// then read as a file is (its ranges, its unknown keys). Errors name
/// `--set KEY`.
fn apply_sets(
    sets: &[String],
    mut scenario: Scenario,
    mut vehicle: Vehicle,
    changed: &mut Vec<String>,
) -> Result<(Scenario, Vehicle), Error> {
    for item in sets {
        let Some((key, value)) = item.split_once('=') else {
            return Err(Error::Usage(format!(
                "--set {item}: expected KEY=VALUE, as in --set body.com_height_m=7 or \
                 --set gravity_m_per_s2=moon"
            )));
        };
        let key = key.trim();
        // A TOML value as a file writes it; a bare word is a string.
        let value = toml::from_str::<toml::Table>(&format!("v = {}", value.trim()))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.trim().to_string()));
        let origin = crate::error::Origin::File(format!("--set {key}"));
        let path: Vec<&str> = key.split('.').collect();
        let number = match value {
            toml::Value::Float(x) => Some(x),
            toml::Value::Integer(n) => Some(n as f64),
            _ => None,
        };
        let input = crate::description::inputs::find(key)
            .filter(|i| number.is_some() && i.get(&vehicle, &scenario).is_some());
        if let (Some(input), Some(x)) = (input, number) {
            // A numeric input through its accessor, which knows what else
            // it touches (a stiffness of its own replaces the surface).
            input.field.check(x, &origin)?;
            input.set(&mut vehicle, &mut scenario, x);
            vehicle.validate(&origin)?;
            scenario.validate(&origin)?;
        } else if VEHICLE_KEYS.contains(&path[0]) {
            // A part the vehicle has not got: its table would be made
            // from the one key and refused for the keys it lacks.
            let missing = match path[0] {
                "gear" => vehicle.gear.is_none(),
                "body" => vehicle.body.is_none(),
                _ => false,
            };
            if missing && path.len() > 1 {
                return Err(Error::Usage(format!(
                    "--set {key}: vehicle `{}` has no [{}]: it is a 1-DOF leg (its mass, \
                     spring, dampers); a 3D vehicle has one (`touchdown land --vehicle booster \
                     --set {item}`)",
                    vehicle.name, path[0]
                )));
            }
            let text = with_key(&vehicle, &path, value, key)?;
            vehicle = Vehicle::from_toml(&text, &origin)?;
        } else if let Some(input) = crate::description::inputs::find(key)
            .filter(|i| number.is_some() && i.get(&vehicle, &scenario).is_none())
        {
            // An input of a part this landing has not got: the scenario's
            // TOML would call its key unknown, which it is not.
            return Err(Error::Usage(format!(
                "--set {key}: this landing has no {} (vehicle `{}` on scenario {}): it is an \
                 input of a strut gear's geometry, or of a soil ground's (--ground-model \
                 soil); land a vehicle or ground that has one, or leave it out",
                input.key, vehicle.name, scenario.id
            )));
        } else {
            let text = with_key(&scenario, &path, value, key)?;
            scenario = Scenario::from_toml(&text, &origin).map_err(|e| match e {
                // Not the scenario's: say where else a key can be.
                Error::Parse { origin, message } if message.contains("unknown field") => {
                    Error::Parse {
                        origin,
                        message: format!(
                            "{message}\n  (a scenario key, as above; a vehicle's is name, \
                             description or under {}.; an input's name is on the inputs page, \
                             docs/guide/inputs-and-json.md)",
                            VEHICLE_KEYS[2..].join("., ")
                        ),
                    }
                }
                e => e,
            })?;
        }
        changed.push(key.to_string());
    }
    Ok((scenario, vehicle))
}

/// `doc` as TOML with the value at `path` replaced (or added).
fn with_key<T: serde::Serialize>(
    doc: &T,
    path: &[&str],
    value: toml::Value,
    key: &str,
) -> Result<String, Error> {
    let usage = |why: String| Error::Usage(format!("--set {key}: {why}"));
    let mut table = toml::Table::try_from(doc).map_err(|e| usage(e.to_string()))?;
    let (last, parents) = path.split_last().expect("a key has a name");
    let mut at = &mut table;
    for part in parents {
        let next = at
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        at = match next {
            toml::Value::Table(t) => t,
            _ => return Err(usage(format!("`{part}` is a value, not a table of keys"))),
        };
    }
    at.insert(last.to_string(), value);
    toml::to_string(&table).map_err(|e| usage(e.to_string()))
}

/// Where a refused 1-DOF input can go instead: to the 3D model through the
/// command's `--model 3d` (or a campaign's `model = "3d"`), or, on a
/// command that has no 3D model, nowhere.
#[derive(Clone, Copy)]
pub(crate) enum ThreeDWay {
    ModelFlag,
    None(&'static str),
}

impl ThreeDWay {
    /// "`with` with --model 3d, or `otherwise`", or only `otherwise`.
    fn remedy(self, with: &str, otherwise: &str) -> String {
        match self {
            ThreeDWay::ModelFlag => format!("{with} with --model 3d, or {otherwise}"),
            ThreeDWay::None(command) => {
                format!("`touchdown {command}` lands the 1-DOF leg only: {otherwise}")
            }
        }
    }
}

/// The 1-DOF leg moves along its own axis only: an input it has no place
/// for (sideways motion, friction, directions about the vertical, the 3D
/// engine) is refused, not listed as changed and ignored.
pub(crate) fn only_1dof_inputs(
    s: &Scenario,
    changed: &[String],
    way: ThreeDWay,
) -> Result<(), Error> {
    let given = |name: &str| changed.iter().any(|c| c == name);
    let sideways = "the 1-DOF leg moves only along its axis, not sideways";
    let unused: [(bool, &str, &str); 7] = [
        (s.drift_mps != 0.0, "drift_mps (--drift)", sideways),
        (
            s.drift_azimuth_deg != 0.0,
            "drift_azimuth_deg (--drift-azimuth)",
            sideways,
        ),
        (
            s.mu.is_some(),
            "mu (--mu)",
            "the 1-DOF leg has no friction: nothing slides",
        ),
        (
            s.tilt_azimuth_deg != 0.0,
            "tilt_azimuth_deg (--tilt-azimuth)",
            "the 1-DOF leg has no direction of tilt (the tilt only sets v0 = v cos(tilt))",
        ),
        (
            s.slope_azimuth_deg != 0.0,
            "slope_azimuth_deg (--slope-azimuth)",
            "the 1-DOF leg stands on flat ground: no slope to turn",
        ),
        (
            s.ground_model == Some(GroundModel::Contact),
            "ground_model = \"contact\" (--ground-model)",
            "the 1-DOF leg has no foot: its ground is the spring in series with it (`series`)",
        ),
        (
            given("engine"),
            "--engine",
            "the 1-DOF model runs on no 3D engine",
        ),
    ];
    if let Some((_, what, why)) = unused.into_iter().find(|(set, ..)| *set) {
        return Err(Error::Usage(format!(
            "{what}: {why}; {}",
            way.remedy("land", "leave it out")
        )));
    }
    // The vehicle's 3D parts, changed by a flag or `--set`: the 1-DOF leg
    // reads its leg, its dampers and its gear's stroke limit, no more.
    let stroke = ["stroke_limit_m", "primary_stroke_m", "strut_stroke_m"];
    let three_d = |c: &str| {
        let (head, key) = c.split_once('.').unwrap_or((c, ""));
        match head {
            "legs" | "body" => true,
            "gear" => !stroke.contains(&key),
            // The vehicle's `[ground]` (the scenario's `ground` is its
            // surface, the 1-DOF leg's spring ground).
            "ground" => !key.is_empty(),
            "sim" => key == "engine",
            _ => false,
        }
    };
    match changed.iter().find(|c| three_d(c)) {
        None => Ok(()),
        Some(c) => Err(Error::Usage(format!(
            "{}: the 1-DOF leg is one leg on its own (its mass, spring, dampers and stroke), \
             with no body, gear geometry, foot ground, friction or 3D engine to change; {}",
            as_given(c),
            way.remedy("land", "leave it out")
        ))),
    }
}

/// `--soil-unloading-ratio` on the 1-DOF leg, which stands on its spring
/// ground: refused here, not by soil's own check, which advises a ground
/// model the 1-DOF commands do not take.
pub(crate) fn no_soil_on_1dof(ratio: Option<f64>, way: ThreeDWay) -> Result<(), Error> {
    match ratio {
        None => Ok(()),
        Some(_) => Err(Error::Usage(format!(
            "--soil-unloading-ratio: the 1-DOF leg stands on its spring ground, not on soil; {}",
            way.remedy("land it on --ground-model soil", "leave it out")
        ))),
    }
}

/// A changed input as the user gave it: a flag (`--legs`), or a `--set`
/// key (`gear.splay_deg`).
fn as_given(changed: &str) -> String {
    if changed.contains('.') {
        changed.to_string()
    } else {
        format!("--{changed}")
    }
}

/// A study command, which lands the MR and passive laws only, refuses an
/// input of another law, changed by a flag or `--set`: it changed nothing.
/// `own_passive`: the command sweeps the passive coefficient itself
/// (`sweep`), so `--c-passive` changes nothing either.
pub(crate) fn only_mr_and_passive(
    changed: &[String],
    command: &str,
    own_passive: bool,
) -> Result<(), Error> {
    only_landed_laws(
        changed,
        &[DamperKind::Mr, DamperKind::Passive],
        command,
        own_passive,
    )
}

/// Refuse a changed input of a law (or of the MR device) that none of
/// `laws`, the ones `command` lands, reads: it was listed as changed and
/// changed nothing (`land --damper passive --c-min 1e5`). `own_passive`:
/// the command sweeps its own passive coefficients.
pub(crate) fn only_landed_laws(
    changed: &[String],
    laws: &[DamperKind],
    command: &str,
    own_passive: bool,
) -> Result<(), Error> {
    use crate::damper::SettingReader;
    // A flag by its name, a `--set` key by its table.
    let reader_of = |c: &str| match c {
        "zeta-sky" => Some(SettingReader::Law(DamperKind::SkyhookContinuous)),
        "force-target" => Some(SettingReader::Law(DamperKind::ForceLimit)),
        "c-passive" => Some(SettingReader::Law(DamperKind::Passive)),
        "c-min" | "zeta" | "c-max" | "mr-lag-ms" | "mr-device" => Some(SettingReader::MrDevice),
        key => SettingReader::of_key(key),
    };
    let landed: Vec<&str> = laws.iter().map(|k| k.name()).collect();
    for c in changed {
        let Some(reader) = reader_of(c) else { continue };
        let c = as_given(c);
        let SettingReader::Law(law) = reader else {
            if !reader.read_by(laws) {
                return Err(Error::Usage(format!(
                    "{c}: an input of the MR device, and `touchdown {command}` lands no law on \
                     it here (it lands {}); add an MR law (--damper mr, or all), or leave it out",
                    landed.join(" and ")
                )));
            }
            continue;
        };
        if law == DamperKind::Passive && own_passive {
            return Err(Error::Usage(format!(
                "{c}: `touchdown {command}` lands the passive damper at its own coefficients \
                 (--coefficients), not at the vehicle's; leave it out"
            )));
        }
        if !reader.read_by(laws) {
            return Err(Error::Usage(format!(
                "{c}: an input of the {} law, which `touchdown {command}` does not land (it lands \
                 {}); `touchdown land --damper {}` does, or leave it out",
                law.name(),
                landed.join(" and "),
                law.name()
            )));
        }
    }
    Ok(())
}

/// `--soil-unloading-ratio`: soil's own input, set on the ground the
/// landing resolves to (the vehicle's, or the model the scenario names);
/// given for any other ground, it is refused.
fn soil_ratio_on_soil(
    ratio: Option<f64>,
    s: &Scenario,
    mut v: Vehicle,
    changed: &mut Vec<String>,
) -> Result<Vehicle, Error> {
    let Some(ratio) = ratio else { return Ok(v) };
    let resolved = v.ground.resolved(s).model();
    if resolved != GroundModel::Soil {
        return Err(Error::Usage(format!(
            "--soil-unloading-ratio: the ground is `{}`, which does not unload; it is soil's \
             (add --ground-model soil), or leave it out",
            resolved.name()
        )));
    }
    ground::SOIL_UNLOADING_RATIO.check(ratio, &CLI)?;
    let soil = v.ground.with_soil_unloading_ratio(ratio);
    set(
        &mut v.ground,
        Some(soil),
        named(&ground::SOIL_UNLOADING_RATIO),
        changed,
    );
    Ok(v)
}

/// The 1-DOF leg stands on the study's flat spring ground: a slope,
/// terrain or soil is refused, not ignored.
pub(crate) fn flat_for_1dof(s: &Scenario, v: &Vehicle, way: ThreeDWay) -> Result<(), Error> {
    if v.ground.resolved(s).model() == GroundModel::Soil {
        return Err(Error::Usage(format!(
            "the soil ground model: the 1-DOF leg stands on the study's spring ground; {}",
            way.remedy("land on soil", "choose --ground-model series")
        )));
    }
    if !s.terrain.is_empty() {
        return Err(Error::Usage(format!(
            "[terrain] (a heightfield or rocks): the 1-DOF leg stands on flat ground; {}",
            way.remedy("land on terrain", "leave [terrain] out")
        )));
    }
    if s.slope_deg == 0.0 {
        return Ok(());
    }
    Err(Error::Usage(format!(
        "slope_deg = {} (--slope): the 1-DOF leg stands on flat ground; {}",
        s.slope_deg,
        way.remedy("land on a slope", "leave the slope out")
    )))
}

/// The name an override is recorded under (the flag without its dashes),
/// from the input's one descriptor.
fn named(field: &Field) -> &'static str {
    field.flag.trim_start_matches("--")
}

/// Apply numeric flags, in order, each named by its descriptor.
fn set_numbers<const N: usize>(
    overrides: [(&mut f64, Option<f64>, Field); N],
    changed: &mut Vec<String>,
) {
    for (slot, value, field) in overrides {
        set(slot, value, named(&field), changed);
    }
}

/// Apply a flag's value. It counts as a change (named in the report, and
/// hashed into the recording's name) only if it changes something:
/// `--legs 4` on a four-legged vehicle is the vehicle as it is.
pub(crate) fn set<T: PartialEq>(
    slot: &mut T,
    value: Option<T>,
    name: &str,
    changed: &mut Vec<String>,
) {
    if let Some(v) = value
        && *slot != v
    {
        *slot = v;
        changed.push(name.to_string());
    }
}

impl ScenarioArgs {
    /// The scenario with the flags applied, and the names of the flags
    /// that changed it.
    pub fn resolve(&self) -> Result<(Scenario, Vec<String>), Error> {
        let mut s = Scenario::load(self.scenario.as_deref().unwrap_or("S2"))?;
        let mut changed = Vec::new();
        set_numbers(
            [
                (&mut s.velocity_mps, self.velocity, scenario::VELOCITY),
                (&mut s.tilt_deg, self.tilt, scenario::TILT),
                (
                    &mut s.tilt_azimuth_deg,
                    self.tilt_azimuth,
                    scenario::TILT_AZIMUTH,
                ),
            ],
            &mut changed,
        );
        set(
            &mut s.velocity_frame,
            self.velocity_frame,
            "velocity-frame",
            &mut changed,
        );
        set_numbers(
            [
                (&mut s.drift_mps, self.drift, scenario::DRIFT),
                (
                    &mut s.drift_azimuth_deg,
                    self.drift_azimuth,
                    scenario::DRIFT_AZIMUTH,
                ),
                (&mut s.slope_deg, self.slope, scenario::SLOPE),
                (
                    &mut s.slope_azimuth_deg,
                    self.slope_azimuth,
                    scenario::SLOPE_AZIMUTH,
                ),
            ],
            &mut changed,
        );
        if let Some(path) = &self.heightfield {
            // The flag's path is the working directory's, not a scenario's.
            if !std::path::Path::new(path).exists() {
                return Err(Error::Usage(format!(
                    "--heightfield {path}: no such file (a relative path is taken from the \
                     working directory: looked for at {})",
                    crate::description::terrain::looked_for(path)
                )));
            }
        }
        if self.heightfield.is_some() && self.heightfield != s.terrain.heightfield {
            s.terrain.grid = None;
        }
        set(
            &mut s.terrain.heightfield,
            self.heightfield.clone().map(Some),
            "heightfield",
            &mut changed,
        );
        set(
            &mut s.ground_model,
            self.ground_model.map(Some),
            "ground-model",
            &mut changed,
        );
        set(
            &mut s.mu,
            self.mu.map(Some),
            named(&scenario::MU),
            &mut changed,
        );
        set(
            &mut s.gravity_m_per_s2,
            self.gravity.map(Some),
            named(&scenario::GRAVITY),
            &mut changed,
        );
        // A preset and a stiffness are one setting: either replaces both.
        let mut ground = (s.surface, s.ground_stiffness_n_per_m);
        set(
            &mut ground,
            self.ground.map(|g| (Some(g), None)),
            "ground",
            &mut changed,
        );
        set(
            &mut ground,
            self.ground_stiffness.map(|kg| (None, Some(kg))),
            named(&scenario::GROUND_STIFFNESS),
            &mut changed,
        );
        (s.surface, s.ground_stiffness_n_per_m) = ground;
        self.sim.apply(&mut s, &mut changed);
        if !changed.is_empty() {
            s.validate(&CLI)?;
        }
        s.terrain.read()?;
        Ok((s, changed))
    }
}

impl VehicleArgs {
    /// The vehicle (`default` unless --vehicle names one) with the flags
    /// applied.
    pub fn resolve(&self, default: &str, changed: &mut Vec<String>) -> Result<Vehicle, Error> {
        let mut v = Vehicle::load(self.vehicle.as_deref().unwrap_or(default))?;
        let before = changed.len();
        if let Some(n) = self.legs {
            match v.gear.as_mut() {
                Some(g) => {
                    let mut legs = g.legs();
                    set(&mut legs, Some(n), named(&vehicle::LEG_COUNT), changed);
                    g.set_legs(legs);
                }
                None => {
                    return Err(Error::Usage(format!(
                        "--legs is a 3D vehicle's leg count, and `{}` is a 1-DOF leg: the 3D \
                         model lands it on one (`touchdown land --vehicle booster --legs 6`)",
                        v.name
                    )));
                }
            }
        }
        set_numbers(
            [
                (&mut v.leg.mass_kg, self.mass, vehicle::MASS),
                (
                    &mut v.leg.stiffness_n_per_m,
                    self.leg_stiffness,
                    vehicle::LEG_STIFFNESS,
                ),
                (
                    &mut v.damper.passive.c_ns_per_m,
                    self.c_passive,
                    fields::C_PASSIVE,
                ),
                (&mut v.damper.mr.c_min_ns_per_m, self.c_min, fields::C_MIN),
                (&mut v.damper.mr.zeta, self.zeta, fields::ZETA),
            ],
            changed,
        );
        set(
            &mut v.damper.mr.cmax_basis,
            self.cmax_basis,
            "cmax-basis",
            changed,
        );
        set(
            &mut v.damper.mr.c_max_ns_per_m,
            self.c_max.map(Some),
            named(&fields::C_MAX),
            changed,
        );
        set(
            &mut v.damper.mr.lag_ms,
            self.mr_lag_ms,
            named(&fields::LAG),
            changed,
        );
        set(
            &mut v.damper.device.model,
            self.mr_device,
            "mr-device",
            changed,
        );
        set_numbers(
            [
                (
                    &mut v.damper.skyhook_continuous.zeta_sky,
                    self.zeta_sky,
                    fields::ZETA_SKY,
                ),
                (
                    &mut v.damper.force_limit.target_n,
                    self.force_target,
                    fields::FORCE_TARGET,
                ),
            ],
            changed,
        );
        if changed.len() > before {
            v.validate(&CLI)?;
        }
        Ok(v)
    }
}

impl OutputArgs {
    /// Fail before any landing (and before a recording is written) when
    /// `-o` cannot be written.
    pub(crate) fn check(&self) -> Result<(), Error> {
        self.output.as_deref().map_or(Ok(()), sink::check_writable)
    }

    pub(crate) fn destination(&self) -> Destination {
        self.output
            .clone()
            .map_or(Destination::Stdout, Destination::File)
    }

    /// Emit the JSON, CSV or table form of a report, as asked.
    pub(crate) fn emit<T: serde::Serialize>(
        &self,
        report: &T,
        table: impl FnOnce(&T) -> String,
        csv: impl FnOnce(&T) -> String,
    ) -> Result<(), Error> {
        let text = if self.json {
            sink::json(report)
        } else if self.csv {
            csv(report)
        } else {
            table(report)
        };
        self.destination().emit(&text)
    }
}

/// Check every value of a list flag against `field`.
pub(crate) fn check_list(values: &[f64], field: &Field) -> Result<(), Error> {
    if values.is_empty() {
        return Err(Error::Usage(format!(
            "{} needs at least one value",
            field.flag
        )));
    }
    for &v in values {
        field.check(v, &CLI)?;
    }
    Ok(())
}

pub(crate) const COEFFICIENTS: Field = Field::new("", "--coefficients", "N s/m")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(1e9));
pub(crate) const MASSES: Field = Field::new("", "--masses", "kg")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e6));
pub(crate) const STIFFNESSES: Field = Field::new("", "--stiffnesses", "N/m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e10));

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// An override is recorded under its descriptor's flag, and that flag
    /// is one `land` takes: the name lives in one place, the descriptor.
    #[test]
    fn every_override_is_named_by_a_flag_clap_knows() {
        let cli = Cli::command();
        let land = cli.find_subcommand("land").expect("land");
        let longs: Vec<String> = land
            .get_arguments()
            .filter_map(|a| a.get_long().map(|l| format!("--{l}")))
            .collect();
        for field in [
            vehicle::MASS,
            vehicle::LEG_STIFFNESS,
            vehicle::LEG_COUNT,
            fields::C_PASSIVE,
            fields::C_MIN,
            fields::ZETA,
            fields::C_MAX,
            fields::LAG,
            fields::ZETA_SKY,
            fields::FORCE_TARGET,
            scenario::VELOCITY,
            scenario::TILT,
            scenario::TILT_AZIMUTH,
            scenario::DRIFT,
            scenario::DRIFT_AZIMUTH,
            scenario::SLOPE,
            scenario::SLOPE_AZIMUTH,
            scenario::MU,
            scenario::GROUND_STIFFNESS,
            scenario::DT,
            scenario::DURATION,
        ] {
            assert!(longs.contains(&field.flag.to_string()), "{}", field.key);
        }
    }

    /// Every flag of every command says what it does: a doc comment left on
    /// the flag above it (as `envelope --engine`'s was) leaves one bare.
    #[test]
    fn every_flag_has_its_own_help() {
        fn walk(cmd: &clap::Command, path: &str, bare: &mut Vec<String>) {
            for arg in cmd.get_arguments() {
                let id = arg.get_id().as_str();
                if arg.is_hide_set() || id == "help" || id == "version" {
                    continue;
                }
                if arg
                    .get_help()
                    .is_none_or(|h| h.to_string().trim().is_empty())
                {
                    bare.push(format!("{path} {id}"));
                }
            }
            for sub in cmd.get_subcommands() {
                walk(sub, &format!("{path} {}", sub.get_name()), bare);
            }
        }
        let mut bare = Vec::new();
        walk(&Cli::command(), "touchdown", &mut bare);
        assert!(bare.is_empty(), "flags with no help: {bare:?}");
    }
}
