// Small dense linear algebra for the pages: 3-vectors, 3x3 rotations (arrays of rows) and
// the rotation conventions of lib/mocap/kinematics.cpp, whose results the pages must match.
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.linalg = (function () {
  'use strict';
  const AXES = { X: 0, Y: 1, Z: 2, x: 0, y: 1, z: 2 };

  function identity() {
    return [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  }

  // A * B for 3x3 matrices.
  function mul(A, B) {
    const C = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
    for (let i = 0; i < 3; ++i)
      for (let j = 0; j < 3; ++j) C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    return C;
  }

  function transpose(A) {
    return [[A[0][0], A[1][0], A[2][0]], [A[0][1], A[1][1], A[2][1]], [A[0][2], A[1][2], A[2][2]]];
  }

  // A * v for a 3x3 matrix and a 3-vector.
  function apply(A, v) {
    return [A[0][0] * v[0] + A[0][1] * v[1] + A[0][2] * v[2],
            A[1][0] * v[0] + A[1][1] * v[1] + A[1][2] * v[2],
            A[2][0] * v[0] + A[2][1] * v[1] + A[2][2] * v[2]];
  }

  function axisIndex(letter) {
    const i = AXES[letter];
    if (i === undefined) throw new Error("rotation axis '" + letter + "' is not one of X, Y, Z");
    return i;
  }

  // Rotation by `radians` about axis 'X', 'Y' or 'Z' (kinematics.h: axis_rotation).
  function axisRotation(letter, radians) {
    const i = axisIndex(letter), j = (i + 1) % 3, k = (i + 2) % 3;
    const c = Math.cos(radians), s = Math.sin(radians);
    const R = identity();
    R[j][j] = c; R[j][k] = -s;
    R[k][j] = s; R[k][k] = c;
    return R;
  }

  // Euler angles applied in `order`, the first letter first (kinematics.h: euler_matrix):
  // "XYZ" with (a, b, c) gives Rz(c) Ry(b) Rx(a).
  function eulerMatrix(order, radians) {
    if (order.length !== 3) throw new Error("euler order '" + order + "' must have three letters X/Y/Z");
    let R = identity();
    for (let n = 0; n < 3; ++n) R = mul(axisRotation(order[n], radians[n]), R);
    return R;
  }

  function add(a, b) {
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  }

  function scale(a, s) {
    return [a[0] * s, a[1] * s, a[2] * s];
  }

  return { identity, mul, transpose, apply, axisIndex, axisRotation, eulerMatrix, add, scale };
})();
