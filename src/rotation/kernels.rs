//! The arithmetic every rotation operation reduces to, written once over [`Real`] so that the
//! operation counts of report §1.6 are measured on the code that computes every other answer.
//! Matrices are row-major `[[T; 3]; 3]`, vectors `[T; 3]`, quaternions [`Quat`] (scalar first).

use super::Quat;
use super::scalar::Real;

/// A 3 × 3 matrix, row-major: `m[row][column]`.
pub type Mat3<T> = [[T; 3]; 3];
/// A 3-vector.
pub type Vec3<T> = [T; 3];

// ANCHOR: compose_matrices
/// A·B: each of the nine entries is a row times a column (3 multiplications, 2 additions).
pub fn mat_mul<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let entry = |i: usize, j: usize| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    [
        [entry(0, 0), entry(0, 1), entry(0, 2)],
        [entry(1, 0), entry(1, 1), entry(1, 2)],
        [entry(2, 0), entry(2, 1), entry(2, 2)],
    ]
}
// ANCHOR_END: compose_matrices

// ANCHOR: rotate_by_matrix
/// R·v.
pub fn mat_vec<T: Real>(r: &Mat3<T>, v: &Vec3<T>) -> Vec3<T> {
    let row = |i: usize| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
    [row(0), row(1), row(2)]
}
// ANCHOR_END: rotate_by_matrix

/// a × b.
pub fn cross<T: Real>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

// ANCHOR: hamilton
/// The Hamilton product p ⊗ q (ij = k): the rotation q first, then p.
///
/// **Task** `hamilton_product` (`scripts/task.sh start hamilton_product`). Return p ⊗ q for
/// quaternions written w + x i + y j + z k (scalar first), multiplied out term by term with
/// i² = j² = k² = ijk = −1, so ij = k, jk = i, ki = j and the reversed products negated. Use
/// only `+`, `−` and `*` of `T`: the operation counts of §1.6 count them, so your product shows in
/// that table too. Checked by `tests/tasks/rotation.rs` and the pinned answers of §1.5 and §1.6.
pub fn hamilton<T: Real>(p: &Quat<T>, q: &Quat<T>) -> Quat<T> {
    Quat {
        w: p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z,
        x: p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
        y: p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x,
        z: p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w,
    }
}
// ANCHOR_END: hamilton

/// q* = w − x i − y j − z k: the inverse of a unit quaternion.
pub fn conjugate<T: Real>(q: &Quat<T>) -> Quat<T> {
    Quat { w: q.w, x: -q.x, y: -q.y, z: -q.z }
}

// ANCHOR: sandwich
/// q v q*, with v as the pure quaternion (0, v) and two full Hamilton products.
pub fn rotate_sandwich<T: Real>(q: &Quat<T>, v: &Vec3<T>) -> Vec3<T> {
    let p = Quat { w: T::constant(0.0), x: v[0], y: v[1], z: v[2] };
    let r = hamilton(&hamilton(q, &p), &conjugate(q));
    [r.x, r.y, r.z]
}
// ANCHOR_END: sandwich

// ANCHOR: sandwich_sparse
/// q v q* again, but skipping the products with v's zero scalar part and the scalar part of the
/// result (which is zero): what a careful hand expansion of the sandwich costs.
pub fn rotate_sandwich_sparse<T: Real>(q: &Quat<T>, v: &Vec3<T>) -> Vec3<T> {
    // t = q ⊗ (0, v)
    let t = Quat {
        w: -(q.x * v[0]) - q.y * v[1] - q.z * v[2],
        x: q.w * v[0] + q.y * v[2] - q.z * v[1],
        y: q.w * v[1] - q.x * v[2] + q.z * v[0],
        z: q.w * v[2] + q.x * v[1] - q.y * v[0],
    };
    // vector part of t ⊗ q*, with q* = (w, −x, −y, −z) folded into the signs
    [
        -(t.w * q.x) + t.x * q.w - t.y * q.z + t.z * q.y,
        -(t.w * q.y) + t.x * q.z + t.y * q.w - t.z * q.x,
        -(t.w * q.z) - t.x * q.y + t.y * q.x + t.z * q.w,
    ]
}
// ANCHOR_END: sandwich_sparse

// ANCHOR: rotate_two_cross
/// v' = v + w t + u × t with u = (x, y, z) and t = 2 u × v: the same rotation, two cross products.
///
/// **Task** `rotate_two_cross` (`scripts/task.sh start rotate_two_cross`). Return the vector `v`
/// rotated by the unit quaternion `q` = w + u, u = (x, y, z): the vector part of q ⊗ (0, v) ⊗ q*,
/// without multiplying quaternions. Expanded for a unit q it is v' = v + 2w (u × v) + 2 u × (u ×
/// v); with t = 2 (u × v) that is v' = v + w t + u × t. Use `cross` for the two cross products,
/// scale u × v by 2 with `T::constant(2.0)` (one multiplication per component), and only `+`
/// and `*` of `T` otherwise: §1.6 counts the operations of your version, 18 multiplications and
/// 12 additions when written this way. No errors (q is taken to be unit; for q = 1 it returns
/// v). `Quat::rotate` calls it, so it also turns the vectors of §1.4. Checked by
/// `tests/tasks/rotation.rs` and the pinned answers of §1.6 and §1.4.
pub fn rotate_two_cross<T: Real>(q: &Quat<T>, v: &Vec3<T>) -> Vec3<T> {
    let u = [q.x, q.y, q.z];
    let c = cross(&u, v);
    let two = T::constant(2.0);
    let t = [two * c[0], two * c[1], two * c[2]];
    let ut = cross(&u, &t);
    [v[0] + q.w * t[0] + ut[0], v[1] + q.w * t[1] + ut[1], v[2] + q.w * t[2] + ut[2]]
}
// ANCHOR_END: rotate_two_cross

// ANCHOR: normalise
/// q / |q|: four squares summed, one square root, one division, four multiplications.
pub fn normalise<T: Real>(q: &Quat<T>) -> Quat<T> {
    let inv = T::constant(1.0) / (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z).sqrt();
    Quat { w: q.w * inv, x: q.x * inv, y: q.y * inv, z: q.z * inv }
}
// ANCHOR_END: normalise

// ANCHOR: quat_to_matrix
/// The rotation matrix of a unit quaternion.
///
/// **Task** `quaternion_to_matrix` (`scripts/task.sh start quaternion_to_matrix`). Return the
/// rotation matrix R (row-major, `m[row][column]`) of the unit quaternion `q` = w + x i + y j +
/// z k: the matrix with R v = q ⊗ (0, v) ⊗ q* for every v, quadratic in the components (for
/// 90° about z, (cos 45°, 0, 0, sin 45°), it takes +x to +y). q and −q give the same matrix.
/// Use only `+`, `−` and `*` of `T` and `T::constant`: §1.6 counts the operations of your
/// version. No errors (q is taken to be unit). Checked by `tests/tasks/rotation.rs` and the
/// pinned answers of §1.6 and of the matrices the chapter reads off quaternions.
pub fn quat_to_matrix<T: Real>(q: &Quat<T>) -> Mat3<T> {
    let one = T::constant(1.0);
    let two = T::constant(2.0);
    let (xx, yy, zz) = (q.x * q.x, q.y * q.y, q.z * q.z);
    let (xy, xz, yz) = (q.x * q.y, q.x * q.z, q.y * q.z);
    let (wx, wy, wz) = (q.w * q.x, q.w * q.y, q.w * q.z);
    [
        [one - two * (yy + zz), two * (xy - wz), two * (xz + wy)],
        [two * (xy + wz), one - two * (xx + zz), two * (yz - wx)],
        [two * (xz - wy), two * (yz + wx), one - two * (xx + yy)],
    ]
}
// ANCHOR_END: quat_to_matrix
