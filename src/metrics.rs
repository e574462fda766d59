//! The study's metrics, defined exactly as in MODEL.md, computed online from
//! the samples of a run.

use crate::trace::{LegSample, Observer};
use serde::Serialize;

/// Settled when the stroke rate is below this (m/s)...
pub const SETTLE_RATE_MPS: f64 = 0.01;
/// ...and the stroke is within this of static equilibrium (m).
pub const SETTLE_STROKE_M: f64 = 0.001;

/// One leg's figures for one run, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LegMetrics {
    /// Peak spring force k max(s) (N).
    pub peak_spring_n: f64,
    /// Peak total reaction force max |k s + c s_dot| over all samples (N).
    pub peak_total_n: f64,
    /// Maximum stroke max(s) (m).
    pub max_stroke_m: f64,
    /// First sample time with |s_dot| < 0.01 m/s and |s - s_static| < 1 mm (s).
    pub settle_s: Option<f64>,
}

/// Accumulates [`LegMetrics`] from samples.
#[derive(Debug, Clone, Copy)]
pub struct LegMetricsAccumulator {
    stiffness: f64,
    static_stroke: f64,
    max_stroke: f64,
    peak_total: f64,
    settle: Option<f64>,
}

impl LegMetricsAccumulator {
    /// For a leg of spring `stiffness` (N/m) whose static stroke is
    /// `static_stroke` (m).
    pub fn new(stiffness: f64, static_stroke: f64) -> Self {
        LegMetricsAccumulator {
            stiffness,
            static_stroke,
            max_stroke: f64::NEG_INFINITY,
            peak_total: 0.0,
            settle: None,
        }
    }

    pub fn finish(&self) -> LegMetrics {
        LegMetrics {
            peak_spring_n: self.stiffness * self.max_stroke,
            peak_total_n: self.peak_total,
            max_stroke_m: self.max_stroke,
            settle_s: self.settle,
        }
    }
}

impl Observer for LegMetricsAccumulator {
    #[inline]
    fn observe(&mut self, s: &LegSample) {
        self.max_stroke = self.max_stroke.max(s.stroke_m);
        self.peak_total = self.peak_total.max(s.total_n.abs());
        if self.settle.is_none()
            && s.stroke_rate_mps.abs() < SETTLE_RATE_MPS
            && (s.stroke_m - self.static_stroke).abs() < SETTLE_STROKE_M
        {
            self.settle = Some(s.t_s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, x: f64, v: f64, c: f64) -> LegSample {
        LegSample {
            t_s: t,
            stroke_m: x,
            stroke_rate_mps: v,
            c_ns_per_m: c,
            spring_n: 100.0 * x,
            total_n: 100.0 * x + c * v,
        }
    }

    #[test]
    fn metrics_by_hand() {
        let mut acc = LegMetricsAccumulator::new(100.0, 0.5);
        // total forces: 0+10*2 = 20, 100*1 - 5*3 = 85, 100*0.6 + 0 = 60,
        // 100*0.5005 + 0.005*1 = 50.055 (settled: rate and offset both small)
        for s in [
            sample(0.0, 0.0, 2.0, 10.0),
            sample(0.1, 1.0, -3.0, 5.0),
            sample(0.2, 0.6, 0.0, 1.0),
            sample(0.3, 0.5005, 0.005, 1.0),
            sample(0.4, 0.5, 0.0, 1.0),
        ] {
            acc.observe(&s);
        }
        let m = acc.finish();
        assert_eq!(m.max_stroke_m, 1.0);
        assert_eq!(m.peak_spring_n, 100.0);
        assert_eq!(m.peak_total_n, 85.0);
        // 0.2 s is 0.1 m from static: not settled; 0.3 s is.
        assert_eq!(m.settle_s, Some(0.3));
    }

    #[test]
    fn peak_total_takes_the_magnitude_and_unsettled_is_none() {
        let mut acc = LegMetricsAccumulator::new(100.0, 0.5);
        acc.observe(&sample(0.0, 0.1, -2.0, 50.0)); // 10 - 100 = -90
        acc.observe(&sample(0.1, 0.2, 0.0, 50.0)); // 20
        let m = acc.finish();
        assert_eq!(m.peak_total_n, 90.0);
        assert_eq!(m.settle_s, None);
    }
}
