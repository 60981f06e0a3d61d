//! The tip-over slope of a rover on its contact springs, by following its equilibrium as the
//! slope rises: the quasi-static path of the simulated stability experiment (seed §4.1), in
//! which the wheels are locked and held by friction on stiff springs and the slope rises slowly.
//!
//! # The model
//! - Every wheel touching the plane carries the force of its springs: `k_n d n` along the
//!   plane's normal for a depth `d > 0` of its lowest point below the plane, and `−k_t y`
//!   across it, `y` the tangential spring's extension. As in the simulation's `rigid` contact,
//!   `y` grows with the slip of the wheel's material point at the contact (`ẏ = v_slip`), is
//!   held to Coulomb's circle `k_t |y| ≤ μ k_n d` by sliding its anchor, and is released when
//!   the wheel leaves the plane. The springs therefore carry preload from one shape to the
//!   next: a mode that a lifted wheel frees is resisted by the stretch the other wheels' springs
//!   already hold.
//! - The passive joints turn freely up to their stops, which are the model's own penalty
//!   springs (`½ k δ²` beyond a limit); loops stay closed.
//! - At each slope the rover stands at a minimum of its potential energy (gravity, contact
//!   springs and stops) over the admissible motions (those that keep the loops closed and the
//!   held joints still), reached by damped Newton steps from the shape it stood in at the last
//!   slope (Levenberg–Marquardt on the energy, with a finite-difference Hessian).
//! - Friction is a return mapping per slope step: each descent freezes every spring's Coulomb
//!   circle at a load (past it the spring slides at the force μ N, `friction`), the loads it
//!   ends with set the circles of the next pass, and the passes end when the two agree; the
//!   springs are then carried to the new shape, their stretch held to the circle.
//! - A fold of the path (the rocker that a lifted wheel frees running to its stop) is crossed by
//!   the same descent, which stops where a stop or the springs hold again: the rover snapped
//!   there with its energy taken by the dampers. Whether the simulation's dampers take enough
//!   is not a quasi-static question, so the first snap that releases more energy than the
//!   landing shape's energy stability margin (`crate::margin`) is reported as well
//!   (`TipoverPrediction::snap_tipover_rad`): the simulated tip-over lies between the two.
//! - The slope rises in steps of [`COARSE_STEP_RAD`], each halved down to [`FINE_STEP_RAD`]
//!   while the set of touching wheels changes, such a snap happens, or the rover falls within
//!   it, so lift-offs, the snap and the tip-over are located to that. The rover has tipped when
//!   its chassis turns past [`TIP_ROTATION_RAD`] from its standing attitude, or every wheel's
//!   contact point has moved a radius from where it stood (it slid), the criteria of
//!   `roverdyn stability`'s watcher.

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};
use roverdyn_multibody::{
    BodyId, Expressed, FramePort, Model, Workspace, add_frame_generalised_force, config_rate,
    first_moment_w, forward_kinematics, project_positions, retract, stop_energy, stop_force,
};
use roverdyn_spatial::{Pose, Wrench};

use crate::margin::energy_stability_margin_j;
use crate::motions::{admissible_motions, unlocked_dofs};
use crate::rover::total_mass;
use crate::stance::{TIP_ROTATION_RAD, largest_rate, root_body};
use crate::tipover::{Liftoff, SlopeGravity, TipoverPrediction, record};
use crate::{ContactSprings, StandingRover, StaticsError};

/// The slope's step where nothing happens [rad] (0.5°): the equilibrium is followed from one
/// step to the next, so the step only bounds how far a Newton solve must reach.
const COARSE_STEP_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Lift-offs and the tip-over are located to this [rad] (0.01°), a tenth of the simulated
/// search's 0.1° bracket.
const FINE_STEP_RAD: f64 = 0.01 * std::f64::consts::PI / 180.0;

/// The steepest slope searched [rad]: at 90° gravity lies in the ground plane.
const LIMIT_RAD: f64 = 0.5 * std::f64::consts::PI - 1e-3;

/// The largest rotation of one descent step [rad] (1°; a translation counted per metre, see
/// `largest_rate`): a snap is followed in steps no larger, so that the descent stops at the
/// first stop or spring that holds the rover, as the damped motion would.
const TRUST_RAD: f64 = std::f64::consts::PI / 180.0;

/// The finite-difference step of the Hessian in the admissible motions' coordinates [rad or m]:
/// the contact springs (about 5e5 N/m) change their force by 0.05 N over it, twelve orders
/// above the round-off of forces of a few kN, and the energy's curvature changes over
/// millimetres.
const FD_STEP: f64 = 1e-7;

/// An equilibrium holds once no admissible motion is driven by more than this share of the
/// weight [N or N·m per unit motion]: a contact spring then stands within 1e-8 m of its
/// equilibrium, far below the 1e-4 rad the slope is reported to.
const GRADIENT_REL_TOL: f64 = 1e-7;

/// Descent steps before a slope is declared to have no equilibrium (3000° of turning at
/// [`TRUST_RAD`]: a rover that has not stood by then is falling).
const MAX_DESCENT_STEPS: usize = 3000;

/// Every this many descent steps the energy must have fallen by [`STALL_REL`] of itself, or
/// the descent has stalled.
const STALL_STEPS: usize = 100;

/// See [`STALL_STEPS`]: 1e-9 of a rover's potential energy (about 1 kJ) is a micro-joule, what a
/// contact spring of 5e5 N/m stores at 2e-6 m.
const STALL_REL: f64 = 1e-9;

/// Passes of one slope step's return mapping before it is declared not to settle: the loads
/// change little with the slides they cause, so a pass or two usually ends it.
const MAX_SLIP_PASSES: usize = 200;

/// The return mapping ends once every Coulomb circle is this close to its load's [m]: at the
/// springs' 5e5 N/m that is a friction force within 0.05 N of μ N, 1e-4 of a wheel's load, and
/// a slide this short moves no wheel by anything the slope's 1e-4 rad can see. A minimum found
/// to the gradient tolerance leaves each spring within 1e-9 m of where it belongs.
const SLIP_TOL_M: f64 = 1e-7;

/// A rover has slid once every wheel's contact point is this many of its radii from where it
/// stood (the criterion of `crate::stance` and of `roverdyn stability`'s watcher).
const SLIDE_RADII: f64 = 1.0;

/// Loops are closed to this [m or rad] after each step.
const LOOP_TOL: f64 = 1e-12;

/// Iterations of one loop projection (a step of at most [`TRUST_RAD`] closes in three).
const LOOP_ITERS: usize = 20;

/// One wheel's contact springs as the path carries them.
#[derive(Clone, Debug, PartialEq)]
struct WheelSpring {
    /// Whether the wheel touched the plane at the last equilibrium.
    touching: bool,
    /// The tangential extension then [m] (in the plane; zero while not touching).
    extension_w: Vector3<f64>,
    /// The wheel's material point at its contact then, in its body's frame [m], and in the
    /// world [m]: the extension grows with this point's slip.
    anchor_b: Vector3<f64>,
    anchor_w: Vector3<f64>,
    /// The radius of the spring's Coulomb circle over this slope step [m], `μ N / k_t` at the
    /// load the step's return mapping found (zero for a wheel that was off the plane).
    capacity_m: f64,
}

/// The rover on the path: its configuration and its wheels' springs.
#[derive(Clone, Debug)]
struct PathState {
    q: DVector<f64>,
    wheels: Vec<WheelSpring>,
}

impl PathState {
    fn touching(&self) -> Vec<bool> {
        self.wheels.iter().map(|w| w.touching).collect()
    }
}

/// The potential energy at a configuration and the generalised force it exerts.
struct Evaluation {
    /// Gravity's, the contact springs' and the stops' [J].
    energy_j: f64,
    /// `−∂V/∂q` in the joint rates' coordinates, `[nv]`.
    force: DVector<f64>,
}

/// How a search for equilibrium ended.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Outcome {
    Stands,
    Tipped,
}

/// The rover, its springs and what the path solves with.
struct Path<'r, 'a> {
    rover: &'r StandingRover<'a>,
    springs: Vec<ContactSprings>,
    /// The DoFs that may move, ascending.
    dofs: Vec<usize>,
    /// The joints held (the model's locks and the rover's `locked`), `[njoints]`.
    held: Vec<bool>,
    /// The chassis's attitude at the standing configuration.
    start_attitude: Option<Rotation3<f64>>,
    gradient_tol: f64,
    ws: Workspace,
    /// The wheels that left the plane during the last settling, in groups of one descent step
    /// each: how a rover that falls loses its wheels.
    fall: Vec<Vec<usize>>,
}

impl<'r, 'a> Path<'r, 'a> {
    fn new(rover: &'r StandingRover<'a>) -> Result<Self, StaticsError> {
        let model = rover.model;
        let springs = rover
            .supports
            .iter()
            .map(|s| s.springs)
            .collect::<Option<Vec<_>>>()
            .ok_or(StaticsError::NeedsSprings)?;
        let held = rover.initial_locks();
        let mut ws = Workspace::new(model);
        forward_kinematics(model, rover.q, &mut ws);
        let start_attitude = root_body(model).map(|b| ws.body_pose(b).rotation);
        let weight = total_mass(model) * model.gravity().norm();
        Ok(Self {
            dofs: unlocked_dofs(model, &held),
            held,
            springs,
            start_attitude,
            gradient_tol: GRADIENT_REL_TOL * weight,
            ws,
            rover,
            fall: Vec::new(),
        })
    }

    /// The rover at its standing configuration, its springs unstretched and anchored at each
    /// wheel's lowest point (the supports' `point_w` lie on the plane; a wheel may stand into it
    /// or above it).
    fn initial_state(&mut self) -> PathState {
        let q = self.rover.q.clone();
        forward_kinematics(self.rover.model, &q, &mut self.ws);
        let wheels = self
            .rover
            .supports
            .iter()
            .map(|s| {
                let pose = self.ws.body_pose(s.body);
                let contact_w = s.contact_point_w(&self.ws);
                WheelSpring {
                    touching: s.clearance_m(&self.ws, s) <= 0.0,
                    extension_w: Vector3::zeros(),
                    anchor_b: pose.inverse().transform_point(&contact_w),
                    anchor_w: contact_w,
                    capacity_m: 0.0,
                }
            })
            .collect();
        PathState { q, wheels }
    }

    /// The energy at `q` with the springs anchored as in `state`, and its generalised force.
    fn evaluate(&mut self, q: &DVector<f64>, state: &PathState, g_w: &Vector3<f64>) -> Evaluation {
        let model = self.rover.model;
        forward_kinematics(model, q, &mut self.ws);
        let mut energy_j = 0.0;
        let mut force = DVector::zeros(model.nv());
        for b in (0..model.nbodies()).map(BodyId) {
            let inertia = model.body_inertia(b);
            if inertia.mass() > 0.0 {
                let com_w = self.ws.body_pose(b).transform_point(&inertia.com());
                energy_j -= inertia.mass() * g_w.dot(&com_w);
                self.push_at(b, &com_w, &(inertia.mass() * g_w), &mut force);
            }
        }
        for (i, s) in self.rover.supports.iter().enumerate() {
            let (depth, extension) = self.spring_stretch(state, i);
            let k = self.springs[i];
            let pose = self.ws.body_pose(s.body);
            if depth > 0.0 {
                energy_j += 0.5 * k.normal_n_per_m * depth * depth;
                // The normal force acts through the wheel's centre (its lowest point lies on the
                // normal through it).
                let centre_w = pose.transform_point(&s.centre_b);
                let push = k.normal_n_per_m * depth * s.normal_w;
                self.push_at(s.body, &centre_w, &push, &mut force);
            }
            // The tangential spring stays on within a pass, also if the wheel rises off the
            // plane, as the simulation's does until the end of its step: its frozen circle is
            // what keeps the energy continuous there, and the next pass, with the circle of a
            // lifted wheel's zero load, releases it.
            let (tangential_j, pull) =
                friction(k.tangential_n_per_m, &extension, state.wheels[i].capacity_m);
            energy_j += tangential_j;
            let anchor_w = pose.transform_point(&state.wheels[i].anchor_b);
            self.push_at(s.body, &anchor_w, &pull, &mut force);
        }
        for (j, joint) in model.joints().iter().enumerate() {
            let (Some(stop), false) = (&joint.stop, self.held[j]) else {
                continue;
            };
            let qj = q[joint.q_offset];
            energy_j += stop_energy(stop, qj);
            force[joint.v_offset] += stop_force(stop, qj, 0.0).1;
        }
        Evaluation { energy_j, force }
    }

    /// Wheel `i`'s depth below its plane [m] (negative: above it) and its tangential extension
    /// [m] at the kinematics in the workspace.
    fn spring_stretch(&self, state: &PathState, i: usize) -> (f64, Vector3<f64>) {
        let s = &self.rover.supports[i];
        let depth = -s.clearance_m(&self.ws, s);
        let w = &state.wheels[i];
        let slip = self.ws.body_pose(s.body).transform_point(&w.anchor_b) - w.anchor_w;
        let across = slip - s.normal_w * s.normal_w.dot(&slip);
        (depth, w.extension_w + across)
    }

    /// Adds the generalised force of the world force `f_w` at the world point `p_w` fixed in
    /// `body`.
    fn push_at(
        &self,
        body: BodyId,
        p_w: &Vector3<f64>,
        f_w: &Vector3<f64>,
        out: &mut DVector<f64>,
    ) {
        let port = FramePort {
            body,
            x_bf: Pose::identity(),
        };
        let wrench = Wrench::new(p_w.cross(f_w), *f_w);
        add_frame_generalised_force(
            self.rover.model,
            &self.ws,
            &port,
            &wrench,
            Expressed::World,
            out,
        );
    }

    /// The energy's gradient along the admissible motions `basis`, from the generalised force.
    fn gradient(&self, force: &DVector<f64>, basis: &DMatrix<f64>) -> DVector<f64> {
        -(basis.transpose() * force.select_rows(&self.dofs))
    }

    /// The joint rates `[nv]` of the admissible motion `z`.
    fn rates(&self, basis: &DMatrix<f64>, z: &DVector<f64>) -> DVector<f64> {
        let mut v = DVector::zeros(self.rover.model.nv());
        for (k, &d) in self.dofs.iter().enumerate() {
            v[d] = (basis.row(k) * z)[0];
        }
        v
    }

    /// `q` moved by the admissible motion `z`, its loops closed again.
    fn moved(&mut self, q: &DVector<f64>, basis: &DMatrix<f64>, z: &DVector<f64>) -> DVector<f64> {
        let model = self.rover.model;
        let v = self.rates(basis, z);
        let mut rate = DVector::zeros(model.nv());
        config_rate(model, q, &v, &mut rate);
        let mut next = q.clone();
        retract(model, q, &rate, &mut next);
        if !model.loops().is_empty() {
            // A failed projection leaves a configuration the next evaluation rejects as
            // non-finite or as a rise in energy.
            let _ = project_positions(model, &mut next, LOOP_TOL, LOOP_ITERS, &mut self.ws);
        }
        next
    }

    /// The Hessian of the energy along `basis` at `q`, by forward differences of its gradient.
    fn hessian(
        &mut self,
        state: &PathState,
        g_w: &Vector3<f64>,
        basis: &DMatrix<f64>,
        gradient: &DVector<f64>,
    ) -> DMatrix<f64> {
        let m = basis.ncols();
        let mut h = DMatrix::zeros(m, m);
        for k in 0..m {
            let mut z = DVector::zeros(m);
            z[k] = FD_STEP;
            let q = self.moved(&state.q, basis, &z);
            let force = self.evaluate(&q, state, g_w).force;
            h.set_column(k, &((self.gradient(&force, basis) - gradient) / FD_STEP));
        }
        0.5 * (&h + h.transpose())
    }

    /// Descends the energy from `state.q` to a minimum at gravity `g_w`, the springs anchored
    /// as they are; `Tipped` if the rover falls instead.
    fn descend(&mut self, state: &mut PathState, g_w: &Vector3<f64>) -> Outcome {
        let model = self.rover.model;
        let mut damping = 0.0;
        let mut checkpoint_j = f64::INFINITY;
        for step in 0..MAX_DESCENT_STEPS {
            if !state.q.iter().all(|x| x.is_finite()) {
                return Outcome::Tipped;
            }
            let here = self.evaluate(&state.q, state, g_w);
            if self.tipped() {
                return Outcome::Tipped;
            }
            let basis = admissible_motions(model, &state.q, &self.dofs, &mut self.ws);
            let gradient = self.gradient(&here.force, &basis);
            if gradient.amax() < self.gradient_tol {
                return Outcome::Stands;
            }
            if step % STALL_STEPS == 0 {
                // Steps that no longer lower the energy have met a kink: a wheel poised at the
                // plane with its frozen Coulomb circle, whose spring vanishes as it lifts. The
                // return mapping's next pass shrinks that circle with the load.
                if checkpoint_j - here.energy_j < STALL_REL * here.energy_j.abs().max(1.0) {
                    return Outcome::Stands;
                }
                checkpoint_j = here.energy_j;
            }
            let h = self.hessian(state, g_w, &basis, &gradient);
            let scale = h.diagonal().amax().max(f64::MIN_POSITIVE);
            loop {
                let shifted = &h + DMatrix::identity(h.nrows(), h.ncols()) * (damping * scale);
                let Some(factor) = shifted.cholesky() else {
                    damping = raise(damping);
                    continue;
                };
                let mut z = -factor.solve(&gradient);
                let size = largest_rate(model, &self.rates(&basis, &z));
                if size > TRUST_RAD {
                    z *= TRUST_RAD / size;
                }
                let q = self.moved(&state.q, &basis, &z);
                let there = self.evaluate(&q, state, g_w);
                if accepts(
                    &here,
                    &there,
                    &gradient,
                    &self.gradient(&there.force, &basis),
                ) {
                    state.q = q;
                    self.note_lifts(state);
                    damping = if damping < 1e-9 { 0.0 } else { damping / 4.0 };
                    break;
                }
                damping = raise(damping);
                if damping > 1e12 {
                    // No step lowers the energy: a minimum to round-off.
                    return Outcome::Stands;
                }
            }
        }
        Outcome::Tipped
    }

    /// Stands the rover at gravity `g_w`, from the shape and springs it had at the last slope:
    /// the step's return mapping. Each pass descends with every spring's Coulomb circle frozen
    /// at the loads of the pass before (a spring past it slides, at the force μ N), until the
    /// loads the passes find are the ones they froze; then the springs are carried to the new
    /// shape (see [`Self::reanchor`]).
    fn settle(&mut self, state: &mut PathState, g_w: &Vector3<f64>) -> Outcome {
        self.fall.clear();
        let mut trial = state.clone();
        // Per wheel: how much of the change its load asks for the next pass takes, and the
        // change's sign last pass. A spring near lift-off can slide so far with a small circle
        // that its load then asks for a large one, and back: where the change flips its sign
        // the step is halved, so the passes close in on the load between.
        let mut relaxation = vec![1.0; trial.wheels.len()];
        let mut last_sign = vec![0.0; trial.wheels.len()];
        for _ in 0..MAX_SLIP_PASSES {
            if self.descend(&mut trial, g_w) == Outcome::Tipped {
                return Outcome::Tipped;
            }
            let capacities = self.capacities(&trial);
            if self.consistent(&trial, &capacities) {
                self.reanchor(&mut trial);
                *state = trial;
                return Outcome::Stands;
            }
            for (i, (w, c)) in trial.wheels.iter_mut().zip(&capacities).enumerate() {
                let change = c - w.capacity_m;
                if change * last_sign[i] < 0.0 {
                    relaxation[i] *= 0.5;
                }
                last_sign[i] = change.signum();
                w.capacity_m += relaxation[i] * change;
            }
        }
        Outcome::Tipped
    }

    /// Notes the wheels down at the last equilibrium that the step to `state.q` (its kinematics
    /// in the workspace) lifted off the plane.
    fn note_lifts(&mut self, state: &PathState) {
        let group: Vec<usize> = (0..state.wheels.len())
            .filter(|&i| {
                state.wheels[i].touching
                    && !self.fall.iter().flatten().any(|&j| j == i)
                    && self.spring_stretch(state, i).0 <= 0.0
            })
            .collect();
        if !group.is_empty() {
            self.fall.push(group);
        }
    }

    /// Each wheel's Coulomb circle [m] at the loads of `state.q`.
    fn capacities(&mut self, state: &PathState) -> Vec<f64> {
        forward_kinematics(self.rover.model, &state.q, &mut self.ws);
        (0..state.wheels.len())
            .map(|i| {
                let k = self.springs[i];
                let (depth, _) = self.spring_stretch(state, i);
                k.friction_coefficient * k.normal_n_per_m * depth.max(0.0) / k.tangential_n_per_m
            })
            .collect()
    }

    /// Whether the pass that ended at `state` froze the circles its loads give (`capacities`,
    /// kinematics of `state.q` in the workspace): a sliding spring's circle within
    /// [`SLIP_TOL_M`] of its load's, a sticking one inside its load's circle.
    fn consistent(&self, state: &PathState, capacities: &[f64]) -> bool {
        (0..state.wheels.len()).all(|i| {
            let frozen = state.wheels[i].capacity_m;
            let y = self.spring_stretch(state, i).1.norm();
            if y > frozen {
                (capacities[i] - frozen).abs() <= SLIP_TOL_M
            } else {
                y <= capacities[i] + SLIP_TOL_M
            }
        })
    }

    /// Carries the springs to the shape `state.q`: each touching wheel keeps its extension,
    /// held to its Coulomb circle, and is anchored at its new contact point; a wheel off the
    /// plane is released.
    fn reanchor(&mut self, state: &mut PathState) {
        let model = self.rover.model;
        forward_kinematics(model, &state.q, &mut self.ws);
        for i in 0..state.wheels.len() {
            let s = &self.rover.supports[i];
            let (depth, extension) = self.spring_stretch(state, i);
            let pose = self.ws.body_pose(s.body);
            let contact_w = s.contact_point_w(&self.ws);
            let w = &mut state.wheels[i];
            w.anchor_b = pose.inverse().transform_point(&contact_w);
            w.anchor_w = contact_w;
            w.touching = depth > 0.0;
            let norm = extension.norm();
            w.extension_w = if !w.touching {
                Vector3::zeros()
            } else if norm > w.capacity_m {
                extension * (w.capacity_m / norm)
            } else {
                extension
            };
        }
        let capacities = self.capacities(state);
        for (w, c) in state.wheels.iter_mut().zip(capacities) {
            w.capacity_m = c;
        }
    }

    /// The potential energy at gravity `g_w` that the settling from `before` to `after`
    /// released [J]: what a snap can turn into motion (friction and the dampers take some).
    fn released_j(&mut self, before: &PathState, after: &PathState, g_w: &Vector3<f64>) -> f64 {
        let start = self.evaluate(&before.q, before, g_w).energy_j;
        start - self.evaluate(&after.q, after, g_w).energy_j
    }

    /// The energy stability margin of the rover standing at `state` under gravity `g_w` [J]
    /// on its touching wheels' contact points ([`crate::margin`]).
    fn energy_margin_j(&mut self, state: &PathState, g_w: &Vector3<f64>) -> f64 {
        let model = self.rover.model;
        forward_kinematics(model, &state.q, &mut self.ws);
        let mass = total_mass(model);
        let com_w = first_moment_w(model, &self.ws) / mass;
        let points: Vec<Vector3<f64>> = self
            .rover
            .supports
            .iter()
            .zip(&state.wheels)
            .filter(|(_, w)| w.touching)
            .map(|(s, _)| s.contact_point_w(&self.ws))
            .collect();
        energy_stability_margin_j(mass, &com_w, &points, g_w)
    }

    /// Whether, at the kinematics in the workspace, the chassis has turned past
    /// [`TIP_ROTATION_RAD`] or every wheel has slid a radius.
    fn tipped(&self) -> bool {
        let model = self.rover.model;
        if let (Some(root), Some(start)) = (root_body(model), self.start_attitude) {
            let now = self.ws.body_pose(root).rotation;
            if (start.inverse() * now).angle() > TIP_ROTATION_RAD {
                return true;
            }
        }
        self.rover
            .supports
            .iter()
            .all(|s| (s.contact_point_w(&self.ws) - s.point_w).norm() > SLIDE_RADII * s.radius_m)
    }

    /// The passive joints pressing on a stop at `q`, `[njoints]`.
    fn on_stops(&self, q: &DVector<f64>) -> Vec<bool> {
        self.rover
            .model
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| match (&joint.stop, self.held[j]) {
                (Some(stop), false) => {
                    let qj = q[joint.q_offset];
                    qj < stop.lower || qj > stop.upper
                }
                _ => false,
            })
            .collect()
    }
}

/// A tangential spring of stiffness `k` [N/m] at extension `y` [m] with its Coulomb circle of
/// radius `capacity_m` [m] frozen: its energy [J] and the force on the wheel [N]. Past the
/// circle the anchor slides and the force is `k c` against the extension; the energy
/// `k c |y| − ½ k c²` is what that force derives from, continuous with `½ k |y|²` at the circle,
/// so one descent finds where sticking and sliding springs balance together.
fn friction(k: f64, y: &Vector3<f64>, capacity_m: f64) -> (f64, Vector3<f64>) {
    let norm = y.norm();
    if norm <= capacity_m {
        (0.5 * k * norm * norm, -k * y)
    } else {
        (
            k * capacity_m * (norm - 0.5 * capacity_m),
            -k * capacity_m * y / norm,
        )
    }
}

/// The next damping of a rejected step.
fn raise(damping: f64) -> f64 {
    if damping == 0.0 { 1e-8 } else { damping * 4.0 }
}

/// A step is taken if it lowers the energy, or, where the energy's change is lost in its
/// round-off (a few kJ to 1e-13), if it lowers the gradient.
fn accepts(
    here: &Evaluation,
    there: &Evaluation,
    gradient_here: &DVector<f64>,
    gradient_there: &DVector<f64>,
) -> bool {
    if !there.energy_j.is_finite() {
        return false;
    }
    let round_off = 1e-12 * here.energy_j.abs().max(1.0);
    there.energy_j < here.energy_j - round_off
        || (there.energy_j <= here.energy_j + round_off
            && gradient_there.norm() < gradient_here.norm())
}

/// The tip-over slope of a rover on contact springs at heading `heading_rad` (the downhill
/// direction's azimuth in the rover's frame, counter-clockwise from its forward axis), by
/// following its equilibrium as the slope rises (see the module's documentation).
///
/// Errors if the rover is malformed, a support has no springs, it cannot stand on level
/// ground, or it still stands just below 90°.
pub fn tipover_along_path(
    rover: &StandingRover<'_>,
    heading_rad: f64,
) -> Result<TipoverPrediction, StaticsError> {
    let slopes = SlopeGravity::new(rover, heading_rad)?;
    let (g0, gravity_at) = (slopes.level, |s: f64| slopes.at(s));
    let model = rover.model;
    let mut path = Path::new(rover)?;
    let mut state = path.initial_state();
    if path.settle(&mut state, &g0) == Outcome::Tipped {
        return Err(StaticsError::CannotStand {
            reason: "it finds no equilibrium on level ground".into(),
        });
    }
    let mut liftoffs: Vec<Liftoff> = Vec::new();
    let mut snap_tipover_rad = None;
    let (mut slope, mut step) = (0.0, COARSE_STEP_RAD);
    loop {
        let next = slope + step;
        if next > LIMIT_RAD {
            return Err(StaticsError::NoTipover {
                limit_rad: LIMIT_RAD,
            });
        }
        let mut trial = state.clone();
        let g_w = gravity_at(next);
        let outcome = path.settle(&mut trial, &g_w);
        let changed = trial.touching() != state.touching();
        // Only the first snap that could carry the rover over is located.
        let snapped = outcome == Outcome::Stands
            && snap_tipover_rad.is_none()
            && path.released_j(&state, &trial, &g_w) > path.energy_margin_j(&trial, &g_w);
        if (outcome == Outcome::Tipped || changed || snapped) && step > FINE_STEP_RAD {
            step *= 0.5;
            continue;
        }
        if snapped {
            snap_tipover_rad = Some(slope);
        }
        if outcome == Outcome::Tipped {
            // The wheels the fall lifts first are the lift-off at the tip.
            if let Some(first) = path.fall.first() {
                let names = first.iter().map(|&i| rover.supports[i].name.clone());
                let liftoff = Liftoff {
                    slope_rad: next,
                    names: names.collect(),
                    held_joints: Vec::new(),
                };
                record(&mut liftoffs, liftoff);
            }
            break;
        }
        let liftoff = lifted(&path, &state, &trial, next);
        if !liftoff.names.is_empty() {
            record(&mut liftoffs, liftoff);
        }
        state = trial;
        slope = next;
        step = (2.0 * step).min(COARSE_STEP_RAD);
    }
    Ok(TipoverPrediction {
        tipover_rad: slope,
        liftoffs,
        joints_at_tipover: joint_coordinates(model, &state.q),
        snap_tipover_rad,
    })
}

/// The normal loads [N] of a rover on contact springs standing under gravity `gravity_w`, in
/// the order of its supports: its equilibrium reached from its standing configuration with the
/// springs unstretched (what [`crate::loads`] gives for a rover on springs).
pub(crate) fn loads_on_springs(
    rover: &StandingRover<'_>,
    gravity_w: &Vector3<f64>,
) -> Result<Vec<f64>, StaticsError> {
    let mut path = Path::new(rover)?;
    let mut state = path.initial_state();
    if path.settle(&mut state, gravity_w) == Outcome::Tipped {
        return Err(StaticsError::CannotStand {
            reason: "it finds no equilibrium on its springs at that gravity".into(),
        });
    }
    forward_kinematics(rover.model, &state.q, &mut path.ws);
    Ok((0..state.wheels.len())
        .map(|i| path.springs[i].normal_n_per_m * path.spring_stretch(&state, i).0.max(0.0))
        .collect())
}

/// The wheels that left the plane between `before` and `after` at `slope_rad`, and the joints
/// that came onto a stop.
fn lifted(path: &Path<'_, '_>, before: &PathState, after: &PathState, slope_rad: f64) -> Liftoff {
    let names = path
        .rover
        .supports
        .iter()
        .zip(before.wheels.iter().zip(&after.wheels))
        .filter(|(_, (b, a))| b.touching && !a.touching)
        .map(|(s, _)| s.name.clone())
        .collect();
    let (was, now) = (path.on_stops(&before.q), path.on_stops(&after.q));
    let held_joints = path
        .rover
        .model
        .joints()
        .iter()
        .enumerate()
        .filter(|&(j, _)| now[j] && !was[j])
        .map(|(_, joint)| joint.name.clone())
        .collect();
    Liftoff {
        slope_rad,
        names,
        held_joints,
    }
}

/// Each 1-DoF joint's coordinate at `q`, by name.
fn joint_coordinates(model: &Model, q: &DVector<f64>) -> Vec<(String, f64)> {
    model
        .joints()
        .iter()
        .filter(|j| j.nq() == 1)
        .map(|j| (j.name.clone(), q[j.q_offset]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sliding branch's force is the energy's gradient, and both meet the sticking
    /// branch's at the circle.
    #[test]
    fn the_friction_energy_is_continuous_at_the_circle_and_its_force_is_its_gradient() {
        let (k, c) = (3.0e5, 1e-3);
        let y_at = |r: f64| Vector3::new(0.6 * r, 0.8 * r, 0.0);
        let inside = friction(k, &y_at(c * (1.0 - 1e-12)), c);
        let outside = friction(k, &y_at(c * (1.0 + 1e-12)), c);
        // A step of 2e-12 of the radius changes either branch by that share at most.
        assert!((inside.0 - outside.0).abs() < 1e-10 * inside.0);
        assert!((inside.1 - outside.1).norm() < 1e-9 * inside.1.norm());
        for r in [0.5 * c, 3.0 * c] {
            let (e, f) = friction(k, &y_at(r), c);
            let h = 1e-9;
            let e_plus = friction(k, &y_at(r + h), c).0;
            let e_minus = friction(k, &y_at(r - h), c).0;
            let along = y_at(1.0);
            assert!(
                ((e_plus - e_minus) / (2.0 * h) + f.dot(&along)).abs() < 1e-6 * f.norm(),
                "r = {r}: energy {e}, force {f}"
            );
        }
        // Past the circle the force is μ N: k c whatever the extension.
        assert!((friction(k, &y_at(5.0 * c), c).1.norm() - k * c).abs() < 1e-9);
    }
}
