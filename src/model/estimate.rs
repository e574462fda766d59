//! How long a landing takes to compute, from its step count and what a
//! step costs on the model and engine it runs on: said on stderr (even with
//! `--quiet`) before work that will take more than ten seconds starts, so
//! that a run of hours is not begun by mistake.
//!
//! The costs are this project's measurements on a 2-core VM
//! (docs/guide/speed.md): an estimate, good to a factor of two on another
//! machine, and an upper bound for a 3D landing run until decided (it stops
//! once upright or tipped, most within seconds).

use super::three_d::ThreeDModel;
use super::three_d::ground::Base;
use crate::description::EngineKind;

/// One 1-DOF step: the step map's 7 ns (the study's laws); the laws
/// without a map run the stages, 48 ns, and a yielding device more.
const ONE_DOF_STEP_S: f64 = 1e-8;
/// One physics step of a four-legged vehicle, the rest scaling with the
/// legs: the reduced step's 8 ms and Rapier's 23 ms a 3 s landing.
const REDUCED_STEP_S: f64 = 3e-6;
const RAPIER_STEP_S: f64 = 8e-6;
/// A step past the landing, the vehicle at rest on its feet, against a
/// landing's: about 17 us on Rapier and 7 us on the reduced step (60 s
/// and 300 s landings of the booster, both laws; 600 s took 11.5 to 20 s),
/// 1.2 to 2.4 times a landing's. A run until decided stops at rest: its
/// steps are a landing's.
const RESTING_FACTOR: f64 = 2.0;
/// How long a landing lasts before it rests, for [`RESTING_FACTOR`] (s).
const LANDING_S: f64 = 3.0;
/// A foot's heightfield query through the grid's pyramid (every ground on
/// both engines: on Rapier's series ground it places the foot's pad), per
/// cell it looks into: a few on flat ground at any spacing, 0.6 / spacing
/// on a 12 deg slope.
const REDUCED_CELL_S: f64 = 1.2e-7;
/// Under this a run is not worth a word.
const SAY_PAST_S: f64 = 10.0;

/// The CPU time of one landing (s), and whether it is an upper bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    pub cpu_s: f64,
    pub at_most: bool,
}

/// A 1-DOF landing of `steps` steps.
pub fn one_dof(steps: usize) -> Estimate {
    Estimate {
        cpu_s: steps as f64 * ONE_DOF_STEP_S,
        at_most: false,
    }
}

/// A 3D landing of `model`, its heightfield's queries included.
pub fn three_d(model: &ThreeDModel) -> Estimate {
    let legs = model.legs() as f64;
    let step = match model.engine {
        EngineKind::Reduced => REDUCED_STEP_S,
        EngineKind::Rapier => RAPIER_STEP_S,
    } * legs
        / 4.0;
    // A foot's query on a heightfield: the cells the pyramid descends to,
    // as 1 / spacing at most.
    let query = match &model.terrain.base {
        Base::Heightfield(grid) => {
            let reach = model.foot_radius_m + model.reach_m(0.0);
            (4.0 + 2.0 * reach / grid.source.spacing_m) * REDUCED_CELL_S
        }
        Base::Plane(_) => 0.0,
    };
    let physics_steps = model.steps as f64 * model.substeps as f64;
    let landing_steps = if model.until_decided {
        physics_steps
    } else {
        physics_steps.min(LANDING_S / model.dt_s * model.substeps as f64)
    };
    let resting_steps = physics_steps - landing_steps;
    Estimate {
        cpu_s: (landing_steps + RESTING_FACTOR * resting_steps) * (step + legs * query),
        at_most: model.until_decided,
    }
}

/// Say on stderr how long `landings` landings of `each` will take on
/// `threads` threads, when it is more than ten seconds: the line names
/// `what` and the way to shorten it.
pub fn say(what: &str, landings: usize, each: Estimate, threads: usize, shorten: &str) {
    let threads = threads.clamp(1, landings.max(1));
    let wall = each.cpu_s * landings as f64 / threads as f64;
    if wall < SAY_PAST_S {
        return;
    }
    let about = if each.at_most {
        "at most about"
    } else {
        "about"
    };
    let landings = if landings == 1 {
        "one landing".to_string()
    } else {
        format!("{landings} landings")
    };
    eprintln!(
        "{what}: {landings}, {about} {} on {threads} thread{} (estimated from the steps; {shorten} to shorten it)",
        duration(wall),
        if threads == 1 { "" } else { "s" }
    );
}

/// Threads a run uses: `--threads`, else one per core.
pub fn threads(flag: Option<usize>) -> usize {
    flag.unwrap_or_else(rayon::current_num_threads)
}

/// A duration as a person says it: 40 s, 12 min, 3.5 h, 9 days.
pub fn duration(s: f64) -> String {
    if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.0} days", s / 86_400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A heightfield's share of a landing's cost at most doubles as its
    /// spacing halves, on every ground and engine: the feet meet it through
    /// the grid's pyramid (on Rapier's series ground, through their pads).
    #[test]
    fn a_finer_heightfield_costs_at_most_twice_as_much() {
        use crate::description::terrain::Heightfield;
        use crate::description::{GroundModel, Scenario, Vehicle};
        use std::sync::Arc;
        let booster = Vehicle::load("booster").unwrap();
        // A 3 s landing's estimate, less the same on the plane: the grid's.
        let grid_s = |ground: Option<GroundModel>, engine: EngineKind, spacing: Option<f64>| {
            let mut s = Scenario::nominal();
            s.ground_model = ground;
            s.sim.engine = engine;
            s.sim.duration_s = Some(3.0);
            if let Some(spacing) = spacing {
                let n = (12.0 / spacing) as usize;
                s.terrain.heightfield = Some("flat".into());
                s.terrain.grid = Some(Arc::new(Heightfield {
                    spacing_m: spacing,
                    origin_m: Some([-6.0, -6.0]),
                    heights_m: vec![vec![0.0; n]; n],
                }));
            }
            three_d(&ThreeDModel::resolved(&booster, &s).unwrap()).cpu_s
        };
        let grid = |ground, engine, spacing| {
            grid_s(ground, engine, Some(spacing)) - grid_s(ground, engine, None)
        };
        for (engine, ground) in EngineKind::ALL
            .into_iter()
            .flat_map(|e| [None, Some(GroundModel::Series)].map(|g| (e, g)))
        {
            let ratio = grid(ground, engine, 0.05) / grid(ground, engine, 0.1);
            assert!(ratio > 1.0 && ratio < 2.0, "{engine} {ground:?}: {ratio}");
        }
        // The booster's 3 s landing on the plane: 3,000 steps at 8 us.
        let plane = grid_s(None, EngineKind::Rapier, None);
        assert!((plane - 0.024).abs() < 1e-9, "{plane}");
    }

    #[test]
    fn durations_read_as_people_say_them() {
        assert_eq!(duration(40.2), "40 s");
        assert_eq!(duration(720.0), "12 min");
        assert_eq!(duration(12_600.0), "3.5 h");
        assert_eq!(duration(9.0 * 86_400.0), "9 days");
    }
}
