//! The built model as the editor sees it: the rest mesh the workers built and its newest solved
//! positions, for picking what is under the pointer and for the renderer. Model space px.

use super::input::BuiltModel;
use crate::geometry::triangle_grid::barycentric;
use crate::sketch::Side;
use glam::{DMat4, DVec2, DVec3};

/// A surface point under the pointer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub face: u32,
    pub weights: [f64; 3],
    /// Its depth in the space it was picked in (px, into the screen).
    pub depth: f64,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelView {
    pub generation: u64,
    pub rest: Vec<DVec3>,
    pub faces: Vec<[u32; 3]>,
    pub face_part: Vec<u32>,
    pub face_side: Vec<Side>,
    pub part_names: Vec<String>,
    /// Newest solved xy and depth per vertex.
    pub xy: Vec<DVec2>,
    pub z: Vec<f64>,
    /// A depth solve has arrived since the build (the depth order is settled).
    pub settled: bool,
    /// Bumped whenever the positions change (the renderer uploads on change).
    pub revision: u64,
}

impl ModelView {
    /// The model from a build, checked: a face with an out-of-range vertex, or arrays whose
    /// lengths disagree, give `None` rather than a model that crashes a pick.
    pub fn from_built(b: &BuiltModel) -> Option<ModelView> {
        let n = b.positions.len() / 3;
        let faces: Vec<[u32; 3]> = b
            .indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        if b.positions.len() != 3 * n
            || b.indices.len() != 3 * faces.len()
            || b.face_part.len() != faces.len()
            || b.face_side.len() != faces.len()
            || faces.iter().flatten().any(|&v| v as usize >= n)
            || b.face_part.iter().any(|&p| p as usize >= b.parts.len())
            || b.positions.iter().any(|v| !v.is_finite())
        {
            return None;
        }
        let rest: Vec<DVec3> = b
            .positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .collect();
        Some(ModelView {
            generation: b.generation,
            xy: rest.iter().map(|p| p.truncate()).collect(),
            z: rest.iter().map(|p| p.z).collect(),
            rest,
            faces,
            face_part: b.face_part.clone(),
            face_side: b
                .face_side
                .iter()
                .map(|&s| if s == 0 { Side::Front } else { Side::Back })
                .collect(),
            part_names: b.parts.clone(),
            settled: false,
            revision: 1,
        })
    }

    pub fn vertex_count(&self) -> usize {
        self.rest.len()
    }

    /// Takes new xy (interleaved px); ignored when its length is not the model's. Non-finite
    /// values keep the vertex where it was.
    pub fn set_xy(&mut self, xy: &[f32]) -> bool {
        if xy.len() != 2 * self.xy.len() {
            return false;
        }
        for (p, c) in self.xy.iter_mut().zip(xy.chunks_exact(2)) {
            if c[0].is_finite() && c[1].is_finite() {
                *p = DVec2::new(c[0] as f64, c[1] as f64);
            }
        }
        self.revision += 1;
        true
    }

    pub fn set_z(&mut self, z: &[f32]) -> bool {
        if z.len() != self.z.len() {
            return false;
        }
        for (p, &v) in self.z.iter_mut().zip(z) {
            if v.is_finite() {
                *p = v as f64;
            }
        }
        self.settled = true;
        self.revision += 1;
        true
    }

    pub fn position(&self, v: u32) -> DVec3 {
        let i = v as usize;
        self.xy[i].extend(self.z[i])
    }

    /// The centre of the rest model's xy (what the view turns about).
    pub fn centre(&self) -> DVec2 {
        if self.rest.is_empty() {
            return DVec2::ZERO;
        }
        self.rest.iter().map(|p| p.truncate()).sum::<DVec2>() / self.rest.len() as f64
    }

    /// The other parts whose front view overlaps `part`'s on the current positions (model
    /// part indices, ascending): up to 400 of the part's vertices are tested against the other
    /// parts' triangles whose bounds meet the part's.
    pub fn parts_overlapping(&self, part: u32) -> Vec<u32> {
        let mut mine = vec![false; self.vertex_count()];
        for (f, &p) in self.faces.iter().zip(&self.face_part) {
            if p == part {
                for &v in f {
                    mine[v as usize] = true;
                }
            }
        }
        let own: Vec<DVec2> = (0..mine.len())
            .filter(|&v| mine[v])
            .map(|v| self.xy[v])
            .filter(|p| p.is_finite())
            .collect();
        let step = own.len().div_ceil(400).max(1);
        let samples: Vec<DVec2> = own.iter().step_by(step).copied().collect();
        let Some((lo, hi)) = samples.iter().fold(None, |b: Option<(DVec2, DVec2)>, &p| {
            Some(b.map_or((p, p), |(lo, hi)| (lo.min(p), hi.max(p))))
        }) else {
            return Vec::new();
        };
        let mut found = vec![false; self.part_names.len()];
        for (f, &q) in self.faces.iter().zip(&self.face_part) {
            if q == part || found.get(q as usize).is_none_or(|&x| x) {
                continue;
            }
            let [a, b, c] = f.map(|i| self.xy[i as usize]);
            let (flo, fhi) = (a.min(b).min(c), a.max(b).max(c));
            if fhi.x < lo.x || fhi.y < lo.y || flo.x > hi.x || flo.y > hi.y {
                continue;
            }
            let inside = samples.iter().any(|&p| {
                p.x >= flo.x
                    && p.y >= flo.y
                    && p.x <= fhi.x
                    && p.y <= fhi.y
                    && barycentric(p, a, b, c).is_some_and(|w| w.iter().all(|&x| x >= 0.0))
            });
            if inside {
                found[q as usize] = true;
            }
        }
        (0..found.len() as u32)
            .filter(|&q| found[q as usize])
            .collect()
    }

    /// The front-most (or back-most) surface under a canvas point in the front view, on the
    /// current positions.
    pub fn pick(&self, p: DVec2, back: bool) -> Option<Hit> {
        self.pick_with(p, back, |q| q)
    }

    /// The surface under a point of the turned view: the model is turned by `turned_from_model`
    /// before the test, so the triangle found is the one the user sees under the pointer.
    pub fn pick_in_view(&self, p: DVec2, back: bool, turned_from_model: DMat4) -> Option<Hit> {
        self.pick_with(p, back, |q| turned_from_model.transform_point3(q))
    }

    fn pick_with(&self, p: DVec2, back: bool, map: impl Fn(DVec3) -> DVec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (fi, f) in self.faces.iter().enumerate() {
            let [a, b, c] = f.map(|i| map(self.position(i)));
            let lo = a.min(b).min(c);
            let hi = a.max(b).max(c);
            if p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y {
                continue;
            }
            let Some(w) = barycentric(p, a.truncate(), b.truncate(), c.truncate()) else {
                continue;
            };
            if w.iter().any(|&x| x < 0.0) {
                continue;
            }
            let depth = w[0] * a.z + w[1] * b.z + w[2] * c.z;
            let better = best.is_none_or(|h| {
                if back {
                    depth > h.depth
                } else {
                    depth < h.depth
                }
            });
            if better {
                best = Some(Hit {
                    face: fi as u32,
                    weights: w,
                    depth,
                });
            }
        }
        best
    }

    /// The hit point on the rest model (canvas px): where a pin made there binds.
    pub fn rest_point(&self, h: &Hit) -> DVec2 {
        self.faces[h.face as usize]
            .iter()
            .zip(h.weights)
            .map(|(&v, w)| self.rest[v as usize].truncate() * w)
            .sum()
    }

    /// The hit point where the surface is now (canvas px).
    pub fn current_point(&self, h: &Hit) -> DVec2 {
        self.corners_now(h.face)
            .iter()
            .zip(h.weights)
            .map(|(&c, w)| c * w)
            .sum()
    }

    pub fn corners_now(&self, face: u32) -> [DVec2; 3] {
        self.faces[face as usize].map(|v| self.xy[v as usize])
    }

    pub fn part_of_face(&self, face: u32) -> Option<&str> {
        let p = *self.face_part.get(face as usize)? as usize;
        self.part_names.get(p).map(String::as_str)
    }

    pub fn side_of_face(&self, face: u32) -> Option<Side> {
        self.face_side.get(face as usize).copied()
    }

    /// The faces `keep` takes whose rest triangle holds `at` (canvas px): (face, its weights
    /// there, the rest depth there), for the lookups on the rest pose. `keep` is asked first, so
    /// the faces it drops cost no point test.
    fn rest_hits<'a>(
        &'a self,
        at: DVec2,
        keep: impl Fn(usize) -> bool + 'a,
    ) -> impl Iterator<Item = (usize, [f64; 3], f64)> + 'a {
        self.faces.iter().enumerate().filter_map(move |(f, face)| {
            if !keep(f) {
                return None;
            }
            let [a, b, c] = face.map(|v| self.rest[v as usize].truncate());
            let w = barycentric(at, a, b, c)?;
            if w.iter().any(|&x| x < -1e-9) {
                return None;
            }
            let z = face
                .iter()
                .zip(w)
                .map(|(&v, w)| self.rest[v as usize].z * w)
                .sum();
            Some((f, w, z))
        })
    }

    /// Of the triangles kept by `keep` that rested under `at` (canvas px), the front-most at rest
    /// for `side` front (the viewer's nearest), the back-most for back: (face, barycentric weights).
    fn outermost_rest_hit(
        &self,
        at: DVec2,
        side: Side,
        keep: impl Fn(usize) -> bool,
    ) -> Option<(usize, [f64; 3])> {
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        for (f, w, z) in self.rest_hits(at, keep) {
            let better = best.is_none_or(|(bz, _, _)| match side {
                Side::Front => z < bz,
                Side::Back => z > bz,
            });
            if better {
                best = Some((z, f, w));
            }
        }
        best.map(|(_, f, w)| (f, w))
    }

    /// The part a pin pressed at `at` (canvas px) on the settled model is bound to: the
    /// front-most surface there at rest (the back-most for a back pin), as the solver binds it.
    pub fn part_at_rest(&self, at: DVec2, side: Side) -> Option<&str> {
        let (f, _) = self.outermost_rest_hit(at, side, |_| true)?;
        self.part_names
            .get(self.face_part[f] as usize)
            .map(String::as_str)
    }

    /// The current depth (px) of the surface point of `part`'s `side` (any part if `None`) that
    /// rested at `at` (canvas px): where a pin made there is on the pose now.
    pub fn depth_at_rest_point(&self, at: DVec2, side: Side, part: Option<&str>) -> Option<f64> {
        let p = match part {
            Some(name) => Some(self.part_names.iter().position(|n| n == name)? as u32),
            None => None,
        };
        let keep = |f: usize| self.face_side[f] == side && p.is_none_or(|p| self.face_part[f] == p);
        let (f, w) = self.outermost_rest_hit(at, side, keep)?;
        Some(
            self.faces[f]
                .iter()
                .zip(w)
                .map(|(&v, w)| self.z[v as usize] * w)
                .sum(),
        )
    }

    /// Where the surface point of `part`'s `side` that rested at `near` (canvas px) is now — the
    /// point itself, interpolated in its rest triangle (the front-most such triangle for the front,
    /// the back-most for the back), or where no triangle of that side rested under it, the vertex
    /// that rested nearest: tests sample pixels on the posed model instead of assuming where it
    /// went, and check that a pin's point followed it exactly.
    pub fn surface_point_now(&self, part: &str, side: Side, near: DVec2) -> Option<DVec2> {
        let p = self.part_names.iter().position(|n| n == part)? as u32;
        let keep = |f: usize| self.face_side[f] == side && self.face_part[f] == p;
        if let Some((f, w)) = self.outermost_rest_hit(near, side, keep) {
            return Some(
                self.faces[f]
                    .iter()
                    .zip(w)
                    .map(|(&v, w)| self.xy[v as usize] * w)
                    .sum(),
            );
        }
        let mut best: Option<(u32, f64)> = None;
        for (f, face) in self.faces.iter().enumerate() {
            if self.face_part[f] != p || self.face_side[f] != side {
                continue;
            }
            for &v in face {
                let d = self.rest[v as usize].truncate().distance(near);
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((v, d));
                }
            }
        }
        best.map(|(v, _)| self.xy[v as usize])
    }
}
