//! Device loops: a damper device driven through a sinusoidal stroke at a
//! steady command, the force-stroke and force-rate loops a damper test rig
//! draws (Spencer et al. 1997 drew theirs at 2.5 Hz, 1.5 cm, 0 to 2.25 V).

use crate::damper::device::{
    DeviceKind, DeviceSettings, DeviceState, Spencer, spencer_1997, substeps,
};
use crate::damper::{DamperKind, DamperLaw, DamperSettings, Device, StrutSizing};
use std::f64::consts::PI;

/// One instant of a loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSample {
    pub t_s: f64,
    /// Stroke x = X sin(omega t) (m) and its rate (m/s).
    pub stroke_m: f64,
    pub rate_mps: f64,
    /// The device's force, positive resisting compression (N).
    pub force_n: f64,
}

/// A device's steady loop: the last of several cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct DeviceLoop {
    pub label: String,
    pub samples: Vec<LoopSample>,
    /// The work the device absorbed over the cycle (J): the loop's area.
    pub dissipated_j: f64,
}

/// Steps per cycle: fine enough for Spencer's prototype, whose z saturates
/// within 21 um of stretch (the device substeps further where it must).
const STEPS_PER_CYCLE: usize = 10_000;
const CYCLES: usize = 4;

/// Drive `device` at the coefficient `c` held, from the state `initial`,
/// through `CYCLES` cycles of x = X sin(2 pi f t), in RK4 steps (and
/// substeps where the device's rate asks) with the prescribed rate at each
/// stage; return the last cycle, its work by the trapezoid on the force
/// against the exact stroke.
pub fn sinusoid(
    label: &str,
    device: &Device,
    c: f64,
    amplitude_m: f64,
    hz: f64,
    initial: DeviceState,
) -> DeviceLoop {
    let omega = 2.0 * PI * hz;
    let h = 1.0 / hz / STEPS_PER_CYCLE as f64;
    let stroke = |t: f64| amplitude_m * (omega * t).sin();
    let rate = |t: f64| amplitude_m * omega * (omega * t).cos();
    let force = |t: f64, s: &DeviceState| device.force(c, rate(t), s).0;
    let n = substeps(h, device.rate(f64::INFINITY, amplitude_m * omega));
    let mut s = initial;
    let mut samples = Vec::with_capacity(STEPS_PER_CYCLE + 1);
    let mut work = 0.0;
    let last = (CYCLES - 1) * STEPS_PER_CYCLE;
    for i in 0..CYCLES * STEPS_PER_CYCLE {
        let t = i as f64 * h;
        let next = device.driven(c, s, h, n, |tau| rate(t + tau));
        if i >= last {
            let f = force(t, &s);
            samples.push(LoopSample {
                t_s: t,
                stroke_m: stroke(t),
                rate_mps: rate(t),
                force_n: f,
            });
            work += 0.5 * (f + force(t + h, &next)) * (stroke(t + h) - stroke(t));
        }
        s = next;
    }
    DeviceLoop {
        label: label.to_string(),
        samples,
        dissipated_j: work,
    }
}

/// The voltages of Spencer et al. (1997)'s tests (V).
pub const SPENCER_TEST_VOLTS: [f64; 4] = [0.0, 0.75, 1.5, 2.25];

/// Spencer et al. (1997)'s prototype under their test stroke (2.5 Hz,
/// 1.5 cm) at each of their test voltages.
pub fn spencer_test() -> Vec<DeviceLoop> {
    SPENCER_TEST_VOLTS.map(spencer_test_at).into()
}

/// Spencer's prototype under their test stroke at `volts`, the field steady
/// from the start, with their accumulator k1 (x - x0) added as their rig
/// measured it (a spring: it shifts the loop, its work over a cycle is nil).
pub fn spencer_test_at(volts: f64) -> DeviceLoop {
    use spencer_1997 as p;
    let device = Device::Spencer(Spencer::prototype(0.0, 1.0));
    let field = volts / p::V_MAX;
    let mut cycle = sinusoid(
        &format!("{volts} V"),
        &device,
        field,
        p::TEST_AMPLITUDE_M,
        p::TEST_HZ,
        DeviceState {
            field,
            ..Default::default()
        },
    );
    for s in &mut cycle.samples {
        s.force_n += p::K1 * (s.stroke_m - p::X0);
    }
    cycle
}

/// The leg's MR damper as each device model, field on, under a stroke of
/// amplitude `amplitude_m` whose peak rate is the devices' v_ref: where
/// their scalings make them agree (the field-on force at v_ref), and how
/// their loops differ on the way.
pub fn leg_devices(
    dampers: &DamperSettings,
    strut: &StrutSizing,
    amplitude_m: f64,
) -> Vec<DeviceLoop> {
    let hz = dampers.device.v_ref_mps / (2.0 * PI * amplitude_m);
    DeviceKind::ALL
        .into_iter()
        .map(|model| {
            let settings = DamperSettings {
                device: DeviceSettings {
                    model,
                    ..dampers.device.clone()
                },
                ..dampers.clone()
            };
            let law = settings.build(DamperKind::Mr, strut);
            let (_, c_max) = law.bounds();
            let label = match model {
                DeviceKind::Viscous => "viscous (the study's)",
                DeviceKind::Bingham => "Bingham",
                DeviceKind::BoucWen => "Bouc-Wen",
                DeviceKind::Spencer => "Spencer (1997), scaled",
            };
            let initial = DeviceState {
                field: 1.0,
                ..Default::default()
            };
            sinusoid(label, &law.device(), c_max, amplitude_m, hz, initial)
        })
        .collect()
}
