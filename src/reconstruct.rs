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
use crate::mesh::triangulate::Density;
use crate::mesh::{Attachment, Model, ModelPart, Seam, VertexRole};
use crate::sketch::cleanup::{clean_stroke, CleanupParams, Outline};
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
    /// The height field could not be solved.
    Solve(SolveError),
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
pub fn reconstruct(
    sketch: &Sketch,
    params: &ReconstructParams,
    clock: &dyn Clock,
) -> Result<Reconstruction, ReconstructError> {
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

    let mut outlines: Vec<Option<Outline>> = Vec::with_capacity(sketch.parts.len());
    for (i, part) in sketch.parts.iter().enumerate() {
        let ok_inflation = part.inflation.is_finite() && part.inflation > 0.0;
        if !ok_inflation {
            warn(
                &mut warnings,
                i,
                format!("its inflation {} is not a positive number", part.inflation),
            );
            outlines.push(None);
            continue;
        }
        match clean_stroke(&part.points, &params.cleanup) {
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
    let mut plan = classify(&mut outlines, &params.merge);
    for (i, n) in plan.notes.drain(..) {
        warn(&mut warnings, i, n);
    }
    times.cleanup = timer.lap();

    let assembly = loop {
        if outlines.iter().all(|o| o.is_none()) {
            return Err(ReconstructError::NothingToModel(warnings));
        }
        match assemble(&outlines, &plan.runs, &params.density, clock) {
            Ok(a) => break a,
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
            }
        }
    };
    let assemble_ms = timer.lap();
    times.triangulation = assembly.triangulation_ms.min(assemble_ms);
    times.stitching = assemble_ms - times.triangulation;

    let model = inflate(sketch, &outlines, &plan, assembly, &mut timer, &mut times)?;
    Ok(Reconstruction {
        model,
        warnings,
        times,
    })
}

fn inflate(
    sketch: &Sketch,
    outlines: &[Option<Outline>],
    plan: &MergePlan,
    a: Assembly,
    timer: &mut Timer,
    times: &mut PhaseTimes,
) -> Result<Model, ReconstructError> {
    let n = a.positions.len();
    let flat: Vec<DVec3> = a.positions.iter().map(|p| p.extend(0.0)).collect();
    let face_c: Vec<f64> = a
        .face_surface
        .iter()
        .map(|&s| {
            let surface = &a.surfaces[s as usize];
            let k = sketch.parts[surface.part].inflation;
            let sign = if surface.side == Side::Front {
                1.0
            } else {
                -1.0
            };
            INFLATION_AMOUNT * k * k * sign
        })
        .collect();
    let mut it = InflateTimes::default();
    let z = inflate_depth(
        &flat,
        &a.faces,
        &face_c,
        &a.dirichlet,
        &a.closure_pairs,
        timer.clock,
        &mut it,
    )
    .map_err(ReconstructError::Solve)?;
    times.laplacian = it.laplacian;
    times.factorisation = it.factorisation;
    times.solve = it.solve;
    timer.lap();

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
            inflation: p.inflation,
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
    times.seam_closing = it.seam_closing + timer.lap();
    Ok(model)
}

/// Anchors for closed parts lying on another part: each contour vertex of the part, located in
/// the host surface facing it (rest pose, exact point-in-triangle).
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
        let mut anchors = Vec::new();
        for v in 0..model.positions.len() {
            if model.vertex_part[v] as usize != lo.part
                || model.vertex_role[v] != VertexRole::Contour
            {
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
