//! One 3D landing stepping: the mutable data of a [`ThreeDModel`], as
//! MuJoCo's `mjData` is to its `mjModel`.
//!
//! The vehicle is a rigid body on N prismatic legs in reduced coordinates:
//! the body's pose and velocity (v of its centre of mass, w) and one stroke
//! and stroke rate per leg; a foot moves with the body and along its strut,
//! so the joints hold exactly and need no solver. Each step runs in named
//! stages, as JSBSim's `FGLGear` and MuJoCo's `mj_step` read:
//!
//! 1. [`kinematics`](ReducedLanding::kinematics): where each foot, hip and
//!    strut axis is, and where each foot touches the ground (done at the
//!    end of the step before, for the next);
//! 2. [`choose_coefficients`](ReducedLanding::choose_coefficients) and
//!    [`strut_forces`](ReducedLanding::strut_forces): each law's coefficient
//!    from the strut's state at the step's start, then each device's force;
//! 3. [`assemble`](ReducedLanding::assemble): the step's matrix (mass plus
//!    the implicit stiffness and damping of the struts) and its right-hand
//!    side (gravity, the struts, the motion's own inertial forces);
//! 4. [`solve_contacts`](ReducedLanding::solve_contacts): the ground's
//!    normal forces and the end stops (implicit springs, active where they
//!    push), then Coulomb friction of all feet together;
//! 5. [`book`](ReducedLanding::book): the forces each leg felt and the work
//!    each force did, on the step's start kinematics;
//! 6. [`integrate`](ReducedLanding::integrate): positions from the new
//!    velocities (semi-implicit Euler).
//!
//! Stiff forces are linearly implicit (the force at the step's end, to first
//! order), so a stiff ground, a large damping coefficient or a light foot
//! stay stable at any step. The strut springs are explicit, as symplectic
//! Euler has them: they set the body's bounce, which an implicit spring
//! would damp; the model takes steps short enough for the foot's mode on
//! its spring (`physics_steps` in the model).

pub mod friction;
mod linalg;

use super::engine::Engine;
use super::ground::{NormalLaw, RigidGround, Touch};
use super::strut::{StrutForce, StrutSpring};
use super::{Frame, LegFrame, MAX_PHYSICS_STEPS, MODE_STEP, ThreeDModel, mode_steps};
use crate::damper::device::{DeviceState, ImplicitForce};
use crate::damper::{Damper, DamperLaw, Device, StrutState};
use crate::description::Footpad;
use crate::error::Error;
use crate::metrics::EnergyAudit;
use friction::{FrictionProblem, FrictionSolver};
use linalg::{ArrowSystem, Projected, Row};
use parry3d_f64::math::{Matrix, Pose, Rotation, Vector};

/// Physics steps per sample: one, or as many as the foot's mode on its
/// strut spring needs (the ground, the end stops and the dampers are
/// implicit and ask for none); refused past [`MAX_PHYSICS_STEPS`].
pub fn physics_steps(
    dt_s: f64,
    strut_k: f64,
    foot_mass_kg: f64,
    body_mass_kg: f64,
) -> Result<usize, Error> {
    let reduced = foot_mass_kg * body_mass_kg / (foot_mass_kg + body_mass_kg);
    let omega = (strut_k / reduced).sqrt();
    let steps = match mode_steps(dt_s, omega) {
        Ok(steps) => return Ok(steps),
        Err(steps) => steps,
    };
    use crate::field::number;
    Err(Error::Usage(format!(
        "the foot's mode on its strut spring (w = sqrt(k / m) = {omega:.4e} rad/s, from \
         the strut's {strut_k:.4e} N/m between the {} kg foot and the {} kg body) needs \
         {steps:.3e} physics steps per {} s sample; at most {MAX_PHYSICS_STEPS} are allowed \
         (dt w <= {}): lower leg.stiffness_n_per_m, raise gear.foot_mass_kg or \
         leg.mass_kg, or lower --dt",
        number(foot_mass_kg),
        number(body_mass_kg),
        number(dt_s),
        MAX_PHYSICS_STEPS as f64 * MODE_STEP
    )))
}

/// Where one leg is at the start of a step.
#[derive(Debug, Clone, Copy)]
struct LegKinematics {
    /// Foot centre from the body's centre of mass (m), world frame.
    lever: Vector,
    /// Strut axis, hip toward foot, world frame.
    axis: Vector,
    hip: Vector,
    foot: Vector,
    touch: Touch,
    /// The foot's inertial acceleration with no generalised acceleration:
    /// w x (w x r) - 2 s' w x a (m/s^2).
    bias: Vector,
    strut: StrutState,
}

/// What one leg felt in the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegStep {
    pub force: StrutForce,
    pub normal_n: f64,
    pub friction: Vector,
    /// Slip velocity where the friction acts, in the ground plane (m/s).
    pub slip_mps: Vector,
    pub side_load_n: f64,
    pub in_contact: bool,
}

/// A one-sided spring the step holds implicitly while it pushes: the
/// ground under a foot, or an end stop of a strut.
#[derive(Debug, Clone, Copy)]
struct Unilateral {
    /// Depth's rate is -row . u.
    row: Row,
    depth: f64,
    law: NormalLaw,
    active: bool,
    /// Let go this step for pulling: not taken back in the same step.
    released: bool,
    /// Taken back after friction's solve (which carried the strut onto its
    /// stop, or the foot into the ground, past where the frictionless step
    /// let it go): kept through the next pass's frictionless solve.
    held: bool,
    /// Taken back and found pulling all the same: not taken back again
    /// this step.
    refused: bool,
}

impl Unilateral {
    /// gamma = h k + c: the force per unit rate of going in, implicitly.
    fn gamma(&self, h: f64) -> f64 {
        h * self.law.stiffness_n_per_m + self.law.damping_ns_per_m
    }
    /// The force at the step's end, from the velocity it ends with.
    fn force(&self, u_end: &[f64], h: f64) -> f64 {
        let rate = -self.row.dot(u_end);
        self.law.stiffness_n_per_m * self.depth + self.gamma(h) * rate
    }
    /// Whether the spring is in, at the step's end.
    fn reaches(&self, u_end: &[f64], h: f64) -> bool {
        self.depth - h * self.row.dot(u_end) > 0.0
    }
}

/// A rigid end stop: as rigid and as inelastic as the rigid ground.
fn end_stop_law() -> NormalLaw {
    RigidGround::LAW
}

/// The row of a point's velocity along `dir`, for a point at `lever` from
/// the centre of mass on leg `leg` (it moves with the body and the stroke).
#[inline]
fn point_row(dir: Vector, lever: Vector, axis: Vector, leg: usize) -> Row {
    let m = lever.cross(dir);
    Row {
        body: [dir.x, dir.y, dir.z, m.x, m.y, m.z],
        leg,
        stroke: -axis.dot(dir),
    }
}

/// The stroke coordinate's own row.
#[inline]
fn stroke_row(leg: usize, sign: f64) -> Row {
    Row {
        body: [0.0; 6],
        leg,
        stroke: sign,
    }
}

/// The body's world inertia tensor R diag(I) R^T.
fn world_inertia(rotation: &Matrix, principal: Vector) -> Matrix {
    *rotation * Matrix::from_diagonal(principal) * rotation.transpose()
}

/// A landing in progress: state, per-step outputs and workspaces.
pub struct ReducedLanding<'m> {
    pub model: &'m ThreeDModel,
    // State.
    t_s: f64,
    com: Vector,
    rotation: Rotation,
    /// The rotation as a matrix, from the last kinematics stage.
    rotation_matrix: Matrix,
    linvel: Vector,
    angvel: Vector,
    stroke: Vec<f64>,
    stroke_rate: Vec<f64>,
    devices: Vec<Device>,
    /// Each strut's spring: the leg's, or its honeycomb (from its device).
    strut_springs: Vec<StrutSpring>,
    device_states: Vec<DeviceState>,
    next_device_states: Vec<DeviceState>,
    /// The stroke rates the step is expected to end with.
    guess: Vec<f64>,
    /// How deep each foot has been into the ground (m): soil remembers.
    deepest: Vec<f64>,
    // Per-step outputs.
    legs: Vec<LegStep>,
    audit: EnergyAudit,
    // Workspaces.
    kin: Vec<LegKinematics>,
    damper: Vec<ImplicitForce>,
    /// Per leg: the ground under its foot, its extension stop, its
    /// compression stop.
    springs: Vec<Unilateral>,
    /// The step's matrix and right-hand side before the springs, and with
    /// them (factored).
    base: ArrowSystem,
    base_rhs: Vec<f64>,
    /// The velocity change of the step's friction impulses.
    impulse_response: Vec<f64>,
    work: ArrowSystem,
    u: Vec<f64>,
    du: Vec<f64>,
    u_end: Vec<f64>,
    friction: FrictionSolver,
    /// Each leg's friction impulse from the last step: the next step starts
    /// from it.
    friction_impulse: Vec<[f64; 2]>,
    scratch: Scratch,
}

/// Buffers of the friction problem, sized by the feet in contact.
#[derive(Default)]
struct Scratch {
    feet: Vec<usize>,
    rows: Vec<Row>,
    projected: Vec<Projected>,
    w: Vec<f64>,
    w0: Vec<f64>,
    normal0: Vec<f64>,
    g: Vec<f64>,
    l: Vec<f64>,
}

impl<'m> ReducedLanding<'m> {
    pub fn new(model: &'m ThreeDModel) -> Self {
        let n = model.legs();
        let pose = model.initial_pose;
        let stop = end_stop_law();
        let springs = (0..n)
            .flat_map(|i| {
                [
                    (0.0, model.ground.law_at(0.0, 0.0).0),
                    (1.0, stop),
                    (-1.0, stop),
                ]
                .map(|(sign, law)| Unilateral {
                    row: stroke_row(i, sign),
                    depth: 0.0,
                    law,
                    active: false,
                    released: false,
                    held: false,
                    refused: false,
                })
            })
            .collect();
        let mut landing = ReducedLanding {
            model,
            t_s: 0.0,
            com: pose.transform_point(model.body_com),
            rotation: pose.rotation,
            rotation_matrix: Matrix::from_quat(pose.rotation),
            linvel: model.initial_velocity,
            angvel: Vector::ZERO,
            stroke: vec![0.0; n],
            stroke_rate: vec![0.0; n],
            devices: vec![Device::Viscous; n],
            strut_springs: vec![StrutSpring::Linear(model.strut_stiffness_n_per_m); n],
            device_states: vec![DeviceState::default(); n],
            next_device_states: vec![DeviceState::default(); n],
            guess: vec![0.0; n],
            deepest: vec![0.0; n],
            legs: vec![LegStep::default(); n],
            audit: EnergyAudit::default(),
            kin: Vec::with_capacity(n),
            damper: vec![ImplicitForce::default(); n],
            springs,
            base: ArrowSystem::new(n),
            base_rhs: vec![0.0; 6 + n],
            impulse_response: vec![0.0; 6 + n],
            work: ArrowSystem::new(n),
            u: vec![0.0; 6 + n],
            du: vec![0.0; 6 + n],
            u_end: vec![0.0; 6 + n],
            friction: FrictionSolver::default(),
            friction_impulse: vec![[0.0; 2]; n],
            scratch: Scratch::default(),
        };
        landing.kinematics();
        landing
    }

    /// The body's pose (origin at the hip-plane centre).
    pub fn pose(&self) -> Pose {
        Pose::from_parts(
            self.com - self.rotation * self.model.body_com,
            self.rotation,
        )
    }

    /// Steps whose friction did not converge (none, on every landing the
    /// tests run).
    pub fn unconverged_friction_steps(&self) -> usize {
        self.friction.unconverged_steps
    }

    /// What each leg felt in the last physics step.
    pub fn leg_steps(&self) -> &[LegStep] {
        &self.legs
    }

    /// The whole vehicle's linear momentum, body and feet (kg m/s).
    pub fn momentum(&self) -> Vector {
        let m = self.model;
        let feet: Vector = self
            .kin
            .iter()
            .map(|k| self.linvel + self.angvel.cross(k.lever) - k.axis * k.strut.stroke_rate)
            .sum();
        self.linvel * m.body_mass_kg + feet * m.foot_mass_kg
    }

    /// One physics step of `h`, in its stages.
    pub fn step(&mut self, laws: &mut [Damper], h: f64) {
        self.pack_velocity();
        self.choose_coefficients(laws);
        for (spring, kin) in self.strut_springs.iter_mut().zip(&self.kin) {
            self.audit.damper_j += spring.settle(kin.strut.stroke);
        }
        self.guess.copy_from_slice(&self.stroke_rate);
        // A device whose force is piecewise linear in the rate (Bingham) is
        // solved on the piece the step ends on: at most one pass per piece.
        for _ in 0..4 {
            self.strut_forces(h);
            self.assemble(h);
            self.solve_contacts(h);
            let mut held = true;
            for (i, d) in self.devices.iter().enumerate() {
                let end = self.u_end[6 + i];
                if !d.holds_at(self.guess[i], end) {
                    self.guess[i] = end;
                    held = false;
                }
            }
            if held {
                break;
            }
        }
        self.device_states.copy_from_slice(&self.next_device_states);
        self.book(h);
        self.integrate(h);
        self.kinematics();
    }

    fn pack_velocity(&mut self) {
        let (v, w) = (self.linvel, self.angvel);
        self.u[..6].copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
        self.u[6..].copy_from_slice(&self.stroke_rate);
    }

    /// Stage 1: where each leg is.
    fn kinematics(&mut self) {
        let m = self.model;
        let w = self.angvel;
        // One rotation matrix for the step: cheaper than a quaternion per
        // vector.
        self.rotation_matrix = Matrix::from_quat(self.rotation);
        let r = self.rotation_matrix;
        self.kin.clear();
        for (i, s) in m.struts.iter().enumerate() {
            let (stroke, rate) = (self.stroke[i], self.stroke_rate[i]);
            let axis = r * s.axis;
            let lever = r * (s.extended_foot - m.body_com) - axis * stroke;
            let hip_lever = r * (s.hip - m.body_com);
            let foot = self.com + lever;
            let hip_velocity = self.linvel + w.cross(hip_lever);
            let foot_speed = (self.linvel + w.cross(lever) - axis * rate).length();
            self.kin.push(LegKinematics {
                lever,
                axis,
                hip: self.com + hip_lever,
                foot,
                touch: m
                    .terrain
                    .touch(foot, m.foot_radius_m, m.reach_m(foot_speed)),
                bias: w.cross(w.cross(lever)) - 2.0 * rate * w.cross(axis),
                strut: StrutState {
                    stroke,
                    stroke_rate: rate,
                    body_rate: hip_velocity.dot(axis),
                },
            });
        }
    }

    /// Stage 2a: each law's coefficient for the step, from the strut's
    /// state at its start (the study's rule), asked once per step.
    fn choose_coefficients(&mut self, laws: &mut [Damper]) {
        for ((law, kin), leg) in laws.iter_mut().zip(&self.kin).zip(self.legs.iter_mut()) {
            leg.force.c_ns_per_m = law.coefficient(&kin.strut);
        }
    }

    /// Stage 2b: each strut's damper force under that coefficient.
    fn strut_forces(&mut self, h: f64) {
        for i in 0..self.devices.len() {
            let c = self.legs[i].force.c_ns_per_m;
            let kin = &self.kin[i];
            let v = kin.strut.stroke_rate;
            let (force, next) = match self.strut_springs[i].bearing(kin.strut.stroke) {
                Some(bearing) => (
                    bearing.implicit(1.0, v, self.guess[i]),
                    self.device_states[i],
                ),
                None => self.devices[i].step_force(c, v, self.device_states[i], h, self.guess[i]),
            };
            self.next_device_states[i] = next;
            self.damper[i] = force;
        }
    }

    /// Stage 3: the matrix M + h D of the body and struts (D the dampers'
    /// slopes), and h times the generalised forces.
    fn assemble(&mut self, h: f64) {
        let m = self.model;
        let gravity = m.gravity();
        let inertia = world_inertia(&self.rotation_matrix, m.body_inertia);
        let w = self.angvel;
        self.base.clear();
        self.base_rhs.iter_mut().for_each(|x| *x = 0.0);
        let mut body = [[0.0; 6]; 6];
        let spin = m.foot_spin_inertia() * m.legs() as f64;
        for j in 0..3 {
            body[j][j] = m.body_mass_kg;
            for k in 0..3 {
                body[3 + j][3 + k] = inertia.col(k)[j];
            }
            body[3 + j][3 + j] += spin;
        }
        self.base.add_body(&body);
        let push = m.push.map_or(Vector::ZERO, |p| p.at(self.t_s));
        let weight = gravity * m.body_mass_kg + push;
        let gyro = w.cross(inertia * w);
        for (x, f) in self.base_rhs[..6]
            .iter_mut()
            .zip([weight.x, weight.y, weight.z, -gyro.x, -gyro.y, -gyro.z])
        {
            *x += h * f;
        }
        let mf = m.foot_mass_kg;
        for (i, kin) in self.kin.iter().enumerate() {
            // The foot's mass, m J^T J for its velocity v + w x r - s' a:
            // [[m I, -m [r]x], [m [r]x, m (|r|^2 I - r r^T)]] on the body,
            // -m [a, r x a] coupling the stroke, m on it.
            let (r, a) = (kin.lever, kin.axis);
            let (rv, rr) = ([r.x, r.y, r.z], r.length_squared());
            let mut foot = [[0.0; 6]; 6];
            let skew = [[0.0, -r.z, r.y], [r.z, 0.0, -r.x], [-r.y, r.x, 0.0]];
            for j in 0..3 {
                foot[j][j] = mf;
                for k in 0..3 {
                    foot[j][3 + k] = -mf * skew[j][k];
                    foot[3 + j][k] = mf * skew[j][k];
                    let eye = if j == k { rr } else { 0.0 };
                    foot[3 + j][3 + k] = mf * (eye - rv[j] * rv[k]);
                }
            }
            self.base.add_body(&foot);
            let ra = r.cross(a);
            self.base.add_coupling(
                i,
                &[
                    -mf * a.x,
                    -mf * a.y,
                    -mf * a.z,
                    -mf * ra.x,
                    -mf * ra.y,
                    -mf * ra.z,
                ],
            );
            self.base.add_stroke(i, mf);
            // Its weight less the inertial force of the moving frame.
            let force = (gravity - kin.bias) * mf;
            let torque = r.cross(force);
            for (x, f) in self.base_rhs[..6]
                .iter_mut()
                .zip([force.x, force.y, force.z, torque.x, torque.y, torque.z])
            {
                *x += h * f;
            }
            self.base_rhs[6 + i] -= h * a.dot(force);
            // The strut: -(k s + F_d) on the stroke. The spring is explicit
            // (symplectic Euler): implicit, it would damp the body's bounce
            // by h w^2 / 2 per second, 0.3% off the peaks at 1 ms. The
            // damper is implicit: c / m_foot is ~1,000/s.
            let d = &self.damper[i];
            self.base.add_stroke(i, h * d.slope_ns_per_m);
            self.base_rhs[6 + i] -=
                h * (self.strut_springs[i].force_n(kin.strut.stroke) + d.force_n);
        }
    }

    /// Stage 4: ground normals and end stops, active where they push at the
    /// step's end; then friction. Leaves the velocity change in `du` and
    /// the velocity the step ends with in `u_end`.
    fn solve_contacts(&mut self, h: f64) {
        let m = self.model;
        for (i, kin) in self.kin.iter().enumerate() {
            let [ground, extension, compression] = &mut self.springs[3 * i..3 * i + 3] else {
                unreachable!("three springs per leg")
            };
            ground.row = point_row(kin.touch.normal, kin.lever, kin.axis, i);
            // The ground's law at the foot's depth, on soil the branch its
            // deepest so far puts it on.
            self.deepest[i] = self.deepest[i].max(kin.touch.depth);
            (ground.law, ground.depth) = m.ground.law_at(kin.touch.depth, self.deepest[i]);
            extension.depth = -kin.strut.stroke;
            compression.depth = kin.strut.stroke - m.stroke_limit_m;
        }
        for s in self.springs.iter_mut() {
            s.active = s.reaches(&self.u, h);
        }
        // Up to three passes: friction can unload a foot a pass held, or
        // carry a strut onto the stop the frictionless step let go (a foot
        // held by friction under a body tipping onto its leg: frictionless,
        // the foot slides out and the strut extends; held, it compresses),
        // and a spring so taken back that still pulls is let go for good.
        const PASSES: usize = 3;
        self.springs
            .iter_mut()
            .for_each(|s| (s.held, s.refused) = (false, false));
        for pass in 0..PASSES {
            self.springs.iter_mut().for_each(|s| s.released = false);
            for _ in 0..=self.springs.len() {
                self.solve_with_springs(h);
                let mut changed = false;
                for s in self.springs.iter_mut() {
                    let want = if s.active {
                        s.held || s.force(&self.u_end, h) > 0.0
                    } else {
                        // Once let go for pulling, it stays let go this step.
                        !s.released && s.reaches(&self.u_end, h)
                    };
                    s.released |= s.active && !want;
                    changed |= want != s.active;
                    s.active = want;
                }
                if !changed {
                    break;
                }
            }
            self.solve_friction(h);
            if pass == PASSES - 1 {
                // The last pass's set stands: the velocity is its.
                break;
            }
            let mut changed = false;
            for s in self.springs.iter_mut() {
                if s.active && s.force(&self.u_end, h) < 0.0 {
                    // Taken back and still pulling: friction did not carry
                    // it in after all.
                    s.refused |= s.held;
                    (s.active, s.held) = (false, false);
                    changed = true;
                } else if !s.active && !s.refused && s.reaches(&self.u_end, h) {
                    (s.active, s.held) = (true, true);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }

    /// Factor the matrix with the active springs and solve the
    /// frictionless step.
    fn solve_with_springs(&mut self, h: f64) {
        self.work.clone_from(&self.base);
        self.du.copy_from_slice(&self.base_rhs);
        for s in self.springs.iter().filter(|s| s.active) {
            // The force at the step's start rate, and its growth with the
            // rate at the step's end, implicitly.
            self.work.add_outer(&s.row, h * s.gamma(h));
            ArrowSystem::add_row_to(&mut self.du, &s.row, h * s.force(&self.u, h));
        }
        self.work.factor();
        self.work.solve(&mut self.du);
        for ((e, u), d) in self.u_end.iter_mut().zip(&self.u).zip(&self.du) {
            *e = u + d;
        }
    }

    /// The friction rows of leg `i`'s contact: the slip velocity along the
    /// ground's two tangents, at the contact point (rigid foot) or at the
    /// pad's centre (ball-jointed pad).
    fn tangent_rows(&self, i: usize) -> [Row; 2] {
        let kin = &self.kin[i];
        let lever = match self.model.footpad {
            Footpad::Rigid => kin.lever + (kin.touch.point - kin.foot),
            Footpad::Ball => kin.lever,
        };
        kin.touch.tangents.map(|t| point_row(t, lever, kin.axis, i))
    }

    /// Coulomb friction of every foot the ground holds, together.
    fn solve_friction(&mut self, h: f64) {
        let n = self.model.legs();
        let mu_h = self.model.ground.mu() * h;
        let mut sc = std::mem::take(&mut self.scratch);
        sc.feet.clear();
        sc.feet
            .extend((0..n).filter(|&i| self.springs[3 * i].active));
        let m = sc.feet.len();
        if m == 0 || mu_h == 0.0 {
            self.friction_impulse.iter_mut().for_each(|x| *x = [0.0; 2]);
            self.scratch = sc;
            return;
        }
        sc.rows.clear();
        for &i in &sc.feet {
            sc.rows.extend(self.tangent_rows(i));
        }
        // Slip per impulse, W = T A^-1 T^T, and the normal forces' share,
        // through the factored matrix's closed form.
        sc.projected.clear();
        sc.projected
            .extend(sc.rows.iter().map(|r| self.work.project(r)));
        let n2 = 2 * m;
        sc.w.resize(n2 * n2, 0.0);
        sc.w0.resize(n2, 0.0);
        sc.g.resize(m * n2, 0.0);
        sc.normal0.resize(m, 0.0);
        sc.l.resize(n2, 0.0);
        // W is symmetric to the bit (each entry's products commute), so
        // its lower triangle is formed and mirrored.
        for (j, (r, pj)) in sc.rows.iter().zip(&sc.projected).enumerate() {
            sc.w0[j] = r.dot(&self.u_end);
            for (k, pk) in sc.projected[..=j].iter().enumerate() {
                let x = pj.through_inverse(pk);
                sc.w[j * n2 + k] = x;
                sc.w[k * n2 + j] = x;
            }
        }
        for (a, &i) in sc.feet.iter().enumerate() {
            let ground = &self.springs[3 * i];
            sc.normal0[a] = ground.force(&self.u_end, h);
            // Impulse along -row raises the depth rate: dN = -gamma row A^-1 T^T dl.
            let gamma = ground.gamma(h);
            let pn = self.work.project(&ground.row);
            for (k, pk) in sc.projected.iter().enumerate() {
                sc.g[a * n2 + k] = -gamma * pn.through_inverse(pk);
            }
            sc.l[2 * a..2 * a + 2].copy_from_slice(&self.friction_impulse[i]);
        }
        self.friction.solve(
            &FrictionProblem {
                w: &sc.w,
                w0: &sc.w0,
                normal0: &sc.normal0,
                g: &sc.g,
                mu_h,
            },
            &mut sc.l,
        );
        // The velocity change of the impulses: one solve of T^T l.
        let mut push = std::mem::take(&mut self.impulse_response);
        push.clear();
        push.resize(6 + n, 0.0);
        for (r, l) in sc.rows.iter().zip(&sc.l) {
            ArrowSystem::add_row_to(&mut push, r, *l);
        }
        self.work.solve(&mut push);
        for ((d, e), y) in self.du.iter_mut().zip(self.u_end.iter_mut()).zip(&push) {
            *d += y;
            *e += y;
        }
        self.impulse_response = push;
        self.friction_impulse.iter_mut().for_each(|x| *x = [0.0; 2]);
        for (a, &i) in sc.feet.iter().enumerate() {
            self.friction_impulse[i] = [sc.l[2 * a], sc.l[2 * a + 1]];
        }
        self.scratch = sc;
    }

    /// Stage 5: what each leg felt over the step, and the work books.
    fn book(&mut self, h: f64) {
        let m = self.model;
        let gravity = m.gravity();
        for i in 0..m.legs() {
            let kin = self.kin[i];
            let rate_end = self.u_end[6 + i];
            let damping = self.damper[i].at(kin.strut.stroke_rate, rate_end);
            // Each force's work over the step is its impulse times the
            // mean of the start and end velocities along it: the exact
            // share of the kinetic energy change (an impact stopped in one
            // step ends at rest, yet took its energy).
            let mid = |row: &Row| 0.5 * (row.dot(&self.u) + row.dot(&self.u_end));
            self.audit.damper_j += damping * 0.5 * (kin.strut.stroke_rate + rate_end) * h;
            // The work done on the end stops while one holds the strut: the
            // whole force, not only its damping, so what the stiff implicit
            // spring takes in an impact is booked too (its stored energy is
            // then not counted in `energy`).
            // The strut's push from its stops: the compression stop's
            // apart, the extension stop's together.
            let mut end_stop_n = 0.0;
            for (stop, apart) in self.springs[3 * i + 1..3 * i + 3].iter().zip([-1.0, 1.0]) {
                if stop.active {
                    let f = stop.force(&self.u_end, h);
                    self.audit.end_stop_j -= f * mid(&stop.row) * h;
                    end_stop_n += apart * f;
                }
            }
            let ground = self.springs[3 * i];
            let (normal, friction, slip_mps) = if ground.active {
                let f = ground.force(&self.u_end, h);
                // The whole work of the ground's force, as for the end stops:
                // its damping, what its stiff implicit spring takes, and what
                // it still holds (not counted again in `energy`).
                self.audit.ground_j -= f * mid(&ground.row) * h;
                let [lx, ly] = self.friction_impulse[i];
                let rows = self.tangent_rows(i);
                let slip = [rows[0].dot(&self.u_end), rows[1].dot(&self.u_end)];
                self.audit.friction_j -= lx * mid(&rows[0]) + ly * mid(&rows[1]);
                let t = kin.touch.tangents;
                (
                    f,
                    (t[0] * lx + t[1] * ly) / h,
                    t[0] * slip[0] + t[1] * slip[1],
                )
            } else {
                (0.0, Vector::ZERO, Vector::ZERO)
            };
            // The joint's force on the foot: what its acceleration needs
            // beyond gravity, the ground, and the strut's axial forces.
            let mut dv = Vector::ZERO;
            for dir in [Vector::X, Vector::Y, Vector::Z] {
                dv += dir * point_row(dir, kin.lever, kin.axis, i).dot(&self.du);
            }
            let accel = dv / h + kin.bias;
            let joint = (accel - gravity) * m.foot_mass_kg - kin.touch.normal * normal - friction;
            let side = joint - kin.axis * joint.dot(kin.axis);
            let leg = &mut self.legs[i];
            leg.force.damping_n = damping;
            leg.force.end_stop_n = end_stop_n;
            leg.normal_n = normal;
            leg.friction = friction;
            leg.slip_mps = slip_mps;
            leg.side_load_n = side.length();
            leg.in_contact = ground.active;
        }
    }

    /// Stage 6: positions from the velocities the step ends with.
    fn integrate(&mut self, h: f64) {
        let e = &self.u_end;
        self.linvel = Vector::new(e[0], e[1], e[2]);
        self.angvel = Vector::new(e[3], e[4], e[5]);
        self.stroke_rate.copy_from_slice(&e[6..]);
        self.com += self.linvel * h;
        self.rotation = (Rotation::from_scaled_axis(self.angvel * h) * self.rotation).normalize();
        for (s, v) in self.stroke.iter_mut().zip(&self.stroke_rate) {
            *s += v * h;
        }
        self.t_s += h;
    }

    /// Kinetic and potential energy of the body and feet, plus what the
    /// struts and the ground store (J).
    fn energy(&self) -> f64 {
        let m = self.model;
        let inertia = world_inertia(&self.rotation_matrix, m.body_inertia);
        let w = self.angvel;
        let mut e = 0.5 * m.body_mass_kg * self.linvel.length_squared()
            + 0.5 * w.dot(inertia * w)
            + m.body_mass_kg * m.gravity_m_per_s2 * self.com.z;
        for (kin, spring) in self.kin.iter().zip(&self.strut_springs) {
            let v = self.linvel + w.cross(kin.lever) - kin.axis * kin.strut.stroke_rate;
            e += 0.5 * m.foot_mass_kg * v.length_squared()
                + 0.5 * m.foot_spin_inertia() * w.length_squared()
                + m.foot_mass_kg * m.gravity_m_per_s2 * kin.foot.z
                + spring.stored_j(kin.strut.stroke);
        }
        e
    }

    /// The sample the landing is at, at time `t`.
    fn frame(&self, t: f64) -> Frame {
        Frame {
            t_s: t,
            pose: self.pose(),
            com: self.com,
            com_velocity: self.linvel,
            angvel: self.angvel,
            hull_normal_n: 0.0,
            members: Vec::new(),
            legs: self
                .kin
                .iter()
                .zip(&self.legs)
                .zip(&self.strut_springs)
                .map(|((kin, leg), spring)| (kin, leg, spring.settled(kin.strut.stroke)))
                .map(|(kin, leg, spring)| LegFrame {
                    state: kin.strut,
                    // The spring at the sample, with the damper force the
                    // step that ended there applied.
                    force: StrutForce {
                        spring_n: spring.force_n(kin.strut.stroke),
                        ..leg.force
                    },
                    crushed_m: spring.crushed_m(),
                    hip: kin.hip,
                    foot: kin.foot,
                    ground_normal_n: leg.normal_n,
                    ground_normal: kin.touch.normal,
                    friction_n: leg.friction,
                    side_load_n: leg.side_load_n,
                    // Touching, to within a micrometre: the lowest foot
                    // touches at t = 0 with no load yet.
                    in_contact: leg.in_contact || kin.touch.depth > -1e-6,
                })
                .collect(),
        }
    }
}

impl Engine for ReducedLanding<'_> {
    const HULL_CONTACT: bool = false;

    fn model(&self) -> &ThreeDModel {
        self.model
    }

    fn start(&mut self, devices: &[Device]) {
        self.devices = devices.to_vec();
        self.strut_springs = devices
            .iter()
            .map(|d| StrutSpring::new(self.model, d))
            .collect();
    }

    fn step(&mut self, laws: &mut [Damper], h: f64) {
        ReducedLanding::step(self, laws, h);
    }

    fn frame(&self, t: f64) -> Frame {
        ReducedLanding::frame(self, t)
    }

    fn energy(&self) -> f64 {
        ReducedLanding::energy(self)
    }

    fn books(&self) -> EnergyAudit {
        // What soil kept is its permanent sets' work, in closed form from
        // each foot's deepest: the rest of the ground's work stays booked
        // to the ground, so the residual checks the step's soil too.
        self.audit.with_soil_kept(
            self.deepest
                .iter()
                .map(|&d| self.model.ground.kept_j(d))
                .sum(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::{GroundModel, Scenario, Vehicle};

    /// Stage 1 on one body and its first strut, against the closed form: a
    /// body coming straight down at 3 m/s reads along the 30-degree splayed
    /// strut a body rate of 3 cos 30 m/s, and its foot sits where the
    /// extended strut less its stroke puts it; a spin about the body axis
    /// moves the hip across the strut's plane, not along the strut.
    #[test]
    fn the_strut_reading_of_a_falling_and_a_spinning_body() {
        let booster = Vehicle::load("booster").unwrap();
        let model =
            ThreeDModel::new(&booster, &Scenario::nominal(), GroundModel::Contact, 0.6).unwrap();
        let mut landing = ReducedLanding::new(&model);
        landing.rotation = Rotation::IDENTITY;
        landing.angvel = Vector::ZERO;
        landing.linvel = Vector::new(0.0, 0.0, -3.0);
        landing.stroke[0] = 0.2;
        landing.stroke_rate[0] = 1.0;
        landing.kinematics();
        let (strut, leg) = (&model.struts[0], &landing.kin[0]);
        let splay = 30f64.to_radians();
        assert!((leg.strut.body_rate - 3.0 * splay.cos()).abs() < 1e-12);
        assert_eq!((leg.strut.stroke, leg.strut.stroke_rate), (0.2, 1.0));
        let foot = landing.com + (strut.extended_foot - model.body_com) - strut.axis * 0.2;
        assert!((leg.foot - foot).length() < 1e-12, "{:?}", leg.foot);
        assert!((leg.touch.depth - (model.foot_radius_m - foot.z)).abs() < 1e-12);

        landing.linvel = Vector::ZERO;
        landing.angvel = Vector::new(0.0, 0.0, 2.0);
        landing.kinematics();
        assert!(landing.kin[0].strut.body_rate.abs() < 1e-12);
    }
}
