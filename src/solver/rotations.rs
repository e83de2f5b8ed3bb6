//! Local step: the best-fitting rotation per vertex, R_i = argmax tr(R S_i) with
//! S_i = Σ_j w_ij e_ij e'_ijᵀ (rest edge e, deformed edge e').

use glam::{DMat3, DQuat, DVec3};

/// Rotation about the view axis maximising tr(R S) for the 2×2 block `s` (row-major
/// [s00, s01, s10, s11]): the angle is atan2(s01 − s10, s00 + s11). Returns (cos, sin).
#[inline]
pub fn planar(s: [f64; 4]) -> (f64, f64) {
    let (y, x) = (s[1] - s[2], s[0] + s[3]);
    let r = (x * x + y * y).sqrt();
    if r > 1e-300 {
        let inv = 1.0 / r;
        (x * inv, y * inv)
    } else {
        (1.0, 0.0)
    }
}

/// Full 3D rotation maximising tr(R S), by the iterative quaternion method of Müller et al.
/// (2016), warm-started from `q` (the previous frame's rotation). `s` is S_i.
pub fn full(s: DMat3, q: DQuat, iterations: usize) -> DQuat {
    // tr(R S) = Σ_k r_k · a_k with a_k the columns of Sᵀ.
    let a = s.transpose();
    let mut q = q;
    for _ in 0..iterations {
        let r = DMat3::from_quat(q);
        let omega = r.x_axis.cross(a.x_axis) + r.y_axis.cross(a.y_axis) + r.z_axis.cross(a.z_axis);
        let denom = (r.x_axis.dot(a.x_axis) + r.y_axis.dot(a.y_axis) + r.z_axis.dot(a.z_axis))
            .abs()
            + 1e-12;
        let w = omega / denom;
        let angle = w.length();
        if angle < 1e-12 {
            break;
        }
        q = (DQuat::from_axis_angle(w / angle, angle) * q).normalize();
    }
    q
}

/// Applies the rotation (cos, sin) about z to a vector.
#[inline]
pub fn rotate_planar(c: f64, s: f64, v: DVec3) -> DVec3 {
    DVec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}
