//! The duality of motion and force: the power pairing of a wrench with a twist, and the action
//! of a twist on wrenches that this pairing makes dual to its action on twists.

use crate::{Twist, Wrench};

impl Wrench {
    /// The power `τ·ω + f·v` [W] that this wrench delivers to a body moving with `twist`, both
    /// expressed in the same frame. This is the one pairing of wrenches with twists, and it does
    /// not depend on the frame.
    #[inline]
    pub fn power(&self, twist: &Twist) -> f64 {
        self.0.dot(&twist.0)
    }
}

impl Twist {
    /// The dual action on wrenches, `ad*(V) F = −ad(V)ᵀ F = [ω × τ + v × f; ω × f]`
    /// (Featherstone's force cross product `V ×* F`). With it the Newton–Euler equation of a rigid
    /// body reads `F = I A + V ×* (I V)`, and `power(ad*(V) F, W) = −power(F, ad(V) W)`.
    #[inline]
    pub fn ad_star(&self, f: &Wrench) -> Wrench {
        let (w, v) = (self.angular(), self.linear());
        let (t, fl) = (f.torque(), f.force());
        Wrench::new(w.cross(&t) + v.cross(&fl), w.cross(&fl))
    }
}
