//! The 3D model against independent truth: the 1-DOF reference, its own
//! series/contact equivalence, symmetry, statics, the energy books and
//! time-step convergence.

mod common;

use common::{assert_peaks_close, rel};
use touchdown::damper::DamperKind;
use touchdown::description::EngineKind;
use touchdown::description::{GroundModel, Scenario, Vehicle};
use touchdown::model::LandingRun;
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::engine::run_observed;
use touchdown::model::three_d::{Frame, ReducedLanding, ThreeDModel, land};
use touchdown::units::GRAVITY;

const KINDS: [DamperKind; 2] = [DamperKind::Mr, DamperKind::Passive];

/// Study scenario `id` on `engine`, run the study's 3 s as the 1-DOF leg
/// it is held against is: the peaks over the same window (run until
/// decided, a Bingham strut would stop at upright, 0.6 s, while its
/// regularised yield still creeps under 1 cm/s).
fn study_on(engine: EngineKind, id: &str) -> Scenario {
    let mut s = on(engine, &Scenario::load(id).unwrap());
    s.sim.duration_s = Some(touchdown::description::scenario::STUDY_DURATION_S);
    s
}

/// `s` on `engine`.
fn on(engine: EngineKind, s: &Scenario) -> Scenario {
    let mut s = s.clone();
    s.sim.engine = engine;
    s
}

fn vehicle(name: &str, legs: usize) -> Vehicle {
    let mut v = Vehicle::load(name).unwrap();
    v.gear.as_mut().unwrap().as_strut_mut().unwrap().legs = legs;
    v
}

fn run(
    v: &Vehicle,
    s: &Scenario,
    ground: GroundModel,
    kind: DamperKind,
) -> (LandingRun, Vec<Frame>) {
    let model = ThreeDModel::new(v, s, ground, v.ground.mu()).unwrap();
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
    for engine in EngineKind::ALL {
        let mut worst: f64 = 0.0;
        for legs in [3, 4, 6] {
            let v = vehicle("paper-leg", legs);
            for id in ["S1", "S2", "S3", "S4", "S5"] {
                let s = study_on(engine, id);
                for kind in KINDS {
                    let reference = OneDofLanding::new(&v, &s).run(&v.damper, kind);
                    let r1 = &reference.legs[0];
                    let (r3, _) = run(&v, &s, GroundModel::Series, kind);
                    assert_eq!(r3.legs.len(), legs);
                    for (i, l) in r3.legs.iter().enumerate() {
                        let context =
                            format!("{engine} {legs} legs {id} {kind:?} leg {i}, 3D vs 1-DOF");
                        worst = worst.max(assert_peaks_close(l, r1, 0.01, |_| false, context));
                    }
                }
            }
        }
        eprintln!(
            "{engine}: paper-leg vs 1-DOF: largest difference {:.3}%",
            worst * 100.0
        );
    }
}

/// A foot on its own, very stiff ground spring is a foot on rigid ground:
/// the contact model at 1e10 N/m matches the series model with the same
/// strut (k_eff = k kg / (k + kg), almost k), within 1%, on the vertical
/// and on the splayed legs (both grounds have the same friction). The MR
/// touchdown spike is the last to converge: on the booster it is 2% low at
/// 1e9 N/m, 0.3% at 1e10. On Rapier, the paper-leg only: the splayed
/// booster on Rapier's rigid contact is a known limit (its MR spike 3% low
/// at 1 ms; docs/guide/three-d.md, "The ground in Rapier").
#[test]
fn stiff_contact_ground_matches_series() {
    for (engine, name) in [
        (EngineKind::Reduced, "paper-leg"),
        (EngineKind::Reduced, "booster"),
        (EngineKind::Rapier, "paper-leg"),
    ] {
        let v = vehicle(name, 4);
        let s = on(engine, &with_ground(Scenario::load("S2").unwrap(), 1e10));
        for kind in KINDS {
            let (series, _) = run(&v, &s, GroundModel::Series, kind);
            let (contact, _) = run(&v, &s, GroundModel::Contact, kind);
            for (i, (a, b)) in contact.legs.iter().zip(&series.legs).enumerate() {
                let context = format!("{engine} {name} {kind:?} leg {i}, contact vs series");
                assert_peaks_close(a, b, 0.01, |_| false, context);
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

/// At tilt 0 every leg of a symmetric vehicle lands the same: to 1e-9 on
/// the reduced step; on Rapier to 1e-5 (measured 2e-6 on the series
/// ground, where Rapier's solver visits the feet's contacts in order, and
/// to rounding on the contact ground, whose pushes are settled before).
#[test]
fn symmetric_landing_gives_identical_legs() {
    for (name, ground) in [
        ("paper-leg", GroundModel::Series),
        ("paper-leg", GroundModel::Contact),
    ] {
        let v = vehicle(name, 4);
        for (engine, bound) in [(EngineKind::Reduced, 1e-9), (EngineKind::Rapier, 1e-5)] {
            for kind in KINDS {
                let (r, _) = run(&v, &on(engine, &Scenario::nominal()), ground, kind);
                let spread = leg_spread(&r);
                assert!(
                    spread < bound,
                    "{engine} {name} {ground:?} {kind:?}: legs differ by {spread:e}"
                );
            }
        }
    }
}

/// Settled, each leg of a symmetric landing carries its share M g / N of
/// the body's weight: the strut of a vertical leg axially, a splayed leg's
/// ground force less its foot's own weight (on spring ground and on soil).
#[test]
fn settled_legs_carry_the_weight() {
    for engine in EngineKind::ALL {
        let mut s = on(engine, &Scenario::nominal());
        s.sim.duration_s = Some(8.0);
        for (name, ground) in [
            ("paper-leg", GroundModel::Series),
            ("booster", GroundModel::Contact),
            ("booster", GroundModel::Soil),
        ] {
            for legs in [3, 4] {
                let v = vehicle(name, legs);
                let model = ThreeDModel::new(&v, &s, ground, v.ground.mu()).unwrap();
                let (_, frames) = land(&model, &v.damper, DamperKind::Passive);
                let share = model.body_mass_kg * GRAVITY / legs as f64;
                let last = frames.last().unwrap();
                for (i, l) in last.legs.iter().enumerate() {
                    let carried = match ground {
                        GroundModel::Series => l.force.total_n(),
                        GroundModel::Contact | GroundModel::Soil => {
                            l.ground_normal_n - model.foot_mass_kg * GRAVITY
                        }
                    };
                    assert!(
                        rel(carried, share) < 5e-3,
                        "{engine} {name} {legs} legs, leg {i}: {carried} N vs M g / N = {share} N"
                    );
                }
            }
        }
    }
}

/// The strut spring is explicit in the step, so a stiff strut on a light
/// foot takes the steps its mode asks for: ceil(dt sqrt(k / m_r) / 0.5),
/// m_r the foot's mass reduced with the body's. A 1,000x stiffer booster
/// strut (150 MN/m: 4 steps per 1 ms sample) lands stably, its books close
/// within 1% and its peaks are within 1% of a ten times finer run
/// (measured: 0.18% and 0.1%); a strut
/// that would need more than 100 steps is refused, naming what to change.
#[test]
fn a_stiff_strut_takes_the_steps_its_foot_asks_for() {
    for engine in EngineKind::ALL {
        let mut v = vehicle("booster", 4);
        v.leg.stiffness_n_per_m = 1.5e8;
        let s = on(engine, &Scenario::nominal());
        let model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.6).unwrap();
        let (m_foot, m_body) = (50.0, 4.0 * v.leg.mass_kg);
        // The reduced step's foot mode is on its strut against the body; on
        // Rapier, whose strut spring and second contacts are explicit, on the
        // strut and ground springs together.
        let omega = match engine {
            EngineKind::Reduced => (1.5e8 / (m_foot * m_body / (m_foot + m_body))).sqrt(),
            EngineKind::Rapier => ((1.5e8 + 8e5) / m_foot).sqrt(),
        };
        let want = (1e-3 * omega / 0.5).ceil() as usize;
        assert_eq!((model.substeps, want), (4, 4), "{engine}");
        let mut fine = s.clone();
        fine.sim.dt_s = 1e-4;
        for kind in KINDS {
            let (coarse, _) = run(&v, &s, GroundModel::Contact, kind);
            let e = coarse.vehicle.as_ref().unwrap().energy.relative_residual();
            assert!(e.abs() < 0.01, "{kind:?}: energy residual {e:e}");
            let (reference, _) = run(&v, &fine, GroundModel::Contact, kind);
            assert_legs_close(
                &coarse,
                0,
                &reference,
                0,
                0.01,
                &format!("{kind:?} stiff strut"),
            );
        }
        v.leg.stiffness_n_per_m = 1e14;
        let refused = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.6).unwrap_err();
        let message = refused.to_string();
        for named in [
            "leg.stiffness_n_per_m",
            "gear.foot_mass_kg",
            "--dt",
            "at most 100",
        ] {
            assert!(message.contains(named), "{message}");
        }
    }
}

/// Energy at touchdown = energy at the end + what the dampers and friction
/// dissipated + the work done on the ground and the end stops, within 1%
/// (measured: -0.014 to -0.027%), on rigid feet and on ball-jointed pads.
#[test]
fn energy_books_close() {
    use touchdown::description::Footpad;
    for (name, tilt, pad) in [
        ("booster", 0.0, Footpad::Rigid),
        ("booster", 10.0, Footpad::Rigid),
        ("booster", 10.0, Footpad::Ball),
        ("paper-leg", 0.0, Footpad::Rigid),
    ] {
        let mut v = vehicle(name, 4);
        v.gear.as_mut().unwrap().as_strut_mut().unwrap().footpad = pad;
        for engine in EngineKind::ALL {
            let mut s = on(engine, &Scenario::nominal());
            s.tilt_deg = tilt;
            for kind in KINDS {
                let (r, _) = run(&v, &s, v.ground.model(), kind);
                let e = r.vehicle.unwrap().energy;
                assert!(e.damper_j > 0.0, "{name} tilt {tilt} {kind:?}: {e:?}");
                // Friction only takes energy (a level paper-leg landing has none
                // to take: its books may hold a rounding either way).
                assert!(
                    e.friction_j >= -1e-9 * e.initial_j,
                    "{name} tilt {tilt} {kind:?}: {e:?}"
                );
                assert!(
                    e.relative_residual().abs() < 0.01,
                    "{engine} {name} tilt {tilt} {pad:?} {kind:?}: {e:?} ({:.3}%)",
                    e.relative_residual() * 100.0
                );
            }
        }
    }
}

/// Tilted 10 deg toward leg 0, leg 0 touches first and carries more than
/// any leg of the level landing; the others touch later.
#[test]
fn tilt_loads_the_first_leg() {
    let v = vehicle("booster", 4);
    for (engine, kind) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| KINDS.map(|k| (e, k)))
    {
        let (level, _) = run(
            &v,
            &on(engine, &Scenario::nominal()),
            GroundModel::Contact,
            kind,
        );
        let mut s = on(engine, &Scenario::nominal());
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
    for (engine, kind) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| KINDS.map(|k| (e, k)))
    {
        let mut s = on(engine, &Scenario::nominal());
        s.tilt_deg = 40.0;
        let (r, _) = run(&v, &s, GroundModel::Contact, kind);
        let veh = r.vehicle.unwrap();
        assert!(veh.tipped_over, "{engine} {kind:?}: {veh:?}");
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
    for engine in EngineKind::ALL {
        let v = vehicle("booster", 4);
        let mut s = on(engine, &Scenario::nominal());
        s.drift_mps = 0.5;
        s.drift_azimuth_deg = 30.0;
        s.sim.duration_s = Some(1.0);
        let model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.0).unwrap();
        let (_, frames) = land(&model, &v.damper, DamperKind::Mr);
        let (first, last) = (&frames[0], frames.last().unwrap());
        let travel = last.com - first.com;
        let (sin, cos) = 30f64.to_radians().sin_cos();
        let want = 0.5 * (last.t_s - first.t_s);
        assert!(rel(travel.x, want * cos) < 1e-6, "{engine} {travel:?}");
        assert!(rel(travel.y, want * sin) < 1e-6, "{engine} {travel:?}");
    }
}

/// The yielding MR devices in 3D reduce to the 1-DOF leg: paper-leg on the
/// series ground, tilt 0, both skyhook laws, S1..S3, within 1% (measured:
/// Bingham 0.35%, 0.7% at S1, where its yield force stops the gentlest
/// landing in 9 cm and the 50 kg foot the 1-DOF leg does not have counts;
/// Bouc-Wen 0.5%; Spencer 0.5%), but for Bouc-Wen's spiking total under
/// the continuous skyhook; and the energy books, with their hysteretic and
/// yield work, close within 1%.
#[test]
fn yielding_devices_reduce_to_the_1dof_leg() {
    use touchdown::damper::DeviceKind;
    for (engine, device) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| DeviceKind::YIELDING.map(|d| (e, d)))
    {
        let mut v = vehicle("paper-leg", 4);
        v.damper.device.model = device;
        for id in ["S1", "S2", "S3"] {
            let s = study_on(engine, id);
            for kind in [DamperKind::Mr, DamperKind::SkyhookContinuous] {
                let r1 = OneDofLanding::new(&v, &s).run(&v.damper, kind);
                let (r3, _) = run(&v, &s, GroundModel::Series, kind);
                for l in &r3.legs {
                    let context = format!("{engine} {device:?} {id} {kind:?}, 3D vs 1-DOF");
                    let skip = |what: &str| spikes(device, kind, what);
                    assert_peaks_close(l, &r1.legs[0], 0.01, skip, context);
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
        let mut s = on(engine, &Scenario::nominal());
        s.tilt_deg = 10.0;
        let (r, _) = run(&b, &s, GroundModel::Contact, DamperKind::Mr);
        let e = r.vehicle.unwrap().energy.relative_residual();
        assert!(
            e.abs() < 0.01,
            "{engine} {device:?} booster: energy residual {e:e}"
        );
    }
}

/// Bingham's S1 gap to the 1-DOF leg is the foot's: with a 10 kg foot the
/// two-state skyhook's peaks come within 1%.
#[test]
fn bingham_s1_gap_is_the_foot() {
    let mut v = vehicle("paper-leg", 4);
    v.damper.device.model = touchdown::damper::DeviceKind::Bingham;
    v.gear
        .as_mut()
        .unwrap()
        .as_strut_mut()
        .unwrap()
        .foot_mass_kg = 10.0;
    for engine in EngineKind::ALL {
        let s = study_on(engine, "S1");
        let r1 = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::Mr);
        let (r3, _) = run(&v, &s, GroundModel::Series, DamperKind::Mr);
        for l in &r3.legs {
            // The total is the touchdown spike, set by the foot: left out.
            let context = format!("{engine}: 3D vs 1-DOF");
            assert_peaks_close(l, &r1.legs[0], 0.01, |w| w == "total", context);
        }
    }
}

/// Bouc-Wen's total force under the continuous skyhook in 3D: a spike set
/// by where a step falls (see `yielding_devices_converge_in_dt_in_3d`), so
/// neither converged in dt nor comparable with the 1-DOF leg.
fn spikes(device: touchdown::damper::DeviceKind, kind: DamperKind, what: &str) -> bool {
    use touchdown::damper::DeviceKind;
    device == DeviceKind::BoucWen && kind == DamperKind::SkyhookContinuous && what == "total"
}

/// The yielding devices' 3D landings converge: halving dt moves every leg's
/// peaks by under 0.5% (paper-leg, S2, both skyhook laws; measured under
/// 0.12%). One peak is left out: Bouc-Wen's total force under the
/// continuous skyhook. That law's c = c_sky v_body / v_stroke is singular
/// where the stroke rate crosses zero at the bottom of the stroke while the
/// body still moves (in 3D the two rates differ by the foot's motion; in
/// 1-DOF they are one), and Bouc-Wen's saturated state turns the c_max a
/// step may then get into its full yield force: a spike of up to 55% whose
/// size depends on where a step falls against the crossing, so not on dt in
/// any converging way (docs/guide/validation-and-limits.md). Its spring force and stroke
/// converge, and are held.
#[test]
fn yielding_devices_converge_in_dt_in_3d() {
    use touchdown::damper::DeviceKind;
    for (engine, device) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| DeviceKind::YIELDING.map(|d| (e, d)))
    {
        let s = on(engine, &Scenario::load("S2").unwrap());
        let mut fine = s.clone();
        fine.sim.dt_s = s.sim.dt_s / 2.0;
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
                    if spikes(device, kind, what) {
                        continue;
                    }
                    assert!(
                        rel(p, q) < 5e-3,
                        "{engine} {device:?} {kind:?} {what}: {p} vs {q}"
                    );
                }
            }
        }
    }
}

/// Assert that leg `i` of `got` is within `tolerance` of leg `j` of `want`
/// on every peak.
fn assert_legs_close(
    got: &LandingRun,
    i: usize,
    want: &LandingRun,
    j: usize,
    tolerance: f64,
    what: &str,
) {
    let context = format!("{what}: leg {i} vs leg {j}");
    assert_peaks_close(&got.legs[i], &want.legs[j], tolerance, |_| false, context);
}

fn booster_at(engine: EngineKind, tilt: f64, azimuth: f64, dt: f64) -> (Vehicle, Scenario) {
    let v = vehicle("booster", 4);
    let mut s = on(engine, &Scenario::nominal());
    s.tilt_deg = tilt;
    s.tilt_azimuth_deg = azimuth;
    s.sim.dt_s = dt;
    (v, s)
}

/// Mirror-image legs land the same, at the default step and at a ten times
/// finer one: all four at tilt 0, legs 1 and 3 at tilt 10 toward leg 0,
/// legs 0 and 1 (and 2 and 3) at tilt 10 toward azimuth 45. On the reduced
/// step to 1e-6 (measured: to rounding): every foot's friction is solved in
/// one problem, in no order. On Rapier to 1e-3, the bound
/// (measured: 2e-6): every strut's and foot's push is settled at once
/// before Rapier's solver, whose order is the joints', holds the feet on
/// their struts.
#[test]
fn mirror_legs_are_exact() {
    for (engine, bound) in [(EngineKind::Reduced, 1e-6), (EngineKind::Rapier, 1e-3)] {
        for dt in [1e-3, 1e-4] {
            for kind in KINDS {
                let (v, s) = booster_at(engine, 0.0, 0.0, dt);
                let (r, _) = run(&v, &s, GroundModel::Contact, kind);
                for i in 1..4 {
                    assert_legs_close(
                        &r,
                        i,
                        &r,
                        0,
                        bound,
                        &format!("{engine} tilt 0 dt {dt} {kind:?}"),
                    );
                }
                let (mut v, s) = booster_at(engine, 10.0, 0.0, dt);
                let (r, _) = run(&v, &s, GroundModel::Contact, kind);
                assert_legs_close(
                    &r,
                    3,
                    &r,
                    1,
                    bound,
                    &format!("{engine} tilt 10 dt {dt} {kind:?}"),
                );
                v.gear.as_mut().unwrap().as_strut_mut().unwrap().footpad =
                    touchdown::description::Footpad::Ball;
                let (r, _) = run(&v, &s, GroundModel::Contact, kind);
                assert_legs_close(
                    &r,
                    3,
                    &r,
                    1,
                    bound,
                    &format!("{engine} ball pads, tilt 10 dt {dt} {kind:?}"),
                );
                let (v, s) = booster_at(engine, 10.0, 45.0, dt);
                let (r, _) = run(&v, &s, GroundModel::Contact, kind);
                let what = format!("{engine} tilt 10 toward 45 dt {dt} {kind:?}");
                assert_legs_close(&r, 1, &r, 0, bound, &what);
                assert_legs_close(&r, 3, &r, 2, bound, &what);
            }
        }
    }
}

/// Every leg converges in dt: against the same landing at a ten times finer
/// step, every leg's peak spring force, peak total force and stroke within
/// 1%, and the first legs down within 0.3%; tilt 0, and tilt 10 toward
/// azimuth 0 and 45, both laws.
#[test]
fn every_leg_converges_in_dt() {
    for (tilt, azimuth, first_down) in [
        (0.0, 0.0, &[0, 1, 2, 3][..]),
        (10.0, 0.0, &[0][..]),
        (10.0, 45.0, &[0, 1][..]),
    ] {
        for (engine, kind) in EngineKind::ALL
            .into_iter()
            .flat_map(|e| KINDS.map(|k| (e, k)))
        {
            let (v, s) = booster_at(engine, tilt, azimuth, 1e-3);
            let (coarse, _) = run(&v, &s, GroundModel::Contact, kind);
            let (v, s) = booster_at(engine, tilt, azimuth, 1e-4);
            let (fine, _) = run(&v, &s, GroundModel::Contact, kind);
            for i in 0..4 {
                let tolerance = if first_down.contains(&i) { 3e-3 } else { 1e-2 };
                let what =
                    format!("{engine} tilt {tilt} toward {azimuth} {kind:?}, 1 ms vs 0.1 ms");
                assert_legs_close(&coarse, i, &fine, i, tolerance, &what);
            }
        }
    }
}

/// Friction is a circle: on every foot at every physics step of a tilted
/// landing, |friction| <= mu N (1 + 1e-9); and the feet that slide are on
/// it, not inside a square of half-width mu N. The reduced step's, watched
/// through its own stages (tests/rapier.rs holds Rapier to the same).
#[test]
fn friction_stays_in_its_cone() {
    for tilt in [10.0, 20.0] {
        let (v, s) = booster_at(EngineKind::Reduced, tilt, 0.0, 1e-3);
        let model = ThreeDModel::new(&v, &s, GroundModel::Contact, v.ground.mu()).unwrap();
        let mut laws = common::laws(&v, &model, DamperKind::Mr);
        let (mut steps, mut on_circle) = (0, 0);
        let mut unconverged = 0;
        run_observed(ReducedLanding::new(&model), &mut laws, |l| {
            unconverged = l.unconverged_friction_steps();
            for (i, leg) in l.leg_steps().iter().enumerate() {
                let f = leg.friction.length();
                let limit = model.ground.mu() * leg.normal_n;
                assert!(
                    f <= limit * (1.0 + 1e-9),
                    "tilt {tilt} leg {i}: friction {f} N over mu N = {limit} N"
                );
                if leg.normal_n > 0.0 {
                    steps += 1;
                    on_circle += usize::from(f > limit * (1.0 - 1e-9));
                }
            }
        });
        assert_eq!(unconverged, 0, "tilt {tilt}: friction steps unconverged");
        assert!(
            on_circle > 0 && on_circle < steps,
            "tilt {tilt}: {on_circle} of {steps}"
        );
    }
}

/// A vehicle sliding on flat ground decelerates at mu g until it stops.
/// While every foot slides the same way, friction is -mu times the total
/// normal force, so the horizontal momentum is, in closed form,
/// P_x(t) = P_x(0) - mu (M g t + P_z(t) - P_z(0)) (the vertical bounce is
/// in P_z): held to the step's first-order error, 1e-3 of the initial
/// momentum at 1 ms and 1e-4 at 0.1 ms; then it stops when mu g says. On
/// vertical struts, so that every foot slides straight along the drift; and
/// a short body (2 m): friction at the feet of the 12 m one pitches it onto
/// its front feet, which then stop sliding. The reduced step's (its own
/// momentum each physics step; tests/rapier.rs has Rapier's).
#[test]
fn a_sliding_vehicle_decelerates_at_mu_g() {
    // The fine step only checks the closed form, over the first second.
    for (dt, duration, tolerance) in [(1e-3, 3.5, 1e-3), (1e-4, 1.0, 1e-4)] {
        slide_at_mu_g(dt, duration, tolerance);
    }
}

fn slide_at_mu_g(dt: f64, duration: f64, tolerance: f64) {
    let mut v = vehicle("paper-leg", 4);
    let body = v.body.as_mut().unwrap();
    body.height_m = 2.0;
    body.com_height_m = 1.0;
    let mut s = on(EngineKind::Reduced, &Scenario::nominal());
    s.velocity_mps = 0.5;
    s.drift_mps = 3.0;
    s.sim.duration_s = Some(duration);
    s.sim.dt_s = dt;
    // Small: braking at mu g pitches the body onto its front feet, and past
    // about mu = 0.2 the rear feet swing back and slide the other way.
    let mu = 0.1;
    let model = ThreeDModel::new(&v, &s, GroundModel::Contact, mu).unwrap();
    let total_mass = model.body_mass_kg + 4.0 * model.foot_mass_kg;
    let mut laws = common::laws(&v, &model, DamperKind::Passive);
    let h = model.dt_s / model.substeps as f64;
    let (mut t, mut p0, mut worst, mut slid_until) = (0.0, None, 0.0f64, None);
    run_observed(ReducedLanding::new(&model), &mut laws, |l| {
        t += h;
        let p = l.momentum();
        let &mut (px0, pz0, t0) = p0.get_or_insert((p.x, p.z, t - h));
        // Every foot on the ground slides straight back at the limit.
        let sliding = l.leg_steps().iter().all(|g| {
            (g.friction + touchdown::model::three_d::Vector::X * mu * g.normal_n).length()
                <= 1e-9 * mu * g.normal_n.max(1.0)
        });
        if slid_until.is_none() {
            if sliding {
                let want = px0 - mu * (total_mass * GRAVITY * (t - t0) + p.z - pz0);
                worst = worst.max((p.x - want).abs() / px0);
            } else {
                slid_until = Some((t, p.x / total_mass));
            }
        }
    });
    assert!(
        worst < tolerance,
        "dt {dt}: momentum off the closed form by {worst:e}"
    );
    if duration < 3.0 {
        return;
    }
    // It slides until it has all but stopped (in the last 0.1 m/s the
    // rocking stance sticks a foot), when mu g says.
    let (stop, speed) = slid_until.expect("the vehicle stops");
    let want = 3.0 / (mu * GRAVITY);
    assert!(
        speed.abs() < 0.1,
        "still at {speed} m/s when the feet stuck at {stop} s"
    );
    assert!(
        rel(stop, want) < 0.05,
        "stopped at {stop} s, mu g says {want} s"
    );
}

/// A horizontal push on the settled vehicle, brought up over 1 s from
/// t = 3 s and held, below mu M g is held by friction: no foot slips; above
/// it, every foot slides and the vehicle accelerates at (F - mu M g) / M
/// once the push is full. (Applied at once, a push sets the stance rocking,
/// and the rocking, not the push, slips single feet.) That is the closed form
/// of a stance that does not deform, so the vehicle here is stiff (vertical
/// struts and ground 100 times the shipped ones) and short (2 m, the push
/// does not tip it). On the shipped gear the same push finds the legs first
/// that are stiffest across it, or, once the body leans, pushes the feet
/// apart along the leaning struts: single feet slip below mu M g. The
/// reduced step's (its feet's slip each physics step; tests/rapier.rs has
/// Rapier's).
#[test]
fn a_push_below_mu_n_holds_above_it_slides() {
    use touchdown::model::three_d::{Push, Vector};
    let mut v = vehicle("paper-leg", 4);
    v.leg.stiffness_n_per_m *= 100.0;
    let body = v.body.as_mut().unwrap();
    body.height_m = 2.0;
    body.com_height_m = 1.0;
    let mut s = on(EngineKind::Reduced, &with_ground(Scenario::nominal(), 8e7));
    s.velocity_mps = 0.5;
    s.sim.duration_s = Some(5.0);
    let mut model = ThreeDModel::new(&v, &s, GroundModel::Contact, 0.3).unwrap();
    let total_mass = model.body_mass_kg + 4.0 * model.foot_mass_kg;
    let limit = model.ground.mu() * total_mass * GRAVITY;
    for (fraction, slides) in [(0.5, false), (0.9, false), (1.2, true)] {
        model.push = Some(Push {
            force_n: Vector::new(fraction * limit, 0.0, 0.0),
            from_s: 3.0,
            ramp_s: 1.0,
        });
        let mut laws = common::laws(&v, &model, DamperKind::Passive);
        let h = model.dt_s / model.substeps as f64;
        let (mut t, mut fastest_slip, mut slowest_slip) = (0.0, 0.0f64, f64::INFINITY);
        let (frames, _) = run_observed(ReducedLanding::new(&model), &mut laws, |l| {
            t += h;
            // Held: from the push's start; sliding: once it is full.
            if t > if slides { 4.5 } else { 3.0 } {
                for g in l.leg_steps() {
                    fastest_slip = fastest_slip.max(g.slip_mps.length());
                    slowest_slip = slowest_slip.min(g.slip_mps.length());
                }
            }
        });
        if slides {
            assert!(
                slowest_slip > 1e-3,
                "{fraction}: a foot held ({slowest_slip} m/s)"
            );
            let (start, end) = (&frames[4500], frames.last().unwrap());
            let want = (fraction - 1.0) * limit / total_mass;
            let accel = (end.com_velocity.x - start.com_velocity.x) / (end.t_s - start.t_s);
            assert!(
                rel(accel, want) < 0.01,
                "{fraction}: {accel} vs {want} m/s^2"
            );
        } else {
            // Held, to the creep of the solver's compliance (micrometres
            // per second).
            assert!(
                fastest_slip < 1e-5,
                "{fraction} of mu M g: a foot slips at {fastest_slip} m/s"
            );
        }
    }
}

/// A stiff, short vehicle (the push test's) set down gently on a slope:
/// with tan(slope) < mu it stays, its feet carrying M g cos(slope) between
/// them along the slope's normal; with tan(slope) > mu it slides down at
/// g (sin - mu cos) (closed forms).
#[test]
fn on_a_slope_it_stays_or_slides_at_g_sin_minus_mu_cos() {
    let mut v = vehicle("paper-leg", 4);
    v.leg.stiffness_n_per_m *= 100.0;
    // The same damping ratio on the stiffer strut: the stance stops
    // rocking within a second.
    v.damper.passive.c_ns_per_m *= 10.0;
    let body = v.body.as_mut().unwrap();
    body.height_m = 2.0;
    body.com_height_m = 1.0;
    let mu = 0.3;
    for (engine, slope, slides) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| [(e, 10.0f64, false), (e, 25.0, true)])
    {
        let mut s = on(engine, &with_ground(Scenario::nominal(), 8e7));
        s.velocity_mps = 0.05;
        s.sim.duration_s = Some(4.0);
        s.slope_deg = slope;
        s.slope_azimuth_deg = 45.0;
        let model = ThreeDModel::new(&v, &s, GroundModel::Contact, mu).unwrap();
        let (run, frames) = touchdown::model::three_d::land(&model, &v.damper, DamperKind::Passive);
        let books = run.vehicle.unwrap().energy.relative_residual();
        assert!(books.abs() < 0.01, "{engine} {slope} deg: books {books:e}");
        let total_mass = model.body_mass_kg + 4.0 * model.foot_mass_kg;
        let down = model
            .terrain
            .as_plane()
            .expect("a slope is a plane")
            .tangents[0];
        let (a, b) = (&frames[3000], frames.last().unwrap());
        let accel = (b.com_velocity - a.com_velocity).dot(down) / (b.t_s - a.t_s);
        let (sin, cos) = slope.to_radians().sin_cos();
        if slides {
            let want = GRAVITY * (sin - mu * cos);
            assert!(
                rel(accel, want) < 0.01,
                "{engine} {slope} deg: {accel} vs {want} m/s^2"
            );
        } else {
            assert!(
                b.com_velocity.length() < 1e-3,
                "{engine} {slope} deg: {:?}",
                b.com_velocity
            );
            let normal: f64 = b.legs.iter().map(|l| l.ground_normal_n).sum();
            let want = total_mass * GRAVITY * cos;
            assert!(
                rel(normal, want) < 0.01,
                "{engine} {slope} deg: {normal} vs {want} N"
            );
        }
    }
}

/// A landing's outcome is decided from its end: a level landing of 3 and 4
/// legs is `upright`, its stability margin the inscribed radius of its
/// stance, R cos(pi / N) for feet at R from the centre of mass's projection
/// (closed form, to 1e-6 m; on Rapier to 1e-4 m, measured 3e-5: its legs
/// land 2e-6 apart, a stance that much off regular); the 10 degree slope
/// landed straight down is `tipping` at `--duration 3` (its margin
/// negative, its tilt growing) and, given no duration, run on until it is
/// `tipped`: it stops there, past 60 degrees and well short of the 30 s
/// bound. On both engines.
#[test]
fn a_landing_ends_upright_tipping_or_tipped() {
    use touchdown::model::three_d::stability::Outcome;
    for engine in EngineKind::ALL {
        for legs in [3, 4] {
            let v = vehicle("booster", legs);
            let mut s = on(engine, &Scenario::nominal());
            s.sim.duration_s = Some(8.0);
            let model = ThreeDModel::resolved(&v, &s).unwrap();
            let (run, frames) = land(&model, &v.damper, DamperKind::Passive);
            let veh = run.vehicle.unwrap();
            assert_eq!(veh.outcome, Outcome::Upright, "{engine} {legs} legs");
            let last = frames.last().unwrap();
            let reach: f64 = last
                .legs
                .iter()
                .map(|l| {
                    let p = l.foot - l.ground_normal * model.foot_radius_m;
                    (p.x - last.com.x).hypot(p.y - last.com.y)
                })
                .sum::<f64>()
                / legs as f64;
            let want = reach * (std::f64::consts::PI / legs as f64).cos();
            let got = veh.final_stability_margin_m.unwrap();
            let bound = if engine == EngineKind::Reduced {
                1e-6
            } else {
                1e-4
            };
            assert!(
                (got - want).abs() < bound,
                "{engine} {legs} legs: margin {got} m, R cos(pi/N) = {want} m"
            );
        }
        let v = vehicle("booster", 4);
        let mut s = on(engine, &Scenario::nominal());
        s.slope_deg = 10.0;
        s.velocity_frame = touchdown::description::VelocityFrame::Vertical;
        s.sim.duration_s = Some(3.0);
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let (run, _) = land(&model, &v.damper, DamperKind::Mr);
        let veh = run.vehicle.unwrap();
        assert_eq!(veh.outcome, Outcome::Tipping, "{engine}: {veh:?}");
        assert!(veh.final_stability_margin_m.unwrap() < 0.0);
        s.sim.duration_s = None;
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let (run, frames) = land(&model, &v.damper, DamperKind::Mr);
        let veh = run.vehicle.unwrap();
        assert_eq!(veh.outcome, Outcome::Tipped, "{engine}");
        let tip = veh.tip_over_s.unwrap();
        assert!(tip > 3.0 && tip < 10.0, "{engine}: tipped at {tip} s");
        assert_eq!(veh.end_s, tip, "{engine}: ran on past the tip-over");
        assert!(frames.last().unwrap().tilt_deg() > 60.0);
    }
}

/// Given no duration, a 3D landing runs until its outcome is decided: the
/// tilted booster stands upright (at 5.3 s measured: it rocks and slides
/// till then), held so for half a second at every look, and the run stops
/// there, seconds before a fixed 10 s run's end; its peaks
/// (reached in the first second) are the fixed run's to the bit, and the
/// fixed run is upright at its end too. On both engines.
#[test]
fn a_landing_given_no_duration_stops_once_upright() {
    use touchdown::model::three_d::stability::{Outcome, UPRIGHT_HOLD_S};
    for engine in EngineKind::ALL {
        let v = vehicle("booster", 4);
        let mut s = on(engine, &Scenario::nominal());
        s.tilt_deg = 10.0;
        s.sim.duration_s = None;
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let (decided, frames) = land(&model, &v.damper, DamperKind::Mr);
        s.sim.duration_s = Some(10.0);
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let (fixed, _) = land(&model, &v.damper, DamperKind::Mr);
        let (d, f) = (decided.vehicle.unwrap(), fixed.vehicle.unwrap());
        assert_eq!(d.outcome, Outcome::Upright, "{engine}");
        assert_eq!(f.outcome, Outcome::Upright, "{engine}");
        assert!(
            d.end_s > 3.0 + UPRIGHT_HOLD_S && d.end_s < 8.0,
            "{engine}: decided at {} s",
            d.end_s
        );
        assert_eq!(frames.last().unwrap().t_s, d.end_s);
        for (a, b) in decided.legs.iter().zip(&fixed.legs) {
            assert_eq!(a.peak_spring_n, b.peak_spring_n, "{engine}");
            assert_eq!(a.max_stroke_m, b.max_stroke_m, "{engine}");
        }
        assert_eq!(d.max_tilt_deg, f.max_tilt_deg, "{engine}");
    }
}

/// A strut that reaches its end stop has bottomed out, however near the
/// limit the stop holds it: at 30 m/s every strut of the booster lands on
/// its stop (the stops take energy), and every leg says so on both engines, as the 1-DOF twin with the
/// gear's limit does; at 3 and 20 m/s, and tilted or drifting, no stroke
/// comes within 25 cm of the limit and no leg says so (the reduced step's
/// extension stop letting go at touchdown read as bottoming: legs at 19
/// to 29 cm of 150 said "yes"). The stop halts a strut up to a step's
/// travel short of the limit, more than the 1 mm a stroke needed to count
/// before.
#[test]
fn a_strut_on_its_end_stop_has_bottomed_out() {
    use touchdown::metrics::END_STOP_REACH_M;
    let v = vehicle("booster", 4);
    let limit = v.gear.as_ref().unwrap().stroke_limit_m();
    let mut short_of_reach = false;
    for engine in EngineKind::ALL {
        for (speed, tilt, drift, bottoms) in [
            (30.0, 0.0, 0.0, true),
            (3.0, 0.0, 0.0, false),
            (3.0, 1.0, 1.0, false),
            (10.0, 0.0, 0.0, false),
            (20.0, 0.0, 0.0, false),
        ] {
            let mut s = on(engine, &Scenario::nominal());
            s.velocity_mps = speed;
            (s.tilt_deg, s.drift_mps) = (tilt, drift);
            s.sim.duration_s = Some(1.0);
            let (r, frames) = run(&v, &s, v.ground.model(), DamperKind::Mr);
            let context = format!("{engine} at {speed} m/s, tilt {tilt}, drift {drift}");
            if speed == 3.0 || speed == 30.0 {
                let stops_j = r.vehicle.unwrap().energy.end_stop_j;
                assert_eq!(stops_j > 1e-3, bottoms, "{context}: stops took {stops_j} J");
            }
            for (i, l) in r.legs.iter().enumerate() {
                assert_eq!(l.bottomed_out, Some(bottoms), "{context}, leg {i}");
                // The truth: where its stroke went, independent of the stop's force.
                assert_eq!(l.max_stroke_m > limit - 0.25, bottoms, "{context}, leg {i}");
                short_of_reach |= bottoms && l.max_stroke_m < limit - END_STOP_REACH_M;
                let on_stop = frames.iter().find(|f| {
                    f.legs[i]
                        .force
                        .on_compression_stop(f.legs[i].state.stroke, limit)
                });
                assert_eq!(on_stop.is_some(), bottoms, "{context}, leg {i}");
            }
            // The 1-DOF leg carries a quarter of the mass on the study's
            // k_eff: it bottoms by 20 m/s, so it is held to the far cases.
            if speed == 3.0 || speed == 30.0 {
                let twin = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::Mr);
                assert_eq!(
                    twin.legs[0].bottomed_out,
                    Some(bottoms),
                    "1-DOF at {speed} m/s"
                );
            }
        }
    }
    assert!(
        short_of_reach,
        "no strut stopped short of the old 1 mm reach"
    );
}

/// The nozzle's clearance, against the geometry sampled independently: the
/// least over the landing of the lowest of 720 points on the exit's rim
/// (flat ground at z = 0), for an upright and a tilted landing on both
/// engines, to the sampling's 1e-4 m; upright it is the base's clearance
/// less the exit's depth (to 1e-5 m: Rapier tilts an upright booster by a
/// few microradians). A nozzle longer than the legs hold the base up
/// meets the ground, at the first sample its rim is in.
#[test]
fn the_nozzle_clearance_is_its_rims_lowest_point() {
    use touchdown::description::vehicle::Nozzle;
    use touchdown::model::three_d::Vector;
    for engine in EngineKind::ALL {
        for (tilt, below, meets) in [(0.0, 1.0, false), (10.0, 1.5, false), (10.0, 3.3, true)] {
            let mut v = vehicle("booster", 4);
            let (radius, height) = (1.2, below);
            v.body.as_mut().unwrap().nozzle = Some(Nozzle {
                exit_radius_m: radius,
                exit_below_m: height,
            });
            let mut s = on(engine, &Scenario::nominal());
            s.tilt_deg = tilt;
            s.sim.duration_s = Some(1.5);
            let model = ThreeDModel::resolved(&v, &s).unwrap();
            let (run, frames) = land(&model, &v.damper, DamperKind::Mr);
            let rim_lowest = |f: &Frame| {
                let axis = f.pose.rotation * Vector::Z;
                let centre = f.pose.translation - axis * height;
                let (a, b) = (f.pose.rotation * Vector::X, f.pose.rotation * Vector::Y);
                (0..720)
                    .map(|k| {
                        let t = k as f64 * std::f64::consts::TAU / 720.0;
                        (centre + (a * t.cos() + b * t.sin()) * radius).z
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            let want = frames.iter().map(rim_lowest).fold(f64::INFINITY, f64::min);
            let veh = run.vehicle.as_ref().unwrap();
            let got = veh.min_nozzle_clearance_m.unwrap();
            assert!(
                (got - want).abs() < 1e-4,
                "{engine} tilt {tilt}: {got} vs {want}"
            );
            if tilt == 0.0 {
                // To Rapier's few microradians of tilt off an upright
                // landing, times the two discs' difference in radius.
                let base = veh.min_base_clearance_m - height;
                assert!((got - base).abs() < 1e-5, "{engine}: {got} vs {base}");
            }
            let first = frames.iter().find(|f| rim_lowest(f) <= 0.0).map(|f| f.t_s);
            assert_eq!(
                veh.nozzle_contact_s.is_some(),
                want <= 0.0,
                "{engine} {below}"
            );
            assert_eq!(
                veh.nozzle_contact_s.is_some(),
                meets,
                "{engine} {below}: {want} m"
            );
            if let (Some(got), Some(want)) = (veh.nozzle_contact_s, first) {
                assert!(
                    (got - want).abs() <= model.dt_s,
                    "{engine}: {got} vs {want}"
                );
            }
        }
    }
}
