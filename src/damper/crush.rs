//! Crushable absorber: aluminium honeycomb that takes a landing's energy
//! once and stays crushed, as in the Apollo LM's struts. Its force is a
//! table of stages, each a stroke crushed at a constant load, in
//! compression and (separately, with cartridges of its own) in tension,
//! with an elastic rate before it crushes and the strut bearings' friction
//! as a fraction of the force.
//!
//! An elastic-plastic element: the strut's force is the elastic rate times
//! its stroke past the crushed set, capped at the load of the stage the set
//! is in; a step that would pass the cap crushes the set forward (a return
//! map), and the load times the stroke crushed is the energy the honeycomb
//! absorbed, never returned. The crushed set stays: the next load starts
//! where the last one left it. It replaces the leg's spring and damper: no
//! spring pushes a crushed strut back out.

use super::device::Bingham;
use super::{DamperKind, DamperLaw, StrutState};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};

pub const STAGE_STROKE: Field = Field::new("damper.crush stage stroke", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const STAGE_LOAD: Field = Field::new("damper.crush stage load", "", "N")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e10));
pub const ELASTIC: Field = Field::new("damper.crush.elastic_n_per_m", "", "N/m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e12));
pub const FRICTION: Field = Field::new("damper.crush.bearing_friction", "", "of the strut force")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(1.0));
pub const CRUSHED: Field = Field::new("damper.crush.crushed_m", "", "m")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(100.0));

/// The most stages a table may have, each way.
pub const MAX_STAGES: usize = 4;

/// The rate below which the bearings' friction is smoothed, as a Bingham
/// device's yield is (m/s).
const BEARING_V_EPS: f64 = 0.01;

/// `[damper.crush]` in a vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrushSettings {
    /// Stages in compression, in the order they crush: `[stroke_m, load_n]`.
    pub compression: Vec<[f64; 2]>,
    /// Stages in tension, likewise; none: the strut extends freely.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tension: Vec<[f64; 2]>,
    /// The strut's stiffness before the honeycomb crushes (N/m) [default:
    /// the first compression stage's load reached in 1% of its stroke].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elastic_n_per_m: Option<f64>,
    /// Bearing friction as a fraction of the strut's force, resisting its
    /// motion (the LM's: 0.1 to 0.2).
    #[serde(default)]
    pub bearing_friction: f64,
    /// Compression stroke already crushed before this landing (m): a
    /// strut's last landing's [`CrushState::compressed_m`].
    #[serde(default)]
    pub crushed_m: f64,
}

/// One table of stages, fixed size so the absorber stays `Copy`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stages {
    /// Where each stage ends, from the first stage's start (m).
    ends: [f64; MAX_STAGES],
    loads: [f64; MAX_STAGES],
    len: usize,
}

impl Stages {
    fn new(table: &[[f64; 2]]) -> Self {
        let mut s = Stages::default();
        let mut end = 0.0;
        for (i, [stroke, load]) in table.iter().take(MAX_STAGES).enumerate() {
            end += stroke;
            s.ends[i] = end;
            s.loads[i] = *load;
        }
        s.len = table.len().min(MAX_STAGES);
        s
    }

    /// The stroke all stages crush (m).
    pub fn total_m(&self) -> f64 {
        if self.len == 0 {
            0.0
        } else {
            self.ends[self.len - 1]
        }
    }

    /// The load at crushed set `set` and the set where that stage ends:
    /// past the last stage the last load holds (to the strut's end stop).
    fn at(&self, set: f64) -> (f64, f64) {
        for i in 0..self.len {
            if set < self.ends[i] {
                return (self.loads[i], self.ends[i]);
            }
        }
        (self.loads[self.len - 1], f64::INFINITY)
    }

    /// The set after a deflection `d` past `set` at elastic rate `k`
    /// crushes what the loads cannot hold, and the work of crushing it:
    /// each stage's load times the stroke it crushed (J).
    fn crush(&self, k: f64, set: f64, d: f64) -> (f64, f64) {
        let (mut set, mut d, mut work) = (set, d, 0.0);
        loop {
            let (load, end) = self.at(set);
            if k * d <= load {
                return (set, work);
            }
            let flow = (d - load / k).min(end - set);
            set += flow;
            d -= flow;
            work += load * flow;
            if set < end {
                return (set, work);
            }
        }
    }
}

/// Where a strut's honeycomb is: crushed so far, each way (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrushState {
    pub compressed_m: f64,
    pub extended_m: f64,
}

/// The absorber of one strut, built from its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crush {
    compression: Stages,
    tension: Stages,
    /// Elastic rate before crushing (N/m).
    pub elastic_n_per_m: f64,
    pub bearing_friction: f64,
    /// The state it starts a landing in.
    pub initial: CrushState,
}

impl Crush {
    pub fn new(s: &CrushSettings) -> Self {
        let compression = Stages::new(&s.compression);
        let [stroke, load] = s.compression[0];
        Crush {
            compression,
            tension: Stages::new(&s.tension),
            elastic_n_per_m: s.elastic_n_per_m.unwrap_or(load / (0.01 * stroke)),
            bearing_friction: s.bearing_friction,
            initial: CrushState {
                compressed_m: s.crushed_m,
                extended_m: 0.0,
            },
        }
    }

    /// The same absorber with its elastic rate in series with a spring
    /// `k` (the series ground's).
    pub fn in_series(mut self, k: f64) -> Self {
        self.elastic_n_per_m = crate::units::series_stiffness(self.elastic_n_per_m, k);
        self
    }

    /// The stroke the compression stages crush (m).
    pub fn compression_stroke_m(&self) -> f64 {
        self.compression.total_m()
    }

    /// Deflection of the elastic element at `stroke` (m): positive
    /// compressed, negative stretched; zero where the strut is free.
    fn deflection(&self, s: &CrushState, stroke: f64) -> f64 {
        let d = stroke - (s.compressed_m - s.extended_m);
        if d < 0.0 && self.tension.len == 0 {
            0.0
        } else {
            d
        }
    }

    /// Crush what the strut at `stroke` cannot hold elastically, and say
    /// what the honeycomb absorbed doing it (J): the plastic work, each
    /// stage's load times the stroke it crushed. (Not the elastic energy
    /// the return map removes: a step's overshoot past the load, held at
    /// the load by the step, never did the rest of that work.)
    pub fn settle(&self, s: &mut CrushState, stroke: f64) -> f64 {
        let k = self.elastic_n_per_m;
        let d = self.deflection(s, stroke);
        if d > 0.0 {
            let (set, work) = self.compression.crush(k, s.compressed_m, d);
            s.compressed_m = set;
            work
        } else if d < 0.0 {
            let (set, work) = self.tension.crush(k, s.extended_m, -d);
            s.extended_m = set;
            work
        } else {
            0.0
        }
    }

    /// The strut's force at `stroke` (N), positive pushing its ends apart.
    #[inline]
    pub fn force_n(&self, s: &CrushState, stroke: f64) -> f64 {
        self.elastic_n_per_m * self.deflection(s, stroke)
    }

    /// The elastic energy the strut holds at `stroke` (J).
    #[inline]
    pub fn stored_j(&self, s: &CrushState, stroke: f64) -> f64 {
        0.5 * self.elastic_n_per_m * self.deflection(s, stroke).powi(2)
    }

    /// The bearings' friction under a strut force `force_n`, as a Bingham
    /// yield that both engines solve implicitly with the step.
    pub fn bearing(&self, force_n: f64) -> Bingham {
        Bingham::yielding(self.bearing_friction * force_n.abs(), BEARING_V_EPS)
    }
}

impl CrushSettings {
    /// Check `[damper.crush]`.
    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        self.validate_as("damper.crush", origin)
    }

    /// Check the table where the file has it (`gear.secondary.crush`): its
    /// errors name its keys there.
    pub fn validate_as(&self, table: &str, origin: &Origin) -> Result<(), InputError> {
        self.checks(origin).map_err(|mut e| {
            if let Some(key) = e.field.strip_prefix("damper.crush") {
                e.field = format!("{table}{key}");
            }
            e
        })
    }

    fn checks(&self, origin: &Origin) -> Result<(), InputError> {
        let check = |table: &[[f64; 2]], name: &str| -> Result<(), InputError> {
            if table.len() > MAX_STAGES {
                return Err(conflict(
                    origin,
                    &format!("damper.crush.{name}"),
                    &format!("has {} stages", table.len()),
                    &format!("1 to {MAX_STAGES} stages of [stroke_m, load_n]"),
                ));
            }
            for [stroke, load] in table {
                STAGE_STROKE.check(*stroke, origin)?;
                STAGE_LOAD.check(*load, origin)?;
            }
            Ok(())
        };
        if self.compression.is_empty() {
            return Err(conflict(
                origin,
                "damper.crush.compression",
                "is empty",
                &format!("1 to {MAX_STAGES} stages of [stroke_m, load_n]"),
            ));
        }
        check(&self.compression, "compression")?;
        check(&self.tension, "tension")?;
        ELASTIC.check_opt(self.elastic_n_per_m, origin)?;
        FRICTION.check(self.bearing_friction, origin)?;
        CRUSHED.check(self.crushed_m, origin)?;
        Ok(())
    }
}

/// The absorber as a law: it commands nothing; its device is the
/// honeycomb ([`super::Device::Crush`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrushLaw {
    pub crush: Crush,
}

impl DamperLaw for CrushLaw {
    fn kind(&self) -> DamperKind {
        DamperKind::Crush
    }
    #[inline(always)]
    fn coefficient(&mut self, _strut: &StrutState) -> f64 {
        0.0
    }
    fn bounds(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn device(&self) -> super::Device {
        super::Device::Crush(self.crush)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lm_primary() -> Crush {
        Crush::new(&CrushSettings {
            compression: vec![[0.254, 20.0e3], [0.558, 42.4e3]],
            tension: vec![],
            elastic_n_per_m: Some(1e8),
            bearing_friction: 0.0,
            crushed_m: 0.0,
        })
    }

    /// Loaded past its first stage's 20 kN, the honeycomb crushes, holds
    /// 20 kN, and keeps the set when unloaded; past 0.254 m it holds the
    /// second stage's 42.4 kN. The energy it absorbed is the load times
    /// the stroke crushed, to the elastic ramp's share.
    #[test]
    fn crushes_in_stages_and_keeps_its_set() {
        let c = lm_primary();
        let mut s = CrushState::default();
        let mut absorbed = 0.0;
        let mut stroke = 0.0;
        while stroke < 0.2 {
            stroke += 1e-4;
            absorbed += c.settle(&mut s, stroke);
            assert!(c.force_n(&s, stroke) <= 20.0e3 * (1.0 + 1e-12));
        }
        assert!((c.force_n(&s, stroke) - 20.0e3).abs() < 1e-6);
        let crushed = stroke - 20.0e3 / 1e8;
        assert!((s.compressed_m - crushed).abs() < 1e-12);
        assert!((absorbed - 20.0e3 * crushed).abs() < 1e-6 * absorbed);
        // Unloaded, nothing pushes back and the set stays.
        assert_eq!(c.force_n(&s, 0.1), 0.0);
        c.settle(&mut s, 0.1);
        assert!((s.compressed_m - crushed).abs() < 1e-12);
        // Reloaded, it is elastic up to its set, then crushes on.
        assert!(c.force_n(&s, crushed + 1e-4) > 0.0);
        let mut far = 0.3;
        c.settle(&mut s, far);
        assert!((c.force_n(&s, far) - 42.4e3).abs() < 1e-6);
        far += 0.01;
        c.settle(&mut s, far);
        assert!((s.compressed_m - (far - 42.4e3 / 1e8)).abs() < 1e-12);
    }
}
