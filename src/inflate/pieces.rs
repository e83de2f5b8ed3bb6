//! The height field solved piece by piece.
//!
//! Vertices held at 0 (drawn contours, lip B, seam ends) cut the free vertices into pieces that
//! share no matrix entry: a part's front and back meet only at its contour, and a child's
//! other side only at its contour and lip B. The Poisson matrix is block diagonal over these
//! pieces, so each is ordered, factorised and solved on its own. That is the same system: the
//! fill-reducing ordering of a block-diagonal matrix is an ordering per block, and the pieces'
//! factors hold what the whole one would (to rounding). What it gains is independence: natively
//! the pieces are shared between the cores (the symbolic analysis was the longest single-core
//! stretch of a reconstruction); on one thread the smaller orderings and factors cost less than
//! the whole one did (quadruped: 6.8 → 5.9 ms for both, `docs/PERFORMANCE.md`).

use super::{face_edges, free_pairs, poisson_system, InflateTimes};
use crate::clock::Clock;
use crate::linalg::sparse_spd::{SolveError, SpdFactor, SpdPattern};
use crate::mesh::topology::find;
use glam::DVec3;
use std::sync::{Mutex, PoisonError};

/// Unknowns (summed over the pieces) from which sharing the pieces between threads pays (as for
/// the whole system's analysis: about 1 µs an unknown, against tens of µs a thread).
const WORTH_THREADS: f64 = super::ANALYSE_ALONGSIDE_FROM as f64;

/// One piece: its unknowns (indices into the whole system's, increasing) and faces.
#[derive(Default)]
struct Piece {
    unknowns: Vec<usize>,
    faces: Vec<[u32; 3]>,
    face_c: Vec<f64>,
}

/// A piece's system on its way through analysis, factorisation and solve (`values` are taken
/// by the factorisation).
struct Job {
    factor: Result<SpdFactor, SolveError>,
    values: Vec<f64>,
    rhs: Vec<f64>,
}

/// Solves `L h = M c` (see [`super::inflate_depth`]) for the `count` unknowns numbered by
/// `unknown` (per vertex; `usize::MAX`: held at 0), piece by piece. Returns h per unknown
/// (px², the square of the depth to be).
pub(super) fn solve_by_piece(
    positions: &[DVec3],
    faces: &[[u32; 3]],
    face_c: &[f64],
    unknown: &[usize],
    count: usize,
    clock: &dyn Clock,
    times: &mut InflateTimes,
) -> Result<Vec<f64>, SolveError> {
    let t0 = clock.now_ms();
    let (pieces, local) = split(faces, face_c, unknown, count);
    let order: Vec<usize> = (0..pieces.len()).collect();
    let cost = |&k: &usize| pieces[k].unknowns.len() as f64;
    // Two maps, with a wait between them, so that the analysis and the factorisation are
    // timed apart (`mm bench`'s phases); one map would gain that wait (tens of µs here).
    let jobs = crate::parallel::ordered_map(&order, cost, WORTH_THREADS, |&k| {
        let piece = &pieces[k];
        let edges = free_pairs(face_edges(&piece.faces), &local);
        let pattern = SpdPattern::from_edges(piece.unknowns.len(), edges);
        let (values, rhs) =
            poisson_system(&pattern, positions, &piece.faces, &piece.face_c, &local);
        Mutex::new(Job {
            factor: SpdFactor::analyse(pattern),
            values,
            rhs,
        })
    });
    let t1 = clock.now_ms();
    times.laplacian += t1 - t0;
    crate::parallel::ordered_map(&order, cost, WORTH_THREADS, |&k| {
        let mut job = jobs[k].lock().unwrap_or_else(PoisonError::into_inner);
        let values = std::mem::take(&mut job.values);
        if let Ok(factor) = &mut job.factor {
            if let Err(e) = factor.factor(&values) {
                job.factor = Err(e);
            }
        }
    });
    let t2 = clock.now_ms();
    times.factorisation += t2 - t1;
    // In piece order, so the first failing piece's error is reported whatever the threads did.
    let mut h = vec![0.0; count];
    for (piece, job) in pieces.iter().zip(jobs) {
        let mut job = job.into_inner().unwrap_or_else(PoisonError::into_inner);
        job.factor?.solve_in_place(&mut job.rhs, 1)?;
        for (&u, &v) in piece.unknowns.iter().zip(&job.rhs) {
            h[u] = v;
        }
    }
    times.solve += clock.now_ms() - t2;
    Ok(h)
}

/// The pieces (in the order of their first unknown) and, per vertex, its index within its own
/// piece (`usize::MAX` where held). A face goes with the piece of its free corners (all in one,
/// being joined by the face's edges); a face with none adds nothing and is left out.
fn split(
    faces: &[[u32; 3]],
    face_c: &[f64],
    unknown: &[usize],
    count: usize,
) -> (Vec<Piece>, Vec<usize>) {
    // Union-find over the unknowns, joined along every edge between two of them.
    let mut root: Vec<u32> = (0..count as u32).collect();
    for (a, b) in free_pairs(face_edges(faces), unknown) {
        let (ra, rb) = (find(&mut root, a as u32), find(&mut root, b as u32));
        if ra != rb {
            root[rb as usize] = ra;
        }
    }
    // Pieces numbered by their first unknown; `piece_of` is read at roots only.
    let mut piece_of = vec![usize::MAX; count];
    let mut pieces: Vec<Piece> = Vec::new();
    let mut within = vec![0usize; count];
    for u in 0..count {
        let r = find(&mut root, u as u32) as usize;
        if piece_of[r] == usize::MAX {
            piece_of[r] = pieces.len();
            pieces.push(Piece::default());
        }
        let p = piece_of[r];
        piece_of[u] = p;
        within[u] = pieces[p].unknowns.len();
        pieces[p].unknowns.push(u);
    }
    for (f, &c) in faces.iter().zip(face_c) {
        if let Some(u) = f
            .iter()
            .map(|&v| unknown[v as usize])
            .find(|&u| u != usize::MAX)
        {
            let p = &mut pieces[piece_of[u]];
            p.faces.push(*f);
            p.face_c.push(c);
        }
    }
    let local = unknown
        .iter()
        .map(|&u| if u == usize::MAX { u } else { within[u] })
        .collect();
    (pieces, local)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::NoClock;

    /// A 9 × 9 grid of 10 px squares, its border and its middle column held: two pieces of
    /// 3 × 7 free vertices; triangles between two held lines that meet (where the middle column
    /// meets the border, and in two of the border's corners) have no free corner.
    fn grid() -> (Vec<DVec3>, Vec<[u32; 3]>, Vec<f64>, Vec<bool>) {
        let k = 9;
        let id = |x: usize, y: usize| (y * k + x) as u32;
        let mut positions = Vec::new();
        let mut fixed = Vec::new();
        for y in 0..k {
            for x in 0..k {
                positions.push(DVec3::new(10.0 * x as f64, 10.0 * y as f64, 0.0));
                fixed.push(x == 0 || y == 0 || x == k - 1 || y == k - 1 || x == 4);
            }
        }
        let mut faces = Vec::new();
        for y in 0..k - 1 {
            for x in 0..k - 1 {
                faces.push([id(x, y), id(x + 1, y), id(x + 1, y + 1)]);
                faces.push([id(x, y), id(x + 1, y + 1), id(x, y + 1)]);
            }
        }
        // The left half bulges up (front), the right half down (back).
        let face_c = faces
            .iter()
            .map(|f| {
                if positions[f[0] as usize].x < 40.0 {
                    2.0
                } else {
                    -2.0
                }
            })
            .collect();
        (positions, faces, face_c, fixed)
    }

    #[test]
    fn the_pieces_solve_the_whole_system() {
        let (positions, faces, face_c, fixed) = grid();
        let mut unknown = vec![usize::MAX; positions.len()];
        let mut count = 0;
        for (v, &f) in fixed.iter().enumerate() {
            if !f {
                unknown[v] = count;
                count += 1;
            }
        }
        let (pieces, local) = split(&faces, &face_c, &unknown, count);
        let sizes: Vec<usize> = pieces.iter().map(|p| p.unknowns.len()).collect();
        assert_eq!(sizes, [21, 21]);
        // Faces with three held corners (the corners of the border) are in no piece.
        let held_only = faces
            .iter()
            .filter(|f| f.iter().all(|&v| fixed[v as usize]))
            .count();
        assert!(held_only > 0);
        let in_pieces: usize = pieces.iter().map(|p| p.faces.len()).sum();
        assert_eq!(in_pieces, faces.len() - held_only);
        for p in &pieces {
            for (i, &u) in p.unknowns.iter().enumerate() {
                let v = unknown.iter().position(|&w| w == u).unwrap();
                assert_eq!(local[v], i);
            }
        }

        let mut times = InflateTimes::default();
        let h = solve_by_piece(
            &positions, &faces, &face_c, &unknown, count, &NoClock, &mut times,
        )
        .unwrap();
        // The whole system in one factor.
        let edges = free_pairs(face_edges(&faces), &unknown);
        let pattern = SpdPattern::from_edges(count, edges);
        let (values, mut whole) = poisson_system(&pattern, &positions, &faces, &face_c, &unknown);
        let mut factor = SpdFactor::analyse(pattern).unwrap();
        factor.factor(&values).unwrap();
        factor.solve_in_place(&mut whole, 1).unwrap();
        let scale = whole.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(scale > 1.0, "a real height field: {scale}");
        for (u, (a, b)) in h.iter().zip(&whole).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "unknown {u}: {a} against {b}"
            );
        }
        // The left piece rises, the right one sinks (each kept its own sign).
        let left = unknown[(4 * 9 + 2) as usize];
        let right = unknown[(4 * 9 + 6) as usize];
        assert!(h[left] > 0.0 && h[right] < 0.0, "{} {}", h[left], h[right]);
    }
}
