//! The full 3D landing: a rigid booster on N legs, each leg a foot on a
//! prismatic strut whose force is the project's own spring plus damper law
//! (the same laws and devices as the 1-DOF model), on compliant or rigid
//! ground with Coulomb friction.
//!
//! Split as MuJoCo splits a model from its data: [`ThreeDModel`] is the
//! static description resolved from a vehicle and a scenario; an engine
//! steps it ([`engine`]: one trait, one run loop, the shared [`Frame`]):
//!
//! - [`rapier`] (the default): the body and feet are Rapier bodies, the
//!   struts Rapier prismatic joints, every contact of the vehicle with the
//!   ground found by Rapier's collision pipeline;
//! - [`reduced`]: touchdown's own step in reduced coordinates (the body's
//!   six and one stroke per leg), the struts held exactly, every foot's
//!   friction solved together: the fast, exact cross-check.
//!
//! Grounds are one type per model and one shape per room ([`ground`]),
//! shared by both; the guide's 3D page (docs/guide/three-d.md) holds the
//! two against each other.

pub mod engine;
pub mod figures;
pub mod ground;
pub mod linkage;
pub mod rapier;
pub mod reduced;
pub mod stability;
pub mod strut;

use crate::damper::{
    Damper, DamperKind, DamperLaw, DamperSettings, Device, ForceLimitOutcome, StrutSizing,
};
use crate::description::scenario::DECIDE_BOUND_S;
use crate::description::{
    EngineKind, Footpad, Gear, GearSpec, GroundModel, GroundSpec, Scenario, Vehicle, VelocityFrame,
};
use crate::error::Error;
pub use crate::metrics::EnergyAudit;
use crate::model::LandingRun;
use ground::{Ground, Plane, Terrain};
pub use parry3d_f64::math::{Pose, Rotation, Vector};
pub use rapier::{PadJoints, RapierLanding};
pub use reduced::ReducedLanding;
use strut::{StrutForce, StrutGeometry};

/// The resolved, static description of a 3D landing.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeDModel {
    pub struts: Vec<StrutGeometry>,
    pub body_mass_kg: f64,
    /// Principal moments of inertia about the centre of mass (kg m^2).
    pub body_inertia: Vector,
    /// Centre of mass in the body frame (m); the body origin is the centre
    /// of the hip plane.
    pub body_com: Vector,
    pub body_radius_m: f64,
    pub body_height_m: f64,
    /// The engine nozzle under the base whose clearance is reported.
    pub nozzle: Option<crate::description::vehicle::Nozzle>,
    /// The mass at a leg's foot (kg): a strut's foot, a mechanism's pad
    /// with its piston.
    pub foot_mass_kg: f64,
    /// How far the foot's centre (a mechanism's pad joint) stands above
    /// the ground it rests on (m).
    pub foot_radius_m: f64,
    pub footpad: Footpad,
    /// The reported strut's stroke to its stop (m).
    pub stroke_limit_m: f64,
    /// A gear whose legs are mechanisms (cantilever, inverted tripod):
    /// `struts` then holds each leg's reported strut (the primary, the
    /// tripod's strut) with its pad as the foot.
    pub linkage: Option<linkage::Linkage>,
    /// The strut's spring: k, or k_eff on the series ground (N/m).
    pub strut_stiffness_n_per_m: f64,
    /// The ground the feet stand on, built: its model, friction and
    /// stiffness ([`Ground::describe`]).
    pub ground: Ground,
    /// The ground's shape: flat, the scenario's slope, or its terrain.
    pub terrain: Terrain,
    /// Body pose and velocity at touchdown (every body starts with the same
    /// linear velocity and no rotation rate).
    pub initial_pose: Pose,
    pub initial_velocity: Vector,
    /// A steady push on the body's centre of mass besides gravity: a gust,
    /// or a test of friction; none unless a study sets one.
    pub push: Option<Push>,
    /// Gravity where it lands (m/s^2), straight down the world's z.
    pub gravity_m_per_s2: f64,
    pub dt_s: f64,
    /// The engine that steps it.
    pub engine: EngineKind,
    /// Physics steps per sample with the viscous device, as the engine
    /// needs them (a device may ask for more: [`ThreeDModel::substeps_with`]).
    pub substeps: usize,
    /// Samples to run: all of them, or (`until_decided`) at most this many,
    /// stopping once the outcome is upright or tipped.
    pub steps: usize,
    pub until_decided: bool,
    /// How each strut's damper law is sized: the 1-DOF leg it stands for.
    pub sizing: StrutSizing,
}

/// What the 3D model reads of a gear of any kind: each leg as a strut
/// (the strut, the primary, the tripod's strut) with its foot (the pad),
/// and for a mechanism its parts.
struct GearView {
    legs: usize,
    struts: Vec<StrutGeometry>,
    foot_radius_m: f64,
    foot_mass_kg: f64,
    footpad: Footpad,
    stroke_limit_m: f64,
    linkage: Option<linkage::Linkage>,
}

impl GearView {
    fn of(gear: &GearSpec, engine: EngineKind) -> Result<Self, Error> {
        let linkage = match gear {
            GearSpec::Strut(g) => return Ok(Self::strut(g)),
            GearSpec::Cantilever(c) => linkage::Linkage::cantilever(c),
            GearSpec::InvertedTripod(t) => linkage::Linkage::tripod(t),
        };
        if engine == EngineKind::Reduced {
            return Err(Error::Usage(format!(
                "a {} gear is a mechanism of several bodies and joints per leg; the reduced \
                 step's legs are one stroke each and cannot land it: land it with --engine \
                 rapier (the default)",
                gear.kind()
            )));
        }
        let struts = linkage
            .legs
            .iter()
            .map(|l| {
                let (hip, axis) = l.reported();
                StrutGeometry {
                    hip,
                    axis,
                    extended_foot: l.pad(),
                }
            })
            .collect();
        Ok(GearView {
            legs: linkage.legs.len(),
            struts,
            foot_radius_m: linkage.pad.standoff_m(),
            foot_mass_kg: linkage.pad_mass_kg,
            footpad: linkage.pad.footpad,
            stroke_limit_m: gear.stroke_limit_m(),
            linkage: Some(linkage),
        })
    }

    fn strut(gear: &Gear) -> Self {
        let splay = gear.splay_deg.to_radians();
        let struts = (0..gear.legs)
            .map(|i| {
                let (s, c) = gear.azimuth_rad(i).sin_cos();
                let hip = Vector::new(gear.hip_radius_m * c, gear.hip_radius_m * s, 0.0);
                let axis = Vector::new(splay.sin() * c, splay.sin() * s, -splay.cos());
                StrutGeometry {
                    hip,
                    axis,
                    extended_foot: hip + axis * gear.extended_length_m,
                }
            })
            .collect();
        GearView {
            legs: gear.legs,
            struts,
            foot_radius_m: gear.foot_radius_m,
            foot_mass_kg: gear.foot_mass_kg,
            footpad: gear.footpad,
            stroke_limit_m: gear.stroke_limit_m,
            linkage: None,
        }
    }
}

/// The most h w a physics step may span of a mode an engine steps
/// explicitly (symplectic Euler, stable below 2): 0.5 keeps its phase to 1%
/// (the booster's foot on its strut, h w = 0.055 at 1 ms, takes one step a
/// sample).
pub const MODE_STEP: f64 = 0.5;

/// The most physics steps a sample may take: a 3 s landing at 1 ms is
/// then 300,000 steps, about a second on the reduced step.
pub const MAX_PHYSICS_STEPS: usize = 100;

/// Physics steps per sample of `dt_s` for a mode of `omega` (rad/s) stepped
/// explicitly: one, or as many as keep h w under [`MODE_STEP`]; `Err` with
/// the count it would need past [`MAX_PHYSICS_STEPS`] (the engine says why).
pub fn mode_steps(dt_s: f64, omega: f64) -> Result<usize, f64> {
    let steps = (dt_s * omega / MODE_STEP).ceil().max(1.0);
    if steps.is_finite() && steps <= MAX_PHYSICS_STEPS as f64 {
        Ok(steps as usize)
    } else {
        Err(steps)
    }
}

/// Where the body's origin goes for the lowest foot (`feet`, from the
/// origin) to just touch the ground: on a plane with nothing on it, in
/// closed form (the foot nearest the plane, its bottom on it); on a
/// terrain, by Newton's method on the deepest foot's depth along the
/// vertical, from every foot's bottom on the ground under its centre.
fn touching_origin(terrain: &Terrain, feet: &[Vector], radius: f64) -> Result<Vector, Error> {
    if let Some(plane) = terrain.as_plane() {
        let lowest = feet
            .iter()
            .map(|f| f.dot(plane.normal))
            .fold(f64::INFINITY, f64::min);
        return Ok(Vector::new(0.0, 0.0, (radius - lowest) / plane.normal.z));
    }
    // Newton starts with every foot above the ground and above every
    // rock's top, and comes down onto what each meets first: started with
    // a foot inside a rock taller than its base is wide, below the centre
    // of the rock's sphere, the rock's normal there points down and Newton
    // went down with it, burying the foot.
    let rock_top = terrain
        .rocks
        .iter()
        .map(|r| r.centre.z + r.sphere_radius_m)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut z = f64::NEG_INFINITY;
    for (i, f) in feet.iter().enumerate() {
        let Some(ground) = terrain.height_at(f.x, f.y) else {
            return Err(terrain.off_grid(&format!("leg {i}'s foot at touchdown"), f.x, f.y));
        };
        z = z.max(ground.max(rock_top) + radius - f.z);
    }
    // The nearest ground is within the feet's height range of the terrain.
    let reach = 1e3;
    for _ in 0..100 {
        let (depth, slope) = feet
            .iter()
            .map(|f| terrain.touch(*f + Vector::Z * z, radius, reach))
            .map(|t| (t.depth, t.normal.z))
            .fold(
                (f64::NEG_INFINITY, 1.0),
                |a, b| if b.0 > a.0 { b } else { a },
            );
        z += depth / slope;
        if depth.abs() < 1e-12 {
            break;
        }
    }
    Ok(Vector::new(0.0, 0.0, z))
}

impl ThreeDModel {
    /// The model of `vehicle` landing in `scenario` on the ground model and
    /// friction the scenario names, or else the vehicle's.
    pub fn resolved(vehicle: &Vehicle, scenario: &Scenario) -> Result<Self, Error> {
        Self::on(vehicle, scenario, &vehicle.ground.resolved(scenario))
    }

    /// The model on the vehicle's ground under `ground_model` with
    /// friction `mu`, whatever the scenario names.
    pub fn new(
        vehicle: &Vehicle,
        scenario: &Scenario,
        ground_model: GroundModel,
        mu: f64,
    ) -> Result<Self, Error> {
        let ground = vehicle.ground.with_model(ground_model).with_mu(mu);
        Self::on(vehicle, scenario, &ground)
    }

    /// The model on `ground`, under the scenario's site stiffness.
    pub fn on(vehicle: &Vehicle, scenario: &Scenario, ground: &GroundSpec) -> Result<Self, Error> {
        let (body, gear) = vehicle.three_d()?;
        let view = GearView::of(gear, scenario.sim.engine)?;
        let n = view.legs;
        let k = vehicle.leg.stiffness_n_per_m;
        let kg = scenario.ground_stiffness_n_per_m();
        let on_stage = view.linkage.as_ref().map_or(0.0, |l| l.on_stage_kg);
        let body_mass = n as f64 * vehicle.leg.mass_kg + on_stage;
        let (r, h) = (body.radius_m, body.height_m);
        let lateral = body_mass * (3.0 * r * r + h * h) / 12.0;
        let body_inertia = match body.inertia_kg_m2 {
            Some([x, y, z]) => Vector::new(x, y, z),
            None => Vector::new(lateral, lateral, body_mass * r * r / 2.0),
        };
        if view.linkage.is_some() && ground.model() == GroundModel::Series {
            return Err(Error::Usage(format!(
                "a {} gear's pads land on the contact or soil ground, which push back on each \
                 pad; the series ground folds the ground into a single strut's spring: pass \
                 --ground-model contact or soil",
                gear.kind()
            )));
        }
        let struts = view.struts;
        let mut linkage = view.linkage;
        if let (Some(l), GearSpec::Cantilever(c)) = (linkage.as_mut(), gear) {
            let secondary = l.secondary.as_mut().expect("a cantilever has secondaries");
            if let Some(kind) = c.secondary.damper {
                let k = secondary.spring.stiffness_n_per_m();
                // The secondary's law sized for its own spring, on the
                // leg's share of the mass, held for the model's step.
                let sizing = StrutSizing {
                    mass_kg: vehicle.leg.mass_kg,
                    stiffness_n_per_m: k,
                    effective_stiffness_n_per_m: k,
                    spring_n_per_m: k,
                    dt_s: scenario.sim.dt_s,
                    gravity_m_per_s2: scenario.gravity_m_per_s2(),
                };
                vehicle.damper.check_sized(kind, &sizing).map_err(|e| {
                    Error::Usage(format!(
                        "gear.secondary.damper: on the secondary's spring, {e}"
                    ))
                })?;
                secondary.law = Some(vehicle.damper.build(kind, &sizing));
            }
        }

        // Attitude: tilt about the horizontal axis z x d, d the azimuth the
        // tilt lowers (0 = toward leg 0), so that side goes down first.
        let psi = scenario.tilt_azimuth_deg.to_radians();
        let down = Vector::new(psi.cos(), psi.sin(), 0.0);
        let rotation =
            Rotation::from_axis_angle(Vector::Z.cross(down), scenario.tilt_deg.to_radians());
        let plane = Plane::sloped(scenario.slope_deg, scenario.slope_azimuth_deg);
        let terrain = Terrain::new(plane, &scenario.terrain)?;
        let feet: Vec<Vector> = struts.iter().map(|s| rotation * s.extended_foot).collect();
        let origin = touching_origin(&terrain, &feet, view.foot_radius_m)?;
        let axis_world = rotation * Vector::Z;
        // A body set down inside the ground or a rock (a rock under it
        // taller than the legs hold the base up) is no landing to start.
        if let Some(gap) = terrain.disc_clearance(origin, axis_world, r, 0.0)
            && gap < 0.0
        {
            return Err(Error::Usage(format!(
                "at touchdown, with its feet on the ground, the body's base would be {:.3} m \
                 inside the terrain under it (a rock or relief higher than the legs hold the \
                 base, {:.3} m over the ground under the feet): move or lower it \
                 (terrain.rocks, the heightfield), or land elsewhere on it",
                -gap,
                feet.iter().map(|f| -f.z).fold(f64::NEG_INFINITY, f64::max) + view.foot_radius_m
            )));
        }
        let drift = scenario.drift_azimuth_deg.to_radians();
        let initial_velocity = match scenario.velocity_frame {
            VelocityFrame::Body => -axis_world * scenario.velocity_mps,
            VelocityFrame::Vertical => -Vector::Z * scenario.velocity_mps,
        } + Vector::new(drift.cos(), drift.sin(), 0.0) * scenario.drift_mps;

        let ground = Ground::new(ground, kg, view.foot_mass_kg);
        let strut_k = ground.strut_stiffness_n_per_m(k);
        let engine = scenario.sim.engine;
        let substeps = match engine {
            EngineKind::Reduced => {
                reduced::physics_steps(scenario.sim.dt_s, strut_k, view.foot_mass_kg, body_mass)?
            }
            EngineKind::Rapier => rapier::physics_steps(
                scenario.sim.dt_s,
                strut_k,
                ground.stiffest_n_per_m(),
                view.foot_mass_kg,
            )?,
        };
        Ok(ThreeDModel {
            struts,
            body_mass_kg: body_mass,
            body_inertia,
            body_com: Vector::new(0.0, 0.0, body.com_height_m),
            body_radius_m: r,
            body_height_m: h,
            nozzle: body.nozzle,
            foot_mass_kg: view.foot_mass_kg,
            foot_radius_m: view.foot_radius_m,
            footpad: view.footpad,
            stroke_limit_m: view.stroke_limit_m,
            linkage,
            strut_stiffness_n_per_m: strut_k,
            ground,
            terrain,
            initial_pose: Pose::from_parts(origin, rotation),
            initial_velocity,
            push: None,
            gravity_m_per_s2: scenario.gravity_m_per_s2(),
            dt_s: scenario.sim.dt_s,
            engine,
            substeps,
            steps: scenario.sim.steps_or(DECIDE_BOUND_S),
            until_decided: scenario.sim.duration_s.is_none(),
            // The study's k_eff sizes the MR law on every ground.
            sizing: StrutSizing {
                spring_n_per_m: strut_k,
                dt_s: scenario.sim.dt_s / substeps as f64,
                ..vehicle.leg_sizing(scenario)
            },
        })
    }

    pub fn legs(&self) -> usize {
        self.struts.len()
    }

    /// Gravity's pull, as a vector (m/s^2).
    pub fn gravity(&self) -> Vector {
        Vector::new(0.0, 0.0, -self.gravity_m_per_s2)
    }

    /// The body's kinetic energy at a sample (J): its centre of mass's
    /// motion and its turn about it.
    pub fn body_kinetic_j(&self, f: &Frame) -> f64 {
        let spin = f.pose.rotation.inverse() * f.angvel;
        0.5 * self.body_mass_kg * f.com_velocity.length_squared()
            + 0.5 * (self.body_inertia * spin).dot(spin)
    }

    /// How far clear of a foot moving at `speed` the ground is looked for
    /// (m): more than twice what it moves in a sample, and 5 cm.
    #[inline]
    pub fn reach_m(&self, speed: f64) -> f64 {
        0.05 + 2.0 * speed * self.dt_s
    }

    /// The first leg whose foot has left the terrain's grid, if one has.
    pub fn leg_off_terrain(&self, frame: &Frame) -> Option<usize> {
        frame.legs.iter().position(|l| !self.terrain.covers(l.foot))
    }

    /// Physics steps per sample for struts on `devices`: the most any of
    /// them asks for. A honeycomb's elastic rate takes the leg spring's
    /// place in the foot's mode, and as many steps as that mode needs.
    pub fn substeps_with(&self, devices: &[Device]) -> usize {
        devices
            .iter()
            .map(|d| match d {
                Device::Crush(_) => {
                    let k = strut::StrutSpring::new(self, d).stiffness_n_per_m();
                    let omega = (k / self.foot_mass_kg).sqrt();
                    mode_steps(self.dt_s, omega)
                        .unwrap_or(MAX_PHYSICS_STEPS)
                        .max(self.substeps)
                }
                d => self.substeps * d.physics_steps_3d(),
            })
            .max()
            .unwrap_or(self.substeps)
    }

    /// The spin inertia a foot adds to the body's (kg m^2): a rigid sphere
    /// turns with the body; a ball-jointed pad does not.
    pub fn foot_spin_inertia(&self) -> f64 {
        match self.footpad {
            Footpad::Rigid => 0.4 * self.foot_mass_kg * self.foot_radius_m.powi(2),
            Footpad::Ball => 0.0,
        }
    }
}

/// A force on the body's centre of mass from a moment on, growing linearly
/// to its full value over `ramp_s` and held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    pub force_n: Vector,
    pub from_s: f64,
    pub ramp_s: f64,
}

impl Push {
    /// The force at time `t` (N).
    pub fn at(&self, t: f64) -> Vector {
        let x = if self.ramp_s > 0.0 {
            (t - self.from_s) / self.ramp_s
        } else if t >= self.from_s {
            1.0
        } else {
            0.0
        };
        self.force_n * x.clamp(0.0, 1.0)
    }
}

/// One leg at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegFrame {
    pub state: crate::damper::StrutState,
    pub force: StrutForce,
    pub hip: Vector,
    pub foot: Vector,
    /// Ground normal force on the foot (N).
    pub ground_normal_n: f64,
    /// The ground's unit normal where the foot meets it (up on flat ground).
    pub ground_normal: Vector,
    /// Friction force of the ground on the foot (N), in the ground plane.
    pub friction_n: Vector,
    /// Constraint force of the joint across the strut axis (N).
    pub side_load_n: f64,
    pub in_contact: bool,
    /// A crushable strut's compression crushed so far (m); none on a
    /// strut with a spring.
    pub crushed_m: Option<f64>,
}

/// The whole vehicle at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub t_s: f64,
    /// Body pose (origin at the hip-plane centre).
    pub pose: Pose,
    pub com: Vector,
    pub com_velocity: Vector,
    pub angvel: Vector,
    /// The ground's normal force on the body's hull (N): none on an engine
    /// whose body does not meet the ground.
    pub hull_normal_n: f64,
    /// Each leg's, in leg order; held in the sample up to four legs, so a
    /// landing's thousands of samples are one allocation.
    pub legs: Legs,
    /// A mechanism gear's every strut (empty, and unallocated, for a gear
    /// of single struts).
    pub members: Vec<linkage::MemberFrame>,
}

/// A sample's legs.
pub type Legs = smallvec::SmallVec<[LegFrame; 4]>;

impl Frame {
    /// Angle of the body axis from the vertical (deg).
    pub fn tilt_deg(&self) -> f64 {
        tilt_deg_of(self.uprightness())
    }

    /// The cosine of the tilt: the body axis's vertical component.
    pub fn uprightness(&self) -> f64 {
        (self.pose.rotation * Vector::Z).z
    }

    /// Whether the body axis is tilted past `deg` from the vertical: its
    /// cosine compared, no arc cosine (the checks run every step).
    pub fn tilted_past(&self, deg: f64) -> bool {
        self.uprightness() < deg.to_radians().cos()
    }
}

/// The tilt (deg) whose cosine is `uprightness`.
pub fn tilt_deg_of(uprightness: f64) -> f64 {
    uprightness.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Land `model` with the `kind` law of `dampers` on every strut.
impl ThreeDModel {
    /// Refuse `landings` landings of this model if their frames (and a
    /// recording of them, if `recorded`) would not fit in the memory free
    /// now.
    pub fn check_memory(&self, landings: usize, recorded: bool) -> Result<(), Error> {
        // Up to four legs live in the sample; more go on the heap, all.
        let spilled = if self.legs() > 4 { self.legs() } else { 0 };
        // A mechanism's struts are on the heap, every sample.
        let struts = self.linkage.as_ref().map_or(0, |l| {
            l.legs.len() * if l.secondary.is_some() { 3 } else { 1 }
        });
        let frame = std::mem::size_of::<Frame>()
            + spilled * std::mem::size_of::<LegFrame>()
            + struts * std::mem::size_of::<linkage::MemberFrame>();
        use crate::memory::{OVERHEAD_3D, check_fits};
        check_fits(self.steps + 1, landings * frame, OVERHEAD_3D, recorded)
    }
}

pub fn land(
    model: &ThreeDModel,
    dampers: &DamperSettings,
    kind: DamperKind,
) -> (LandingRun, Vec<Frame>) {
    // The law holds its coefficient for one physics step: size it for the
    // step its own device asks for.
    let device = dampers.build(kind, &model.sizing).device;
    let sizing = StrutSizing {
        dt_s: model.dt_s / model.substeps_with(&[device]) as f64,
        ..model.sizing
    };
    let mut laws: Vec<Damper> = (0..model.legs())
        .map(|_| dampers.build(kind, &sizing))
        .collect();
    let bounds = laws[0].bounds();
    use engine::Engine;
    let ((frames, audit), hull) = match model.engine {
        EngineKind::Rapier if model.linkage.is_some() => (
            engine::run(rapier::linkage::LinkageLanding::new(model), &mut laws),
            rapier::linkage::LinkageLanding::HULL_CONTACT,
        ),
        EngineKind::Reduced => (
            engine::run(ReducedLanding::new(model), &mut laws),
            ReducedLanding::HULL_CONTACT,
        ),
        EngineKind::Rapier => (
            engine::run(RapierLanding::new(model), &mut laws),
            RapierLanding::HULL_CONTACT,
        ),
    };
    let mut run = LandingRun {
        force_limit: ForceLimitOutcome::sum(laws.iter().map(DamperLaw::force_limit)),
        ..figures::figures(model, &frames, audit, kind, bounds, hull)
    };
    if let Device::Crush(c) = device {
        for leg in &mut run.legs {
            leg.crush_left_m = leg
                .crushed_m
                .map(|crushed| (c.compression_stroke_m() - crushed).max(0.0));
        }
    }
    (run, frames)
}
