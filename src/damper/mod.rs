//! Damper laws: what damping coefficient a strut gets for the next step.
//!
//! One small trait, one file per law, shared by every model. A model asks
//! its law for a coefficient at the start of each step, from the strut's
//! state at that moment, and holds it through the step (the study's rule).
//! A new law is one new file here plus one line in each registry the
//! compiler then points to (every match on a law is exhaustive): its
//! variant in [`DamperKind`] (and [`DamperKind::ALL`], which the command
//! line's `--damper` choices and the terminal, JSON and CSV names come
//! from), its settings in [`DamperSettings`], its arm in [`Damper`], and its
//! look in `sink::style::law` (legend, column name, colour, shared by the
//! viewer, the SVG plots and the terminal).

pub mod crush;
pub mod custom;
pub mod device;
mod force_limit;
mod lag;
mod passive;
mod peak_min;
mod skyhook;
mod skyhook_continuous;

/// The laws' numeric inputs, by their descriptors (TOML key, flag, unit,
/// range): what the command line's overrides are named from.
pub mod fields {
    pub use super::force_limit::TARGET as FORCE_TARGET;
    pub use super::passive::C_PASSIVE;
    pub use super::peak_min::STROKE_LIMIT;
    pub use super::skyhook::{C_MAX, C_MIN, LAG, ZETA};
    pub use super::skyhook_continuous::ZETA_SKY;
}

pub use device::{Device, DeviceKind, DeviceSettings};
pub use force_limit::{ForceLimit, ForceLimitSettings};
pub use lag::ActuationLag;
pub use passive::{Passive, PassiveSettings};
pub use peak_min::{PeakMin, PeakMinSettings};
pub use skyhook::{CmaxBasis, SkyhookMr, SkyhookSettings};
pub use skyhook_continuous::{ContinuousSkyhook, ContinuousSkyhookSettings};

use crate::error::{InputError, Origin};
use serde::{Deserialize, Serialize};

/// What a law sees of its strut at the start of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutState {
    /// Stroke (m): 0 at first contact, positive in compression.
    pub stroke: f64,
    /// Stroke rate (m/s): positive while the strut compresses.
    pub stroke_rate: f64,
    /// The body's own velocity along the strut at the hip (m/s), positive
    /// toward the foot: what a skyhook damps. On the 1-DOF leg, whose
    /// ground is inertial, it equals the stroke rate.
    pub body_rate: f64,
}

/// What a law needs to know about the strut it damps, to size itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutSizing {
    /// Mass carried by this strut (kg).
    pub mass_kg: f64,
    /// The strut's own spring (N/m).
    pub stiffness_n_per_m: f64,
    /// The spring the mass feels: strut and ground in series (N/m).
    pub effective_stiffness_n_per_m: f64,
    /// The spring in the model's strut force: k_eff in 1-DOF and on the 3D
    /// series ground, k on the 3D contact ground (N/m).
    pub spring_n_per_m: f64,
    /// The model's time step: a law's coefficient holds for this long (s).
    pub dt_s: f64,
    /// Gravity where it lands (m/s^2): the laws that predict the stroke
    /// ahead weigh the mass with it.
    pub gravity_m_per_s2: f64,
}

/// A damper control law.
pub trait DamperLaw {
    /// Which law this is.
    fn kind(&self) -> DamperKind;
    /// The coefficient (N s/m) for the step that starts in `strut`.
    fn coefficient(&mut self, strut: &StrutState) -> f64;
    /// Smallest and largest coefficient the law can command (N s/m).
    fn bounds(&self) -> (f64, f64);
    /// A force-limiting law's target and how often it could not hold it;
    /// `None` for the other laws.
    fn force_limit(&self) -> Option<ForceLimitOutcome> {
        None
    }
    /// The device that turns the coefficient into a force.
    fn device(&self) -> Device {
        Device::Viscous
    }
    /// The time the next step starts at (s), told by the run loop before
    /// each ask; only a law that reads the clock keeps it.
    #[inline(always)]
    fn clock(&mut self, _time_s: f64) {}
}

/// What a force-limiting law aimed at, and where it could not get there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceLimitOutcome {
    pub target_n: f64,
    /// Steps in which even c_min passed the target (summed over struts).
    pub infeasible_steps: usize,
    /// Peak-minimising law only: the stroke it must stop within (m).
    pub stroke_limit_m: Option<f64>,
}

impl ForceLimitOutcome {
    /// The outcome of several struts under the same target.
    pub fn sum(outcomes: impl IntoIterator<Item = Option<Self>>) -> Option<Self> {
        outcomes
            .into_iter()
            .flatten()
            .reduce(|a, b| ForceLimitOutcome {
                target_n: a.target_n,
                infeasible_steps: a.infeasible_steps + b.infeasible_steps,
                ..a
            })
    }
}

/// The laws touchdown knows, by their name on the command line and in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DamperKind {
    /// Two-state skyhook magnetorheological damper.
    Mr,
    /// Fixed-coefficient passive damper.
    Passive,
    /// Continuous skyhook on the MR damper: c = c_sky v_body / v_stroke, clipped.
    SkyhookContinuous,
    /// MR damper holding the strut force under a target.
    ForceLimit,
    /// The force limit at the lowest target the leg allows: a flat-topped force.
    PeakMin,
    /// Crushable honeycomb in place of the leg's spring and damper: absorbs
    /// once, stays crushed (3D; the vehicle's `[damper.crush]`).
    Crush,
    /// A law handed in by a binding (a Python function), on the MR device.
    /// Not a choice on the command line nor in a file: it has no settings
    /// there to build it from.
    #[value(skip)]
    #[serde(skip_deserializing)]
    Custom,
}

/// Its name, as on the command line and in JSON.
impl std::fmt::Display for DamperKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl DamperKind {
    pub fn name(self) -> &'static str {
        match self {
            DamperKind::Mr => "mr",
            DamperKind::Passive => "passive",
            DamperKind::SkyhookContinuous => "skyhook-continuous",
            DamperKind::ForceLimit => "force-limit",
            DamperKind::PeakMin => "peak-min",
            DamperKind::Crush => "crush",
            DamperKind::Custom => "custom",
        }
    }

    /// Whether the law rides on the leg's spring, as the study's 1-DOF leg
    /// has it (every law but the crushable absorber, which is its own).
    pub fn on_spring(self) -> bool {
        self != DamperKind::Crush
    }

    /// Whether the law commands the MR device, within its [c_min, c_max]
    /// (every law but the passive damper and the crushable absorber).
    pub fn on_mr_device(self) -> bool {
        !matches!(self, DamperKind::Passive | DamperKind::Crush)
    }

    /// Every law the command line and the files offer, in the order reports
    /// list them (a custom law comes only from a binding).
    pub const ALL: [DamperKind; 6] = [
        DamperKind::Mr,
        DamperKind::Passive,
        DamperKind::SkyhookContinuous,
        DamperKind::ForceLimit,
        DamperKind::PeakMin,
        DamperKind::Crush,
    ];

    /// The laws on the leg's spring: `--damper all`, and every law the
    /// 1-DOF leg lands.
    pub const ON_SPRING: [DamperKind; 5] = [
        DamperKind::Mr,
        DamperKind::Passive,
        DamperKind::SkyhookContinuous,
        DamperKind::ForceLimit,
        DamperKind::PeakMin,
    ];
}

/// Who reads a `[damper.*]` setting: one law, or the MR device (every law
/// on it: its range, lag and model).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SettingReader {
    Law(DamperKind),
    MrDevice,
}

impl SettingReader {
    /// The reader of the setting keyed `key` (`damper.mr.zeta`); None for
    /// a key outside `[damper.*]`.
    pub fn of_key(key: &str) -> Option<SettingReader> {
        Some(match key.strip_prefix("damper.")?.split_once('.')?.0 {
            "skyhook_continuous" => SettingReader::Law(DamperKind::SkyhookContinuous),
            "force_limit" => SettingReader::Law(DamperKind::ForceLimit),
            "peak_min" => SettingReader::Law(DamperKind::PeakMin),
            "crush" => SettingReader::Law(DamperKind::Crush),
            "passive" => SettingReader::Law(DamperKind::Passive),
            "mr" | "device" => SettingReader::MrDevice,
            _ => return None,
        })
    }

    /// Whether any of `laws` reads it.
    pub fn read_by(self, laws: &[DamperKind]) -> bool {
        match self {
            SettingReader::Law(law) => laws.contains(&law),
            SettingReader::MrDevice => laws.iter().any(|k| k.on_mr_device()),
        }
    }

    /// Why no law of `group` (a grid, a campaign) reads it.
    pub fn unread_in(self, group: &str) -> String {
        match self {
            SettingReader::Law(DamperKind::Passive) => {
                format!("no law of the {group} is the passive damper")
            }
            SettingReader::Law(law) => format!("no law of the {group} is the {} law", law.name()),
            SettingReader::MrDevice => format!("no law of the {group} runs on the MR device"),
        }
    }
}

/// Every law's settings, as a vehicle file gives them (`[damper.*]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperSettings {
    pub passive: PassiveSettings,
    pub mr: SkyhookSettings,
    /// The laws beyond the study's run on the MR device of `[damper.mr]`.
    #[serde(default)]
    pub skyhook_continuous: ContinuousSkyhookSettings,
    #[serde(default)]
    pub force_limit: ForceLimitSettings,
    #[serde(default)]
    pub peak_min: PeakMinSettings,
    /// The crushable absorber, for the `crush` law; none: the vehicle has
    /// no honeycomb to land on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crush: Option<crush::CrushSettings>,
    /// The `custom` law's callback, when a binding hands one in.
    #[serde(skip)]
    pub custom: Option<custom::CustomSettings>,
    /// How the MR laws' coefficient becomes a force: viscous (the study's),
    /// Bingham or Bouc-Wen.
    #[serde(default)]
    pub device: DeviceSettings,
}

impl DamperSettings {
    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        self.passive.validate(origin)?;
        self.mr.validate(origin)?;
        self.skyhook_continuous.validate(origin)?;
        self.force_limit.validate(origin)?;
        self.peak_min.validate(origin)?;
        if let Some(c) = &self.crush {
            c.validate(origin)?;
        }
        self.device.validate(origin)
    }

    /// Whether these settings can build the law of `kind`: the crush law
    /// needs the vehicle's `[damper.crush]`.
    pub fn offers(&self, kind: DamperKind) -> Result<(), crate::error::Error> {
        if kind == DamperKind::Crush && self.crush.is_none() {
            return Err(crate::error::Error::Usage(
                "the crush law lands on the vehicle's crushable absorber, and this vehicle has \
                 none: add a [damper.crush] table (compression = [[stroke_m, load_n], ...]; see \
                 docs/guide/laws-and-devices.md) or choose another --damper"
                    .into(),
            ));
        }
        if kind == DamperKind::Custom && self.custom.is_none() {
            return Err(crate::error::Error::Usage(
                "the custom law is a callback handed in from Python (touchdown.Law); \
                 choose one of the built-in laws here"
                    .into(),
            ));
        }
        Ok(())
    }

    /// Whether these settings can build the law of `kind` for `strut`:
    /// [`Self::offers`], and an MR device whose field-on coefficient, sized
    /// from zeta on this strut, is not below its field-off one.
    pub fn check_sized(
        &self,
        kind: DamperKind,
        strut: &StrutSizing,
    ) -> Result<(), crate::error::Error> {
        self.offers(kind)?;
        if kind.on_mr_device() {
            self.mr.check_range(strut).map_err(|e| {
                crate::error::Error::Usage(format!(
                    "the {} law runs on the MR device, and {e}",
                    kind.name()
                ))
            })?;
        }
        Ok(())
    }

    /// The law of `kind`, sized for `strut`, with the MR device's actuation
    /// lag when it runs on it (every law but the passive one).
    pub fn build(&self, kind: DamperKind, strut: &StrutSizing) -> Damper {
        let law = self.law(kind, strut);
        let (c_min, c_max) = law.bounds();
        let (lag, device) = match &law {
            Law::Passive(_) => (None, Device::Viscous),
            Law::Crush(c) => (None, c.device()),
            _ => (
                ActuationLag::new(self.mr.lag_ms * 1e-3, strut.dt_s, c_min),
                self.device.build(c_min, c_max),
            ),
        };
        // The force-limiting laws predict the device's force where they can.
        let law = match law {
            Law::ForceLimit(l) => Law::ForceLimit(l.on_device(&device)),
            Law::PeakMin(l) => Law::PeakMin(l.on_device(&device)),
            other => other,
        };
        Damper { law, lag, device }
    }

    fn law(&self, kind: DamperKind, strut: &StrutSizing) -> Law {
        match kind {
            DamperKind::Mr => Law::Mr(SkyhookMr::new(&self.mr, strut)),
            DamperKind::Passive => Law::Passive(Passive::new(&self.passive)),
            DamperKind::SkyhookContinuous => Law::SkyhookContinuous(ContinuousSkyhook::new(
                &self.skyhook_continuous,
                &self.mr,
                strut,
            )),
            DamperKind::ForceLimit => {
                Law::ForceLimit(ForceLimit::new(&self.force_limit, &self.mr, strut))
            }
            DamperKind::PeakMin => Law::PeakMin(PeakMin::new(&self.peak_min, &self.mr, strut)),
            DamperKind::Crush => Law::Crush(crush::CrushLaw {
                crush: crush::Crush::new(
                    self.crush
                        .as_ref()
                        .expect("the crush law is chosen only for a vehicle with [damper.crush]"),
                ),
            }),
            DamperKind::Custom => Law::Custom(custom::CustomLaw::new(
                self.custom
                    .as_ref()
                    .expect("the custom law is chosen only with its callback"),
                self.mr.bounds(strut),
            )),
        }
    }
}

/// A law on its device: the law, and the MR actuation lag between what it
/// commands and what the damper delivers (none when instantaneous).
#[derive(Debug, Clone, PartialEq)]
pub struct Damper {
    pub law: Law,
    pub lag: Option<ActuationLag>,
    pub device: Device,
}

/// Any of the laws, chosen at run time. An enum rather than a trait object
/// so that the law inlines into the models' step loops (a virtual call per
/// step cost a third of a 1-DOF landing). Not `Copy`: a custom law holds
/// its callback.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    Mr(SkyhookMr),
    Passive(Passive),
    SkyhookContinuous(ContinuousSkyhook),
    ForceLimit(ForceLimit),
    PeakMin(PeakMin),
    Crush(crush::CrushLaw),
    Custom(custom::CustomLaw),
}

/// `$body` with `$d` bound to whichever law `$damper` holds.
macro_rules! each_law {
    ($damper:expr, $d:ident => $body:expr) => {
        match $damper {
            Law::Mr($d) => $body,
            Law::Passive($d) => $body,
            Law::SkyhookContinuous($d) => $body,
            Law::ForceLimit($d) => $body,
            Law::PeakMin($d) => $body,
            Law::Crush($d) => $body,
            Law::Custom($d) => $body,
        }
    };
}

impl DamperLaw for Law {
    fn kind(&self) -> DamperKind {
        each_law!(self, d => d.kind())
    }
    #[inline(always)]
    fn coefficient(&mut self, strut: &StrutState) -> f64 {
        each_law!(self, d => d.coefficient(strut))
    }
    fn bounds(&self) -> (f64, f64) {
        each_law!(self, d => d.bounds())
    }
    fn force_limit(&self) -> Option<ForceLimitOutcome> {
        each_law!(self, d => d.force_limit())
    }
    #[inline(always)]
    fn clock(&mut self, time_s: f64) {
        if let Law::Custom(d) = self {
            d.clock(time_s)
        }
    }
}

impl DamperLaw for Damper {
    fn kind(&self) -> DamperKind {
        self.law.kind()
    }
    /// The law's command, through the lag when there is one.
    #[inline(always)]
    fn coefficient(&mut self, strut: &StrutState) -> f64 {
        let commanded = self.law.coefficient(strut);
        match &mut self.lag {
            None => commanded,
            Some(lag) => lag.step(commanded),
        }
    }
    fn bounds(&self) -> (f64, f64) {
        self.law.bounds()
    }
    fn force_limit(&self) -> Option<ForceLimitOutcome> {
        self.law.force_limit()
    }
    fn device(&self) -> Device {
        self.device
    }
    #[inline(always)]
    fn clock(&mut self, time_s: f64) {
        self.law.clock(time_s)
    }
}
