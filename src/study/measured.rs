//! A measured MR damper record, and the device models against it: Dyke's
//! white-noise test of the prototype damper that Spencer et al. (1997)
//! identified their modified Bouc-Wen parameters on (`data/README.md`).
//! Spencer's model runs with those published parameters, not fitted to the
//! record; the viscous and Bingham dampers it is held against are fitted
//! to the record itself (least squares, per field state), which is the
//! best either can do on it.

use crate::damper::Device;
use crate::damper::device::{DeviceState, Spencer, spencer_1997, substeps};

/// One sample of a record, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordSample {
    pub t_s: f64,
    pub stroke_m: f64,
    /// The voltage to the damper's circuit (V).
    pub volts: f64,
    pub rate_mps: f64,
    /// The measured force, positive with positive rate (N).
    pub force_n: f64,
}

const DYKE_1996: &str = include_str!("../../data/dyke-1996-mr-damper-white-noise.csv");

/// The first 0.3 s of Dyke's `ranran_50` record (0-50 Hz white-noise
/// displacement, coil switched between 0 and 2.25 V).
pub fn dyke_1996() -> Vec<RecordSample> {
    DYKE_1996
        .lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .map(|x| x.parse().expect("the shipped record is numbers"))
                .collect();
            RecordSample {
                t_s: v[0],
                stroke_m: v[1] * 1e-2,
                volts: v[2],
                rate_mps: v[3] * 1e-2,
                force_n: v[4],
            }
        })
        .collect()
}

/// Samples before this are the model's warm-up (its state starts from a
/// guess): left out of the errors (s).
pub const WARM_UP_S: f64 = 0.02;

/// Drive Spencer's prototype through `record`: the stroke rate linear
/// between samples, the voltage held from each sample, RK4 in substeps of
/// the device's own rate; their accumulator k1 (x - x0) added, as the load
/// cell measured the whole damper. The state starts saturated in the
/// direction of the first rate, with the field of the first voltage.
pub fn spencer_prediction(record: &[RecordSample]) -> Vec<f64> {
    use spencer_1997 as p;
    let spencer = Spencer::prototype(0.0, 1.0);
    let device = Device::Spencer(spencer);
    let command = |s: &RecordSample| (s.volts / p::V_MAX).clamp(0.0, 1.0);
    let mut state = DeviceState {
        z: spencer.z_saturated() * record[0].rate_mps.signum(),
        stretch: 0.0,
        field: command(&record[0]),
    };
    let mut predicted = Vec::with_capacity(record.len());
    for (i, s) in record.iter().enumerate() {
        let (force, _) = device.force(command(s), s.rate_mps, &state);
        predicted.push(force + p::K1 * (s.stroke_m - p::X0));
        let Some(next) = record.get(i + 1) else { break };
        let span = next.t_s - s.t_s;
        let fastest = s.rate_mps.abs().max(next.rate_mps.abs());
        let n = substeps(span, device.rate(f64::INFINITY, fastest));
        let rate_at = |tau: f64| s.rate_mps + (next.rate_mps - s.rate_mps) * tau / span;
        state = device.driven(command(s), state, span, n, rate_at);
    }
    predicted
}

/// Whether the coil is on at a sample: above half of Spencer's 2.25 V.
fn field_on(s: &RecordSample) -> bool {
    s.volts > spencer_1997::V_MAX / 2.0
}

/// The viscous damper c s' fitted to `record` (one c per field state).
pub fn viscous_fit(record: &[RecordSample]) -> Vec<f64> {
    let c = |on: bool| {
        let (fv, vv) = scored(record)
            .filter(|s| field_on(s) == on)
            .fold((0.0, 0.0), |(fv, vv), s| {
                (fv + s.force_n * s.rate_mps, vv + s.rate_mps * s.rate_mps)
            });
        fv / vv
    };
    let (on, off) = (c(true), c(false));
    record
        .iter()
        .map(|s| s.rate_mps * if field_on(s) { on } else { off })
        .collect()
}

/// The Bingham damper c0 s' + f_y sgn(s') fitted to `record` (c0 and f_y
/// per field state, least squares).
pub fn bingham_fit(record: &[RecordSample]) -> Vec<f64> {
    let fit = |on: bool| {
        // Normal equations of F = c v + f sgn v.
        let (mut vv, mut vs, mut ss, mut fv, mut fs) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for s in scored(record).filter(|s| field_on(s) == on) {
            let (v, g) = (s.rate_mps, s.rate_mps.signum());
            vv += v * v;
            vs += v * g;
            ss += g * g;
            fv += s.force_n * v;
            fs += s.force_n * g;
        }
        let det = vv * ss - vs * vs;
        ((fv * ss - fs * vs) / det, (vv * fs - vs * fv) / det)
    };
    let (on, off) = (fit(true), fit(false));
    record
        .iter()
        .map(|s| {
            let (c, f) = if field_on(s) { on } else { off };
            c * s.rate_mps + f * s.rate_mps.signum()
        })
        .collect()
}

/// The samples past the warm-up.
fn scored(record: &[RecordSample]) -> impl Iterator<Item = &RecordSample> {
    record.iter().filter(|s| s.t_s >= WARM_UP_S)
}

/// The normalised RMS error of `predicted` against the measured force past
/// the warm-up: sqrt(sum (F - P)^2 / sum (F - mean F)^2); 0 is exact, 1
/// is no better than the mean force.
pub fn normalised_error(record: &[RecordSample], predicted: &[f64]) -> f64 {
    let pairs = || {
        record
            .iter()
            .zip(predicted)
            .filter(|(s, _)| s.t_s >= WARM_UP_S)
    };
    let n = pairs().count() as f64;
    let mean = pairs().map(|(s, _)| s.force_n).sum::<f64>() / n;
    let miss: f64 = pairs().map(|(s, p)| (s.force_n - p).powi(2)).sum();
    let spread: f64 = pairs().map(|(s, _)| (s.force_n - mean).powi(2)).sum();
    (miss / spread).sqrt()
}
