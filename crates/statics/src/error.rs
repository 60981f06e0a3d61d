//! Why a statics question has no answer. Every variant names what is wrong.

use thiserror::Error;

/// The errors of [`crate::loads`] and [`crate::tipover`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StaticsError {
    /// The rover was given no support points.
    #[error("the rover has no supports: give at least one wheel contact point")]
    NoSupports,
    /// A support sits on a body the model does not have.
    #[error("support `{support}`: body id {body} is not in the model, which has {nbodies} bodies")]
    UnknownBody {
        /// The support's name.
        support: String,
        /// The unknown body id.
        body: usize,
        /// How many bodies the model has.
        nbodies: usize,
    },
    /// A joint of `locked` is not in the model.
    #[error("locked joint id {joint} is not in the model, which has {njoints} joints")]
    UnknownJoint {
        /// The unknown joint id.
        joint: usize,
        /// How many joints the model has.
        njoints: usize,
    },
    /// A support point is not finite.
    #[error("support `{support}`: point_w must be finite, got {point_w:?}")]
    NonFinitePoint {
        /// The support's name.
        support: String,
        /// The point as given [m].
        point_w: [f64; 3],
    },
    /// The configuration does not fit the model.
    #[error("configuration q has {got} coordinates, the model needs {expected}")]
    ConfigurationLength {
        /// `q.len()`.
        got: usize,
        /// `model.nq()`.
        expected: usize,
    },
    /// Gravity (or a heading) is not usable.
    #[error("{what} must be finite and gravity non-zero, got {value:?}")]
    BadInput {
        /// "gravity" or "heading".
        what: &'static str,
        /// The value as given.
        value: Vec<f64>,
    },
    /// Some supports have springs and some do not.
    #[error(
        "{on_springs} of the {supports} supports stand on springs: give every support springs or none"
    )]
    MixedSupports {
        /// Supports with springs.
        on_springs: usize,
        /// All supports.
        supports: usize,
    },
    /// A prediction on contact springs was asked of supports without them.
    #[error("the path prediction needs every support on contact springs")]
    NeedsSprings,
    /// The model's bodies have no mass, so there is no weight to carry.
    #[error("the rover's bodies have no mass, so there is no weight to carry")]
    NoMass,
    /// The supports cannot carry the weight (at the gravity asked, or on level ground).
    #[error("the supports cannot carry the weight: {reason}")]
    CannotStand {
        /// Which wheel would have to pull, or which motion stays unbalanced.
        reason: String,
    },
    /// The rover still stands at the steepest slope searched.
    #[error("the rover still stands at a slope of {limit_rad} rad; no tip-over below it")]
    NoTipover {
        /// The steepest slope searched [rad].
        limit_rad: f64,
    },
}
