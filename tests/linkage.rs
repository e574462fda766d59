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
        assert!(rel(got, want) < 0.01, "leg {i} primary: {got} N vs {want} N");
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
