//! What a model emits while it steps: one sample per leg per step, handed to
//! an [`Observer`] (metrics, a recorder, a sink) as it is made.

use serde::Serialize;

/// The state of one leg at one instant, with the coefficient of the step
/// that produced it (sample 0: the coefficient chosen from the initial state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LegSample {
    pub t_s: f64,
    /// Stroke (m), positive in compression; the 1-DOF leg displacement x.
    pub stroke_m: f64,
    /// Stroke rate (m/s), positive while compressing.
    pub stroke_rate_mps: f64,
    /// Damping coefficient in force over this sample (N s/m).
    pub c_ns_per_m: f64,
    /// Spring force k s (N).
    pub spring_n: f64,
    /// Total strut force k s + c s_dot (N); 0 while the leg is off the ground.
    pub total_n: f64,
}

/// Anything that wants the samples of a run as they are made.
pub trait Observer {
    fn observe(&mut self, sample: &LegSample);
}

/// Keeps every sample: the trace of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub samples: Vec<LegSample>,
}

impl Trace {
    pub fn with_capacity(n: usize) -> Self {
        Trace {
            samples: Vec::with_capacity(n),
        }
    }
}

impl Observer for Trace {
    fn observe(&mut self, sample: &LegSample) {
        self.samples.push(*sample);
    }
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, sample: &LegSample) {
        self.0.observe(sample);
        self.1.observe(sample);
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn observe(&mut self, sample: &LegSample) {
        (**self).observe(sample);
    }
}
