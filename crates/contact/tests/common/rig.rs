//! The single-wheel rig at imposed slip, for wheels built by hand or from a `[contact]` section.
//!
//! One carriage on a horizontal prismatic joint carries wheels in line, each on its own free
//! vertical slider (its weight is the load) and revolute axle about y. PI velocity servos hold
//! the carriage speed and every wheel's spin at the same driving slip; at steady state the
//! carriage servo holds the wheels back with their drawbar pull and each drive servo supplies
//! its wheel's torque.

use super::{G, rk4};
use nalgebra::{Matrix3, Vector3};
use roverdyn_contact::WheelContact;
use roverdyn_multibody::{JointKind, JointSpec, Model, ModelBuilder, State};
use roverdyn_sim::{RunOutcome, RunStatus, TimeSeries, simulate_assembly};
use roverdyn_spatial::{Pose, SpatialInertia};
use roverdyn_system::Component;
use roverdyn_test_support::VelocityServo;

/// The rig's wheels and operating point. Wheel `w` is body `wheel_<w>` on joints `lift_<w>`
/// (slider) and `spin_<w>` (axle), driven by servo `drive_<w>`; the carriage is `travel`.
#[derive(Debug, Clone, Copy)]
pub struct Rig {
    /// Rim radius [m].
    pub radius_m: f64,
    /// Vertical load on each wheel [N].
    pub load_n: f64,
    /// Carriage speed V [m/s].
    pub speed_m_per_s: f64,
    /// Driving slip i ≥ 0 the drive servos impose.
    pub slip: f64,
    /// How far the first wheel runs ahead of the others [m].
    pub spacing_m: f64,
}

impl Rig {
    /// The mechanism for wheels `names`: each wheel weighs a fifth of the load, its slider the
    /// rest (as in the sim crate's testbed).
    pub fn model(&self, names: &[&str]) -> Model {
        let total = self.load_n / G;
        let (m_w, m_z) = (0.2 * total, 0.8 * total);
        let r = self.radius_m;
        let body = |m: f64, i: f64| {
            SpatialInertia::new(m, Vector3::zeros(), Matrix3::from_diagonal_element(i))
        };
        let mut b = ModelBuilder::new();
        b.set_gravity(Vector3::new(0.0, 0.0, -G));
        let cx = b.add_body("carriage", body(1.0, 1e-2));
        b.add_joint(JointSpec::new(
            "travel",
            JointKind::Prismatic {
                axis: Vector3::x_axis(),
            },
            None,
            cx,
            Pose::identity(),
        ))
        .unwrap();
        for (k, w) in names.iter().enumerate() {
            let x = if k == 0 { self.spacing_m } else { 0.0 };
            let s = b.add_body(format!("slider_{w}"), body(m_z, 1e-2));
            let wb = b.add_body(format!("wheel_{w}"), body(m_w, 0.5 * m_w * r * r));
            b.add_joint(JointSpec::new(
                format!("lift_{w}"),
                JointKind::Prismatic {
                    axis: Vector3::z_axis(),
                },
                Some(cx),
                s,
                Pose::from_translation(Vector3::new(x, 0.0, 0.0)),
            ))
            .unwrap();
            b.add_joint(JointSpec::new(
                format!("spin_{w}"),
                JointKind::Revolute {
                    axis: Vector3::y_axis(),
                },
                Some(s),
                wb,
                Pose::identity(),
            ))
            .unwrap();
        }
        b.build().unwrap()
    }

    /// Runs `model` (from [`Rig::model`] with `names`) with the contacts `wheels` for
    /// `duration_s` with RK4 at 1 ms, starting with every wheel just touching the plane z = 0;
    /// from `reverse_at_s` on the servos drive it backwards at the same speed and slip.
    pub fn run(
        &self,
        model: &Model,
        names: &[&str],
        wheels: Vec<WheelContact>,
        duration_s: f64,
        reverse_at_s: f64,
    ) -> RunOutcome {
        let r = self.radius_m;
        let omega = self.speed_m_per_s / (r * (1.0 - self.slip));
        let bw = 100.0; // servo bandwidth [rad/s], critically damped PI: kp = 2 ω m, ki = ω² m
        let m_all = 1.0 + names.len() as f64 * self.load_n / G;
        let i_w = 0.5 * 0.2 * self.load_n / G * r * r;
        let mut s0 = State::neutral(model);
        let (_, dx) = dofs(model, "travel");
        s0.v[dx] = self.speed_m_per_s;
        let mut comps: Vec<Box<dyn Component>> = wheels
            .into_iter()
            .map(|w| Box::new(w) as Box<dyn Component>)
            .collect();
        comps.push(Box::new(VelocityServo {
            name: "carriage".into(),
            joint: "travel".into(),
            dof: dx,
            target: self.speed_m_per_s,
            reverse_at_s,
            kp: 2.0 * bw * m_all,
            ki: bw * bw * m_all,
        }));
        for w in names {
            let (qz, _) = dofs(model, &format!("lift_{w}"));
            let (_, dw) = dofs(model, &format!("spin_{w}"));
            s0.q[qz] = r;
            s0.v[dw] = omega;
            comps.push(Box::new(VelocityServo {
                name: format!("drive_{w}"),
                joint: format!("spin_{w}"),
                dof: dw,
                target: omega,
                reverse_at_s,
                kp: 2.0 * bw * i_w,
                ki: bw * bw * i_w,
            }));
        }
        let out = simulate_assembly(model, comps, &s0, &rk4(duration_s, 1e-3, 0.01), &mut |_| {})
            .unwrap();
        assert_eq!(out.summary.status, RunStatus::Completed);
        out
    }
}

/// The (q, v) offsets of joint `joint`.
pub fn dofs(model: &Model, joint: &str) -> (usize, usize) {
    let j = model.joint(model.joint_by_name(joint).unwrap());
    (j.q_offset, j.v_offset)
}

/// Mean of column `name` over `t ∈ [from, to]`.
pub fn mean(series: &TimeSeries, name: &str, from: f64, to: f64) -> f64 {
    let t = super::col(series, "t");
    let x = super::col(series, name);
    let tail: Vec<f64> = t
        .iter()
        .zip(&x)
        .filter(|(ti, _)| **ti >= from - 1e-9 && **ti <= to + 1e-9)
        .map(|(_, xi)| *xi)
        .collect();
    tail.iter().sum::<f64>() / tail.len() as f64
}
