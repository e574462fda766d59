//! MR actuation lag: the fluid does not follow the field at once. The
//! coefficient a law commands reaches the damper through a first-order lag
//! of time constant tau (10-20 ms for real MR fluid):
//! dc/dt = (c_commanded - c) / tau.
//!
//! With the command held through a step (the study's rule) the lag has a
//! closed form, so it is integrated exactly, step by step, beside the
//! model's integrator: over a step of length h from c0 toward c_cmd the
//! delivered coefficient is c(t) = c_cmd + (c0 - c_cmd) e^(-t/tau), and the
//! step holds its exact mean, c_cmd + (c0 - c_cmd) (tau/h)(1 - e^(-h/tau)).
//! That is stable for any tau (an explicit stage-by-stage integration of a
//! 0.01 ms lag in 1 ms steps is not) and tends to the study's instantaneous
//! switching as tau -> 0. Before touchdown the strut does not move, so the
//! field is off: the delivered coefficient starts at c_min.

/// The delivered-coefficient state of one MR damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuationLag {
    /// e^(-h/tau): how much of the gap to the command is left after a step.
    decay: f64,
    /// (tau/h)(1 - e^(-h/tau)): the share of the gap a step's mean keeps.
    mean_gap: f64,
    /// The coefficient the damper delivers now (N s/m).
    delivered: f64,
}

impl ActuationLag {
    /// A lag of `tau_s` on a damper stepped every `h_s`, starting field-off
    /// at `c_min`. `None` for tau = 0: instantaneous, as in the study.
    pub fn new(tau_s: f64, h_s: f64, c_min: f64) -> Option<Self> {
        (tau_s > 0.0).then(|| {
            let r = h_s / tau_s;
            ActuationLag {
                decay: (-r).exp(),
                // -expm1(-r) = 1 - e^(-r), accurate for small r too.
                mean_gap: -(-r).exp_m1() / r,
                delivered: c_min,
            }
        })
    }

    /// The coefficient held through the step that starts now, under the
    /// command `commanded`; advances the delivered coefficient to the
    /// step's end.
    #[inline]
    pub fn step(&mut self, commanded: f64) -> f64 {
        let gap = self.delivered - commanded;
        self.delivered = commanded + gap * self.decay;
        commanded + gap * self.mean_gap
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_the_closed_form() {
        // tau = 10 ms, h = 1 ms: after 10 steps the gap is e^-1 of its start.
        let mut lag = ActuationLag::new(0.01, 0.001, 0.0).unwrap();
        let held: Vec<f64> = (0..10).map(|_| lag.step(1.0)).collect();
        assert!((lag.delivered - (1.0 - (-1f64).exp())).abs() < 1e-12);
        // The first step's mean: 1 - (tau/h)(1 - e^(-h/tau)).
        let want = 1.0 - 10.0 * (1.0 - (-0.1f64).exp());
        assert!((held[0] - want).abs() < 1e-12);
        // Means rise monotonically toward the command and never pass it.
        assert!(held.windows(2).all(|w| w[0] < w[1] && w[1] < 1.0));
        assert!(ActuationLag::new(0.0, 0.001, 0.0).is_none());
        // A very short lag delivers the command at once.
        let mut fast = ActuationLag::new(1e-9, 0.001, 0.0).unwrap();
        assert!((fast.step(5.0) - 5.0).abs() < 1e-5);
    }
}
