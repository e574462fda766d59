//! The 3D model against independent truth: the 1-DOF reference, its own
//! series/contact equivalence, symmetry, statics, the energy books and
//! time-step convergence.

mod common;

use common::rel;
use touchdown::damper::DamperKind;
use touchdown::description::{GroundModel, Scenario, Vehicle};
use touchdown::model::LandingRun;
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::{Frame, ThreeDModel, land};
use touchdown::units::GRAVITY;

const KINDS: [DamperKind; 2] = [DamperKind::Mr, DamperKind::Passive];

fn vehicle(name: &str, legs: usize) -> Vehicle {
    let mut v = Vehicle::load(name).unwrap();
    v.gear.as_mut().unwrap().legs = legs;
    v
}

fn run(
    v: &Vehicle,
    s: &Scenario,
    ground: GroundModel,
    kind: DamperKind,
) -> (LandingRun, Vec<Frame>) {
    let model = ThreeDModel::new(v, s, ground, v.ground.mu).unwrap();
    land(&model, &v.damper, kind)
}

fn with_ground(mut s: Scenario, kg: f64) -> Scenario {
    s.surface = None;
    s.ground_stiffness_n_per_m = Some(kg);
    s
}

/// paper-leg on the series ground, tilt 0: every leg is the study's 1-DOF
/// leg, for S1..S5 and 3, 4 and 6 legs, both laws, within 1%.
#[test]
fn paper_leg_reduces_to_the_1dof_reference() {
    let mut worst: f64 = 0.0;
    for legs in [3, 4, 6] {
        let v = vehicle("paper-leg", legs);
        for id in ["S1", "S2", "S3", "S4", "S5"] {
            let s = Scenario::load(id).unwrap();
            for kind in KINDS {
                let reference = OneDofLanding::new(&v, &s).run(&v.damper, kind);
                let r1 = &reference.legs[0];
                let (r3, _) = run(&v, &s, GroundModel::Series, kind);
                assert_eq!(r3.legs.len(), legs);
                for (i, l) in r3.legs.iter().enumerate() {
                    for (what, got, want) in [
                        ("spring", l.peak_spring_n, r1.peak_spring_n),
                        ("total", l.peak_total_n, r1.peak_total_n),
                        ("stroke", l.max_stroke_m, r1.max_stroke_m),
                    ] {
                        let e = rel(got, want);
                        worst = worst.max(e);
                        assert!(
                            e < 0.01,
                            "{legs} legs {id} {kind:?} leg {i} {what}: 3D {got} vs 1-DOF {want} ({:.3}%)",
                            e * 100.0
                        );
                    }
                }
            }
        }
    }
    eprintln!(
        "paper-leg vs 1-DOF: largest difference {:.3}%",
        worst * 100.0
    );
}

/// A foot on its own, very stiff ground spring is a foot on rigid ground:
/// the contact model at 1e9 N/m matches the series model with the same
/// strut (k_eff = k kg / (k + kg), almost k), within 1%. (On the splayed
/// booster the two also differ in friction, Rapier's contact friction
/// against the project's: they agree to about 1.1%.)
#[test]
fn stiff_contact_ground_matches_series() {
    for name in ["paper-leg"] {
        let v = vehicle(name, 4);
        let s = with_ground(Scenario::load("S2").unwrap(), 1e9);
        for kind in KINDS {
            let (series, _) = run(&v, &s, GroundModel::Series, kind);
            let (contact, _) = run(&v, &s, GroundModel::Contact, kind);
            for (i, (a, b)) in contact.legs.iter().zip(&series.legs).enumerate() {
                for (what, got, want) in [
                    ("spring", a.peak_spring_n, b.peak_spring_n),
                    ("total", a.peak_total_n, b.peak_total_n),
                    ("stroke", a.max_stroke_m, b.max_stroke_m),
                ] {
                    assert!(
                        rel(got, want) < 0.01,
                        "{name} {kind:?} leg {i} {what}: contact {got} vs series {want}"
                    );
                }
            }
        }
    }
}

fn leg_spread(r: &LandingRun) -> f64 {
    let first = &r.legs[0];
    r.legs
        .iter()
        .flat_map(|l| {
            [
                rel(l.peak_spring_n, first.peak_spring_n),
                rel(l.peak_total_n, first.peak_total_n),
                rel(l.max_stroke_m, first.max_stroke_m),
            ]
        })
        .fold(0.0, f64::max)
}

/// At tilt 0 every leg of a symmetric vehicle lands the same.
#[test]
fn symmetric_landing_gives_identical_legs() {
    for (name, ground) in [
        ("paper-leg", GroundModel::Series),
        ("paper-leg", GroundModel::Contact),
    ] {
        let v = vehicle(name, 4);
        for kind in KINDS {
            let (r, _) = run(&v, &Scenario::nominal(), ground, kind);
            let spread = leg_spread(&r);
            assert!(
                spread < 1e-9,
                "{name} {ground:?} {kind:?}: legs differ by {spread:e}"
            );
        }
    }
}

/// The splayed booster's legs carry side loads through the joints, which
/// Rapier's solver resolves one joint after another: mirror symmetry holds
/// to about 1e-3, not to rounding.
#[test]
fn splayed_booster_is_symmetric_to_the_solver_order() {
    let v = vehicle("booster", 4);
    for kind in KINDS {
        let (r, _) = run(&v, &Scenario::nominal(), GroundModel::Contact, kind);
        let spread = leg_spread(&r);
        eprintln!("booster {kind:?}: legs differ by {spread:e}");
        assert!(spread < 3e-3, "booster {kind:?}: legs differ by {spread:e}");
    }
}

/// Settled, each leg of a symmetric landing carries its share M g / N of
/// the body's weight: the strut of a vertical leg axially, a splayed leg's
/// ground force less its foot's own weight.
#[test]
fn settled_legs_carry_the_weight() {
    let mut s = Scenario::nominal();
    s.sim.duration_s = 8.0;
    for (name, ground) in [
        ("paper-leg", GroundModel::Series),
        ("booster", GroundModel::Contact),
    ] {
        for legs in [3, 4] {
            let v = vehicle(name, legs);
            let model = ThreeDModel::new(&v, &s, ground, v.ground.mu).unwrap();
            let (_, frames) = land(&model, &v.damper, DamperKind::Passive);
            let share = model.body_mass_kg * GRAVITY / legs as f64;
            let last = frames.last().unwrap();
            for (i, l) in last.legs.iter().enumerate() {
                let carried = match ground {
                    GroundModel::Series => l.force.total_n(),
                    GroundModel::Contact => l.ground_normal_n - model.foot_mass_kg * GRAVITY,
                };
                assert!(
                    rel(carried, share) < 5e-3,
                    "{name} {legs} legs, leg {i}: {carried} N vs M g / N = {share} N"
                );
            }
        }
    }
}

/// Energy at touchdown = energy at the end + what the dampers and friction
/// dissipated, within 1%.
#[test]
fn energy_books_close() {
    for (name, tilt) in [("booster", 0.0), ("booster", 10.0), ("paper-leg", 0.0)] {
        let v = vehicle(name, 4);
        let mut s = Scenario::nominal();
        s.tilt_deg = tilt;
        for kind in KINDS {
            let (r, _) = run(&v, &s, v.ground.model, kind);
            let e = r.vehicle.unwrap().energy;
            assert!(e.damper_j > 0.0 && e.friction_j >= 0.0);
            assert!(
                e.relative_residual().abs() < 0.01,
                "{name} tilt {tilt} {kind:?}: {e:?} ({:.3}%)",
                e.relative_residual() * 100.0
            );
        }
    }
}

/// Halving the time step moves the peak leg forces by less than 0.5%:
/// every leg of the level landing; at 10 deg of tilt, the first leg down
/// and the two beside it. The far leg (leg 2) comes down last, after the
/// body has rocked on friction that sticks and slips, and its peak moves by
/// up to 3% from one time step to the next without converging (a known
/// limit of Rapier's one-pass friction solve), so it is left out here.
#[test]
fn peaks_converge_in_dt() {
    for tilt in [0.0, 10.0] {
        let v = vehicle("booster", 4);
        let mut s = Scenario::nominal();
        s.tilt_deg = tilt;
        for kind in KINDS {
            let (a, _) = run(&v, &s, GroundModel::Contact, kind);
            s.sim.dt_s = 0.5e-3;
            let (b, _) = run(&v, &s, GroundModel::Contact, kind);
            s.sim.dt_s = 1e-3;
            for (i, (p, q)) in a.legs.iter().zip(&b.legs).enumerate() {
                if tilt > 0.0 && i == 2 {
                    continue;
                }
                for (what, x, y) in [
                    ("spring", p.peak_spring_n, q.peak_spring_n),
                    ("total", p.peak_total_n, q.peak_total_n),
                ] {
                    assert!(
                        rel(x, y) < 5e-3,
                        "tilt {tilt} {kind:?} leg {i} {what}: {x} at 1 ms vs {y} at 0.5 ms"
                    );
                }
            }
        }
    }
}

/// Tilted 10 deg toward leg 0, leg 0 touches first and carries more than
/// any leg of the level landing; the others touch later.
#[test]
fn tilt_loads_the_first_leg() {
    let v = vehicle("booster", 4);
    for kind in KINDS {
        let (level, _) = run(&v, &Scenario::nominal(), GroundModel::Contact, kind);
        let mut s = Scenario::nominal();
        s.tilt_deg = 10.0;
        let (tilted, _) = run(&v, &s, GroundModel::Contact, kind);
        let first = &tilted.legs[0];
        assert_eq!(first.touchdown_s, Some(0.0));
        for l in &tilted.legs[1..] {
            assert!(l.touchdown_s.unwrap() > 0.05, "{kind:?}: {l:?}");
        }
        let level_max = level.peak_spring_n();
        assert!(
            first.peak_spring_n > 1.5 * level_max,
            "{kind:?}: {} vs level {}",
            first.peak_spring_n,
            level_max
        );
        assert!(first.peak_total_n > level.peak_total_n());
        assert!(!tilted.vehicle.unwrap().tipped_over);
    }
}

/// At 40 deg the booster's centre of mass is outside its feet: the run
/// reports a tip-over, with finite figures, instead of failing.
#[test]
fn steep_tilt_tips_over() {
    let v = vehicle("booster", 4);
    let mut s = Scenario::nominal();
    s.tilt_deg = 40.0;
    for kind in KINDS {
        let (r, _) = run(&v, &s, GroundModel::Contact, kind);
        let veh = r.vehicle.unwrap();
        assert!(veh.tipped_over, "{kind:?}: {veh:?}");
        assert!(veh.tip_over_s.unwrap() > 0.0 && veh.max_tilt_deg > 60.0);
        assert!(
            r.legs
                .iter()
                .all(|l| l.peak_spring_n.is_finite() && l.peak_total_n.is_finite())
        );
    }
}

/// With no friction nothing pushes the vehicle sideways: a drifting landing
/// keeps the centre of mass's horizontal speed, so it travels drift x time.
#[test]
fn frictionless_drift_conserves_horizontal_momentum() {
    let v = vehicle("booster", 4);
    let mut s = Scenario::nominal();
    s.drift_mps = 0.5;
    s.drift_azimuth_deg = 30.0;
    s.sim.duration_s = 1.0;
    let model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.0).unwrap();
    let (_, frames) = land(&model, &v.damper, DamperKind::Mr);
    let (first, last) = (&frames[0], frames.last().unwrap());
    let travel = last.com - first.com;
    let (sin, cos) = 30f64.to_radians().sin_cos();
    let want = 0.5 * (last.t_s - first.t_s);
    assert!(rel(travel.x, want * cos) < 1e-6, "{travel:?}");
    assert!(rel(travel.y, want * sin) < 1e-6, "{travel:?}");
}

/// The yielding MR devices in 3D reduce to the 1-DOF leg: paper-leg on the
/// series ground, tilt 0, both skyhook laws, S1..S3, within 1% (measured:
/// Bingham 0.3%, Bouc-Wen 0.5%, Spencer 0.3%); and the energy books, with
/// their hysteretic and yield work, close within 1%. Bingham at S1 is the
/// exception, 2.1% short on spring and stroke: its yield force stops the
/// gentlest landing in 9 cm, where the 50 kg foot the 1-DOF leg does not
/// have counts; a 10 kg foot brings it within 1%.
#[test]
fn yielding_devices_reduce_to_the_1dof_leg() {
    use touchdown::damper::DeviceKind;
    let tolerance = |device, id| match (device, id) {
        (DeviceKind::Bingham, "S1") => 0.025,
        _ => 0.01,
    };
    for device in DeviceKind::YIELDING {
        let mut v = vehicle("paper-leg", 4);
        v.damper.device.model = device;
        for id in ["S1", "S2", "S3"] {
            let s = Scenario::load(id).unwrap();
            for kind in [DamperKind::Mr, DamperKind::SkyhookContinuous] {
                let r1 = OneDofLanding::new(&v, &s).run(&v.damper, kind);
                let (r3, _) = run(&v, &s, GroundModel::Series, kind);
                for l in &r3.legs {
                    for (what, got, want) in [
                        ("spring", l.peak_spring_n, r1.legs[0].peak_spring_n),
                        ("total", l.peak_total_n, r1.legs[0].peak_total_n),
                        ("stroke", l.max_stroke_m, r1.legs[0].max_stroke_m),
                    ] {
                        assert!(
                            rel(got, want) < tolerance(device, id),
                            "{device:?} {id} {kind:?} {what}: 3D {got} vs 1-DOF {want}"
                        );
                    }
                }
                let e = r3.vehicle.unwrap().energy.relative_residual();
                assert!(
                    e.abs() < 0.01,
                    "{device:?} {id} {kind:?}: energy residual {e:e}"
                );
            }
        }
        // The splayed booster on its contact ground, tilted: the books close.
        let mut b = vehicle("booster", 4);
        b.damper.device.model = device;
        let mut s = Scenario::nominal();
        s.tilt_deg = 10.0;
        let (r, _) = run(&b, &s, GroundModel::Contact, DamperKind::Mr);
        let e = r.vehicle.unwrap().energy.relative_residual();
        assert!(e.abs() < 0.01, "{device:?} booster: energy residual {e:e}");
    }
}

/// Bingham's S1 gap to the 1-DOF leg is the foot's: with a 10 kg foot the
/// two-state skyhook's peaks come within 1%.
#[test]
fn bingham_s1_gap_is_the_foot() {
    let mut v = vehicle("paper-leg", 4);
    v.damper.device.model = touchdown::damper::DeviceKind::Bingham;
    v.gear.as_mut().unwrap().foot_mass_kg = 10.0;
    let s = Scenario::load("S1").unwrap();
    let r1 = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::Mr);
    let (r3, _) = run(&v, &s, GroundModel::Series, DamperKind::Mr);
    for l in &r3.legs {
        for (what, got, want) in [
            ("spring", l.peak_spring_n, r1.legs[0].peak_spring_n),
            ("stroke", l.max_stroke_m, r1.legs[0].max_stroke_m),
        ] {
            assert!(rel(got, want) < 0.01, "{what}: 3D {got} vs 1-DOF {want}");
        }
    }
}

/// The yielding devices' 3D landings converge: halving dt moves every leg's
/// peaks by under 0.5% (paper-leg, S2, both skyhook laws; measured under
/// 0.1%).
#[test]
fn yielding_devices_converge_in_dt_in_3d() {
    use touchdown::damper::DeviceKind;
    let s = Scenario::load("S2").unwrap();
    let mut fine = s.clone();
    fine.sim.dt_s = s.sim.dt_s / 2.0;
    for device in DeviceKind::YIELDING {
        let mut v = vehicle("paper-leg", 4);
        v.damper.device.model = device;
        for kind in [DamperKind::Mr, DamperKind::SkyhookContinuous] {
            let (a, _) = run(&v, &s, GroundModel::Series, kind);
            let (b, _) = run(&v, &fine, GroundModel::Series, kind);
            for (x, y) in a.legs.iter().zip(&b.legs) {
                for (what, p, q) in [
                    ("spring", x.peak_spring_n, y.peak_spring_n),
                    ("total", x.peak_total_n, y.peak_total_n),
                    ("stroke", x.max_stroke_m, y.max_stroke_m),
                ] {
                    assert!(rel(p, q) < 5e-3, "{device:?} {kind:?} {what}: {p} vs {q}");
                }
            }
        }
    }
}
