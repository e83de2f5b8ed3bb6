//! Inflation (paper eqs. 4–7): a Poisson height field over the stitched domain, zero on drawn
//! contours and free (natural condition) on open seams, turned into a rounded profile by a signed
//! square root — then the other-side seams are closed.
//! Without pairs to close (every closing pair is held at 0 today) the held vertices cut the
//! system into independent pieces, solved apart (`pieces`).
//!
//! Seam closing (modeling notes, "Stitching"): joining the child's other side to the host's other
//! lip *before* inflating would force one height field through the other and the square root
//! would bake in a cliff. So the seam stays open for the Poisson solve, and afterwards the depth
//! is re-solved with each pair held together, keeping the inflated shape's height differences:
//! minimise `½ (z − z₀)ᵀ L (z − z₀) + ½ κ Σ (z_a − z_b)²` over the free vertices (contours stay
//! at 0). The pair coupling is a stiff penalty whose entries are part of the pattern from the
//! start, so the closing re-uses the inflation's symbolic factorisation — only one more numeric
//! factorisation. The pairs are then merged into single vertices.

pub mod laplacian;
mod pieces;

use crate::clock::Clock;
use crate::linalg::sparse_spd::{SolveError, SpdFactor, SpdPattern};
use glam::DVec3;
use laplacian::{half_cot_weights, voronoi_corner_areas};

/// The Poisson right-hand side constant (the reference's `defaultInflationAmount`). For a disk of
/// radius R the profile is sqrt(c/4)·sqrt(R² − r²) = 0.707·sqrt(R² − r²).
pub const INFLATION_AMOUNT: f64 = 2.0;

/// Unknowns from which the symbolic analysis is worth a second thread (it takes about 1 µs an
/// unknown; starting a thread tens of µs).
const ANALYSE_ALONGSIDE_FROM: usize = 500;

/// Pair penalty relative to the mean diagonal: pairs end up equal to ~1e-6 px.
const PAIR_STIFFNESS: f64 = 1.0e7;

/// Milliseconds per inflation phase.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct InflateTimes {
    pub laplacian: f64,
    pub factorisation: f64,
    pub solve: f64,
    pub seam_closing: f64,
}

/// Solves the inflated depth of a flat stitched mesh.
///
/// - `positions`: vertices (px, z ignored); `faces`: triangles;
/// - `face_c`: per face the signed Poisson constant (`+c·k²` on front sides, `−c·k²` on back);
/// - `fixed`: vertices held at height 0 (drawn contours, seam ends);
/// - `pairs`: vertex pairs to be closed after inflation.
///
/// Returns z per vertex in model space (into the screen: front negative), with each pair's two
/// vertices given the same z.
pub fn inflate_depth(
    positions: &[DVec3],
    faces: &[[u32; 3]],
    face_c: &[f64],
    fixed: &[bool],
    pairs: &[(u32, u32)],
    clock: &dyn Clock,
    times: &mut InflateTimes,
) -> Result<Vec<f64>, SolveError> {
    let mut t = clock.now_ms();
    let mut lap = |times: &mut f64| {
        let now = clock.now_ms();
        *times += now - t;
        t = now;
    };
    let n = positions.len();
    let mut unknown = vec![usize::MAX; n];
    let mut count = 0;
    for v in 0..n {
        if !fixed[v] {
            unknown[v] = count;
            count += 1;
        }
    }
    let live: Vec<(usize, usize)> = pairs
        .iter()
        .filter_map(|&(a, b)| {
            let (ua, ub) = (unknown[a as usize], unknown[b as usize]);
            (ua != usize::MAX && ub != usize::MAX).then_some((ua, ub))
        })
        .collect();
    let depth_of = |h: f64| -h.signum() * h.abs().sqrt();
    if live.is_empty() {
        // No pair to close after the solve (every closing pair is held at 0 today): the
        // system is block diagonal over the pieces the held vertices cut, solved apart.
        // (It times its own phases; the lap below only restarts the stopwatch.)
        let h = pieces::solve_by_piece(positions, faces, face_c, &unknown, count, clock, times)?;
        lap(&mut 0.0);
        let mut z = vec![0.0; n];
        for v in 0..n {
            if unknown[v] != usize::MAX {
                z[v] = depth_of(h[unknown[v]]);
            }
        }
        lap(&mut times.solve);
        return Ok(z);
    }
    let edges = free_pairs(face_edges(faces).chain(pairs.iter().copied()), &unknown);
    let pattern = SpdPattern::from_edges(count, edges);
    // The symbolic analysis (fill-reducing ordering) needs only the pattern: natively it runs
    // on a second core while the Laplacian's values are assembled, and its time is counted in
    // the Laplacian's phase.
    let (factor, (mut values, mut rhs)) = crate::parallel::join(
        count >= ANALYSE_ALONGSIDE_FROM,
        || SpdFactor::analyse(pattern.clone()),
        || poisson_system(&pattern, positions, faces, face_c, &unknown),
    );
    lap(&mut times.laplacian);
    let mut factor = factor?;
    factor.factor(&values)?;
    lap(&mut times.factorisation);
    factor.solve_in_place(&mut rhs, 1)?;
    let mut z = vec![0.0; n];
    for v in 0..n {
        if unknown[v] != usize::MAX {
            z[v] = depth_of(rhs[unknown[v]]);
        }
    }
    lap(&mut times.solve);

    // Seam closing: the penalty re-solve keeping the inflated height differences.
    let zu: Vec<f64> = (0..n)
        .filter(|&v| unknown[v] != usize::MAX)
        .map(|v| z[v])
        .collect();
    let mut rhs = vec![0.0; count];
    factor.pattern().mul_add(&values, &zu, &mut rhs);
    let mean_diag = (0..count)
        .map(|i| values[factor.pattern().diagonal(i)])
        .sum::<f64>()
        / count as f64;
    let kappa = PAIR_STIFFNESS * mean_diag.abs().max(1e-9);
    for &(a, b) in &live {
        let p = factor.pattern();
        let (da, db, ab) = (p.diagonal(a), p.diagonal(b), p.index(a, b));
        values[da] += kappa;
        values[db] += kappa;
        if let Some(ab) = ab {
            values[ab] -= kappa;
        }
    }
    factor.factor(&values)?;
    factor.solve_in_place(&mut rhs, 1)?;
    for v in 0..n {
        if unknown[v] != usize::MAX {
            z[v] = rhs[unknown[v]];
        }
    }
    for &(a, b) in pairs {
        let m = 0.5 * (z[a as usize] + z[b as usize]);
        z[a as usize] = m;
        z[b as usize] = m;
    }
    lap(&mut times.seam_closing);
    Ok(z)
}

/// The vertex pairs of `pairs` whose two vertices are both unknowns, as unknown indices
/// (`unknown` per vertex; `usize::MAX`: held): a system pattern's off-diagonal entries.
fn free_pairs<'a>(
    pairs: impl Iterator<Item = (u32, u32)> + 'a,
    unknown: &'a [usize],
) -> impl Iterator<Item = (usize, usize)> + 'a {
    pairs.filter_map(|(a, b)| {
        let (ua, ub) = (unknown[a as usize], unknown[b as usize]);
        (ua != usize::MAX && ub != usize::MAX).then_some((ua, ub))
    })
}

/// The edges of `faces`, each once per face (both orientations meet in the pattern).
fn face_edges(faces: &[[u32; 3]]) -> impl Iterator<Item = (u32, u32)> + '_ {
    faces
        .iter()
        .flat_map(|f| [(f[0], f[1]), (f[1], f[2]), (f[2], f[0])])
}

/// The Poisson system's lower-triangle values over `pattern` and its right-hand side, for the
/// unknowns numbered by `unknown` (`usize::MAX`: held at 0).
fn poisson_system(
    pattern: &SpdPattern,
    positions: &[DVec3],
    faces: &[[u32; 3]],
    face_c: &[f64],
    unknown: &[usize],
) -> (Vec<f64>, Vec<f64>) {
    let half_w = half_cot_weights(positions, faces);
    let corner = voronoi_corner_areas(positions, faces);
    let mut values = vec![0.0; pattern.nnz()];
    let mut rhs = vec![0.0; pattern.size()];
    for ((f, w), (ca, &c)) in faces.iter().zip(&half_w).zip(corner.iter().zip(face_c)) {
        for k in 0..3 {
            let (i, j) = (f[(k + 1) % 3] as usize, f[(k + 2) % 3] as usize);
            let (ui, uj) = (unknown[i], unknown[j]);
            if ui != usize::MAX {
                values[pattern.diagonal(ui)] += w[k];
            }
            if uj != usize::MAX {
                values[pattern.diagonal(uj)] += w[k];
            }
            if ui != usize::MAX && uj != usize::MAX {
                if let Some(e) = pattern.index(ui, uj) {
                    values[e] -= w[k];
                }
            }
            let uk = unknown[f[k] as usize];
            if uk != usize::MAX {
                rhs[uk] += c * ca[k];
            }
        }
    }
    (values, rhs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::NoClock;

    /// A flat mesh for `inflate_depth`: positions, faces, per-face constants, held flags.
    type Flat = (Vec<DVec3>, Vec<[u32; 3]>, Vec<f64>, Vec<bool>);

    /// Two separate 5 × 5 grids of 10 px squares, borders held, the second pushed up four times
    /// harder; and the two centres.
    fn two_grids() -> (Flat, (u32, u32)) {
        let k = 5;
        let (mut positions, mut faces, mut face_c, mut fixed) = (vec![], vec![], vec![], vec![]);
        for (g, c) in [(0usize, 2.0), (1, 8.0)] {
            let base = positions.len() as u32;
            let id = |x: usize, y: usize| base + (y * k + x) as u32;
            for y in 0..k {
                for x in 0..k {
                    let at = DVec3::new(100.0 * g as f64 + 10.0 * x as f64, 10.0 * y as f64, 0.0);
                    positions.push(at);
                    fixed.push(x == 0 || y == 0 || x == k - 1 || y == k - 1);
                }
            }
            for y in 0..k - 1 {
                for x in 0..k - 1 {
                    faces.push([id(x, y), id(x + 1, y), id(x + 1, y + 1)]);
                    faces.push([id(x, y), id(x + 1, y + 1), id(x, y + 1)]);
                    face_c.extend([c, c]);
                }
            }
        }
        let centre = (k / 2 * k + k / 2) as u32;
        (
            (positions, faces, face_c, fixed),
            (centre, (k * k) as u32 + centre),
        )
    }

    #[test]
    fn a_live_closing_pair_ends_at_one_depth_between_its_two_sides() {
        let ((positions, faces, face_c, fixed), (a, b)) = two_grids();
        let solve = |pairs: &[(u32, u32)]| {
            let mut times = InflateTimes::default();
            inflate_depth(
                &positions, &faces, &face_c, &fixed, pairs, &NoClock, &mut times,
            )
            .unwrap()
        };
        // Without the pair: the pieces path, each grid on its own (front: z < 0).
        let apart = solve(&[]);
        let (za, zb) = (apart[a as usize], apart[b as usize]);
        assert!(za < -1.0 && zb < 1.5 * za, "{za} {zb}");
        // With it: the whole system, closed by the penalty re-solve and merged.
        let closed = solve(&[(a, b)]);
        let (ca, cb) = (closed[a as usize], closed[b as usize]);
        assert_eq!(ca, cb, "the pair is merged");
        assert!(zb < ca && ca < za, "{zb} < {ca} < {za}");
        assert!(closed.iter().all(|z| z.is_finite()));
        for (v, &held) in fixed.iter().enumerate() {
            if held {
                assert_eq!(closed[v], 0.0, "vertex {v} is held");
            }
        }
    }
}
