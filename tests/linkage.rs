//! Gear as flown, held against closed forms: the Apollo LM's cantilever
//! legs and RETALT1's inverted tripods at rest on flat, frictionless
//! ground, each strut's force against the truss's statics (each pad
//! carries a quarter of the weight; the piston's balance along the
//! primary gives the primary's force; the leg's moment balance about its
//! upper fitting, or its hinge, the rest); the LM's design landings, and
//! one past them; the refusals.

mod common;

use common::rel;
use touchdown::damper::DamperKind;
use touchdown::description::linkage::Member;
use touchdown::description::{EngineKind, GearSpec, Scenario, Vehicle};
use touchdown::model::three_d::linkage::MemberFrame;
use touchdown::model::three_d::{Frame, ThreeDModel, Vector, land};

/// The vehicle at rest: landed at 0.3 m/s straight down on flat contact
/// ground with no friction, after `seconds`.
fn at_rest(mut v: Vehicle, g: f64, seconds: f64) -> (ThreeDModel, Frame) {
    let mut s = Scenario::nominal();
    s.velocity_mps = 0.3;
    s.velocity_frame = touchdown::description::VelocityFrame::Vertical;
    s.surface = None;
    s.ground_stiffness_n_per_m = Some(1e6);
    s.ground_model = Some(touchdown::description::GroundModel::Contact);
    s.mu = Some(0.0);
    s.gravity_m_per_s2 = Some(g);
    s.sim.duration_s = Some(seconds);
    // The truss's statics hold without friction in its struts' bearings.
    v.damper.crush.as_mut().unwrap().bearing_friction = 0.0;
    if let Some(GearSpec::Cantilever(c)) = v.gear.as_mut() {
        let s = &mut c.secondary;
        s.crush.as_mut().unwrap().bearing_friction = 0.0;
        // A damper to settle the secondaries' stiff elastic rate.
        s.c_ns_per_m = 3000.0;
    }
    let model = ThreeDModel::resolved(&v, &s).unwrap();
    let (run, frames) = land(&model, &v.damper, DamperKind::Passive);
    assert!(run.problems().is_empty(), "{:?}", run.problems());
    (model, frames.last().unwrap().clone())
}

fn member(f: &Frame, leg: usize, m: Member) -> MemberFrame {
    *f.members
        .iter()
        .find(|x| x.leg == leg && x.member == m)
        .unwrap()
}

/// The whole vehicle's mass (kg).
fn total_mass(model: &ThreeDModel) -> f64 {
    model.body_mass_kg + model.linkage.as_ref().unwrap().parts_mass_kg()
}

/// The LM at rest on the Moon: each pad carries a quarter of its weight,
/// the primary what the piston's balance along it says, and the two
/// secondaries what the cylinder's moment balance about its upper fitting
/// needs (a 2 x 2 solve across the primary), each within 1%.
#[test]
fn the_lm_at_rest_holds_its_truss_statics() {
    let v = Vehicle::load("lm").unwrap();
    let GearSpec::Cantilever(c) = v.gear.clone().unwrap() else {
        panic!("the LM's gear is a cantilever")
    };
    let g = 1.62;
    let (model, f) = at_rest(v, g, 8.0);
    let weight = total_mass(&model) * g;
    let pad = weight / 4.0;
    let up = Vector::Z;
    let m_piston = c.piston_mass_kg + c.pad.mass_kg;
    let m_cylinder = c.cylinder_mass_kg + c.secondary_mass_kg;
    for i in 0..4 {
        let n = f.legs[i].ground_normal_n;
        assert!(rel(n, pad) < 0.01, "leg {i}: pad {n} N vs {pad} N");
        let primary = member(&f, i, Member::Primary);
        let [upper, joint] = primary.ends;
        let a = (joint - upper).normalize();
        // Along the primary: the strut's push on the piston (+F a), the
        // ground's, the piston's weight; the prismatic joint takes none.
        let want = -(up * pad).dot(a) + m_piston * g * up.dot(a);
        let got = primary.force.axial_n();
        assert!(
            rel(got, want) < 0.01,
            "leg {i} primary: {got} N vs {want} N"
        );
        eprintln!("leg {i}: pad {n:.1} N of {pad:.1}; primary {got:.1} N of {want:.1}");
        // About the upper fitting, the cylinder and piston as one: the
        // pad's push and the piston's weight at the joint, the cylinder's
        // weight at its centre (the collar's share there), the
        // secondaries at the collar; the ball joint takes no moment.
        let sa = member(&f, i, Member::Secondary(0));
        let sb = member(&f, i, Member::Secondary(1));
        let collar = sa.ends[1];
        let centre = ((upper + collar) * 0.5 * c.cylinder_mass_kg + collar * c.secondary_mass_kg)
            / m_cylinder;
        let load = (joint - upper).cross(up * (pad - m_piston * g))
            + (centre - upper).cross(-up * (m_cylinder * g));
        // A secondary pushing its ends apart pushes the collar along its
        // line from the stage fitting.
        let arm = |s: &MemberFrame| (collar - upper).cross((s.ends[1] - s.ends[0]).normalize());
        let (x, y) = (arm(&sa), arm(&sb));
        // x Sa + y Sb = -load, least squares across the primary.
        let (xx, xy, yy) = (x.dot(x), x.dot(y), y.dot(y));
        let (bx, by) = (-load.dot(x), -load.dot(y));
        let det = xx * yy - xy * xy;
        let want_a = (bx * yy - by * xy) / det;
        let want_b = (xx * by - xy * bx) / det;
        for (s, want) in [(sa, want_a), (sb, want_b)] {
            let got = s.force.axial_n();
            eprintln!("leg {i} {:?}: {got:.1} N of {want:.1}", s.member);
            assert!(
                (got - want).abs() < 0.01 * want.abs().max(1.0),
                "leg {i} {:?}: {got} N vs {want} N",
                s.member
            );
        }
        // What the secondaries carry is no small part of the leg's load.
        assert!(want_a.abs() > 0.1 * pad, "{want_a} N");
    }
}

/// RETALT1 at rest on Earth: each pad carries a quarter of its weight and
/// each strut what the leg's moment balance about its hinge needs, within
/// 1%.
#[test]
fn the_tripod_at_rest_holds_its_leg_statics() {
    let v = Vehicle::load("retalt1").unwrap();
    let GearSpec::InvertedTripod(t) = v.gear.clone().unwrap() else {
        panic!("RETALT1's gear is an inverted tripod")
    };
    let g = 9.81;
    let (model, f) = at_rest(v, g, 25.0);
    let weight = total_mass(&model) * g;
    let pad = weight / 4.0;
    let linkage = model.linkage.as_ref().unwrap();
    for i in 0..4 {
        let n = f.legs[i].ground_normal_n;
        assert!(rel(n, pad) < 0.01, "leg {i}: pad {n} N vs {pad} N");
        let strut = member(&f, i, Member::Strut);
        let [upper, on_leg] = strut.ends;
        let e = (on_leg - upper).normalize();
        let hinge = f.pose.transform_point(linkage.legs[i].top());
        let axis = f.pose.rotation
            * match linkage.legs[i] {
                touchdown::model::three_d::linkage::LinkageLeg::Tripod { hinge_axis, .. } => {
                    hinge_axis
                }
                _ => unreachable!(),
            };
        let joint = f.legs[i].foot;
        let up = Vector::Z;
        let mid = hinge + (joint - hinge) * 0.5;
        let load = (joint - hinge).cross(up * (pad - t.pad.mass_kg * g))
            + (mid - hinge).cross(-up * (t.leg_mass_kg * g));
        let want = -load.dot(axis) / (on_leg - hinge).cross(e).dot(axis);
        let got = strut.force.axial_n();
        assert!(rel(got, want) < 0.01, "leg {i} strut: {got} N vs {want} N");
        eprintln!("leg {i}: pad {n:.1} N of {pad:.1}; strut {got:.1} N of {want:.1}");
    }
}

/// The reduced step's legs are one stroke each: it refuses a mechanism by
/// name and says what to do; so does the series ground.
#[test]
fn the_reduced_step_and_the_series_ground_refuse_a_mechanism() {
    for name in ["lm", "retalt1"] {
        let v = Vehicle::load(name).unwrap();
        let mut s = Scenario::nominal();
        s.sim.engine = EngineKind::Reduced;
        let e = ThreeDModel::resolved(&v, &s).unwrap_err().to_string();
        assert!(e.contains("--engine rapier"), "{e}");
        let mut s = Scenario::nominal();
        s.ground_model = Some(touchdown::description::GroundModel::Series);
        let e = ThreeDModel::resolved(&v, &s).unwrap_err().to_string();
        assert!(e.contains("--ground-model contact or soil"), "{e}");
    }
}

fn lm_lands(scenario: &str, mu: f64) -> touchdown::model::LandingRun {
    let v = Vehicle::load("lm").unwrap();
    let mut s = Scenario::load(scenario).unwrap();
    s.mu = Some(mu);
    let model = ThreeDModel::resolved(&v, &s).unwrap();
    land(&model, &v.damper, DamperKind::Crush).0
}

/// The LM's design cases (3.05 m/s down; 2.13 down with 1.22 across; the
/// same downhill on 6 and 12 deg), at the design's friction bounds 0.4
/// and 1.0, on honeycomb: upright, no strut out of stroke, every primary
/// with more than half its stroke to spare, the books closed.
#[test]
fn the_lm_lands_its_design_cases_upright_with_stroke_to_spare() {
    for scenario in ["LM-V", "LM-VH", "LM-S6", "LM-S12"] {
        for mu in [0.4, 1.0] {
            let run = lm_lands(scenario, mu);
            let case = format!("{scenario} at mu {mu}");
            assert!(run.problems().is_empty(), "{case}: {:?}", run.problems());
            let v = run.vehicle.unwrap();
            assert_eq!(v.outcome.name(), "upright", "{case}");
            assert!(!v.tipped_over, "{case}");
            assert_eq!(run.members.len(), 12, "{case}");
            for m in &run.members {
                assert!(!m.bottomed, "{case}: {:?}", m);
                if m.member == Member::Primary {
                    assert!(m.stroke_left_m > 0.4, "{case}: {:?}", m);
                    // The honeycomb took what it crushed at its load.
                    let crushed = m.crushed_m.unwrap()[0];
                    assert!(m.absorbed_j >= 20.0e3 * crushed * 0.999, "{case}: {:?}", m);
                }
            }
            assert!(v.energy.relative_residual().abs() < 0.01, "{case}");
        }
    }
}

/// Past the design (5 m/s down, 2 across, downhill on 12 deg) the landing
/// is reported for what it is: at mu 1.0 a primary runs out of stroke, and
/// at either friction the descent engine's nozzle meets the ground.
#[test]
fn past_the_design_the_lm_bottoms_and_meets_the_ground() {
    for mu in [0.4, 1.0] {
        let run = lm_lands("LM-PAST", mu);
        let v = run.vehicle.unwrap();
        assert!(v.nozzle_contact_s.is_some(), "mu {mu}: {v:?}");
        assert!(v.min_nozzle_clearance_m.unwrap() < 0.0, "mu {mu}");
    }
    let run = lm_lands("LM-PAST", 1.0);
    assert!(run.members.iter().any(|m| m.bottomed), "{:?}", run.members);
    assert_eq!(run.bottomed_out(), Some(true));
}

/// Apollo 11 (0.52 m/s down, 0.64 across, 4.5 deg): the flown primaries
/// barely stroked; here none strokes 5 cm, against the 3.05 m/s design
/// case's 22 cm.
#[test]
fn apollo_11s_primaries_barely_stroke() {
    let run = lm_lands("AP11", 0.4);
    let design = lm_lands("LM-V", 0.4);
    for (m, d) in run.members.iter().zip(&design.members) {
        if m.member == Member::Primary {
            assert!(m.max_stroke_m < 0.05, "{m:?}");
            assert!(d.max_stroke_m > 0.2, "{d:?}");
        }
    }
    assert_eq!(run.vehicle.unwrap().outcome.name(), "upright");
}

/// The vehicle file's geometry is checked at load: a primary whose stroke
/// would drive the piston through the collar, a tripod's pad above its
/// hinge, an unknown gear kind; each error names the field.
#[test]
fn a_gear_that_does_not_close_is_refused_by_its_field() {
    let origin = touchdown::error::Origin::File("v.toml".into());
    let lm = include_str!("../vehicles/lm.toml");
    let bad = lm.replace("primary_stroke_m = 0.812", "primary_stroke_m = 1.2");
    let e = Vehicle::from_toml(&bad, &origin).unwrap_err().to_string();
    assert!(
        e.contains("gear.primary_stroke_m") && e.contains("collar"),
        "{e}"
    );
    let bad = lm.replace("kind = \"cantilever\"", "kind = \"tripod\"");
    let e = Vehicle::from_toml(&bad, &origin).unwrap_err().to_string();
    assert!(e.contains("inverted-tripod"), "{e}");
    let bad = lm.replace(
        "bearing_friction = 0.15           # 10-20%",
        "bearing_friction = 2.0 #",
    );
    let e = Vehicle::from_toml(&bad, &origin).unwrap_err().to_string();
    assert!(e.contains("gear.secondary.crush.bearing_friction"), "{e}");
    let retalt = include_str!("../vehicles/retalt1.toml");
    let bad = retalt.replace("leg_angle_deg = 33.0", "leg_angle_deg = -5.0");
    let e = Vehicle::from_toml(&bad, &origin).unwrap_err().to_string();
    assert!(
        e.contains("gear.leg_angle_deg") && e.contains("hinge"),
        "{e}"
    );
    let bad = retalt.replace("strut_stroke_m = 0.6", "strut_stroke_m = 8.0");
    let e = Vehicle::from_toml(&bad, &origin).unwrap_err().to_string();
    assert!(e.contains("gear.strut_stroke_m"), "{e}");
}

/// `kind = "strut"` is the gear the booster always had: written out, it
/// lands the same landing to the bit.
#[test]
fn a_strut_gear_named_so_lands_to_the_bit() {
    let origin = touchdown::error::Origin::File("v.toml".into());
    let text =
        include_str!("../vehicles/booster.toml").replace("[gear]", "[gear]\nkind = \"strut\"");
    let named = Vehicle::from_toml(&text, &origin).unwrap();
    let shipped = Vehicle::load("booster").unwrap();
    assert_eq!(named.gear, shipped.gear);
    let mut s = Scenario::nominal();
    s.tilt_deg = 10.0;
    s.sim.duration_s = Some(1.0);
    let a = ThreeDModel::resolved(&named, &s).unwrap();
    let b = ThreeDModel::resolved(&shipped, &s).unwrap();
    let (_, fa) = land(&a, &named.damper, DamperKind::Mr);
    let (_, fb) = land(&b, &shipped.damper, DamperKind::Mr);
    assert!(fa == fb, "the frames differ");
}

/// The LM's dispersed campaign: each row is `land`'s landing of its draw,
/// its secondaries' peak the most any secondary of that landing carried,
/// and the summary spreads it.
#[test]
fn an_lm_campaign_rows_its_secondaries() {
    use touchdown::campaign;
    let c = touchdown::description::Campaign::load("lm-dispersed").unwrap();
    let rows = campaign::run(&c, 0..2, &|_| {}).unwrap();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let (v, s) = c.apply(&c.draw(r.sample));
        let model = ThreeDModel::resolved(&v, &s).unwrap();
        let run = land(&model, &v.damper, r.damper).0;
        let most = run
            .members
            .iter()
            .filter(|m| matches!(m.member, Member::Secondary(_)))
            .map(|m| m.peak_force_n.abs())
            .fold(0.0, f64::max);
        assert_eq!(r.peak_secondary_n, Some(most));
        assert!(most > 0.0);
        assert_eq!(r.peak_spring_n, run.peak_spring_n());
    }
    let summary = campaign::summary::summarise(&rows).unwrap();
    for law in &summary.dampers {
        let spread = law.peak_secondary_n.as_ref().unwrap();
        assert!(spread.max >= spread.mean && spread.mean > 0.0, "{spread:?}");
    }
}

/// A secondary may take a law of the vehicle's in place of its passive
/// damper: `damper = "passive"` is the passive damper of the same c to the
/// bit; an MR secondary switches between its bounds and lands with its
/// books closed; the honeycomb law and two dampers are refused.
#[test]
fn a_secondary_takes_a_law_of_its_own() {
    let lm = include_str!("../vehicles/lm.toml");
    let origin = touchdown::error::Origin::File("v.toml".into());
    let with = |line: &str| {
        let text = lm.replace(
            "[gear.secondary.crush]",
            &format!("[gear.secondary]\n{line}\n\n[gear.secondary.crush]"),
        );
        Vehicle::from_toml(&text, &origin)
    };
    let s = Scenario::load("LM-VH").unwrap();
    let frames = |v: &Vehicle| {
        let model = ThreeDModel::resolved(v, &s).unwrap();
        land(&model, &v.damper, DamperKind::Crush)
    };
    let (_, by_law) = frames(&with("damper = \"passive\"").unwrap());
    let (_, own) = frames(&with("c_ns_per_m = 8000.0").unwrap());
    assert!(
        by_law == own,
        "the passive law and the passive damper differ"
    );
    let (run, mr) = frames(&with("damper = \"mr\"").unwrap());
    assert!(run.problems().is_empty(), "{:?}", run.problems());
    // From the first step on (touchdown's sample holds no force yet).
    let coefficients: Vec<f64> = mr
        .iter()
        .skip(1)
        .flat_map(|f| f.members.iter())
        .filter(|m| matches!(m.member, Member::Secondary(_)))
        .map(|m| m.force.c_ns_per_m)
        .collect();
    let (lo, hi) = coefficients
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &c| (a.min(c), b.max(c)));
    assert_eq!(lo, 500.0, "c_min");
    assert!(hi > 1e5, "{hi}");
    for bad in ["damper = \"crush\"", "damper = \"mr\"\nc_ns_per_m = 100.0"] {
        let e = with(bad).unwrap_err().to_string();
        assert!(e.contains("gear.secondary.damper"), "{e}");
    }
}
