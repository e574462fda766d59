//! Uneven ground against independent truth: a flat heightfield and a ramp
//! against the flat and the sloped plane (closed forms the slope tests
//! hold), a rock under one leg against the same landing on flat ground,
//! and a foot that leaves the grid.

mod common;

use common::{heightfield, touchdown};
use touchdown::damper::DamperKind;
use touchdown::description::terrain::Rock;
use touchdown::description::{EngineKind, GroundModel, Scenario, Vehicle};
use touchdown::model::three_d::{Frame, ThreeDModel, land};

fn booster_landing(s: &Scenario, kind: DamperKind) -> (touchdown::model::LandingRun, Vec<Frame>) {
    let v = Vehicle::load("booster").unwrap();
    let model = ThreeDModel::resolved(&v, s).unwrap();
    land(&model, &v.damper, kind)
}

/// The largest differences between two landings' frames: of the state
/// (the body's position and velocity, every leg's stroke and foot; m, m/s)
/// and of the forces (every leg's strut, ground normal and friction; kN).
fn largest_differences(a: &[Frame], b: &[Frame]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let (mut state, mut force): (f64, f64) = (0.0, 0.0);
    for (fa, fb) in a.iter().zip(b) {
        state = state
            .max((fa.com - fb.com).length())
            .max((fa.com_velocity - fb.com_velocity).length())
            .max((fa.angvel - fb.angvel).length());
        for (la, lb) in fa.legs.iter().zip(&fb.legs) {
            state = state
                .max((la.state.stroke - lb.state.stroke).abs())
                .max((la.foot - lb.foot).length());
            force = force
                .max((la.force.total_n() - lb.force.total_n()).abs() / 1e3)
                .max((la.ground_normal_n - lb.ground_normal_n).abs() / 1e3)
                .max((la.friction_n - lb.friction_n).length() / 1e3);
        }
    }
    (state, force)
}

/// A flat heightfield is the flat ground: the booster lands on one, tilted
/// so that one leg touches first and drifting so that the feet slide, the
/// same to 1e-9 (m, m/s, kN) at every sample, with both laws; and on the
/// soft ground of S5 at 6 m/s and 10 deg, where the first foot down sinks
/// 1.08 m, more than three times its radius.
#[test]
fn a_flat_heightfield_lands_as_flat_ground() {
    let dir = tempfile::tempdir().unwrap();
    let mut tilted = Scenario::nominal();
    tilted.tilt_deg = 6.0;
    tilted.tilt_azimuth_deg = 30.0;
    tilted.drift_mps = 1.0;
    let mut soft = Scenario::load("S5").unwrap();
    soft.velocity_mps = 6.0;
    soft.tilt_deg = 10.0;
    // The study's 3 s, the impact and the rebound: run on until decided
    // (some 5 s), a foot's switch between sliding and sticking falls a
    // step apart on the soft ground, the two then 3e-8 m and 25 N apart.
    for s in [&mut tilted, &mut soft] {
        s.sim.duration_s = Some(3.0);
    }
    let grid = heightfield(dir.path(), "flat.toml", 8.0, 0.5, |_, _| 0.0);
    // Forces in kN to 1e-9, or on the soft ground to 1e-6 (a milli-newton:
    // a foot going from slip to stick settles within the friction solve's
    // tolerance, from another rounding).
    //
    // On Rapier the feet meet the plane through its half-space collider
    // and the grid through the terrain's own query (the engine does not
    // pair them with the grid's triangles): measured 3e-10 m and 1e-6 kN
    // on the soft ground, 4e-14 m and 2e-10 kN on the tilted landing, the
    // peaks to 1e-9 N. (Through parry's triangles they were 2e-4 m and 1
    // kN apart once a foot's switch between sticking and slipping fell a
    // step apart.)
    for (engine, flat, kind, states, forces) in [
        (EngineKind::Reduced, &tilted, DamperKind::Mr, 1e-9, 1e-9),
        (
            EngineKind::Reduced,
            &tilted,
            DamperKind::Passive,
            1e-9,
            1e-9,
        ),
        (EngineKind::Reduced, &soft, DamperKind::Passive, 1e-9, 1e-6),
        (EngineKind::Rapier, &tilted, DamperKind::Mr, 1e-9, 1e-8),
        (EngineKind::Rapier, &tilted, DamperKind::Passive, 1e-9, 1e-8),
        (EngineKind::Rapier, &soft, DamperKind::Passive, 1e-8, 1e-5),
    ] {
        let mut flat = flat.clone();
        flat.sim.engine = engine;
        let mut field = flat.clone();
        field.terrain.heightfield = Some(grid.clone());
        let (ra, a) = booster_landing(&flat, kind);
        let (rb, b) = booster_landing(&field, kind);
        let (state, force) = largest_differences(&a, &b);
        assert!(
            state < states && force < forces,
            "{engine} {kind:?}: {state:e} m, {force:e} kN"
        );
        assert!(rb.problems().is_empty(), "{:?}", rb.problems());
        let peaks = 1e-6;
        assert!(
            (ra.peak_total_n() - rb.peak_total_n()).abs() < peaks,
            "{engine} {kind:?}"
        );
    }
}

/// A ramp on a heightfield is the sloped plane: 8 degrees falling toward +x
/// is a slope down toward azimuth 0; the booster set down on each lands
/// the same to 1e-9 m over its first second (the heights are the plane's to
/// rounding, and the touchdown height is found by Newton's method on one
/// and in closed form on the other).
#[test]
fn a_ramp_lands_as_the_sloped_plane() {
    // Forces to a newton's thousandth: at the sample a foot goes from
    // slipping to sticking, the friction solve settles within its
    // tolerance, in another order of rounding. On Rapier (parry's
    // half-space manifold against the terrain's query on the grid: the
    // same geometry, rounded in other frames) the same until a foot's
    // switch between sticking and slipping falls a step apart; held to
    // 1e-3 m and 2 kN: measured 7e-5 m and 0.9 kN.
    ramp_against_plane(None, (8.0, 0.5), 1e-6);
}

/// The series ground's rigid support on a ramp is its sloped plane too, on
/// both engines: Rapier solves each foot against its pad (the plane tangent
/// to the grid where the terrain's query finds the foot), the reduced step
/// against the same query. On a 50 cm grid and a 5 cm one, where pairing
/// the foot with the grid itself visited (2 r / spacing)^2 = 144 triangles
/// a step. Held as the contact ground's ramp is (measured: reduced 3e-10 m
/// and 3e-6 kN; Rapier 6e-5 m and 0.5 kN, a foot's switch between sticking
/// and slipping a step apart).
#[test]
fn the_series_ground_on_a_ramp_is_its_sloped_plane() {
    for spacing in [0.5, 0.05] {
        ramp_against_plane(Some(GroundModel::Series), (6.0, spacing), 1e-5);
    }
}

/// The booster at 1 m/s on an 8 degree ramp of `half` metres either way at
/// `spacing`, against the sloped plane, on `ground` (the vehicle's if
/// none), over 1 s on both engines: every state to 1e-9 m and force to
/// `reduced_kn` on the reduced step, to 1e-3 m and 2 kN on Rapier.
fn ramp_against_plane(ground: Option<GroundModel>, (half, spacing): (f64, f64), reduced_kn: f64) {
    let dir = tempfile::tempdir().unwrap();
    let v = Vehicle::load("booster").unwrap();
    let rise = 8f64.to_radians().tan();
    let mut plane = Scenario::nominal();
    plane.slope_deg = 8.0;
    plane.slope_azimuth_deg = 0.0;
    plane.velocity_mps = 1.0;
    plane.sim.duration_s = Some(1.0);
    let mut ramp = plane.clone();
    ramp.slope_deg = 0.0;
    ramp.terrain.heightfield = Some(heightfield(
        dir.path(),
        "ramp.toml",
        half,
        spacing,
        |x, _| -rise * x,
    ));
    let landing = |s: &Scenario| {
        let model = match ground {
            Some(g) => ThreeDModel::new(&v, s, g, v.ground.mu()).unwrap(),
            None => ThreeDModel::resolved(&v, s).unwrap(),
        };
        land(&model, &v.damper, DamperKind::Passive).1
    };
    for (engine, states, forces) in [
        (EngineKind::Reduced, 1e-9, reduced_kn),
        (EngineKind::Rapier, 1e-3, 2.0),
    ] {
        let (mut plane, mut ramp) = (plane.clone(), ramp.clone());
        plane.sim.engine = engine;
        ramp.sim.engine = engine;
        let (a, b) = (landing(&plane), landing(&ramp));
        // The uphill leg touches first on both, and the landing goes somewhere.
        assert!(a[0].legs[2].in_contact && !a[0].legs[0].in_contact);
        assert!(a.last().unwrap().tilt_deg() > 1.0);
        let (state, force) = largest_differences(&a, &b);
        assert!(
            state < states && force < forces,
            "{engine} at {spacing} m: {state:e} m, {force:e} kN"
        );
    }
}

/// A rock under leg 2: leg 2 touches first, alone, and carries more than
/// it does on flat ground (its peak ground force and strut force); the
/// other legs touch later. Also a rock taller than its base is wide (its
/// sphere's centre above the foot's: the booster was set down with every
/// foot on the ground and leg 2's 1.1 m into the rock, 3.5x its load).
#[test]
fn a_rock_under_leg_2_loads_leg_2_first_and_most() {
    let flat = Scenario::nominal();
    let foot_circle = Vehicle::load("booster")
        .unwrap()
        .gear
        .unwrap()
        .as_strut()
        .unwrap()
        .foot_circle_radius_m();
    for (kind, (radius_m, height_m)) in [DamperKind::Mr, DamperKind::Passive]
        .into_iter()
        .flat_map(|k| [(k, (0.6, 0.3)), (k, (1.0, 1.4))])
    {
        let mut rocky = flat.clone();
        rocky.terrain.rocks.push(Rock {
            x_m: -foot_circle,
            y_m: 0.0,
            radius_m,
            height_m,
        });
        let (on_flat, _) = booster_landing(&flat, kind);
        let (on_rock, frames) = booster_landing(&rocky, kind);
        assert!(on_rock.problems().is_empty(), "{:?}", on_rock.problems());
        let touchdown: Vec<f64> = on_rock
            .legs
            .iter()
            .map(|l| l.touchdown_s.unwrap())
            .collect();
        assert_eq!(touchdown[2], 0.0, "{kind:?}: {touchdown:?}");
        assert!(
            touchdown
                .iter()
                .enumerate()
                .all(|(i, &t)| i == 2 || t > 0.05),
            "{kind:?}: {touchdown:?}"
        );
        assert!(frames[0].legs[2].in_contact && !frames[0].legs[0].in_contact);
        let (rock, level) = (&on_rock.legs[2], &on_flat.legs[2]);
        assert!(
            rock.peak_ground_normal_n.unwrap() > 1.1 * level.peak_ground_normal_n.unwrap(),
            "{kind:?}: {:?} vs {:?} N",
            rock.peak_ground_normal_n,
            level.peak_ground_normal_n
        );
        assert!(rock.peak_total_n > level.peak_total_n, "{kind:?}");
    }
}

/// A foot that leaves the grid stops the landing there, named, with no
/// figure that is not a number; a foot that starts off it is refused.
#[test]
fn a_foot_off_the_grid_is_named_never_nan() {
    let dir = tempfile::tempdir().unwrap();
    // A 9 m square: the feet stand 3.83 m out, so a drift of 2 m/s on
    // ice takes one off in well under a second (4.4 m: the grid's cells split
    // x = 0 unevenly, as a user's grid would).
    let small = heightfield(dir.path(), "small.toml", 4.4, 0.4, |_, _| 0.0);
    let mut s = Scenario::nominal();
    s.drift_mps = 2.0;
    s.mu = Some(0.0);
    s.terrain.heightfield = Some(small.clone());
    let (run, frames) = booster_landing(&s, DamperKind::Passive);
    let v = run.vehicle.as_ref().unwrap();
    assert_eq!(v.left_terrain_leg, Some(0));
    // The JSON says so, as the guide has it.
    let json = serde_json::to_value(touchdown::report::RunReport::from(&run)).unwrap();
    assert_eq!(
        json["vehicle"]["left_terrain_leg"], 0,
        "{}",
        json["vehicle"]
    );
    assert!(v.end_s < 1.0 && frames.last().unwrap().legs[0].foot.x > 4.4);
    assert!(frames.iter().all(|f| f.com.is_finite()));
    let p = run.problems();
    assert!(
        p.len() == 1 && p[0].contains("leg 0") && p[0].contains("heightfield"),
        "{p:?}"
    );
    // Through the CLI: exit 1, the problem in the report.
    let out = touchdown(&[
        "land",
        "--model",
        "3d",
        "--no-rrd",
        "--drift",
        "2",
        "--mu",
        "0",
        "--heightfield",
        &small,
    ]);
    let report = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{report}");
    assert!(
        report.contains("NOT A LANDING: mr: leg 0's foot left the terrain"),
        "{report}"
    );

    let tiny = heightfield(dir.path(), "tiny.toml", 2.0, 0.5, |_, _| 0.0);
    let out = touchdown(&["land", "--model", "3d", "--no-rrd", "--heightfield", &tiny]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("leg 0's foot at touchdown") && err.contains("x from -2 to 2 m"),
        "{err}"
    );
}

/// The shipped terrain scenarios load from any folder and land in 3D;
/// the 1-DOF model refuses them.
#[test]
fn shipped_terrain_scenarios_land() {
    let root = env!("CARGO_MANIFEST_DIR");
    for name in ["ramp-12deg", "crater-rim", "rock-field", "rock-under-leg-2"] {
        let path = format!("{root}/scenarios/terrain/{name}.toml");
        let s = Scenario::load(&path).unwrap();
        assert!(!s.terrain.is_empty(), "{name}");
        let v = Vehicle::load("booster").unwrap();
        let model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.6).unwrap();
        assert_eq!(model.legs(), 4);
        let out = touchdown(&["land", "--model", "1dof", "--scenario", &path, "--no-rrd"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains("1-DOF leg stands on flat ground"), "{err}");
    }
}

/// Raising or lowering the ground changes no figure (issue 25, item 1): a
/// flat heightfield at z = -10.129 m and at +1e4 m lands the tilted,
/// drifting booster as the same grid at z = 0 does, and the energy books'
/// residual (a share of the energy that moved, which no datum moves)
/// stays. Against the initial energy, potential energy from z = 0
/// included, the first read -1325% and the second diluted the guard 1000x.
/// The reduced step is the same to rounding (measured 4e-11 on the peaks,
/// 1e-9 of a percent on the books); on Rapier a foot's switch between
/// sticking and sliding can fall a step apart at another height, as on the
/// flat heightfield against the plane (measured 1.5e-4 on the far leg's
/// peaks, 2e-6 of a percent on the books).
#[test]
fn raising_or_lowering_the_ground_changes_no_figure() {
    let dir = tempfile::tempdir().unwrap();
    for (engine, peaks, books_pct) in [
        (EngineKind::Reduced, 1e-9, 1e-8),
        (EngineKind::Rapier, 1e-3, 1e-4),
    ] {
        let mut s = Scenario::nominal();
        s.sim.engine = engine;
        s.sim.duration_s = Some(1.5);
        s.tilt_deg = 6.0;
        s.drift_mps = 1.0;
        let landing = |z: f64| {
            let name = format!("flat-{z}.toml");
            let mut at = s.clone();
            at.terrain.heightfield = Some(heightfield(dir.path(), &name, 8.0, 0.5, |_, _| z));
            booster_landing(&at, DamperKind::Mr).0
        };
        let datum = landing(0.0);
        let pct = |r: &touchdown::model::LandingRun| {
            r.vehicle.as_ref().unwrap().energy.relative_residual() * 100.0
        };
        for z in [-10.129, 1e4] {
            let moved = landing(z);
            assert!(
                moved.problems().is_empty(),
                "{engine} at {z} m: {:?}",
                moved.problems()
            );
            for (i, (a, b)) in moved.legs.iter().zip(&datum.legs).enumerate() {
                let context = format!("{engine}, ground at {z} m, leg {i}");
                common::assert_peaks_close(a, b, peaks, |_| false, context);
            }
            let (a, b) = (pct(&moved), pct(&datum));
            assert!(
                (a - b).abs() < books_pct && a.abs() < 1.0,
                "{engine} at {z} m: books {a}% against {b}%"
            );
        }
    }
}

/// The vehicle's figures of an MR landing of `s` on `engine`.
fn vehicle_figures(
    vehicle: &Vehicle,
    s: &Scenario,
    engine: EngineKind,
) -> touchdown::metrics::VehicleMetrics {
    let mut s = s.clone();
    s.sim.engine = engine;
    let model = ThreeDModel::resolved(vehicle, &s).unwrap();
    land(&model, &vehicle.damper, DamperKind::Mr)
        .0
        .vehicle
        .unwrap()
}

/// A boulder in a heightfield under the base's centre, narrower than the
/// base (a 1 m square block 3.6 m tall; the base comes down from 3.76 m to
/// 3.40 m on flat ground): the base's clearance looked only at its rim's
/// lowest point, off the block, and said 0.16 m (the level base's first
/// sample, rim and centre alike) while the base went 0.2 m into it. Now it
/// counts the grid's vertices under the face on both engines: the reduced
/// step, with no hull, lets the base into the block (the flat grid's
/// 3.40 m less 3.6); Rapier's hull meets it on its face, from the sample
/// the base reaches the block's top, and the block holds it higher.
#[test]
fn a_boulder_under_the_base_shows_in_its_clearance_and_meets_the_hull() {
    let dir = tempfile::tempdir().unwrap();
    let booster = Vehicle::load("booster").unwrap();
    let grid = |name: &str, top: f64| {
        let block = move |x: f64, y: f64| {
            if x.abs() <= 0.5 && y.abs() <= 0.5 {
                top
            } else {
                0.0
            }
        };
        let mut s = Scenario::nominal();
        s.sim.duration_s = Some(3.0);
        s.terrain.heightfield = Some(heightfield(dir.path(), name, 10.0, 0.25, block));
        s
    };
    let (flat, boulder) = (grid("flat.toml", 0.0), grid("boulder.toml", 3.6));
    for engine in [EngineKind::Reduced, EngineKind::Rapier] {
        let figures = |s: &Scenario| vehicle_figures(&booster, s, engine);
        let (on_flat, on_boulder) = (figures(&flat), figures(&boulder));
        let lowest = on_flat.min_base_clearance_m;
        assert!((3.3..3.5).contains(&lowest), "{engine}: {on_flat:?}");
        assert!(on_flat.hull_contact_s.is_none(), "{engine}: {on_flat:?}");
        let into = on_boulder.min_base_clearance_m;
        println!("{engine}: base {lowest:.3} m over the flat grid, {into:.3} m over the boulder");
        match engine {
            EngineKind::Reduced => {
                assert!((into - (lowest - 3.6)).abs() < 1e-6, "{on_boulder:?}");
                assert!(on_boulder.hull_contact_s.is_none() && !on_boulder.hull_modelled);
            }
            EngineKind::Rapier => {
                // The base reaches the block's top 3.76 - 3.6 = 0.16 m down.
                let touched = on_boulder.hull_contact_s.unwrap();
                assert!((0.02..0.2).contains(&touched), "{on_boulder:?}");
                assert!(
                    on_boulder.hull_peak_force_n.unwrap() > 50e3,
                    "{on_boulder:?}"
                );
                assert!(
                    into > lowest - 3.6 + 0.02,
                    "held: {into} against {}",
                    lowest - 3.6
                );
                let books = on_boulder.energy.relative_residual();
                assert!(books.abs() < 0.01, "books {books}");
            }
        }
    }
}

/// A rock under the body's centre (issue 25, item 6: the landing was
/// bit-identical to flat ground, the rock 1.2 m into the body, said
/// nowhere). One taller than the legs hold the base (5 m against 3.76 m)
/// would start the body inside it: refused, the depth named. One the
/// struts' stroke brings the base onto (3.7 m): the base's clearance
/// counts it on both engines; the reduced step, which has no hull, lets
/// the base into the rock and says so, and Rapier's hull meets it.
#[test]
fn a_rock_under_the_body_shows_in_its_clearance() {
    let booster = Vehicle::load("booster").unwrap();
    let mut s = Scenario::nominal();
    s.sim.duration_s = Some(3.0);
    let flat = s.clone();
    let rock = |height_m: f64| {
        let mut s = flat.clone();
        s.terrain.rocks.push(Rock {
            x_m: 0.0,
            y_m: 0.0,
            radius_m: 2.0,
            height_m,
        });
        s
    };
    for engine in [EngineKind::Reduced, EngineKind::Rapier] {
        let mut inside = rock(5.0);
        inside.sim.engine = engine;
        let err = ThreeDModel::resolved(&booster, &inside)
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains("base would be 1.236 m inside the terrain") && err.contains("3.764 m"),
            "{engine}: {err}"
        );
        let figures = |s: &Scenario| vehicle_figures(&booster, s, engine);
        let (on_flat, on_rock) = (figures(&flat), figures(&rock(3.7)));
        assert!(on_flat.min_base_clearance_m > 2.0, "{engine}: {on_flat:?}");
        match engine {
            EngineKind::Reduced => {
                assert!(on_rock.min_base_clearance_m < -0.2, "{on_rock:?}");
                assert!(on_rock.hull_contact_s.is_none() && !on_rock.hull_modelled);
            }
            EngineKind::Rapier => {
                // Once the struts have given the 6 cm.
                assert!(on_rock.hull_contact_s.unwrap() < 0.1, "{on_rock:?}");
                assert!(on_rock.hull_peak_force_n.unwrap() > 0.0);
            }
        }
    }
}
