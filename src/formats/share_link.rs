//! Share links: a whole animation (strokes in depth order, pins, their motions, the settings and
//! looks; no meshes, images only when asked and when they fit) in a URL fragment.
//!
//! Layers, outermost first: base64url without padding of `[version byte] ++ zlib(payload)`; the
//! payload is a compact binary of quantised, delta-coded integers in LEB128 varints (layout in
//! `docs/ARCHITECTURE.md`, "Projects, share links and reference projects"). zlib rather than
//! bare deflate for its Adler-32: a link damaged in transit is refused instead of decoding to a
//! different drawing. The version byte sits outside the compression so that a later encoding may
//! change everything behind it.
//!
//! Quantisation: points, pin positions and motion samples to 1/8 canvas px (error ≤ 1/16 px),
//! inflation, stiffness, breathing amplitude and jiggle to 1/1000, pen pressure to 1/255, tempo to 1/100 bpm; the view as 32-bit floats.
//! Decoding then re-encoding gives the same link.
//!
//! A link is data from a stranger. Decoding checks everything before using it: the length of the
//! text, the inflated size *while* inflating ([`MAX_INFLATED_BYTES`]: a decompression bomb stops
//! there), every count against what is left of the payload and against the limits below, every
//! value against its range, names against [`plain_text`], and that nothing follows the last
//! field. Every refusal is a [`ShareLinkError`] whose `Display` a user can read.

use super::bounded_inflate::{bounded_inflate, Framing, InflateError};
use super::plain_text::{self, TextProblem};
use super::project::{Image, Project, Rotations, Settings, View, RECORD_MODES};
use crate::animation::keys::{self, Key, MAX_KEYS, MAX_KEY_S};
use crate::animation::layer_keys::{self, LayerKey};
use crate::animation::metronome::BPM_RANGE;
use crate::animation::track::{MAX_ORDER, MAX_SAMPLES, SPEED_LOG2_RANGE};
use crate::animation::{played, Track, SAMPLE_RATE_HZ};
use crate::sketch::breathing::Breathing;
use crate::sketch::format::MIN_LOOP_S;
use crate::sketch::jiggle::Jiggle;
use crate::sketch::limits::STIFFNESS_RANGE;
use crate::sketch::{PartStroke, PinSpec, Side, Sketch};
use base64::Engine;
use glam::DVec2;
use std::collections::HashSet;
use std::fmt;

/// The encoding this build writes and the only one it reads.
pub const LINK_VERSION: u8 = 1;
/// Quanta per canvas px of every position.
pub const QUANTA_PER_PX: f64 = 8.0;
/// The payload may inflate to at most this (bytes).
pub const MAX_INFLATED_BYTES: usize = 4 << 20;
/// The longest fragment decoded (characters): the base64 of a maximal payload stored
/// uncompressed, with room for zlib's block headers.
pub const MAX_FRAGMENT_CHARS: usize = 6 << 20;
/// The longest link [`encode`] makes by default: what Chromium accepts in a URL. Messaging apps
/// may cut far shorter links; without images a drawing takes a few KB.
pub const DEFAULT_MAX_CHARS: usize = 2_000_000;
pub const MAX_PARTS: usize = 256;
/// Points of all parts together.
pub const MAX_POINTS: usize = 200_000;
pub const MAX_PINS: usize = 256;
/// Motion samples of all pins together (100 minutes at 60 Hz).
pub const MAX_TOTAL_SAMPLES: usize = 360_000;
pub const MAX_NAME_BYTES: usize = 256;
pub const MAX_TITLE_BYTES: usize = 1024;
/// The largest |coordinate| (canvas px).
pub const MAX_COORD_PX: f64 = 1_000_000.0;
/// The largest canvas side (px).
pub const MAX_CANVAS_PX: f64 = 100_000.0;
/// The largest |inflation| factor.
pub const MAX_INFLATION: f64 = 1000.0;
/// The largest view scale and |offset| (CSS px) and |angle| (radians) kept.
const MAX_VIEW_SCALE: f64 = 10_000.0;
const MAX_VIEW_OFFSET: f64 = 10_000_000.0;
const MAX_VIEW_ANGLE: f64 = 10_000.0;

const MAX_COORD_Q: i64 = (MAX_COORD_PX * QUANTA_PER_PX) as i64;

/// What [`ShareLinkError::TooMany`] counts when a payload is over [`MAX_INFLATED_BYTES`].
const DATA_BYTES: &str = "bytes of data";

const FLAG_TITLE: u8 = 1;
const FLAG_VIEW: u8 = 2;
const FLAG_TRACING: u8 = 4;
const FLAG_BACKGROUND: u8 = 8;
/// The loop's length for keys alone follows the title (a varint of 60 Hz samples).
const FLAG_LOOP: u8 = 16;
/// Layer keys follow the pins: count, then per key the front and behind parts' indices and
/// the start and end as 60 Hz sample counts.
const FLAG_LAYER_KEYS: u8 = 32;
/// Looks other than the defaults: a byte of `LOOK_*` bits follows the settings byte. Without
/// it the model is lit, untextured, and the tracing image is shown while drawing.
const FLAG_LOOKS: u8 = 64;
const PART_PRESSURES: u8 = 1;
/// The part's stiffness follows its flags (a varint of thousandths); without it, 1.
const PART_STIFFNESS: u8 = 2;
/// The part breathes: its amplitude (a varint of thousandths) and beats (a varint) follow the
/// stiffness; without it, the part does not breathe.
const PART_BREATHING: u8 = 4;
/// The part jiggles: its stiffness and damping (varints of thousandths) follow the breathing;
/// without it, the part does not jiggle.
const PART_JIGGLE: u8 = 8;
const PIN_NAME: u8 = 1;
const PIN_TO: u8 = 2;
const PIN_BACK: u8 = 4;
const PIN_MOTION: u8 = 8;
const PIN_PART_INDEX: u8 = 16;
const PIN_PART_NAME: u8 = 32;
/// Key poses follow: their count, then each key's time in 60 Hz samples and its position (a
/// curve from the pin's target).
const PIN_KEYS: u8 = 64;
/// The index of the pin's parent follows.
const PIN_PARENT: u8 = 128;
const SETTING_METRONOME: u8 = 1;
const SETTING_SHOW_PINS: u8 = 2;
const SETTING_FULL_ROTATIONS: u8 = 4;
const SETTING_MODE_SHIFT: u8 = 3;
/// The model is textured with the tracing image (it only shows when the link carries one).
const LOOK_TEXTURE: u8 = 1;
/// The model is not lit (its flat colour or texture).
const LOOK_UNLIT: u8 = 2;
/// The tracing image is hidden while drawing.
const LOOK_TEMPLATE_HIDDEN: u8 = 4;
const IMAGE_PNG: u8 = 1;
const IMAGE_JPEG: u8 = 2;

const BASE64: base64::engine::GeneralPurpose = base64::engine::GeneralPurpose::new(
    &base64::alphabet::URL_SAFE,
    base64::engine::GeneralPurposeConfig::new()
        .with_encode_padding(false)
        .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent),
);

/// Why a link was refused (decoding) or could not be made (encoding).
#[derive(Debug, Clone, PartialEq)]
pub enum ShareLinkError {
    Empty,
    TooLong {
        chars: usize,
        max: usize,
    },
    /// Not base64url.
    Base64(String),
    /// The version byte is 0: not a link of ours.
    NotALink,
    NewerVersion(u8),
    /// The compressed data: cut short, corrupt, a bomb, or followed by junk.
    Inflate(InflateError),
    /// The payload ends inside this field.
    Truncated(&'static str),
    TrailingBytes(usize),
    /// A value out of its range, or a flag this version does not know.
    Invalid(String),
    TooMany {
        what: &'static str,
        count: usize,
        max: usize,
    },
    Name {
        what: String,
        problem: TextProblem,
    },
    /// The project has a number that cannot be encoded (where).
    NonFinite(String),
}

impl fmt::Display for ShareLinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ShareLinkError as E;
        match self {
            E::Empty => write!(f, "the link holds no project"),
            E::TooLong { chars, max } => write!(
                f,
                "the link is {chars} characters long, more than the {max} a share link may be"
            ),
            E::Base64(m) => write!(f, "the link is damaged: {m}"),
            E::NotALink => write!(f, "this is not a Monster Mash share link"),
            E::NewerVersion(v) => write!(
                f,
                "the link was made by a newer version of Monster Mash (link version {v}; this \
                 version reads version {LINK_VERSION}): update the app to open it"
            ),
            E::Inflate(e @ InflateError::TooLarge(_)) => write!(f, "the link is refused: {e}"),
            E::Inflate(e) => write!(f, "the link is damaged or cut short: {e}"),
            E::Truncated(what) => {
                write!(f, "the link is damaged or cut short: it ends inside {what}")
            }
            E::TrailingBytes(n) => {
                write!(f, "the link is damaged: {n} stray bytes follow the project")
            }
            E::Invalid(m) => write!(f, "the link is damaged: {m}"),
            E::TooMany { what, count, max } => write!(
                f,
                "the link is refused: it holds {count} {what}, more than the {max} allowed"
            ),
            E::Name { what, problem } => write!(f, "the link is refused: the {what}: {problem}"),
            E::NonFinite(at) => write!(
                f,
                "the project cannot be shared: {at} is not a finite number"
            ),
        }
    }
}

impl std::error::Error for ShareLinkError {}

/// What to put in a link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShareOptions {
    /// Include the tracing and background images if the link stays within `max_chars`.
    pub include_images: bool,
    /// The longest fragment to make (characters; at most [`MAX_FRAGMENT_CHARS`]).
    pub max_chars: usize,
}

impl Default for ShareOptions {
    fn default() -> Self {
        ShareOptions {
            include_images: false,
            max_chars: DEFAULT_MAX_CHARS,
        }
    }
}

/// A link made by [`encode`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SharedLink {
    /// The URL fragment (base64url, without the `#`).
    pub fragment: String,
    /// Images asked for but left out because the link would have been too long
    /// (`"background image"`, `"tracing image"`).
    pub left_out: Vec<&'static str>,
}

/// Encodes `project` into a link fragment.
pub fn encode(project: &Project, options: ShareOptions) -> Result<SharedLink, ShareLinkError> {
    let max = options.max_chars.min(MAX_FRAGMENT_CHARS);
    let mut images = options.include_images;
    let mut left_out = Vec::new();
    let mut drop_background = false;
    loop {
        let with = Images {
            tracing: images,
            background: images && !drop_background,
        };
        let too_long = match payload(project, with) {
            Ok(p) => {
                let fragment = fragment_from_payload(&p);
                if fragment.len() <= max {
                    return Ok(SharedLink { fragment, left_out });
                }
                ShareLinkError::TooLong {
                    chars: fragment.len(),
                    max,
                }
            }
            Err(
                e @ ShareLinkError::TooMany {
                    what: DATA_BYTES, ..
                },
            ) => e,
            Err(e) => return Err(e),
        };
        let has = |i: &Option<Image>| i.is_some();
        if with.background && has(&project.background_image) {
            drop_background = true;
            left_out.push("background image");
        } else if with.tracing && has(&project.tracing_image) {
            images = false;
            left_out.push("tracing image");
        } else {
            return Err(too_long);
        }
    }
}

/// Decodes a link fragment (with or without its leading `#`) into a project, with notes on what
/// was mended (part names made unique).
pub fn decode(fragment: &str) -> Result<(Project, Vec<String>), ShareLinkError> {
    payload_from_fragment(fragment).and_then(|p| project_from_payload(&p))
}

/// The `LOOK_*` bits of the settings; 0 for the defaults (lit, untextured, tracing image shown).
fn looks(settings: &Settings) -> u8 {
    let mut bits = 0;
    if settings.texture {
        bits |= LOOK_TEXTURE;
    }
    if !settings.shading {
        bits |= LOOK_UNLIT;
    }
    if !settings.show_template {
        bits |= LOOK_TEMPLATE_HIDDEN;
    }
    bits
}

/// Which images go into a payload.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Images {
    pub tracing: bool,
    pub background: bool,
}

/// The outer layers: `base64url([LINK_VERSION] ++ zlib(payload))`. Public, with
/// [`payload`] and [`payload_from_fragment`], so tests can corrupt each layer.
pub fn fragment_from_payload(payload: &[u8]) -> String {
    let mut bytes = vec![LINK_VERSION];
    bytes.extend(miniz_oxide::deflate::compress_to_vec_zlib(payload, 10));
    BASE64.encode(bytes)
}

/// Undoes [`fragment_from_payload`], refusing oversized text, bad base64, other versions and
/// bad or oversized compressed data.
pub fn payload_from_fragment(fragment: &str) -> Result<Vec<u8>, ShareLinkError> {
    let text = fragment.strip_prefix('#').unwrap_or(fragment);
    if text.is_empty() {
        return Err(ShareLinkError::Empty);
    }
    if text.len() > MAX_FRAGMENT_CHARS {
        return Err(ShareLinkError::TooLong {
            chars: text.len(),
            max: MAX_FRAGMENT_CHARS,
        });
    }
    let bytes = BASE64.decode(text).map_err(|e| {
        ShareLinkError::Base64(match e {
            base64::DecodeError::InvalidByte(at, _) => {
                format!("character {} is not one a link can have", at + 1)
            }
            _ => "its length is not that of a share link".into(),
        })
    })?;
    match bytes.split_first() {
        None | Some((0, _)) => Err(ShareLinkError::NotALink),
        Some((&LINK_VERSION, rest)) => bounded_inflate(rest, Framing::Zlib, MAX_INFLATED_BYTES)
            .map_err(ShareLinkError::Inflate),
        Some((&v, _)) => Err(ShareLinkError::NewerVersion(v)),
    }
}

// ---------------------------------------------------------------------------------------------
// Writing

struct Writer(Vec<u8>);

impl Writer {
    fn varint(&mut self, mut v: u64) {
        while v >= 0x80 {
            self.0.push((v as u8) | 0x80);
            v >>= 7;
        }
        self.0.push(v as u8);
    }
    fn signed(&mut self, v: i64) {
        self.varint(((v << 1) ^ (v >> 63)) as u64);
    }
    fn text(&mut self, s: &str) {
        self.varint(s.len() as u64);
        self.0.extend_from_slice(s.as_bytes());
    }
    fn point(&mut self, q: [i64; 2]) {
        self.signed(q[0]);
        self.signed(q[1]);
    }
}

fn quantise(v: DVec2, at: impl Fn() -> String) -> Result<[i64; 2], ShareLinkError> {
    if !v.is_finite() {
        return Err(ShareLinkError::NonFinite(at()));
    }
    if v.x.abs() > MAX_COORD_PX || v.y.abs() > MAX_COORD_PX {
        return Err(ShareLinkError::Invalid(format!(
            "{} lies more than {MAX_COORD_PX} px from the origin",
            at()
        )));
    }
    Ok([
        (v.x * QUANTA_PER_PX).round() as i64,
        (v.y * QUANTA_PER_PX).round() as i64,
    ])
}

fn sub(a: [i64; 2], b: [i64; 2]) -> [i64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Writes a point sequence as its first point relative to `origin`, then each point's
/// difference from the straight-line prediction `2·p[i−1] − p[i−2]` (from `p[i−1]` for the
/// second): pointer strokes and 60 Hz motions move smoothly, so these residuals are small.
fn write_curve(w: &mut Writer, origin: [i64; 2], q: &[[i64; 2]]) {
    for (i, &p) in q.iter().enumerate() {
        let predicted = match i {
            0 => origin,
            1 => q[0],
            _ => sub([2 * q[i - 1][0], 2 * q[i - 1][1]], q[i - 2]),
        };
        w.point(sub(p, predicted));
    }
}

fn check_count(what: &'static str, count: usize, max: usize) -> Result<(), ShareLinkError> {
    if count > max {
        return Err(ShareLinkError::TooMany { what, count, max });
    }
    Ok(())
}

fn view_fits(v: &View) -> bool {
    v.non_finite().is_none()
        && v.scale > 0.0
        && v.scale <= MAX_VIEW_SCALE
        && v.ox.abs() <= MAX_VIEW_OFFSET
        && v.oy.abs() <= MAX_VIEW_OFFSET
        && v.yaw.abs() <= MAX_VIEW_ANGLE
        && v.pitch.abs() <= MAX_VIEW_ANGLE
}

fn image_code(image: &Image) -> u8 {
    match Image::sniff(&image.bytes) {
        Some("image/jpeg") => IMAGE_JPEG,
        _ => IMAGE_PNG,
    }
}

/// The binary payload of a link for `project` (before compression). Names are mended to plain
/// text ([`plain_text::mend`]), the tempo clamped to its range and a view out of range left out,
/// so every link made decodes; a number that is not finite or out of range, or more of anything
/// than a link may hold, is an error.
pub fn payload(project: &Project, images: Images) -> Result<Vec<u8>, ShareLinkError> {
    let s = &project.sketch;
    let mut w = Writer(Vec::with_capacity(1024));
    let tracing = project.tracing_image.as_ref().filter(|_| images.tracing);
    let background = project
        .background_image
        .as_ref()
        .filter(|_| images.background);
    let view = project.settings.view.filter(view_fits);
    let title = plain_text::mend(&project.title, MAX_TITLE_BYTES);
    let look = looks(&project.settings);
    let mut flags = 0;
    for (on, bit) in [
        (!title.is_empty(), FLAG_TITLE),
        (view.is_some(), FLAG_VIEW),
        (tracing.is_some(), FLAG_TRACING),
        (background.is_some(), FLAG_BACKGROUND),
        (s.loop_s.is_some(), FLAG_LOOP),
        (!s.layer_keys.is_empty(), FLAG_LAYER_KEYS),
        (look != 0, FLAG_LOOKS),
    ] {
        if on {
            flags |= bit;
        }
    }
    w.0.push(flags);
    if !s.canvas.is_finite() {
        return Err(ShareLinkError::NonFinite("the canvas size".into()));
    }
    if !(1.0..=MAX_CANVAS_PX).contains(&s.canvas.x) || !(1.0..=MAX_CANVAS_PX).contains(&s.canvas.y)
    {
        return Err(ShareLinkError::Invalid(format!(
            "the canvas is {} × {} px, outside 1 to {MAX_CANVAS_PX} px",
            s.canvas.x, s.canvas.y
        )));
    }
    w.varint((s.canvas.x * QUANTA_PER_PX).round() as u64);
    w.varint((s.canvas.y * QUANTA_PER_PX).round() as u64);
    if !title.is_empty() {
        w.text(&title);
    }
    if let Some(l) = s.loop_s {
        if !(l.is_finite() && (MIN_LOOP_S..=MAX_KEY_S).contains(&l)) {
            return Err(ShareLinkError::Invalid(format!(
                "the loop lasts {l} s, outside {MIN_LOOP_S:.3} to {MAX_KEY_S} s"
            )));
        }
        w.varint((l * SAMPLE_RATE_HZ).round() as u64);
    }
    let st = &project.settings;
    if !st.tempo_bpm.is_finite() {
        return Err(ShareLinkError::NonFinite("the tempo".into()));
    }
    w.varint((st.clamp_tempo(st.tempo_bpm) * 100.0).round() as u64);
    let mode = RECORD_MODES
        .iter()
        .position(|(m, _)| *m == st.record_mode)
        .unwrap_or(0) as u8;
    let mut bits = mode << SETTING_MODE_SHIFT;
    if st.metronome {
        bits |= SETTING_METRONOME;
    }
    if st.show_pins {
        bits |= SETTING_SHOW_PINS;
    }
    if st.rotations == Rotations::Full {
        bits |= SETTING_FULL_ROTATIONS;
    }
    w.0.push(bits);
    if look != 0 {
        w.0.push(look);
    }
    if let Some(v) = view {
        for x in [v.scale, v.ox, v.oy, v.yaw, v.pitch] {
            w.0.extend_from_slice(&(x as f32).to_le_bytes());
        }
    }

    check_count("parts", s.parts.len(), MAX_PARTS)?;
    let total: usize = s.parts.iter().map(|p| p.points.len()).sum();
    check_count("points", total, MAX_POINTS)?;
    w.varint(s.parts.len() as u64);
    for (i, p) in s.parts.iter().enumerate() {
        w.text(&plain_text::mend(&p.name, MAX_NAME_BYTES));
        if !p.inflation.is_finite() {
            return Err(ShareLinkError::NonFinite(format!(
                "the inflation of part {i}"
            )));
        }
        if p.inflation.abs() > MAX_INFLATION {
            return Err(ShareLinkError::Invalid(format!(
                "part {i}'s inflation {} is beyond ±{MAX_INFLATION}",
                p.inflation
            )));
        }
        w.signed((p.inflation * 1000.0).round() as i64);
        w.varint(p.points.len() as u64);
        let pressures = p
            .pressures
            .as_ref()
            .filter(|v| v.len() == p.points.len() && v.iter().all(|x| x.is_finite()));
        if !p.stiffness.is_finite() {
            return Err(ShareLinkError::NonFinite(format!(
                "the stiffness of part {i}"
            )));
        }
        let (lo, hi) = STIFFNESS_RANGE;
        let stiffness = (p.stiffness.clamp(lo, hi) * 1000.0).round() as u64;
        let mut part_flags = 0;
        if pressures.is_some() {
            part_flags |= PART_PRESSURES;
        }
        if stiffness != 1000 {
            part_flags |= PART_STIFFNESS;
        }
        let breathing = p
            .breathing
            .map(|b| ((b.amplitude * 1000.0).round() as u64, b.beats as u64))
            .filter(|&(a, _)| a > 0);
        if breathing.is_some() {
            part_flags |= PART_BREATHING;
        }
        let jiggle = p.jiggle.map(|j| {
            (
                (j.stiffness * 1000.0).round() as u64,
                (j.damping * 1000.0).round() as u64,
            )
        });
        if jiggle.is_some() {
            part_flags |= PART_JIGGLE;
        }
        w.0.push(part_flags);
        if stiffness != 1000 {
            w.varint(stiffness);
        }
        if let Some((amplitude, beats)) = breathing {
            w.varint(amplitude);
            w.varint(beats);
        }
        if let Some((stiffness, damping)) = jiggle {
            w.varint(stiffness);
            w.varint(damping);
        }
        let q = p
            .points
            .iter()
            .enumerate()
            .map(|(k, &v)| quantise(v, || format!("point {k} of part {i}")))
            .collect::<Result<Vec<_>, _>>()?;
        write_curve(&mut w, [0, 0], &q);
        for &x in pressures.into_iter().flatten() {
            w.0.push((x.clamp(0.0, 1.0) * 255.0).round() as u8);
        }
    }

    check_count("pins", s.pins.len(), MAX_PINS)?;
    let samples: usize = s
        .pins
        .iter()
        .filter_map(|p| p.motion.as_ref())
        .map(Track::len)
        .sum();
    check_count("motion samples", samples, MAX_TOTAL_SAMPLES)?;
    w.varint(s.pins.len() as u64);
    for (i, pin) in s.pins.iter().enumerate() {
        let part_index = pin
            .part
            .as_ref()
            .and_then(|n| s.parts.iter().position(|p| &p.name == n));
        let mut f = 0;
        for (on, bit) in [
            (pin.name.is_some(), PIN_NAME),
            (pin.to.is_some(), PIN_TO),
            (pin.side == Side::Back, PIN_BACK),
            (pin.motion.is_some(), PIN_MOTION),
            (part_index.is_some(), PIN_PART_INDEX),
            (pin.part.is_some() && part_index.is_none(), PIN_PART_NAME),
            (!pin.keys.is_empty(), PIN_KEYS),
            (pin.parent.is_some(), PIN_PARENT),
        ] {
            if on {
                f |= bit;
            }
        }
        w.0.push(f);
        if let Some(n) = &pin.name {
            w.text(&plain_text::mend(n, MAX_NAME_BYTES));
        }
        let at = quantise(pin.at, || format!("pin {i}"))?;
        w.point(at);
        let mut origin = at;
        if let Some(to) = pin.to {
            let to = quantise(to, || format!("the target of pin {i}"))?;
            w.point(sub(to, at));
            origin = to;
        }
        match (part_index, &pin.part) {
            (Some(k), _) => w.varint(k as u64),
            (None, Some(n)) => w.text(&plain_text::mend(n, MAX_NAME_BYTES)),
            (None, None) => {}
        }
        if let Some(m) = &pin.motion {
            m.validate().map_err(|e| {
                ShareLinkError::Invalid(format!("the motion of pin {i} cannot be shared: {e}"))
            })?;
            w.varint(m.len() as u64);
            w.varint(m.offset.rem_euclid(m.len() as i64) as u64);
            w.signed(m.speed_log2.into());
            w.varint(m.order);
            let q = m
                .samples
                .iter()
                .enumerate()
                .map(|(k, v)| {
                    quantise(DVec2::new(v[0], v[1]), || {
                        format!("sample {k} of pin {i}'s motion")
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            write_curve(&mut w, origin, &q);
        }
        if !pin.keys.is_empty() {
            keys::validate(&pin.keys).map_err(|e| {
                ShareLinkError::Invalid(format!("the keys of pin {i} cannot be shared: {e}"))
            })?;
            w.varint(pin.keys.len() as u64);
            for k in &pin.keys {
                w.varint((k.t * SAMPLE_RATE_HZ).round() as u64);
            }
            let q = pin
                .keys
                .iter()
                .enumerate()
                .map(|(k, key)| quantise(key.at(), || format!("key {k} of pin {i}")))
                .collect::<Result<Vec<_>, _>>()?;
            write_curve(&mut w, origin, &q);
        }
        if let Some(parent) = pin.parent {
            w.varint(parent as u64);
        }
    }
    if !s.layer_keys.is_empty() {
        let names: Vec<&str> = s.parts.iter().map(|p| p.name.as_str()).collect();
        layer_keys::validate(&s.layer_keys, &names).map_err(|e| {
            ShareLinkError::Invalid(format!("its depth-order keys cannot be shared: {e}"))
        })?;
        w.varint(s.layer_keys.len() as u64);
        let index = |name: &str| names.iter().position(|n| *n == name).unwrap_or(0) as u64;
        for k in &s.layer_keys {
            w.varint(index(&k.front));
            w.varint(index(&k.behind));
            w.varint((k.from * SAMPLE_RATE_HZ).round() as u64);
            w.varint((k.to * SAMPLE_RATE_HZ).round() as u64);
        }
    }
    for image in [tracing, background].into_iter().flatten() {
        w.0.push(image_code(image));
        w.varint(image.bytes.len() as u64);
        w.0.extend_from_slice(&image.bytes);
    }
    check_count(DATA_BYTES, w.0.len(), MAX_INFLATED_BYTES)?;
    Ok(w.0)
}

// ---------------------------------------------------------------------------------------------
// Reading

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

type Result2<T> = Result<T, ShareLinkError>;

impl<'a> Reader<'a> {
    fn left(&self) -> usize {
        self.bytes.len() - self.at
    }
    fn u8(&mut self, what: &'static str) -> Result2<u8> {
        let b = *self
            .bytes
            .get(self.at)
            .ok_or(ShareLinkError::Truncated(what))?;
        self.at += 1;
        Ok(b)
    }
    fn varint(&mut self, what: &'static str) -> Result2<u64> {
        let mut v = 0u64;
        for shift in (0..64).step_by(7) {
            let b = self.u8(what)?;
            let bits = u64::from(b & 0x7F);
            if shift == 63 && bits > 1 {
                break;
            }
            v |= bits << shift;
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err(ShareLinkError::Invalid(format!(
            "{what} is too large a number"
        )))
    }
    fn signed(&mut self, what: &'static str) -> Result2<i64> {
        let v = self.varint(what)?;
        Ok((v >> 1) as i64 ^ -((v & 1) as i64))
    }
    /// A count of things each taking at least `min_bytes`, no more than `max`.
    fn count(&mut self, what: &'static str, max: usize, min_bytes: usize) -> Result2<usize> {
        let n = self.varint(what)?;
        if n > max as u64 {
            return Err(ShareLinkError::TooMany {
                what,
                count: usize::try_from(n).unwrap_or(usize::MAX),
                max,
            });
        }
        let n = n as usize;
        if n.saturating_mul(min_bytes) > self.left() {
            return Err(ShareLinkError::Truncated(what));
        }
        Ok(n)
    }
    fn take(&mut self, n: usize, what: &'static str) -> Result2<&'a [u8]> {
        let s = self
            .bytes
            .get(self.at..self.at.saturating_add(n))
            .ok_or(ShareLinkError::Truncated(what))?;
        self.at += n;
        Ok(s)
    }
    fn text(
        &mut self,
        what: &'static str,
        max: usize,
        name: impl Fn() -> String,
    ) -> Result2<String> {
        let n = self.varint(what)?;
        if n > max as u64 {
            return Err(ShareLinkError::Name {
                what: name(),
                problem: TextProblem::TooLong {
                    bytes: usize::try_from(n).unwrap_or(usize::MAX),
                    max,
                },
            });
        }
        let raw = self.take(n as usize, what)?;
        let s = std::str::from_utf8(raw)
            .map_err(|_| ShareLinkError::Invalid(format!("the {} is not UTF-8 text", name())))?;
        plain_text::check(s, max).map_err(|problem| ShareLinkError::Name {
            what: name(),
            problem,
        })?;
        Ok(s.to_string())
    }
    fn f32(&mut self, what: &'static str) -> Result2<f64> {
        let b = self.take(4, what)?;
        Ok(f32::from_le_bytes([b[0], b[1], b[2], b[3]]).into())
    }
    fn point(&mut self, what: &'static str) -> Result2<[i64; 2]> {
        Ok([self.signed(what)?, self.signed(what)?])
    }
}

fn in_range(q: [i64; 2], what: impl Fn() -> String) -> Result2<[i64; 2]> {
    if q[0].abs() > MAX_COORD_Q || q[1].abs() > MAX_COORD_Q {
        return Err(ShareLinkError::Invalid(format!(
            "{} lies more than {MAX_COORD_PX} px from the origin",
            what()
        )));
    }
    Ok(q)
}

fn add(a: [i64; 2], b: [i64; 2], what: &impl Fn() -> String) -> Result2<[i64; 2]> {
    match (a[0].checked_add(b[0]), a[1].checked_add(b[1])) {
        (Some(x), Some(y)) => in_range([x, y], what),
        _ => in_range([i64::MAX, i64::MAX], what),
    }
}

fn px(q: [i64; 2]) -> DVec2 {
    DVec2::new(q[0] as f64, q[1] as f64) / QUANTA_PER_PX
}

/// Reads what [`write_curve`] wrote: `n` points.
fn read_curve(
    r: &mut Reader,
    origin: [i64; 2],
    n: usize,
    what: &'static str,
    name: impl Fn() -> String,
) -> Result2<Vec<[i64; 2]>> {
    let mut q: Vec<[i64; 2]> = Vec::with_capacity(n);
    for i in 0..n {
        let residual = r.point(what)?;
        let predicted = match i {
            0 => origin,
            1 => q[0],
            _ => {
                let (a, b) = (q[i - 1], q[i - 2]);
                [2 * a[0] - b[0], 2 * a[1] - b[1]]
            }
        };
        q.push(add(predicted, residual, &name)?);
    }
    Ok(q)
}

fn image(r: &mut Reader, what: &'static str) -> Result2<Image> {
    let code = r.u8(what)?;
    let n = r.count(what, MAX_INFLATED_BYTES, 1)?;
    let bytes = r.take(n, what)?;
    let mime = match code {
        IMAGE_PNG => "image/png",
        IMAGE_JPEG => "image/jpeg",
        c => {
            return Err(ShareLinkError::Invalid(format!(
                "the {what} has unknown type {c}"
            )))
        }
    };
    Image::with_mime(mime, bytes).map_err(|e| ShareLinkError::Invalid(format!("the {what}: {e}")))
}

/// Reads a payload (see [`payload`]).
pub fn project_from_payload(bytes: &[u8]) -> Result<(Project, Vec<String>), ShareLinkError> {
    let mut r = Reader { bytes, at: 0 };
    let mut notes = Vec::new();
    let flags = r.u8("the header")?;
    if flags
        & !(FLAG_TITLE
            | FLAG_VIEW
            | FLAG_TRACING
            | FLAG_BACKGROUND
            | FLAG_LOOP
            | FLAG_LAYER_KEYS
            | FLAG_LOOKS)
        != 0
    {
        return Err(ShareLinkError::Invalid(format!(
            "unknown header flags {flags:#04x}"
        )));
    }
    let mut canvas = [0.0; 2];
    for c in &mut canvas {
        let q = r.varint("the canvas size")?;
        *c = q as f64 / QUANTA_PER_PX;
        if !(1.0..=MAX_CANVAS_PX).contains(c) {
            return Err(ShareLinkError::Invalid(format!(
                "a canvas side of {c} px is outside 1 to {MAX_CANVAS_PX} px"
            )));
        }
    }
    let title = if flags & FLAG_TITLE != 0 {
        r.text("the title", MAX_TITLE_BYTES, || "title".into())?
    } else {
        String::new()
    };
    let loop_s = if flags & FLAG_LOOP != 0 {
        let l = r.varint("the loop")? as f64 / SAMPLE_RATE_HZ;
        if !(MIN_LOOP_S..=MAX_KEY_S).contains(&l) {
            return Err(ShareLinkError::Invalid(format!(
                "the loop lasts {l} s, outside {MIN_LOOP_S:.3} to {MAX_KEY_S} s"
            )));
        }
        Some(l)
    } else {
        None
    };
    let tempo = r.varint("the settings")? as f64 / 100.0;
    if !BPM_RANGE.contains(&tempo) {
        return Err(ShareLinkError::Invalid(format!(
            "the tempo {tempo} bpm is outside {} to {} bpm",
            BPM_RANGE.start(),
            BPM_RANGE.end()
        )));
    }
    let bits = r.u8("the settings")?;
    let mode = bits >> SETTING_MODE_SHIFT;
    let record_mode = RECORD_MODES
        .get(mode as usize)
        .map(|(m, _)| *m)
        .ok_or_else(|| ShareLinkError::Invalid(format!("unknown recording mode {mode}")))?;
    let look = if flags & FLAG_LOOKS != 0 {
        let look = r.u8("the looks")?;
        if look == 0 || look & !(LOOK_TEXTURE | LOOK_UNLIT | LOOK_TEMPLATE_HIDDEN) != 0 {
            return Err(ShareLinkError::Invalid(format!(
                "unknown looks {look:#04x}"
            )));
        }
        look
    } else {
        0
    };
    let view = if flags & FLAG_VIEW != 0 {
        let v = View {
            scale: r.f32("the view")?,
            ox: r.f32("the view")?,
            oy: r.f32("the view")?,
            yaw: r.f32("the view")?,
            pitch: r.f32("the view")?,
        };
        if !view_fits(&v) {
            return Err(ShareLinkError::Invalid(
                "the view holds a number that is not finite or out of range".into(),
            ));
        }
        Some(v)
    } else {
        None
    };
    let settings = Settings {
        tempo_bpm: tempo,
        metronome: bits & SETTING_METRONOME != 0,
        record_mode,
        show_pins: bits & SETTING_SHOW_PINS != 0,
        rotations: if bits & SETTING_FULL_ROTATIONS != 0 {
            Rotations::Full
        } else {
            Rotations::Planar
        },
        view,
        texture: look & LOOK_TEXTURE != 0,
        shading: look & LOOK_UNLIT == 0,
        show_template: look & LOOK_TEMPLATE_HIDDEN == 0,
    };

    // A part takes at least 4 bytes (name length, inflation, count, flags); a point 2.
    let n_parts = r.count("parts", MAX_PARTS, 4)?;
    let mut parts = Vec::with_capacity(n_parts);
    let mut total_points = 0;
    for i in 0..n_parts {
        let name = r.text("a part name", MAX_NAME_BYTES, || {
            format!("name of part {i}")
        })?;
        let inflation = r.signed("a part")? as f64 / 1000.0;
        if inflation.abs() > MAX_INFLATION {
            return Err(ShareLinkError::Invalid(format!(
                "part {i}'s inflation {inflation} is beyond ±{MAX_INFLATION}"
            )));
        }
        let n = r.count("points", MAX_POINTS - total_points, 2)?;
        total_points += n;
        let part_flags = r.u8("a part")?;
        if part_flags & !(PART_PRESSURES | PART_STIFFNESS | PART_BREATHING | PART_JIGGLE) != 0 {
            return Err(ShareLinkError::Invalid(format!(
                "part {i} has unknown flags {part_flags:#04x}"
            )));
        }
        let stiffness = if part_flags & PART_STIFFNESS != 0 {
            let k = r.varint("a part's stiffness")? as f64 / 1000.0;
            let (lo, hi) = STIFFNESS_RANGE;
            if !(lo..=hi).contains(&k) {
                return Err(ShareLinkError::Invalid(format!(
                    "part {i}'s stiffness {k} is outside {lo} to {hi}"
                )));
            }
            k
        } else {
            1.0
        };
        let breathing = if part_flags & PART_BREATHING != 0 {
            let amplitude = r.varint("a part's breathing")? as f64 / 1000.0;
            let beats = r.varint("a part's breathing")?;
            let b = Breathing::new(amplitude, u32::try_from(beats).unwrap_or(u32::MAX))
                .map_err(|e| ShareLinkError::Invalid(format!("part {i}: {e}")))?;
            Some(b)
        } else {
            None
        };
        let jiggle = if part_flags & PART_JIGGLE != 0 {
            let stiffness = r.varint("a part's jiggle")? as f64 / 1000.0;
            let damping = r.varint("a part's jiggle")? as f64 / 1000.0;
            Some(
                Jiggle::new(stiffness, damping)
                    .map_err(|e| ShareLinkError::Invalid(format!("part {i}: {e}")))?,
            )
        } else {
            None
        };
        let q = read_curve(&mut r, [0, 0], n, "points", || {
            format!("a point of part {i}")
        })?;
        let pressures = if part_flags & PART_PRESSURES != 0 {
            let raw = r.take(n, "pen pressures")?;
            Some(raw.iter().map(|&b| f64::from(b) / 255.0).collect())
        } else {
            None
        };
        parts.push(PartStroke {
            name,
            points: q.into_iter().map(px).collect(),
            inflation,
            stiffness,
            pressures,
            breathing,
            jiggle,
        });
    }
    make_names_unique(&mut parts, &mut notes);

    // A pin takes at least 3 bytes (flags, at).
    let n_pins = r.count("pins", MAX_PINS, 3)?;
    let mut pins = Vec::with_capacity(n_pins);
    let mut total_samples = 0;
    for i in 0..n_pins {
        let f = r.u8("a pin")?;
        if f & (PIN_PART_INDEX | PIN_PART_NAME) == PIN_PART_INDEX | PIN_PART_NAME {
            return Err(ShareLinkError::Invalid(format!(
                "pin {i} has unknown flags {f:#04x} (it names its part twice)"
            )));
        }
        let name = if f & PIN_NAME != 0 {
            Some(r.text("a pin name", MAX_NAME_BYTES, || format!("name of pin {i}"))?)
        } else {
            None
        };
        let what = || format!("pin {i}");
        let at = in_range(r.point("a pin")?, what)?;
        let mut origin = at;
        let to = if f & PIN_TO != 0 {
            let to = add(at, r.point("a pin")?, &what)?;
            origin = to;
            Some(px(to))
        } else {
            None
        };
        let part = if f & PIN_PART_INDEX != 0 {
            let k = r.varint("a pin")?;
            let p = parts.get(k as usize).ok_or_else(|| {
                ShareLinkError::Invalid(format!("pin {i} is on part {k}, which does not exist"))
            })?;
            Some(p.name.clone())
        } else if f & PIN_PART_NAME != 0 {
            Some(r.text("a pin's part", MAX_NAME_BYTES, || {
                format!("part name of pin {i}")
            })?)
        } else {
            None
        };
        let motion = if f & PIN_MOTION != 0 {
            let n = r.count(
                "motion samples",
                MAX_SAMPLES.min(MAX_TOTAL_SAMPLES - total_samples),
                2,
            )?;
            if n == 0 {
                return Err(ShareLinkError::Invalid(format!(
                    "the motion of pin {i} is empty"
                )));
            }
            total_samples += n;
            let offset = r.varint("a motion")?;
            if offset >= n as u64 {
                return Err(ShareLinkError::Invalid(format!(
                    "the motion of pin {i} is offset by {offset} of its {n} samples"
                )));
            }
            let speed = r.signed("a motion")?;
            if !(i64::from(*SPEED_LOG2_RANGE.start())..=i64::from(*SPEED_LOG2_RANGE.end()))
                .contains(&speed)
            {
                return Err(ShareLinkError::Invalid(format!(
                    "the motion of pin {i} has speed 2^{speed}, outside 1/8x to 8x"
                )));
            }
            let order = r.varint("a motion")?;
            if order > MAX_ORDER {
                return Err(ShareLinkError::Invalid(format!(
                    "the motion of pin {i} has order {order}, beyond {MAX_ORDER}"
                )));
            }
            let q = read_curve(&mut r, origin, n, "motion samples", || {
                format!("a sample of pin {i}'s motion")
            })?;
            Some(Track {
                samples: q.into_iter().map(|q| px(q).to_array()).collect(),
                offset: offset as i64,
                speed_log2: speed as i32,
                order,
            })
        } else {
            None
        };
        let keys = if f & PIN_KEYS != 0 {
            // A key takes at least 3 bytes (its time, its position).
            let n = r.count("keys", MAX_KEYS, 3)?;
            let mut times = Vec::with_capacity(n);
            for k in 0..n {
                let t = r.varint("a key")? as f64 / SAMPLE_RATE_HZ;
                if t > MAX_KEY_S {
                    return Err(ShareLinkError::Invalid(format!(
                        "key {k} of pin {i} is at {t} s, beyond {MAX_KEY_S} s"
                    )));
                }
                times.push(t);
            }
            let q = read_curve(&mut r, origin, n, "keys", || format!("a key of pin {i}"))?;
            let given: Vec<Key> = times
                .into_iter()
                .zip(q)
                .map(|(t, q)| Key::new(t, px(q)))
                .collect();
            keys::normalized(&given)
        } else {
            Vec::new()
        };
        let parent = if f & PIN_PARENT != 0 {
            Some(r.varint("a pin's parent")? as usize)
        } else {
            None
        };
        pins.push(PinSpec {
            name,
            at: px(at),
            to,
            side: if f & PIN_BACK != 0 {
                Side::Back
            } else {
                Side::Front
            },
            part,
            motion,
            keys,
            parent,
        });
    }
    played::validate_parents(&pins)
        .map_err(|e| ShareLinkError::Invalid(format!("its pins cannot be played: {e}")))?;
    let layer_keys = if flags & FLAG_LAYER_KEYS != 0 {
        read_layer_keys(&mut r, &parts)?
    } else {
        Vec::new()
    };
    let tracing_image = if flags & FLAG_TRACING != 0 {
        Some(image(&mut r, "tracing image")?)
    } else {
        None
    };
    let background_image = if flags & FLAG_BACKGROUND != 0 {
        Some(image(&mut r, "background image")?)
    } else {
        None
    };
    if r.left() > 0 {
        return Err(ShareLinkError::TrailingBytes(r.left()));
    }
    Ok((
        Project {
            title,
            sketch: Sketch {
                canvas: DVec2::from(canvas),
                parts,
                pins,
                loop_s,
                layer_keys,
            },
            settings,
            tracing_image,
            background_image,
        },
        notes,
    ))
}

/// Reads the layer keys [`payload`] wrote, naming the parts as read (names already unique).
fn read_layer_keys(r: &mut Reader, parts: &[PartStroke]) -> Result2<Vec<LayerKey>> {
    // A key takes at least 4 bytes.
    let n = r.count("layer keys", layer_keys::MAX_LAYER_KEYS, 4)?;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let part = |r: &mut Reader| -> Result2<String> {
            let i = r.varint("a layer key")?;
            parts
                .get(i as usize)
                .map(|p| p.name.clone())
                .ok_or_else(|| {
                    ShareLinkError::Invalid(format!(
                        "layer key {k} names part {i}, and the link has {} parts",
                        parts.len()
                    ))
                })
        };
        let front = part(r)?;
        let behind = part(r)?;
        let from = r.varint("a layer key")? as f64 / SAMPLE_RATE_HZ;
        let to = r.varint("a layer key")? as f64 / SAMPLE_RATE_HZ;
        out.push(LayerKey {
            front,
            behind,
            from,
            to,
        });
    }
    let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
    layer_keys::validate(&out, &names).map_err(|e| {
        ShareLinkError::Invalid(format!("its depth-order keys cannot be played: {e}"))
    })?;
    Ok(out)
}

/// The interchange format's rule: a name used twice becomes `name-2`, `name-3`, … (a model with
/// two parts of one name could not be told apart).
fn make_names_unique(parts: &mut [PartStroke], notes: &mut Vec<String>) {
    let given: HashSet<String> = parts.iter().map(|p| p.name.clone()).collect();
    if given.len() == parts.len() {
        return;
    }
    let mut seen = HashSet::new();
    for (i, p) in parts.iter_mut().enumerate() {
        if seen.contains(&p.name) {
            let mut k = 2;
            let unique = loop {
                let candidate = format!("{}-{k}", p.name);
                if !seen.contains(&candidate) && !given.contains(&candidate) {
                    break candidate;
                }
                k += 1;
            };
            notes.push(format!(
                "two parts were named \"{}\"; part {i} is now called \"{unique}\"",
                p.name
            ));
            p.name = unique;
        }
        seen.insert(p.name.clone());
    }
}
