//! The seam between the 3D model and the engines that step it.
//!
//! An engine is one room under `model/three_d/` ([`super::reduced`],
//! [`super::rapier`]) that steps a [`ThreeDModel`] and shows the landing as
//! the shared [`Frame`]; everything around it (the laws and devices, the
//! run loop, the figures, the books' closing, the sinks) is shared and
//! learns nothing of which engine ran.

use super::stability::Decider;
use super::{Frame, ThreeDModel};
use crate::damper::{Damper, DamperLaw, Device};
use crate::metrics::EnergyAudit;

/// One landing in progress on one engine.
pub trait Engine {
    /// The model it lands.
    fn model(&self) -> &ThreeDModel;
    /// Take the struts' devices before the first step.
    fn start(&mut self, devices: &[Device]);
    /// One physics step of `h` under the laws, one per strut.
    fn step(&mut self, laws: &mut [Damper], h: f64);
    /// The sample the landing is at, at time `t`.
    fn frame(&self, t: f64) -> Frame;
    /// Kinetic and potential energy of every body, plus what the struts'
    /// springs and the ground store (J).
    fn energy(&self) -> f64;
    /// The work books so far: the dampers', the ground's, soil's, friction's
    /// and the end stops' (the loop fills in the energies and the residual).
    fn books(&self) -> EnergyAudit;
    /// Whether the body meets the ground itself: an engine where it does
    /// lands a booster that tips over until it lies on the ground; one
    /// where it does not stops the run when it lies on its side.
    const HULL_CONTACT: bool;
}

/// Past this tilt the booster lies on its side (deg).
const LYING_DEG: f64 = 90.0;

/// Land under one law per strut, recording a frame per sample and showing
/// `observe` the engine after every physics step.
pub fn run_observed<E: Engine>(
    mut engine: E,
    laws: &mut [Damper],
    mut observe: impl FnMut(&E),
) -> (Vec<Frame>, EnergyAudit) {
    let devices: Vec<Device> = laws.iter().map(DamperLaw::device).collect();
    engine.start(&devices);
    let m = engine.model();
    let (steps, dt, until_decided) = (m.steps, m.dt_s, m.until_decided);
    let substeps = m.substeps_with(&devices);
    let h = dt / substeps as f64;
    // Until decided, most landings end well before the bound.
    let mut frames = Vec::with_capacity(if until_decided { 4096 } else { steps + 1 });
    let mut decider = Decider::default();
    let initial_j = engine.energy();
    // Touchdown's sample pairs the state with the coefficient the laws
    // would choose from it (asked of copies: the first step asks again).
    let mut first = engine.frame(0.0);
    for (leg, law) in first.legs.iter_mut().zip(laws.iter()) {
        let mut probe = law.clone();
        leg.force.c_ns_per_m = probe.coefficient(&leg.state);
    }
    frames.push(first);
    for step in 1..=steps {
        for sub in 0..substeps {
            // The clock of the step about to start, for the laws that read it.
            let t = (step - 1) as f64 * dt + sub as f64 * h;
            laws.iter_mut().for_each(|law| law.clock(t));
            engine.step(laws, h);
            observe(&engine);
        }
        let frame = engine.frame(step as f64 * dt);
        // Lying on its side, the landing is over; off a heightfield there
        // is no ground: stopped, and reported.
        let over = (!E::HULL_CONTACT && frame.tilted_past(LYING_DEG))
            || engine.model().leg_off_terrain(&frame).is_some();
        frames.push(frame);
        if over || (until_decided && decider.decided(engine.model(), &frames)) {
            break;
        }
    }
    let mut audit = engine.books();
    audit.peak_kinetic_j = frames
        .iter()
        .map(|f| engine.model().body_kinetic_j(f))
        .fold(0.0, f64::max);
    audit.initial_j = initial_j;
    audit.final_j = engine.energy();
    audit.residual_j = audit.initial_j
        - audit.final_j
        - audit.damper_j
        - audit.ground_j
        - audit.soil_j
        - audit.friction_j
        - audit.end_stop_j;
    (frames, audit)
}

/// [`run_observed`] with nothing to observe.
pub fn run<E: Engine>(engine: E, laws: &mut [Damper]) -> (Vec<Frame>, EnergyAudit) {
    run_observed(engine, laws, |_| {})
}
