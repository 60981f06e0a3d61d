//! Which state the rate evaluation's kinematics belong to, so that an evaluation at a state
//! whose kinematics are already in its workspace skips them.
//!
//! The post-step stage computes the kinematics of the accepted state; the next step's first
//! rate evaluation is at that same state. Handing them over (a copy) instead of recomputing
//! them changes no number: forward kinematics is a pure function of `(q, v)`, and a key only
//! matches a state equal to the one it was taken at, entry for entry.

use nalgebra::DVector;

/// The `(q, v)` whose kinematics a workspace holds, if known. Sized once.
#[derive(Clone, Debug)]
pub(crate) struct KinematicsKey {
    q: DVector<f64>,
    v: DVector<f64>,
    known: bool,
}

impl KinematicsKey {
    /// A key for a model with `nq` coordinates and `nv` rates, knowing nothing yet.
    pub(crate) fn new(nq: usize, nv: usize) -> Self {
        Self {
            q: DVector::zeros(nq),
            v: DVector::zeros(nv),
            known: false,
        }
    }

    /// Whether the workspace holds the kinematics of exactly `(q, v)`. A NaN entry never
    /// matches, so a non-finite state is always recomputed.
    pub(crate) fn matches(&self, q: &DVector<f64>, v: &DVector<f64>) -> bool {
        self.known && self.q == *q && self.v == *v
    }

    /// The workspace now holds the kinematics of `(q, v)`.
    pub(crate) fn set(&mut self, q: &DVector<f64>, v: &DVector<f64>) {
        self.q.copy_from(q);
        self.v.copy_from(v);
        self.known = true;
    }

    /// The workspace's kinematics are of no known state (it was replaced).
    pub(crate) fn forget(&mut self) {
        self.known = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_only_the_state_it_was_set_at() {
        let mut key = KinematicsKey::new(2, 1);
        let (q, v) = (
            DVector::from_vec(vec![0.1, -0.2]),
            DVector::from_vec(vec![3.0]),
        );
        assert!(!key.matches(&q, &v), "nothing known yet");
        key.set(&q, &v);
        assert!(key.matches(&q, &v));
        let mut q2 = q.clone();
        q2[1] = f64::from_bits((-0.2f64).to_bits() + 1);
        assert!(!key.matches(&q2, &v), "one ulp in q");
        let v2 = DVector::from_vec(vec![3.0 + f64::EPSILON * 4.0]);
        assert!(!key.matches(&q, &v2), "a few ulps in v");
        key.forget();
        assert!(!key.matches(&q, &v), "forgotten");
        let nan = DVector::from_vec(vec![f64::NAN, -0.2]);
        key.set(&nan, &v);
        assert!(!key.matches(&nan, &v), "NaN is never equal");
    }
}
