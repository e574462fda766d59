//! The MR damper devices: the yielding ones (Bingham, Bouc-Wen, Spencer
//! et al. 1997) reduce to the viscous damper where they must, create no
//! energy, converge in dt, dissipate what their closed forms say, and
//! Spencer's published model predicts a measured record of its damper.

mod common;

use common::rel;
use touchdown::damper::DamperKind;
use touchdown::description::{Scenario, Vehicle};
use touchdown::model::one_dof::OneDofLanding;
use touchdown::trace::LegSample;

fn on_device(device: touchdown::damper::DeviceKind) -> Vehicle {
    let mut v = Vehicle::study_leg();
    v.damper.device.model = device;
    v
}

/// With no field range (c_max = c_min) the yield force f_y = (c_max -
/// c_min) v_ref is zero, and both yielding devices are the viscous damper
/// c_min s', stepped stage by stage: Bingham gives the same landing to the
/// bit; Bouc-Wen, whose hysteretic state takes substeps of its own, to
/// rounding.
#[test]
fn yielding_devices_without_yield_are_viscous() {
    use touchdown::damper::DeviceKind;
    use touchdown::model::one_dof::Integrator;
    for device in [DeviceKind::Bingham, DeviceKind::BoucWen] {
        for s in Scenario::study_scenarios() {
            let mut v = on_device(device);
            v.damper.mr.c_max_ns_per_m = Some(v.damper.mr.c_min_ns_per_m);
            let yielding = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::Mr);
            let mut viscous = v.damper.clone();
            viscous.passive.c_ns_per_m = v.damper.mr.c_min_ns_per_m;
            let mut stages = OneDofLanding::new(&v, &s);
            stages.model.integrator = Integrator::Stages;
            let reference = stages.run(&viscous, DamperKind::Passive);
            if device == DeviceKind::Bingham {
                assert_eq!(yielding.legs, reference.legs, "{device:?} {}", s.id);
            } else {
                let (a, b) = (&yielding.legs[0], &reference.legs[0]);
                assert!(rel(a.peak_spring_n, b.peak_spring_n) < 1e-9, "{}", s.id);
                assert!(rel(a.peak_total_n, b.peak_total_n) < 1e-9, "{}", s.id);
                assert!(rel(a.max_stroke_m, b.max_stroke_m) < 1e-9, "{}", s.id);
            }
        }
    }
}

/// Under a sinusoidal stroke of amplitude X >> z_y the Bouc-Wen loop is
/// Bingham's rectangle with rounded corners: it dissipates per cycle
/// 4 u f_y X + pi c0 omega X^2 (the rectangle and the viscous ellipse) to
/// within the corners' share, a few z_y / X; and always a positive amount.
#[test]
fn bouc_wen_loop_dissipates_like_a_rounded_bingham_rectangle() {
    use touchdown::damper::{Device, DeviceSettings};
    let settings = DeviceSettings {
        model: touchdown::damper::DeviceKind::BoucWen,
        ..Default::default()
    };
    let (c_min, c_max) = (500.0, 42_723.0);
    let device = settings.build(c_min, c_max);
    let Device::BoucWen(w) = device else { panic!() };
    let f_y = (c_max - c_min) * settings.v_ref_mps;
    for (u, x_amp) in [(1.0, 0.1), (0.5, 0.1), (1.0, 0.05), (0.0, 0.1)] {
        let c = c_min + u * (c_max - c_min);
        let omega = 2.0 * std::f64::consts::PI * 2.0; // 2 Hz
        let cycle =
            touchdown::study::loops::sinusoid("", &device, c, x_amp, 2.0, Default::default());
        let work_last_cycle = cycle.dissipated_j;
        let rectangle = 4.0 * u * f_y * x_amp;
        let ellipse = std::f64::consts::PI * w.c0 * omega * x_amp * x_amp;
        let want = rectangle + ellipse;
        assert!(work_last_cycle > 0.0);
        let corners = 3.0 * w.z_y / x_amp;
        assert!(
            (work_last_cycle / want - 1.0).abs() < corners.max(1e-3),
            "u {u}, X {x_amp}: {work_last_cycle} J per cycle vs {want} J"
        );
    }
}

/// Neither yielding device creates energy in a free landing: the leg ends
/// with less energy than it landed with, and the damper's work is positive
/// at every step's end (summed so far).
#[test]
fn yielding_devices_do_not_create_energy() {
    use touchdown::damper::DeviceKind;
    use touchdown::trace::Trace;
    for device in DeviceKind::YIELDING {
        let v = on_device(device);
        for s in Scenario::study_scenarios() {
            let landing = OneDofLanding::new(&v, &s);
            let (m, k, g) = (
                landing.model.mass_kg,
                landing.model.stiffness_n_per_m,
                landing.model.gravity,
            );
            for kind in DamperKind::ON_SPRING {
                let (_, trace): (_, Trace) = landing.run_traced(&v.damper, kind);
                let energy = |x: f64, rate: f64| {
                    0.5 * m * rate * rate - m * g * x + if x > 0.0 { 0.5 * k * x * x } else { 0.0 }
                };
                let (first, last) = (&trace.samples[0], trace.samples.last().unwrap());
                let (e0, e1) = (
                    energy(first.stroke_m, first.stroke_rate_mps),
                    energy(last.stroke_m, last.stroke_rate_mps),
                );
                assert!(e1 < e0, "{device:?} {kind:?} {}: {e0} -> {e1} J", s.id);
                let mut work = 0.0;
                for w in trace.samples.windows(2) {
                    let damper = |p: &LegSample| p.total_n - p.spring_n;
                    let dx = w[1].stroke_m - w[0].stroke_m;
                    work += 0.5 * (damper(&w[0]) + damper(&w[1])) * dx;
                    assert!(work > -1.0, "{device:?} {kind:?} {}: work {work} J", s.id);
                }
            }
        }
    }
}

/// The yielding devices' landings converge: halving dt moves every peak of
/// every MR law by less than 0.5%, S1..S9.
#[test]
fn yielding_devices_converge_in_dt() {
    use touchdown::damper::DeviceKind;
    for device in DeviceKind::YIELDING {
        let v = on_device(device);
        for s in Scenario::study_scenarios() {
            let mut fine = s.clone();
            fine.sim.dt_s = s.sim.dt_s / 2.0;
            for kind in [DamperKind::Mr, DamperKind::SkyhookContinuous] {
                let a = OneDofLanding::new(&v, &s).run(&v.damper, kind);
                let b = OneDofLanding::new(&v, &fine).run(&v.damper, kind);
                for (x, y) in [
                    (a.peak_spring_n(), b.peak_spring_n()),
                    (a.peak_total_n(), b.peak_total_n()),
                    (a.max_stroke_m(), b.max_stroke_m()),
                ] {
                    assert!(rel(x, y) < 5e-3, "{device:?} {kind:?} {}: {x} vs {y}", s.id);
                }
            }
        }
    }
}

/// Spencer et al. (1997)'s prototype, with their parameters, under their
/// test stroke (2.5 Hz, 1.5 cm) at a steady field, 0 to 2.25 V: the loop
/// is a Bingham rectangle of yield force F_y = c1/(c0+c1) alpha z_s with
/// the post-yield dashpot c0 c1/(c0+c1) (the Bouc-Wen element saturated,
/// c1 in series), so each cycle dissipates 4 F_y X + pi c omega X^2 (the k0
/// and k1 springs give back what they take). The corners (z's rise over
/// z_s / A = 21 um, c1's roll-off below F_y / c1 = 3.4 cm/s) and k0's share
/// of the force keep it within 1% (measured: 0.3% at 2.25 V). The loop's
/// top and bottom are the post-yield force either way, shifted by the
/// accumulator's -k1 x0, give or take k0's and k1's pull over the stroke.
#[test]
fn spencer_loop_at_the_published_test_is_a_rounded_rectangle() {
    use touchdown::damper::device::{Spencer, spencer_1997 as p};
    let spencer = Spencer::prototype(0.0, 1.0);
    let (x_amp, omega) = (p::TEST_AMPLITUDE_M, 2.0 * std::f64::consts::PI * p::TEST_HZ);
    let loops = touchdown::study::loops::spencer_test();
    assert_eq!(loops.len(), 4);
    let mut last = 0.0;
    for (cycle, volts) in loops
        .iter()
        .zip(touchdown::study::loops::SPENCER_TEST_VOLTS)
    {
        let field = volts / p::V_MAX;
        let work = cycle.dissipated_j;
        let (c0, c1) = (spencer.c0.at(field), spencer.c1.at(field));
        let f_y = c1 / (c0 + c1) * spencer.alpha.at(field) * spencer.z_saturated();
        let dashpot = c0 * c1 / (c0 + c1);
        let want = 4.0 * f_y * x_amp + std::f64::consts::PI * dashpot * omega * x_amp * x_amp;
        assert!(
            (work / want - 1.0).abs() < 0.01,
            "{volts} V: {work} J per cycle vs {want} J"
        );
        assert!(work > last, "{volts} V: dissipation grows with the field");
        last = work;
        let forces = || cycle.samples.iter().map(|s| s.force_n);
        let top = forces().fold(f64::MIN, f64::max);
        let bottom = forces().fold(f64::MAX, f64::min);
        let post_yield = spencer.post_yield_force(field, x_amp * omega);
        let shift = -p::K1 * p::X0;
        let pull = c1 / (c0 + c1) * spencer.k0 * 2.0 * x_amp + p::K1 * x_amp;
        for (got, want) in [(top, post_yield + shift), (bottom, -post_yield + shift)] {
            assert!(
                (got - want).abs() <= pull,
                "{volts} V: the loop reaches {got} N vs {want} N +- {pull} N"
            );
        }
    }
}

/// Spencer's coil: a step in the command brings the field to 1 - e^(-eta t)
/// of the new value, and the field-on force with it.
#[test]
fn spencer_field_follows_the_command_through_the_coil_lag() {
    use touchdown::damper::Device;
    use touchdown::damper::device::{DeviceState, Spencer};
    let device = Device::Spencer(Spencer::prototype(0.0, 1.0));
    let eta = touchdown::damper::device::spencer_1997::ETA;
    let mut s = DeviceState::default();
    let h = 1e-4;
    for i in 1..=200 {
        s = device.advance(1.0, 0.0, s, h);
        let want = 1.0 - (-eta * i as f64 * h).exp();
        assert!(
            (s.field - want).abs() < 1e-9,
            "t {} ms: field {} vs {want}",
            i as f64 * h * 1e3,
            s.field
        );
    }
}

/// Spencer's scaling to the leg is a similarity: the scaled damper under
/// the stroke L x(t) gives S times the prototype's force under x(t), at
/// every instant (L = v_ref / v_test, S = c_max v_ref over the prototype's
/// full-field post-yield force at v_test); and its full-field post-yield
/// force at v_ref is c_max v_ref. Unscaled, the settings are taken as given.
#[test]
fn spencer_scaling_is_a_similarity() {
    use touchdown::damper::Device;
    use touchdown::damper::device::{DeviceState, Spencer, SpencerSettings};
    let settings = SpencerSettings::default();
    let (c_min, c_max, v_ref) = (500.0, 42_723.0, 3.0);
    let proto = Spencer::unscaled(&settings, c_min, c_max);
    let leg = Spencer::scaled(&settings, c_min, c_max, v_ref);
    let length = v_ref / settings.test_rate_mps;
    let force = c_max * v_ref / proto.post_yield_force(1.0, settings.test_rate_mps);
    assert!(rel(leg.post_yield_force(1.0, v_ref), c_max * v_ref) < 1e-12);
    assert!(rel(leg.z_saturated(), length * proto.z_saturated()) < 1e-12);
    let unscaled = SpencerSettings {
        scale_to_leg: false,
        ..settings.clone()
    };
    assert_eq!(Spencer::scaled(&unscaled, c_min, c_max, v_ref), proto);

    // A command that switches, so the coil's lag is in it too.
    let (p, l) = (Device::Spencer(proto), Device::Spencer(leg));
    let omega = 2.0 * std::f64::consts::PI * 2.5;
    let h = 1e-5;
    let (mut sp, mut sl) = (DeviceState::default(), DeviceState::default());
    for i in 0..40_000 {
        let t = i as f64 * h;
        let c = if (omega * t).sin() > 0.0 {
            c_max
        } else {
            c_min
        };
        let v = 0.015 * omega * (omega * t).cos();
        let (fp, _) = p.force(c, v, &sp);
        let (fl, _) = l.force(c, length * v, &sl);
        assert!(
            (fl - force * fp).abs() <= 1e-9 * force * fp.abs().max(1.0),
            "t {t}: {fl} N vs {} N",
            force * fp
        );
        sp = p.advance(c, v, sp, h);
        sl = l.advance(c, length * v, sl, h);
    }
}

/// Spencer's model with their published parameters, driven through a
/// measured record of the very damper they identified it on (Dyke's 0-50 Hz
/// white-noise test, the coil switched between 0 and 2.25 V; not the 2.5 Hz
/// sinusoids the parameters came from), predicts the measured force better
/// than a viscous or a Bingham damper fitted to that record itself, and
/// explains over 90% of its variance (normalised RMS error under 0.3;
/// measured 0.24, against 0.39 for the fitted Bingham and 0.44 for the fitted
/// viscous damper). What it misses is mostly the fluid's response to the
/// coil switching, which the first-order eta filter only approximates.
#[test]
fn spencer_predicts_a_measured_record_of_its_damper() {
    use touchdown::study::measured as m;
    let record = m::dyke_1996();
    assert_eq!(record.len(), 905);
    let spencer = m::normalised_error(&record, &m::spencer_prediction(&record));
    let bingham = m::normalised_error(&record, &m::bingham_fit(&record));
    let viscous = m::normalised_error(&record, &m::viscous_fit(&record));
    assert!(spencer < 0.3, "Spencer: {spencer}");
    assert!(
        spencer < bingham && bingham < viscous,
        "Spencer {spencer}, fitted Bingham {bingham}, fitted viscous {viscous}"
    );
}
