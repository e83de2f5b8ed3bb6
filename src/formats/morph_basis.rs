//! A few morph targets for many frames: a low-rank basis of a baked clip's frame deltas.
//!
//! One full morph target per frame is ~9 MB for the quadruped's 2 s loop at 30 fps, yet the
//! frames of a loop are far from independent: their deltas from the first frame have a rapidly
//! falling singular-value spectrum (the quadruped's head circle: two components hold almost
//! everything, 12 reach 0.1 px). A glTF weights animation can express any linear combination
//! of targets per keyframe, so the targets are the leading left singular vectors of the delta
//! matrix (from faer's eigendecomposition of its Gram matrix) and each frame's weights are its coordinates in them. The number of
//! targets is the smallest that brings every vertex of every frame within the tolerance,
//! bounded by a cap; a clip that needs more is reported with the error it has.
//!
//! Normal deltas share the weights (glTF morphs positions and normals with one weight per
//! target), so each target's normals are the least-squares fit over the frames: with weights
//! `w_jk = σ_k v_jk` the normal target is `Σ_j Δn_j v_jk / σ_k`.
//!
//! Each target is scaled so that its largest component (positions and normals together) is 1
//! and the scale moves into the weights: the targets then use the whole range of normalized
//! integers (`KHR_mesh_quantization`: int16 positions, int8 normals). Entries whose largest
//! contribution over the clip is far below the tolerance are set to zero, so a writer can store
//! a target sparsely where a part does not move.
//!
//! Units: whatever the frames are in (the writer passes its output space); the tolerance is in
//! the same units.

use glam::DVec3;

/// How targets are stored: quantization decides the effective values the basis reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// 32-bit floats.
    Float,
    /// Normalized int16 (value / 32767).
    Short,
    /// Normalized int8 (value / 127).
    Byte,
}

impl Encoding {
    /// The largest integer of a normalized encoding (None for floats).
    pub fn scale(self) -> Option<f32> {
        match self {
            Encoding::Float => None,
            Encoding::Short => Some(32767.0),
            Encoding::Byte => Some(127.0),
        }
    }

    /// `v` (within -1..=1 for integers) as it will be stored and read back.
    pub fn round_trip(self, v: f64) -> f32 {
        match self.scale() {
            None => v as f32,
            Some(s) => ((v.clamp(-1.0, 1.0) * s as f64).round() as f32) / s,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisOptions {
    /// Largest position error allowed in any vertex of any frame (frame units).
    pub tolerance: f64,
    /// Most targets.
    pub max_targets: usize,
    /// Normalized integers (int16 or int8 positions, int8 normals) instead of floats.
    pub quantize: bool,
}

/// How the tolerance is shared: truncating the basis, dropping small entries, rounding.
const TRUNCATION_SHARE: f64 = 0.75;
const DROP_SHARE: f64 = 0.125;
const ROUNDING_SHARE: f64 = 0.125;

/// The basis and the weights that rebuild every frame from it.
#[derive(Debug, Clone, PartialEq)]
pub struct MorphBasis {
    /// Per target, per vertex: the position delta per unit weight, as stored (quantized values
    /// already rounded; 0 where the entry was dropped).
    pub positions: Vec<Vec<[f32; 3]>>,
    /// How each target's positions are stored: int16, or int8 where a target moves vertices so
    /// little that int8 steps are within its share of the tolerance.
    pub position_encodings: Vec<Encoding>,
    /// Per target, per vertex: the normal delta per unit weight, as stored.
    pub normals: Vec<Vec<[f32; 3]>>,
    pub normal_encoding: Encoding,
    /// Per frame (the clip's frames and the closing copy of the first), per target.
    pub weights: Vec<Vec<f32>>,
    /// Largest position error of the decoded clip over all vertices and frames (frame units).
    pub max_error: f64,
    /// Largest angle between a decoded and a baked normal (degrees).
    pub max_normal_error_deg: f64,
    /// `max_targets` were not enough to reach the tolerance.
    pub capped: bool,
}

impl MorphBasis {
    pub fn target_count(&self) -> usize {
        self.positions.len()
    }
}

/// Fits the basis to `frames` (positions per frame; frame 0 is the base) and their vertex
/// `normals`. The weights have one row more than there are frames: the closing copy of frame 0,
/// all zeros like frame 0's, so the clip's first and last keyframes are equal exactly.
pub fn fit(
    frames: &[Vec<DVec3>],
    normals: &[Vec<DVec3>],
    options: &BasisOptions,
) -> Result<MorphBasis, String> {
    let f = frames.len();
    let v = frames.first().map_or(0, |p| p.len());
    if normals.len() != f || frames.iter().chain(normals).any(|p| p.len() != v) {
        return Err("the frames do not all have the same vertices".into());
    }
    let normal_encoding = if options.quantize {
        Encoding::Byte
    } else {
        Encoding::Float
    };
    let static_basis = MorphBasis {
        positions: Vec::new(),
        position_encodings: Vec::new(),
        normals: Vec::new(),
        normal_encoding,
        weights: vec![Vec::new(); f + 1],
        max_error: 0.0,
        max_normal_error_deg: 0.0,
        capped: false,
    };
    if f < 2 || v == 0 {
        return Ok(static_basis);
    }
    let base = &frames[0];
    // D: frames 1..f as deltas from frame 0, one column per frame, three rows per vertex
    // (column-major, so columns are plain slices).
    let rows = 3 * v;
    let m = f - 1;
    let mut d = vec![0.0; rows * m];
    for (j, col) in d.chunks_exact_mut(rows).enumerate() {
        for (i, c) in col.chunks_exact_mut(3).enumerate() {
            let delta = frames[j + 1][i] - base[i];
            c.copy_from_slice(&delta.to_array());
        }
    }
    let still = max_vertex_norm(&d, rows);
    if still <= options.tolerance {
        let mut b = static_basis;
        b.max_error = still;
        return Ok(b);
    }
    // The right singular vectors and values, from the Gram matrix DᵀD (frames × frames): for a
    // tall D (thousands of vertices, tens of frames) this is several times cheaper than an SVD
    // of D, and the few dozen leading components it keeps are well within its precision
    // (σ_k down to 1e-7 σ_0; the decoded clip is checked against the frames anyway).
    let dm = faer::MatRef::from_column_major_slice(&d, rows, m);
    let gram = dm.transpose() * dm;
    let evd = gram
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| format!("the frames' basis could not be computed ({e:?})"))?;
    let (ev, evec) = (evd.S().column_vector(), evd.U());
    // Eigenvalues come in increasing order.
    let sigma: Vec<f64> = (0..m).rev().map(|k| ev[k].max(0.0).sqrt()).collect();
    let vcols: Vec<Vec<f64>> = (0..m)
        .rev()
        .map(|k| (0..m).map(|j| evec[(j, k)]).collect())
        .collect();
    let rank = sigma
        .iter()
        .take_while(|&&x| x > sigma[0] * 1e-7 && x.is_finite())
        .count();
    // u_k = D v_k / σ_k.
    let left = |k: usize| -> Vec<f64> {
        let mut u = vec![0.0; rows];
        for (j, col) in d.chunks_exact(rows).enumerate() {
            let c = vcols[k][j] / sigma[k];
            for (a, b) in u.iter_mut().zip(col) {
                *a += b * c;
            }
        }
        u
    };
    // Smallest K whose truncation error (largest vertex distance over all frames) is within
    // its share of the tolerance.
    let mut residual = d.clone();
    let mut ucols: Vec<Vec<f64>> = Vec::new();
    let mut error = f64::INFINITY;
    while ucols.len() < rank.min(options.max_targets) {
        let k = ucols.len();
        let u = left(k);
        for (j, col) in residual.chunks_exact_mut(rows).enumerate() {
            let w = sigma[k] * vcols[k][j];
            for (a, b) in col.iter_mut().zip(&u) {
                *a -= b * w;
            }
        }
        ucols.push(u);
        error = max_vertex_norm(&residual, rows);
        if error <= TRUNCATION_SHARE * options.tolerance {
            break;
        }
    }
    let k_used = ucols.len();
    let capped = error > TRUNCATION_SHARE * options.tolerance;
    let base_n = &normals[0];
    let raw: Vec<RawTarget> = (0..k_used)
        .map(|k| {
            let u = &ucols[k];
            let positions: Vec<DVec3> = (0..v)
                .map(|i| DVec3::new(u[3 * i], u[3 * i + 1], u[3 * i + 2]))
                .collect();
            let mut normals_k = vec![DVec3::ZERO; v];
            for j in 0..m {
                let c = vcols[k][j] / sigma[k];
                for i in 0..v {
                    normals_k[i] += (normals[j + 1][i] - base_n[i]) * c;
                }
            }
            RawTarget {
                positions,
                normals: normals_k,
                weights: (0..m).map(|j| sigma[k] * vcols[k][j]).collect(),
            }
        })
        .collect();
    // Errors of rounding and dropping are independent between targets, so they are first
    // shared as 1/√K each; if the decoded clip then misses the tolerance, as 1/K (their
    // worst-case sum).
    let mut basis = store(&raw, f, options, normal_encoding, (k_used as f64).sqrt());
    let (mut pe, mut ne) = decode_error(&basis, frames, normals);
    if pe > options.tolerance && !capped {
        basis = store(&raw, f, options, normal_encoding, k_used as f64);
        (pe, ne) = decode_error(&basis, frames, normals);
    }
    basis.capped = capped;
    basis.max_error = pe;
    basis.max_normal_error_deg = ne;
    Ok(basis)
}

/// Normal change (unit-vector distance) that targets' normals may leave out in all: targets
/// past the first few mostly carry the solver's last fractions of a pixel, whose normal change
/// no one sees, and without normals their positions take the whole integer range.
const NORMAL_DROP: f64 = 0.02;

/// One basis vector before it is scaled and stored: per unit weight, in frame units.
struct RawTarget {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    /// Per frame 1.. (frame 0 is the base, weight 0).
    weights: Vec<f64>,
}

fn max_abs(v: &[DVec3]) -> f64 {
    v.iter().map(|p| p.abs().max_element()).fold(0.0, f64::max)
}

/// Scales, drops and rounds the targets; `spread` divides each target's share of the
/// tolerance (√K or K).
fn store(
    raw: &[RawTarget],
    frames: usize,
    options: &BasisOptions,
    normal_encoding: Encoding,
    spread: f64,
) -> MorphBasis {
    let k_used = raw.len();
    let w_max: Vec<f64> = raw
        .iter()
        .map(|t| t.weights.iter().map(|x| x.abs()).fold(0.0, f64::max))
        .collect();
    // Leave out normals of the targets that change them least, within the budget.
    let mut order: Vec<usize> = (0..k_used).collect();
    let normal_effect = |k: usize| max_abs(&raw[k].normals) * w_max[k];
    order.sort_by(|&a, &b| normal_effect(a).total_cmp(&normal_effect(b)));
    let mut with_normals = vec![true; k_used];
    let mut dropped = 0.0;
    for &k in &order {
        dropped += normal_effect(k);
        if dropped > NORMAL_DROP {
            break;
        }
        with_normals[k] = false;
    }
    let p_floor = DROP_SHARE * options.tolerance / spread;
    let n_floor = DROP_SHARE * NORMAL_DROP / spread;
    let rounding = ROUNDING_SHARE * options.tolerance / spread;
    let mut basis = MorphBasis {
        positions: Vec::with_capacity(k_used),
        position_encodings: Vec::with_capacity(k_used),
        normals: Vec::with_capacity(k_used),
        normal_encoding,
        weights: vec![vec![0f32; k_used]; frames + 1],
        max_error: 0.0,
        max_normal_error_deg: 0.0,
        capped: false,
    };
    for (k, t) in raw.iter().enumerate() {
        let p_max = max_abs(&t.positions);
        let n_max = if with_normals[k] {
            max_abs(&t.normals)
        } else {
            0.0
        };
        // The target's largest component becomes 1; its weights carry the scale.
        let scale = p_max.max(n_max).max(f64::MIN_POSITIVE);
        let w = w_max[k] * scale;
        // Rounding moves a vertex by at most √3/2 steps of the encoding times the weight.
        let pos_enc = if !options.quantize {
            Encoding::Float
        } else if 0.87 * w / 127.0 <= rounding {
            Encoding::Byte
        } else {
            Encoding::Short
        };
        let keep = |x: DVec3, floor: f64, enc: Encoding| -> [f32; 3] {
            let x = x / scale;
            if x.abs().max_element() * w < floor {
                [0.0; 3]
            } else {
                [
                    enc.round_trip(x.x),
                    enc.round_trip(x.y),
                    enc.round_trip(x.z),
                ]
            }
        };
        basis.positions.push(
            t.positions
                .iter()
                .map(|&p| keep(p, p_floor, pos_enc))
                .collect(),
        );
        basis.position_encodings.push(pos_enc);
        basis.normals.push(if with_normals[k] {
            t.normals
                .iter()
                .map(|&n| keep(n, n_floor, normal_encoding))
                .collect()
        } else {
            vec![[0.0; 3]; t.normals.len()]
        });
        for (j, &x) in t.weights.iter().enumerate() {
            basis.weights[j + 1][k] = (x * scale) as f32;
        }
    }
    basis
}

/// The largest vertex distance in a column-major 3-rows-per-vertex matrix.
fn max_vertex_norm(m: &[f64], rows: usize) -> f64 {
    m.chunks_exact(rows.max(3))
        .flat_map(|col| col.chunks_exact(3))
        .map(|c| c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
        .fold(0.0, f64::max)
        .sqrt()
}

/// Decodes every frame as a player would (f32 base plus weighted targets, normals
/// renormalised) and returns the largest position error and normal angle (degrees).
pub fn decode_error(
    basis: &MorphBasis,
    frames: &[Vec<DVec3>],
    normals: &[Vec<DVec3>],
) -> (f64, f64) {
    let (Some(base), Some(base_n)) = (frames.first(), normals.first()) else {
        return (0.0, 0.0);
    };
    let base: Vec<glam::Vec3> = base.iter().map(|p| p.as_vec3()).collect();
    let base_n: Vec<glam::Vec3> = base_n.iter().map(|p| p.as_vec3()).collect();
    // Targets whose normals were left out (all zero) add nothing to the normals: skipped.
    let has_normals: Vec<bool> = basis
        .normals
        .iter()
        .map(|t| t.iter().any(|n| *n != [0.0; 3]))
        .collect();
    let mut p = base.clone();
    let mut n = base_n.clone();
    // Squared distance and cosine per vertex: one square root and one arccosine at the end.
    let (mut pe2, mut cos_min): (f64, f64) = (0.0, 1.0);
    for (j, (frame, fnormals)) in frames.iter().zip(normals).enumerate() {
        p.copy_from_slice(&base);
        n.copy_from_slice(&base_n);
        let Some(w) = basis.weights.get(j) else {
            return (f64::INFINITY, 180.0);
        };
        for (k, &wk) in w.iter().enumerate() {
            if wk == 0.0 {
                continue;
            }
            for (a, b) in p.iter_mut().zip(&basis.positions[k]) {
                *a += glam::Vec3::from(*b) * wk;
            }
            if has_normals[k] {
                for (a, b) in n.iter_mut().zip(&basis.normals[k]) {
                    *a += glam::Vec3::from(*b) * wk;
                }
            }
        }
        for i in 0..base.len().min(frame.len()) {
            pe2 = pe2.max(p[i].as_dvec3().distance_squared(frame[i]));
            let cos = n[i].normalize_or_zero().as_dvec3().dot(fnormals[i]);
            cos_min = cos_min.min(cos);
        }
    }
    (pe2.sqrt(), cos_min.clamp(-1.0, 1.0).acos().to_degrees())
}
