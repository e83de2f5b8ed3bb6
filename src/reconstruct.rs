//! Sketch → inflated, stitched, closed model: the modeling pipeline end to end.
//!
//! Phases (each timed): clean-up (resample, self-crossings, smoothing, merging boundaries),
//! triangulation and stitching, Laplacian, factorisation, solve (height field and square root),
//! seam closing. Degenerate parts are reported and skipped; the rest is modelled.

use crate::clock::Clock;
use crate::geometry::triangle_grid::TriangleGrid;
use crate::inflate::{inflate_depth, InflateTimes, INFLATION_AMOUNT};
use crate::linalg::sparse_spd::SolveError;
use crate::mesh::stitch::{assemble, Assembly, StitchError};
use crate::mesh::topology::face_components;
use crate::mesh::triangulate::Density;
use crate::mesh::{Attachment, Model, ModelPart, Seam, VertexRole};
use crate::sketch::cleanup::{clean_stroke, CleanupParams, Outline};
use crate::sketch::limits::{self, LimitError};
use crate::sketch::merge::{classify, MergeParams, MergePlan};
use crate::sketch::{Side, Sketch};
use glam::{DVec2, DVec3};
use serde::Serialize;
use std::fmt;

/// Everything the modeling pipeline can be told.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReconstructParams {
    pub cleanup: CleanupParams,
    pub merge: MergeParams,
    pub density: Density,
}

impl ReconstructParams {
    /// Default parameters with the interior target edge length set (px).
    pub fn with_density(edge_px: f64) -> Self {
        let mut p = Self::default();
        p.density.interior_edge = edge_px;
        p
    }

    /// Every length scaled by `s`: modelling a sketch scaled by `s` with these gives the same
    /// mesh scaled by `s`.
    pub fn scaled(&self, s: f64) -> Self {
        let mut p = *self;
        p.cleanup = self.cleanup.scaled(s);
        p.merge.inside_margin *= s;
        p.merge.min_run_len *= s;
        p.density.interior_edge *= s;
        p
    }
}

/// A problem with one part, by name and sketch index.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartWarning {
    pub part: String,
    pub index: usize,
    pub message: String,
}

/// Milliseconds per phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PhaseTimes {
    pub cleanup: f64,
    pub triangulation: f64,
    pub stitching: f64,
    pub laplacian: f64,
    pub factorisation: f64,
    pub solve: f64,
    pub seam_closing: f64,
}

impl PhaseTimes {
    pub fn total(&self) -> f64 {
        self.cleanup
            + self.triangulation
            + self.stitching
            + self.laplacian
            + self.factorisation
            + self.solve
            + self.seam_closing
    }
}

/// A finished reconstruction.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    pub model: Model,
    pub warnings: Vec<PartWarning>,
    pub times: PhaseTimes,
}

/// Why nothing could be modelled.
#[derive(Debug, Clone, PartialEq)]
pub enum ReconstructError {
    /// Every part was rejected; the warnings say why.
    NothingToModel(Vec<PartWarning>),
    /// The height field could not be solved. (A part whose surface cannot be solved is
    /// modelled another way or skipped with a warning, so this is only left for failures
    /// that no fallback can get round.)
    Solve(SolveError),
    /// The sketch is beyond the limits in [`crate::sketch::limits`].
    Limits(LimitError),
}

impl fmt::Display for ReconstructError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReconstructError::NothingToModel(w) if w.is_empty() => {
                write!(f, "the sketch has no parts to model")
            }
            ReconstructError::NothingToModel(w) => {
                write!(f, "no part could be modelled:")?;
                for w in w {
                    write!(f, " part {} \"{}\": {};", w.index, w.part, w.message)?;
                }
                Ok(())
            }
            ReconstructError::Solve(e) => write!(f, "inflation failed: {e}"),
            ReconstructError::Limits(e) => write!(f, "the sketch cannot be modelled: {e}"),
        }
    }
}

impl std::error::Error for ReconstructError {}

struct Timer<'a> {
    clock: &'a dyn Clock,
    last: f64,
}

impl Timer<'_> {
    fn lap(&mut self) -> f64 {
        let now = self.clock.now_ms();
        let d = now - self.last;
        self.last = now;
        d
    }
}

/// Models a sketch. Timings are read from `clock`.
///
/// Whatever the sketch, this ends with a model of every part that can be modelled, or with a
/// message: the sketch is checked against [`limits`] first, a very large drawing is modelled
/// at a coarser density (said in a warning), and a part whose surface the height-field solve
/// cannot hold is modelled unmerged, or skipped, with a warning naming it.
pub fn reconstruct(
    sketch: &Sketch,
    params: &ReconstructParams,
    clock: &dyn Clock,
) -> Result<Reconstruction, ReconstructError> {
    reconstruct_with(sketch, params, clock, &|a, faces, k| {
        solve_faces(a, faces, k, clock)
    })
}

/// Below this much drawn stroke in all (px; clean-up resamples every 2 px), the strokes are
/// cleaned on the calling thread.
const CLEANUP_WORTH_THREADS: f64 = 1500.0;

/// Solves the depth over some faces of an assembly, with per-part inflation factors.
type DepthSolver<'a> =
    &'a dyn Fn(&Assembly, &[usize], &[f64]) -> Result<(Vec<f64>, InflateTimes), DepthFailure>;

/// [`reconstruct`] with the depth solve passed in, so tests can make it fail.
fn reconstruct_with(
    sketch: &Sketch,
    params: &ReconstructParams,
    clock: &dyn Clock,
    solve: DepthSolver,
) -> Result<Reconstruction, ReconstructError> {
    limits::check(sketch).map_err(ReconstructError::Limits)?;
    let mut timer = Timer {
        clock,
        last: clock.now_ms(),
    };
    let mut times = PhaseTimes::default();
    let mut warnings = Vec::new();
    let warn = |warnings: &mut Vec<PartWarning>, i: usize, message: String| {
        warnings.push(PartWarning {
            part: sketch.parts[i].name.clone(),
            index: i,
            message,
        })
    };

    // Each stroke's length and area bound, for the vertex budget and for sharing the clean-up.
    let extents: Vec<(f64, f64)> = sketch
        .parts
        .iter()
        .map(|p| limits::stroke_extent(&p.points))
        .collect();
    let params = &budgeted(sketch, &extents, params, &mut warnings);
    let mut outlines: Vec<Option<Outline>> = Vec::with_capacity(sketch.parts.len());
    // Each stroke is cleaned on its own (spread over the cores natively).
    let parts: Vec<(&_, f64)> = sketch
        .parts
        .iter()
        .zip(&extents)
        .map(|(p, e)| (p, e.0))
        .collect();
    let cleaned = crate::parallel::ordered_map(
        &parts,
        |&(_, length)| length,
        CLEANUP_WORTH_THREADS,
        |&(part, _)| {
            (part.inflation.is_finite() && part.inflation > 0.0)
                .then(|| clean_stroke(&part.points, &params.cleanup))
        },
    );
    for ((i, part), cleaned) in sketch.parts.iter().enumerate().zip(cleaned) {
        let Some(cleaned) = cleaned else {
            warn(
                &mut warnings,
                i,
                format!("its inflation {} is not a positive number", part.inflation),
            );
            outlines.push(None);
            continue;
        };
        match cleaned {
            Ok(c) => {
                for n in c.notes {
                    warn(&mut warnings, i, n);
                }
                outlines.push(Some(c.outline));
            }
            Err(e) => {
                warn(&mut warnings, i, format!("skipped: {e}"));
                outlines.push(None);
            }
        }
    }
    let inflation: Vec<f64> = sketch
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (lo, hi) = limits::INFLATION_RANGE;
            let k = p.inflation.clamp(lo, hi);
            if outlines[i].is_some() && k != p.inflation {
                warn(
                    &mut warnings,
                    i,
                    format!(
                        "its inflation {} was brought to {k} (allowed: {lo}–{hi})",
                        p.inflation
                    ),
                );
            }
            k
        })
        .collect();
    for (i, p) in sketch.parts.iter().enumerate() {
        let k = stiffness_of(p.stiffness);
        if outlines[i].is_some() && k != p.stiffness {
            let (lo, hi) = limits::STIFFNESS_RANGE;
            warn(
                &mut warnings,
                i,
                format!(
                    "its stiffness {} was brought to {k} (allowed: {lo}–{hi})",
                    p.stiffness
                ),
            );
        }
    }
    let mut plan = classify(&mut outlines, &params.merge);
    for (i, n) in plan.notes.drain(..) {
        warn(&mut warnings, i, n);
    }
    times.cleanup = timer.lap();

    let mut assemble_ms = 0.0;
    let mut triangulation_ms = 0.0;
    let (assembly, z, it) = loop {
        if outlines.iter().all(|o| o.is_none()) {
            return Err(ReconstructError::NothingToModel(warnings));
        }
        let assembly = match assemble(&outlines, &plan.runs, &params.density, clock) {
            Ok(a) => a,
            Err(StitchError::Seam(r)) => {
                let run = plan.runs.remove(r);
                warn(
                    &mut warnings,
                    run.child,
                    format!(
                        "its merging boundary could not be cut into \"{}\"; that stretch is kept as drawn contour",
                        sketch.parts[run.host].name
                    ),
                );
                continue;
            }
            Err(StitchError::Part(p)) => {
                outlines[p] = None;
                warn(
                    &mut warnings,
                    p,
                    "skipped: its outline could not be triangulated".into(),
                );
                plan = classify(&mut outlines, &params.merge);
                plan.notes.clear();
                continue;
            }
        };
        triangulation_ms += assembly.triangulation_ms;
        assemble_ms += timer.lap();
        let all: Vec<usize> = (0..assembly.faces.len()).collect();
        match solve(&assembly, &all, &inflation) {
            Ok((z, it)) => break (assembly, z, it),
            Err(e) => {
                let names: Vec<&str> = sketch.parts.iter().map(|p| p.name.as_str()).collect();
                let mut tell = |i, m| warn(&mut warnings, i, m);
                let failed = Failed {
                    assembly: &assembly,
                    error: &e,
                    inflation: &inflation,
                    names: &names,
                };
                give_up_failing(&failed, solve, &mut outlines, &mut plan, &mut tell);
                timer.lap();
            }
        }
    };
    times.triangulation = triangulation_ms.min(assemble_ms);
    times.stitching = assemble_ms - times.triangulation;
    times.laplacian = it.laplacian;
    times.factorisation = it.factorisation;
    times.solve = it.solve;
    timer.lap();

    let model = build_model(sketch, &inflation, &outlines, &plan, assembly, z);
    times.seam_closing = it.seam_closing + timer.lap();
    Ok(Reconstruction {
        model,
        warnings,
        times,
    })
}

/// The parameters scaled so the model stays under [`limits::VERTEX_BUDGET`]; a warning on the
/// largest part says so when they had to be. `extents`: per part, [`limits::stroke_extent`].
fn budgeted(
    sketch: &Sketch,
    extents: &[(f64, f64)],
    params: &ReconstructParams,
    warnings: &mut Vec<PartWarning>,
) -> ReconstructParams {
    let (length, area) = extents
        .iter()
        .fold((0.0, 0.0), |(l, a), e| (l + e.0, a + e.1));
    let s = limits::density_scale(
        length,
        area,
        params.cleanup.spacing,
        params.density.interior_edge,
    );
    let mut scaled = if s <= 1.0 { *params } else { params.scaled(s) };
    scaled.density.rim_rings &= limits::rings_fit(
        length,
        area,
        scaled.cleanup.spacing,
        scaled.density.interior_edge,
        crate::mesh::rim::RING_POINTS_PER_SAMPLE,
    );
    if s <= 1.0 {
        return scaled;
    }
    let largest = (0..extents.len())
        .max_by(|&a, &b| extents[a].1.total_cmp(&extents[b].1))
        .unwrap_or(0);
    if let Some(p) = sketch.parts.get(largest) {
        warnings.push(PartWarning {
            part: p.name.clone(),
            index: largest,
            message: format!(
                "the drawing is very large ({:.0} px² in all), so it was modelled at a coarser \
                 density: boundary samples every {:.3} px, interior edges of {:.3} px",
                area, scaled.cleanup.spacing, scaled.density.interior_edge
            ),
        });
    }
    scaled
}

/// Why the depth of a stitched mesh could not be solved.
#[derive(Debug, Clone, PartialEq)]
enum DepthFailure {
    Solve(SolveError),
    /// The solve returned depths far beyond what any part of this size can have (the system
    /// was nearly singular).
    Implausible(f64),
}

impl fmt::Display for DepthFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DepthFailure::Solve(e) => write!(f, "{e}"),
            DepthFailure::Implausible(z) => {
                write!(
                    f,
                    "the height-field solve gave an implausible depth ({z:.3e} px)"
                )
            }
        }
    }
}

/// The inflated depth of every vertex of the assembly (before the closed pairs are merged)
/// over a subset of its faces (all of them, or one connected component when a failure is
/// being traced). Depths of vertices outside the subset are 0.
fn solve_faces(
    a: &Assembly,
    faces: &[usize],
    inflation: &[f64],
    clock: &dyn Clock,
) -> Result<(Vec<f64>, InflateTimes), DepthFailure> {
    let n = a.positions.len();
    let mut local = vec![u32::MAX; n];
    let mut global = Vec::new();
    let mut tris = Vec::with_capacity(faces.len());
    let mut face_c = Vec::with_capacity(faces.len());
    for &f in faces {
        let t = a.faces[f].map(|v| {
            if local[v as usize] == u32::MAX {
                local[v as usize] = global.len() as u32;
                global.push(v);
            }
            local[v as usize]
        });
        tris.push(t);
        let surface = &a.surfaces[a.face_surface[f] as usize];
        let k = inflation[surface.part];
        let sign = if surface.side == Side::Front {
            1.0
        } else {
            -1.0
        };
        face_c.push(INFLATION_AMOUNT * k * k * sign);
    }
    let flat: Vec<DVec3> = global
        .iter()
        .map(|&v| a.positions[v as usize].extend(0.0))
        .collect();
    let fixed: Vec<bool> = global.iter().map(|&v| a.dirichlet[v as usize]).collect();
    let pairs: Vec<(u32, u32)> = a
        .closure_pairs
        .iter()
        .filter_map(|&(x, y)| {
            let (lx, ly) = (local[x as usize], local[y as usize]);
            (lx != u32::MAX && ly != u32::MAX).then_some((lx, ly))
        })
        .collect();
    let mut it = InflateTimes::default();
    let z_local = inflate_depth(&flat, &tris, &face_c, &fixed, &pairs, clock, &mut it)
        .map_err(DepthFailure::Solve)?;
    // A part of diameter D and inflation k is at most about k·D/√2 deep; allow ten times that.
    let (lo, hi) = crate::geometry::polygon::bounds(flat.iter().map(|p| p.truncate()));
    let k_max = inflation.iter().fold(0.0f64, |m, &k| m.max(k));
    let bound = 10.0 * k_max * (hi - lo).length().max(1.0);
    if let Some(&z) = z_local.iter().find(|z| z.is_nan() || z.abs() > bound) {
        return Err(DepthFailure::Implausible(z));
    }
    let mut z = vec![0.0; n];
    for (l, &g) in global.iter().enumerate() {
        z[g as usize] = z_local[l];
    }
    Ok((z, it))
}

/// The solve failed: finds the connected pieces that fail on their own and gives up, for
/// each, the one seam most likely to blame (the smallest child's) — the child is then
/// modelled unmerged, its closing segment as drawn contour — or, for a piece with no seam
/// left, the part itself. Each is told through `warn`. Always removes something, so the
/// caller's retry loop ends.
/// A failed solve, as [`give_up_failing`] needs it.
struct Failed<'a> {
    assembly: &'a Assembly,
    error: &'a DepthFailure,
    inflation: &'a [f64],
    names: &'a [&'a str],
}

fn give_up_failing(
    failed: &Failed,
    solve: DepthSolver,
    outlines: &mut [Option<Outline>],
    plan: &mut MergePlan,
    warn: &mut dyn FnMut(usize, String),
) {
    let (a, e, inflation) = (failed.assembly, failed.error, failed.inflation);
    let (count, label) = face_components(a.positions.len(), &a.faces);
    let mut pieces: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (f, &c) in label.iter().enumerate() {
        pieces[c as usize].push(f);
    }
    let mut failing: Vec<(Vec<usize>, DepthFailure)> = Vec::new();
    for faces in &pieces {
        if let Err(e) = solve(a, faces, inflation) {
            let mut parts: Vec<usize> = faces
                .iter()
                .map(|&f| a.surfaces[a.face_surface[f] as usize].part)
                .collect();
            parts.sort_unstable();
            parts.dedup();
            failing.push((parts, e));
        }
    }
    if failing.is_empty() {
        // Only the whole fails (it should not): treat every piece as failing.
        let parts: Vec<usize> = (0..outlines.len())
            .filter(|&p| outlines[p].is_some())
            .collect();
        failing.push((parts, e.clone()));
    }
    for (parts, e) in failing {
        let area = |p: usize| outlines[p].as_ref().map_or(0.0, |o| o.area());
        let culprit = plan
            .runs
            .iter()
            .enumerate()
            .filter(|(_, r)| parts.contains(&r.child))
            .min_by(|(_, x), (_, y)| area(x.child).total_cmp(&area(y.child)))
            .map(|(i, _)| i);
        match culprit {
            Some(r) => {
                let run = plan.runs.remove(r);
                warn(
                    run.child,
                    format!(
                        "its join to \"{}\" could not be inflated ({e}); it is modelled \
                         unmerged, its closing segment kept as drawn contour",
                        failed.names.get(run.host).unwrap_or(&"?")
                    ),
                );
            }
            None => {
                for p in parts {
                    if outlines[p].take().is_some() {
                        warn(
                            p,
                            format!("skipped: its surface could not be inflated ({e})"),
                        );
                    }
                }
                plan.lying_on
                    .retain(|l| outlines[l.part].is_some() && outlines[l.host].is_some());
            }
        }
    }
}

/// Merges each closed pair into its host lip vertex and assembles the model.
fn build_model(
    sketch: &Sketch,
    inflation: &[f64],
    outlines: &[Option<Outline>],
    plan: &MergePlan,
    a: Assembly,
    z: Vec<f64>,
) -> Model {
    let n = a.positions.len();
    // Merge each closed pair into its host lip vertex.
    let mut merged_away = vec![false; n];
    let mut target: Vec<u32> = (0..n as u32).collect();
    for &(from, into) in &a.closure_pairs {
        merged_away[from as usize] = true;
        target[from as usize] = into;
    }
    let mut merged_of = vec![u32::MAX; n];
    let mut m = 0u32;
    for v in (0..n).filter(|&v| !merged_away[v]) {
        merged_of[v] = m;
        m += 1;
    }
    for v in (0..n).filter(|&v| merged_away[v]) {
        merged_of[v] = merged_of[target[v] as usize];
    }
    let m = m as usize;
    let mut positions = vec![DVec3::ZERO; m];
    let mut vertex_part = vec![0u32; m];
    let mut vertex_role = vec![VertexRole::Interior; m];
    for v in (0..n).filter(|&v| !merged_away[v]) {
        let t = merged_of[v] as usize;
        positions[t] = a.positions[v].extend(z[v]);
        vertex_part[t] = a.vertex_part[v];
        vertex_role[t] = a.vertex_role[v];
    }
    let remap = |v: &u32| merged_of[*v as usize];
    let faces: Vec<[u32; 3]> = a.faces.iter().map(|f| f.map(|v| remap(&v))).collect();
    // Where fixed points crowd free ones the inflated surface can fold; eased in depth only.
    let mut movable = vec![false; m];
    for v in (0..n).filter(|&v| !merged_away[v]) {
        movable[merged_of[v] as usize] = !a.dirichlet[v];
    }
    crate::mesh::unfold::relieve_folds(&mut positions, &faces, &movable);
    let seams = a
        .seams
        .iter()
        .map(|s| Seam {
            child: s.child,
            host: s.host,
            side: s.side,
            vertices: s.vertices.iter().map(remap).collect(),
            closed: s.closed.iter().map(remap).collect(),
        })
        .collect();
    let parts = sketch
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| ModelPart {
            name: p.name.clone(),
            sketch_index: i,
            inflation: inflation[i],
            stiffness: stiffness_of(p.stiffness),
            breathing: p.breathing,
        })
        .collect();
    let mut model = Model {
        positions,
        faces,
        face_surface: a.face_surface,
        surfaces: a.surfaces,
        parts,
        vertex_part,
        vertex_role,
        seams,
        attachments: Vec::new(),
    };
    model.attachments = attachments(&model, outlines, plan);
    model
}

/// Anchors for closed parts lying on another part: each contour vertex of the part, located in
/// the host surface facing it (rest pose, exact point-in-triangle) — except where the vertex
/// lies over a part drawn between the two in depth. Why: there the part must stay in front of
/// (or behind) that middle part, which itself lies in front of (or behind) the host, so a
/// contour tied to the host's surface cannot be where the layering holds it; the settle
/// squeezed such parts flat and folded their rims (33 of 50 settled generated characters'
/// worst folds), or spiked a vertex 100–200 px. Unanchored, that stretch of contour follows
/// the layering over the middle part.
fn attachments(model: &Model, outlines: &[Option<Outline>], plan: &MergePlan) -> Vec<Attachment> {
    let xy: Vec<DVec2> = model.positions_2d();
    let mut out = Vec::new();
    for lo in &plan.lying_on {
        if outlines[lo.part].is_none() || outlines[lo.host].is_none() {
            continue;
        }
        let Some(surface) = model.surface_index(lo.host, lo.side) else {
            continue;
        };
        let host_faces: Vec<u32> = (0..model.faces.len() as u32)
            .filter(|&f| model.face_surface[f as usize] as usize == surface)
            .collect();
        let tris: Vec<[u32; 3]> = host_faces
            .iter()
            .map(|&f| model.faces[f as usize])
            .collect();
        let grid = TriangleGrid::build(&xy, &tris, 16.0);
        // Drawn order is index order (later in front).
        let between = (lo.part.min(lo.host) + 1)..lo.part.max(lo.host);
        let middle: Vec<&Outline> = between.filter_map(|q| outlines[q].as_ref()).collect();
        let mut anchors = Vec::new();
        for v in 0..model.positions.len() {
            if model.vertex_part[v] as usize != lo.part || !model.vertex_role[v].is_contour() {
                continue;
            }
            if middle.iter().any(|o| o.contains(xy[v])) {
                continue;
            }
            if let Some((t, w)) = grid.locate_all(xy[v], &xy, &tris, 1e-9).next() {
                anchors.push((v as u32, host_faces[t as usize], w));
            }
        }
        out.push(Attachment {
            part: lo.part,
            host: lo.host,
            host_side: lo.side,
            anchors,
        });
    }
    out
}

/// A part's stiffness as the solver uses it: within [`limits::STIFFNESS_RANGE`], 1 for a
/// value that is not a number.
pub fn stiffness_of(k: f64) -> f64 {
    let (lo, hi) = limits::STIFFNESS_RANGE;
    if k.is_nan() {
        1.0
    } else {
        k.clamp(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::NoClock;
    use crate::sketch::PartStroke;

    fn ellipse(c: DVec2, r: DVec2, n: usize) -> Vec<DVec2> {
        (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                c + DVec2::new(r.x * a.cos(), r.y * a.sin())
            })
            .collect()
    }

    /// A body with a leg drawn over it (the leg's closing segment is a seam into the body)
    /// and a ball on its own.
    fn body_leg_ball() -> Sketch {
        let mut leg = Vec::new();
        for i in 0..=40 {
            leg.push(DVec2::new(480.0, 380.0 + 5.0 * i as f64));
        }
        for i in 0..=40 {
            leg.push(DVec2::new(530.0, 580.0 - 5.0 * i as f64));
        }
        Sketch {
            canvas: DVec2::new(1000.0, 800.0),
            parts: vec![
                PartStroke::new(
                    "body",
                    ellipse(DVec2::new(500.0, 350.0), DVec2::new(150.0, 80.0), 200),
                ),
                PartStroke::new("leg", leg),
                PartStroke::new(
                    "ball",
                    ellipse(DVec2::new(850.0, 650.0), DVec2::new(40.0, 40.0), 60),
                ),
            ],
            pins: Vec::new(),
            loop_s: None,
            layer_keys: Vec::new(),
        }
    }

    fn has_part(a: &Assembly, faces: &[usize], part: usize) -> bool {
        faces
            .iter()
            .any(|&f| a.surfaces[a.face_surface[f] as usize].part == part)
    }

    #[test]
    fn a_join_the_solve_cannot_hold_is_modelled_unmerged_and_named() {
        let s = body_leg_ball();
        let clean = reconstruct(&s, &ReconstructParams::default(), &NoClock).unwrap();
        assert_eq!(clean.model.seams.len(), 1);
        // The leg's join fails (as a singular system would); the leg alone is fine.
        let solve = |a: &Assembly, faces: &[usize], k: &[f64]| {
            if has_part(a, faces, 1) && a.seams.iter().any(|s| s.child == 1) {
                return Err(DepthFailure::Solve(SolveError::NotPositiveDefinite));
            }
            solve_faces(a, faces, k, &NoClock)
        };
        let rec = reconstruct_with(&s, &ReconstructParams::default(), &NoClock, &solve).unwrap();
        assert!(rec.model.seams.is_empty());
        let topo = crate::mesh::topology::analyze(rec.model.vertex_count(), &rec.model.faces);
        assert!(topo.is_clean(), "{topo:?}");
        assert_eq!(topo.components, 3, "body, leg and ball each closed");
        assert_eq!(rec.warnings.len(), 1, "{:?}", rec.warnings);
        assert_eq!(
            (rec.warnings[0].index, rec.warnings[0].part.as_str()),
            (1, "leg")
        );
        assert!(
            rec.warnings[0].message.contains("unmerged"),
            "{:?}",
            rec.warnings
        );
        assert!(
            rec.warnings[0].message.contains("singular"),
            "{:?}",
            rec.warnings
        );
    }

    #[test]
    fn a_part_the_solve_cannot_hold_at_all_is_skipped_and_the_rest_modelled() {
        let s = body_leg_ball();
        let solve = |a: &Assembly, faces: &[usize], k: &[f64]| {
            if has_part(a, faces, 1) {
                return Err(DepthFailure::Solve(SolveError::NonFinite));
            }
            solve_faces(a, faces, k, &NoClock)
        };
        let rec = reconstruct_with(&s, &ReconstructParams::default(), &NoClock, &solve).unwrap();
        let parts: std::collections::BTreeSet<u32> =
            rec.model.vertex_part.iter().copied().collect();
        assert_eq!(parts.into_iter().collect::<Vec<_>>(), vec![0, 2]);
        let topo = crate::mesh::topology::analyze(rec.model.vertex_count(), &rec.model.faces);
        assert!(topo.is_clean() && topo.components == 2, "{topo:?}");
        let named: Vec<_> = rec
            .warnings
            .iter()
            .map(|w| (w.index, w.message.as_str()))
            .collect();
        assert_eq!(named.len(), 2, "{named:?}");
        assert!(named.iter().all(|(i, _)| *i == 1), "{named:?}");
        assert!(named[1].1.starts_with("skipped"), "{named:?}");
    }

    #[test]
    fn a_solve_that_never_succeeds_ends_with_a_message_not_a_loop() {
        let s = body_leg_ball();
        let solve = |_: &Assembly, _: &[usize], _: &[f64]| Err(DepthFailure::Implausible(1e30));
        match reconstruct_with(&s, &ReconstructParams::default(), &NoClock, &solve) {
            Err(ReconstructError::NothingToModel(w)) => {
                assert!(w.iter().any(|w| w.message.contains("implausible")), "{w:?}")
            }
            other => panic!(
                "expected NothingToModel, got {:?}",
                other.map(|r| r.warnings)
            ),
        }
    }
}
