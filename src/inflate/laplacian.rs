//! Cotangent Laplacian and mixed Voronoi areas (Meyer et al. 2003) of a triangle mesh.
//!
//! `L` here is the positive semi-definite form: `L_ij = −w_ij`, `L_ii = Σ_j w_ij`, with
//! `w_ij = (cot α_ij + cot β_ij) / 2`. Positions may be flat (z = 0) or 3D.

use glam::DVec3;

/// Largest cotangent magnitude a face may contribute, so a sliver cannot blow up the system.
const COT_LIMIT: f64 = 1.0e4;

fn cot(a: DVec3, b: DVec3) -> f64 {
    let c = a.cross(b).length();
    if c <= 0.0 {
        return 0.0;
    }
    a.dot(b) / c
}

/// Per face, the half cotangent weight of each edge: entry k belongs to the edge opposite
/// corner k, i.e. (f[k+1], f[k+2]).
///
/// A face whose cotangents exceed [`COT_LIMIT`] has all three scaled down by the same factor.
/// Each face's 3×3 stiffness block is positive semi-definite (its only null vector is the
/// constant) however obtuse the face; scaling the block keeps that, whereas clamping one
/// cotangent alone makes a sliver's block indefinite — and with it the whole system, which
/// then fails to factorise although every surface is held. Zero-area or non-finite faces
/// contribute nothing.
pub fn half_cot_weights(positions: &[DVec3], faces: &[[u32; 3]]) -> Vec<[f64; 3]> {
    faces
        .iter()
        .map(|f| {
            let p = f.map(|i| positions[i as usize]);
            let mut w = [0.0; 3];
            for k in 0..3 {
                let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                w[k] = 0.5 * cot(b - a, c - a);
            }
            let big = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if !big.is_finite() {
                return [0.0; 3];
            }
            if big > 0.5 * COT_LIMIT {
                let s = 0.5 * COT_LIMIT / big;
                w.iter_mut().for_each(|x| *x *= s);
            }
            w
        })
        .collect()
}

/// Per face, the mixed Voronoi area of each corner (px²): the corners' areas sum to the face's.
pub fn voronoi_corner_areas(positions: &[DVec3], faces: &[[u32; 3]]) -> Vec<[f64; 3]> {
    faces
        .iter()
        .map(|f| {
            let p = f.map(|i| positions[i as usize]);
            let area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
            let mut out = [0.0; 3];
            if area <= 0.0 {
                return out;
            }
            let obtuse = (0..3).find(|&k| (p[(k + 1) % 3] - p[k]).dot(p[(k + 2) % 3] - p[k]) < 0.0);
            match obtuse {
                Some(k) => {
                    for (j, o) in out.iter_mut().enumerate() {
                        *o = if j == k { 0.5 * area } else { 0.25 * area };
                    }
                }
                None => {
                    for k in 0..3 {
                        let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                        let cot_b = cot(a - b, c - b);
                        let cot_c = cot(a - c, b - c);
                        out[k] = ((a - c).length_squared() * cot_b
                            + (a - b).length_squared() * cot_c)
                            / 8.0;
                    }
                }
            }
            out
        })
        .collect()
}

/// Lumped vertex areas (px²).
pub fn vertex_areas(vertex_count: usize, faces: &[[u32; 3]], corner: &[[f64; 3]]) -> Vec<f64> {
    let mut m = vec![0.0; vertex_count];
    for (f, a) in faces.iter().zip(corner) {
        for k in 0..3 {
            m[f[k] as usize] += a[k];
        }
    }
    m
}

/// The Laplacian's entries as (row, col, value) triplets, both triangles of each symmetric pair
/// and the diagonal (duplicates are meant to be summed).
pub fn laplacian_triplets(faces: &[[u32; 3]], half_w: &[[f64; 3]]) -> Vec<(u32, u32, f64)> {
    let mut t = Vec::with_capacity(faces.len() * 12);
    for (f, w) in faces.iter().zip(half_w) {
        for k in 0..3 {
            let (i, j) = (f[(k + 1) % 3], f[(k + 2) % 3]);
            let wk = w[k];
            t.push((i, j, -wk));
            t.push((j, i, -wk));
            t.push((i, i, wk));
            t.push((j, j, wk));
        }
    }
    t
}
