//! The Wong-Reece rigid wheel on deformable soil (Wong & Reece 1967, Part I), with the
//! beyond-the-seed effects: lateral force and side bulldozing (Ishigami et al. 2007),
//! slip-sinkage (Ding et al. 2011), grousers (effective shear radius), Bekker bulldozing and
//! multi-pass memory (seed eq. C.4).
//!
//! Rim angles θ are measured from the downward vertical, positive forward. The soil touches the
//! rim from the entry angle θ1 (front) to the exit angle −θ2 (rear).
//! - Maximum normal stress at `θm = (c1 + c2 i) θ1` (Wong & Reece 1967, eq. 8; clamped to [0, θ1]).
//! - Front, θm ≤ θ ≤ θ1: `σ = p(r (cos θ − cos θ1))` with the plate law p (C.2 or C.3).
//! - Rear, −θ2 ≤ θ < θm: `σ = p(r (cos θe − cos θ1))`, `θe = θ1 − (θ + θ2)(θ1 − θm)/(θm + θ2)`.
//! - Shear: `τ = (c + σ tan φ)(1 − exp(−j/K))` with `j(θ)` along the rim (C.14, C.15).
//! - Vertical load, drawbar pull and torque: seed eqs. (C.17)-(C.19), integrated over the
//!   whole arc [−θ2, θ1]: `W = r b ∫ (σ cos θ + τ sin θ)`, `DP = r b ∫ (τ cos θ − σ sin θ)`,
//!   `T = r² b ∫ τ`.
//!
//! On a rut (multi-pass) contact starts at θc ≤ θ1, where the local depth reaches the soil's
//! contact depth, and θc replaces θ1 in the stress distribution and the shear displacement.
//!
//! Quadrature: Gauss-Legendre in the equivalent angle θe ∈ [θm, θc] (split at the reloading
//! kink on a rut), mapped to both the front and the rear arc (σ has a kink at θm), with the
//! substitution that removes the `(θc − θe)ⁿ` end behaviour; see
//! `tests/wong_reece_convergence.rs` for the accuracy of the default point count.

use crate::error::{TerraError, in_range, non_negative, positive};
use crate::laws::grousers::Grousers;
use crate::laws::janosi_hanamoto::mobilised_fraction as mobilised;
use crate::laws::slip_sinkage::SlipSinkage;
use crate::laws::{bekker_bulldozing, hegedus_bulldozing, lateral};
use crate::numeric::{brent, gauss_legendre::GaussLegendre};
use crate::slip::speed_ratio;
use crate::soil::Soil;
use crate::soil_memory::SoilMemory;

/// Default Gauss-Legendre points per arc segment (justified by the convergence test).
pub const DEFAULT_QUADRATURE_POINTS: usize = 8;

/// Largest slip angle |β| [rad] the model accepts (about 85.9°): the lateral shear displacement
/// grows with tan β, which is 14 here and unbounded at 90°.
pub const MAX_SLIP_ANGLE_RAD: f64 = 1.5;

/// Geometry and model coefficients of one rigid wheel; validated by [`WongReece::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct WongReeceWheel {
    /// Rim radius r [m].
    pub radius_m: f64,
    /// Rim width b [m].
    pub width_m: f64,
    /// Exit (rear) angle θ2 [rad], ≥ 0; 0 is the usual assumption for a rigid wheel.
    pub exit_angle_rad: f64,
    /// c1 of θm = (c1 + c2 i) θ1.
    pub c1: f64,
    /// c2 of θm = (c1 + c2 i) θ1.
    pub c2: f64,
    /// Grousers, if any: they lengthen the shear displacement (effective radius in j only).
    pub grousers: Option<Grousers>,
    /// Slip-sinkage law, if any.
    pub slip_sinkage: Option<SlipSinkage>,
    /// Add Bekker's bulldozing resistance ahead of the wheel (needs the soil density).
    pub front_bulldozing: bool,
    /// Gravity [m/s²] for the weight density of soil in the bulldozing laws.
    pub gravity_m_per_s2: f64,
}

/// Operating point: slip and slip angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Operating {
    /// Slip ratio i in [−1, 1] (driving > 0, braking < 0), see [`crate::slip::slip_ratio`].
    pub slip: f64,
    /// Slip angle β [rad] between the wheel heading and its velocity, |β| < 90°.
    pub slip_angle_rad: f64,
}

/// Forces and moment on the wheel from the soil, and the contact geometry.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelForces {
    /// Sinkage z = r (1 − cos θ1) [m].
    pub sinkage_m: f64,
    /// Entry angle θ1 [rad].
    pub entry_angle_rad: f64,
    /// Angle of maximum normal stress θm [rad].
    pub max_stress_angle_rad: f64,
    /// Vertical load carried (C.17) [N].
    pub vertical_n: f64,
    /// Thrust F = r b ∫ τ cos θ [N].
    pub thrust_n: f64,
    /// Resistance: compaction r b ∫ σ sin θ plus bulldozing if enabled [N].
    pub resistance_n: f64,
    /// Drawbar pull DP = thrust − resistance (C.18) [N].
    pub drawbar_pull_n: f64,
    /// Driving torque the soil resists, T = r² b ∫ τ (C.19) [N·m]; the soil's moment on the wheel about the axle is −T.
    pub torque_nm: f64,
    /// Lateral force on the wheel [N], opposing the lateral velocity (sign of −tan β).
    pub lateral_n: f64,
}

/// Stresses on the rim at one angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimStress {
    /// Normal stress σ [Pa].
    pub normal_pa: f64,
    /// Longitudinal shear stress τ [Pa].
    pub shear_pa: f64,
    /// Mohr-Coulomb strength c + σ tan φ [Pa] (C.1).
    pub shear_strength_pa: f64,
}

/// σ and τ at rim angle `theta` with equivalent front angle `theta_e` (see the module docs).
#[allow(clippy::too_many_arguments)]
fn rim_stress(
    t: &SoilTerms,
    memory: &SoilMemory,
    r: f64,
    rs: f64,
    theta_c: f64,
    cos1: f64,
    rho: f64,
    theta: f64,
    theta_e: f64,
) -> RimStress {
    let normal = normal_stress(t, memory, r, theta_c, cos1, theta_e.cos(), theta_e);
    let sines = (theta_c.sin(), theta.sin());
    shear_stress(t, rs, theta_c, rho, theta, sines, normal)
}

/// σ and the Mohr-Coulomb strength at equivalent front angle `theta_e` (with its cosine), or
/// `None` ahead of the contact (`θe ≥ θc`). σ depends on θe alone, so the front and rear
/// nodes that share a θe share it.
fn normal_stress(
    t: &SoilTerms,
    memory: &SoilMemory,
    r: f64,
    theta_c: f64,
    cos1: f64,
    cos_e: f64,
    theta_e: f64,
) -> Option<(f64, f64)> {
    let depth = (r * (cos_e - cos1)).max(0.0);
    if theta_e >= theta_c {
        return None;
    }
    let sigma = memory.pressure_pa(t.modulus, t.n, t.ku, depth);
    Some((sigma, t.c + sigma * t.tan_phi))
}

/// The stresses at rim angle `theta` (`sines`: sin θc, sin θ) for the normal stress and
/// strength of its θe ([`normal_stress`]).
fn shear_stress(
    t: &SoilTerms,
    rs: f64,
    theta_c: f64,
    rho: f64,
    theta: f64,
    sines: (f64, f64),
    normal: Option<(f64, f64)>,
) -> RimStress {
    let Some((sigma, tau_max)) = normal else {
        return RimStress {
            normal_pa: 0.0,
            shear_pa: 0.0,
            shear_strength_pa: t.c,
        };
    };
    let j =
        crate::laws::shear_displacement::rigid_wheel_with_sines_m(rs, theta_c, theta, sines, rho);
    RimStress {
        normal_pa: sigma,
        shear_pa: tau_max * mobilised(j, t.k_shear),
        shear_strength_pa: tau_max,
    }
}

/// A Wong-Reece wheel model with its quadrature rule (immutable, built once).
#[derive(Debug, Clone, PartialEq)]
pub struct WongReece {
    wheel: WongReeceWheel,
    rule: GaussLegendre,
}

/// The contact arc's angles [rad] and radii [m].
struct Arc {
    r: f64,
    rs: f64,
    theta1: f64,
    theta_c: f64,
    theta_m: f64,
    theta2: f64,
    theta_u: Option<f64>,
}

/// Inputs that depend on the soil, precomputed once per evaluation.
struct SoilTerms {
    modulus: f64,
    n: f64,
    ku: Option<f64>,
    c: f64,
    tan_phi: f64,
    k_shear: f64,
    k_lateral: f64,
    weight_density: Option<f64>,
}

impl WongReece {
    /// Validates the wheel and builds the model with `quadrature_points` per arc segment.
    pub fn new(wheel: WongReeceWheel, quadrature_points: usize) -> Result<Self, TerraError> {
        positive("wheel.radius_m", wheel.radius_m)?;
        positive("wheel.width_m", wheel.width_m)?;
        in_range(
            "wheel.exit_angle_rad",
            wheel.exit_angle_rad,
            0.0,
            std::f64::consts::FRAC_PI_2,
        )?;
        in_range("wheel.c1", wheel.c1, 0.0, 1.0)?;
        in_range("wheel.c2", wheel.c2, -1.0, 1.0)?;
        positive("wheel.gravity_m_per_s2", wheel.gravity_m_per_s2)?;
        if let Some(g) = wheel.grousers {
            non_negative("wheel.grousers.height_m", g.height_m)?;
            in_range(
                "wheel.grousers.shear_height_fraction",
                g.shear_height_fraction,
                0.0,
                1.0,
            )?;
        }
        if let Some(s) = wheel.slip_sinkage {
            non_negative("wheel.slip_sinkage.n1", s.n1)?;
            non_negative("wheel.slip_sinkage.n2", s.n2)?;
        }
        if !(1..=512).contains(&quadrature_points) {
            return Err(TerraError::InvalidParameter {
                field: "quadrature_points".into(),
                reason: format!("must lie in [1, 512], got {quadrature_points}"),
            });
        }
        Ok(Self {
            wheel,
            rule: GaussLegendre::new(quadrature_points),
        })
    }

    /// The wheel description.
    pub fn wheel(&self) -> &WongReeceWheel {
        &self.wheel
    }

    /// Checks that `soil` and `op` are usable with this wheel (density for bulldozing, ranges).
    pub fn check(&self, soil: &Soil, op: Operating) -> Result<(), TerraError> {
        soil.validate(&format!("soil.{}", soil.name))?;
        in_range("slip", op.slip, -1.0, 1.0)?;
        in_range(
            "slip_angle_rad",
            op.slip_angle_rad,
            -MAX_SLIP_ANGLE_RAD,
            MAX_SLIP_ANGLE_RAD,
        )?;
        let needs_density = self.wheel.front_bulldozing || op.slip_angle_rad != 0.0;
        if needs_density && soil.density_kg_per_m3.is_none() {
            return Err(TerraError::InvalidParameter {
                field: format!("soil.{}.density_kg_per_m3", soil.name),
                reason: "bulldozing (front, or side under a slip angle) needs the soil density"
                    .into(),
            });
        }
        Ok(())
    }

    fn soil_terms(&self, soil: &Soil, op: Operating) -> SoilTerms {
        let n = match self.wheel.slip_sinkage {
            Some(s) => s.exponent(soil.n, op.slip),
            None => soil.n,
        };
        SoilTerms {
            modulus: soil.modulus(self.wheel.width_m),
            n,
            ku: soil.ku_pa_per_m,
            c: soil.cohesion_pa,
            tan_phi: soil.friction_angle_rad.tan(),
            k_shear: soil.shear_modulus_m,
            k_lateral: soil.lateral_shear_modulus_m.unwrap_or(soil.shear_modulus_m),
            weight_density: soil
                .density_kg_per_m3
                .map(|rho| rho * self.wheel.gravity_m_per_s2),
        }
    }

    /// Forces at a given entry angle θ1 ∈ [0, π/2] (a kernel: inputs assumed checked, never fails).
    pub fn forces_at_entry_angle(
        &self,
        soil: &Soil,
        op: Operating,
        memory: &SoilMemory,
        entry_angle_rad: f64,
    ) -> WheelForces {
        let t = self.soil_terms(soil, op);
        self.integrate(
            &t,
            soil,
            op,
            memory,
            entry_angle_rad.clamp(0.0, std::f64::consts::FRAC_PI_2),
        )
    }

    /// Forces at a given sinkage z ∈ [0, r] [m] (the dynamic model's entry point).
    pub fn forces_at_sinkage(
        &self,
        soil: &Soil,
        op: Operating,
        memory: &SoilMemory,
        sinkage_m: f64,
    ) -> WheelForces {
        let r = self.wheel.radius_m;
        let theta1 = (1.0 - (sinkage_m / r).clamp(0.0, 1.0)).acos();
        self.forces_at_entry_angle(soil, op, memory, theta1)
    }

    /// Solves the vertical balance `W(θ1) = load` (C.17) for the sinkage with Brent's method.
    pub fn solve(
        &self,
        soil: &Soil,
        op: Operating,
        memory: &SoilMemory,
        load_n: f64,
    ) -> Result<WheelForces, TerraError> {
        self.check(soil, op)?;
        positive("load_n", load_n)?;
        let t = self.soil_terms(soil, op);
        let half_pi = std::f64::consts::FRAC_PI_2;
        let residual = |th: f64| self.integrate(&t, soil, op, memory, th).vertical_n - load_n;
        let top = residual(half_pi);
        if top < 0.0 {
            return Err(TerraError::LoadNotBearable {
                load_n,
                max_load_n: top + load_n,
                max_sinkage_m: self.wheel.radius_m,
            });
        }
        // W(0) = 0 < load, W(π/2) ≥ load: [0, π/2] brackets the root (a rut in memory only
        // makes W vanish on a longer initial stretch). Load tolerance 1e-9 relative: the vertical balance holds far below quadrature error.
        let root = brent::find_root(residual, 0.0, half_pi, 1e-13, 1e-9 * load_n, 200).ok_or(
            TerraError::NoConvergence {
                iterations: 200,
                residual_n: top,
            },
        )?;
        Ok(self.integrate(&t, soil, op, memory, root.x))
    }

    /// The rim stresses at angle `theta` ∈ [−θ2, θ1] for entry angle `entry_angle_rad`.
    pub fn rim_stress(
        &self,
        soil: &Soil,
        op: Operating,
        memory: &SoilMemory,
        entry_angle_rad: f64,
        theta: f64,
    ) -> RimStress {
        let t = self.soil_terms(soil, op);
        let a = self.arc(
            &t,
            op,
            memory,
            entry_angle_rad.clamp(0.0, std::f64::consts::FRAC_PI_2),
        );
        let theta_e = if theta >= a.theta_m || a.theta_m + a.theta2 <= 0.0 {
            theta
        } else {
            a.theta_c - (theta + a.theta2) * (a.theta_c - a.theta_m) / (a.theta_m + a.theta2)
        };
        rim_stress(
            &t,
            memory,
            a.r,
            a.rs,
            a.theta_c,
            a.theta1.cos(),
            speed_ratio(op.slip),
            theta,
            theta_e,
        )
    }

    /// The contact arc: the soil touches the rim from θc (= θ1 on virgin soil, later on a rut,
    /// where the local depth reaches the memory's contact depth) back to −θ2; θm lies at
    /// (c1 + c2 i) θc (Wong & Reece 1967, measured from the start of contact).
    fn arc(&self, t: &SoilTerms, op: Operating, memory: &SoilMemory, theta1: f64) -> Arc {
        let w = &self.wheel;
        let r = w.radius_m;
        let cos1 = theta1.cos();
        let zc = memory.contact_depth_m(t.modulus, t.n, t.ku);
        let theta_c = if zc <= 0.0 {
            theta1
        } else {
            (cos1 + zc / r).min(1.0).acos()
        };
        let theta_m = (w.c1 + w.c2 * op.slip).clamp(0.0, 1.0) * theta_c;
        let zu = memory.max_sinkage_m;
        // Kink of the reloading law where the rim reaches the old rut floor.
        let theta_u = if zu > zc {
            Some((cos1 + zu / r).min(1.0).acos()).filter(|&a| a > theta_m && a < theta_c)
        } else {
            None
        };
        Arc {
            r,
            rs: w.grousers.map_or(r, |g| g.shear_radius_m(r)),
            theta1,
            theta_c,
            theta_m,
            theta2: w.exit_angle_rad.min(theta_c),
            theta_u,
        }
    }

    fn integrate(
        &self,
        t: &SoilTerms,
        soil: &Soil,
        op: Operating,
        memory: &SoilMemory,
        theta1: f64,
    ) -> WheelForces {
        let w = &self.wheel;
        let b = w.width_m;
        let a = self.arc(t, op, memory, theta1);
        let (r, rs, theta_c, theta_m, theta2) = (a.r, a.rs, a.theta_c, a.theta_m, a.theta2);
        let rho = speed_ratio(op.slip);
        let tan_beta = op.slip_angle_rad.tan();
        let cos1 = theta1.cos();
        // Accumulators of ∫σcos, ∫σsin, ∫τcos, ∫τsin, ∫τ, ∫τy, ∫Rb·lever.
        let mut acc = [0.0f64; 7];
        let sin_c = theta_c.sin();
        // Hegedus's coefficients are the soil's: once per evaluation, not per node.
        let side_bulldozing = t.weight_density.filter(|_| tan_beta != 0.0).map(|gamma| {
            (
                gamma,
                hegedus_bulldozing::coefficients(soil.friction_angle_rad),
            )
        });
        // One node at rim angle θ (its sine and cosine given) of equivalent angle θe, with the
        // normal stress of that θe.
        let mut point = |theta: f64, (s, c): (f64, f64), weight: f64, theta_e: f64, normal| {
            let RimStress {
                normal_pa: sigma,
                shear_pa: tau,
                shear_strength_pa: tau_max,
            } = shear_stress(t, rs, theta_c, rho, theta, (sin_c, s), normal);
            acc[0] += weight * sigma * c;
            acc[1] += weight * sigma * s;
            acc[2] += weight * tau * c;
            acc[3] += weight * tau * s;
            acc[4] += weight * tau;
            if tan_beta != 0.0 && theta_e < theta_c {
                let jy = lateral::shear_displacement_m(rs, theta_c, theta, rho, tan_beta);
                acc[5] += weight * tau_max * mobilised(jy, t.k_lateral);
                if let Some((gamma, d)) = side_bulldozing {
                    let h = (r * (c - cos1)).max(0.0);
                    let rb = hegedus_bulldozing::per_width_with_n_per_m(d, h, t.c, gamma);
                    acc[6] += weight * rb * lateral::bulldozing_lever_with_cos_m(r, h, c);
                }
            }
        };
        let normal_at =
            |cos_e: f64, theta_e: f64| normal_stress(t, memory, r, theta_c, cos1, cos_e, theta_e);
        // Integrate in the equivalent front angle θe ∈ [θm, θc], split where the reloading law
        // has its kink; each piece's end nearer θc carries the (θc − θe)ⁿ behaviour.
        let pieces: [(f64, f64); 2] = match a.theta_u {
            Some(u) => [(theta_m, u), (u, theta_c)],
            None => [(theta_m, theta_c), (theta_c, theta_c)],
        };
        // Rear map θ(θe) = −θ2 + (θc − θe)(θm + θ2)/(θc − θm), a reflection of [θm, θc] onto
        // [−θ2, θm]; degenerate when θm = θc (then σ = 0 on the rear, and only the cohesive
        // shear there is integrated directly).
        let rear_scale = if theta_c - theta_m > 1e-12 {
            (theta_m + theta2) / (theta_c - theta_m)
        } else {
            0.0
        };
        for (lo, hi) in pieces {
            let span = lo - hi;
            if span.abs() <= 0.0 {
                continue;
            }
            for (u, wt) in self.rule.nodes.iter().zip(&self.rule.weights) {
                let theta_e = hi + span * u * u;
                let weight = -wt * 2.0 * span * u;
                let front = theta_e.sin_cos();
                let normal = normal_at(front.1, theta_e);
                point(theta_e, front, weight, theta_e, normal);
                if rear_scale > 0.0 {
                    let theta = -theta2 + (theta_c - theta_e) * rear_scale;
                    point(theta, theta.sin_cos(), weight * rear_scale, theta_e, normal);
                }
            }
        }
        if rear_scale == 0.0 && theta_m + theta2 > 0.0 {
            let span = theta_m + theta2;
            let theta_e = theta_c - 1e-15;
            let normal = normal_at(theta_e.cos(), theta_e);
            for (u, wt) in self.rule.nodes.iter().zip(&self.rule.weights) {
                let theta = -theta2 + span * u;
                point(theta, theta.sin_cos(), wt * span, theta_e, normal);
            }
        }
        let sinkage = r * (1.0 - cos1);
        let thrust = r * b * acc[2];
        let compaction = r * b * acc[1];
        let front_bulldozing = match (w.front_bulldozing, t.weight_density) {
            (true, Some(gamma)) => bekker_bulldozing::bekker_wheel_n(
                2.0 * r,
                b,
                sinkage,
                t.c,
                soil.friction_angle_rad,
                gamma,
            ),
            _ => 0.0,
        };
        let resistance = compaction + front_bulldozing;
        // |∫τy| carries the sign of tan β; bulldozing always resists: combine magnitudes.
        let side = r * b * acc[5].abs() + acc[6];
        WheelForces {
            sinkage_m: sinkage,
            entry_angle_rad: theta1,
            max_stress_angle_rad: theta_m,
            vertical_n: r * b * (acc[0] + acc[3]),
            thrust_n: thrust,
            resistance_n: resistance,
            drawbar_pull_n: thrust - resistance,
            torque_nm: r * r * b * acc[4],
            lateral_n: if tan_beta == 0.0 {
                0.0
            } else {
                -side * tan_beta.signum()
            },
        }
    }
}
