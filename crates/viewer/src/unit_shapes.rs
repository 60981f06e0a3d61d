//! Unit meshes for the glTF export, scaled per node: a cylinder of radius 1 around z from
//! z = -0.5 to 0.5 with caps, a cube of side 1 and a sphere of radius 1, all centred.

use crate::obstacle_mesh::Mesh;
use std::f64::consts::PI;

/// Cylinder with `segments` sides.
pub fn cylinder(segments: u32) -> Mesh {
    let mut positions_m = Vec::new();
    for i in 0..segments {
        let (s, c) = (2.0 * PI * f64::from(i) / f64::from(segments)).sin_cos();
        positions_m.extend([c as f32, s as f32, -0.5, c as f32, s as f32, 0.5]);
    }
    positions_m.extend([0.0, 0.0, -0.5, 0.0, 0.0, 0.5]);
    let (bottom, top) = (2 * segments, 2 * segments + 1);
    let mut indices = Vec::new();
    for i in 0..segments {
        let (b0, b1) = (2 * i, (2 * i + 2) % bottom);
        let (t0, t1) = (b0 + 1, b1 + 1);
        indices.extend([b0, b1, t1, b0, t1, t0, bottom, b1, b0, top, t0, t1]);
    }
    Mesh {
        positions_m,
        indices,
    }
}

/// Cube.
pub fn cube() -> Mesh {
    let positions_m = (0..8u32)
        .flat_map(|i| [i & 1, (i >> 1) & 1, (i >> 2) & 1].map(|b| b as f32 - 0.5))
        .collect();
    let indices = vec![
        0, 3, 1, 0, 2, 3, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2,
        1, 3, 7, 1, 7, 5,
    ];
    Mesh {
        positions_m,
        indices,
    }
}

/// Sphere of `rings` × `segments` quads.
pub fn sphere(rings: u32, segments: u32) -> Mesh {
    let mut positions_m = Vec::new();
    for r in 0..=rings {
        let (st, ct) = (PI * f64::from(r) / f64::from(rings)).sin_cos();
        for s in 0..segments {
            let (sp, cp) = (2.0 * PI * f64::from(s) / f64::from(segments)).sin_cos();
            positions_m.extend([(st * cp) as f32, (st * sp) as f32, ct as f32]);
        }
    }
    let mut indices = Vec::new();
    for r in 0..rings {
        for s in 0..segments {
            let (a, b) = (r * segments + s, r * segments + (s + 1) % segments);
            indices.extend([a, a + segments, b + segments, a, b + segments, b]);
        }
    }
    Mesh {
        positions_m,
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_shapes_have_their_unit_size_and_valid_indices() {
        for (m, radius) in [(cylinder(16), 1.0f32), (sphere(8, 16), 1.0)] {
            let n = (m.positions_m.len() / 3) as u32;
            assert!(m.indices.iter().all(|&i| i < n));
            let max_r = m
                .positions_m
                .chunks(3)
                .map(|p| p[0].hypot(p[1]))
                .fold(0.0, f32::max);
            assert!((max_r - radius).abs() < 1e-6);
        }
        let c = cube();
        assert!(c.positions_m.iter().all(|v| v.abs() == 0.5));
        assert_eq!(c.indices.len(), 36);
    }
}
