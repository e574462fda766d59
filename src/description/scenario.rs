//! The landing scenario: how fast, how tilted, on what ground.

use super::terrain::Terrain;
use super::{EngineKind, Shipped, parse_toml, resolve};
use crate::error::{Error, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};

pub const VELOCITY: Field = Field::new("velocity_mps", "--velocity", "m/s")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(100.0));
pub const TILT: Field = Field::new("tilt_deg", "--tilt", "deg")
    .min(Bound::Closed(0.0))
    .max(Bound::Open(90.0));
pub const SLOPE: Field = Field::new("slope_deg", "--slope", "deg")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(45.0));
pub const SLOPE_AZIMUTH: Field = Field::new("slope_azimuth_deg", "--slope-azimuth", "deg")
    .min(Bound::Closed(-360.0))
    .max(Bound::Closed(360.0));
pub const TILT_AZIMUTH: Field = Field::new("tilt_azimuth_deg", "--tilt-azimuth", "deg")
    .min(Bound::Closed(-360.0))
    .max(Bound::Closed(360.0));
pub const DRIFT: Field = Field::new("drift_mps", "--drift", "m/s")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(100.0));
pub const DRIFT_AZIMUTH: Field = Field::new("drift_azimuth_deg", "--drift-azimuth", "deg")
    .min(Bound::Closed(-360.0))
    .max(Bound::Closed(360.0));
pub const MU: Field = Field::new("mu", "--mu", "friction coefficient")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(10.0));
pub const GROUND_STIFFNESS: Field =
    Field::new("ground_stiffness_n_per_m", "--ground-stiffness", "N/m")
        .min(Bound::Open(0.0))
        .max(Bound::Closed(1e12));
pub const GRAVITY: Field = Field::new("gravity_m_per_s2", "--gravity", "m/s^2")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const DT: Field = Field::new("sim.dt_s", "--dt", "s")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(0.1));
pub const DURATION: Field = Field::new("sim.duration_s", "--duration", "s")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(3600.0));

/// More steps than this would not fit a trace in memory comfortably.
pub const MAX_STEPS: usize = 50_000_000;

/// Gravity where the vehicle lands, by name (m/s^2): the study's Earth
/// figure and the two other bodies landers are built for.
pub const NAMED_GRAVITY: [(&str, f64); 3] = [
    ("earth", crate::units::GRAVITY),
    ("moon", 1.62),
    ("mars", 3.71),
];

/// Gravity written as a number (m/s^2) or a body's name: `moon`, `mars`,
/// `earth`; the number is range-checked with the scenario.
pub fn parse_gravity(text: &str) -> Result<f64, String> {
    let name = text.trim().to_ascii_lowercase();
    if let Some((_, g)) = NAMED_GRAVITY.iter().find(|(n, _)| *n == name) {
        return Ok(*g);
    }
    text.trim().parse::<f64>().map_err(|_| {
        format!(
            "`{text}` is neither a number in m/s^2 nor one of {}",
            gravity_names()
        )
    })
}

fn gravity_names() -> String {
    NAMED_GRAVITY
        .iter()
        .map(|(n, g)| format!("{n} ({g})"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Serde's reading of `gravity_m_per_s2`: a number or a name.
fn gravity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    struct Gravity;
    impl serde::de::Visitor<'_> for Gravity {
        type Value = f64;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a number in m/s^2 or one of {}", gravity_names())
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<f64, E> {
            Ok(v)
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }
        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<f64, E> {
            parse_gravity(v).map_err(E::custom)
        }
    }
    d.deserialize_any(Gravity).map(Some)
}

/// The study's run length (s): a 1-DOF landing's when none is given.
pub const STUDY_DURATION_S: f64 = 3.0;

/// How long a 3D landing given no duration runs at most while its outcome
/// is not decided (s): a slow tip-over on a slope shows in under 10 s.
pub const DECIDE_BOUND_S: f64 = 30.0;

macro_rules! shipped {
    ($($id:literal),*) => {
        &[$(Shipped {
            name: $id,
            file: concat!("scenarios/", $id, ".toml"),
            text: include_str!(concat!("../../scenarios/", $id, ".toml")),
        }),*]
    };
}

/// Every shipped scenario: the nine of the study's Table 1, then the
/// flown gears' cases (the LM's design cases and one past them, Apollo
/// 11's touchdown, RETALT1's design case).
const EVERY: &[Shipped] = shipped!(
    "S1", "S2", "S3", "S4", "S5", "S6", "S7", "S8", "S9", "LM-V", "LM-VH", "LM-S6", "LM-S12",
    "LM-PAST", "AP11", "RETALT1"
);

/// The nine scenarios of the study's Table 1.
const SHIPPED: &[Shipped] = EVERY.split_at(9).0;

/// The study's ground presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Surface {
    /// 200,000 N/m
    Soft,
    /// 800,000 N/m
    Medium,
    /// 2,000,000 N/m
    Hard,
}

impl Surface {
    pub fn stiffness_n_per_m(self) -> f64 {
        match self {
            Surface::Soft => 2e5,
            Surface::Medium => 8e5,
            Surface::Hard => 2e6,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Surface::Soft => "soft",
            Surface::Medium => "medium",
            Surface::Hard => "hard",
        }
    }
}

/// The direction of the touchdown velocity (3D model; the 1-DOF model
/// always lands with v cos(tilt)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityFrame {
    /// Magnitude v along the vehicle axis: vertical part v cos(tilt), as in the study.
    #[default]
    Body,
    /// Magnitude v straight down.
    Vertical,
}

impl VelocityFrame {
    pub fn name(self) -> &'static str {
        match self {
            VelocityFrame::Body => "body",
            VelocityFrame::Vertical => "vertical",
        }
    }
}

/// Time step and duration of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSettings {
    /// Fixed time step (s); the study's is 1 ms.
    #[serde(default = "SimSettings::default_dt")]
    pub dt_s: f64,
    /// Simulated time from touchdown (s). None: the study's 3 s for the
    /// 1-DOF leg; a 3D landing runs until its outcome is decided (upright
    /// or tipped), at most [`DECIDE_BOUND_S`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// The engine that steps the 3D model (the 1-DOF leg has its own RK4).
    #[serde(default)]
    pub engine: EngineKind,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            dt_s: Self::default_dt(),
            duration_s: None,
            engine: EngineKind::default(),
        }
    }
}

impl SimSettings {
    fn default_dt() -> f64 {
        1e-3
    }

    /// Steps of a run given `duration_s`, or `otherwise` seconds: the
    /// duration rounded to whole steps.
    pub fn steps_or(&self, otherwise: f64) -> usize {
        (self.duration_s.unwrap_or(otherwise) / self.dt_s).round() as usize
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        DT.check(self.dt_s, origin)?;
        DURATION.check_opt(self.duration_s, origin)?;
        // Not steps() == 0: that rounds, and would run a 0.06 s landing
        // as one 0.1 s step.
        if let Some(d) = self.duration_s.filter(|d| *d < self.dt_s) {
            return Err(conflict(
                origin,
                DURATION.name(origin),
                &format!("= {d} s is shorter than one step of {} s", self.dt_s),
                "duration >= dt",
            )
            .into());
        }
        if self.steps_or(DECIDE_BOUND_S) > MAX_STEPS {
            return Err(conflict(
                origin,
                DT.name(origin),
                &format!("gives {} steps", self.steps_or(DECIDE_BOUND_S)),
                &format!("duration / dt <= {MAX_STEPS}"),
            )
            .into());
        }
        Ok(())
    }
}

/// A scenario file (`scenarios/*.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub id: String,
    #[serde(default)]
    pub name: String,
    /// Touchdown speed (m/s), along the vehicle axis.
    pub velocity_mps: f64,
    /// Tilt of the vehicle axis from the vertical (deg).
    #[serde(default)]
    pub tilt_deg: f64,
    /// Ground preset; or give `ground_stiffness_n_per_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface: Option<Surface>,
    /// Ground stiffness (N/m); instead of `surface`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_stiffness_n_per_m: Option<f64>,
    /// Azimuth of the tilt about the vertical, from leg 0 (deg): 0 puts
    /// leg 0 down first (3D model).
    #[serde(default)]
    pub tilt_azimuth_deg: f64,
    #[serde(default)]
    pub velocity_frame: VelocityFrame,
    /// Horizontal drift speed at touchdown, added to the touchdown velocity
    /// (m/s; 3D model).
    #[serde(default)]
    pub drift_mps: f64,
    /// Direction of the drift about the vertical, from leg 0 (deg).
    #[serde(default)]
    pub drift_azimuth_deg: f64,
    /// Slope of the ground (deg, 0 flat); 3D model.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub slope_deg: f64,
    /// Which way the ground slopes down, from leg 0 as a tilt's azimuth
    /// (deg).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub slope_azimuth_deg: f64,
    /// Uneven ground: a heightfield and rocks (3D model).
    #[serde(default, skip_serializing_if = "Terrain::is_empty")]
    pub terrain: Terrain,
    /// Ground model; the vehicle's `[ground]` when absent (3D model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_model: Option<crate::description::GroundModel>,
    /// Friction coefficient; the vehicle's `[ground]` when absent (3D model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<f64>,
    /// Gravity (m/s^2, or `moon`, `mars`, `earth`); Earth's 9.81, the
    /// study's, when absent. Both models and every law use it.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "gravity"
    )]
    pub gravity_m_per_s2: Option<f64>,
    #[serde(default)]
    pub sim: SimSettings,
}

impl Scenario {
    /// The study's nominal scenario, S2.
    pub fn nominal() -> Scenario {
        Scenario::load("S2").expect("the shipped S2 scenario is valid")
    }

    /// The nine scenarios of Table 1, in order.
    pub fn study_scenarios() -> Vec<Scenario> {
        SHIPPED
            .iter()
            .map(|s| Scenario::load(s.name).expect("shipped scenarios are valid"))
            .collect()
    }

    /// Load a shipped scenario by id (`S1`..`S9`, `LM-V`, `AP11`, ...) or a
    /// scenario file by path.
    pub fn load(spec: &str) -> Result<Scenario, Error> {
        let (text, origin) = resolve(spec, EVERY, "scenario")?;
        Scenario::from_toml(&text, &origin)
    }

    pub fn from_toml(text: &str, origin: &Origin) -> Result<Scenario, Error> {
        let mut scenario: Scenario = parse_toml(text, origin)?;
        scenario.terrain.anchor(origin);
        scenario.validate(origin)?;
        scenario.terrain.read()?;
        Ok(scenario)
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        VELOCITY.check(self.velocity_mps, origin)?;
        TILT.check(self.tilt_deg, origin)?;
        TILT_AZIMUTH.check(self.tilt_azimuth_deg, origin)?;
        SLOPE.check(self.slope_deg, origin)?;
        SLOPE_AZIMUTH.check(self.slope_azimuth_deg, origin)?;
        DRIFT.check(self.drift_mps, origin)?;
        DRIFT_AZIMUTH.check(self.drift_azimuth_deg, origin)?;
        MU.check_opt(self.mu, origin)?;
        GRAVITY.check_opt(self.gravity_m_per_s2, origin)?;
        GROUND_STIFFNESS.check_opt(self.ground_stiffness_n_per_m, origin)?;
        self.terrain.validate(origin)?;
        if self.terrain.heightfield.is_some() && self.slope_deg != 0.0 {
            return Err(conflict(
                origin,
                SLOPE.name(origin),
                "is given together with terrain.heightfield",
                "a slope or a heightfield (tilt the heightfield's heights for both)",
            )
            .into());
        }
        let (surface_name, stiffness_name) = match origin {
            Origin::File(_) => ("surface", GROUND_STIFFNESS.key),
            Origin::CommandLine => ("--ground", GROUND_STIFFNESS.flag),
        };
        match (self.surface, self.ground_stiffness_n_per_m) {
            (Some(_), Some(_)) => {
                return Err(conflict(
                    origin,
                    stiffness_name,
                    &format!("is given together with {surface_name}"),
                    &format!("one of {surface_name} (soft|medium|hard) or {stiffness_name}"),
                )
                .into());
            }
            (None, None) => {
                return Err(conflict(
                    origin,
                    surface_name,
                    "is missing",
                    &format!("one of {surface_name} (soft|medium|hard) or {stiffness_name}"),
                )
                .into());
            }
            _ => {}
        }
        self.sim.validate(origin)
    }

    /// Gravity where it lands (m/s^2): the scenario's, or Earth's.
    pub fn gravity_m_per_s2(&self) -> f64 {
        self.gravity_m_per_s2.unwrap_or(crate::units::GRAVITY)
    }

    /// Ground stiffness (N/m), from the preset or the explicit value.
    pub fn ground_stiffness_n_per_m(&self) -> f64 {
        self.ground_stiffness_n_per_m
            .or(self.surface.map(Surface::stiffness_n_per_m))
            .expect("a validated scenario has a ground")
    }

    /// The ground's name for reports: the preset, or "custom".
    pub fn ground_name(&self) -> &'static str {
        self.surface.map_or("custom", Surface::name)
    }

    /// Vertical touchdown speed (m/s), the 1-DOF leg's: along a tilted
    /// body axis, v cos(tilt), as in the study; straight down, v.
    pub fn vertical_velocity_mps(&self) -> f64 {
        match self.velocity_frame {
            VelocityFrame::Body => self.velocity_mps * self.tilt_deg.to_radians().cos(),
            VelocityFrame::Vertical => self.velocity_mps,
        }
    }

    pub fn shipped_ids() -> impl Iterator<Item = &'static str> {
        EVERY.iter().map(|s| s.name)
    }
}

/// Serde's test for a key left out when it is zero (flat ground).
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}
