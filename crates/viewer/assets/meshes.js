"use strict";
// Triangle meshes as { positions: Float32Array (xyz), indices: Uint32Array }. Unit shapes are
// scaled per draw; the terrain and obstacles come sampled from Rust, in world coordinates.
const Meshes = {
  // Radius 1 around z, from z = -0.5 to 0.5, with caps.
  cylinder(segments) {
    const p = [], t = [];
    for (let i = 0; i < segments; i++) {
      const a = 2 * Math.PI * i / segments;
      p.push(Math.cos(a), Math.sin(a), -0.5, Math.cos(a), Math.sin(a), 0.5);
    }
    const bottom = 2 * segments, top = bottom + 1;
    p.push(0, 0, -0.5, 0, 0, 0.5);
    for (let i = 0; i < segments; i++) {
      const b0 = 2 * i, t0 = b0 + 1, b1 = (2 * i + 2) % bottom, t1 = b1 + 1;
      t.push(b0, b1, t1, b0, t1, t0, bottom, b1, b0, top, t0, t1);
    }
    return { positions: new Float32Array(p), indices: new Uint32Array(t) };
  },
  // Side 1, centred.
  cube() {
    const p = [];
    for (let i = 0; i < 8; i++) p.push((i & 1) - 0.5, ((i >> 1) & 1) - 0.5, ((i >> 2) & 1) - 0.5);
    const t = [0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
      2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3];
    return { positions: new Float32Array(p), indices: new Uint32Array(t) };
  },
  // Radius 1.
  sphere(rings, segments) {
    const p = [], t = [];
    for (let r = 0; r <= rings; r++) {
      const th = Math.PI * r / rings;
      for (let s = 0; s < segments; s++) {
        const ph = 2 * Math.PI * s / segments;
        p.push(Math.sin(th) * Math.cos(ph), Math.sin(th) * Math.sin(ph), Math.cos(th));
      }
    }
    for (let r = 0; r < rings; r++) {
      for (let s = 0; s < segments; s++) {
        const a = r * segments + s, b = r * segments + (s + 1) % segments;
        t.push(a, a + segments, b + segments, a, b + segments, b);
      }
    }
    return { positions: new Float32Array(p), indices: new Uint32Array(t) };
  },
  // The height grid of terrain_grid.rs, two triangles per cell.
  terrain(g) {
    const p = new Float32Array(3 * g.nx * g.ny), t = [];
    for (let j = 0; j < g.ny; j++) {
      for (let i = 0; i < g.nx; i++) {
        const k = j * g.nx + i;
        p[3 * k] = g.x0_m + i * g.dx_m;
        p[3 * k + 1] = g.y0_m + j * g.dy_m;
        p[3 * k + 2] = g.z_m[k];
      }
    }
    for (let j = 0; j + 1 < g.ny; j++) {
      for (let i = 0; i + 1 < g.nx; i++) {
        const k = j * g.nx + i;
        t.push(k, k + 1, k + g.nx + 1, k, k + g.nx + 1, k + g.nx);
      }
    }
    return { positions: p, indices: new Uint32Array(t) };
  },
  fromRust(m) {
    return { positions: new Float32Array(m.positions_m), indices: new Uint32Array(m.indices) };
  },
};
