//! The study's validation of its integrator, as measured checks: each has
//! an error, the bound it is held to, and a verdict; and the same for the
//! yielding MR devices' loops.
//!
//! The free-vibration bounds are RK4's own leading error on the leg at the
//! study's 1 ms step (t h^4 |x^(5)| / 120 for the motion, t h^5 wn^6 / 72
//! for the undamped energy) with a margin, plus the rounding of the steps:
//! 1e-11 m and 1e-12 on the study's leg, and scaled to any other leg, so a
//! soft or heavy leg is held to what fourth order promises for it. A check
//! run at a coarser step is held to the same bound, and fails.

use crate::damper::{DamperKind, DamperLaw, Passive, PassiveSettings};
use crate::description::{Scenario, Vehicle};
use crate::error::Error;
use crate::field::{four_figures, number};
use crate::model::one_dof::{Integrator, OneDof, OneDofLanding, State, fastest_rate};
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
/// The step the free-vibration bounds are stated at: the study's (s).
pub const STUDY_DT_S: f64 = 1e-3;
/// The largest rate x step at which RK4's leading error term describes it
/// (the next term is (rate dt)^2 / 6 of it; the study's leg: 5.5e-3 at
/// 1 ms). validate refuses a leg faster than this at the study's step.
pub const RATE_DT_LIMIT: f64 = 0.1;
/// How far a free-vibration error may exceed RK4's leading error term: the
/// next terms, at most 1/600 of it at the rate limit, and the margin the
/// study's 1e-11 m gave its leg (it measures 8.2e-12 m).
const LEADING_MARGIN: f64 = 1.25;
/// The static check's error bound (m), and the fraction of it the landing's
/// transient decays to before the check reads the stroke.
const STATIC_BOUND_M: f64 = 1e-9;
const STATIC_SETTLED: f64 = 1e-3;
/// The most steps the static check lets a leg settle for: 2 10^7 RK4 steps,
/// about a second of work.
const MAX_SETTLE_STEPS: f64 = 2e7;

/// Refuse a leg the checks cannot speak for: one whose fastest rate at the
/// study's step is past [`RATE_DT_LIMIT`] (RK4's leading error, the bounds'
/// scale, no longer describes it), or whose passive damper would not let
/// the landing settle within [`MAX_SETTLE_STEPS`].
pub fn check_leg(vehicle: &Vehicle, scenario: &Scenario) -> Result<(), Error> {
    let landing = OneDofLanding::new(vehicle, scenario);
    let (m, k, k_eff) = (
        vehicle.leg.mass_kg,
        vehicle.leg.stiffness_n_per_m,
        landing.model.stiffness_n_per_m,
    );
    let (_, c_max) = vehicle
        .damper
        .build(DamperKind::Mr, &landing.sizing)
        .bounds();
    let c = vehicle.damper.passive.c_ns_per_m;
    let slower_mr = if vehicle.damper.mr.c_max_ns_per_m.is_some() {
        "a lower --c-max"
    } else {
        "a lower --zeta"
    };
    let (spring, passive) = (
        "a lower --leg-stiffness or a higher --mass",
        "a lower --c-passive",
    );
    for (what, rate, slower) in [
        ("the leg's own spring, sqrt(k / m),", (k / m).sqrt(), spring),
        (
            "the passive damper on the leg's spring",
            fastest_rate(m, k, c),
            passive,
        ),
        (
            "the passive damper on k_eff",
            fastest_rate(m, k_eff, c),
            passive,
        ),
        (
            "the MR c_max on k_eff",
            fastest_rate(m, k_eff, c_max),
            slower_mr,
        ),
    ] {
        if rate * STUDY_DT_S > RATE_DT_LIMIT {
            return Err(Error::Usage(format!(
                "validate holds RK4 to its fourth-order error at the study's 1 ms step, which \
                 describes RK4 while rate x dt <= {RATE_DT_LIMIT} (the study's leg: 5.5e-3); this \
                 leg's rate under {what} is {} /s, rate x dt = {}: validate a leg with a slower \
                 rate ({slower}), or check this one's convergence with `touchdown land --model \
                 1dof --dt`",
                four_figures(rate, f64::round),
                four_figures(rate * STUDY_DT_S, f64::round)
            )));
        }
    }
    // RK4's own stability limit, and the MR device's range.
    landing.check_laws(&vehicle.damper, &[DamperKind::Mr, DamperKind::Passive], &[])?;
    let steps = static_settle_s(vehicle, scenario) / scenario.sim.dt_s;
    if steps > MAX_SETTLE_STEPS {
        let takes = if steps.is_finite() {
            format!("would take {steps:.3e} steps of {} s", scenario.sim.dt_s)
        } else {
            "would never come".into()
        };
        return Err(Error::Usage(format!(
            "the static check lets the landing settle on the passive damper, and at \
             damper.passive.c_ns_per_m (--c-passive) = {} N s/m this leg {takes} to within \
             {} m of rest (the check allows {} steps): give a --c-passive nearer critical \
             damping, 2 sqrt(m k_eff) = {} N s/m",
            number(c),
            number(STATIC_BOUND_M),
            number(MAX_SETTLE_STEPS),
            four_figures(2.0 * (m * k_eff).sqrt(), f64::round),
        )));
    }
    Ok(())
}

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

/// The rounding a free-vibration run may gather: one unit of the last
/// place per step, of `scale`.
fn rounding(model: &OneDof, scale: f64) -> f64 {
    model.steps as f64 * f64::EPSILON * scale
}

/// The bound on a free vibration's stroke error: RK4's leading global
/// error at the study's step, t h^4 x^(5)(t) / 120 at its largest over the
/// run, with the margin, plus the steps' rounding. `exact` gives the
/// motion's (x, v) at t; its fifth derivative follows from the equation of
/// motion, x'' = -(c x' + k x) / m.
fn motion_bound(model: &OneDof, c: f64, trace: &Trace, exact: impl Fn(f64) -> (f64, f64)) -> f64 {
    let (m, k) = (model.mass_kg, model.stiffness_n_per_m);
    let fifth = |t: f64| {
        let (mut a, mut b) = exact(t);
        for _ in 0..4 {
            (a, b) = (b, -(c * b + k * a) / m);
        }
        b
    };
    let leading = trace
        .samples
        .iter()
        .map(|s| s.t_s * fifth(s.t_s).abs())
        .fold(0.0, f64::max)
        * STUDY_DT_S.powi(4)
        / 120.0;
    LEADING_MARGIN * leading + rounding(model, FREE_VIBRATION_X0_M)
}

/// Undamped free vibration against x0 cos(wn t).
pub fn undamped(vehicle: &Vehicle, dt: f64) -> Check {
    let (model, trace) = free_vibration(vehicle, 0.0, dt);
    let wn = (model.stiffness_n_per_m / model.mass_kg).sqrt();
    let x0 = FREE_VIBRATION_X0_M;
    let error = max_error(&trace, |t| x0 * (wn * t).cos());
    let bound = motion_bound(&model, 0.0, &trace, |t| {
        (x0 * (wn * t).cos(), -x0 * wn * (wn * t).sin())
    });
    Check::new("undamped", "x(t) vs x0 cos(wn t), 2 s", error, bound, "m")
}

/// Energy of the undamped oscillator, relative to its initial value. RK4
/// shrinks the orbit by (wn h)^6 / 144 a step: the energy by t h^5 wn^6 / 72.
pub fn energy(vehicle: &Vehicle, dt: f64) -> Check {
    let (model, trace) = free_vibration(vehicle, 0.0, dt);
    let (m, k) = (model.mass_kg, model.stiffness_n_per_m);
    let e = |x: f64, v: f64| 0.5 * m * v * v + 0.5 * k * x * x;
    let e0 = e(FREE_VIBRATION_X0_M, 0.0);
    let error = trace
        .samples
        .iter()
        .map(|s| ((e(s.stroke_m, s.stroke_rate_mps) - e0) / e0).abs())
        .fold(0.0, f64::max);
    let wn = (k / m).sqrt();
    let leading = FREE_VIBRATION_S * STUDY_DT_S.powi(5) * wn.powi(6) / 72.0;
    Check::new(
        "energy",
        "undamped energy drift, 2 s",
        error,
        LEADING_MARGIN * leading + rounding(&model, 1.0),
        "relative",
    )
}

/// Damped free vibration (the passive c) against the exact motion: the
/// closed form while underdamped; at or past critical damping, where the
/// closed forms lose digits near zeta = 1, e^(A t) x0 (nalgebra's matrix
/// exponential).
pub fn underdamped(vehicle: &Vehicle, dt: f64) -> Check {
    let c = vehicle.damper.passive.c_ns_per_m;
    let (model, trace) = free_vibration(vehicle, c, dt);
    let (m, k) = (model.mass_kg, model.stiffness_n_per_m);
    let x0 = FREE_VIBRATION_X0_M;
    if c < 2.0 * (m * k).sqrt() {
        let exact = underdamped_motion(m, k, c, x0);
        let error = max_error(&trace, |t| exact(t).0);
        let bound = motion_bound(&model, c, &trace, exact);
        Check::new(
            "underdamped",
            "x(t) vs x0 e^(-zeta wn t)(cos wd t + ...), 2 s",
            error,
            bound,
            "m",
        )
    } else {
        let exact = exponential_motion(m, k, c, x0);
        let error = max_error(&trace, |t| exact(t).0);
        let bound = motion_bound(&model, c, &trace, exact);
        Check::new(
            "overdamped",
            "x(t) vs e^(A t) x0 at zeta >= 1, 2 s",
            error,
            bound,
            "m",
        )
    }
}

/// The underdamped leg's (x, v) from (x0, 0), in closed form.
fn underdamped_motion(m: f64, k: f64, c: f64, x0: f64) -> impl Fn(f64) -> (f64, f64) {
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (m * k).sqrt());
    let (sigma, wd) = (zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
    move |t| {
        let (cos, sin, decay) = ((wd * t).cos(), (wd * t).sin(), (-sigma * t).exp());
        (
            x0 * decay * (cos + sigma / wd * sin),
            -x0 * wn * wn / wd * decay * sin,
        )
    }
}

/// Any damped leg's (x, v) from (x0, 0): e^(A t) (x0, 0), A the equation
/// of motion's matrix.
fn exponential_motion(m: f64, k: f64, c: f64, x0: f64) -> impl Fn(f64) -> (f64, f64) {
    let a = nalgebra::Matrix2::new(0.0, 1.0, -k / m, -c / m);
    move |t| {
        let s = (a * t).exp() * nalgebra::Vector2::new(x0, 0.0);
        (s.x, s.y)
    }
}

/// How long the static check lets the landing settle (s): 40 s, or longer
/// when the passive damper's slowest mode needs it to bring the landing's
/// transient (its stroke scale, v0 / wn plus the static stroke) down to
/// a thousandth of the bound, after a bounce's flight.
fn static_settle_s(vehicle: &Vehicle, scenario: &Scenario) -> f64 {
    let landing = OneDofLanding::new(vehicle, scenario);
    let (m, k) = (landing.model.mass_kg, landing.model.stiffness_n_per_m);
    let c = vehicle.damper.passive.c_ns_per_m;
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (m * k).sqrt());
    let slowest = if zeta < 1.0 {
        zeta * wn
    } else {
        wn / (zeta + (zeta * zeta - 1.0).sqrt())
    };
    let v0 = landing.initial.v.abs();
    let transient = v0 / wn + landing.model.static_stroke_m();
    let flight = 2.0 * v0 / landing.model.gravity;
    let decay = (transient / (STATIC_SETTLED * STATIC_BOUND_M)).ln() / slowest;
    (flight + decay).max(STATIC_SETTLE_S)
}

/// The nominal landing, left to settle on the passive damper, comes to rest
/// at m g / k_eff.
pub fn static_equilibrium(vehicle: &Vehicle, scenario: &Scenario) -> Check {
    let mut s = scenario.clone();
    s.sim.duration_s = Some(static_settle_s(vehicle, scenario));
    let landing = OneDofLanding::new(vehicle, &s);
    let mut law = vehicle.damper.build(DamperKind::Passive, &landing.sizing);
    let end = landing.model.run(
        &mut law,
        landing.initial,
        &mut crate::model::one_dof::NoObserver,
    );
    let settled = landing.model.static_stroke_m();
    let error = (end.x - settled).abs();
    // 1e-9 m, or the steps' rounding at the scale of the stroke where that
    // is more (a 100 N/m leg settles 490 m down over 5 10^6 steps: 7e-9).
    let rounding = landing.model.steps as f64 * f64::EPSILON * settled.abs();
    Check::new(
        "static",
        "settled x vs m g / k_eff, 40 s passive (more if it needs)",
        error,
        STATIC_BOUND_M.max(rounding),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The matrix exponential the overdamped check trusts agrees with the
    /// closed form where both hold, to rounding: the study's leg at zeta
    /// 0.1, 0.5 and 0.99, over the check's 2 s.
    #[test]
    fn the_exponential_is_the_closed_form_where_both_hold() {
        let (m, k, x0) = (5000.0, 150e3, FREE_VIBRATION_X0_M);
        let critical = 2.0 * f64::sqrt(m * k);
        for zeta in [0.1, 0.5, 0.99] {
            let (closed, exp) = (
                underdamped_motion(m, k, zeta * critical, x0),
                exponential_motion(m, k, zeta * critical, x0),
            );
            for i in 0..=200 {
                let t = i as f64 * 0.01;
                let ((x, v), (xe, ve)) = (closed(t), exp(t));
                assert!((x - xe).abs() < 1e-14, "zeta {zeta}, t {t}: {x} vs {xe}");
                assert!((v - ve).abs() < 1e-13, "zeta {zeta}, t {t}: {v} vs {ve}");
            }
        }
    }

    /// Past critical damping it meets x0 (r1 e^(r2 t) - r2 e^(r1 t)) /
    /// (r1 - r2), the roots far apart (zeta 3).
    #[test]
    fn the_exponential_is_the_overdamped_closed_form() {
        let (m, k, x0) = (5000.0, 150e3, 0.1);
        let c = 3.0 * 2.0 * f64::sqrt(m * k);
        let q = ((c / m).powi(2) - 4.0 * k / m).sqrt();
        let (r1, r2) = ((-c / m + q) / 2.0, (-c / m - q) / 2.0);
        let exp = exponential_motion(m, k, c, x0);
        for i in 0..=200 {
            let t = i as f64 * 0.01;
            let x = x0 * (r1 * (r2 * t).exp() - r2 * (r1 * t).exp()) / (r1 - r2);
            assert!((exp(t).0 - x).abs() < 1e-14, "t {t}: {} vs {x}", exp(t).0);
        }
    }
}
