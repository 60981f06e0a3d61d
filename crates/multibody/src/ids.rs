//! Typed indices of bodies, joints and loop closures.

/// Index of a body. In a built [`Model`](crate::Model), body `i`'s inbound joint is joint `i`, and every
/// body's parent has a smaller index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BodyId(pub usize);

/// Index of a joint. In a built [`Model`](crate::Model), joint `i` moves body `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct JointId(pub usize);

/// Index of a loop closure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct LoopId(pub usize);
