//! The contact frame and the relative twist in it: the left half of seed Fig. 5.
//!
//! - 0-junction: the relative twist of the wheel with respect to the environment surface is the
//!   difference of their spatial twists in the world, `V_EB_W = V_WB_W − V_WE_W` (the
//!   environment is fixed here, so `V_WE_W = 0`, as the seed's terrain block outputs, B.3).
//! - MTF: the relative twist re-expressed in the contact frame C, `V_EB_C = Ad(X_WC)⁻¹ V_EB_W`.
//!   Its linear part is then the velocity of the wheel's material point at the contact.
//!
//! C has its origin at the wheel's contact point (the deepest point of the rim under overlap,
//! where the seed applies the interaction model, §3.3), z along the environment's outward
//! Gauss normal, y along the axle projected on the tangent plane and x = y × z: the Gauss frame
//! of the environment turned about its normal so that x is the wheel's heading (the direction
//! it rolls with positive spin about its axle).

use nalgebra::{Rotation3, Vector3};
use roverdyn_spatial::{Pose, Twist};

/// Everything a wheel model needs from the geometry and the motion at one contact.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactKinematics {
    /// `X_WC`: the contact frame in the world.
    pub x_wc: Pose,
    /// Penetration of the rim into the surface along −z \[m\] (`−d`; ≤ 0 while separated).
    pub penetration_m: f64,
    /// Its time derivative [m/s]: `−z·v_P`, exact for the closest-point distance because the
    /// contact points slide tangentially.
    pub penetration_rate_m_per_s: f64,
    /// `V_EB_C`: the relative twist in C (angular; velocity of the wheel's point at C).
    pub twist_c: Twist,
    /// Unit axle direction in the world.
    pub axle_w: Vector3<f64>,
    /// Spin rate about the axle, `ω·a` [rad/s].
    pub spin_rate_rad_per_s: f64,
    /// Velocity of the wheel centre along the heading x [m/s].
    pub forward_speed_m_per_s: f64,
    /// Velocity of the wheel centre along y [m/s].
    pub lateral_speed_m_per_s: f64,
}

/// The 0-junction of seed Fig. 5: relative twist = wheel twist − environment twist (spatial, W).
pub fn relative_twist(v_wb_w: &Twist, v_we_w: &Twist) -> Twist {
    *v_wb_w - *v_we_w
}

/// `X_WC` at `point_w` for the outward normal `normal_w` and the axle `axle_w` (both unit).
/// When the axle is (nearly) normal to the surface, a wheel lying flat, the heading is taken
/// from `fallback_x_w` (the environment's Gauss x axis) so that C stays well defined.
pub fn contact_frame(
    point_w: &Vector3<f64>,
    normal_w: &Vector3<f64>,
    axle_w: &Vector3<f64>,
    fallback_x_w: &Vector3<f64>,
) -> Pose {
    let z = *normal_w;
    let projected = axle_w - z * z.dot(axle_w);
    let y = if projected.norm() > 1e-9 {
        projected.normalize()
    } else {
        z.cross(fallback_x_w).normalize()
    };
    let x = y.cross(&z);
    let r = Rotation3::from_basis_unchecked(&[x, y, z]);
    Pose::new(r, *point_w)
}

/// The contact kinematics for the wheel centre `centre_w`, the wheel's contact point, the
/// environment's outward normal and Gauss x axis there, the signed distance `distance_m`
/// (negative under overlap) and the wheel's spatial twist `v_wb_w`.
#[allow(clippy::too_many_arguments)]
pub fn contact_kinematics(
    centre_w: &Vector3<f64>,
    wheel_point_w: &Vector3<f64>,
    normal_w: &Vector3<f64>,
    env_x_w: &Vector3<f64>,
    axle_w: &Vector3<f64>,
    distance_m: f64,
    v_wb_w: &Twist,
) -> ContactKinematics {
    let x_wc = contact_frame(wheel_point_w, normal_w, axle_w, env_x_w);
    let v_rel_w = relative_twist(v_wb_w, &Twist::zero());
    let twist_c = x_wc.ad_twist_inv(&v_rel_w);
    let w = v_rel_w.angular();
    // Velocity of the centre: a spatial twist's linear part is the velocity of the body point
    // at the world origin, so v_c = v + ω × c.
    let v_centre_w = v_rel_w.linear() + w.cross(centre_w);
    let r = x_wc.rotation.matrix();
    ContactKinematics {
        x_wc,
        penetration_m: -distance_m,
        penetration_rate_m_per_s: -twist_c.linear().z,
        twist_c,
        axle_w: *axle_w,
        spin_rate_rad_per_s: w.dot(axle_w),
        forward_speed_m_per_s: r.column(0).dot(&v_centre_w),
        lateral_speed_m_per_s: r.column(1).dot(&v_centre_w),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rolling_without_slip_has_zero_point_velocity_and_positive_spin() {
        // Sphere of radius 0.3 rolling along +x on z = 0, axle along +y: ω = V/r about +y
        // (see the ContactInput convention: positive spin rolls towards +x).
        let (r, v) = (0.3, 1.2);
        let c = Vector3::new(2.0, -1.0, r);
        let w = Vector3::new(0.0, v / r, 0.0);
        // Spatial twist at the world origin: v_O = v_c − ω × c.
        let tw = Twist::new(w, Vector3::new(v, 0.0, 0.0) - w.cross(&c));
        let p = Vector3::new(2.0, -1.0, 0.0);
        let k = contact_kinematics(
            &c,
            &p,
            &Vector3::z(),
            &Vector3::x(),
            &Vector3::y(),
            0.0,
            &tw,
        );
        assert!(k.twist_c.linear().norm() < 1e-12);
        assert!((k.spin_rate_rad_per_s - v / r).abs() < 1e-12);
        assert!((k.forward_speed_m_per_s - v).abs() < 1e-12);
        let x = k.x_wc.rotation * Vector3::x();
        assert!((x - Vector3::x()).norm() < 1e-12);
    }

    #[test]
    fn frame_is_right_handed_for_a_flat_wheel() {
        let f = contact_frame(
            &Vector3::zeros(),
            &Vector3::z(),
            &Vector3::z(),
            &Vector3::x(),
        );
        assert!((f.rotation.matrix().determinant() - 1.0).abs() < 1e-12);
    }
}
