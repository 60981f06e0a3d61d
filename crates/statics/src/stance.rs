//! The rover as the slope sweep carries it: its configuration, the wheels still down, and the
//! passive joints held, with the one way it changes shape: after a loss of support it moves
//! along its unbalanced motion until a joint stop catches it ([`Stance::settle`]).
//!
//! A joint stop is a unilateral constraint. A passive joint that reaches its limit on the way
//! is set exactly at the limit and held there; the rover re-seats on the wheels still down
//! (each keeps touching the plane it stood on, its contact point moving round its rim as the
//! wheel turns), and the sweep goes on in that shape. A passive joint with no wheel left down
//! beyond it hangs in the air; it is held where it is (its swing would move the whole centre
//! of mass by millimetres: Type-E's rear bogie, 20 kg with its centre of mass 0.1 m below its
//! pivot, by under 2 mm over 15°); so is one that still carries a wheel down and that nothing
//! bounds (no stop of its own, nor one a loop ties it to): the prediction cannot follow it. A joint on a
//! lifted wheel's path that a loop closure ties to the joints still carrying (the hinge of a
//! parallelogram leg: Type-D's, whose front legs have no stops) is not held: it cannot swing
//! alone, and holding it would lock the rocker it hangs on (Type-D at ψ = 120° then stood
//! rigid to 50.1°, where with its rockers free to turn to their stops it is predicted to tip
//! at 33.1°, simulated 38.0°).
//!
//! The way an unbalanced rover goes is the statics' own: the motion on which gravity does the
//! work that the least-squares loads leave unbalanced (`Equations::descent`), followed in
//! steps of [`STEP_RAD`] (a translation counted per [`REACH_M`]) with the wheels still down
//! re-seated after each. A rover whose wheels have all left their places by a radius has slid
//! and cannot stand. Where it ends (which
//! stop catches it) is what the prediction needs; the path between is quasi-static and not
//! the dynamics', which could overshoot a stop only in a simulation that is not settled.

use nalgebra::{DMatrix, DVector, Rotation3, Vector3};
use roverdyn_multibody::{
    BodyId, JointKind, Model, Workspace, config_rate, forward_kinematics, point_jacobian,
    project_positions, retract,
};

use crate::equations::Equations;
use crate::loads::{Balance, Scale, Verdict};
use crate::motions::{admissible_motions, unlocked_dofs};
use crate::{Liftoff, StandingRover, Support};

/// The largest joint or chassis rotation of one settling step [rad] (0.1°): a stop is met
/// exactly (the step is shortened to land on it), so the step only sets how closely the
/// path follows the unbalanced motion as it turns.
pub(crate) const STEP_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// The chassis rotation from its standing attitude past which the rover has tipped [rad]: 45°,
/// also the threshold of `roverdyn stability`'s watcher, which takes it from here. A rover that
/// stands is turned only as far as its stops let the chassis go while every module keeps a
/// wheel down, and past that nothing turns it back, so the threshold must lie above every
/// standing shape: Type-D, with its rockers at their 20° stops and its bogies at 25°, stands
/// with its chassis turned 28° to 29° (simulated at ψ = 120°, 32.5° to 38° of slope), too
/// close to the 30° this once was. A rover that tips turns on past 90°.
pub const TIP_ROTATION_RAD: f64 = std::f64::consts::PI / 4.0;

/// The length that makes a translation's step comparable to a turn's [m]: a step of
/// [`STEP_RAD`] moves the chassis by at most 1.7 mm, a rover's parts by as much as they move
/// when it turns 0.1° about a point a metre away.
const REACH_M: f64 = 1.0;

/// A rover has slid, and cannot stand, once every wheel down has its contact point this many of
/// its radii from where it stood: a wheel that keeps its place moves its contact point only
/// round its rim, by r φ as it tilts by φ, and no wheel of a standing rover tilts by a radian
/// (the same threshold as `roverdyn stability`'s watcher).
const SLIDE_RADII: f64 = 1.0;

/// Settling steps before the motion is declared unending (300° of turning at [`STEP_RAD`]).
const MAX_SETTLE_STEPS: usize = 3000;

/// A wheel is re-seated on its plane to this [m], and loops closed to it.
const SEAT_TOL_M: f64 = 1e-12;

/// Newton iterations of one re-seat (it starts a [`STEP_RAD`] step away, so converges in 3).
const SEAT_ITERS: usize = 8;

/// A joint whose row in the orthonormal basis of admissible motions is below this is held by
/// them: a genuine motion turns it by a share of order one, round-off leaves 1e-15.
const SWING_TOL: f64 = 1e-9;

/// How settling ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Settled {
    /// The rover stands with non-negative loads.
    Stands,
    /// It turned past [`TIP_ROTATION_RAD`], lost every wheel, slid, or found no stop.
    Tipped,
}

/// The sweep's state.
pub(crate) struct Stance<'r, 'a> {
    rover: &'r StandingRover<'a>,
    /// The configuration now, `[nq]`.
    q: DVector<f64>,
    /// The supports with their contact points at `q`.
    supports: Vec<Support>,
    /// Indices of the wheels down, ascending.
    pub(crate) down: Vec<usize>,
    /// Per joint: held at one of its stops.
    stopped: Vec<bool>,
    /// Per joint: held where it hangs (no wheel down beyond it).
    hanging: Vec<bool>,
    equations: Equations,
    ws: Workspace,
}

impl<'r, 'a> Stance<'r, 'a> {
    pub(crate) fn new(rover: &'r StandingRover<'a>) -> Self {
        let model = rover.model;
        let njoints = model.joints().len();
        let held = rover.initial_locks();
        Self {
            rover,
            q: rover.q.clone(),
            supports: rover.supports.clone(),
            down: (0..rover.supports.len()).collect(),
            stopped: vec![false; njoints],
            hanging: vec![false; njoints],
            equations: Equations::new(model, rover.q, &rover.supports, &held),
            ws: Workspace::new(model),
        }
    }

    pub(crate) fn balance(&self, g_w: &Vector3<f64>) -> Balance {
        Balance::of(&self.equations, &self.down, g_w)
    }

    /// The joints held now: the rover's own locks, those at a stop and those hanging.
    fn held(&self) -> Vec<bool> {
        let mut held = self.rover.initial_locks();
        for (j, h) in held.iter_mut().enumerate() {
            *h |= self.stopped[j] || self.hanging[j];
        }
        held
    }

    /// Lifts the active supports at `indices` (into `down`), holds the passive joints on their
    /// paths that are left with no wheel down beyond them or have no stop, and returns the
    /// lift-off at `slope_rad`.
    pub(crate) fn lift(&mut self, indices: &[usize], slope_rad: f64) -> Liftoff {
        let lifted: Vec<usize> = indices.iter().map(|&i| self.down[i]).collect();
        self.down.retain(|s| !lifted.contains(s));
        let model = self.rover.model;
        let carrying: Vec<usize> = self
            .down
            .iter()
            .flat_map(|&s| passive_path(model, self.rover.supports[s].body))
            .collect();
        let locks = self.rover.initial_locks();
        let swinging = self.swinging_joints(&carrying);
        let unbounded = self.unbounded_joints();
        let mut held_joints = Vec::new();
        for &s in &lifted {
            for j in passive_path(model, self.rover.supports[s].body) {
                let free = !locks[j] && !self.hanging[j] && !self.stopped[j];
                let holds = if carrying.contains(&j) {
                    unbounded[j]
                } else {
                    swinging[j]
                };
                if free && holds {
                    self.hanging[j] = true;
                    held_joints.push(model.joints()[j].name.clone());
                }
            }
        }
        self.rebuild();
        Liftoff {
            slope_rad,
            names: lifted
                .iter()
                .map(|&s| self.rover.supports[s].name.clone())
                .collect(),
            held_joints,
        }
    }

    /// Per joint: whether it can still turn with the chassis and every joint in `carrying`
    /// held, i.e. swing alone in the air. A joint that a loop closure ties to a carrying joint
    /// (a parallelogram's hinge under a lifted wheel) cannot: its travel is the carrying
    /// joint's, bounded by that joint's stop, and holding it would lock the carrying joint too.
    fn swinging_joints(&mut self, carrying: &[usize]) -> Vec<bool> {
        let model = self.rover.model;
        let mut held = self.held();
        for (j, joint) in model.joints().iter().enumerate() {
            held[j] |= carrying.contains(&j) || joint.kind == JointKind::Free;
        }
        self.turning_with(&held)
    }

    /// Per joint: whether nothing bounds its travel, i.e. it has no stop and still turns with
    /// the chassis and every joint that has a stop held. A stop-less joint that a loop closure
    /// ties to one with a stop (the hinges of Type-D's parallelograms, slaved to their rocker or
    /// bogie pivot) is bounded by that stop, and holding it would lock the pivot too (Type-D at
    /// ψ = 30°, its carrier's hinge held when a middle wheel lifts, then stood rigid to 53.2°;
    /// with the rocker free to its stop it is predicted to tip at 42.3°, simulated 42.1°).
    fn unbounded_joints(&mut self) -> Vec<bool> {
        let model = self.rover.model;
        let mut held = self.held();
        for (j, joint) in model.joints().iter().enumerate() {
            held[j] |= joint.stop.is_some() || joint.kind == JointKind::Free;
        }
        self.turning_with(&held)
    }

    /// Per joint: whether some admissible motion with the joints `held` held turns it.
    fn turning_with(&mut self, held: &[bool]) -> Vec<bool> {
        let model = self.rover.model;
        let dofs = unlocked_dofs(model, held);
        let basis = admissible_motions(model, &self.q, &dofs, &mut self.ws);
        model
            .joints()
            .iter()
            .map(|joint| {
                dofs.iter()
                    .position(|&d| d == joint.v_offset)
                    .is_some_and(|row| basis.row(row).norm() > SWING_TOL)
            })
            .collect()
    }

    /// Moves the rover at gravity `g_w` until it stands or has tipped; lift-offs on the way are
    /// passed to `lifted` (the sweep's record of them).
    pub(crate) fn settle(
        &mut self,
        g_w: &Vector3<f64>,
        scale: &Scale,
        slope_rad: f64,
        lifted: &mut dyn FnMut(Liftoff),
    ) -> Settled {
        let mut step = STEP_RAD;
        let mut last: Option<DVector<f64>> = None;
        for _ in 0..MAX_SETTLE_STEPS {
            let balance = self.balance(g_w);
            match balance.verdict(scale) {
                Verdict::Stands => return Settled::Stands,
                Verdict::Pulls(p) => {
                    lifted(self.lift(&p, slope_rad));
                    last = None;
                }
                Verdict::Unbalanced => {
                    let v = self
                        .equations
                        .descent(&balance.unbalanced, self.rover.model.nv());
                    // A motion that turned back has passed a balance inside the stops: the
                    // steps halve to converge on it.
                    if last.as_ref().is_some_and(|l| l.dot(&v) < 0.0) {
                        step *= 0.5;
                    }
                    self.descend(&v, step);
                    last = Some(v);
                }
            }
            if self.down.is_empty() || self.chassis_rotation_rad() > TIP_ROTATION_RAD || self.slid()
            {
                return Settled::Tipped;
            }
        }
        Settled::Tipped
    }

    /// One step of at most `step_rad` along the unbalanced motion `v`, shortened to land on the
    /// first stop it meets.
    fn descend(&mut self, v: &DVector<f64>, step_rad: f64) {
        let model = self.rover.model;
        let turn = largest_rate(model, v);
        if turn <= 0.0 {
            // Nothing is unbalanced that moves: no step to take.
            self.q.fill(f64::NAN);
            return;
        }
        let mut h = step_rad / turn;
        let mut catching = None;
        let held = self.held();
        for (j, joint) in model.joints().iter().enumerate() {
            let (Some(stop), false) = (&joint.stop, held[j]) else {
                continue;
            };
            let (qj, rate) = (self.q[joint.q_offset], v[joint.v_offset]);
            let limit = if rate > 0.0 { stop.upper } else { stop.lower };
            let to_stop = (limit - qj) / rate;
            if rate != 0.0 && to_stop < h {
                h = to_stop.max(0.0);
                catching = Some((j, limit));
            }
        }
        let mut rate = DVector::zeros(model.nv());
        config_rate(model, &self.q, &(v * h), &mut rate);
        let mut next = self.q.clone();
        retract(model, &self.q, &rate, &mut next);
        if let Some((j, limit)) = catching {
            next[model.joints()[j].q_offset] = limit;
            self.stopped[j] = true;
        }
        self.q = next;
        self.reseat();
        self.touch_down();
        self.rebuild();
    }

    /// Puts every wheel still down back on its plane and closes the loops, moving only the
    /// joints not held, by Gauss–Newton with least-norm steps.
    fn reseat(&mut self) {
        let model = self.rover.model;
        let held = self.held();
        let dofs = unlocked_dofs(model, &held);
        let fixed: Vec<(usize, f64)> = model
            .joints()
            .iter()
            .zip(&held)
            .filter(|(j, h)| **h && j.nq() == 1)
            .map(|(j, _)| (j.q_offset, self.q[j.q_offset]))
            .collect();
        let mut jac = DMatrix::zeros(3, model.nv());
        for _ in 0..SEAT_ITERS {
            if !model.loops().is_empty() {
                // A loop's projection may move a held joint by its round-off; it is put back.
                let _ = project_positions(model, &mut self.q, SEAT_TOL_M, 20, &mut self.ws);
                for &(o, value) in &fixed {
                    self.q[o] = value;
                }
            }
            forward_kinematics(model, &self.q, &mut self.ws);
            let gaps: Vec<f64> = self
                .down
                .iter()
                .map(|&s| self.supports[s].clearance_m(&self.ws, &self.rover.supports[s]))
                .collect();
            if gaps.iter().all(|g| g.abs() < SEAT_TOL_M) {
                return;
            }
            let basis = admissible_motions(model, &self.q, &dofs, &mut self.ws);
            let mut rows = DMatrix::zeros(self.down.len(), basis.ncols());
            for (r, &s) in self.down.iter().enumerate() {
                let support = &self.supports[s];
                point_jacobian(
                    model,
                    &self.q,
                    support.body,
                    &support.centre_b,
                    &mut self.ws,
                    &mut jac,
                );
                let along_normal = support.normal_w.transpose() * jac.select_columns(&dofs);
                rows.row_mut(r).copy_from(&(along_normal * &basis));
            }
            let z = rows
                .svd(true, true)
                .solve(&DVector::from_vec(gaps), 1e-12)
                .expect("the SVD was asked for U and V");
            let mut v = DVector::zeros(model.nv());
            for (k, &d) in dofs.iter().enumerate() {
                v[d] = -(&basis * &z)[k];
            }
            let mut rate = DVector::zeros(model.nv());
            config_rate(model, &self.q, &v, &mut rate);
            let mut next = self.q.clone();
            retract(model, &self.q, &rate, &mut next);
            self.q = next;
        }
    }

    /// Wheels that were lifted and now reach their plane are down again.
    fn touch_down(&mut self) {
        forward_kinematics(self.rover.model, &self.q, &mut self.ws);
        for s in 0..self.supports.len() {
            if !self.down.contains(&s)
                && self.supports[s].clearance_m(&self.ws, &self.rover.supports[s]) < 0.0
            {
                self.down.push(s);
            }
        }
        self.down.sort_unstable();
    }

    /// Whether every wheel down has moved [`SLIDE_RADII`] of its radius from where it stood.
    fn slid(&self) -> bool {
        self.down.iter().all(|&s| {
            let (now, start) = (&self.supports[s], &self.rover.supports[s]);
            (now.point_w - start.point_w).norm() > SLIDE_RADII * start.radius_m
        })
    }

    /// The contact points and the equations at the configuration now.
    fn rebuild(&mut self) {
        let model = self.rover.model;
        forward_kinematics(model, &self.q, &mut self.ws);
        for s in &mut self.supports {
            s.point_w = s.contact_point_w(&self.ws);
        }
        self.equations = Equations::new(model, &self.q, &self.supports, &self.held());
    }

    /// The root body's rotation from its standing attitude [rad]; infinite if the
    /// configuration was lost.
    fn chassis_rotation_rad(&mut self) -> f64 {
        let model = self.rover.model;
        if !self.q.iter().all(|x| x.is_finite()) {
            return f64::INFINITY;
        }
        let Some(root) = root_body(model) else {
            return 0.0;
        };
        forward_kinematics(model, self.rover.q, &mut self.ws);
        let start: Rotation3<f64> = self.ws.body_pose(root).rotation;
        forward_kinematics(model, &self.q, &mut self.ws);
        let now: Rotation3<f64> = self.ws.body_pose(root).rotation;
        (start.inverse() * now).angle()
    }

    /// Each joint's coordinate now, by name (1-DoF joints).
    pub(crate) fn joint_angles(&self) -> Vec<(String, f64)> {
        self.rover
            .model
            .joints()
            .iter()
            .filter(|j| j.nq() == 1)
            .map(|j| (j.name.clone(), self.q[j.q_offset]))
            .collect()
    }
}

/// The largest rate in `v`, a translation's counted per [`REACH_M`]: a 1-DoF joint's rate, a
/// free joint's |ω| and its |v| / [`REACH_M`]. A motion that is nearly a translation (the
/// rover sliding on wheels past their friction limit) turns little, and a step bounded by its
/// turning alone would carry it kilometres.
pub(crate) fn largest_rate(model: &Model, v: &DVector<f64>) -> f64 {
    model
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute { .. } => v[j.v_offset].abs(),
            JointKind::Prismatic { .. } => v[j.v_offset].abs() / REACH_M,
            JointKind::Free => {
                let turning = v.fixed_rows::<3>(j.v_offset).norm();
                turning.max(v.fixed_rows::<3>(j.v_offset + 3).norm() / REACH_M)
            }
            JointKind::Fixed => 0.0,
        })
        .fold(0.0, f64::max)
}

/// The revolute and prismatic joints on the path from `body` to the root.
pub(crate) fn passive_path(model: &Model, body: BodyId) -> Vec<usize> {
    let mut out = Vec::new();
    let mut b = Some(body);
    while let Some(body) = b {
        let j = model.joint_of_body(body);
        if matches!(
            model.joint(j).kind,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. }
        ) {
            out.push(j.0);
        }
        b = model.body_parent(body);
    }
    out
}

/// The child of the first free joint on the world: the rover's chassis.
pub(crate) fn root_body(model: &Model) -> Option<BodyId> {
    (0..model.nbodies()).map(BodyId).find(|&b| {
        model.body_parent(b).is_none()
            && model.joint(model.joint_of_body(b)).kind == JointKind::Free
    })
}
