//! The Rapier engine on its own: its friction against Coulomb's law, its
//! compliant ground against the closed form of a foot at rest, what its
//! collision pipeline adds (the hull on the ground, a foot on a rock and
//! the ground at once), and the two engines held against each other.
//! (Every 3D test of tests/three_d.rs runs on both engines too.)

mod common;

use common::rel;
use touchdown::damper::DamperKind;
use touchdown::description::{EngineKind, GroundModel, Scenario, Vehicle};
use touchdown::model::LandingRun;
use touchdown::model::three_d::engine::run_observed;
use touchdown::model::three_d::{Frame, PadJoints, Push, RapierLanding, ThreeDModel, Vector, land};
use touchdown::units::GRAVITY;

fn rapier(mut s: Scenario) -> Scenario {
    s.sim.engine = EngineKind::Rapier;
    s
}

fn booster(legs: usize) -> Vehicle {
    let mut v = Vehicle::load("booster").unwrap();
    v.gear.as_mut().unwrap().as_strut_mut().unwrap().legs = legs;
    v
}

/// The stiff, short vehicle of the closed-form friction tests: vertical
/// struts 100 times the shipped ones on ground 100 times stiffer, a 2 m
/// body, so the stance does not deform or tip under a push.
fn stiff_short() -> Vehicle {
    let mut v = Vehicle::load("paper-leg").unwrap();
    v.leg.stiffness_n_per_m *= 100.0;
    v.damper.passive.c_ns_per_m *= 10.0;
    let body = v.body.as_mut().unwrap();
    body.height_m = 2.0;
    body.com_height_m = 1.0;
    v
}

/// Friction is a circle at every contact, in Rapier: at every physics step
/// of `land --legs 4 --tilt 10` (and tilt 20), and of a landing on a 5
/// degree slope, |friction| <= mu N (1 + 1e-6) at every contact point; and
/// the feet that slide are on the circle, not inside a square.
#[test]
fn friction_stays_in_its_cone() {
    for (tilt, slope) in [(10.0, 0.0), (20.0, 0.0), (0.0, 5.0)] {
        let v = booster(4);
        let mut s = rapier(Scenario::nominal());
        s.tilt_deg = tilt;
        s.slope_deg = slope;
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let mut laws = common::laws(&v, &model, DamperKind::Mr);
        let (mut pushed, mut on_circle) = (0, 0);
        run_observed(RapierLanding::new(&model), &mut laws, |l| {
            for &(leg, normal, friction) in l.contact_forces() {
                let (f, limit) = (friction.length(), model.ground.mu() * normal);
                assert!(
                    f <= limit * (1.0 + 1e-6),
                    "tilt {tilt} slope {slope} {leg:?}: friction {f} N over mu N = {limit} N"
                );
                if normal > 0.0 {
                    pushed += 1;
                    on_circle += usize::from(f > limit * (1.0 - 1e-9));
                }
            }
        });
        assert!(
            on_circle > 0 && on_circle < pushed,
            "tilt {tilt} slope {slope}: {on_circle} of {pushed} on the circle"
        );
    }
}

/// A vehicle sliding on flat ground decelerates at mu g until it stops: the
/// stiff short vehicle set down drifting at 3 m/s with mu = 0.1; while every
/// foot slides, the horizontal momentum follows the closed form
/// P_x(t) = P_x(0) - mu (M g t + P_z(t) - P_z(0)) (the bounce is in P_z) to
/// 1e-3 of the initial momentum, and it stops when mu g says (within 5%).
#[test]
fn a_sliding_vehicle_decelerates_at_mu_g() {
    let v = stiff_short();
    let mut s = rapier(Scenario::nominal());
    s.surface = None;
    s.ground_stiffness_n_per_m = Some(8e7);
    s.velocity_mps = 0.5;
    s.drift_mps = 3.0;
    s.sim.duration_s = Some(3.5);
    let mu = 0.1;
    let model = ThreeDModel::new(&v, &s, GroundModel::Contact, mu).unwrap();
    let total = model.body_mass_kg + 4.0 * model.foot_mass_kg;
    let mut laws = common::laws(&v, &model, DamperKind::Passive);
    let h = model.dt_s / model.substeps as f64;
    let (mut t, mut start, mut worst, mut stopped) = (0.0, None, 0.0f64, None);
    run_observed(RapierLanding::new(&model), &mut laws, |l| {
        t += h;
        let p = l.momentum();
        let forces = l.contact_forces();
        let sliding = !forces.is_empty()
            && forces
                .iter()
                .all(|&(_, n, f)| (f + Vector::X * mu * n).length() <= 1e-3 * mu * n.max(1.0));
        let &mut (px0, pz0, t0) = start.get_or_insert((p.x, p.z, t - h));
        if stopped.is_none() {
            if sliding || t < 0.05 {
                let want = px0 - mu * (total * GRAVITY * (t - t0) + p.z - pz0);
                if sliding {
                    worst = worst.max((p.x - want).abs() / px0);
                }
            } else {
                stopped = Some((t, p.x / total));
            }
        }
    });
    assert!(worst < 1e-3, "momentum off the closed form by {worst:e}");
    let (stop, speed) = stopped.expect("the vehicle stops");
    let want = 3.0 / (mu * GRAVITY);
    assert!(
        speed.abs() < 0.1,
        "still at {speed} m/s when it stuck at {stop} s"
    );
    assert!(
        rel(stop, want) < 0.05,
        "stopped at {stop} s, mu g says {want} s"
    );
}

/// A push on the settled stiff short vehicle, brought up over 1 s from
/// t = 3 s and held: below mu M g it holds (no foot moves a millimetre
/// along the ground: the friction element's give); above it, the vehicle
/// accelerates at (F - mu M g) / M once it is full.
#[test]
fn a_push_below_mu_n_holds_above_it_slides() {
    let v = stiff_short();
    let mut s = rapier(Scenario::nominal());
    s.surface = None;
    s.ground_stiffness_n_per_m = Some(8e7);
    s.velocity_mps = 0.5;
    s.sim.duration_s = Some(5.0);
    let mut model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.3).unwrap();
    let total = model.body_mass_kg + 4.0 * model.foot_mass_kg;
    let limit = model.ground.mu() * total * GRAVITY;
    for (fraction, slides) in [(0.5, false), (0.9, false), (1.2, true)] {
        model.push = Some(Push {
            force_n: Vector::new(fraction * limit, 0.0, 0.0),
            from_s: 3.0,
            ramp_s: 1.0,
        });
        let (_, frames) = land(&model, &v.damper, DamperKind::Passive);
        let (start, end) = (&frames[4500], frames.last().unwrap());
        if slides {
            let want = (fraction - 1.0) * limit / total;
            let accel = (end.com_velocity.x - start.com_velocity.x) / (end.t_s - start.t_s);
            assert!(
                rel(accel, want) < 0.01,
                "{fraction}: {accel} vs {want} m/s^2"
            );
        } else {
            let moved = frames[3000..]
                .iter()
                .flat_map(|f| f.legs.iter().zip(&frames[3000].legs))
                .map(|(l, at)| (l.foot.x - at.foot.x).hypot(l.foot.y - at.foot.y))
                .fold(0.0, f64::max);
            assert!(moved < 1e-3, "{fraction} of mu M g: a foot moved {moved} m");
        }
    }
}

/// The compliant ground is the file's spring and nothing else: at rest,
/// each foot of the vertical-strut vehicle on the `contact` ground carries
/// (M / N + m_foot) g and sinks that over k_ground, within 1% (Rapier's own
/// contact softness adds no spring in series: its solver does not push on
/// these contacts). For 3 and 4 legs, on 800 and 200 kN/m (settled at
/// 12 s), on both engines.
#[test]
fn a_foot_at_rest_sinks_its_load_over_the_ground_stiffness() {
    for (engine, legs, kg) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| [(e, 4, 8e5), (e, 3, 8e5), (e, 4, 2e5)])
    {
        let mut v = Vehicle::load("paper-leg").unwrap();
        v.gear.as_mut().unwrap().as_strut_mut().unwrap().legs = legs;
        let mut s = Scenario::nominal();
        s.sim.engine = engine;
        s.surface = None;
        s.ground_stiffness_n_per_m = Some(kg);
        s.sim.duration_s = Some(12.0);
        let model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.6).unwrap();
        let (_, frames) = land(&model, &v.damper, DamperKind::Passive);
        let want = (model.body_mass_kg / legs as f64 + model.foot_mass_kg) * GRAVITY / kg;
        for (i, l) in frames.last().unwrap().legs.iter().enumerate() {
            let sink = model.foot_radius_m - l.foot.z;
            assert!(
                rel(sink, want) < 0.01,
                "{engine} {legs} legs on {kg} N/m, leg {i}: sinks {sink} m, want {want} m"
            );
        }
    }
}

/// The booster tilted 40 deg on Rapier for 4 s, long enough to tip and
/// lie on its hull: on the plane, or with `grid` a flat heightfield of that
/// spacing 40 m across, written in `dir`.
fn tipped_over(dir: &std::path::Path, grid: Option<f64>) -> Scenario {
    let mut s = rapier(Scenario::nominal());
    s.tilt_deg = 40.0;
    s.sim.duration_s = Some(4.0);
    if let Some(spacing) = grid {
        let name = format!("flat-{spacing}.toml");
        s.terrain.heightfield = Some(common::heightfield(dir, &name, 20.0, spacing, |_, _| 0.0));
    }
    s
}

/// `v` landed passive on `s`, which tips it over (asserted).
fn tipped(v: &Vehicle, s: &Scenario) -> (LandingRun, Vec<Frame>) {
    let model = ThreeDModel::resolved(v, s).unwrap();
    let (run, frames) = land(&model, &v.damper, DamperKind::Passive);
    assert!(run.tipped_over().unwrap(), "{:?}", run.vehicle);
    (run, frames)
}

/// The hull meets a heightfield as one contact whatever the grid: the
/// booster tipped 40 deg onto flat grids of 50, 25 and 10 cm (the hull's
/// points found along its length, a point per disc of the body) meets
/// the ground at the same sample as on the plane, with the same peak push
/// on every grid to 1e-9, within 10% of the plane's (measured 8.7%: the
/// plane's half-space manifold has the two ends of the hull's line, where
/// the grid has its length, so the push is the same at the deepest point
/// but spread, and damped, otherwise). Summed over its points, as it was,
/// the peak grew with them: 7.7 MN on the 50 cm grid, 1.16 MN on the plane.
#[test]
fn the_hull_meets_every_grid_as_one_contact() {
    let dir = tempfile::tempdir().unwrap();
    let v = booster(4);
    let hull = |s: &Scenario| {
        let (run, frames) = tipped(&v, s);
        let veh = run.vehicle.unwrap();
        (
            veh.hull_contact_s.unwrap(),
            veh.hull_peak_force_n.unwrap(),
            frames.len(),
        )
    };
    let (touched, peak, samples) = hull(&tipped_over(dir.path(), None));
    let mut grids = Vec::new();
    for spacing in [0.5, 0.25, 0.1] {
        let (t, p, n) = hull(&tipped_over(dir.path(), Some(spacing)));
        assert_eq!((t, n), (touched, samples), "{spacing} m");
        assert!(
            rel(p, peak) < 0.10,
            "{spacing} m: {p} N against {peak} N on the plane"
        );
        grids.push(p);
    }
    assert!(grids.iter().all(|p| rel(*p, grids[0]) < 1e-9), "{grids:?}");
}

/// On the rigid series ground the tipped booster's hull is stopped by
/// Rapier's own contact, and its work is booked from the contacts'
/// impulses (normal and friction, at each point's mean velocity over the
/// step): the books close within 1% (measured 0.36% and 0.04% on the
/// plane, 0.22% and 0.24% on a flat 50 cm grid; unbooked, 58 to 69%). On
/// the grid the feet meet their pads and the hull the grid, at the same
/// sample as on the plane (a pad in the hull's group met it early).
#[test]
fn the_rigid_ground_books_its_work_on_the_hull() {
    let dir = tempfile::tempdir().unwrap();
    let v = booster(4);
    let mut touched = Vec::new();
    for grid in [None, Some(0.5)] {
        let s = tipped_over(dir.path(), grid);
        let model = ThreeDModel::new(&v, &s, GroundModel::Series, v.ground.mu()).unwrap();
        for kind in [DamperKind::Passive, DamperKind::Mr] {
            let (run, _) = land(&model, &v.damper, kind);
            assert!(run.problems().is_empty(), "{kind:?}: {:?}", run.problems());
            assert!(run.tipped_over().unwrap(), "{kind:?}: {:?}", run.vehicle);
            let veh = run.vehicle.unwrap();
            touched.push(veh.hull_contact_s.expect("the hull meets the ground"));
        }
    }
    assert_eq!(
        touched[..2],
        touched[2..],
        "the hull met the grid as it met the plane"
    );
    // Finer than the shipped grids' 25 cm, the hull meets a copy sampled at
    // 25 cm (a 6 s tip-over on 10 cm: 26 s, now 3.6 s): the same landing
    // as on a 25 cm grid of the same ground, to the bit.
    let hull = |spacing: f64| {
        let s = tipped_over(dir.path(), Some(spacing));
        let model = ThreeDModel::new(&v, &s, GroundModel::Series, v.ground.mu()).unwrap();
        let veh = land(&model, &v.damper, DamperKind::Passive)
            .0
            .vehicle
            .unwrap();
        (
            veh.hull_contact_s.unwrap(),
            veh.hull_peak_force_n.unwrap(),
            veh.final_tilt_deg,
        )
    };
    assert_eq!(hull(0.1), hull(0.25));
}

/// Tipped over, the booster lies on the ground in Rapier: tilted 40 deg it
/// falls past 60 deg, its hull meets the ground (a contact on the body's
/// collider), and its centre of mass stays above the ground by its radius
/// less what the ground gives under the whole body's weight (M g / k_g);
/// the report says when the hull met the ground, how hard, and the base's
/// least clearance. The reduced step, whose body does not meet the ground,
/// stops the run once the body lies on its side, reports the clearance and
/// says it does not model the hull's contact.
#[test]
fn a_tipped_booster_lies_on_its_hull() {
    let v = booster(4);
    let mut s = rapier(Scenario::nominal());
    s.tilt_deg = 40.0;
    s.sim.duration_s = Some(6.0);
    let model = ThreeDModel::resolved(&v, &s).unwrap();
    let (run, frames) = land(&model, &v.damper, DamperKind::Passive);
    assert!(run.tipped_over().unwrap(), "{:?}", run.vehicle);
    assert!(run.problems().is_empty(), "{:?}", run.problems());
    let touched = frames.iter().position(|f| f.hull_normal_n > 0.0);
    let touched = touched.expect("the hull meets the ground");
    let give = model.body_mass_kg * GRAVITY / model.ground.describe().stiffness_n_per_m;
    let lowest = frames.iter().map(|f| f.com.z).fold(f64::INFINITY, f64::min);
    assert!(
        lowest > model.body_radius_m - give,
        "the centre of mass went down to {lowest} m (radius {} m, give {give} m)",
        model.body_radius_m
    );
    let last = frames.last().unwrap();
    assert!(last.tilt_deg() > 80.0, "lies at {} deg", last.tilt_deg());
    assert_eq!(last.t_s, 6.0, "the landing ran on to its end");
    assert!(frames[touched].t_s > 0.5);
    // The report: when the hull met the ground and how hard, and how near
    // the base came (lying, the splayed legs hold the base off the ground).
    let veh = run.vehicle.as_ref().unwrap();
    assert_eq!(veh.hull_contact_s, Some(frames[touched].t_s));
    let peak = frames.iter().map(|f| f.hull_normal_n).fold(0.0, f64::max);
    assert_eq!(veh.hull_peak_force_n, Some(peak));
    assert!(peak > model.body_mass_kg * GRAVITY / 4.0, "{peak} N");
    assert!(
        veh.hull_modelled && veh.min_base_clearance_m < 2.0,
        "{veh:?}"
    );
    let mut reduced = s.clone();
    reduced.sim.engine = EngineKind::Reduced;
    let model = ThreeDModel::resolved(&v, &reduced).unwrap();
    let (run, frames) = land(&model, &v.damper, DamperKind::Passive);
    assert!(frames.last().unwrap().t_s < 6.0);
    assert!(frames.iter().all(|f| f.hull_normal_n == 0.0));
    let veh = run.vehicle.unwrap();
    assert!(!veh.hull_modelled && veh.hull_contact_s.is_none());
    assert!(veh.min_base_clearance_m.is_finite());
}

/// A foot on a rock's edge meets the rock and the ground together: with a
/// rock beside leg 0's foot, a little lower than the foot is wide, the foot
/// carries load on both at once in Rapier (two contacts in one step).
#[test]
fn a_foot_straddling_a_rock_carries_load_on_both() {
    use touchdown::description::terrain::Rock;
    let v = booster(4);
    let mut s = rapier(Scenario::nominal());
    let model = ThreeDModel::resolved(&v, &s).unwrap();
    let foot = model
        .initial_pose
        .transform_point(model.struts[0].extended_foot);
    // A cap 0.6 m wide and 0.15 m high, its centre 0.45 m out from the foot.
    s.terrain.rocks.push(Rock {
        x_m: foot.x + 0.45,
        y_m: foot.y,
        radius_m: 0.6,
        height_m: 0.15,
    });
    let model = ThreeDModel::resolved(&v, &s).unwrap();
    let mut laws = common::laws(&v, &model, DamperKind::Passive);
    let mut both = 0;
    run_observed(RapierLanding::new(&model), &mut laws, |l| {
        let on_leg_0 = l
            .contact_forces()
            .iter()
            .filter(|(leg, n, _)| *leg == Some(0) && *n > 0.0)
            .count();
        both += usize::from(on_leg_0 >= 2);
    });
    assert!(
        both > 100,
        "leg 0 stood on the rock and the ground in {both} steps"
    );
}

/// The two engines agree, leg by leg: peak spring force, peak total force
/// and stroke within 1% on every leg and 0.5% on the legs down first (those
/// touching at t = 0), at tilt 0, tilt 10 toward leg 0 and toward 45 deg, on
/// a 5 degree slope, on the series ground (the paper-leg), on soil, with 3
/// and 6 legs, both laws (measured: within 0.46%, first-down legs 0.24%;
/// the guide's agreement table).
#[test]
fn the_engines_agree_leg_by_leg() {
    use common::assert_peaks_close;
    let booster_at = |legs: usize, f: fn(&mut Scenario)| {
        let mut s = Scenario::nominal();
        f(&mut s);
        (booster(legs), s)
    };
    let mut cases = vec![
        ("tilt 0", booster_at(4, |_| {})),
        ("tilt 10", booster_at(4, |s| s.tilt_deg = 10.0)),
        (
            "tilt 10 toward 45",
            booster_at(4, |s| {
                s.tilt_deg = 10.0;
                s.tilt_azimuth_deg = 45.0
            }),
        ),
        ("5 deg slope", booster_at(4, |s| s.slope_deg = 5.0)),
        (
            "soil",
            booster_at(4, |s| s.ground_model = Some(GroundModel::Soil)),
        ),
        ("3 legs, tilt 10", booster_at(3, |s| s.tilt_deg = 10.0)),
        ("6 legs, tilt 10", booster_at(6, |s| s.tilt_deg = 10.0)),
    ];
    cases.push((
        "series, paper-leg",
        (Vehicle::load("paper-leg").unwrap(), Scenario::nominal()),
    ));
    for (name, (v, s)) in cases {
        let mut reduced = s.clone();
        reduced.sim.engine = EngineKind::Reduced;
        let (a, b) = (
            ThreeDModel::resolved(&v, &rapier(s)).unwrap(),
            ThreeDModel::resolved(&v, &reduced).unwrap(),
        );
        for kind in [DamperKind::Mr, DamperKind::Passive] {
            let (ra, _) = land(&a, &v.damper, kind);
            let (rb, _) = land(&b, &v.damper, kind);
            for (i, (la, lb)) in ra.legs.iter().zip(&rb.legs).enumerate() {
                let first = lb.touchdown_s == Some(0.0);
                let bound = if first { 5e-3 } else { 1e-2 };
                let context = format!("{name} {kind:?} leg {i}, rapier vs reduced");
                assert_peaks_close(la, lb, bound, |_| false, context);
            }
        }
    }
}

/// A booster tipping onto its downhill leg on the rigid 8 deg slope (the
/// series ground), on both engines: the strut stops at its limit, and the
/// uphill struts, rising with the body to full extension, lift their feet
/// with them. Two faults this holds: the reduced step let the stop go in
/// its frictionless pass and never took it back once friction held the
/// foot (the strut ran 8 cm through it at 0.47 m/s); Rapier's held the foot
/// on the ground as the top stop pulled it, so the stop took the body's
/// swing on a 50 kg foot (275 m/s up the strut, the MR damper booking 2.3
/// MJ against the stop's -2.2 MJ). The engines' damper work agrees within
/// 2%, and no stop gives back more than 0.2% of the landing's energy.
#[test]
fn a_strut_stops_at_its_limit_and_lifts_its_foot_at_full_extension() {
    let v = booster(4);
    let mut s = Scenario::nominal();
    s.slope_deg = 8.0;
    s.ground_model = Some(GroundModel::Series);
    let limit = ThreeDModel::resolved(&v, &s).unwrap().stroke_limit_m;
    for kind in [DamperKind::Passive, DamperKind::Mr] {
        let mut books = Vec::new();
        for engine in [EngineKind::Rapier, EngineKind::Reduced] {
            let mut on = s.clone();
            on.sim.engine = engine;
            let model = ThreeDModel::resolved(&v, &on).unwrap();
            let (run, frames) = land(&model, &v.damper, kind);
            let context = format!("{kind:?} on {engine:?}");
            assert!(run.tipped_over().unwrap(), "{context}: it tips");
            for (i, leg) in run.legs.iter().enumerate() {
                assert!(
                    leg.max_stroke_m <= limit + touchdown::metrics::END_STOP_REACH_M,
                    "{context} leg {i}: stroke {} m past the {limit} m stop",
                    leg.max_stroke_m
                );
            }
            if kind == DamperKind::Passive {
                // Passive, the downhill strut bottoms on both engines.
                assert_eq!(run.legs[0].bottomed_out, Some(true), "{context}");
            }
            let fastest = frames
                .iter()
                .flat_map(|f| f.legs.iter().map(|l| l.state.stroke_rate.abs()))
                .fold(0.0, f64::max);
            assert!(fastest < 5.0, "{context}: a strut ran at {fastest} m/s");
            let energy = run.vehicle.unwrap().energy;
            assert!(
                energy.end_stop_j > -2e-3 * energy.initial_j,
                "{context}: the stops gave {} J",
                -energy.end_stop_j
            );
            books.push((energy.damper_j, energy.end_stop_j));
        }
        assert!(
            rel(books[0].0, books[1].0) < 0.02,
            "{kind:?}: damper work {books:?} J, rapier vs reduced"
        );
        if kind == DamperKind::Passive {
            // The downhill strut's impact on its stop (2.1 and 2.2 kJ; on
            // Rapier it was -3.9 kJ while the foot took the stop's push).
            assert!(
                rel(books[0].1, books[1].1) < 0.1,
                "stop work {books:?} J, rapier vs reduced"
            );
        }
    }
}

/// A strut bottoming under a foot the rigid ground holds stops the body; it
/// does not throw it. The booster tilted 40 deg onto a 12 deg rigid slope
/// rising toward its first leg meets the stop at 4 m/s: the stop's push on
/// the 50 kg foot was tens of MN, which Rapier's contact and joint did not
/// cancel together in one solver pass, and the booster left the ground at
/// 53 m/s. Now its centre of mass never rises faster than it came down,
/// its hull comes to the ground, and on the level the booster tips over
/// when the reduced step's does, within 10% (1.87 and 1.96 s; it was 1.02 s).
#[test]
fn a_strut_bottoming_on_the_rigid_ground_stops_the_body() {
    let v = booster(4);
    let mut s = rapier(Scenario::nominal());
    s.tilt_deg = 40.0;
    s.ground_model = Some(GroundModel::Series);
    let mut slope = s.clone();
    slope.slope_deg = 12.0;
    slope.slope_azimuth_deg = 180.0;
    slope.sim.duration_s = Some(4.0);
    let model = ThreeDModel::resolved(&v, &slope).unwrap();
    for kind in [DamperKind::Passive, DamperKind::Mr] {
        let (run, frames) = land(&model, &v.damper, kind);
        let rising = frames
            .iter()
            .map(|f| f.com_velocity.z)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(rising < 3.0, "{kind:?}: the body rose at {rising} m/s");
        let veh = run.vehicle.unwrap();
        assert!(veh.hull_contact_s.is_some(), "{kind:?}: {veh:?}");
    }
    let tipped = |engine: EngineKind| {
        let mut on = s.clone();
        on.sim.engine = engine;
        let model = ThreeDModel::resolved(&v, &on).unwrap();
        let run = land(&model, &v.damper, DamperKind::Passive).0;
        run.vehicle.unwrap().tip_over_s.expect("it tips")
    };
    let (a, b) = (tipped(EngineKind::Rapier), tipped(EngineKind::Reduced));
    assert!(rel(a, b) < 0.1, "tipped at {a} s on rapier, {b} s reduced");
}

/// The rigid ground's books close while the booster turns over a foot. A
/// rigid foot turns with the body (its joint locks it), so the contact it
/// meets the ground at moves with the body's spin, and friction works
/// there, not at the foot's centre (booked there, a 40 deg tilt was 1.4%
/// off when it had tipped, a 5 deg slope 1.0%): on the level tilted 40
/// deg, on a 5 deg slope, and tilted 40 deg onto a 12 deg slope rising
/// toward its first leg, both laws, the books within 0.5% (measured 0.03
/// to 0.34%).
#[test]
fn the_rigid_ground_books_a_foot_the_body_turns_over() {
    let v = booster(4);
    let mut s = rapier(Scenario::nominal());
    s.ground_model = Some(GroundModel::Series);
    let mut tilted = s.clone();
    tilted.tilt_deg = 40.0;
    let mut slope = s.clone();
    slope.slope_deg = 5.0;
    let mut onto = tilted.clone();
    onto.slope_deg = 12.0;
    onto.slope_azimuth_deg = 180.0;
    for (name, s) in [
        ("tilt 40", tilted),
        ("5 deg slope", slope),
        ("tilt 40 onto 12 deg", onto),
    ] {
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        for kind in [DamperKind::Passive, DamperKind::Mr] {
            let run = land(&model, &v.damper, kind).0;
            let e = run.vehicle.unwrap().energy.relative_residual();
            assert!(
                e.abs() < 5e-3,
                "{name} {kind:?}: books {:.3}% off",
                100.0 * e
            );
        }
    }
}

/// A ball-jointed pad tilts to sit flat; it does not roll. In Rapier the
/// pad meets the ground as a ball, which, free to turn under the rigid
/// ground's friction at its contact, rolled: the booster on four such
/// pads ran 617 m down an 8 deg rigid slope in 30 s, its books 24% off.
/// Now it slides as on the reduced step (3.90 m both), within 5%, its
/// books within 1%.
#[test]
fn a_ball_jointed_pad_does_not_roll() {
    use touchdown::description::Footpad;
    let mut v = booster(4);
    v.gear.as_mut().unwrap().as_strut_mut().unwrap().footpad = Footpad::Ball;
    let mut s = Scenario::nominal();
    s.slope_deg = 8.0;
    s.ground_model = Some(GroundModel::Series);
    let slide = |engine: EngineKind| {
        let mut on = s.clone();
        on.sim.engine = engine;
        let model = ThreeDModel::resolved(&v, &on).unwrap();
        let veh = land(&model, &v.damper, DamperKind::Passive)
            .0
            .vehicle
            .unwrap();
        assert!(
            veh.energy.relative_residual().abs() < 0.01,
            "{engine:?}: {:?}",
            veh.energy
        );
        veh.slide_m
    };
    let (a, b) = (slide(EngineKind::Rapier), slide(EngineKind::Reduced));
    assert!(rel(a, b) < 0.05, "slid {a} m on rapier, {b} m reduced");
}

/// Rows of two engines do not merge: a campaign's shards landed one on
/// each engine are refused, the message naming both; the 3D rows carry
/// their engine in a column.
#[test]
fn merge_refuses_rows_of_two_engines() {
    let dir = tempfile::tempdir().unwrap();
    let shard = |i: usize, engine: &str| {
        let rows = dir.path().join(format!("{engine}.csv"));
        let text = common::batch_rows(
            &rows,
            4,
            &[
                "--model",
                "3d",
                "--engine",
                engine,
                "--shard",
                &format!("{i}/2"),
            ],
        );
        assert!(text.lines().next().unwrap().contains(",engine,"), "{text}");
        assert!(
            text.lines()
                .nth(1)
                .unwrap()
                .contains(&format!(",{engine},"))
        );
        rows
    };
    let (a, b) = (shard(0, "reduced"), shard(1, "rapier"));
    let out = common::touchdown(&["merge", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("on rapier") && err.contains("on reduced"),
        "{err}"
    );
}

/// The vendored Rapier (vendor/README.md) keeps the solver's joint assembly
/// over a step whose bodies were written only forces; stock Rapier 0.36
/// re-assembles it. Kept or re-built, the same joints must come out: a
/// body with four sprung feet on prismatic joints, each foot pushed by a
/// force that changes every step, lands to the bit the same whether the
/// assembly is kept or forced anew each step (a joint's mutable access
/// re-assembles it, in both Rapiers).
#[test]
fn a_kept_joint_assembly_steps_as_a_fresh_one() {
    use rapier3d_f64::prelude::*;
    let run = |fresh_each_step: bool| {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = 1e-3;
        world.integration_parameters.num_solver_iterations = 1;
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.0, 3.0))
                .rotation(Vector::new(0.1, 0.05, 0.0))
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    20_000.0,
                    Vector::new(9e4, 9e4, 2e4),
                ))
                .can_sleep(false),
        );
        let mut legs = vec![];
        for k in 0..4 {
            let angle = std::f64::consts::FRAC_PI_2 * k as f64;
            let anchor = Vector::new(2.0 * angle.cos(), 2.0 * angle.sin(), -1.5);
            let axis = Vector::new(0.3 * angle.cos(), 0.3 * angle.sin(), -1.0).normalize();
            let foot = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vector::new(0.0, 0.0, 3.0) + anchor)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        50.0,
                        Vector::splat(1.8),
                    ))
                    .can_sleep(false),
            );
            let joint = world.impulse_joints.insert(
                body,
                foot,
                PrismaticJointBuilder::new(axis)
                    .local_anchor1(anchor)
                    .local_anchor2(Vector::ZERO)
                    .limits([-0.8, 0.0]),
                true,
            );
            legs.push((foot, joint));
        }
        for step in 0..1500 {
            for (k, (foot, joint)) in legs.iter().enumerate() {
                let z = world.bodies[*foot].translation().z;
                let vz = world.bodies[*foot].linvel().z;
                // A ground spring under each foot, and a side push that
                // turns with time, so every step's forces differ.
                let ground = if z < 0.0 { -2e6 * z - 4e3 * vz } else { 0.0 };
                let side = 500.0 * (0.01 * step as f64 + k as f64).sin();
                let b = &mut world.bodies[*foot];
                b.reset_forces(false);
                b.add_force(Vector::new(side, -side, ground), false);
                if fresh_each_step {
                    world.impulse_joints.get_mut(*joint, false);
                }
            }
            world.step();
        }
        std::iter::once(body)
            .chain(legs.iter().map(|(f, _)| *f))
            .map(|h| {
                let b = &world.bodies[h];
                (b.translation(), *b.rotation(), b.linvel(), b.angvel())
            })
            .collect::<Vec<_>>()
    };
    let (kept, fresh) = (run(false), run(true));
    assert!(kept[0].0.z < 2.5, "the body came down: {:?}", kept[0].0);
    assert_eq!(
        format!("{kept:?}"),
        format!("{fresh:?}"),
        "a kept joint assembly steps as a fresh one, to the bit"
    );
}

/// A strut's joint limits (its backstops, past the strut's own end stops)
/// are in Rapier's solver only near them: landings that bottom hard enough
/// to arm them, on the compliant and the rigid ground, step to the same
/// bits as with every limit armed at every step, as stock Rapier has them.
#[test]
fn backstops_armed_near_their_limits_land_as_always_armed() {
    for (velocity, tilt, ground) in [
        (45.0, 5.0, GroundModel::Series),
        (40.0, 0.0, GroundModel::Series),
        (45.0, 0.0, GroundModel::Contact),
        (8.0, 10.0, GroundModel::Contact),
    ] {
        let v = booster(4);
        let mut s = rapier(Scenario::nominal());
        s.velocity_mps = velocity;
        s.sim.duration_s = Some(0.6);
        s.tilt_deg = tilt;
        s.ground_model = Some(ground);
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let mut armed = 0;
        let mut laws = common::laws(&v, &model, DamperKind::Passive);
        let (near, near_books) = run_observed(RapierLanding::new(&model), &mut laws, |l| {
            armed += l.armed_backstops()
        });
        let mut laws = common::laws(&v, &model, DamperKind::Passive);
        let (always, always_books) = run_observed(
            RapierLanding::new(&model).always_backstopped(),
            &mut laws,
            |_| {},
        );
        let what = format!("{velocity} m/s, tilt {tilt}, {ground:?}");
        assert_eq!(near.len(), always.len(), "{what}");
        for (a, b) in near.iter().zip(&always) {
            assert_eq!(a.pose, b.pose, "{what} at {} s", a.t_s);
            assert_eq!(a.com_velocity, b.com_velocity, "{what} at {} s", a.t_s);
            for (x, y) in a.legs.iter().zip(&b.legs) {
                assert_eq!(x.state.stroke, y.state.stroke, "{what} at {} s", a.t_s);
            }
        }
        assert_eq!(near_books.end_stop_j, always_books.end_stop_j, "{what}");
        // On the rigid ground the fast landings bottom at over 30 m/s and
        // arm them; on the compliant ground the feet sink, and the struts
        // meet their stops slower.
        let bottoms_fast = velocity > 30.0 && ground == GroundModel::Series;
        assert_eq!(armed > 0, bottoms_fast, "{what}: {armed} leg-steps armed");
    }
}

/// On the compliant grounds a rigid pad does not turn in Rapier: its joint
/// holds it on the strut's axis with two rows, its spin inertia is the
/// body's and the moment of the ground's push about its centre goes to the
/// body. That is the same mechanics as the pad turning with the body
/// through all five of its joint's rows: the body's path, every stroke and
/// the books within 1e-5 of it (1e-5 m), landing tilted, on a slope, on soil
/// with six legs, and tipping over onto the hull (1e-4 m).
#[test]
fn a_rigid_pad_turning_with_the_body_lands_as_one_its_joint_turns() {
    type Case = (usize, f64, f64, Option<GroundModel>, f64);
    let cases: [Case; 4] = [
        (4, 10.0, 0.0, None, 3.0),
        (4, 0.0, 5.0, None, 3.0),
        (6, 20.0, 0.0, Some(GroundModel::Soil), 2.0),
        (4, 40.0, 0.0, None, 4.0),
    ];
    for (legs, tilt, slope, ground, duration) in cases {
        let v = booster(legs);
        let mut s = rapier(Scenario::nominal());
        s.tilt_deg = tilt;
        s.slope_deg = slope;
        s.ground_model = ground;
        s.sim.duration_s = Some(duration);
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let what = format!("{legs} legs, tilt {tilt}, slope {slope}, {ground:?}");
        let land = |joints| {
            let mut laws = common::laws(&v, &model, DamperKind::Mr);
            run_observed(
                RapierLanding::with_pad_joints(&model, joints),
                &mut laws,
                |_| {},
            )
        };
        let ((fewest, fewest_books), (rotating, rotating_books)) =
            (land(PadJoints::Fewest), land(PadJoints::Rotating));
        assert_eq!(fewest.len(), rotating.len(), "{what}");
        let (mut path, mut stroke) = (0.0f64, 0.0f64);
        for (a, b) in fewest.iter().zip(&rotating) {
            path = path.max((a.com - b.com).length());
            for (x, y) in a.legs.iter().zip(&b.legs) {
                stroke = stroke.max((x.state.stroke - y.state.stroke).abs());
            }
        }
        let last = fewest.last().unwrap();
        println!(
            "{what}: path {path:.1e} m, stroke {stroke:.1e} m, final tilt {:.1}",
            last.tilt_deg()
        );
        // Tipping over, the difference grows on the lying body's swing.
        let within = if tilt == 40.0 { 1e-4 } else { 1e-5 };
        assert!(
            path < within && stroke < within,
            "{what}: path {path} m, stroke {stroke} m apart"
        );
        for (x, y, book) in [
            (fewest_books.damper_j, rotating_books.damper_j, "damper"),
            (
                fewest_books.friction_j,
                rotating_books.friction_j,
                "friction",
            ),
            (fewest_books.ground_j, rotating_books.ground_j, "ground"),
        ] {
            assert!(rel(x, y) < 1e-5, "{what}: {book} {x} J vs {y} J");
        }
        if tilt == 40.0 {
            assert!(last.tilt_deg() > 60.0, "{what}: it tips onto its hull");
        }
    }
}

/// The hull meets relief off its lowest line. The booster tipped 40 deg
/// onto a flat 10 cm grid comes to rest on its hull along some line; two
/// ridges 0.5 m high are raised beside that line (0.85 to 1.15 m either
/// side of it, under the body from 4 to 11 m up its axis), where the
/// lying hull's side is 1.83 - sqrt(1.83^2 - 0.85^2) = 0.209 m above its
/// lowest line: tipped again, it lies cradled on them, its axis at least
/// 0.15 m higher than on the flat grid (0.29 m less the ground's give),
/// its books within 1%. Looking only along the lowest line, which runs
/// between the ridges on flat ground, it lay as on the flat grid.
#[test]
fn the_hull_meets_relief_off_its_lowest_line() {
    let dir = tempfile::tempdir().unwrap();
    let v = booster(4);
    let lie = |s: &Scenario| {
        let (run, frames) = tipped(&v, s);
        let last = frames.last().unwrap().clone();
        assert!(last.tilt_deg() > 80.0, "it lies: {} deg", last.tilt_deg());
        (run, last)
    };
    let mut s = tipped_over(dir.path(), Some(0.1));
    s.sim.duration_s = Some(6.0);
    let (_, flat) = lie(&s);
    // The resting line: the body's axis, over the ground.
    let base = flat.pose.translation;
    let axis = flat.pose.rotation * Vector::Z;
    let along = Vector::new(axis.x, axis.y, 0.0).normalize();
    let ridges = move |x: f64, y: f64| {
        let d = Vector::new(x - base.x, y - base.y, 0.0);
        let (s, off) = (d.dot(along), d.cross(along).z.abs());
        if (4.0..=11.0).contains(&s) && (0.85..=1.15).contains(&off) {
            0.5
        } else {
            0.0
        }
    };
    s.terrain.heightfield = Some(common::heightfield(
        dir.path(),
        "ridges.toml",
        20.0,
        0.1,
        ridges,
    ));
    let (run, cradled) = lie(&s);
    let rise = cradled.com.z - flat.com.z;
    let books = run.vehicle.unwrap().energy.relative_residual();
    println!("on the ridges the axis lies {rise:.3} m higher; books {books:.2e}");
    assert!(rise > 0.15, "the hull lies {rise} m higher on the ridges");
    assert!(books.abs() < 0.01, "books {books}");
}
