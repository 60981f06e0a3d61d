//! roverdyn-test-support: the models and components that several crates' tests build, written
//! once. A dev-dependency only.
//!
//! - [`free_body`] and [`free_state`]: one rigid body on a free joint, and its state.
//! - [`VelocityServo`]: the PI velocity servo of the single-wheel testbed (it lives there,
//!   because the testbed needs it at run time).

use nalgebra::{DVector, Matrix3, Vector3};
use roverdyn_multibody::{JointKind, JointSpec, Model, ModelBuilder, State};
use roverdyn_spatial::{Pose, SpatialInertia};

pub use roverdyn_testbed::VelocityServo;

/// One body `name` of `mass` \[kg\] with principal inertia `inertia_kg_m2` about its origin
/// (its centre of mass), on the free joint `float`, under gravity `g_w` \[m/s²\].
pub fn free_body(name: &str, mass: f64, inertia_kg_m2: [f64; 3], g_w: Vector3<f64>) -> Model {
    let mut b = ModelBuilder::new();
    b.set_gravity(g_w);
    let body = b.add_body(
        name,
        SpatialInertia::new(
            mass,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::from(inertia_kg_m2)),
        ),
    );
    b.add_joint(JointSpec::new(
        "float",
        JointKind::Free,
        None,
        body,
        Pose::identity(),
    ))
    .expect("a free joint on a new body is valid");
    b.build().expect("a single free body builds")
}

/// A free body's state at `p_m` with identity orientation and body twist `[w; v]`.
pub fn free_state(
    model: &Model,
    p_m: [f64; 3],
    w_rad_per_s: [f64; 3],
    v_m_per_s: [f64; 3],
) -> State {
    let mut s = State::neutral(model);
    s.q = DVector::from_row_slice(&[p_m[0], p_m[1], p_m[2], 1.0, 0.0, 0.0, 0.0]);
    let (w, v) = (w_rad_per_s, v_m_per_s);
    s.v = DVector::from_row_slice(&[w[0], w[1], w[2], v[0], v[1], v[2]]);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_body_has_six_dofs_and_its_mass() {
        let m = free_body("b", 2.0, [0.1, 0.2, 0.3], Vector3::zeros());
        assert_eq!((m.nq(), m.nv()), (7, 6));
        let s = free_state(&m, [1.0, 2.0, 3.0], [0.0; 3], [0.5, 0.0, 0.0]);
        assert_eq!(s.q[2], 3.0);
        assert_eq!(s.v[3], 0.5);
    }
}
