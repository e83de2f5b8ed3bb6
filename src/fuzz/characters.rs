//! A seeded generator of plausible characters, drawn the way people draw them: a body, then
//! 2–12 parts attached to it or to each other — limbs (some bent, some thin), tails, small
//! slivers (beaks, ears, horns, noses: 10–40 px, strokes starting and ending inside their
//! host, some running back along their own closing segment), heads drawn open over a body,
//! closed parts overlapping others, eyes (with pupils) lying on a head — put in front of or
//! behind their hosts, with pen noise, uneven sampling, repeated points, overshoots and small
//! gaps where a closed stroke was meant.
//!
//! Canvas px (x right, y down) on a 1000 × 800 canvas; parts may reach past its edges.

use super::Rng;
use crate::geometry::polygon::{distance_to_boundary, point_in_polygon, signed_area};
use crate::sketch::{PartStroke, Sketch};
use glam::DVec2;
use std::f64::consts::{PI, TAU};

/// A generated character.
#[derive(Debug, Clone)]
pub struct Character {
    pub sketch: Sketch,
    /// Index (in `sketch.parts`) of the body, which every model must contain.
    pub body: usize,
}

/// A part as generated: its stroke and the region it bounds (closed polygon), for hosting
/// others.
struct Shape {
    name: String,
    stroke: Vec<DVec2>,
    region: Vec<DVec2>,
    /// Whether other parts may be attached to it (too small or thin ones host nothing).
    hosts: bool,
    inflation: f64,
}

fn rot(v: DVec2, a: f64) -> DVec2 {
    let (s, c) = a.sin_cos();
    DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// A closed wobbly ellipse: `n` points from angle `a0`, either way round.
fn blob(rng: &mut Rng, c: DVec2, r: DVec2, n: usize) -> Vec<DVec2> {
    let turn = rng.range(0.0, PI);
    let harmonics: Vec<(f64, f64, f64)> = (2..=4)
        .map(|k| (k as f64, rng.range(0.0, 0.1), rng.range(0.0, TAU)))
        .collect();
    let a0 = rng.range(0.0, TAU);
    let dir = if rng.chance(0.5) { 1.0 } else { -1.0 };
    (0..n)
        .map(|i| {
            let a = a0 + dir * TAU * i as f64 / n as f64;
            let w: f64 = 1.0
                + harmonics
                    .iter()
                    .map(|&(k, amp, ph)| amp * (k * a + ph).cos())
                    .sum::<f64>();
            c + rot(DVec2::new(r.x * a.cos(), r.y * a.sin()) * w, turn)
        })
        .collect()
}

/// A random boundary point of a region with its outward unit normal.
fn boundary_site(rng: &mut Rng, region: &[DVec2]) -> (DVec2, DVec2) {
    let n = region.len();
    let k = rng.int(0, n - 1);
    let t = region[(k + 1) % n] - region[(k + n - 1) % n];
    let mut normal = DVec2::new(t.y, -t.x).normalize_or_zero();
    if signed_area(region) < 0.0 {
        normal = -normal;
    }
    (region[k], normal)
}

/// A random point inside `region` at least `clearance` px from its boundary.
fn inner_point(rng: &mut Rng, region: &[DVec2], clearance: f64) -> Option<DVec2> {
    let (lo, hi) = crate::geometry::polygon::bounds(region.iter().copied());
    for _ in 0..40 {
        let p = DVec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y));
        if point_in_polygon(p, region) && distance_to_boundary(p, region) > clearance {
            return Some(p);
        }
    }
    None
}

/// An elongated part growing out of `site` (outward normal `normal`): a centre line, bent
/// once or not, with a half-width from `w0` at the root to `w1` at the tip, closed by a round
/// (or pointed) cap. The stroke starts and ends `inset` px inside the host.
struct Limb {
    length: f64,
    w0: f64,
    w1: f64,
    bend: f64,
    wiggle: f64,
    inset: f64,
    pointed: bool,
}

fn limb_stroke(rng: &mut Rng, site: DVec2, normal: DVec2, l: &Limb) -> Vec<DVec2> {
    let d0 = rot(normal, rng.range(-0.7, 0.7));
    let root = site - normal * l.inset;
    let steps = ((l.length + l.inset) / 2.0).ceil().max(6.0) as usize;
    let mut centre = Vec::with_capacity(steps + 1);
    let mut dirs = Vec::with_capacity(steps + 1);
    let mut p = root;
    let wiggle_phase = rng.range(0.0, TAU);
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let a = l.bend * ((t - 0.5) * 8.0).clamp(0.0, 1.0)
            + l.wiggle * (t * 3.0 * TAU + wiggle_phase).sin();
        let d = rot(d0, a);
        centre.push(p);
        dirs.push(d);
        p += d * (l.length + l.inset) / steps as f64;
    }
    let half = |t: f64| 0.5 * (l.w0 + (l.w1 - l.w0) * t);
    let mut left = Vec::new();
    let mut right = Vec::new();
    for (i, (&c, &d)) in centre.iter().zip(&dirs).enumerate() {
        let t = i as f64 / steps as f64;
        let perp = DVec2::new(-d.y, d.x);
        left.push(c + perp * half(t));
        right.push(c - perp * half(t));
    }
    let tip = *centre.last().unwrap_or(&root);
    let d = *dirs.last().unwrap_or(&d0);
    let hw = half(1.0);
    let mut stroke = left;
    if l.pointed {
        stroke.push(tip + d * hw.max(1.0) * 2.0);
    } else {
        let perp = DVec2::new(-d.y, d.x);
        let cap = ((PI * hw) / 2.0).ceil().max(3.0) as usize;
        for k in 1..cap {
            let a = PI * k as f64 / cap as f64;
            stroke.push(tip + perp * (hw * a.cos()) + d * (hw * a.sin()));
        }
    }
    stroke.extend(right.into_iter().rev());
    stroke
}

/// The part of a closed blob outside `host`, as an open stroke whose closing segment crosses
/// the host (a head drawn over a body, its lower arc left out).
fn open_over(host: &[DVec2], closed: &[DVec2]) -> Option<Vec<DVec2>> {
    let n = closed.len();
    let outside: Vec<bool> = closed.iter().map(|&p| !point_in_polygon(p, host)).collect();
    let first_in = outside.iter().position(|o| !o)?;
    // Longest run of outside points, walking round from an inside point.
    let (mut best, mut run) = ((0, 0), None::<usize>);
    for k in 1..=n {
        let i = (first_in + k) % n;
        match (outside[i], run) {
            (true, None) => run = Some(k),
            (false, Some(s)) => {
                if k - s > best.1 - best.0 {
                    best = (s, k);
                }
                run = None;
            }
            _ => {}
        }
    }
    if best.1 - best.0 < 6 {
        return None;
    }
    // One inside point at each end, so the stroke starts and ends over the host.
    Some(
        (best.0 - 1..=best.1)
            .map(|k| closed[(first_in + k) % n])
            .collect(),
    )
}

/// Pen input: resampled at an uneven speed, jittered, some points repeated, sometimes
/// snapped to whole pixels.
fn as_drawn(rng: &mut Rng, stroke: &[DVec2], closed: bool) -> Vec<DVec2> {
    let jitter = if rng.chance(0.3) {
        0.0
    } else {
        rng.range(0.0, 0.4)
    };
    let snap = rng.chance(0.3);
    let mut pts = stroke.to_vec();
    if closed {
        match rng.int(0, 5) {
            // Overshoot past the start.
            0 => {
                let k = (pts.len() as f64 * rng.range(0.02, 0.12)) as usize;
                let extra: Vec<DVec2> = pts[..k.min(pts.len())].to_vec();
                pts.extend(
                    extra
                        .iter()
                        .map(|&p| p + DVec2::new(rng.normal(1.0), rng.normal(1.0))),
                );
            }
            // Stop a little short (a small gap).
            1 => {
                let k = rng.int(0, 2).min(pts.len().saturating_sub(4));
                pts.truncate(pts.len() - k);
            }
            _ => {}
        }
    }
    let mut out = Vec::with_capacity(pts.len());
    let mut speed = rng.range(0.5, 4.0);
    let mut carry = 0.0;
    for w in pts.windows(2) {
        let len = w[0].distance(w[1]);
        let mut t = carry;
        while t < len {
            let q = w[0].lerp(w[1], if len > 0.0 { t / len } else { 0.0 });
            out.push(q + DVec2::new(rng.normal(jitter), rng.normal(jitter)));
            if rng.chance(0.02) {
                let last = out[out.len() - 1];
                out.push(last);
            }
            speed = (speed + rng.normal(0.3)).clamp(0.3, 8.0);
            t += speed;
        }
        carry = t - len;
    }
    if let Some(&last) = pts.last() {
        out.push(last);
    }
    if snap {
        for p in &mut out {
            *p = p.round();
        }
    }
    out
}

/// The character for `seed`.
pub fn character(seed: u64) -> Character {
    let mut rng = Rng::new(seed);
    let centre = DVec2::new(rng.range(350.0, 650.0), rng.range(300.0, 500.0));
    let radii = DVec2::new(rng.range(70.0, 220.0), rng.range(60.0, 170.0));
    let n = rng.int(80, 300);
    let body = blob(&mut rng, centre, radii, n);
    let mut shapes = vec![Shape {
        name: "body".into(),
        stroke: body.clone(),
        region: body,
        hosts: true,
        inflation: 1.0,
    }];
    let mut order: Vec<usize> = vec![0];
    let mut closed: Vec<bool> = vec![true];
    let count = rng.int(2, 12);
    for k in 0..count {
        let hostable: Vec<usize> = (0..shapes.len()).filter(|&i| shapes[i].hosts).collect();
        // The body hosts most parts; chains grow from the others.
        let host = if rng.chance(0.55) {
            0
        } else {
            hostable[rng.int(0, hostable.len() - 1)]
        };
        let region = shapes[host].region.clone();
        let (site, normal) = boundary_site(&mut rng, &region);
        let kind = rng.int(0, 99);
        let (name, stroke, is_closed, hosts) = match kind {
            // Limbs, some bent.
            0..=29 => {
                let w = rng.range(14.0, 60.0);
                let l = Limb {
                    length: rng.range(30.0, 250.0),
                    w0: w,
                    w1: w * rng.range(0.6, 1.1),
                    bend: if rng.chance(0.4) {
                        rng.range(-0.8, 0.8)
                    } else {
                        0.0
                    },
                    wiggle: 0.0,
                    inset: rng.range(3.0, 25.0),
                    pointed: false,
                };
                ("limb", limb_stroke(&mut rng, site, normal, &l), false, true)
            }
            // Thin parts (6–10 px wide).
            30..=39 => {
                let w = rng.range(6.0, 10.0);
                let l = Limb {
                    length: rng.range(20.0, 150.0),
                    w0: w,
                    w1: w,
                    bend: rng.range(-0.5, 0.5),
                    wiggle: 0.0,
                    inset: rng.range(2.0, 10.0),
                    pointed: false,
                };
                (
                    "thin",
                    limb_stroke(&mut rng, site, normal, &l),
                    false,
                    false,
                )
            }
            // Tails: long, wavy, tapering.
            40..=47 => {
                let w = rng.range(8.0, 40.0);
                let l = Limb {
                    length: rng.range(60.0, 300.0),
                    w0: w,
                    w1: w * rng.range(0.1, 0.5),
                    bend: rng.range(-0.6, 0.6),
                    wiggle: rng.range(0.0, 0.25),
                    inset: rng.range(3.0, 20.0),
                    pointed: rng.chance(0.5),
                };
                (
                    "tail",
                    limb_stroke(&mut rng, site, normal, &l),
                    false,
                    false,
                )
            }
            // Slivers: beaks, ears, horns, noses.
            48..=67 => {
                let w = rng.range(4.0, 20.0);
                let l = Limb {
                    length: rng.range(10.0, 40.0),
                    w0: w,
                    w1: w * rng.range(0.0, 0.5),
                    bend: rng.range(-0.4, 0.4),
                    wiggle: 0.0,
                    inset: rng.range(2.0, 10.0),
                    pointed: rng.chance(0.7),
                };
                let mut s = limb_stroke(&mut rng, site, normal, &l);
                if rng.chance(0.25) && s.len() > 2 {
                    // The stroke starts on its own closing segment and runs along it first.
                    let (a, b) = (s[0], s[s.len() - 1]);
                    s.insert(0, a.lerp(b, rng.range(0.2, 0.9)));
                }
                ("sliver", s, false, false)
            }
            // Eyes on a head or body, some with a pupil added below.
            68..=81 => {
                let r = rng.range(3.0, 15.0);
                match inner_point(&mut rng, &region, r + 3.0) {
                    Some(c) => {
                        let (ry, n) = (r * rng.range(0.7, 1.3), rng.int(12, 40));
                        let e = blob(&mut rng, c, DVec2::new(r, ry), n);
                        ("eye", e, true, true)
                    }
                    None => continue,
                }
            }
            // Heads drawn open over their host.
            82..=91 => {
                let r = rng.range(25.0, 90.0);
                let c = site + normal * r * rng.range(0.3, 0.9);
                let (ry, n) = (r * rng.range(0.8, 1.2), rng.int(40, 160));
                let b = blob(&mut rng, c, DVec2::new(r, ry), n);
                match open_over(&region, &b) {
                    Some(s) => ("head", s, false, true),
                    None => ("blob", b, true, true),
                }
            }
            // Closed parts overlapping others.
            _ => {
                let r = rng.range(15.0, 80.0);
                let c = site + normal * r * rng.range(-0.5, 0.8);
                let (ry, n) = (r * rng.range(0.6, 1.4), rng.int(20, 120));
                let b = blob(&mut rng, c, DVec2::new(r, ry), n);
                ("blob", b, true, true)
            }
        };
        let mut region = stroke.clone();
        if region.len() < 3 || signed_area(&region).abs() < 1.0 {
            region = vec![site, site + DVec2::X, site + DVec2::Y];
        }
        let i = shapes.len();
        shapes.push(Shape {
            name: format!("{name}-{k}"),
            stroke,
            region,
            hosts,
            inflation: if rng.chance(0.1) {
                rng.range(0.4, 2.5)
            } else {
                1.0
            },
        });
        closed.push(is_closed);
        let at = order.iter().position(|&o| o == host).unwrap_or(0);
        let place = if name == "eye" {
            at + 1 // on its host
        } else {
            match rng.int(0, 9) {
                0..=4 => order.len(),
                5..=6 => at,
                7 => 0,
                _ => at + 1,
            }
        };
        order.insert(place.min(order.len()), i);
    }
    let mut parts = Vec::with_capacity(order.len());
    let mut body = 0;
    for (pos, &i) in order.iter().enumerate() {
        if i == 0 {
            body = pos;
        }
        let s = &shapes[i];
        let mut p = PartStroke::new(s.name.clone(), as_drawn(&mut rng, &s.stroke, closed[i]));
        p.inflation = s.inflation;
        parts.push(p);
    }
    Character {
        sketch: Sketch {
            canvas: DVec2::new(1000.0, 800.0),
            parts,
            pins: Vec::new(),
            loop_s: None,
            layer_keys: Vec::new(),
        },
        body,
    }
}
