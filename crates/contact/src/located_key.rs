//! Which inputs a pair's located contact (closest pair, contact frame, relative twist) was
//! computed from, so that the next rate evaluation at the accepted state adopts the after-step
//! stage's answer instead of solving the same geometry again.
//!
//! Locating a pair is a pure function of the wheel's pose and twist, of the pair's warm start
//! (when the closest pair reads it) and of its tracked coordinates (with kinematics tracking),
//! besides the pair's fixed surfaces and options. The key holds the bits of exactly those
//! inputs: it matches only an evaluation that would compute the same numbers, whatever state
//! the simulation was restored to in between. Comparing bits, not values, keeps `−0` apart
//! from `+0` (a function may tell them apart) and lets equal NaNs match, which is safe for a
//! pure function of the bits.

use crate::tracked_coords::COORD_STATES;
use roverdyn_spatial::{Pose, Twist};

/// The bits of the inputs one pair was located from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct LocatedKey {
    pose: [u64; 12],
    twist: [u64; 6],
    /// The warm-start block, if the closest pair depended on it.
    warm: Option<[u64; COORD_STATES]>,
    /// The tracked-coordinate block, with kinematics tracking.
    tracked: Option<[u64; COORD_STATES]>,
}

/// The bits of `values` into `out`, entry for entry (plain slices: a chain of iterators here
/// cost as much as the rest of the key).
fn write_bits(out: &mut [u64], values: &[f64]) {
    for (o, v) in out.iter_mut().zip(values) {
        *o = v.to_bits();
    }
}

fn bits<const N: usize>(values: &[f64]) -> [u64; N] {
    let mut out = [0; N];
    write_bits(&mut out, values);
    out
}

impl LocatedKey {
    /// The key of a pair located at the wheel pose `x_ws` with twist `v_wb_w`, reading the
    /// warm-start block `warm` and the tracked block `tracked` where given.
    pub(crate) fn new(
        x_ws: &Pose,
        v_wb_w: &Twist,
        warm: Option<&[f64]>,
        tracked: Option<&[f64]>,
    ) -> Self {
        let mut pose = [0; 12];
        write_bits(&mut pose[..9], x_ws.rotation.matrix().as_slice());
        write_bits(&mut pose[9..], x_ws.translation.as_slice());
        Self {
            pose,
            twist: bits(v_wb_w.0.as_slice()),
            warm: warm.map(bits),
            tracked: tracked.map(bits),
        }
    }

    /// Whether this is the key of a pair located at `(x_ws, v_wb_w)` reading `warm` and
    /// `tracked` ([`LocatedKey::new`]'s arguments), compared in place.
    pub(crate) fn matches(
        &self,
        x_ws: &Pose,
        v_wb_w: &Twist,
        warm: Option<&[f64]>,
        tracked: Option<&[f64]>,
    ) -> bool {
        fn same(bits: &[u64], values: &[f64]) -> bool {
            bits.len() == values.len() && bits.iter().zip(values).all(|(b, v)| *b == v.to_bits())
        }
        fn same_block(bits: &Option<[u64; COORD_STATES]>, values: Option<&[f64]>) -> bool {
            match (bits, values) {
                (Some(b), Some(v)) => same(b, v),
                (None, None) => true,
                _ => false,
            }
        }
        same(&self.pose[9..], x_ws.translation.as_slice())
            && same(&self.twist, v_wb_w.0.as_slice())
            && same(&self.pose[..9], x_ws.rotation.matrix().as_slice())
            && same_block(&self.warm, warm)
            && same_block(&self.tracked, tracked)
    }

    /// The same key with the warm-start block `warm` instead.
    pub(crate) fn with_warm(self, warm: &[f64]) -> Self {
        Self {
            warm: Some(bits(warm)),
            ..self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3, Vector6};

    #[test]
    fn a_key_matches_only_the_same_bits_of_every_input() {
        let pose = Pose::new(
            Rotation3::from_euler_angles(0.1, -0.2, 0.3),
            Vector3::new(1.0, 2.0, 0.14),
        );
        let twist = Twist(Vector6::new(0.0, 0.3, 0.0, 0.05, 0.0, -1e-3));
        let warm = [0.5, -0.1, 0.2, 0.3, 0.0, 1e-3, 1.0];
        let key = LocatedKey::new(&pose, &twist, Some(&warm), None);
        assert_eq!(key, LocatedKey::new(&pose, &twist, Some(&warm), None));
        assert!(key.matches(&pose, &twist, Some(&warm), None));
        let ulp = |x: f64| f64::from_bits(x.to_bits() + 1);
        let mut moved = pose;
        moved.translation.z = ulp(moved.translation.z);
        assert_ne!(
            key,
            LocatedKey::new(&moved, &twist, Some(&warm), None),
            "pose"
        );
        let mut turned = twist;
        turned.0[5] = ulp(turned.0[5]);
        assert_ne!(
            key,
            LocatedKey::new(&pose, &turned, Some(&warm), None),
            "twist"
        );
        let mut warm2 = warm;
        warm2[1] = ulp(warm2[1]);
        assert_ne!(
            key,
            LocatedKey::new(&pose, &twist, Some(&warm2), None),
            "warm"
        );
        assert_ne!(
            key,
            LocatedKey::new(&pose, &twist, None, None),
            "warm unread"
        );
        assert_ne!(
            key,
            LocatedKey::new(&pose, &twist, Some(&warm), Some(&warm)),
            "tracked"
        );
        let mut signed = twist;
        signed.0[0] = -0.0;
        assert_ne!(
            key,
            LocatedKey::new(&pose, &signed, Some(&warm), None),
            "−0 vs +0"
        );
    }
}
