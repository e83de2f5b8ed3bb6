//! Jiggle in the solver: each jiggling part lags and overshoots its host as a damped spring
//! (see [`crate::sketch::jiggle`] for the field and what its numbers mean).
//!
//! The spring is driven by the part's **anchor**: the mean xy displacement (from rest) of the
//! vertices where it joins its host — its seam runs, or the anchors of a part lying on another
//! — or, for a part with no host, of all its vertices. Its state `x` (a 2D offset, model px)
//! follows the anchor's displacement `h` by `x'' = −ω² (x − h) − 2ζω x'`, integrated **exactly**
//! over each frame for an `h` moving linearly between frames (so any frame step is stable and
//! the page, whose frames fall where they may, and the bake, at fixed steps, follow the same
//! curve). The lag `x − h` is added to the xy of the part's vertices, weighted by a smoothstep of
//! the rest distance from the anchor (0 at the seam, 1 at the part's farthest point), and to the
//! parts carried by it (with the weight where they sit, clamped to 1), so nothing tears where a
//! jiggling head carries an ear. A part carried by a jiggling part is driven by its anchor's
//! jiggled displacement: the ear lags the head's wobble too.
//!
//! The lag is a post-process on the xy half's result: the xy solver keeps iterating on its own
//! (unjiggled) positions, and the depth half and the layering constraints are given the jiggled
//! xy, so depth order holds on what is shown.
//!
//! Units: positions model px, times seconds of motion time (the bake) or of the page's clock.

use super::rest::RestModel;
use crate::sketch::jiggle::Jiggle;
use glam::DVec2;

/// The longest frame step integrated (s): a stall of the page's frames is not swung through.
pub const MAX_STEP_S: f64 = 0.25;
/// Below this lag (px) and relative speed (px/s) a spring is at rest.
const REST_PX: f64 = 0.01;
const REST_SPEED: f64 = 0.05;

/// One part's spring.
#[derive(Debug, Clone)]
struct Spring {
    /// ω (rad/s) and the damping coefficient 2ζω (1/s).
    omega: f64,
    damping: f64,
    /// The vertices whose mean displacement drives it.
    anchor: Vec<u32>,
    /// Springs earlier in the order whose lag moves this one's anchor, with their mean weight
    /// over it.
    inherited: Vec<(usize, f64)>,
    /// The vertices its lag moves, with their weights (0–1).
    moved: Vec<(u32, f64)>,
    /// State: position and velocity (px, px/s), the driver now and its speed.
    x: DVec2,
    v: DVec2,
    h: DVec2,
    s: DVec2,
}

impl Spring {
    /// The lag now (px): where the spring is less where its anchor is.
    fn lag(&self) -> DVec2 {
        self.x - self.h
    }

    /// Moves the driver to `h1` over `dt` seconds (linearly) and the spring with it, exactly.
    fn step(&mut self, h1: DVec2, dt: f64) {
        if dt.is_nan() || dt <= 0.0 {
            self.h = h1;
            return;
        }
        let (w, c) = (self.omega, self.damping);
        let s = (h1 - self.h) / dt;
        // Particular solution for a driver moving at speed s: x_p = h − c s / ω², v_p = s.
        let shift = c * s / (w * w);
        let y0 = self.x - (self.h - shift);
        let u0 = self.v - s;
        let (y1, u1) = homogeneous(y0, u0, w, c, dt);
        self.x = h1 - shift + y1;
        self.v = s + u1;
        self.h = h1;
        self.s = s;
    }
}

/// The free motion of `y'' + c y' + ω² y = 0` from (y0, y0') after `t` seconds, for any damping
/// up to critical (ζ = c / 2ω ≤ 1).
fn homogeneous(y0: DVec2, u0: DVec2, w: f64, c: f64, t: f64) -> (DVec2, DVec2) {
    let a = 0.5 * c; // ζω
    let wd = (w * w - a * a).max(0.0).sqrt();
    // cos(ωd t) and sin(ωd t)/ωd, the latter continuous down to critical damping (ωd → 0).
    let th = wd * t;
    let (cs, sn) = if th < 1e-4 {
        (1.0 - th * th / 2.0, t * (1.0 - th * th / 6.0))
    } else {
        (th.cos(), th.sin() / wd)
    };
    let e = (-a * t).exp();
    let y = e * ((cs + a * sn) * y0 + sn * u0);
    let u = e * (-(w * w) * sn * y0 + (cs - a * sn) * u0);
    (y, u)
}

/// Every jiggling part's spring, in an order where a part comes after the parts carrying it.
#[derive(Debug, Clone)]
pub struct Springs {
    springs: Vec<Spring>,
    /// Whether the springs have a state yet (the first frame puts them at rest on the driver).
    started: bool,
}

impl Springs {
    /// The springs of `rest`'s parts given each model part's jiggle (`jiggle[part]`, `None`:
    /// it does not jiggle); `None` when no part jiggles.
    pub fn new(rest: &RestModel, jiggle: &[Option<Jiggle>]) -> Option<Springs> {
        let m = &rest.model;
        let n = m.parts.len();
        if !jiggle.iter().take(n).any(|j| j.is_some()) {
            return None;
        }
        // The part carrying each part, and where it is carried.
        let mut host: Vec<Option<usize>> = vec![None; n];
        let mut anchor: Vec<Vec<u32>> = vec![Vec::new(); n];
        for s in &m.seams {
            if s.child < n && s.host < n && s.child != s.host {
                host[s.child].get_or_insert(s.host);
                anchor[s.child].extend(s.vertices.iter().chain(&s.closed));
            }
        }
        for a in &m.attachments {
            if a.part < n && a.host < n && a.part != a.host {
                host[a.part].get_or_insert(a.host);
                anchor[a.part].extend(a.anchors.iter().map(|&(v, _, _)| v));
            }
        }
        let vertex_count = m.vertex_count().min(rest.rest_xy.len());
        let owned = |p: usize| {
            (0..vertex_count as u32)
                .filter(move |&v| m.vertex_part.get(v as usize) == Some(&(p as u32)))
        };
        // Depth in the carrying tree (bounded: a loop of hosts stops at n).
        let depth = |p: usize| {
            let (mut d, mut q) = (0, p);
            while let Some(h) = host[q] {
                d += 1;
                q = h;
                if d >= n {
                    break;
                }
            }
            d
        };
        // Whether `q` is `p` or carried (through any number of parts) by it.
        let carried_by = |q: usize, p: usize| {
            let (mut r, mut k) = (q, 0);
            loop {
                if r == p {
                    return true;
                }
                match host[r] {
                    Some(h) if k < n => {
                        r = h;
                        k += 1;
                    }
                    _ => return false,
                }
            }
        };
        let mut order: Vec<usize> = (0..n).filter(|&p| jiggle[p].is_some()).collect();
        order.sort_by_key(|&p| depth(p));
        let mut springs: Vec<Spring> = Vec::with_capacity(order.len());
        let mut weight_of: Vec<Vec<f64>> = Vec::with_capacity(order.len());
        for &p in &order {
            let Some(j) = jiggle[p] else { continue };
            let own: Vec<u32> = owned(p).collect();
            let anchor_vs: Vec<u32> = if anchor[p].is_empty() {
                own.clone()
            } else {
                let mut a = anchor[p].clone();
                a.retain(|&v| (v as usize) < vertex_count);
                a.sort_unstable();
                a.dedup();
                a
            };
            if own.is_empty() || anchor_vs.is_empty() {
                continue;
            }
            let xy = &rest.rest_xy;
            // Distance from the anchor: to the nearest seam vertex, or from the centroid of a
            // part with no host.
            let centroid =
                anchor_vs.iter().map(|&v| xy[v as usize]).sum::<DVec2>() / anchor_vs.len() as f64;
            let hosted = !anchor[p].is_empty();
            let dist = |v: u32| {
                let q = xy[v as usize];
                if hosted {
                    anchor_vs
                        .iter()
                        .map(|&a| q.distance_squared(xy[a as usize]))
                        .fold(f64::INFINITY, f64::min)
                        .sqrt()
                } else {
                    q.distance(centroid)
                }
            };
            let reach = own.iter().map(|&v| dist(v)).fold(0.0, f64::max);
            if !(reach > 0.0 && reach.is_finite()) {
                continue;
            }
            let mut w = vec![0.0; vertex_count];
            let mut moved = Vec::new();
            for v in 0..vertex_count as u32 {
                let part = m.vertex_part[v as usize] as usize;
                if part < n && carried_by(part, p) {
                    let t = (dist(v) / reach).clamp(0.0, 1.0);
                    let k = t * t * (3.0 - 2.0 * t);
                    if k > 0.0 {
                        w[v as usize] = k;
                        moved.push((v, k));
                    }
                }
            }
            let inherited = weight_of
                .iter()
                .enumerate()
                .filter_map(|(i, wa)| {
                    let mean = anchor_vs.iter().map(|&v| wa[v as usize]).sum::<f64>()
                        / anchor_vs.len() as f64;
                    (mean > 0.0).then_some((i, mean))
                })
                .collect();
            weight_of.push(w);
            let omega = j.omega();
            springs.push(Spring {
                omega,
                damping: 2.0 * j.damping.clamp(0.0, 1.0) * omega,
                anchor: anchor_vs,
                inherited,
                moved,
                x: DVec2::ZERO,
                v: DVec2::ZERO,
                h: DVec2::ZERO,
                s: DVec2::ZERO,
            });
        }
        (!springs.is_empty()).then_some(Springs {
            springs,
            started: false,
        })
    }

    /// How many parts jiggle.
    pub fn len(&self) -> usize {
        self.springs.len()
    }

    /// Whether no part jiggles (never, for springs [`Springs::new`] made).
    pub fn is_empty(&self) -> bool {
        self.springs.is_empty()
    }

    /// Each spring's own driver at the solved (unjiggled) `xy`: its anchor's mean displacement
    /// from `rest_xy` (px).
    pub fn drivers(&self, rest_xy: &[DVec2], xy: &[DVec2]) -> Vec<DVec2> {
        self.springs
            .iter()
            .map(|s| {
                let sum: DVec2 = s
                    .anchor
                    .iter()
                    .filter_map(|&v| Some(*xy.get(v as usize)? - *rest_xy.get(v as usize)?))
                    .sum();
                sum / s.anchor.len().max(1) as f64
            })
            .collect()
    }

    /// Advances every spring by `dt_s` seconds to the drivers `own` (from
    /// [`Springs::drivers`]); a carried part's driver gains the lag of the parts carrying it.
    /// The first call puts each spring at rest on its driver. A step that is not a finite
    /// positive number moves the drivers only; one over [`MAX_STEP_S`] is cut to it.
    pub fn advance(&mut self, own: &[DVec2], dt_s: f64) {
        let dt = if dt_s.is_finite() {
            dt_s.clamp(0.0, MAX_STEP_S)
        } else {
            0.0
        };
        for i in 0..self.springs.len() {
            let base = own.get(i).copied().unwrap_or(DVec2::ZERO);
            let base = if base.is_finite() {
                base
            } else {
                self.springs[i].h
            };
            let h = self.springs[i]
                .inherited
                .iter()
                .fold(base, |h, &(a, w)| h + w * self.springs[a].lag());
            let s = &mut self.springs[i];
            if self.started {
                s.step(h, dt);
            } else {
                (s.x, s.v, s.h, s.s) = (h, DVec2::ZERO, h, DVec2::ZERO);
            }
        }
        self.started = true;
    }

    /// Adds each spring's lag to the vertices it moves.
    pub fn apply(&self, xy: &mut [DVec2]) {
        for s in &self.springs {
            let lag = s.lag();
            if !lag.is_finite() {
                continue;
            }
            for &(v, w) in &s.moved {
                if let Some(p) = xy.get_mut(v as usize) {
                    *p += w * lag;
                }
            }
        }
    }

    /// `xy` with the lags added.
    pub fn jiggled(&self, xy: &[DVec2]) -> Vec<DVec2> {
        let mut out = xy.to_vec();
        self.apply(&mut out);
        out
    }

    /// Each spring's lag now (px), in spring order.
    pub fn lags(&self) -> Vec<DVec2> {
        self.springs.iter().map(Spring::lag).collect()
    }

    /// Back to no state: the next [`Springs::advance`] starts at rest.
    pub fn reset(&mut self) {
        self.started = false;
        for s in &mut self.springs {
            (s.x, s.v, s.h, s.s) = (DVec2::ZERO, DVec2::ZERO, DVec2::ZERO, DVec2::ZERO);
        }
    }

    /// Whether every spring sits on its driver and moves with it (nothing left to swing).
    pub fn resting(&self) -> bool {
        self.springs
            .iter()
            .all(|s| s.lag().length() < REST_PX && (s.v - s.s).length() < REST_SPEED)
    }

    /// Puts the springs in the periodic state of a loop: `drivers[k]` are the springs' own
    /// drivers at evenly spaced frames `dt_s` apart over one whole loop (the last frame one step
    /// before the first comes round again). Runs laps until a lap's end state moves less than
    /// 1e-6 px (or a bounded number of laps), leaving the springs at the loop's last frame.
    /// Returns the laps run and the last lap's change (px).
    pub fn settle_loop(&mut self, drivers: &[Vec<DVec2>], dt_s: f64) -> (usize, f64) {
        if drivers.is_empty() {
            return (0, 0.0);
        }
        // Enough laps for the slowest decay to fall by 1e-6, bounded in total steps.
        let max_laps = (2_000_000 / drivers.len()).clamp(1, 4000);
        let mut change = f64::INFINITY;
        for lap in 1..=max_laps {
            let before: Vec<(DVec2, DVec2)> = self.springs.iter().map(|s| (s.x, s.v)).collect();
            for d in drivers {
                self.advance(d, dt_s);
            }
            change = self
                .springs
                .iter()
                .zip(&before)
                .map(|(s, &(x, v))| (s.x - x).length().max((s.v - v).length() * dt_s))
                .fold(0.0, f64::max);
            if lap > 1 && change < 1e-6 {
                return (lap, change);
            }
        }
        (max_laps, change)
    }
}

/// Each model part's jiggle, from the sketch the model was built from (by the parts' sketch
/// indices).
pub fn of_sketch(
    model: &crate::mesh::Model,
    sketch: &crate::sketch::Sketch,
) -> Vec<Option<Jiggle>> {
    model
        .parts
        .iter()
        .map(|p| sketch.parts.get(p.sketch_index).and_then(|s| s.jiggle))
        .collect()
}

/// The springs over a bake (see [`crate::bake`]): stepped once per frame at the bake's fixed
/// step, and — for a loop — put in their periodic state when the capture starts, from the
/// drivers of the pre-roll's last whole loop, so the exported loop closes however lightly damped
/// a spring is (one pre-roll loop alone would leave a slow wobble still dying out).
#[derive(Debug, Clone)]
pub struct BakedSprings {
    springs: Springs,
    /// Frames in one loop (0: not a loop, nothing to settle).
    loop_frames: usize,
    /// The newest `loop_frames` frames' own drivers, until settled.
    recorded: std::collections::VecDeque<Vec<DVec2>>,
    /// Laps and the last lap's change (px) of the settling, once done.
    pub settled: Option<(usize, f64)>,
}

impl BakedSprings {
    /// The springs of the jiggling parts of `sketch` on `rest` (its model built from it), for a
    /// loop of `loop_frames` frames (0 for a pose); `None` when no part jiggles.
    pub fn new(
        rest: &RestModel,
        sketch: &crate::sketch::Sketch,
        loop_frames: usize,
    ) -> Option<BakedSprings> {
        let springs = Springs::new(rest, &of_sketch(&rest.model, sketch))?;
        Some(BakedSprings {
            springs,
            loop_frames,
            recorded: Default::default(),
            settled: None,
        })
    }

    /// One frame `dt_s` after the last at the solved `xy`: the jiggled xy and the state after
    /// it (the caller keeps it once the frame is final). With `settle`, first puts the springs
    /// in the periodic state of the recorded loop (when a whole loop was recorded).
    pub fn frame(
        &self,
        rest_xy: &[DVec2],
        xy: &[DVec2],
        dt_s: f64,
        settle: bool,
    ) -> (Vec<DVec2>, BakedSprings) {
        let mut next = self.clone();
        let own = next.springs.drivers(rest_xy, xy);
        let whole = next.loop_frames > 0 && next.recorded.len() == next.loop_frames;
        if settle && whole && next.settled.is_none() {
            let loop_drivers: Vec<Vec<DVec2>> = std::mem::take(&mut next.recorded).into();
            next.settled = Some(next.springs.settle_loop(&loop_drivers, dt_s));
        }
        next.springs.advance(&own, dt_s);
        if next.settled.is_none() && next.loop_frames > 0 {
            next.recorded.push_back(own);
            while next.recorded.len() > next.loop_frames {
                next.recorded.pop_front();
            }
        }
        (next.springs.jiggled(xy), next)
    }

    /// The springs' state.
    pub fn springs(&self) -> &Springs {
        &self.springs
    }
}
