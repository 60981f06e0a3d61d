//! The next step's first rate evaluation adopts what the after-step stage located at the same
//! state instead of solving the contact geometry again: it changes no number, it really saves
//! the solve, and a changed state (another pose, another warm start, as after restoring a
//! snapshot) is always solved afresh.

mod common;

use common::*;
use nalgebra::{DVector, Vector3};
use roverdyn_contact::{TrackingMethod, WheelContact};
use roverdyn_geometry::obstacle::Superellipsoid;
use roverdyn_geometry::shapes::EnvironmentSurface;
use roverdyn_geometry::terrain::Sinusoid;
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_multibody::{self as mb, Model, Workspace};
use roverdyn_sim::{RunSettings, TimeSeries, simulate_assembly};
use roverdyn_spatial::Pose;
use roverdyn_system::{
    Component, ComponentStates, ComponentStatesMut, MechanismView, PortEfforts, TerrainState,
};

const R: f64 = 0.2;

fn corrugation() -> EnvironmentSurface {
    EnvironmentSurface::Sinusoid(Sinusoid {
        amplitude_m: 0.02,
        wavelength_m: 2.0,
        azimuth_rad: 0.3,
        phase_rad: 0.0,
    })
}

/// A ball wheel on `ground`, with an ellipsoidal rock ahead (a surface with a periodic
/// parameter) if `rock`.
fn wheel(model: &Model, ground: EnvironmentSurface, rock: bool) -> WheelContact {
    let mut w = sphere_wheel(model, "ball", R);
    w.add_surface(
        "terrain",
        ground,
        Pose::identity(),
        rigid(1e5, 1e3, 1e5, 5e2, 0.7),
    );
    if rock {
        w.add_surface(
            "rock",
            EnvironmentSurface::Obstacle(Superellipsoid::ellipsoid([0.2, 0.3, 0.15]).unwrap()),
            Pose::from_translation(Vector3::new(0.6, 0.05, 0.0)),
            rigid(1e5, 1e3, 1e5, 5e2, 0.5),
        );
    }
    w
}

fn run(
    ground: EnvironmentSurface,
    tracking: TrackingMethod,
    kind: IntegratorKind,
    adoption: bool,
) -> TimeSeries {
    let model = ball(10.0, R, Vector3::new(0.0, 0.0, -G));
    let mut w = wheel(&model, ground, true);
    w.set_tracking(tracking).set_adoption(adoption);
    // Bouncing along at 1.5 m/s into the rock: the pairs make and break contact.
    let s0 = free_state(&model, [0.0, 0.0, 0.21], [0.0, 8.0, 0.0], [1.5, 0.0, 0.0]);
    let settings = RunSettings::new(0.6, 1e-3, IntegratorSettings::new(kind)).sampled_every(0.01);
    simulate_assembly(&model, vec![Box::new(w)], &s0, &settings, &mut |_| {})
        .unwrap()
        .series
}

#[test]
fn a_spheroid_wheel_adopting_its_projection_changes_no_number() {
    // A wheel that is not a sphere takes the four-unknown projection, adopted where settled.
    let model = ball(10.0, R, Vector3::new(0.0, 0.0, -G));
    let series = |adoption: bool, kind: IntegratorKind| {
        let mut w = WheelContact::new(
            "ball_contact",
            &model,
            "ball",
            Pose::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2),
            roverdyn_geometry::shapes::WheelSurface::Spheroid(roverdyn_geometry::wheel::Spheroid {
                radius_m: R,
                half_width_m: 0.08,
            }),
            R,
            0.16,
        )
        .unwrap();
        w.add_surface(
            "terrain",
            corrugation(),
            Pose::identity(),
            rigid(1e5, 1e3, 1e5, 5e2, 0.7),
        );
        w.set_adoption(adoption);
        let s0 = free_state(&model, [0.0, 0.0, 0.199], [0.0, 7.5, 0.0], [1.5, 0.0, 0.0]);
        let settings =
            RunSettings::new(0.3, 1e-3, IntegratorSettings::new(kind)).sampled_every(0.01);
        simulate_assembly(&model, vec![Box::new(w)], &s0, &settings, &mut |_| {})
            .unwrap()
            .series
    };
    for kind in [IntegratorKind::SemiImplicitEuler, IntegratorKind::Rk4] {
        let (adopted, solved) = (series(true, kind), series(false, kind));
        assert!(adopted.rows.len() > 10);
        let bits =
            |t: &TimeSeries| -> Vec<u64> { t.rows.iter().flatten().map(|x| x.to_bits()).collect() };
        assert_eq!(bits(&adopted), bits(&solved), "{kind:?}");
    }
}

#[test]
fn adopting_the_after_step_geometry_changes_no_number() {
    // Every method (one evaluation a step, four, the adaptive one with its reused stage, the
    // implicit one's damper), both tracking methods, a plane and a curved terrain, with a rock.
    let kinds = [
        IntegratorKind::SemiImplicitEuler,
        IntegratorKind::Rk4,
        IntegratorKind::Dopri5,
        IntegratorKind::ImplicitEuler,
    ];
    for ground in [plane(0.0), corrugation()] {
        for tracking in [TrackingMethod::Projection, TrackingMethod::Kinematics] {
            for kind in kinds {
                let adopted = run(ground.clone(), tracking, kind, true);
                let solved = run(ground.clone(), tracking, kind, false);
                let rock = adopted.column("ball_contact.rock.in_contact").unwrap();
                assert!(rock.contains(&1.0), "the rock is never touched");
                assert_eq!(adopted.columns, solved.columns);
                assert_eq!(adopted.rows.len(), solved.rows.len());
                for (a, b) in adopted.rows.iter().zip(&solved.rows) {
                    for ((x, y), name) in a.iter().zip(b).zip(&adopted.columns) {
                        assert_eq!(
                            x.to_bits(),
                            y.to_bits(),
                            "{name} at t = {}, {ground:?}, {tracking:?}, {kind:?}",
                            a[0]
                        );
                    }
                }
            }
        }
    }
}

/// The state of a ball rolling along x at 1.5 m/s, its centre 1 mm below the radius over the
/// ground's height there, at time `t`.
fn rolling(model: &Model, ground: &EnvironmentSurface, t: f64) -> (DVector<f64>, DVector<f64>) {
    let x = 1.5 * t;
    let h = match ground {
        EnvironmentSurface::Sinusoid(s) => {
            let k = std::f64::consts::TAU / s.wavelength_m;
            s.amplitude_m * (k * x * s.azimuth_rad.cos() + s.phase_rad).sin()
        }
        _ => 0.0,
    };
    let s = free_state(
        model,
        [x, 0.0, h + R - 1e-3],
        [0.0, 7.5, 0.0],
        [1.5, 0.0, 0.0],
    );
    (s.q, s.v)
}

fn kinematics(model: &Model, q: &DVector<f64>, v: &DVector<f64>) -> Workspace {
    let mut ws = Workspace::new(model);
    mb::forward_kinematics(model, q, &mut ws);
    mb::forward_velocities(model, v, &mut ws);
    ws
}

/// The bits of one evaluation at `(q, v)` with the component states `x`, `d`: rates, wheel
/// wrench and power.
fn evaluate(
    w: &mut WheelContact,
    model: &Model,
    (q, v): &(DVector<f64>, DVector<f64>),
    x: &[f64],
    d: &[f64],
) -> Vec<u64> {
    let ws = kinematics(model, q, v);
    let view = MechanismView {
        t: 0.0,
        model,
        q,
        v,
        ws: &ws,
    };
    let terrain = TerrainState::default();
    let states = ComponentStates {
        continuous: x,
        discrete: d,
        terrain: &terrain,
        inputs: &[],
    };
    let mut rates = vec![0.0; x.len()];
    let mut efforts = PortEfforts::new(model.nv());
    let p = w.evaluate(&view, states, &mut rates, &mut efforts);
    let wrench = efforts.wrenches[0].wrench;
    rates
        .iter()
        .chain(wrench.0.iter())
        .chain([p.supplied_w, p.dissipated_w].iter())
        .map(|r| r.to_bits())
        .collect()
}

/// The after-step stage at `(q, v)`: updates `x` and `d` in place.
fn after_step(
    w: &mut WheelContact,
    model: &Model,
    (q, v): &(DVector<f64>, DVector<f64>),
    x: &mut [f64],
    d: &mut [f64],
) {
    let ws = kinematics(model, q, v);
    let view = MechanismView {
        t: 0.0,
        model,
        q,
        v,
        ws: &ws,
    };
    let mut terrain = TerrainState::default();
    let states = ComponentStatesMut {
        continuous: x,
        discrete: d,
        terrain: &mut terrain,
        inputs: &[],
    };
    w.after_step(&view, states);
}

/// A wheel on `ground` that adopts and one that never does, with the initial continuous and
/// discrete states.
fn pair_of_wheels(
    model: &Model,
    ground: &EnvironmentSurface,
) -> (WheelContact, WheelContact, Vec<f64>, Vec<f64>) {
    let adopting = wheel(model, ground.clone(), false);
    let mut solving = wheel(model, ground.clone(), false);
    solving.set_adoption(false);
    let mut x = vec![0.0; adopting.n_states()];
    let mut d = vec![0.0; adopting.n_discrete()];
    adopting.initial_states(&mut x);
    adopting.initial_discrete(&mut d);
    (adopting, solving, x, d)
}

/// Semi-implicit Euler's pattern over `steps` steps of a ball rolling on `ground`: an
/// evaluation at the state, then the after-step stage at the next state. Returns how many
/// geometry solves the wheel made, each evaluation checked bit for bit against a wheel that
/// never adopts.
fn solves_over_steps(ground: EnvironmentSurface, steps: usize) -> u64 {
    let model = ball(10.0, R, Vector3::new(0.0, 0.0, -G));
    let (mut adopting, mut solving, mut x, mut d) = pair_of_wheels(&model, &ground);
    for k in 0..steps {
        let at = rolling(&model, &ground, k as f64 * 1e-3);
        let want = evaluate(&mut solving, &model, &at, &x, &d);
        assert_eq!(
            evaluate(&mut adopting, &model, &at, &x, &d),
            want,
            "step {k}"
        );
        let next = rolling(&model, &ground, (k + 1) as f64 * 1e-3);
        after_step(&mut adopting, &model, &next, &mut x, &mut d);
    }
    adopting.geometry_solves()
}

#[test]
fn semi_implicit_euler_solves_each_pair_once_per_step() {
    // 100 steps: the first evaluation solves (nothing was located before it), then each step
    // one solve in its after-step stage and none in the next step's evaluation: on the plane
    // the closed form ignores the warm start. On the corrugation the evaluation adopts only
    // where the after-step's Newton answer is settled (a step from it moves no bit, so the
    // new warm start reproduces it); elsewhere it solves again, from that warm start.
    let steps = 100;
    assert_eq!(solves_over_steps(plane(0.0), steps), steps as u64 + 1);
    let curved = solves_over_steps(corrugation(), steps);
    println!("corrugation: {curved} solves in {steps} steps");
    assert!(
        curved > steps as u64 + 1 && curved < 2 * steps as u64,
        "{curved} solves"
    );
}

#[test]
fn a_changed_state_is_solved_afresh() {
    let model = ball(10.0, R, Vector3::new(0.0, 0.0, -G));
    for ground in [plane(0.0), corrugation()] {
        let (mut adopting, mut solving, mut x, mut d) = pair_of_wheels(&model, &ground);
        let a = rolling(&model, &ground, 0.0);
        // Two after-steps, so the warm start is a converged one.
        after_step(&mut adopting, &model, &a, &mut x, &mut d);
        let (x_a, d_old) = (x.clone(), d.clone());
        after_step(&mut adopting, &model, &a, &mut x, &mut d);
        let n = adopting.geometry_solves();
        // Another pose, one ulp of height away.
        let mut b = a.clone();
        b.0[2] = f64::from_bits(b.0[2].to_bits() + 1);
        let want = evaluate(&mut solving, &model, &b, &x, &d);
        assert_eq!(evaluate(&mut adopting, &model, &b, &x, &d), want);
        assert_eq!(adopting.geometry_solves(), n + 1, "{ground:?}: pose");
        // The same pose and twist with another twist component.
        let mut c = a.clone();
        c.1[4] += 1e-3;
        let want = evaluate(&mut solving, &model, &c, &x, &d);
        assert_eq!(evaluate(&mut adopting, &model, &c, &x, &d), want);
        assert_eq!(adopting.geometry_solves(), n + 2, "{ground:?}: twist");
        // The same pose with the states of an earlier snapshot: the old warm start (a tiny
        // change) and the old spring states. On the plane the warm start is not read, so
        // only the corrugation must solve again.
        let mut d_moved = d_old.clone();
        d_moved[0] = f64::from_bits(d_moved[0].to_bits() + 1);
        let want = evaluate(&mut solving, &model, &a, &x_a, &d_moved);
        assert_eq!(evaluate(&mut adopting, &model, &a, &x_a, &d_moved), want);
        let warm_read = matches!(ground, EnvironmentSurface::Sinusoid(_));
        let expected = n + 2 + u64::from(warm_read);
        assert_eq!(
            adopting.geometry_solves(),
            expected,
            "{ground:?}: warm start"
        );
        // And the state itself is adopted.
        let want = evaluate(&mut solving, &model, &a, &x, &d);
        assert_eq!(evaluate(&mut adopting, &model, &a, &x, &d), want);
        assert_eq!(adopting.geometry_solves(), expected, "{ground:?}: adopted");
    }
}
