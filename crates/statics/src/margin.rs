//! The energy stability margin of a rover standing on contact points: the least work that
//! turns it, rigid, about an edge of its support polygon until its centre of mass stands above
//! that edge (Messuri & Klein 1985, "Automatic body regulation for maintaining stability of a
//! legged vehicle during rough-terrain locomotion", IEEE J. Robotics and Automation 1(3),
//! 132–141). For an edge through `a` along the unit `e`, with `d` the centre of mass's offset
//! from the edge across it and `u` up, turning about the edge raises the centre of mass from
//! `d·u` to `|d| |u − (u·e) e|` above it.

use nalgebra::Vector3;

/// The margin [J] of a rover of `mass_kg` with its centre of mass at `com_w` standing on
/// `points_w` under gravity `g_w`: the least over the edges of their convex hull seen along
/// gravity. Zero on fewer than two points.
pub(crate) fn energy_stability_margin_j(
    mass_kg: f64,
    com_w: &Vector3<f64>,
    points_w: &[Vector3<f64>],
    g_w: &Vector3<f64>,
) -> f64 {
    let up = -g_w.normalize();
    let hull = support_polygon(points_w, &up);
    if hull.len() < 2 {
        return 0.0;
    }
    (0..hull.len())
        .map(|k| {
            let (a, b) = (points_w[hull[k]], points_w[hull[(k + 1) % hull.len()]]);
            let axis = (b - a).normalize();
            let arm = (com_w - a) - axis * axis.dot(&(com_w - a));
            let up_across = up - axis * axis.dot(&up);
            mass_kg * g_w.norm() * (arm.norm() * up_across.norm() - arm.dot(&up))
        })
        .fold(f64::INFINITY, f64::min)
}

/// The indices of `points` on their convex hull seen along `up`, counter-clockwise (Andrew's
/// monotone chain on the points projected onto the plane across `up`).
pub(crate) fn support_polygon(points: &[Vector3<f64>], up: &Vector3<f64>) -> Vec<usize> {
    let across = if up.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = (across - up * up.dot(&across)).normalize();
    let e2 = up.cross(&e1);
    let flat: Vec<[f64; 2]> = points.iter().map(|p| [p.dot(&e1), p.dot(&e2)]).collect();
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&i, &j| {
        flat[i]
            .partial_cmp(&flat[j])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    if order.len() < 3 {
        return order;
    }
    let turn = |o: usize, a: usize, b: usize| {
        let (o, a, b) = (flat[o], flat[a], flat[b]);
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<usize> = Vec::new();
    for pass in [order.clone(), order.iter().rev().copied().collect()] {
        let base = hull.len();
        for i in pass {
            while hull.len() >= base + 2
                && turn(hull[hull.len() - 2], hull[hull.len() - 1], i) <= 0.0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_support_polygon_is_the_hull_of_the_points_seen_along_up() {
        let up = Vector3::z();
        let points = [
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(-1.0, 1.0, 0.1),
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(-1.0, -1.0, 0.0),
            Vector3::new(1.0, -1.0, -0.1),
        ];
        let mut hull = support_polygon(&points, &up);
        assert_eq!(hull.len(), 4, "the middle point is inside: {hull:?}");
        hull.sort_unstable();
        assert_eq!(hull, [0, 1, 3, 4]);
    }

    /// A centre of mass h above the middle of a 2a square on level ground: turning about an
    /// edge lifts it from h to √(a² + h²).
    #[test]
    fn a_square_stance_needs_the_lift_to_the_diagonal_over_its_edge() {
        let (a, h, m, g) = (0.4, 0.7, 120.0, 9.81);
        let points = [
            Vector3::new(a, a, 0.0),
            Vector3::new(-a, a, 0.0),
            Vector3::new(-a, -a, 0.0),
            Vector3::new(a, -a, 0.0),
        ];
        let got = energy_stability_margin_j(
            m,
            &Vector3::new(0.0, 0.0, h),
            &points,
            &Vector3::new(0.0, 0.0, -g),
        );
        let want = m * g * ((a * a + h * h).sqrt() - h);
        assert!(
            (got - want).abs() < 1e-9 * want,
            "{got} J, expected {want} J"
        );
    }

    /// Tilted so that the centre of mass stands above the downhill edge, nothing holds it.
    #[test]
    fn a_stance_tilted_to_its_edge_has_no_margin() {
        let (a, h): (f64, f64) = (0.4, 0.7);
        let tilt = (a / h).atan();
        let g = Vector3::new(tilt.sin(), 0.0, -tilt.cos()) * 9.81;
        let points = [
            Vector3::new(a, a, 0.0),
            Vector3::new(-a, a, 0.0),
            Vector3::new(-a, -a, 0.0),
            Vector3::new(a, -a, 0.0),
        ];
        let got = energy_stability_margin_j(100.0, &Vector3::new(0.0, 0.0, h), &points, &g);
        assert!(got.abs() < 1e-9, "{got} J");
    }
}
