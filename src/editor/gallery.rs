//! The example gallery: a few characters, each with looping motions already recorded, so one
//! opens playing. They are built here, procedurally (like the first-load example), so the page
//! parses nothing: it asks for the list and for "open example N".
//!
//! Space: canvas px on the 1000 × 800 drawing area (x right, y down). Motions are pin targets
//! in canvas px at 60 samples per second; every one is a whole number of periods of smooth
//! periodic functions over its samples, so the sample after the last is the first (a closed
//! loop with no seam).

use super::example::{ellipse, example_sketch, round1};
use super::{Editor, Effect, Mode};
use crate::animation::{Key, Track};
use crate::formats::project::Project;
use crate::sketch::breathing::Breathing;
use crate::sketch::format::DEFAULT_CANVAS;
use crate::sketch::{PartStroke, PinSpec, Sketch};
use glam::DVec2;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// Samples in one loop (60 Hz): 1.2 s for most, set per example.
const SAMPLES_PER_SECOND: f64 = 60.0;

/// One entry of the gallery as the page lists it.
#[derive(Debug, Clone, Serialize)]
pub struct ExampleInfo {
    /// Stable key (the page's `data-example`).
    pub key: &'static str,
    pub title: &'static str,
    /// One line on what it shows.
    pub what: &'static str,
}

struct Example {
    info: ExampleInfo,
    build: fn() -> Sketch,
}

fn gallery() -> [Example; 8] {
    [
        Example {
            info: ExampleInfo {
                key: "walker",
                title: "Walking dog",
                what: "Four legs in a diagonal walk, the head nodding",
            },
            build: walker,
        },
        Example {
            info: ExampleInfo {
                key: "waver",
                title: "Waving monster",
                what: "Stands on two legs and waves one arm",
            },
            build: waver,
        },
        Example {
            info: ExampleInfo {
                key: "hopper",
                title: "Hopping bunny",
                what: "Hops in place, its ears lagging behind",
            },
            build: hopper,
        },
        Example {
            info: ExampleInfo {
                key: "fish",
                title: "Swimming fish",
                what: "A wave runs from head to tail",
            },
            build: fish,
        },
        Example {
            info: ExampleInfo {
                key: "bird",
                title: "Flapping bird",
                what: "Wings beat out of step, the body bobbing",
            },
            build: bird,
        },
        Example {
            info: ExampleInfo {
                key: "caterpillar",
                title: "Crawling caterpillar",
                what: "A hump runs from tail to head, played from keys",
            },
            build: caterpillar,
        },
        Example {
            info: ExampleInfo {
                key: "octopus",
                title: "Bobbing octopus",
                what: "Bobs and breathes, its arms riding along, two behind and two in front",
            },
            build: octopus,
        },
        Example {
            info: ExampleInfo {
                key: "dancer",
                title: "Dancing monster",
                what: "Sways its hips, stiff arms circling on the sway, its belly breathing",
            },
            build: dancer,
        },
    ]
}

/// The gallery's entries, in the order shown.
pub fn examples() -> Vec<ExampleInfo> {
    gallery().into_iter().map(|e| e.info).collect()
}

/// Example `index` as a project (titled), or `None` past the end.
pub fn example_project(index: usize) -> Option<Project> {
    let e = gallery().into_iter().nth(index)?;
    Some(Project {
        title: e.info.title.to_string(),
        ..Project::from_sketch((e.build)())
    })
}

/// A picture of example `index` for the gallery (SVG, `width × height` px), as the project
/// list draws stored projects.
pub fn example_thumbnail_svg(index: usize, width: u32, height: u32) -> Option<String> {
    let p = example_project(index)?;
    let mut e = Editor::new(super::Start::Empty);
    e.replace_project(p);
    Some(e.thumbnail_svg(width, height))
}

impl Editor {
    /// Opens gallery example `index` (host time `now_ms`) as a new piece of work: the work
    /// open now keeps its own entry among the stored projects, and undo takes the example
    /// back. It opens in Animate mode, playing.
    pub fn open_example(&mut self, index: usize, now_ms: f64) -> Vec<Effect> {
        if now_ms.is_finite() {
            self.now_ms = now_ms;
        }
        let Some(p) = example_project(index) else {
            self.fail(format!("There is no example {index} in the gallery."));
            return std::mem::take(&mut self.effects);
        };
        let title = p.title.clone();
        if self.viewer {
            // A shared animation being viewed is not the user's work: it is left, not kept
            // for undo (undo would make it an editable project of its own).
            self.viewer = false;
            self.replace_project(p);
            self.history.clear();
        } else {
            self.begin_edit(false);
            self.replace_project(p);
        }
        self.after_edit();
        self.start_fresh_entry();
        self.set_mode(Mode::Animate);
        self.motion.set_playing(true);
        self.message(
            format!("Opened the example \u{201c}{title}\u{201d}: it is a new project; undo (Ctrl+Z) goes back."),
            4000,
        );
        std::mem::take(&mut self.effects)
    }
}

// ------------------------------------------------------------------------- drawing helpers

/// An open U starting at `root`, `len` long along `dir` and `w` wide (to the right of `dir`
/// seen with y down), its round end away from the root: its closing segment lies across the
/// root, over the part it grows from, so the two are stitched there.
fn limb(root: DVec2, dir: DVec2, w: f64, len: f64) -> Vec<DVec2> {
    let d = dir.normalize_or(DVec2::Y);
    // Across the limb: d turned a quarter (y down: (−d.y, d.x) is to the right of d).
    let n = DVec2::new(-d.y, d.x);
    let mut pts = Vec::new();
    let steps = (len / 4.0).ceil().max(1.0) as usize;
    for i in 0..=steps {
        pts.push(root + d * (len * i as f64 / steps as f64));
    }
    let tip = root + d * len + n * (w / 2.0);
    for i in 1..10 {
        let a = PI - PI * i as f64 / 10.0;
        pts.push(tip + n * (w / 2.0 * a.cos()) + d * (w / 2.0 * a.sin()));
    }
    for i in (0..=steps).rev() {
        pts.push(root + n * w + d * (len * i as f64 / steps as f64));
    }
    pts.into_iter().map(round1).collect()
}

/// The middle of [`limb`]'s round end: where a pin grabs it.
fn tip(root: DVec2, dir: DVec2, w: f64, len: f64) -> DVec2 {
    let d = dir.normalize_or(DVec2::Y);
    round1(root + d * len + DVec2::new(-d.y, d.x) * (w / 2.0))
}

/// An open stroke round a circle leaving a gap of ±`gap_deg` about the direction `facing_deg`
/// (degrees, y down), where the circle is stitched to what it overlaps.
fn arc(c: DVec2, r: f64, facing_deg: f64, gap_deg: f64, n: usize) -> Vec<DVec2> {
    let f = facing_deg.to_radians();
    let a0 = f + gap_deg.to_radians();
    let a1 = f + TAU - gap_deg.to_radians();
    (0..=n)
        .map(|i| {
            let a = a0 + (a1 - a0) * i as f64 / n as f64;
            round1(c + DVec2::new(r * a.cos(), r * a.sin()))
        })
        .collect()
}

/// A pin held where it is bound (no motion), on `part`.
fn held(name: &str, part: &str, at: DVec2) -> PinSpec {
    PinSpec {
        name: Some(name.into()),
        part: Some(part.into()),
        ..PinSpec::at(at)
    }
}

/// A pin on `part` whose target loops through `offset(θ)` added to `at`, θ over [0, 2π) in
/// `samples` steps; `order` is its place in recording order (the smallest is the master).
fn moving(
    name: &str,
    part: &str,
    at: DVec2,
    samples: usize,
    order: u64,
    offset: impl Fn(f64) -> DVec2,
) -> PinSpec {
    let pts = (0..samples)
        .map(|i| round1(at + offset(i as f64 / samples as f64 * TAU)))
        .collect();
    PinSpec {
        motion: Some(Track::new(pts, order)),
        ..held(name, part, at)
    }
}

/// A pin on `part` played from `count` keys over a loop of `loop_s` s: key k is at
/// `at + offset(θ)` at θ = 2πk / count. With a `parent`, these are its own positions and the
/// parent's motion carries them.
fn keyed(
    name: &str,
    part: &str,
    at: DVec2,
    loop_s: f64,
    count: usize,
    parent: Option<usize>,
    offset: impl Fn(f64) -> DVec2,
) -> PinSpec {
    let keys = (0..count)
        .map(|k| {
            let f = k as f64 / count as f64;
            Key::new(f * loop_s, round1(at + offset(f * TAU)))
        })
        .collect();
    PinSpec {
        keys,
        parent,
        ..held(name, part, at)
    }
}

fn samples(seconds: f64) -> usize {
    (seconds * SAMPLES_PER_SECOND).round() as usize
}

// ------------------------------------------------------------------------- the examples

/// The first-load quadruped, walking: diagonal legs in step (a foot lifts while it swings
/// forward), the head nodding twice a stride.
fn walker() -> Sketch {
    let mut s = example_sketch();
    let n = samples(1.2);
    // A foot's path: forward and back by `a`, lifted by `b` on the forward swing (toward −x:
    // the dog faces left).
    let foot = |phase: f64| {
        move |t: f64| {
            let t = t + phase;
            DVec2::new(-22.0 * t.sin(), -14.0 * t.cos().max(0.0))
        }
    };
    s.pins = vec![
        held("body", "body", DVec2::new(500.0, 330.0)),
        moving(
            "frontFoot",
            "frontLeg",
            DVec2::new(430.0, 540.0),
            n,
            0,
            foot(0.0),
        ),
        moving(
            "backFoot",
            "backLeg",
            DVec2::new(605.0, 540.0),
            n,
            1,
            foot(PI),
        ),
        moving(
            "farFrontFoot",
            "farFrontLeg",
            DVec2::new(390.0, 528.0),
            n,
            2,
            foot(PI),
        ),
        moving(
            "farBackFoot",
            "farBackLeg",
            DVec2::new(560.0, 528.0),
            n,
            3,
            foot(0.0),
        ),
        moving("head", "head", DVec2::new(320.0, 270.0), n, 4, |t| {
            DVec2::new(0.0, 6.0 * (2.0 * t).sin())
        }),
    ];
    s
}

/// A round monster on two legs with two arms out: the right arm (on screen) waves over its
/// head, the left hangs and sways a little, the head sways with the wave.
fn waver() -> Sketch {
    let body = DVec2::new(500.0, 400.0);
    let n = samples(1.0);
    let down = DVec2::Y;
    let (left_leg, right_leg) = (DVec2::new(470.0, 455.0), DVec2::new(574.0, 455.0));
    let (left_arm, left_dir) = (DVec2::new(440.0, 370.0), DVec2::new(-1.0, 0.6));
    let (right_arm, right_dir) = (DVec2::new(565.0, 375.0), DVec2::new(1.0, -0.9));
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts: vec![
            PartStroke::new("leftLeg", limb(left_leg, down, 44.0, 150.0)),
            PartStroke::new("rightLeg", limb(right_leg, down, 44.0, 150.0)),
            PartStroke::new("body", ellipse(body, DVec2::new(115.0, 135.0), 96)),
            PartStroke::new("leftArm", limb(left_arm, left_dir, 38.0, 150.0)),
            PartStroke::new("rightArm", limb(right_arm, right_dir, 38.0, 160.0)),
            PartStroke::new("head", arc(DVec2::new(500.0, 225.0), 70.0, 90.0, 28.0, 80)),
        ],
        pins: vec![
            held("leftFoot", "leftLeg", tip(left_leg, down, 44.0, 150.0)),
            held("rightFoot", "rightLeg", tip(right_leg, down, 44.0, 150.0)),
            held("body", "body", body + DVec2::new(0.0, 40.0)),
            moving(
                "hand",
                "rightArm",
                tip(right_arm, right_dir, 38.0, 160.0),
                n,
                0,
                |t| DVec2::new(40.0 * t.sin(), 12.0 * (2.0 * t).cos() - 12.0),
            ),
            moving(
                "otherHand",
                "leftArm",
                tip(left_arm, left_dir, 38.0, 150.0),
                n,
                1,
                |t| DVec2::new(6.0 * t.cos(), 8.0 * t.sin()),
            ),
            moving("head", "head", DVec2::new(500.0, 215.0), n, 2, |t| {
                DVec2::new(8.0 * (t - 0.6).sin(), 3.0 * (2.0 * t).sin())
            }),
        ],
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

/// A bunny: a round body, a head with two long ears, two feet. It hops in place: the body
/// and head rise and fall (a bounce, |sin|), the feet leave the ground at the top, the ears
/// trail the head by a fraction of the hop.
fn hopper() -> Sketch {
    let n = samples(0.9);
    let hop = |lag: f64, h: f64| move |t: f64| DVec2::new(0.0, -h * ((t - lag) / 2.0).sin().abs());
    let (ear, ear_dir) = (DVec2::new(450.0, 285.0), DVec2::new(-0.3, -1.0));
    let (far_ear, far_dir) = (DVec2::new(520.0, 280.0), DVec2::new(0.35, -1.0));
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts: vec![
            PartStroke::new("farEar", limb(far_ear, far_dir, 36.0, 150.0)),
            PartStroke::new(
                "body",
                ellipse(DVec2::new(500.0, 470.0), DVec2::new(130.0, 110.0), 96),
            ),
            PartStroke::new(
                "leftFoot",
                ellipse(DVec2::new(430.0, 575.0), DVec2::new(58.0, 26.0), 48),
            ),
            PartStroke::new(
                "rightFoot",
                ellipse(DVec2::new(575.0, 575.0), DVec2::new(58.0, 26.0), 48),
            ),
            PartStroke::new("head", arc(DVec2::new(495.0, 320.0), 78.0, 90.0, 30.0, 84)),
            PartStroke::new("ear", limb(ear, ear_dir, 38.0, 160.0)),
        ],
        pins: vec![
            moving(
                "body",
                "body",
                DVec2::new(500.0, 480.0),
                n,
                0,
                hop(0.0, 60.0),
            ),
            moving(
                "head",
                "head",
                DVec2::new(495.0, 330.0),
                n,
                1,
                hop(0.15, 60.0),
            ),
            moving(
                "leftFoot",
                "leftFoot",
                DVec2::new(420.0, 578.0),
                n,
                2,
                hop(0.3, 50.0),
            ),
            moving(
                "rightFoot",
                "rightFoot",
                DVec2::new(585.0, 578.0),
                n,
                3,
                hop(0.3, 50.0),
            ),
            moving("earTip", "ear", tip(ear, ear_dir, 38.0, 160.0), n, 4, |t| {
                hop(0.8, 60.0)(t) + DVec2::new(-10.0 * (t - 0.8).cos(), 0.0)
            }),
            moving(
                "farEarTip",
                "farEar",
                tip(far_ear, far_dir, 36.0, 150.0),
                n,
                5,
                |t| hop(0.9, 60.0)(t) + DVec2::new(10.0 * (t - 0.9).cos(), 0.0),
            ),
        ],
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

/// A fish from the side: a long body, a tail fin and a top fin stitched on, a side fin in
/// front. A wave runs along it from head to tail, growing toward the tail.
fn fish() -> Sketch {
    let n = samples(1.5);
    // The body's own closing segment (between its last point and its first) goes at the
    // head, away from the tail: there it would lie inside the tail and be taken for a seam.
    let mut body = ellipse(DVec2::new(500.0, 400.0), DVec2::new(230.0, 90.0), 110);
    body.rotate_left(55);
    let wave = |lag: f64, a: f64| move |t: f64| DVec2::new(0.0, a * (t - lag).sin());
    let (fin, fin_dir) = (DVec2::new(430.0, 420.0), DVec2::new(0.8, 1.0));
    // The tail: an open stroke from inside the body's end out round the fin and back, so its
    // closing segment lies in the body and joins the two.
    let mut tail = vec![DVec2::new(690.0, 380.0)];
    tail.extend(
        (1..=12).map(|i| DVec2::new(690.0, 380.0).lerp(DVec2::new(805.0, 300.0), i as f64 / 12.0)),
    );
    tail.extend((1..=12).map(|i| {
        let a = -PI / 2.0 + PI * i as f64 / 12.0;
        DVec2::new(805.0 + 18.0 * a.cos(), 400.0 + 100.0 * a.sin())
    }));
    tail.extend(
        (1..=12).map(|i| DVec2::new(805.0, 500.0).lerp(DVec2::new(690.0, 420.0), i as f64 / 12.0)),
    );
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts: vec![
            PartStroke::new("tail", tail.into_iter().map(round1).collect()),
            PartStroke::new(
                "topFin",
                limb(DVec2::new(420.0, 330.0), DVec2::new(0.6, -1.0), 120.0, 70.0),
            ),
            PartStroke::new("body", body),
            PartStroke::new("sideFin", limb(fin, fin_dir, 40.0, 110.0)),
        ],
        pins: vec![
            moving(
                "head",
                "body",
                DVec2::new(320.0, 400.0),
                n,
                0,
                wave(0.0, 8.0),
            ),
            moving(
                "middle",
                "body",
                DVec2::new(560.0, 400.0),
                n,
                1,
                wave(1.0, 14.0),
            ),
            moving(
                "tail",
                "tail",
                DVec2::new(805.0, 400.0),
                n,
                2,
                wave(2.0, 34.0),
            ),
            moving(
                "fin",
                "sideFin",
                tip(fin, fin_dir, 40.0, 110.0),
                n,
                3,
                |t| wave(1.2, 14.0)(t) + DVec2::new(8.0 * (t - 1.2).cos(), 0.0),
            ),
        ],
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

/// A bird in flight, seen from the side: a body with a head, a beak and a tail stitched on, the
/// far wing behind the body and the near one in front, both stiff (4). The wings swing about
/// their roots (the far one a little after the near), the body rises as they come down.
fn bird() -> Sketch {
    let n = samples(1.0);
    let (near, near_dir) = (DVec2::new(470.0, 390.0), DVec2::new(-0.1, -1.0));
    let (far, far_dir) = (DVec2::new(520.0, 380.0), DVec2::new(0.2, -1.0));
    let (tail, tail_dir) = (DVec2::new(615.0, 405.0), DVec2::new(1.0, -0.3));
    let (near_tip, far_tip) = (
        tip(near, near_dir, 70.0, 180.0),
        tip(far, far_dir, 70.0, 170.0),
    );
    // A wing tip swung about the wing's root by `a` radians (clockwise on screen: down and out),
    // as an offset from where it is bound; stiff wings follow it whole rather than squashing.
    let swing = |root: DVec2, tip: DVec2, a: f64| {
        let v = tip - root;
        DVec2::from_angle(-a).rotate(v) - v
    };
    let stiff = |p: PartStroke| PartStroke {
        stiffness: 4.0,
        ..p
    };
    // The body's closing segment at its belly, clear of the tail (as the fish's).
    let mut body = ellipse(DVec2::new(500.0, 420.0), DVec2::new(150.0, 80.0), 100);
    body.rotate_left(25);
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts: vec![
            stiff(PartStroke::new("farWing", limb(far, far_dir, 70.0, 170.0))),
            PartStroke::new("body", body),
            PartStroke::new("tail", limb(tail, tail_dir, 40.0, 90.0)),
            PartStroke::new("head", arc(DVec2::new(370.0, 370.0), 55.0, 21.0, 30.0, 72)),
            PartStroke::new(
                "beak",
                limb(DVec2::new(330.0, 365.0), DVec2::new(-1.0, 0.15), 18.0, 45.0),
            ),
            stiff(PartStroke::new(
                "nearWing",
                limb(near, near_dir, 70.0, 180.0),
            )),
        ],
        pins: vec![
            moving("body", "body", DVec2::new(520.0, 450.0), n, 0, |t| {
                DVec2::new(0.0, -8.0 * t.sin())
            }),
            moving("nearWing", "nearWing", near_tip, n, 1, |t| {
                swing(near, near_tip, 0.55 * t.sin())
            }),
            moving("farWing", "farWing", far_tip, n, 2, |t| {
                swing(far, far_tip, 0.5 * ((t - 0.4).sin() + 0.4f64.sin()))
            }),
            moving("head", "head", DVec2::new(360.0, 375.0), n, 3, |t| {
                DVec2::new(0.0, -6.0 * (t - 0.5).sin() - 6.0 * 0.5f64.sin())
            }),
            moving("tail", "tail", tip(tail, tail_dir, 40.0, 90.0), n, 4, |t| {
                DVec2::new(0.0, 8.0 * (t - 1.0).sin() + 8.0 * 1.0f64.sin())
            }),
        ],
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

/// A caterpillar from the side, crawling left: six round segments, each drawn in front of the
/// one behind it (overlapping parts kept in depth order), a head in front of them all with one
/// antenna behind it and one in front. Nothing is recorded: every pin plays from keys (eight a
/// loop), a hump running from the tail to the head, each segment pulled forward as it lifts.
fn caterpillar() -> Sketch {
    const LOOP_S: f64 = 1.6;
    let y = 450.0;
    let xs = [680.0, 620.0, 560.0, 500.0, 440.0, 380.0];
    let head = DVec2::new(305.0, 430.0);
    let (near, near_dir) = (DVec2::new(290.0, 400.0), DVec2::new(-0.4, -1.0));
    let (far, far_dir) = (DVec2::new(320.0, 395.0), DVec2::new(0.1, -1.0));
    // Segment i's lift at θ: a squared half sine, a fraction of a loop after the segment behind.
    let hump = |i: usize, h: f64| {
        move |t: f64| {
            let s = (t - 0.9 * i as f64).sin().max(0.0);
            DVec2::new(-7.0 * s, -h * s * s)
        }
    };
    let mut parts: Vec<PartStroke> = xs
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            PartStroke::new(
                format!("segment{}", i + 1),
                ellipse(DVec2::new(x, y), DVec2::new(40.0, 40.0), 64),
            )
        })
        .collect();
    parts.push(PartStroke::new(
        "farAntenna",
        limb(far, far_dir, 16.0, 55.0),
    ));
    parts.push(PartStroke::new(
        "head",
        ellipse(head, DVec2::new(52.0, 50.0), 72),
    ));
    parts.push(PartStroke::new("antenna", limb(near, near_dir, 16.0, 55.0)));
    let mut pins: Vec<PinSpec> = xs
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let name = format!("segment{}", i + 1);
            keyed(
                &name,
                &name,
                DVec2::new(x, y - 8.0),
                LOOP_S,
                8,
                None,
                hump(i, 26.0),
            )
        })
        .collect();
    pins.push(keyed(
        "head",
        "head",
        head + DVec2::new(0.0, 5.0),
        LOOP_S,
        8,
        None,
        hump(6, 14.0),
    ));
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts,
        pins,
        loop_s: Some(LOOP_S),
        layer_keys: Vec::new(),
    }
}

/// An octopus from the front: a round head that breathes, two eyes on it, two arms drawn
/// behind it reaching out to the sides and two in front hanging down. The head bobs (a
/// recorded motion, the master); each arm tip rides on the head's pin (motion parenting) and
/// curls on its own from keys, out of step with the others.
fn octopus() -> Sketch {
    let n = samples(1.5);
    let loop_s = n as f64 / SAMPLES_PER_SECOND;
    let head = DVec2::new(500.0, 320.0);
    let w = 40.0;
    let arms = [
        (
            "farLeftArm",
            DVec2::new(420.0, 380.0),
            DVec2::new(-1.0, 0.5),
            170.0,
        ),
        (
            "farRightArm",
            DVec2::new(598.0, 344.0),
            DVec2::new(1.0, 0.5),
            170.0,
        ),
        (
            "leftArm",
            DVec2::new(470.0, 400.0),
            DVec2::new(-0.35, 1.0),
            170.0,
        ),
        (
            "rightArm",
            DVec2::new(568.0, 387.0),
            DVec2::new(0.35, 1.0),
            170.0,
        ),
    ];
    let arm = |k: usize| {
        let (name, root, dir, len) = arms[k];
        PartStroke::new(name, limb(root, dir, w, len))
    };
    let breathing = Breathing::new(0.12, 3).ok();
    let mut parts = vec![
        arm(0),
        arm(1),
        PartStroke {
            breathing,
            ..PartStroke::new("head", ellipse(head, DVec2::new(120.0, 130.0), 110))
        },
        PartStroke::new(
            "leftEye",
            ellipse(DVec2::new(455.0, 300.0), DVec2::new(18.0, 22.0), 40),
        ),
        PartStroke::new(
            "rightEye",
            ellipse(DVec2::new(545.0, 300.0), DVec2::new(18.0, 22.0), 40),
        ),
    ];
    parts.push(arm(2));
    parts.push(arm(3));
    let mut pins = vec![moving(
        "head",
        "head",
        head + DVec2::new(0.0, -60.0),
        n,
        0,
        |t| DVec2::new(6.0 * t.sin(), -18.0 * t.sin()),
    )];
    for (k, &(name, root, dir, len)) in arms.iter().enumerate() {
        let lag = 1.5 * k as f64;
        let side = if root.x < head.x { -1.0 } else { 1.0 };
        pins.push(keyed(
            &format!("{name}Tip"),
            name,
            tip(root, dir, w, len),
            loop_s,
            6,
            Some(0),
            move |t| {
                DVec2::new(
                    side * 16.0 * (t - lag).sin(),
                    12.0 * ((t - lag).cos() - lag.cos()),
                )
            },
        ));
    }
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts,
        pins,
        loop_s: None,
        layer_keys: Vec::new(),
    }
}

/// A monster dancing on the spot, seen from the front: legs drawn behind a round belly that
/// breathes, a head, two stiff arms (3) raised in a V in front. Its feet stay put while the hips
/// sway and dip (the master); the hands circle out of step and ride on the sway (motion
/// parenting), and the head nods from keys on top of it.
fn dancer() -> Sketch {
    let n = samples(1.6);
    let loop_s = n as f64 / SAMPLES_PER_SECOND;
    let down = DVec2::Y;
    let (left_leg, right_leg) = (DVec2::new(490.0, 470.0), DVec2::new(550.0, 470.0));
    let (left_arm, left_dir) = (DVec2::new(440.0, 345.0), DVec2::new(-1.0, -0.9));
    let (right_arm, right_dir) = (DVec2::new(537.3, 319.7), DVec2::new(1.0, -0.9));
    let stiff = |p: PartStroke| PartStroke {
        stiffness: 3.0,
        ..p
    };
    let body = DVec2::new(500.0, 390.0);
    let (left_hand, right_hand) = (
        tip(left_arm, left_dir, 34.0, 150.0),
        tip(right_arm, right_dir, 34.0, 150.0),
    );
    Sketch {
        canvas: DEFAULT_CANVAS,
        parts: vec![
            PartStroke::new("leftLeg", limb(left_leg, down, 40.0, 170.0)),
            PartStroke::new("rightLeg", limb(right_leg, down, 40.0, 170.0)),
            PartStroke {
                breathing: Breathing::new(0.1, 2).ok(),
                ..PartStroke::new("body", ellipse(body, DVec2::new(80.0, 115.0), 96))
            },
            PartStroke::new("head", arc(DVec2::new(500.0, 240.0), 60.0, 90.0, 28.0, 80)),
            stiff(PartStroke::new(
                "leftArm",
                limb(left_arm, left_dir, 34.0, 150.0),
            )),
            stiff(PartStroke::new(
                "rightArm",
                limb(right_arm, right_dir, 34.0, 150.0),
            )),
        ],
        pins: vec![
            held("leftFoot", "leftLeg", tip(left_leg, down, 40.0, 170.0)),
            held("rightFoot", "rightLeg", tip(right_leg, down, 40.0, 170.0)),
            moving("hips", "body", body + DVec2::new(0.0, 30.0), n, 0, |t| {
                DVec2::new(26.0 * t.sin(), 8.0 * (1.0 - (2.0 * t).cos()))
            }),
            PinSpec {
                parent: Some(2),
                ..moving("leftHand", "leftArm", left_hand, n, 1, |t| {
                    DVec2::new(14.0 * t.sin(), 16.0 * (t.cos() - 1.0))
                })
            },
            PinSpec {
                parent: Some(2),
                ..moving("rightHand", "rightArm", right_hand, n, 2, |t| {
                    DVec2::new(-14.0 * t.sin(), 16.0 * (1.0 - t.cos()))
                })
            },
            keyed(
                "head",
                "head",
                DVec2::new(500.0, 230.0),
                loop_s,
                8,
                Some(2),
                |t| DVec2::new(0.0, 7.0 * (2.0 * t).sin()),
            ),
        ],
        loop_s: None,
        layer_keys: Vec::new(),
    }
}
