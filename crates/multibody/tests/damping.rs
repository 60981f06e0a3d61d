//! The damping matrix of the implicit dynamics against its definition `B = Σ Jᵀ D J` with the
//! dense frame Jacobians (a second algorithm), and the implicit accelerations against
//! `(M + h·B) v̇ = M v̇_explicit` with the dense mass matrix of the CRBA.

mod common;

use common::*;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3};
use roverdyn_multibody::*;
use roverdyn_spatial::{Pose, Twist};

/// A random symmetric positive semi-definite 6 × 6 damper `A Aᵀ`.
fn random_damper(rng: &mut Rng) -> Matrix6<f64> {
    let a = Matrix6::from_fn(|_, _| rng.range(-1.0, 1.0));
    a * a.transpose()
}

/// A random tree with dampers on two of its bodies, at a random state.
fn setup(seed: u64) -> (Model, DVector<f64>, DVector<f64>, Vec<BodyDamper>) {
    let mut rng = Rng::new(seed);
    let model = random_tree(7, false, true, &mut rng);
    let q = random_q(&model, &mut rng);
    let v = rng.vector(model.nv(), 1.0);
    let dampers = [3, 6]
        .map(|b| BodyDamper {
            body: BodyId(b),
            d_w: random_damper(&mut rng),
        })
        .to_vec();
    (model, q, v, dampers)
}

/// Entry `(j, k)` of the damping matrix left in `ws`, read through `damping_form`.
fn entry(ws: &Workspace, nv: usize, j: usize, k: usize) -> f64 {
    let unit = |i: usize| {
        (0..nv)
            .map(|r| f64::from(u8::from(r == i)))
            .collect::<Vec<_>>()
    };
    damping_form(ws, &unit(j), &unit(k))
}

fn implicit(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    dampers: &[BodyDamper],
    h: f64,
    ws: &mut Workspace,
) -> DVector<f64> {
    forward_kinematics(model, q, ws);
    forward_velocities(model, v, ws);
    let tau = DVector::zeros(model.nv());
    // A joint-port damper on every DoF, 0.1 k N·m·s/rad on DoF k.
    let joints = DVector::from_fn(model.nv(), |k, _| 0.1 * k as f64);
    let dampers = Dampers {
        bodies: dampers,
        joints: &joints,
    };
    forward_dynamics_implicit_after_kinematics(model, q, v, &tau, &[], dampers, h, ws).unwrap();
    ws.vdot().clone()
}

#[test]
fn damping_matrix_is_the_sum_of_jacobian_transpose_d_jacobian() {
    for seed in 1..6 {
        let (model, q, v, dampers) = setup(seed);
        let nv = model.nv();
        let mut ws = Workspace::new(&model);
        implicit(&model, &q, &v, &dampers, 1e-3, &mut ws);
        let mut expected = DMatrix::zeros(nv, nv);
        let mut j = DMatrix::zeros(6, nv);
        for d in &dampers {
            let port = FramePort {
                body: d.body,
                x_bf: Pose::identity(),
            };
            frame_jacobian(&model, &q, &port, Expressed::World, &mut ws, &mut j);
            expected += j.transpose() * d.d_w * &j;
        }
        for joint in model.joints().iter().filter(|j| j.nv() == 1) {
            expected[(joint.v_offset, joint.v_offset)] += joint.damping;
        }
        for k in 0..nv {
            expected[(k, k)] += 0.1 * k as f64;
        }
        // Products of unit-scale factors summed over ≤ 13 DoFs: rounding is ~1e-14.
        for r in 0..nv {
            for c in 0..nv {
                let got = entry(&ws, nv, r, c);
                assert!(
                    (got - expected[(r, c)]).abs() < 1e-11,
                    "seed {seed} B[{r},{c}]"
                );
            }
        }
    }
}

#[test]
fn implicit_accelerations_solve_the_mass_matrix_plus_h_times_b() {
    for seed in 1..6 {
        let (model, q, v, dampers) = setup(seed);
        let nv = model.nv();
        let h = 0.05;
        let mut ws = Workspace::new(&model);
        let vdot_implicit = implicit(&model, &q, &v, &dampers, h, &mut ws);
        let b = DMatrix::from_fn(nv, nv, |r, c| entry(&ws, nv, r, c));
        let tau = DVector::zeros(nv);
        forward_dynamics(&model, &q, &v, &tau, &[], &mut ws).unwrap();
        let vdot_explicit = ws.vdot().clone();
        let mut m = DMatrix::zeros(nv, nv);
        mass_matrix(&model, &q, &mut ws, &mut m);
        // Both sides are the same generalised force f = M v̇_explicit; relative to its size the
        // two factorisations agree to rounding of a system conditioned like M (≤ 1e-9 here).
        let lhs = (&m + &b * h) * &vdot_implicit;
        let rhs = &m * &vdot_explicit;
        let scale = rhs.amax().max(1.0);
        assert!((lhs - &rhs).amax() < 1e-9 * scale, "seed {seed}");
        assert!(
            (&vdot_implicit - &vdot_explicit).amax() > 1e-6 * vdot_explicit.amax(),
            "the dampers must change the accelerations in this test"
        );
    }
}

#[test]
fn a_point_damper_is_the_force_at_the_point_carried_to_the_origin() {
    let mut rng = Rng::new(9);
    let p = rng.vec3(2.0);
    let a = Matrix3::from_fn(|_, _| rng.range(-1.0, 1.0));
    let d = a * a.transpose();
    let damper = BodyDamper::at_point(BodyId(0), &p, &d);
    let twist: Twist = rng.twist(1.0);
    // The point's velocity from the spatial twist, the force there, and its wrench at the origin.
    let v_p = twist.linear() + twist.angular().cross(&p);
    let f = -(d * v_p);
    let expected: Vector3<f64> = p.cross(&f);
    let w = -(damper.d_w * twist.0);
    let tol = 1e-12 * (1.0 + w.amax());
    assert!((w.fixed_rows::<3>(0) - expected).amax() < tol);
    assert!((w.fixed_rows::<3>(3) - f).amax() < tol);
}

#[test]
fn implicit_accelerations_with_loops_obey_the_baumgarte_law() {
    // The loop closures' acceleration rows do not depend on the mass matrix, so with M + h·B in
    // the Delassus matrix the solution must still give d/dt (G v) = −2ζω G v − ω² e. Central
    // difference with h = 1e-6, bound 1e-6 relative, as in `loops_and_energy.rs`.
    let mut rng = Rng::new(41);
    let model = looped_tree(7, 5, 8, &mut rng);
    let q = random_q(&model, &mut rng);
    let v = rng.vector(model.nv(), 1.0);
    let dampers = [2, 5, 9].map(|b| BodyDamper {
        body: BodyId(b),
        d_w: random_damper(&mut rng),
    });
    let mut ws = Workspace::new(&model);
    let vdot = implicit(&model, &q, &v, &dampers, 0.05, &mut ws);
    let tau = DVector::zeros(model.nv());
    forward_dynamics(&model, &q, &v, &tau, &[], &mut ws).unwrap();
    assert!(
        (&vdot - ws.vdot()).amax() > 1e-6 * vdot.amax(),
        "the dampers must change the accelerations in this test"
    );
    constraint_violation(&model, &q, &v, &mut ws);
    let (e, c) = (
        ws.constraint_position_error().clone(),
        ws.constraint_velocity_error().clone(),
    );
    let h = 1e-6;
    let mut velocity_error_at = |s: f64| {
        let mut dq = DVector::zeros(model.nv());
        config_rate(&model, &q, &v, &mut dq);
        let mut qs = q.clone();
        retract(&model, &q, &(dq * s), &mut qs);
        constraint_violation(&model, &qs, &(&v + &vdot * s), &mut ws);
        ws.constraint_velocity_error().clone()
    };
    let c_rate = (velocity_error_at(h) - velocity_error_at(-h)) / (2.0 * h);
    let b = model.baumgarte();
    let expected = -&c * (2.0 * b.zeta * b.omega_rad_s) - &e * b.omega_rad_s.powi(2);
    assert!((c_rate - &expected).amax() < 1e-6 * (1.0 + expected.amax()));
}
