//! The dynamic single-wheel testbed (issue 5 item 5; seed §5's future work): a wheel on a
//! carriage driven at imposed slip under an imposed vertical load, as on the DLR single-wheel
//! test rig, simulated with the full contact pipeline and the simulation loop of `roverdyn-sim`.
//!
//! Mechanism: a carriage on a horizontal prismatic joint (x), a cross slide on it (y), a
//! vertical slider (z, free: it carries the load) and the wheel on a revolute joint about its
//! axle, yawed by the slip angle. PI velocity servos hold the carriage speed V, the sideways
//! speed at zero, and the wheel's spin ω = V cos β / (r (1 − i)) (driving, i ≥ 0) or
//! ω = V cos β (1 + i) / r (skid, i < 0). The slider's and wheel's weight is the load. At
//! steady state the carriage and lateral servos hold the wheel against the soil's force, whose
//! components along the wheel's heading and axle are the drawbar pull and the lateral force,
//! and the wheel servo supplies the driving torque; the sinkage is the contact's penetration.
//!
//! The rig runs any model of the wheel-model registry ([`WheelModelSpec`]): Wong-Reece, the
//! seed's hybrid model, or Coulomb friction on rigid ground, so the seed's model can be compared
//! with full terramechanics on the same carriage. The Wong-Reece wheel takes the same grousers,
//! slip-sinkage and front bulldozing as the steady-state solver ([`WongReeceSpec`]), and runs
//! at any slip angle (the lateral force needs the soil's density for side bulldozing, as in the
//! solver; without one the dynamic model has the lateral shear only).
//!
//! With slip-sinkage the exponent N(i) follows the instantaneous slip, which couples the
//! vertical mode to the drive servo: the transient decays more slowly, and at high slip with a
//! steep law the rig has no steady state at all (dry sand, n1 = 0.5, i = 0.4: a limit cycle of
//! ±0.02 in slip); the averages it reports are then not a steady state.

mod servo;

pub use servo::VelocityServo;

pub use nalgebra::{Matrix3, Vector3};
use roverdyn_contact::ContactError;
use roverdyn_contact::InteractionModel;
use roverdyn_contact::WheelContact;
use roverdyn_contact::wheel_model::{WheelModelSpec, WheelParams, WongReeceSpec};
use roverdyn_geometry::shapes::{EnvironmentSurface, WheelSurface};
use roverdyn_geometry::terrain::Plane;
use roverdyn_geometry::wheel::Sphere;
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_multibody::{JointKind, JointSpec, Model, ModelBuilder, State};
use roverdyn_sim::{Component, RunSettings, RunStatus, TimeSeries, simulate_assembly};
use roverdyn_spatial::{Pose, SpatialInertia};
use roverdyn_terramechanics::slip::slip_ratio;
use roverdyn_terramechanics::wong_reece::{MAX_SLIP_ANGLE_RAD, Operating};
use roverdyn_terramechanics::{Soil, SoilMemory, WongReece};

/// Gravity of the rig [m/s²].
const G: f64 = 9.81;

/// Below this axle and rim speed the rig's wheel reports no slip [m/s].
const REST_SPEED_M_PER_S: f64 = 1e-3;

/// The rig and the run.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicTestbed {
    /// Rim radius [m].
    pub radius_m: f64,
    /// Rim width [m].
    pub width_m: f64,
    /// Vertical load on the wheel [N].
    pub load_n: f64,
    /// The wheel-soil model, with its options. A wong-reece wheel's normal damping is set by the
    /// rig (critical for its vertical mode, per slip, see [`dynamic_wheel_test`]).
    pub model: WheelModelSpec,
    /// Carriage speed V [m/s].
    pub speed_m_per_s: f64,
    /// Slip angle β [rad]: the wheel is yawed on the carriage so that its lateral velocity over
    /// its forward velocity is tan β (lateral along the axle, +y of the wheel); a lateral servo
    /// holds the carriage's sideways speed at zero and reads the lateral force.
    pub slip_angle_rad: f64,
    /// Simulated time per slip [s].
    pub duration_s: f64,
    /// The results are averaged over the last `average_s` of each run [s].
    pub average_s: f64,
    /// Fixed RK4 step [s].
    pub dt_s: f64,
}

impl DynamicTestPoint {
    /// Whether the rig settled: the drawbar pull varies over the averaging window by less than
    /// `1e-3` of the load (the transient left after a settled run is orders of magnitude below
    /// that; a limit cycle is above it).
    pub fn settled(&self, load_n: f64) -> bool {
        self.drawbar_pull_spread_n < 1e-3 * load_n
    }
}

impl DynamicTestbed {
    /// A rig for any wheel model, with V = 0.1 m/s, 3 s per slip averaged over the last 0.5 s,
    /// and RK4 at 1 ms.
    pub fn with_model(radius_m: f64, width_m: f64, load_n: f64, model: WheelModelSpec) -> Self {
        Self {
            radius_m,
            width_m,
            load_n,
            model,
            speed_m_per_s: 0.1,
            slip_angle_rad: 0.0,
            duration_s: 3.0,
            average_s: 0.5,
            dt_s: 1e-3,
        }
    }

    /// What the wheel model reads of the rig's wheel.
    fn wheel(&self) -> WheelParams {
        WheelParams {
            radius_m: self.radius_m,
            width_m: self.width_m,
            rest_speed_m_per_s: REST_SPEED_M_PER_S,
            gravity_m_per_s2: G,
        }
    }
}

/// One slip's steady state, measured on the dynamic rig. Serialised with the keys of
/// `roverdyn wheel-test --json` where they exist (`slip`, `sinkage_m`, `entry_angle_rad`,
/// `drawbar_pull_n`, `torque_nm`); thrust and resistance are not separable on a rig.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DynamicTestPoint {
    /// Requested slip [-].
    pub slip_target: f64,
    /// Slip measured from the axle speed and the spin (mean over the window) [-].
    pub slip: f64,
    /// Sinkage (contact penetration) [m].
    pub sinkage_m: f64,
    /// Entry angle θ1 = acos(1 − z/r) [rad].
    pub entry_angle_rad: f64,
    /// Drawbar pull: the soil's force on the wheel along its heading, read off the carriage and
    /// lateral servos that hold it [N].
    pub drawbar_pull_n: f64,
    /// Largest minus smallest drawbar pull over the averaging window [N]: near zero when the
    /// rig has settled; large when it oscillates (then the means are not a steady state).
    pub drawbar_pull_spread_n: f64,
    /// Lateral force of the soil on the wheel, along its axle [N] (0 at slip angle 0).
    pub lateral_force_n: f64,
    /// Driving torque of the wheel servo [N·m].
    pub torque_nm: f64,
    /// Normal force of the soil on the wheel [N].
    pub normal_force_n: f64,
    /// Largest |energy-audit residual| of the run [J].
    pub max_energy_residual_j: f64,
    /// Energy the soil and the rig dissipated over the run [J].
    pub dissipated_j: f64,
}

fn invalid(field: &str, reason: String) -> ContactError {
    ContactError::invalid(format!("wheel_test.{field}"), reason)
}

/// The rig's masses: the wheel carries a fifth of the load as its own weight.
struct Rig {
    model: Model,
    wheel_mass_kg: f64,
    slider_mass_kg: f64,
}

fn rig_model(rig: &DynamicTestbed) -> Result<Rig, ContactError> {
    let total = rig.load_n / G;
    let (m_w, m_z, m_x) = (0.2 * total, 0.8 * total, 1.0);
    let i_w = 0.5 * m_w * rig.radius_m * rig.radius_m;
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let body = |m: f64, i: f64| {
        SpatialInertia::new(m, Vector3::zeros(), Matrix3::from_diagonal_element(i))
    };
    let cx = b.add_body("carriage", body(m_x, 1e-2));
    let cy = b.add_body("cross", body(m_x, 1e-2));
    let cz = b.add_body("slider", body(m_z, 1e-2));
    let w = b.add_body("wheel", body(m_w, i_w));
    // Yawed by −β, the wheel's heading x_w = (cos β, −sin β) and axle y_w = (sin β, cos β) see
    // the travel (V, 0) as V cos β forward and V sin β lateral.
    let yaw = Pose::from_axis_angle(&Vector3::z_axis(), -rig.slip_angle_rad);
    let joints = [
        JointSpec::new(
            "travel",
            JointKind::Prismatic {
                axis: Vector3::x_axis(),
            },
            None,
            cx,
            Pose::identity(),
        ),
        JointSpec::new(
            "sideways",
            JointKind::Prismatic {
                axis: Vector3::y_axis(),
            },
            Some(cx),
            cy,
            Pose::identity(),
        ),
        JointSpec::new(
            "lift",
            JointKind::Prismatic {
                axis: Vector3::z_axis(),
            },
            Some(cy),
            cz,
            Pose::identity(),
        ),
        JointSpec::new(
            "spin",
            JointKind::Revolute {
                axis: Vector3::y_axis(),
            },
            Some(cz),
            w,
            yaw,
        ),
    ];
    for j in joints {
        b.add_joint(j)
            .map_err(|e| invalid("model", e.to_string()))?;
    }
    let model = b.build().map_err(|e| invalid("model", e.to_string()))?;
    Ok(Rig {
        model,
        wheel_mass_kg: m_w,
        slider_mass_kg: m_z,
    })
}

fn joint_dof(model: &Model, name: &str) -> (usize, usize) {
    model
        .joint_by_name(name)
        .map(|id| {
            let j = model.joint(id);
            (j.q_offset, j.v_offset)
        })
        .unwrap_or((0, 0))
}

/// Spin rate for slip `i` at speed V on radius r (driving: i = 1 − V/(rω); skid: i = rω/V − 1).
fn spin_for_slip(slip: f64, v: f64, r: f64) -> f64 {
    if slip >= 0.0 {
        v / (r * (1.0 - slip))
    } else {
        v * (1.0 + slip) / r
    }
}

/// The samples of column `name` from `from_t` on.
fn tail(series: &TimeSeries, name: &str, from_t: f64) -> Vec<f64> {
    let (Some(t), Some(x)) = (series.column("t"), series.column(name)) else {
        return vec![f64::NAN];
    };
    t.iter()
        .zip(&x)
        .filter(|(ti, _)| **ti >= from_t)
        .map(|(_, xi)| *xi)
        .collect()
}

fn mean_tail(series: &TimeSeries, name: &str, from_t: f64) -> f64 {
    let x = tail(series, name, from_t);
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

/// Largest minus smallest sample of `name` from `from_t` on.
fn spread_tail(series: &TimeSeries, name: &str, from_t: f64) -> f64 {
    let x = tail(series, name, from_t);
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    hi - lo
}

fn check(rig: &DynamicTestbed, slips: &[f64]) -> Result<(), ContactError> {
    for (field, v) in [
        ("radius_m", rig.radius_m),
        ("width_m", rig.width_m),
        ("load_n", rig.load_n),
        ("speed_m_per_s", rig.speed_m_per_s),
        ("duration_s", rig.duration_s),
        ("average_s", rig.average_s),
        ("dt_s", rig.dt_s),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid(field, format!("must be > 0, got {v}")));
        }
    }
    let beta = rig.slip_angle_rad;
    if !(beta.is_finite() && beta.abs() <= MAX_SLIP_ANGLE_RAD) {
        return Err(invalid(
            "slip_angle_rad",
            format!("must lie in [-{MAX_SLIP_ANGLE_RAD}, {MAX_SLIP_ANGLE_RAD}] rad, got {beta}"),
        ));
    }
    if rig.average_s >= rig.duration_s {
        return Err(invalid(
            "average_s",
            format!(
                "must be shorter than duration_s = {}, got {}",
                rig.duration_s, rig.average_s
            ),
        ));
    }
    if slips.is_empty() {
        return Err(invalid("slip", "give at least one slip value".into()));
    }
    for (k, s) in slips.iter().enumerate() {
        // |i| = 1 means a locked wheel or a wheel spinning in place: no steady carriage run.
        if !(s.is_finite() && s.abs() < 1.0) {
            return Err(invalid(
                &format!("slip[{k}]"),
                format!("must lie in (-1, 1), got {s}"),
            ));
        }
    }
    Ok(())
}

/// Runs the rig once per slip and returns the steady-state figures.
pub fn dynamic_wheel_test(
    rig: &DynamicTestbed,
    slips: &[f64],
) -> Result<Vec<DynamicTestPoint>, ContactError> {
    check(rig, slips)?;
    let terra = |source| ContactError::Terra {
        context: "wheel_test".into(),
        source,
    };
    let built = rig_model(rig)?;
    let wheel = rig.wheel();
    let m_vertical = built.wheel_mass_kg + built.slider_mass_kg;
    // The stress integration does not depend on the slip: one solver for the damping estimates.
    let solver = match &rig.model {
        WheelModelSpec::WongReece(spec) => Some(spec.solver(&wheel).map_err(terra)?),
        _ => None,
    };
    slips
        .iter()
        .map(|&slip| {
            let model = match (&rig.model, &solver) {
                (WheelModelSpec::WongReece(spec), Some(wr)) => {
                    WheelModelSpec::WongReece(WongReeceSpec {
                        normal_damping_n_s_per_m: wong_reece_damping(
                            rig, wr, &spec.soil, m_vertical, slip,
                        )?,
                        ..spec.clone()
                    })
                }
                (other, _) => other.clone(),
            };
            let interaction = model.build("wheel_test", &wheel)?;
            run_one(rig, &built.model, &wheel, interaction, slip)
        })
        .collect()
}

/// Normal damping of a Wong-Reece wheel on the rig: the vertical mode is damped critically,
/// with the soil's vertical stiffness estimated from the steady-state solver's sinkage, `k ≈
/// (n + ½) W / z` (Bekker's W ∝ z^(n+½), seed C.10; n is the slip-sinkage exponent N(i) when
/// the wheel has one). The damping does no work at steady state.
fn wong_reece_damping(
    rig: &DynamicTestbed,
    wr: &WongReece,
    soil: &Soil,
    m_vertical_kg: f64,
    slip: f64,
) -> Result<f64, ContactError> {
    let guess = wr
        .solve(
            soil,
            Operating {
                slip,
                slip_angle_rad: 0.0,
            },
            &SoilMemory::default(),
            rig.load_n,
        )
        .map_err(|source| ContactError::Terra {
            context: "wheel_test".into(),
            source,
        })?;
    let n = wr
        .wheel()
        .slip_sinkage
        .map_or(soil.n, |s| s.exponent(soil.n, slip));
    let k_soil = (n + 0.5) * rig.load_n / guess.sinkage_m.max(1e-6);
    Ok(2.0 * (k_soil * m_vertical_kg).sqrt())
}

fn run_one(
    rig: &DynamicTestbed,
    model: &Model,
    wheel_params: &WheelParams,
    interaction: InteractionModel,
    slip: f64,
) -> Result<DynamicTestPoint, ContactError> {
    let r = wheel_params.radius_m;
    let v = rig.speed_m_per_s;
    let (sin_b, cos_b) = rig.slip_angle_rad.sin_cos();
    let omega = spin_for_slip(slip, v * cos_b, r);
    // The wheel's surface frame has z along the axle: turn S's z onto body y.
    let x_bs = Pose::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
    let mut wheel = WheelContact::new(
        "contact",
        model,
        "wheel",
        x_bs,
        WheelSurface::Sphere(Sphere { radius_m: r }),
        r,
        wheel_params.width_m,
    )?;
    wheel.set_rest_speed(wheel_params.rest_speed_m_per_s);
    wheel.add_surface(
        "terrain",
        EnvironmentSurface::Plane(Plane { height_m: 0.0 }),
        Pose::identity(),
        interaction,
    );
    let m_x: f64 = (0..model.nbodies())
        .map(|i| model.body_inertia(roverdyn_multibody::BodyId(i)).mass())
        .sum();
    let i_w = model
        .body_by_name("wheel")
        .map_or(1.0, |b| model.body_inertia(b).inertia_com()[(1, 1)]);
    // PI gains: bandwidth 100 rad/s, critically damped (kp = 2 ζ ω m, ki = ω² m).
    let bw = 100.0;
    let (_, dx) = joint_dof(model, "travel");
    let (_, dy) = joint_dof(model, "sideways");
    let (qz, _) = joint_dof(model, "lift");
    let (_, dw) = joint_dof(model, "spin");
    let servos = [
        VelocityServo {
            name: "carriage".into(),
            joint: "travel".into(),
            dof: dx,
            target: v,
            reverse_at_s: f64::INFINITY,
            kp: 2.0 * bw * m_x,
            ki: bw * bw * m_x,
        },
        VelocityServo {
            name: "lateral".into(),
            joint: "sideways".into(),
            dof: dy,
            target: 0.0,
            reverse_at_s: f64::INFINITY,
            kp: 2.0 * bw * m_x,
            ki: bw * bw * m_x,
        },
        VelocityServo {
            name: "drive".into(),
            joint: "spin".into(),
            dof: dw,
            target: omega,
            reverse_at_s: f64::INFINITY,
            kp: 2.0 * bw * i_w,
            ki: bw * bw * i_w,
        },
    ];
    let mut s0 = State::neutral(model);
    s0.q[qz] = r;
    s0.v[dx] = v;
    s0.v[dw] = omega;
    let mut components: Vec<Box<dyn Component>> = vec![Box::new(wheel)];
    components.extend(
        servos
            .into_iter()
            .map(|s| Box::new(s) as Box<dyn Component>),
    );
    let settings = RunSettings::new(
        rig.duration_s,
        rig.dt_s,
        IntegratorSettings::new(IntegratorKind::Rk4),
    )
    .sampled_every(rig.dt_s.max(0.01));
    let out = simulate_assembly(model, components, &s0, &settings, &mut |_| {})
        .map_err(|e| invalid("run", e.to_string()))?;
    if let RunStatus::Diverged { t_s, reason } = &out.summary.status {
        return Err(invalid("run", format!("diverged at t = {t_s} s: {reason}")));
    }
    let from = rig.duration_s - rig.average_s;
    let s = &out.series;
    // Along the wheel's heading and axle (see `rig_model`).
    let (vx, vy) = (
        mean_tail(s, "travel.v", from),
        mean_tail(s, "sideways.v", from),
    );
    let v_heading = vx * cos_b - vy * sin_b;
    let w_mean = mean_tail(s, "spin.v", from);
    // The servos hold the wheel against the soil: the soil's force on it is minus their efforts.
    let (fx, fy) = (
        -mean_tail(s, "carriage.effort", from),
        -mean_tail(s, "lateral.effort", from),
    );
    let z = mean_tail(s, "contact.terrain.penetration_m", from);
    let dissipated = s
        .column("energy.dissipated")
        .and_then(|c| c.last().copied())
        .unwrap_or(f64::NAN);
    Ok(DynamicTestPoint {
        slip_target: slip,
        slip: slip_ratio(v_heading, w_mean * r, 1e-6),
        sinkage_m: z,
        entry_angle_rad: (1.0 - (z / r).clamp(0.0, 1.0)).acos(),
        drawbar_pull_n: fx * cos_b - fy * sin_b,
        drawbar_pull_spread_n: spread_tail(s, "carriage.effort", from),
        lateral_force_n: fx * sin_b + fy * cos_b,
        torque_nm: mean_tail(s, "drive.effort", from),
        normal_force_n: mean_tail(s, "contact.terrain.normal_force_n", from),
        max_energy_residual_j: out.summary.max_abs_energy_residual_j,
        dissipated_j: dissipated,
    })
}
