//! A landing-stability envelope (`envelopes/*.toml`): one vehicle and base
//! scenario, a grid over two of its inputs, the laws to compare, and the
//! axis along which the edge of the upright region is refined by
//! bisection. Always the 3D model: tipping over is a 3D question.

use super::inputs;
use super::{EngineKind, GroundModel, Scenario, Shipped, Vehicle, parse_toml};
use crate::damper::{DamperKind, SettingReader};
use crate::error::{Error, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};

/// The most grid points along one axis, and bisection steps per edge.
pub const MAX_STEPS: usize = 1000;
pub const MAX_ITERATIONS: usize = 30;

const SHIPPED: &[Shipped] = &[
    Shipped {
        name: "slope-drift",
        file: "envelopes/slope-drift.toml",
        text: include_str!("../../envelopes/slope-drift.toml"),
    },
    Shipped {
        name: "lm-slope6",
        file: "envelopes/lm-slope6.toml",
        text: include_str!("../../envelopes/lm-slope6.toml"),
    },
    Shipped {
        name: "lm-slope12",
        file: "envelopes/lm-slope12.toml",
        text: include_str!("../../envelopes/lm-slope12.toml"),
    },
];

pub const DURATION: Field = super::scenario::DURATION.keyed("duration_s");

/// An input an envelope can vary: any numeric input of the landing, by
/// its key ([`inputs::INPUTS`]).
#[derive(Clone, Copy, PartialEq)]
pub struct Input(&'static inputs::Input);

impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl Serialize for Input {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.key())
    }
}

impl<'de> Deserialize<'de> for Input {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Input::named(&name).ok_or_else(|| serde::de::Error::unknown_variant(&name, inputs::keys()))
    }
}

impl Input {
    /// The input named `name` (its key or its TOML key).
    pub fn named(name: &str) -> Option<Input> {
        inputs::find(name).map(Input)
    }

    /// The input's descriptor under its key: its allowed range.
    pub fn field(self) -> Field {
        self.0.keyed()
    }

    /// The key, as in the envelope file and the rows.
    pub fn key(self) -> &'static str {
        self.0.key
    }

    /// Its axis title on a plot.
    pub fn title(self) -> String {
        self.0.title()
    }

    fn is(self, key: &str) -> bool {
        self.0.key == key
    }

    /// Set this input to `value` in a landing's vehicle and scenario.
    pub fn apply(self, vehicle: &mut Vehicle, s: &mut Scenario, value: f64) {
        self.0.set(vehicle, s, value)
    }
}

/// One axis of the grid: `steps` values from `from` to `to`, both ends in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub input: Input,
    pub from: f64,
    pub to: f64,
    pub steps: usize,
}

impl Axis {
    /// The axis' `i`th value.
    pub fn at(&self, i: usize) -> f64 {
        if self.steps == 1 {
            return self.from;
        }
        let t = i as f64 / (self.steps - 1) as f64;
        // Exact at both ends.
        if i + 1 == self.steps {
            self.to
        } else {
            self.from + t * (self.to - self.from)
        }
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.steps).map(|i| self.at(i)).collect()
    }
}

/// Which axis the edge is refined along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Along {
    X,
    Y,
}

/// `[boundary]`: bisection of the upright region's edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Boundary {
    #[serde(default = "Boundary::default_along")]
    pub along: Along,
    /// Halvings of each bracket between neighbouring cells that differ:
    /// the edge is then known to a cell's width / 2^iterations.
    #[serde(default = "Boundary::default_iterations")]
    pub iterations: usize,
}

impl Default for Boundary {
    fn default() -> Self {
        Boundary {
            along: Self::default_along(),
            iterations: Self::default_iterations(),
        }
    }
}

impl Boundary {
    fn default_along() -> Along {
        Along::X
    }
    fn default_iterations() -> usize {
        6
    }
}

/// An envelope file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Envelope {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// A shipped vehicle name, or a vehicle file beside the envelope file.
    pub vehicle: String,
    /// A shipped scenario id, or a scenario file beside the envelope file.
    #[serde(default = "Envelope::default_scenario")]
    pub scenario: String,
    #[serde(default = "super::default_dampers")]
    pub dampers: Vec<DamperKind>,
    /// Simulated time per landing (s) [default: the scenario's]: long
    /// enough for a slow tip-over to show.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// The engine that lands the grid [default: the scenario's, rapier].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineKind>,
    pub x: Axis,
    pub y: Axis,
    #[serde(default)]
    pub boundary: Boundary,
}

/// An envelope with its vehicle and base scenario loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedEnvelope {
    pub envelope: Envelope,
    pub vehicle: Vehicle,
    pub scenario: Scenario,
}

impl Envelope {
    fn default_scenario() -> String {
        "S2".into()
    }

    /// Load a shipped envelope by name or an envelope file by path, with
    /// its vehicle and scenario.
    pub fn load(spec: &str) -> Result<LoadedEnvelope, Error> {
        let (text, origin) = super::resolve(spec, SHIPPED, "envelope")?;
        let envelope: Envelope = parse_toml(&text, &origin)?;
        envelope.validate(&origin)?;
        let shipped = SHIPPED.iter().any(|s| s.name.eq_ignore_ascii_case(spec));
        let (vehicle, mut scenario) =
            super::load_beside(spec, shipped, &envelope.vehicle, &envelope.scenario)?;
        let (_, gear) = vehicle.three_d()?;
        super::check_dampers_on(&envelope.dampers, &vehicle, true, &origin)?;
        for axis in [envelope.x.input, envelope.y.input] {
            // Soil's ratio is asked after the scenario's ground is known.
            if axis.0.get(&vehicle, &scenario).is_none() && !axis.is("soil_unloading_ratio") {
                return Err(conflict(
                    &origin,
                    "x.input or y.input",
                    &format!(
                        "is {}, which vehicle {} (a {} gear, on the {} ground) does not have",
                        axis.key(),
                        vehicle.name,
                        gear.kind(),
                        vehicle.ground.resolved(&scenario).model().name()
                    ),
                    "an input of the landing (a strut gear's, for the gear's geometry)",
                )
                .into());
            }
        }
        let slopes = [envelope.x.input, envelope.y.input]
            .iter()
            .any(|i| i.is("slope_deg"));
        if slopes && scenario.terrain.heightfield.is_some() {
            return Err(conflict(
                &origin,
                "x.input or y.input",
                &format!(
                    "is slope_deg, over scenario {}'s heightfield",
                    envelope.scenario
                ),
                "a slope or a heightfield (tilt the heightfield's heights for both)",
            )
            .into());
        }
        if let Some(d) = envelope.duration_s {
            scenario.sim.duration_s = Some(d);
            scenario.sim.validate(&origin)?;
        }
        if let Some(engine) = envelope.engine {
            scenario.sim.engine = engine;
        }
        envelope.check_inputs_used(&vehicle, &scenario, &origin)?;
        let loaded = LoadedEnvelope {
            envelope,
            vehicle,
            scenario,
        };
        loaded.check_cells(&origin)?;
        Ok(loaded)
    }

    /// An axis over an input no landing of the grid uses is refused, not
    /// drawn as a map of identical cells: a direction (of tilt, drift or
    /// slope) whose magnitude is zero in every cell, the soil's unloading
    /// ratio on a ground that is not soil, the series ground's damping, a
    /// law's setting with that law not among the grid's.
    fn check_inputs_used(&self, v: &Vehicle, s: &Scenario, origin: &Origin) -> Result<(), Error> {
        for (name, axis, other) in [("x", &self.x, &self.y), ("y", &self.y, &self.x)] {
            // Somewhere nonzero: in the base scenario, or along the other axis.
            let somewhere = |magnitude: &str, base: f64| {
                base != 0.0
                    || (other.input.is(magnitude) && other.values().iter().any(|&x| x != 0.0))
            };
            let unused = match axis.input.key() {
                "tilt_azimuth_deg" => {
                    (!somewhere("tilt_deg", s.tilt_deg)).then_some("the tilt is 0 in every cell")
                }
                "drift_azimuth_deg" => {
                    (!somewhere("drift_mps", s.drift_mps)).then_some("the drift is 0 in every cell")
                }
                "slope_azimuth_deg" => {
                    (!somewhere("slope_deg", s.slope_deg)).then_some("the slope is 0 in every cell")
                }
                "soil_unloading_ratio" => (v.ground.resolved(s).model() != GroundModel::Soil)
                    .then_some("the ground is not soil"),
                "ground.damping_ratio" => (v.ground.resolved(s).model() == GroundModel::Series)
                    .then_some("the series ground, folded into the strut's spring, has no damping"),
                _ => None,
            }
            .map(str::to_string)
            .or_else(|| {
                SettingReader::of_key(axis.input.key())
                    .filter(|r| !r.read_by(&self.dampers))
                    .map(|r| r.unread_in("grid"))
            });
            if let Some(why) = unused {
                return Err(conflict(
                    origin,
                    &format!("{name}.input"),
                    &format!(
                        "is {}, which no landing of the grid uses: {why}",
                        axis.input.key()
                    ),
                    "an input the landings use (give its magnitude a value, in the scenario \
                     or on the other axis, choose the ground that has it, or land the law \
                     that reads it)",
                )
                .into());
            }
        }
        Ok(())
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        DURATION.check_opt(self.duration_s, origin)?;
        for (name, axis) in [("x", &self.x), ("y", &self.y)] {
            let field = axis.input.field();
            for (end, v) in [("from", axis.from), ("to", axis.to)] {
                field.check(v, origin).map_err(|mut e| {
                    e.field = format!("{name}.{end} (of {})", axis.input.key());
                    e
                })?;
            }
            if !(1..=MAX_STEPS).contains(&axis.steps) {
                return Err(conflict(
                    origin,
                    &format!("{name}.steps"),
                    &format!("= {} is out of range", axis.steps),
                    &format!("1 <= {name}.steps <= {MAX_STEPS}"),
                )
                .into());
            }
            // One point is `from` alone; two or more span a width.
            let (single, flat) = (axis.steps == 1, axis.from == axis.to);
            if single != flat {
                let problem = if single {
                    format!(
                        "= 1 lands {name}.from alone, but {name}.to = {} differs",
                        axis.to
                    )
                } else {
                    format!(
                        "= {} lands the same {} = {} {} times (from = to)",
                        axis.steps,
                        axis.input.key(),
                        axis.from,
                        axis.steps
                    )
                };
                return Err(conflict(
                    origin,
                    &format!("{name}.steps"),
                    &problem,
                    &format!("{name}.steps = 1 with from = to, or steps >= 2 with from != to"),
                )
                .into());
            }
        }
        if self.x.input == self.y.input {
            return Err(conflict(
                origin,
                "y.input",
                &format!("is x.input again ({})", self.x.input.key()),
                "two different inputs",
            )
            .into());
        }
        let iterations = Field::new("boundary.iterations", "", "halvings")
            .min(Bound::Closed(0.0))
            .max(Bound::Closed(MAX_ITERATIONS as f64));
        iterations.check(self.boundary.iterations as f64, origin)?;
        super::check_dampers(&self.dampers, origin)?;
        Ok(())
    }

    /// The axis the edge is refined along, and the other (one line of
    /// cells per value of it).
    pub fn axes(&self) -> (&Axis, &Axis) {
        match self.boundary.along {
            Along::X => (&self.x, &self.y),
            Along::Y => (&self.y, &self.x),
        }
    }

    pub fn shipped_names() -> impl Iterator<Item = &'static str> {
        SHIPPED.iter().map(|s| s.name)
    }
}

impl LoadedEnvelope {
    /// Every cell's vehicle is checked as `land` checks one: each axis'
    /// values alone may make a gear (splay 0, or hip radius 0) while a
    /// corner of the two does not (every foot at one point), and a low zeta
    /// may size the MR device's field-on below its field-off.
    fn check_cells(&self, origin: &Origin) -> Result<(), Error> {
        let (x, y) = (&self.envelope.x, &self.envelope.y);
        for a in x.values() {
            for b in y.values() {
                let (v, s) = self.at(a, b);
                let sizing = v.leg_sizing(&s);
                v.validate(origin)
                    .and_then(|()| {
                        self.envelope
                            .dampers
                            .iter()
                            .try_for_each(|&k| v.damper.check_sized(k, &sizing))
                    })
                    .map_err(|e| {
                        Error::Usage(format!(
                            "{origin}: the cell {} = {a}, {} = {b} on the grid makes vehicle {} \
                             impossible: {e}",
                            x.input.key(),
                            y.input.key(),
                            v.name
                        ))
                    })?;
            }
        }
        Ok(())
    }

    /// The vehicle and scenario of the landing at (x, y).
    pub fn at(&self, x: f64, y: f64) -> (Vehicle, Scenario) {
        let (mut v, mut s) = (self.vehicle.clone(), self.scenario.clone());
        self.envelope.x.input.apply(&mut v, &mut s, x);
        self.envelope.y.input.apply(&mut v, &mut s, y);
        (v, s)
    }
}
