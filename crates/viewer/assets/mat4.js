"use strict";
// 4×4 matrices, column-major as WebGL reads them (m[col * 4 + row]); the world is z-up.
const Mat4 = {
  identity() {
    const m = new Float32Array(16);
    m[0] = m[5] = m[10] = m[15] = 1;
    return m;
  },
  multiply(a, b) {
    const o = new Float32Array(16);
    for (let c = 0; c < 4; c++) {
      for (let r = 0; r < 4; r++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        o[c * 4 + r] = s;
      }
    }
    return o;
  },
  perspective(fovyRad, aspect, near, far) {
    const f = 1 / Math.tan(fovyRad / 2), nf = 1 / (near - far);
    const m = new Float32Array(16);
    m[0] = f / aspect; m[5] = f; m[10] = (far + near) * nf; m[11] = -1; m[14] = 2 * far * near * nf;
    return m;
  },
  lookAt(eye, target, up) {
    const z = Vec3.normalize(Vec3.sub(eye, target));
    const x = Vec3.normalize(Vec3.cross(up, z));
    const y = Vec3.cross(z, x);
    return new Float32Array([x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
      -Vec3.dot(x, eye), -Vec3.dot(y, eye), -Vec3.dot(z, eye), 1]);
  },
  // The rigid transform [R p; 0 1] from a row-major 3×3 rotation and a translation.
  rigid(R, p) {
    const m = Mat4.identity();
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) m[c * 4 + r] = R[r][c];
    m[12] = p[0]; m[13] = p[1]; m[14] = p[2];
    return m;
  },
  scale(sx, sy, sz) {
    const m = Mat4.identity();
    m[0] = sx; m[5] = sy; m[10] = sz;
    return m;
  },
  translation(p) {
    return Mat4.rigid([[1, 0, 0], [0, 1, 0], [0, 0, 1]], p);
  },
  // X_WB from poses.csv's [px, py, pz, qw, qx, qy, qz].
  fromPose(x) {
    return Mat4.rigid(Rot.fromQuaternion(x[3], x[4], x[5], x[6]), [x[0], x[1], x[2]]);
  },
  transformPoint(m, p) {
    return [0, 1, 2].map(r => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
  },
};

const Vec3 = {
  sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
  add: (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
  scale: (a, s) => [a[0] * s, a[1] * s, a[2] * s],
  dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
  cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
  norm: a => Math.hypot(a[0], a[1], a[2]),
  normalize(a) {
    const n = Vec3.norm(a);
    return n > 0 ? Vec3.scale(a, 1 / n) : [0, 0, 1];
  },
};

const Rot = {
  // Rotation of a unit quaternion (normalised here: the file rounds it).
  fromQuaternion(w, x, y, z) {
    const n = Math.hypot(w, x, y, z) || 1;
    w /= n; x /= n; y /= n; z /= n;
    return [
      [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ];
  },
  // The shortest rotation taking +z to the unit vector a (Rodrigues' formula).
  zTo(a) {
    a = Vec3.normalize(a);
    const c = a[2];
    if (c < -0.999999) return [[1, 0, 0], [0, -1, 0], [0, 0, -1]];
    const v = [-a[1], a[0], 0], k = 1 / (1 + c);
    return [
      [1 - k * v[1] * v[1], k * v[0] * v[1], v[1]],
      [k * v[0] * v[1], 1 - k * v[0] * v[0], -v[0]],
      [-v[1], v[0], c],
    ];
  },
};
