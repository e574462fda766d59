//! Landing off Earth: the scenario's gravity in both models, the laws and
//! the books, against statics and the study's own Earth figures.

mod common;

use common::rel;
use touchdown::damper::DamperKind;
use touchdown::description::scenario::{NAMED_GRAVITY, parse_gravity};
use touchdown::description::{EngineKind, GroundModel, Scenario, Vehicle};
use touchdown::error::Origin;
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::{ThreeDModel, land};
use touchdown::trace::Trace;

fn at(g: f64, mut s: Scenario) -> Scenario {
    s.gravity_m_per_s2 = Some(g);
    s
}

/// The 1-DOF leg settles at its static stroke m g / k_eff for the
/// scenario's gravity, to 0.1%: the Moon's sag is 1.62 / 9.81 of Earth's.
#[test]
fn the_one_dof_leg_sags_by_its_weight_where_it_lands() {
    let v = Vehicle::study_leg();
    for (name, g) in NAMED_GRAVITY {
        let mut s = at(g, Scenario::nominal());
        s.sim.duration_s = Some(10.0);
        let landing = OneDofLanding::new(&v, &s);
        let mut trace = Trace::default();
        landing.run_observed(&v.damper, DamperKind::Passive, &mut trace);
        let rest = trace.samples.last().unwrap().stroke_m;
        let want = v.leg.mass_kg * g / landing.model.stiffness_n_per_m;
        assert!(
            rel(rest, want) < 1e-3,
            "{name}: {rest} m vs m g / k = {want} m"
        );
    }
}

/// Settled on the Moon and on Mars, each of the booster's legs carries its
/// share M g / N of the body's lunar or Martian weight, on both engines,
/// and the energy books close with gravity's work in them.
#[test]
fn settled_legs_carry_the_local_weight() {
    let v = Vehicle::load("booster").unwrap();
    for engine in EngineKind::ALL {
        for g in [1.62, 3.71] {
            let mut s = at(g, Scenario::nominal());
            s.sim.engine = engine;
            s.sim.duration_s = Some(10.0);
            let model = ThreeDModel::new(&v, &s, GroundModel::Contact, v.ground.mu()).unwrap();
            let (run, frames) = land(&model, &v.damper, DamperKind::Passive);
            assert!(
                run.problems().is_empty(),
                "{engine} g {g}: {:?}",
                run.problems()
            );
            let share = model.body_mass_kg * g / model.legs() as f64;
            for (i, l) in frames.last().unwrap().legs.iter().enumerate() {
                let carried = l.ground_normal_n - model.foot_mass_kg * g;
                assert!(
                    rel(carried, share) < 5e-3,
                    "{engine} g {g}, leg {i}: {carried} N vs M g / N = {share} N"
                );
            }
        }
    }
}

/// The peak-minimising law's flat top F* is the optimum under the local
/// weight: a force target just above it holds on the Moon, just below it
/// does not, as on Earth (tests/laws.rs).
#[test]
fn the_flat_top_bound_holds_on_the_moon() {
    use touchdown::damper::PeakMinSettings;
    let v = Vehicle::study_leg();
    for s in Scenario::study_scenarios() {
        let landing = OneDofLanding::new(&v, &at(1.62, s.clone()));
        let f_star = PeakMinSettings::default().flat_top(
            landing.model.mass_kg,
            1.62,
            landing.model.stiffness_n_per_m,
            0.0,
            landing.initial.v,
        );
        for ratio in [0.97, 1.01] {
            let mut d = v.damper.clone();
            d.force_limit.target_n = ratio * f_star;
            let run = landing.run(&d, DamperKind::ForceLimit);
            let held = run.force_limit.unwrap().infeasible_steps == 0;
            assert_eq!(held, ratio > 1.0, "{} at {ratio} F* = {f_star}", s.id);
        }
    }
}

/// The study's Table 2 is Earth's: a scenario without gravity lands
/// exactly as one that names 9.81 or `earth`.
#[test]
fn earth_is_the_default_to_the_bit() {
    let v = Vehicle::study_leg();
    let s = Scenario::load("S4").unwrap();
    let plain = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::Mr);
    let named = OneDofLanding::new(&v, &at(parse_gravity("earth").unwrap(), s))
        .run(&v.damper, DamperKind::Mr);
    assert_eq!(
        plain.peak_total_n().to_bits(),
        named.peak_total_n().to_bits()
    );
    assert_eq!(
        plain.max_stroke_m().to_bits(),
        named.max_stroke_m().to_bits()
    );
}

fn scenario_with(gravity: &str) -> Result<Scenario, String> {
    let text = format!("id = \"G\"\nvelocity_mps = 2.0\nsurface = \"hard\"\n{gravity}\n");
    Scenario::from_toml(&text, &Origin::File("g.toml".into())).map_err(|e| e.to_string())
}

/// A scenario file gives gravity as a number or a body's name; anything
/// else is refused naming the key and what it takes.
#[test]
fn gravity_is_a_number_or_a_name() {
    let g = |text: &str| scenario_with(text).map(|s| s.gravity_m_per_s2());
    assert_eq!(g("gravity_m_per_s2 = \"moon\""), Ok(1.62));
    assert_eq!(g("gravity_m_per_s2 = \"Mars\""), Ok(3.71));
    assert_eq!(g("gravity_m_per_s2 = 2"), Ok(2.0));
    assert_eq!(g(""), Ok(9.81));
    let pluto = g("gravity_m_per_s2 = \"pluto\"").unwrap_err();
    assert!(
        pluto.contains("gravity_m_per_s2") && pluto.contains("moon (1.62)"),
        "{pluto}"
    );
    let zero = g("gravity_m_per_s2 = 0.0").unwrap_err();
    assert!(
        zero.contains("gravity_m_per_s2") && zero.contains("0 < gravity_m_per_s2 <= 100"),
        "{zero}"
    );
}
