//! Soil that keeps energy against independent truth: with an unloading
//! ratio of 1 it is the contact ground's spring to the bit; a foot at rest
//! on it sits where the elastic-plastic law puts it, its set plus its load
//! over the unloading stiffness (closed form); and the energy books, with
//! the soil's share, close within 1% on every study scenario.

use touchdown::damper::DamperKind;
use touchdown::description::{EngineKind, GroundModel, Scenario, Vehicle};
use touchdown::model::three_d::{ThreeDModel, land};

fn engines_and_laws() -> impl Iterator<Item = (EngineKind, DamperKind)> {
    EngineKind::ALL
        .into_iter()
        .flat_map(|e| [DamperKind::Mr, DamperKind::Passive].map(|k| (e, k)))
}

fn booster(ratio: f64) -> Vehicle {
    let mut v = Vehicle::load("booster").unwrap();
    v.ground = v.ground.with_soil_unloading_ratio(ratio);
    v
}

/// Unloading as stiff as loading leaves no set: the soil is the spring,
/// to the bit, on both engines.
#[test]
fn soil_with_ratio_one_is_the_spring_ground() {
    let v = booster(1.0);
    for (engine, kind) in engines_and_laws() {
        let mut s = Scenario::nominal();
        s.sim.engine = engine;
        s.tilt_deg = 5.0;
        let spring = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.6).unwrap();
        let soil = ThreeDModel::new(&v, &s, GroundModel::Soil, 0.6).unwrap();
        let (a, fa) = land(&spring, &v.damper, kind);
        let (b, fb) = land(&soil, &v.damper, kind);
        assert_eq!(fa, fb, "{engine} {kind:?}");
        assert_eq!(b.vehicle.unwrap().energy.soil_j, 0.0);
        assert_eq!(a.legs, b.legs);
    }
}

/// The booster set down on soil (r = 4) and come to rest: each foot sits
/// at its permanent set, d_max (1 - 1/r), plus its load over the unloading
/// stiffness r kg, to 0.1 mm; on the spring ground the same landing sits at
/// load / kg, less deep. What the soil kept is each foot's
/// kg d_max^2 (1 - 1/r) / 2, and the books close within 1%. On both
/// engines.
#[test]
fn a_foot_at_rest_on_soil_sits_at_its_set_plus_load_over_unloading_stiffness() {
    let ratio = 4.0;
    let v = booster(ratio);
    for engine in EngineKind::ALL {
        let mut s = Scenario::nominal();
        s.sim.engine = engine;
        s.sim.duration_s = Some(4.0);
        let model = ThreeDModel::new(&v, &s, GroundModel::Soil, 0.6).unwrap();
        let spring = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.6).unwrap();
        let kg = model.ground.describe().stiffness_n_per_m;
        let r = model.foot_radius_m;
        for kind in [DamperKind::Mr, DamperKind::Passive] {
            let (run, frames) = land(&model, &v.damper, kind);
            let (_, on_spring) = land(&spring, &v.damper, kind);
            let last = frames.last().unwrap();
            let mut kept = 0.0;
            for (i, leg) in last.legs.iter().enumerate() {
                let deepest = frames
                    .iter()
                    .map(|f| r - f.legs[i].foot.z)
                    .fold(f64::NEG_INFINITY, f64::max);
                let set = deepest * (1.0 - 1.0 / ratio);
                let want = set + leg.ground_normal_n / (ratio * kg);
                let depth = r - leg.foot.z;
                assert!(
                    (depth - want).abs() < 1e-4,
                    "{kind:?} leg {i}: {depth} m deep, want {want} (set {set})"
                );
                let spring_leg = on_spring.last().unwrap().legs[i];
                let on_spring = r - spring_leg.foot.z;
                assert!(
                    (on_spring - spring_leg.ground_normal_n / kg).abs() < 1e-4,
                    "{kind:?} leg {i}: {on_spring} m deep on the spring ground"
                );
                assert!(
                    depth > on_spring + 0.5 * set,
                    "{kind:?} leg {i}: {depth} vs {on_spring}"
                );
                kept += 0.5 * kg * deepest * deepest * (1.0 - 1.0 / ratio);
            }
            let energy = run.vehicle.unwrap().energy;
            assert!(
                (energy.soil_j - kept).abs() < 1e-3 * kept,
                "{kind:?}: soil kept {} J, closed form {kept} J",
                energy.soil_j
            );
            assert!(
                energy.relative_residual().abs() < 0.01,
                "{engine} {energy:?}"
            );
        }
    }
}

/// Every study scenario and both laws land on soil with books closed within
/// 1%, the soil keeping a tenth or more of the touchdown kinetic energy, on
/// both engines.
#[test]
fn soil_books_close_on_every_study_scenario() {
    let v = booster(4.0);
    for mut s in Scenario::study_scenarios() {
        for (engine, kind) in engines_and_laws() {
            s.sim.engine = engine;
            let model = ThreeDModel::new(&v, &s, GroundModel::Soil, 0.6).unwrap();
            let (run, _) = land(&model, &v.damper, kind);
            assert!(
                run.problems().is_empty(),
                "{} {kind:?}: {:?}",
                s.id,
                run.problems()
            );
            let e = run.vehicle.unwrap().energy;
            assert!(
                e.relative_residual().abs() < 0.01,
                "{} {kind:?}: {e:?}",
                s.id
            );
            let mass = model.body_mass_kg + 4.0 * model.foot_mass_kg;
            let touchdown = 0.5 * mass * s.velocity_mps.powi(2);
            assert!(e.soil_j > 0.1 * touchdown, "{} {kind:?}: {e:?}", s.id);
        }
    }
}
