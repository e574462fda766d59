//! A Monte Carlo campaign (`campaigns/*.toml`): one vehicle, one base
//! scenario, the damper laws to compare, and the distributions of what
//! changes from one landing to the next.
//!
//! Each landing's draws come from their own random stream (ChaCha8, stream =
//! sample index, seeded by the campaign's seed), so a sample's inputs do not
//! depend on which thread, shard or machine lands it.

use super::inputs::{self, Input};
use super::{EngineKind, ModelKind};
use super::{Scenario, Shipped, Vehicle, parse_toml};
use crate::damper::{DamperKind, SettingReader};
use crate::error::{Error, InputError, Origin};
use crate::field::{Field, conflict};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// Most landings one campaign may ask for.
pub const MAX_SAMPLES: usize = 100_000_000;

/// How many standard deviations of a normal distribution must fit in its
/// input's range.
const NORMAL_REACH: f64 = 6.0;

/// Smallest share of a normal distribution a truncated-normal range must
/// hold, so that drawing by rejection stays quick.
const MIN_TRUNCATED_MASS: f64 = 1e-3;

macro_rules! shipped {
    ($($id:literal),*) => {
        &[$(Shipped {
            name: $id,
            file: concat!("campaigns/", $id, ".toml"),
            text: include_str!(concat!("../../campaigns/", $id, ".toml")),
        }),*]
    };
}

const SHIPPED: &[Shipped] = shipped!("dispersed-s2", "lm-dispersed");

/// The distribution of one dispersed input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "dist", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Distribution {
    /// Every value in [min, max] equally likely.
    Uniform { min: f64, max: f64 },
    /// Gaussian. The input's allowed range must hold mean +- 6 sd; the rare
    /// draw outside it (under 2 in a billion) is drawn again.
    Normal { mean: f64, sd: f64 },
    /// Gaussian restricted to [min, max] (drawn by rejection).
    TruncatedNormal {
        mean: f64,
        sd: f64,
        min: f64,
        max: f64,
    },
}

impl Distribution {
    /// Whether every draw is 0 (a uniform over [0, 0]: the magnitudes'
    /// ranges start at 0, so nothing else is).
    pub fn always_zero(&self) -> bool {
        matches!(*self, Distribution::Uniform { min, max } if min == 0.0 && max == 0.0)
    }

    /// One value from `rng`, inside `field`'s range.
    pub fn draw(&self, rng: &mut ChaCha8Rng, field: &Field) -> f64 {
        match *self {
            Distribution::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
            Distribution::Normal { mean, sd } => loop {
                let x = mean + sd * rng.sample::<f64, _>(StandardNormal);
                if field.check(x, &Origin::CommandLine).is_ok() {
                    break x;
                }
            },
            Distribution::TruncatedNormal { mean, sd, min, max } => loop {
                let x = mean + sd * rng.sample::<f64, _>(StandardNormal);
                if (min..=max).contains(&x) {
                    break x;
                }
            },
        }
    }

    /// The least and the most it draws: a normal's mean -+ 6 sd (what its
    /// validation holds inside the input's range; past it, under 2 draws in
    /// a billion).
    pub fn ends(&self) -> [f64; 2] {
        match *self {
            Distribution::Uniform { min, max } | Distribution::TruncatedNormal { min, max, .. } => {
                [min, max]
            }
            Distribution::Normal { mean, sd } => [mean - 6.0 * sd, mean + 6.0 * sd],
        }
    }

    fn name(&self) -> &'static str {
        match self {
            Distribution::Uniform { .. } => "uniform",
            Distribution::Normal { .. } => "normal",
            Distribution::TruncatedNormal { .. } => "truncated-normal",
        }
    }

    /// Check the parameters, and that every value the distribution can
    /// give lies in `field`'s range.
    fn validate(&self, field: &Field, origin: &Origin) -> Result<(), InputError> {
        let key = format!("dispersions.{}", field.key);
        let at = |part: &str| format!("{key}.{part}");
        let finite = |part: &str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(conflict(
                    origin,
                    &at(part),
                    &format!("= {v} is not a finite number"),
                    "a finite number",
                ))
            }
        };
        let in_range = |part: &str, v: f64| {
            field.check(v, origin).map_err(|e| InputError {
                field: at(part),
                ..e
            })
        };
        let positive_sd = |sd: f64| {
            finite("sd", sd)?;
            if sd > 0.0 {
                Ok(())
            } else {
                Err(conflict(origin, &at("sd"), &format!("= {sd}"), "0 < sd"))
            }
        };
        match *self {
            Distribution::Uniform { min, max } => {
                in_range("min", finite("min", min)?)?;
                in_range("max", finite("max", max)?)?;
                if min > max {
                    return Err(conflict(
                        origin,
                        &at("max"),
                        &format!("= {max} is below min = {min}"),
                        "min <= max",
                    ));
                }
            }
            Distribution::Normal { mean, sd } => {
                finite("mean", mean)?;
                positive_sd(sd)?;
                let (lo, hi) = (mean - NORMAL_REACH * sd, mean + NORMAL_REACH * sd);
                if field.check(lo, origin).is_err() || field.check(hi, origin).is_err() {
                    return Err(conflict(
                        origin,
                        &key,
                        &format!(
                            "is a normal distribution whose mean +- {NORMAL_REACH} sd ({lo} .. {hi}) leaves the allowed range"
                        ),
                        &format!(
                            "{}; narrow sd, or use dist = \"truncated-normal\" with min and max inside the range",
                            field.allowed(origin)
                        ),
                    ));
                }
            }
            Distribution::TruncatedNormal { mean, sd, min, max } => {
                finite("mean", mean)?;
                positive_sd(sd)?;
                in_range("min", finite("min", min)?)?;
                in_range("max", finite("max", max)?)?;
                if min >= max {
                    return Err(conflict(
                        origin,
                        &at("max"),
                        &format!("= {max} is not above min = {min}"),
                        "min < max",
                    ));
                }
                let mass = normal_mass(mean, sd, min, max);
                if mass < MIN_TRUNCATED_MASS {
                    return Err(conflict(
                        origin,
                        &key,
                        &format!(
                            "keeps only {mass:.1e} of its normal distribution between min and max"
                        ),
                        &format!(
                            "a range holding at least {MIN_TRUNCATED_MASS} of it: move min/max toward the mean or widen sd"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The probability a normal(mean, sd) value falls in [min, max], by
/// Simpson's rule (std has no erf; this only guards the rejection loop).
fn normal_mass(mean: f64, sd: f64, min: f64, max: f64) -> f64 {
    let lo = ((min - mean) / sd).max(-12.0);
    let hi = ((max - mean) / sd).min(12.0);
    if lo >= hi {
        return 0.0;
    }
    let n = 2000;
    let h = (hi - lo) / n as f64;
    let pdf = |z: f64| (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let inner: f64 = (1..n)
        .map(|i| pdf(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (pdf(lo) + pdf(hi) + inner) * h / 3.0
}

/// What varies from landing to landing, by input key (any numeric input
/// of [`inputs::INPUTS`]); absent inputs keep the base scenario's (or
/// vehicle's) value. Held in the registry's order, which is the drawing
/// order: the draws of a sample must not depend on anything else, and the
/// ten inputs every row carries come first, so a campaign over them draws
/// what it drew before the others could be dispersed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Dispersions(Vec<(&'static Input, Distribution)>);

impl Dispersions {
    /// The distribution of the input keyed `key`, if it is dispersed.
    pub fn get(&self, key: &str) -> Option<Distribution> {
        self.0.iter().find(|(i, _)| i.key == key).map(|&(_, d)| d)
    }

    /// Disperse the input keyed `key` (or its TOML key) as `d`, in place
    /// of any distribution it had.
    ///
    /// Panics on a key no input has: for code that names its inputs (a
    /// file's keys are checked as it is read).
    pub fn set(&mut self, key: &str, d: Distribution) {
        let input = inputs::find(key).unwrap_or_else(|| panic!("no input is keyed {key}"));
        self.0.retain(|(i, _)| *i != input);
        self.0.push((input, d));
        self.0
            .sort_by_key(|(i, _)| inputs::INPUTS.iter().position(|j| j == *i));
    }

    /// Each dispersed input with its distribution, in drawing order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static Input, Distribution)> + '_ {
        self.0.iter().copied()
    }
}

impl Serialize for Dispersions {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (input, d) in &self.0 {
            map.serialize_entry(input.key, d)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Dispersions {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error as _;
        let given = std::collections::BTreeMap::<String, Distribution>::deserialize(d)?;
        let mut dispersed = Vec::with_capacity(given.len());
        for (name, dist) in given {
            let input = inputs::find(&name)
                .ok_or_else(|| D::Error::unknown_field(&name, inputs::keys()))?;
            if dispersed.iter().any(|&(i, _)| i == input) {
                return Err(D::Error::custom(format!(
                    "dispersions.{name}: {} is dispersed twice (as {} and {})",
                    input.key, input.key, input.field.key
                )));
            }
            dispersed.push((input, dist));
        }
        dispersed.sort_by_key(|(i, _)| inputs::INPUTS.iter().position(|j| j == *i));
        Ok(Dispersions(dispersed))
    }
}

/// The inputs every campaign row carries, in their columns' order: the
/// first of [`inputs::INPUTS`]. Other dispersed inputs add columns.
pub const ROW_INPUTS: [&str; 10] = [
    "velocity_mps",
    "tilt_deg",
    "tilt_azimuth_deg",
    "drift_mps",
    "drift_azimuth_deg",
    "ground_stiffness_n_per_m",
    "mu",
    "mass_kg",
    "slope_deg",
    "slope_azimuth_deg",
];

/// A campaign file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// A shipped vehicle name, or a vehicle file relative to the campaign file.
    pub vehicle: String,
    /// A shipped scenario id, or a scenario file relative to the campaign file.
    #[serde(default = "Campaign::default_scenario")]
    pub scenario: String,
    #[serde(default = "super::default_dampers")]
    pub dampers: Vec<DamperKind>,
    #[serde(default)]
    pub model: ModelKind,
    /// The engine that lands the 3D model [default: the scenario's, rapier].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineKind>,
    pub samples: usize,
    pub seed: u64,
    #[serde(default)]
    pub dispersions: Dispersions,
}

/// One landing's inputs, resolved: the dispersed ones drawn, the others
/// from the base scenario and vehicle: the ten every row carries, and the
/// other dispersed inputs with their draws.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    pub velocity_mps: f64,
    pub tilt_deg: f64,
    pub tilt_azimuth_deg: f64,
    pub drift_mps: f64,
    pub drift_azimuth_deg: f64,
    pub ground_stiffness_n_per_m: f64,
    pub mu: f64,
    pub mass_kg: f64,
    pub slope_deg: f64,
    pub slope_azimuth_deg: f64,
    /// The other dispersed inputs and their values, in drawing order.
    pub others: Vec<(&'static Input, f64)>,
}

impl Draw {
    /// The values of [`ROW_INPUTS`], in their order.
    pub fn row_inputs(&self) -> [f64; ROW_INPUTS.len()] {
        [
            self.velocity_mps,
            self.tilt_deg,
            self.tilt_azimuth_deg,
            self.drift_mps,
            self.drift_azimuth_deg,
            self.ground_stiffness_n_per_m,
            self.mu,
            self.mass_kg,
            self.slope_deg,
            self.slope_azimuth_deg,
        ]
    }

    /// Every input drawn, `key = value`, for a message about this draw.
    pub fn summary(&self) -> String {
        ROW_INPUTS
            .iter()
            .zip(self.row_inputs())
            .map(|(k, v)| (*k, v))
            .chain(self.others.iter().map(|(input, v)| (input.key, *v)))
            .map(|(k, v)| format!("{k} = {}", crate::field::number(v)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A campaign with its vehicle and base scenario loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedCampaign {
    pub campaign: Campaign,
    pub vehicle: Vehicle,
    pub scenario: Scenario,
    pub origin: Origin,
}

impl LoadedCampaign {
    /// The dispersed inputs the 1-DOF leg does not read (drift, friction,
    /// directions about the vertical, gear geometry): a 1-DOF campaign
    /// draws them all the same, so that sample i is one draw on both
    /// models, and says so.
    pub fn unread_by_1dof(&self) -> Vec<&'static str> {
        self.campaign
            .dispersions
            .iter()
            .filter(|(input, _)| !input.one_dof_reads())
            .map(|(input, _)| input.key)
            .collect()
    }

    /// A campaign dispersing an input none of its landings reads is
    /// refused, as an envelope's axis over it is: in 3D a direction (of
    /// tilt, drift or slope) whose magnitude is zero in every sample; on
    /// either model a law's setting (or the MR device's) with no law of the
    /// campaign reading it.
    pub fn check_inputs_used(&self) -> Result<(), Error> {
        let s = &self.scenario;
        let d = &self.campaign.dispersions;
        let laws = &self.campaign.dampers;
        for (input, _) in d.iter() {
            let unread = SettingReader::of_key(input.key).is_some_and(|r| !r.read_by(laws));
            if unread {
                let names: Vec<&str> = laws.iter().map(|k| k.name()).collect();
                return Err(conflict(
                    &self.origin,
                    &format!("dispersions.{}", input.key),
                    &format!(
                        "is dispersed, and no law of the campaign reads it (it lands {})",
                        names.join(" and ")
                    ),
                    "a law that reads it in dampers, or no dispersion of it",
                )
                .into());
            }
        }
        if self.campaign.model != ModelKind::ThreeD {
            return Ok(());
        }
        for (direction, magnitude, base) in [
            ("tilt_azimuth_deg", "tilt_deg", s.tilt_deg),
            ("drift_azimuth_deg", "drift_mps", s.drift_mps),
            ("slope_azimuth_deg", "slope_deg", s.slope_deg),
        ] {
            let never = d.get(magnitude).is_none_or(|m| m.always_zero());
            if d.get(direction).is_some() && base == 0.0 && never {
                return Err(conflict(
                    &self.origin,
                    &format!("dispersions.{direction}"),
                    &format!(
                        "is dispersed, and {magnitude} is 0 in every sample (scenario {}, and \
                         no dispersion of it off 0): the direction turns nothing",
                        s.id
                    ),
                    &format!(
                        "a {magnitude} to turn (in the scenario, or dispersed), or no \
                     dispersion of {direction}"
                    ),
                )
                .into());
            }
        }
        Ok(())
    }

    /// Every corner of the dispersions that size the MR device (the leg's
    /// mass, its spring and the ground's, the law's zeta and c_min) is
    /// checked as `land` checks a leg: refused at its first sample drawing
    /// too low a zeta, a campaign would land or not by how many it draws.
    pub fn check_sizing_corners(&self) -> Result<(), Error> {
        let laws = &self.campaign.dampers;
        if !laws.iter().any(|k| k.on_mr_device()) {
            return Ok(());
        }
        let sized = |v: &Vehicle, s: &Scenario| (v.leg_sizing(s), v.damper.mr.clone());
        let at = |values: &[(&Input, f64)]| {
            let (mut v, mut s) = (self.vehicle.clone(), self.scenario.clone());
            for &(input, x) in values {
                input.set(&mut v, &mut s, x);
            }
            (v, s)
        };
        let base = sized(&self.vehicle, &self.scenario);
        let sizing: Vec<(&Input, [f64; 2])> = self
            .campaign
            .dispersions
            .iter()
            .map(|(input, d)| (input, d.ends()))
            .filter(|&(input, ends)| {
                ends.iter().any(|&x| {
                    let (v, s) = at(&[(input, x)]);
                    sized(&v, &s) != base
                })
            })
            .collect();
        for corner in 0..1usize << sizing.len() {
            let values: Vec<(&Input, f64)> = sizing
                .iter()
                .enumerate()
                .map(|(bit, &(input, ends))| (input, ends[corner >> bit & 1]))
                .collect();
            let (v, s) = at(&values);
            let leg = v.leg_sizing(&s);
            laws.iter()
                .try_for_each(|&k| v.damper.check_sized(k, &leg))
                .map_err(|e| {
                    let corner: Vec<String> = values
                        .iter()
                        .map(|(i, x)| format!("{} = {x}", i.key))
                        .collect();
                    Error::Usage(format!(
                        "{}: the dispersions reach {} (each at an end of its draws), where {e}; \
                         narrow the dispersions there, or change the vehicle's damper",
                        self.origin,
                        corner.join(", ")
                    ))
                })?;
        }
        Ok(())
    }

    /// What its rows are landed in: the campaign (its laws, size, seed,
    /// model, engine and dispersions), the vehicle and the scenario as the
    /// flags left them, and the heightfield's heights.
    pub fn setup_digest(&self) -> String {
        super::setup_digest(
            &(&self.campaign, &self.vehicle, &self.scenario),
            &self.scenario,
        )
    }
}

/// A dispersion keyed by an input's dotted name left unquoted
/// (`gear.splay_deg = { dist = ... }`): TOML reads it as nested tables and
/// serde's own complaint is a "missing field `dist`" on `gear`. Named, with
/// the quoting that fixes it, when the dotted path is an input's name.
fn unquoted_dotted_input(text: &str, origin: &Origin) -> Option<Error> {
    fn dotted(path: String, value: &toml::Value) -> Option<String> {
        let table = value.as_table()?;
        if table.contains_key("dist") {
            return inputs::find(&path).map(|_| path);
        }
        table
            .iter()
            .find_map(|(key, value)| dotted(format!("{path}.{key}"), value))
    }
    let file: toml::Table = toml::from_str(text).ok()?;
    let dispersions = file.get("dispersions")?.as_table()?;
    let name = dispersions.iter().find_map(|(key, value)| {
        let table = value.as_table()?;
        (!table.contains_key("dist"))
            .then(|| dotted(key.clone(), value))
            .flatten()
    })?;
    Some(Error::Parse {
        origin: origin.clone(),
        message: format!(
            "dispersions.{name}: TOML reads an unquoted dotted name as tables inside tables; \
             quote the input's name: \"{name}\" = {{ dist = ... }} (or [dispersions.\"{name}\"])"
        ),
    })
}

impl Campaign {
    fn default_scenario() -> String {
        "S2".into()
    }

    /// Load a shipped campaign by name or a campaign file by path, with
    /// its vehicle and scenario.
    pub fn load(spec: &str) -> Result<LoadedCampaign, Error> {
        let (text, origin) = super::resolve(spec, SHIPPED, "campaign")?;
        let campaign: Campaign = parse_toml(&text, &origin)
            .map_err(|e| unquoted_dotted_input(&text, &origin).unwrap_or(e))?;
        campaign.validate(&origin)?;
        let shipped = SHIPPED.iter().any(|s| s.name.eq_ignore_ascii_case(spec));
        let (vehicle, mut scenario) =
            super::load_beside(spec, shipped, &campaign.vehicle, &campaign.scenario)?;
        if let Some(engine) = campaign.engine {
            scenario.sim.engine = engine;
        }
        if campaign.model == ModelKind::ThreeD {
            vehicle.three_d()?;
        }
        super::check_dampers_on(
            &campaign.dampers,
            &vehicle,
            campaign.model == ModelKind::ThreeD,
            &origin,
        )?;
        for (input, _) in campaign.dispersions.iter() {
            if input.get(&vehicle, &scenario).is_none() {
                return Err(conflict(
                    &origin,
                    &format!("dispersions.{}", input.key),
                    &format!(
                        "is an input vehicle {} does not have here (its gear's, or its \
                         ground's under scenario {})",
                        vehicle.name, campaign.scenario
                    ),
                    "an input of the landing (a strut gear's for the gear's geometry, soil's \
                     ratio on soil)",
                )
                .into());
            }
        }
        if campaign.dispersions.get("slope_deg").is_some() && scenario.terrain.heightfield.is_some()
        {
            return Err(conflict(
                &origin,
                "dispersions.slope_deg",
                &format!("is given over scenario {}'s heightfield", campaign.scenario),
                "a slope or a heightfield (tilt the heightfield's heights for both)",
            )
            .into());
        }
        Ok(LoadedCampaign {
            campaign,
            vehicle,
            scenario,
            origin,
        })
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(conflict(
                origin,
                "samples",
                &format!("= {} is out of range", self.samples),
                &format!("1 <= samples <= {MAX_SAMPLES}"),
            ));
        }
        super::check_dampers(&self.dampers, origin)?;
        for (input, d) in self.dispersions.iter() {
            d.validate(&input.keyed(), origin)?;
        }
        Ok(())
    }

    /// The distributions given, as (input, distribution name) pairs.
    pub fn dispersed(&self) -> Vec<(&'static str, &'static str)> {
        self.dispersions
            .iter()
            .map(|(input, d)| (input.key, d.name()))
            .collect()
    }

    pub fn shipped_names() -> impl Iterator<Item = &'static str> {
        SHIPPED.iter().map(|s| s.name)
    }
}

impl LoadedCampaign {
    /// The inputs of sample `index`: its own random stream, so the same
    /// seed gives the same draws for it wherever it runs.
    pub fn draw(&self, index: usize) -> Draw {
        let mut rng = ChaCha8Rng::seed_from_u64(self.campaign.seed);
        rng.set_stream(index as u64);
        let (v, s) = (&self.vehicle, &self.scenario);
        let mut row = [0.0; ROW_INPUTS.len()];
        let mut others = Vec::new();
        for input in inputs::INPUTS {
            let dispersed = self.campaign.dispersions.get(input.key);
            let value = dispersed.map(|d| d.draw(&mut rng, &input.keyed()));
            match ROW_INPUTS.iter().position(|&k| k == input.key) {
                Some(column) => {
                    row[column] = value.or_else(|| input.get(v, s)).expect("a row's input")
                }
                None => others.extend(value.map(|x| (input, x))),
            }
        }
        Draw {
            velocity_mps: row[0],
            tilt_deg: row[1],
            tilt_azimuth_deg: row[2],
            drift_mps: row[3],
            drift_azimuth_deg: row[4],
            ground_stiffness_n_per_m: row[5],
            mu: row[6],
            mass_kg: row[7],
            slope_deg: row[8],
            slope_azimuth_deg: row[9],
            others,
        }
    }

    /// The vehicle and scenario of one landing: every input set through
    /// its registry entry.
    pub fn apply(&self, d: &Draw) -> (Vehicle, Scenario) {
        let mut vehicle = self.vehicle.clone();
        let mut s = self.scenario.clone();
        for (key, x) in ROW_INPUTS.iter().zip(d.row_inputs()) {
            // A stiffness of its own replaces the surface preset: only
            // where the stiffness is drawn.
            if *key == "ground_stiffness_n_per_m" && self.campaign.dispersions.get(key).is_none() {
                continue;
            }
            let input = inputs::find(key).expect("a row input is an input");
            input.set(&mut vehicle, &mut s, x);
        }
        for &(input, x) in &d.others {
            input.set(&mut vehicle, &mut s, x);
        }
        (vehicle, s)
    }
}
