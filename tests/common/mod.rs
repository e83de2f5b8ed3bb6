//! Helpers shared by the integration tests: sketch builders, a tiny deterministic PRNG, mesh
//! property checks and a 1-px rasteriser for silhouettes and depth maps.
#![allow(dead_code)]

use glam::{DVec2, DVec3};
use monster_mash::clock::NoClock;
use monster_mash::mesh::topology::{analyze, face_components, signed_volume};
use monster_mash::mesh::Model;
use monster_mash::reconstruct::{reconstruct, ReconstructParams, Reconstruction};
use monster_mash::sketch::{format, PartStroke, Sketch};
use std::f64::consts::TAU;
use std::process::Command;

pub const QUADRUPED: &str = include_str!("../fixtures/quadruped.json");
pub const QUADRUPED_WALK: &str = include_str!("../fixtures/quadruped-walk.json");

pub fn quadruped() -> Sketch {
    format::parse(QUADRUPED).expect("fixture parses")
}

pub fn part(name: &str, points: Vec<DVec2>) -> PartStroke {
    PartStroke::new(name, points)
}

pub fn sketch(parts: Vec<PartStroke>) -> Sketch {
    Sketch {
        canvas: DVec2::new(1000.0, 800.0),
        parts,
        pins: Vec::new(),
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

/// A closed ellipse stroke, `n` points, drawn from angle `a0`.
pub fn ellipse(c: DVec2, r: DVec2, n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * TAU;
            c + DVec2::new(r.x * a.cos(), r.y * a.sin())
        })
        .collect()
}

/// An open U-shaped limb stroke hanging from `top` (its opening, width `w`) down to `depth`:
/// drawn from the top left, down, round the bottom, and up to the top right.
pub fn limb(top_left: DVec2, w: f64, depth: f64) -> Vec<DVec2> {
    let mut pts = Vec::new();
    let steps = (depth / 3.0) as usize;
    for i in 0..=steps {
        pts.push(top_left + DVec2::new(0.0, depth * i as f64 / steps as f64));
    }
    let c = top_left + DVec2::new(w / 2.0, depth);
    for i in 1..16 {
        let a = std::f64::consts::PI - std::f64::consts::PI * i as f64 / 16.0;
        pts.push(c + DVec2::new(w / 2.0 * a.cos(), w / 2.0 * a.sin()));
    }
    for i in (0..=steps).rev() {
        pts.push(top_left + DVec2::new(w, depth * i as f64 / steps as f64));
    }
    pts
}

pub fn model(s: &Sketch) -> Reconstruction {
    reconstruct(s, &ReconstructParams::default(), &NoClock).expect("sketch models")
}

/// Checks every component is closed, consistently oriented, edge- and vertex-manifold, with no
/// degenerate or non-finite triangle, and encloses positive volume.
pub fn assert_clean(m: &Model, what: &str) {
    assert!(
        m.positions.iter().all(|p| p.is_finite()),
        "{what}: non-finite vertex"
    );
    let topo = analyze(m.vertex_count(), &m.faces);
    assert!(topo.is_clean(), "{what}: not clean: {topo:?}");
    assert_eq!(
        topo.unreferenced_vertices, 0,
        "{what}: unreferenced vertices"
    );
    for f in &m.faces {
        let [a, b, c] = f.map(|i| m.positions[i as usize]);
        let area = 0.5 * (b - a).cross(c - a).length();
        assert!(area > 1e-6, "{what}: degenerate triangle {f:?} area {area}");
    }
    let (n, comp) = face_components(m.vertex_count(), &m.faces);
    for c in 0..n as u32 {
        let faces: Vec<[u32; 3]> = m
            .faces
            .iter()
            .zip(&comp)
            .filter(|(_, &k)| k == c)
            .map(|(f, _)| *f)
            .collect();
        let v = signed_volume(&m.positions, &faces);
        assert!(v > 0.0, "{what}: component {c} has volume {v}");
    }
}

/// A 1-px raster over [0, w) × [0, h) sampled at pixel centres.
pub struct Raster {
    pub w: usize,
    pub h: usize,
    pub origin: DVec2,
    /// Front-most depth per pixel (model space: smaller = nearer), +inf where empty.
    pub depth: Vec<f64>,
    /// The surface (index into `Model::surfaces`) seen at each pixel, or u32::MAX.
    pub surface: Vec<u32>,
}

impl Raster {
    pub fn new(origin: DVec2, w: usize, h: usize) -> Raster {
        Raster {
            w,
            h,
            origin,
            depth: vec![f64::INFINITY; w * h],
            surface: vec![u32::MAX; w * h],
        }
    }

    /// Front view of a model (orthographic along z, nearest wins).
    pub fn front_view(m: &Model, origin: DVec2, w: usize, h: usize) -> Raster {
        let mut r = Raster::new(origin, w, h);
        for (f, &s) in m.faces.iter().zip(&m.face_surface) {
            let p = f.map(|i| m.positions[i as usize]);
            r.triangle(p, s);
        }
        r
    }

    fn triangle(&mut self, p: [DVec3; 3], tag: u32) {
        let lo = p[0].min(p[1]).min(p[2]).truncate() - self.origin;
        let hi = p[0].max(p[1]).max(p[2]).truncate() - self.origin;
        let x0 = (lo.x - 0.5).floor().max(0.0) as usize;
        let y0 = (lo.y - 0.5).floor().max(0.0) as usize;
        let x1 = ((hi.x - 0.5).ceil().max(0.0) as usize).min(self.w.saturating_sub(1));
        let y1 = ((hi.y - 0.5).ceil().max(0.0) as usize).min(self.h.saturating_sub(1));
        let (a, b, c) = (p[0], p[1], p[2]);
        let d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if d.abs() < 1e-12 {
            return;
        }
        for y in y0..=y1 {
            for x in x0..=x1 {
                let q = self.origin + DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let w1 = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / d;
                let w2 = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / d;
                let w0 = 1.0 - w1 - w2;
                if w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9 {
                    continue;
                }
                let z = w0 * a.z + w1 * b.z + w2 * c.z;
                let i = y * self.w + x;
                if z < self.depth[i] {
                    self.depth[i] = z;
                    self.surface[i] = tag;
                }
            }
        }
    }

    pub fn covered(&self) -> Vec<bool> {
        self.depth.iter().map(|d| d.is_finite()).collect()
    }
}

/// Pixels inside the union of the sketch's drawn regions (each stroke closed, even–odd).
pub fn drawn_union(s: &Sketch, origin: DVec2, w: usize, h: usize) -> Vec<bool> {
    let mut out = vec![false; w * h];
    for p in &s.parts {
        for y in 0..h {
            for x in 0..w {
                let q = origin + DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                if !out[y * w + x]
                    && monster_mash::geometry::polygon::point_in_polygon(q, &p.points)
                {
                    out[y * w + x] = true;
                }
            }
        }
    }
    out
}

pub fn iou(a: &[bool], b: &[bool]) -> f64 {
    let inter = a.iter().zip(b).filter(|(x, y)| **x && **y).count() as f64;
    let union = a.iter().zip(b).filter(|(x, y)| **x || **y).count() as f64;
    if union == 0.0 {
        1.0
    } else {
        inter / union
    }
}

/// xorshift64*: deterministic randomness without a dependency.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `mm export` of `sketch` (interchange JSON) to a GLB at 15 fps and density 30, in a
/// directory of its own named after `name`: the GLB's path and the stats `mm` prints. Panics
/// when `mm` fails.
pub fn mm_export_glb(name: &str, sketch: &str) -> (std::path::PathBuf, serde_json::Value) {
    let dir = std::env::temp_dir().join(format!("mm-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join(format!("{name}.json"));
    std::fs::write(&input, sketch).unwrap();
    let out = dir.join(format!("{name}.glb"));
    let (code, stdout, stderr) = mm(&[
        "export",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--fps",
        "15",
        "--density",
        "30",
    ]);
    assert_eq!(code, 0, "{stderr}");
    (out, serde_json::from_str(stdout.trim()).unwrap())
}

/// The `mm` binary run with `args`: its exit code (-1 when killed), stdout and stderr.
pub fn mm(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mm"))
        .args(args)
        .output()
        .expect("mm runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
