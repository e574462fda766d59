//! The study's validation of its integrator, as measured checks: each has
//! an error, the bound the study holds it to, and a verdict; and the same
//! for the yielding MR devices' loops.

use crate::damper::{DamperKind, DamperLaw, Passive, PassiveSettings};
use crate::description::{Scenario, Vehicle};
use crate::model::one_dof::{Integrator, OneDof, OneDofLanding, State};
use crate::trace::Trace;
use serde::Serialize;

/// Initial displacement of the free-vibration checks (m): the scale of a
/// landing stroke.
pub const FREE_VIBRATION_X0_M: f64 = 0.1;
/// How long the free-vibration checks run (s).
pub const FREE_VIBRATION_S: f64 = 2.0;
/// How long the static check lets the nominal landing settle (s).
pub const STATIC_SETTLE_S: f64 = 40.0;
/// The time steps of the convergence check (s), finest last.
pub const CONVERGENCE_DTS: [f64; 4] = [2e-3, 1e-3, 0.5e-3, 0.25e-3];

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    pub name: &'static str,
    /// What is compared with what.
    pub what: &'static str,
    pub error: f64,
    pub bound: f64,
    pub unit: &'static str,
    pub pass: bool,
}

impl Check {
    fn new(
        name: &'static str,
        what: &'static str,
        error: f64,
        bound: f64,
        unit: &'static str,
    ) -> Self {
        Check {
            name,
            what,
            error,
            bound,
            unit,
            // NaN fails.
            pass: error <= bound,
        }
    }
}

/// The leg of `vehicle` swinging freely about x = 0: no gravity, no
/// contact clamp, rigid ground.
fn free_vibration(vehicle: &Vehicle, c: f64, dt: f64) -> (OneDof, Trace) {
    let model = OneDof {
        mass_kg: vehicle.leg.mass_kg,
        stiffness_n_per_m: vehicle.leg.stiffness_n_per_m,
        gravity: 0.0,
        contact_clamp: false,
        dt_s: dt,
        steps: (FREE_VIBRATION_S / dt).round() as usize,
        integrator: Integrator::Stages,
    };
    let mut law = Passive::new(&PassiveSettings { c_ns_per_m: c });
    let mut trace = Trace::with_capacity(model.steps + 1);
    let x0 = State {
        x: FREE_VIBRATION_X0_M,
        v: 0.0,
    };
    model.run(&mut law, x0, &mut trace);
    (model, trace)
}

fn max_error(trace: &Trace, exact: impl Fn(f64) -> f64) -> f64 {
    trace
        .samples
        .iter()
        .map(|s| (s.stroke_m - exact(s.t_s)).abs())
        .fold(0.0, f64::max)
}

/// Undamped free vibration against x0 cos(wn t).
pub fn undamped(vehicle: &Vehicle, dt: f64) -> Check {
    let (model, trace) = free_vibration(vehicle, 0.0, dt);
    let wn = (model.stiffness_n_per_m / model.mass_kg).sqrt();
    let error = max_error(&trace, |t| FREE_VIBRATION_X0_M * (wn * t).cos());
    Check::new("undamped", "x(t) vs x0 cos(wn t), 2 s", error, 1e-11, "m")
}

/// Energy of the undamped oscillator, relative to its initial value.
pub fn energy(vehicle: &Vehicle, dt: f64) -> Check {
    let (model, trace) = free_vibration(vehicle, 0.0, dt);
    let e = |x: f64, v: f64| 0.5 * model.mass_kg * v * v + 0.5 * model.stiffness_n_per_m * x * x;
    let e0 = e(FREE_VIBRATION_X0_M, 0.0);
    let error = trace
        .samples
        .iter()
        .map(|s| ((e(s.stroke_m, s.stroke_rate_mps) - e0) / e0).abs())
        .fold(0.0, f64::max);
    Check::new(
        "energy",
        "undamped energy drift, 2 s",
        error,
        1e-12,
        "relative",
    )
}

/// Underdamped free vibration (the passive c) against the closed form.
pub fn underdamped(vehicle: &Vehicle, dt: f64) -> Check {
    let c = vehicle.damper.passive.c_ns_per_m;
    let (model, trace) = free_vibration(vehicle, c, dt);
    let (m, k) = (model.mass_kg, model.stiffness_n_per_m);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (m * k).sqrt());
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let exact = |t: f64| {
        FREE_VIBRATION_X0_M
            * (-zeta * wn * t).exp()
            * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin())
    };
    let error = if zeta < 1.0 {
        max_error(&trace, exact)
    } else {
        f64::NAN
    };
    Check::new(
        "underdamped",
        "x(t) vs x0 e^(-zeta wn t)(cos wd t + ...), 2 s",
        error,
        1e-11,
        "m",
    )
}

/// The nominal landing, left to settle on the passive damper, comes to rest
/// at m g / k_eff.
pub fn static_equilibrium(vehicle: &Vehicle, scenario: &Scenario) -> Check {
    let mut s = scenario.clone();
    s.sim.duration_s = Some(STATIC_SETTLE_S);
    let landing = OneDofLanding::new(vehicle, &s);
    let mut law = vehicle.damper.build(DamperKind::Passive, &landing.sizing);
    let end = landing.model.run(
        &mut law,
        landing.initial,
        &mut crate::model::one_dof::NoObserver,
    );
    let error = (end.x - landing.model.static_stroke_m()).abs();
    Check::new(
        "static",
        "settled x vs m g / k_eff, 40 s passive",
        error,
        1e-9,
        "m",
    )
}

/// Peak spring and total force of both laws at dt = 2, 1, 0.5 ms against
/// 0.25 ms: the largest relative difference.
pub fn convergence(vehicle: &Vehicle, scenario: &Scenario) -> Check {
    let peaks = |dt: f64| {
        let mut s = scenario.clone();
        s.sim.dt_s = dt;
        let landing = OneDofLanding::new(vehicle, &s);
        [DamperKind::Mr, DamperKind::Passive].map(|kind| {
            let run = landing.run(&vehicle.damper, kind);
            [run.peak_spring_n(), run.peak_total_n(), run.max_stroke_m()]
        })
    };
    let finest = peaks(CONVERGENCE_DTS[3]);
    let mut error: f64 = 0.0;
    for &dt in &CONVERGENCE_DTS[..3] {
        for (law, fine) in peaks(dt).iter().zip(&finest) {
            for (p, f) in law.iter().zip(fine) {
                error = error.max(((p - f) / f).abs());
            }
        }
    }
    Check::new(
        "convergence",
        "peaks at dt 2/1/0.5 ms vs 0.25 ms",
        error,
        5e-3,
        "relative",
    )
}

/// The Bouc-Wen device of the vehicle's MR damper, field on, under a
/// 10 cm, 2 Hz stroke: its loop's work against Bingham's rectangle plus the
/// viscous ellipse, 4 f_y X + pi c0 omega X^2; its rounded corners bound
/// the gap to 3 z_y / X.
pub fn bouc_wen_loop(vehicle: &Vehicle, scenario: &Scenario) -> Check {
    use crate::damper::device::{DeviceKind, DeviceSettings};
    let (x_amp, hz) = (0.1, 2.0);
    let landing = OneDofLanding::new(vehicle, scenario);
    let (c_min, c_max) = vehicle
        .damper
        .build(DamperKind::Mr, &landing.sizing)
        .bounds();
    let settings = DeviceSettings {
        model: DeviceKind::BoucWen,
        ..vehicle.damper.device.clone()
    };
    let device = settings.build(c_min, c_max);
    let cycle = crate::study::loops::sinusoid("", &device, c_max, x_amp, hz, Default::default());
    let f_y = (c_max - c_min) * settings.v_ref_mps;
    let omega = 2.0 * std::f64::consts::PI * hz;
    let want = 4.0 * f_y * x_amp + std::f64::consts::PI * c_min * omega * x_amp * x_amp;
    Check::new(
        "bouc-wen",
        "loop's work vs rectangle + ellipse, 10 cm at 2 Hz",
        (cycle.dissipated_j / want - 1.0).abs(),
        3.0 * settings.bouc_wen_yield_stroke_m / x_amp,
        "relative",
    )
}

/// Spencer et al. (1997)'s prototype at their test stroke and 2.25 V: its
/// loop's work against the rectangle of its saturated yield force plus the
/// ellipse of its post-yield dashpot (the corners and k0 within 1%).
pub fn spencer_loop() -> Check {
    use crate::damper::device::{Spencer, spencer_1997 as p};
    let spencer = Spencer::prototype(0.0, 1.0);
    let cycle = crate::study::loops::spencer_test_at(p::V_MAX);
    let (c0, c1) = (spencer.c0.at(1.0), spencer.c1.at(1.0));
    let f_y = c1 / (c0 + c1) * spencer.alpha.at(1.0) * spencer.z_saturated();
    let (x_amp, omega) = (p::TEST_AMPLITUDE_M, 2.0 * std::f64::consts::PI * p::TEST_HZ);
    let want =
        4.0 * f_y * x_amp + std::f64::consts::PI * c0 * c1 / (c0 + c1) * omega * x_amp * x_amp;
    Check::new(
        "spencer",
        "1997 prototype's loop work vs rectangle + ellipse, 2.25 V",
        (cycle.dissipated_j / want - 1.0).abs(),
        1e-2,
        "relative",
    )
}

/// Spencer's published model against a measured record of its damper: its
/// normalised RMS error must beat a Bingham damper fitted to the record.
pub fn spencer_measured() -> Check {
    use crate::study::measured as m;
    let record = m::dyke_1996();
    Check::new(
        "measured",
        "Spencer vs Dyke's measured force, bound: a Bingham fit's",
        m::normalised_error(&record, &m::spencer_prediction(&record)),
        m::normalised_error(&record, &m::bingham_fit(&record)),
        "nRMS",
    )
}

/// All checks, at the study's 1 ms step, on the nominal scenario.
pub fn validate(vehicle: &Vehicle, scenario: &Scenario) -> Vec<Check> {
    let dt = scenario.sim.dt_s;
    vec![
        undamped(vehicle, dt),
        energy(vehicle, dt),
        underdamped(vehicle, dt),
        static_equilibrium(vehicle, scenario),
        convergence(vehicle, scenario),
        bouc_wen_loop(vehicle, scenario),
        spencer_loop(),
        spencer_measured(),
    ]
}
