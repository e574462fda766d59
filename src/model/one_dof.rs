//! The study's 1-DOF landing leg, integrated with classic RK4.
//!
//! `m x'' = -F_leg + m g`, with `F_leg = k_eff x + c x'` while `x >= 0` and 0
//! while the leg is off the ground (the contact clamp: the leg never pulls).
//! x is downward positive from first contact. The damping coefficient is
//! chosen at the start of each step and held through its four stages.
//!
//! Two integrators give the same numbers to rounding:
//! - [`Integrator::Stages`], the four RK4 stages as written: the reference;
//! - [`Integrator::StepMap`], the default: with c held, a step that stays in
//!   contact is linear, so RK4 is a fixed affine map of (x, x') per
//!   coefficient, precomputed once and applied with fused multiply-adds.
//!   Steps that touch the clamp fall back to the stages.

use crate::damper::device::{self, DeviceModel, DeviceState, StageState};
use crate::damper::{DamperKind, DamperLaw, DamperSettings, Device, StrutSizing, StrutState};
use crate::description::scenario::STUDY_DURATION_S;
use crate::description::{Scenario, Vehicle};
use crate::error::Error;
use crate::field::number;
use crate::metrics::LegMetricsAccumulator;
use crate::model::LandingRun;
use crate::trace::{LegSample, Observer, Trace};

/// The state the 1-DOF model steps: leg displacement and rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Displacement (m), downward positive from first contact.
    pub x: f64,
    /// Rate (m/s), positive while compressing.
    pub v: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// RK4 stage by stage.
    Stages,
    /// RK4 as a precomputed affine map per coefficient.
    #[default]
    StepMap,
}

/// The fastest rate of m x'' + c x' + k x = 0, the largest |lambda| (1/s):
/// sqrt(k / m) while underdamped, the fast root when overdamped.
pub fn fastest_rate(m: f64, k: f64, c: f64) -> f64 {
    let disc = c * c - 4.0 * m * k;
    if disc > 0.0 {
        (c + disc.sqrt()) / (2.0 * m)
    } else {
        (k / m).sqrt()
    }
}

/// The static 1-DOF model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneDof {
    pub mass_kg: f64,
    /// The spring the mass feels (N/m): leg and ground in series.
    pub stiffness_n_per_m: f64,
    /// Gravity (m/s^2); 0 for free-vibration checks.
    pub gravity: f64,
    /// Whether the leg force drops to 0 while x < 0. Off only for the
    /// free-vibration checks, which swing through x = 0.
    pub contact_clamp: bool,
    pub dt_s: f64,
    pub steps: usize,
    pub integrator: Integrator,
}

/// The most dt |lambda| the 1-DOF step allows: RK4 is stable to 2.785 on
/// the real axis and 2.828 on the imaginary one; this keeps a margin.
pub const RK4_STEP_LIMIT: f64 = 2.5;

/// Stage positions within this far of the clamp are done by the stages, so
/// rounding in the map can never put a stage on the wrong side (m).
const CLAMP_MARGIN_M: f64 = 1e-9;

impl OneDof {
    #[inline(always)]
    fn leg_force(&self, x: f64, v: f64, c: f64, clamp: bool) -> f64 {
        if clamp && x < 0.0 {
            0.0
        } else {
            self.stiffness_n_per_m * x + c * v
        }
    }

    /// One RK4 step with coefficient `c`; also returns the positions at
    /// which stages 2, 3 and 4 evaluated the force.
    #[inline(always)]
    fn rk4(&self, s: State, c: f64, clamp: bool, g: f64) -> (State, [f64; 3]) {
        let h = self.dt_s;
        // One division per step, not four on the dependency chain.
        let inv_m = 1.0 / self.mass_kg;
        let accel = |x: f64, v: f64| g - self.leg_force(x, v, c, clamp) * inv_m;
        let (x1, v1) = (s.x, s.v);
        let a1 = accel(x1, v1);
        let (x2, v2) = (s.x + 0.5 * h * v1, s.v + 0.5 * h * a1);
        let a2 = accel(x2, v2);
        let (x3, v3) = (s.x + 0.5 * h * v2, s.v + 0.5 * h * a2);
        let a3 = accel(x3, v3);
        let (x4, v4) = (s.x + h * v3, s.v + h * a3);
        let a4 = accel(x4, v4);
        let next = State {
            x: s.x + h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4),
            v: s.v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        };
        (next, [x2, x3, x4])
    }

    /// One RK4 step on a yielding device: leg state and the device's
    /// internal state together, in `n` substeps of dt / n (the device's
    /// own dynamics can be faster than dt). Each device is stepped through
    /// its own model, so the stages carry only the state it has.
    fn step_device(
        &self,
        s: State,
        d: DeviceState,
        c: f64,
        device: &Device,
        n: usize,
    ) -> (State, DeviceState) {
        match device {
            Device::Viscous => (self.step(s, c), d),
            Device::Bingham(b) => (self.rk4_on(b, s, (), c, n).0, d),
            Device::BoucWen(w) => {
                let (s, z) = self.rk4_on(w, s, d.z, c, n);
                (s, DeviceState { z, ..d })
            }
            Device::Spencer(p) => self.rk4_on(p, s, d, c, n),
            Device::Crush(_) => {
                unreachable!("the crush law replaces the leg's spring: check_stable refuses it")
            }
        }
    }

    /// RK4 in `n` substeps on `device` with its state `d`: the same
    /// arithmetic as [`OneDof::rk4`] for the leg, so a device that reduces
    /// to c s' gives the same bits.
    #[inline(always)]
    fn rk4_on<D: DeviceModel>(
        &self,
        device: &D,
        s: State,
        d: D::State,
        c: f64,
        n: usize,
    ) -> (State, D::State) {
        let h = self.dt_s / n as f64;
        let inv_m = 1.0 / self.mass_kg;
        let g = self.gravity;
        let f = |x: f64, v: f64, d: D::State| {
            let (damper, rate) = device.force(c, v, &d);
            let leg = if self.contact_clamp && x < 0.0 {
                0.0
            } else {
                self.stiffness_n_per_m * x + damper
            };
            (g - leg * inv_m, rate)
        };
        let (mut s, mut d) = (s, d);
        for _ in 0..n {
            let (x1, v1, d1) = (s.x, s.v, d);
            let (a1, w1) = f(x1, v1, d1);
            let (x2, v2, d2) = (s.x + 0.5 * h * v1, s.v + 0.5 * h * a1, d.plus(0.5 * h, w1));
            let (a2, w2) = f(x2, v2, d2);
            let (x3, v3, d3) = (s.x + 0.5 * h * v2, s.v + 0.5 * h * a2, d.plus(0.5 * h, w2));
            let (a3, w3) = f(x3, v3, d3);
            let (x4, v4, d4) = (s.x + h * v3, s.v + h * a3, d.plus(h, w3));
            let (a4, w4) = f(x4, v4, d4);
            d = d.rk4(h, [w1, w2, w3, w4]);
            s = State {
                x: s.x + h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4),
                v: s.v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            };
        }
        (s, d)
    }

    /// Substeps a device needs this step: its fastest rate times the
    /// substep kept under 0.5 (RK4 is stable to 2.8), judged at the step's
    /// starting stroke rate `v` (the hysteretic rates grow with it).
    fn device_substeps(&self, device: &Device, v: f64) -> usize {
        device::substeps(self.dt_s, device.rate(self.mass_kg, v))
    }

    /// A sample on a device: the total force is the spring plus the
    /// device's force.
    fn sample_device(
        &self,
        i: usize,
        s: State,
        d: &DeviceState,
        c: f64,
        device: &Device,
    ) -> LegSample {
        let mut sample = self.sample(i, s, c);
        if !(self.contact_clamp && s.x < 0.0) {
            sample.total_n = self.stiffness_n_per_m * s.x + device.force(c, s.v, d).0;
        }
        sample
    }

    /// One reference RK4 step with coefficient `c` held through it.
    pub fn step(&self, s: State, c: f64) -> State {
        self.rk4(s, c, self.contact_clamp, self.gravity).0
    }

    /// Leg force on the mass (N) in state `s` under coefficient `c`.
    pub fn force(&self, s: State, c: f64) -> f64 {
        self.leg_force(s.x, s.v, c, self.contact_clamp)
    }

    /// Static equilibrium displacement m g / k (m).
    pub fn static_stroke_m(&self) -> f64 {
        self.mass_kg * self.gravity / self.stiffness_n_per_m
    }

    fn sample(&self, i: usize, s: State, c: f64) -> LegSample {
        let off_ground = self.contact_clamp && s.x < 0.0;
        LegSample {
            t_s: i as f64 * self.dt_s,
            stroke_m: s.x,
            stroke_rate_mps: s.v,
            c_ns_per_m: c,
            spring_n: if off_ground {
                0.0
            } else {
                self.stiffness_n_per_m * s.x
            },
            total_n: self.force(s, c),
        }
    }

    /// Run from `initial` for `steps` steps under `law`, handing sample 0
    /// and every step's sample to `observer`. Returns the final state.
    pub fn run<D, O>(&self, law: &mut D, initial: State, observer: &mut O) -> State
    where
        D: DamperLaw,
        O: Observer,
    {
        let [end] = OneDof::run_lanes(
            std::array::from_ref(self),
            std::array::from_mut(law),
            [initial],
            std::array::from_mut(observer),
        );
        end
    }

    /// Run `L` independent legs (each its own model, law, initial state and
    /// observer) side by side, step by step. Each lane does exactly what
    /// [`OneDof::run`] does, to the bit; interleaved, the CPU overlaps the
    /// lanes' step-to-step dependency chains, which bound a single run.
    /// Every lane must have the same number of steps. On this project's
    /// 2-core VM two lanes measured no faster than one and four slower (the
    /// lane state spills out of registers; `benches/campaign.rs`), so the
    /// campaigns land one at a time; [`OneDof::run`] is the one-lane case.
    pub fn run_lanes<const L: usize, D, O>(
        lanes: &[OneDof; L],
        laws: &mut [D; L],
        initial: [State; L],
        observers: &mut [O; L],
    ) -> [State; L]
    where
        D: DamperLaw,
        O: Observer,
    {
        assert!(
            lanes.iter().all(|m| m.steps == lanes[0].steps),
            "lanes must have the same number of steps"
        );
        #[cfg(target_arch = "x86_64")]
        if lanes.iter().any(|m| m.integrator == Integrator::StepMap)
            && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has FMA, checked just above.
            return unsafe { Self::run_lanes_fma(lanes, laws, initial, observers) };
        }
        Self::run_lanes_loop(lanes, laws, initial, observers)
    }

    /// The same loop compiled with hardware FMA. The step map's `mul_add`
    /// is exactly rounded with or without it, so results are the same bits
    /// on every machine; only the speed differs.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    unsafe fn run_lanes_fma<const L: usize, D, O>(
        lanes: &[OneDof; L],
        laws: &mut [D; L],
        initial: [State; L],
        observers: &mut [O; L],
    ) -> [State; L]
    where
        D: DamperLaw,
        O: Observer,
    {
        Self::run_lanes_loop(lanes, laws, initial, observers)
    }

    #[inline(always)]
    fn run_lanes_loop<const L: usize, D, O>(
        lanes: &[OneDof; L],
        laws: &mut [D; L],
        initial: [State; L],
        observers: &mut [O; L],
    ) -> [State; L]
    where
        D: DamperLaw,
        O: Observer,
    {
        let mut maps: [StepMapCache; L] = std::array::from_fn(|_| StepMapCache::default());
        let mut s = initial;
        // Yielding devices step their own way, with their internal state.
        let devices: [Device; L] = std::array::from_fn(|j| laws[j].device());
        let mut d = [DeviceState::default(); L];
        let mut c: [f64; L] = std::array::from_fn(|j| laws[j].coefficient(&strut(s[j])));
        for j in 0..L {
            observers[j].observe(&lanes[j].sample_device(0, s[j], &d[j], c[j], &devices[j]));
        }
        for i in 1..=lanes[0].steps {
            for j in 0..L {
                let model = &lanes[j];
                let sample = if devices[j].is_viscous() {
                    s[j] = match model.integrator {
                        Integrator::Stages => model.step(s[j], c[j]),
                        Integrator::StepMap => match maps[j].get(model, c[j]) {
                            Some(map) if !model.contact_clamp || map.stays_in_contact(s[j]) => {
                                map.apply(s[j])
                            }
                            _ => model.step(s[j], c[j]),
                        },
                    };
                    model.sample(i, s[j], c[j])
                } else {
                    let n = model.device_substeps(&devices[j], s[j].v);
                    (s[j], d[j]) = model.step_device(s[j], d[j], c[j], &devices[j], n);
                    model.sample_device(i, s[j], &d[j], c[j], &devices[j])
                };
                observers[j].observe(&sample);
                laws[j].clock(i as f64 * lanes[j].dt_s);
                c[j] = laws[j].coefficient(&strut(s[j]));
            }
        }
        s
    }
}

#[inline(always)]
fn strut(s: State) -> StrutState {
    StrutState {
        stroke: s.x,
        stroke_rate: s.v,
        body_rate: s.v,
    }
}

/// RK4 for one coefficient as an affine map, valid while no stage of the
/// step reaches the contact clamp.
#[derive(Debug, Clone, Copy)]
struct StepMap {
    c: f64,
    /// next = m * (x, v) + d
    m: [[f64; 2]; 2],
    d: [f64; 2],
    /// A lower bound on the positions of stages 2..4, x_j = a_x x + a_v v + b,
    /// as (min a_x, max |a_v|, min b): one check instead of three.
    stage_floor: [f64; 3],
}

impl StepMap {
    /// Built from the stage-by-stage step itself, applied to the basis
    /// vectors of the linear (unclamped) system: the same arithmetic, so it
    /// cannot drift from the reference.
    fn new(model: &OneDof, c: f64) -> Self {
        let lin = |x: f64, v: f64| model.rk4(State { x, v }, c, false, 0.0);
        let (ex, sx) = lin(1.0, 0.0);
        let (ev, sv) = lin(0.0, 1.0);
        let (d, sd) = model.rk4(State { x: 0.0, v: 0.0 }, c, false, model.gravity);
        let min = |a: [f64; 3]| a.into_iter().fold(f64::INFINITY, f64::min);
        let max_abs = |a: [f64; 3]| a.into_iter().map(f64::abs).fold(0.0, f64::max);
        StepMap {
            c,
            m: [[ex.x, ev.x], [ex.v, ev.v]],
            d: [d.x, d.v],
            stage_floor: [min(sx), max_abs(sv), min(sd)],
        }
    }

    #[inline(always)]
    fn apply(&self, s: State) -> State {
        State {
            x: self.m[0][0].mul_add(s.x, self.m[0][1].mul_add(s.v, self.d[0])),
            v: self.m[1][0].mul_add(s.x, self.m[1][1].mul_add(s.v, self.d[1])),
        }
    }

    /// True when every stage of the step from `s` is clear of the clamp.
    /// Conservative: for x >= 0, every stage position is at least
    /// min(a_x) x - max|a_v| |v| + min(b).
    #[inline(always)]
    fn stays_in_contact(&self, s: State) -> bool {
        let [ax, av, b] = self.stage_floor;
        (s.x >= CLAMP_MARGIN_M) & (ax.mul_add(s.x, (-av).mul_add(s.v.abs(), b)) >= CLAMP_MARGIN_M)
    }
}

/// Maps for the first two coefficients a run uses (the two states of a
/// skyhook, or one passive c). A law that varies c continuously finds its
/// coefficient here rarely and steps by stages.
#[derive(Debug, Default)]
struct StepMapCache {
    maps: [Option<StepMap>; 2],
    /// The slot that hit last: a skyhook stays in one state for many steps.
    last: usize,
}

impl StepMapCache {
    #[inline(always)]
    fn get(&mut self, model: &OneDof, c: f64) -> Option<&StepMap> {
        let hits = |m: &Option<StepMap>| m.as_ref().is_some_and(|m| m.c.to_bits() == c.to_bits());
        if !hits(&self.maps[self.last]) {
            let other = 1 - self.last;
            if !hits(&self.maps[other]) {
                let free = self.maps.iter().position(Option::is_none)?;
                self.maps[free] = Some(StepMap::new(model, c));
                self.last = free;
            } else {
                self.last = other;
            }
        }
        self.maps[self.last].as_ref()
    }
}

/// A 1-DOF landing: the model and initial state for one vehicle leg in one
/// scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneDofLanding {
    pub model: OneDof,
    pub initial: State,
    pub sizing: StrutSizing,
    /// The vehicle's gear's stroke limit, where it has a gear: the leg has
    /// bottomed out when its stroke reaches it.
    pub stroke_limit_m: Option<f64>,
}

impl OneDofLanding {
    /// x(0) = 0 at first contact, x'(0) = v cos(tilt); the ground in series
    /// with the leg.
    pub fn new(vehicle: &Vehicle, scenario: &Scenario) -> Self {
        let sizing = vehicle.leg_sizing(scenario);
        OneDofLanding {
            model: OneDof {
                mass_kg: vehicle.leg.mass_kg,
                stiffness_n_per_m: sizing.effective_stiffness_n_per_m,
                gravity: scenario.gravity_m_per_s2(),
                contact_clamp: true,
                dt_s: scenario.sim.dt_s,
                steps: scenario.sim.steps_or(STUDY_DURATION_S),
                integrator: Integrator::default(),
            },
            initial: State {
                x: 0.0,
                v: scenario.vertical_velocity_mps(),
            },
            sizing,
            stroke_limit_m: vehicle.gear.as_ref().map(|g| g.stroke_limit_m()),
        }
    }

    /// Land with the `kind` law of `dampers`, passing every sample to
    /// `observer` too.
    pub fn run_observed<O: Observer + ?Sized>(
        &self,
        dampers: &DamperSettings,
        kind: DamperKind,
        observer: &mut O,
    ) -> LandingRun {
        let mut law = dampers.build(kind, &self.sizing);
        let (c_min, c_max) = law.bounds();
        let mut metrics =
            LegMetricsAccumulator::new(self.model.stiffness_n_per_m, self.model.static_stroke_m())
                .with_stroke_limit(self.stroke_limit_m);
        self.model
            .run(&mut law, self.initial, &mut (&mut metrics, observer));
        LandingRun {
            damper: kind,
            c_min_ns_per_m: c_min,
            c_max_ns_per_m: c_max,
            legs: vec![metrics.finish()],
            carried_mass_kg: self.model.mass_kg,
            gravity_m_per_s2: self.model.gravity,
            vehicle: None,
            force_limit: law.force_limit(),
            members: Vec::new(),
        }
    }

    /// Land `L` landings side by side (see [`OneDof::run_lanes`]): the
    /// same figures as landing each alone, to the bit, in less time per
    /// landing. Every landing must have the same number of steps.
    pub fn run_lanes<const L: usize>(
        jobs: [(&OneDofLanding, &DamperSettings, DamperKind); L],
    ) -> [LandingRun; L] {
        let mut laws = jobs.map(|(l, d, k)| d.build(k, &l.sizing));
        let mut metrics = jobs.map(|(l, _, _)| {
            LegMetricsAccumulator::new(l.model.stiffness_n_per_m, l.model.static_stroke_m())
                .with_stroke_limit(l.stroke_limit_m)
        });
        OneDof::run_lanes(
            &jobs.map(|j| j.0.model),
            &mut laws,
            jobs.map(|j| j.0.initial),
            &mut metrics,
        );
        std::array::from_fn(|j| {
            let (c_min, c_max) = laws[j].bounds();
            LandingRun {
                damper: jobs[j].2,
                c_min_ns_per_m: c_min,
                c_max_ns_per_m: c_max,
                legs: vec![metrics[j].finish()],
                carried_mass_kg: jobs[j].0.model.mass_kg,
                gravity_m_per_s2: jobs[j].0.model.gravity,
                vehicle: None,
                force_limit: laws[j].force_limit(),
                members: Vec::new(),
            }
        })
    }

    pub fn run(&self, dampers: &DamperSettings, kind: DamperKind) -> LandingRun {
        self.run_observed(dampers, kind, &mut NoObserver)
    }

    /// Refuse a landing RK4 cannot step: dt times the leg's fastest rate,
    /// |lambda| of m x'' + c x' + k x = 0 under the law's largest
    /// coefficient, must stay under [`RK4_STEP_LIMIT`]. Past it the run
    /// blows up silently (a 1e8 N s/m passive damper printed 2.9e302 kN).
    pub fn check_stable(&self, dampers: &DamperSettings, kind: DamperKind) -> Result<(), Error> {
        if !kind.on_spring() {
            return Err(Error::Usage(format!(
                "the {} law replaces the leg's spring and damper with a crushable absorber: it \
                 lands on the 3D model (--model 3d); the 1-DOF leg is the study's spring-damper",
                kind.name()
            )));
        }
        dampers.check_sized(kind, &self.sizing)?;
        let (_, c) = dampers.build(kind, &self.sizing).bounds();
        let (m, k, h) = (
            self.model.mass_kg,
            self.model.stiffness_n_per_m,
            self.model.dt_s,
        );
        let rate = fastest_rate(m, k, c);
        if h * rate <= RK4_STEP_LIMIT {
            return Ok(());
        }
        let coefficient = match kind {
            DamperKind::Passive => "damper.passive.c_ns_per_m (--c-passive)",
            _ => "the MR c_max (--c-max, --zeta)",
        };
        Err(Error::Usage(format!(
            "the 1-DOF RK4 step cannot follow this leg: dt x its fastest rate = {} s x {rate:.4e} /s \
             = {:.3e}, over the {RK4_STEP_LIMIT} RK4 is stable to (the {} law's c = {c:.4e} N s/m on \
             m = {} kg, k_eff = {k:.4e} N/m); lower {coefficient} or --dt, or raise leg.mass_kg",
            number(h),
            h * rate,
            kind.name(),
            number(m)
        )))
    }

    /// Refuse a study of this leg RK4 cannot step: each of `laws` on
    /// `dampers`, and the passive law at each of `passive_cs` (N s/m).
    pub fn check_laws(
        &self,
        dampers: &DamperSettings,
        laws: &[DamperKind],
        passive_cs: &[f64],
    ) -> Result<(), Error> {
        for &kind in laws {
            self.check_stable(dampers, kind)?;
        }
        for &c in passive_cs {
            let mut d = dampers.clone();
            d.passive.c_ns_per_m = c;
            self.check_stable(&d, DamperKind::Passive).map_err(|e| {
                Error::Usage(format!(
                    "the study lands the passive damper at c = {} N s/m (its own sweep, whatever \
                     --c-passive says), and {e}",
                    number(c)
                ))
            })?;
        }
        Ok(())
    }

    /// Refuse `landings` traced runs of this landing if their samples
    /// (and a recording of them, if `recorded`) would not fit in the memory
    /// free now.
    pub fn check_memory(&self, landings: usize, recorded: bool) -> Result<(), Error> {
        crate::memory::check_fits(
            self.model.steps + 1,
            landings * std::mem::size_of::<LegSample>(),
            crate::memory::OVERHEAD_1DOF,
            recorded,
        )
    }

    /// Land and keep the trace.
    pub fn run_traced(&self, dampers: &DamperSettings, kind: DamperKind) -> (LandingRun, Trace) {
        let mut trace = Trace::with_capacity(self.model.steps + 1);
        let run = self.run_observed(dampers, kind, &mut trace);
        (run, trace)
    }
}

/// Discards samples.
pub struct NoObserver;

impl Observer for NoObserver {
    #[inline(always)]
    fn observe(&mut self, _: &LegSample) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    fn landing(integrator: Integrator) -> OneDofLanding {
        let mut l = OneDofLanding::new(&Vehicle::study_leg(), &Scenario::nominal());
        l.model.integrator = integrator;
        l
    }

    /// The step map and the stages agree sample by sample, to rounding, for
    /// both laws, including a bouncing run that crosses the clamp.
    #[test]
    fn step_map_matches_the_stages() {
        let dampers = Vehicle::study_leg().damper;
        for v0 in [3.0, 40.0] {
            for kind in [DamperKind::Mr, DamperKind::Passive] {
                let mut fast = landing(Integrator::StepMap);
                let mut reference = landing(Integrator::Stages);
                fast.initial.v = v0;
                reference.initial.v = v0;
                let (_, a) = fast.run_traced(&dampers, kind);
                let (_, b) = reference.run_traced(&dampers, kind);
                let mut left_ground = false;
                for (p, q) in a.samples.iter().zip(&b.samples) {
                    left_ground |= q.stroke_m < 0.0;
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-11 * (1.0 + b.abs());
                    assert!(close(p.stroke_m, q.stroke_m), "{p:?} vs {q:?}");
                    assert!(
                        close(p.stroke_rate_mps, q.stroke_rate_mps),
                        "{p:?} vs {q:?}"
                    );
                    assert_eq!(p.c_ns_per_m, q.c_ns_per_m);
                }
                // 40 m/s on the MR damper bounces off: the clamp path is exercised.
                if v0 == 40.0 && kind == DamperKind::Mr {
                    assert!(left_ground, "expected a bounce at {v0} m/s");
                }
            }
        }
    }
}
