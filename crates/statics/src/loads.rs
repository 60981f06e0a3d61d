//! The wheel loads that balance the weight at one gravity: the least-norm solution of the
//! virtual-work equations.
//!
//! A statically determinate rover (Type-E: six equations for six wheels) has one solution. An
//! indeterminate one (four wheels on a rigid chassis) has a family; we take the one of least
//! `Σ N_i²`. For a rigid body on wheels of equal vertical stiffness that is the compliant
//! answer itself (the loads are then affine in the wheels' positions, which is the row space of
//! A), so it is what the simulation's critically damped contact springs settle to; for a
//! mechanism it is our choice, and the tip-over angle does not depend on it (only the order of
//! lift-offs inside an indeterminate group can).

use nalgebra::{DMatrix, DVector, Vector3};
use roverdyn_multibody::{BodyId, Workspace, forward_kinematics};

use crate::equations::Equations;
use crate::rover::total_mass;
use crate::{StandingRover, StaticsError};

/// A singular value of A below this share of the largest is dropped by the pseudo-inverse: the
/// equations are exact to round-off (1e-16), and their genuine rows are not 1e-10 weaker than
/// the strongest for a rover of ordinary proportions.
const PINV_TOL: f64 = 1e-10;

/// Loads and residuals below this share of the weight (times the rover's size, for residuals)
/// count as zero: 1e-9 leaves six orders above round-off, and the slope search probes 1e-6 rad
/// past an edge, where both grow to about 1e-6 of the weight.
const REL_TOL: f64 = 1e-9;

/// The loads on the active supports and how far they leave the equations unbalanced.
#[derive(Clone, Debug)]
pub(crate) struct Balance {
    /// `N_i` [N] of each active support, in the order asked.
    pub(crate) loads: Vec<f64>,
    /// `|A N − b|` [N and N·m].
    pub(crate) residual: f64,
    /// The generalised force nothing balances, `[nmotions]`, as the motion along which gravity
    /// does positive work: `A N − b` (`= f + A N`, f the weight's force).
    pub(crate) unbalanced: DVector<f64>,
}

/// Whether a balance can stand.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Verdict {
    /// Every load is non-negative and the equations hold.
    Stands,
    /// The equations hold only with these active supports (indices into the active list)
    /// pulling on the ground.
    Pulls(Vec<usize>),
    /// No loads along gravity balance the weight: some admissible motion stays unbalanced.
    Unbalanced,
}

/// The zero thresholds of a rover: loads against its weight, residuals against its weight
/// times its size.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scale {
    load_tol_n: f64,
    residual_tol: f64,
}

impl Scale {
    /// Thresholds from the weight at `|g_w|` and the largest distance of a support from the
    /// centre of mass (at least 1 m, since rotational rows are in N·m and translational in N).
    pub(crate) fn new(rover: &StandingRover<'_>, g_w: &Vector3<f64>) -> Self {
        let model = rover.model;
        let mass = total_mass(model);
        let mut ws = Workspace::new(model);
        forward_kinematics(model, rover.q, &mut ws);
        let com_w = (0..model.nbodies())
            .map(BodyId)
            .map(|b| {
                let i = model.body_inertia(b);
                ws.body_pose(b).transform_point(&i.com()) * i.mass()
            })
            .sum::<Vector3<f64>>()
            / mass;
        let size_m = rover
            .supports
            .iter()
            .map(|s| (s.point_w - com_w).norm())
            .fold(1.0, f64::max);
        let weight_n = mass * g_w.norm();
        Self {
            load_tol_n: REL_TOL * weight_n,
            residual_tol: REL_TOL * weight_n * size_m,
        }
    }
}

impl Balance {
    /// The least-norm loads of `A N = b` (least squares if it has no solution).
    pub(crate) fn solve(a: &DMatrix<f64>, b: &DVector<f64>) -> Self {
        if a.ncols() == 0 {
            return Self {
                loads: Vec::new(),
                residual: b.norm(),
                unbalanced: -b,
            };
        }
        let svd = a.clone().svd(true, true);
        let eps = PINV_TOL * svd.singular_values.max();
        let n = svd
            .solve(b, eps)
            .expect("the SVD was asked for U and V, and eps is non-negative");
        let unbalanced = a * &n - b;
        Self {
            residual: unbalanced.norm(),
            loads: n.iter().copied().collect(),
            unbalanced,
        }
    }

    /// The balance of the supports `active` under gravity `g_w`, with the loads along gravity.
    pub(crate) fn of(equations: &Equations, active: &[usize], g_w: &Vector3<f64>) -> Self {
        let (a, b) = equations.system(active, g_w);
        Self::solve(&a, &b)
    }

    /// Whether these loads can stand, at the thresholds of `scale`.
    pub(crate) fn verdict(&self, scale: &Scale) -> Verdict {
        if self.residual > scale.residual_tol {
            return Verdict::Unbalanced;
        }
        let pulling: Vec<usize> = (0..self.loads.len())
            .filter(|&i| self.loads[i] < -scale.load_tol_n)
            .collect();
        if pulling.is_empty() {
            Verdict::Stands
        } else {
            Verdict::Pulls(pulling)
        }
    }
}

/// The normal loads `N_i` [N] of every support, in the order of `rover.supports`, under gravity
/// `gravity_w` [m/s²], every wheel in contact: the loads along gravity that balance the weight
/// in every admissible virtual motion (see the crate documentation), the least-norm ones if
/// there are many.
///
/// Errors if the rover is malformed, if a wheel would have to pull, or if no loads along
/// gravity balance the weight.
pub fn loads(rover: &StandingRover<'_>, gravity_w: Vector3<f64>) -> Result<Vec<f64>, StaticsError> {
    rover.validate()?;
    check_gravity(&gravity_w)?;
    if rover.supports.iter().any(|s| s.springs.is_some()) {
        return crate::path::loads_on_springs(rover, &gravity_w);
    }
    let equations = Equations::new(
        rover.model,
        rover.q,
        &rover.supports,
        &rover.initial_locks(),
    );
    let all: Vec<usize> = (0..rover.supports.len()).collect();
    let balance = Balance::of(&equations, &all, &gravity_w);
    match balance.verdict(&Scale::new(rover, &gravity_w)) {
        Verdict::Stands => Ok(balance.loads),
        Verdict::Pulls(pulling) => Err(pulling_error(rover, &all, &balance, &pulling)),
        Verdict::Unbalanced => Err(unbalanced_error(&balance)),
    }
}

/// Gravity must be finite and non-zero.
pub(crate) fn check_gravity(g_w: &Vector3<f64>) -> Result<(), StaticsError> {
    if g_w.iter().all(|x| x.is_finite()) && g_w.norm() > 0.0 {
        Ok(())
    } else {
        Err(StaticsError::BadInput {
            what: "gravity",
            value: g_w.iter().copied().collect(),
        })
    }
}

/// "wheel `x` would have to pull with y N" for the first pulling wheel.
pub(crate) fn pulling_error(
    rover: &StandingRover<'_>,
    active: &[usize],
    balance: &Balance,
    pulling: &[usize],
) -> StaticsError {
    let names: Vec<String> = pulling
        .iter()
        .map(|&i| {
            format!(
                "`{}` ({:.3} N)",
                rover.supports[active[i]].name, balance.loads[i]
            )
        })
        .collect();
    StaticsError::CannotStand {
        reason: format!(
            "the wheels {} would have to pull on the ground",
            names.join(", ")
        ),
    }
}

/// "no loads along gravity balance the weight" with the size of the imbalance.
pub(crate) fn unbalanced_error(balance: &Balance) -> StaticsError {
    StaticsError::CannotStand {
        reason: format!(
            "no loads along gravity balance the weight (unbalanced generalised force {:.3e}); \
             is a passive joint without a wheel under it, or is a wheel free to roll?",
            balance.residual
        ),
    }
}
