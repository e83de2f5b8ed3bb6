//! The reference app's project files (`mm_project.zip`, reference §2.1) imported as a [`Project`]:
//! each region's outline and mask rasters traced into a stroke whose closing segment spans the
//! region's junction pixels ([`super::region_trace`]), the depth order from `layers.txt`, pins and
//! recorded motions from `cps.txt`, the recording mode and pin visibility from `settings.txt`, and
//! `template.png` / `bg.png` as the tracing and background images.
//!
//! Spaces: the reference works in canvas px of a fixed 1000 × 800 canvas with pixel (i, j)
//! centred on canvas point (i, j) — the same canvas space as the sketch, so coordinates carry
//! over unchanged.
//!
//! What cannot be used is left out with a note (a region image that does not decode, a pin on a
//! region that is gone, a motion too long to keep); only an archive with no region at all, or
//! one that is not a readable zip, is refused.

use super::project::{Image, Project, Settings};
use super::region_trace::{trace_region, Gray};
use super::zip_archive::{ZipArchive, ZipEntry, ZipError};
use crate::animation::track::{MAX_SAMPLES, SPEED_LOG2_RANGE};
use crate::animation::{RecordMode, Track};
use crate::sketch::{PartStroke, PinSpec, Side, Sketch};
use glam::DVec2;
use std::collections::HashMap;
use std::fmt;

/// The reference's canvas (px).
pub const REFERENCE_CANVAS: DVec2 = DVec2::new(1000.0, 800.0);
/// Region slots the reference reads (`_org_000` … `_org_255`).
pub const MAX_REGIONS: usize = 256;
/// The largest entry read from the archive (bytes).
const MAX_ENTRY_BYTES: usize = 64 << 20;
/// What the PNG decoder may allocate for one region image (bytes).
const MAX_DECODE_BYTES: usize = 64 << 20;
/// Pins the reference could have placed, with room to spare.
const MAX_PINS: usize = 4096;
/// `cps.txt` versions before this lack the region and side columns (reference §2.1.3).
const CPS_REGION_COLUMNS_SINCE: u64 = 200_610;

#[derive(Debug, Clone, PartialEq)]
pub enum ReferenceError {
    Zip(ZipError),
    /// No `_org_000.png` anywhere in the archive.
    NotAReferenceProject,
    /// Region files exist but none could be traced (why, per region).
    NoRegions(Vec<String>),
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReferenceError::Zip(e) => write!(f, "the reference project could not be read: {e}"),
            ReferenceError::NotAReferenceProject => write!(
                f,
                "this zip archive is not a Monster Mash project: it holds no _org_000.png"
            ),
            ReferenceError::NoRegions(why) => {
                write!(f, "no part of the reference project could be read")?;
                for w in why {
                    write!(f, "; {w}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for ReferenceError {}

/// One region's two rasters as found in the archive.
struct RegionFiles<'z> {
    index: usize,
    outline: Option<&'z ZipEntry>,
    mask: Option<&'z ZipEntry>,
}

/// Imports the reference app's `.zip` project.
pub fn import(bytes: &[u8]) -> Result<(Project, Vec<String>), ReferenceError> {
    let zip = ZipArchive::new(bytes).map_err(ReferenceError::Zip)?;
    // The loader takes the folder holding `_org_000.png` as the project's root.
    let root = zip
        .entries()
        .iter()
        .find_map(|e| {
            e.name
                .strip_suffix("_org_000.png")
                .filter(|r| r.is_empty() || r.ends_with('/'))
        })
        .ok_or(ReferenceError::NotAReferenceProject)?
        .to_string();
    let entry = |name: &str| zip.find(&format!("{root}{name}"));
    let mut notes = Vec::new();
    let text = |name: &str, notes: &mut Vec<String>| -> Option<String> {
        let e = entry(name)?;
        match zip.read(e, MAX_ENTRY_BYTES) {
            Ok(b) => Some(String::from_utf8_lossy(&b).into_owned()),
            Err(err) => {
                notes.push(format!("{name} was left out: {err}"));
                None
            }
        }
    };

    let files: Vec<RegionFiles> = (0..MAX_REGIONS)
        .map(|k| RegionFiles {
            index: k,
            outline: entry(&format!("_org_{k:03}.png")),
            mask: entry(&format!("_seg_{k:03}.png")),
        })
        .filter(|r| r.outline.is_some() || r.mask.is_some())
        .collect();

    // Region ids and depth order.
    let file_ids: Vec<usize>;
    let layers: Vec<usize>;
    match text("layers.txt", &mut notes).map(|t| parse_layers(&t, files.len())) {
        Some(Ok((ids, order))) => {
            file_ids = ids;
            layers = order;
        }
        other => {
            if let Some(Err(why)) = other {
                notes.push(format!(
                    "layers.txt could not be read ({why}); the parts are layered in file order"
                ));
            }
            file_ids = (0..files.len()).collect();
            layers = file_ids.clone();
        }
    }
    let file_of_region: HashMap<usize, &RegionFiles> =
        file_ids.iter().copied().zip(files.iter()).collect();

    let mut parts = Vec::new();
    let mut part_of_region: HashMap<usize, String> = HashMap::new();
    let mut failures = Vec::new();
    for &region in &layers {
        if part_of_region.contains_key(&region) {
            notes.push(format!(
                "layers.txt lists region {region} twice; it is used once"
            ));
            continue;
        }
        let Some(f) = file_of_region.get(&region) else {
            continue; // The reference skips layers whose region is missing too.
        };
        let name = format!("region-{region}");
        match read_region(&zip, f) {
            Ok((points, other_pieces)) => {
                if other_pieces > 0 {
                    notes.push(format!(
                        "{name} has {} separate pieces; only the largest was kept",
                        other_pieces + 1
                    ));
                }
                part_of_region.insert(region, name.clone());
                parts.push(PartStroke::new(name, points));
            }
            Err(why) => {
                let why = format!("{name} (file {:03}) was left out: {why}", f.index);
                failures.push(why.clone());
                notes.push(why);
            }
        }
    }
    if parts.is_empty() {
        return Err(ReferenceError::NoRegions(failures));
    }

    let pins = match text("cps.txt", &mut notes).map(|t| parse_pins(&t)) {
        None => Vec::new(),
        Some(Ok(pins)) => bind_pins(pins, &part_of_region, &mut notes),
        Some(Err(why)) => {
            notes.push(format!(
                "cps.txt could not be read ({why}); the pins were left out"
            ));
            Vec::new()
        }
    };

    let mut settings = Settings::default();
    if let Some(t) = text("settings.txt", &mut notes) {
        read_settings(&t, &mut settings);
    }
    let image = |name: &str, notes: &mut Vec<String>| -> Option<Image> {
        let e = entry(name)?;
        let read = zip.read(e, MAX_ENTRY_BYTES).map_err(|e| e.to_string());
        match read.and_then(|b| Image::from_bytes(&b).map_err(|e| e.to_string())) {
            Ok(i) => Some(i),
            Err(why) => {
                notes.push(format!("{name} was left out: {why}"));
                None
            }
        }
    };
    let tracing_image = image("template.png", &mut notes);
    let background_image = image("bg.png", &mut notes);
    Ok((
        Project {
            title: String::new(),
            sketch: Sketch {
                canvas: REFERENCE_CANVAS,
                parts,
                pins,
                loop_s: None,
                layer_keys: Vec::new(),
            },
            settings,
            tracing_image,
            background_image,
        },
        notes,
    ))
}

/// Decodes and traces one region: its stroke and how many other pieces were dropped.
fn read_region(zip: &ZipArchive, f: &RegionFiles) -> Result<(Vec<DVec2>, usize), String> {
    let (w, h) = (REFERENCE_CANVAS.x as usize, REFERENCE_CANVAS.y as usize);
    let decode = |e: &ZipEntry| {
        zip.read(e, MAX_ENTRY_BYTES)
            .map_err(|e| e.to_string())
            .and_then(|b| {
                decode_gray(&b).map_err(|why| format!("{} is not a readable PNG ({why})", e.name))
            })
    };
    // The reference crops a larger image to the canvas and pads a smaller one with background
    // (outline) or outside (mask): both are what pixels outside a raster read as when tracing.
    let outline = match f.outline {
        Some(e) => decode(e)?.cropped(w, h),
        None => Gray::filled(w, h, 0),
    };
    let mask = match f.mask {
        Some(e) => decode(e)?.cropped(w, h),
        None => mask_from_outline(&outline),
    };
    let traced = trace_region(&mask, &outline).ok_or("its mask is empty")?;
    if traced.points.len() < 3 {
        return Err("it is too small to be a part".into());
    }
    Ok((traced.points, traced.other_pieces))
}

/// The region an outline encloses, as the reference fills it: everything not reached by a
/// 4-connected flood of background (255) from outside the image (the reference starts at its
/// top-left pixel of a canvas padded with background).
fn mask_from_outline(outline: &Gray) -> Gray {
    let (w, h) = (outline.w as i64, outline.h as i64);
    let mut mask = Gray::filled(outline.w, outline.h, 255);
    // Flood over the image and a one-pixel ring of background around it.
    let ring = |x: i64, y: i64| (y + 1) as usize * (w + 2) as usize + (x + 1) as usize;
    let mut seen = vec![false; ((w + 2) * (h + 2)) as usize];
    let mut stack = vec![(-1i64, -1i64)];
    while let Some((x, y)) = stack.pop() {
        if x < -1 || y < -1 || x > w || y > h || seen[ring(x, y)] {
            continue;
        }
        let inside_image = x >= 0 && y >= 0 && x < w && y < h;
        if inside_image && outline.get(x, y) != Some(255) {
            continue;
        }
        seen[ring(x, y)] = true;
        if inside_image {
            mask.pixels[(y * w + x) as usize] = 0;
        }
        stack.extend([(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)]);
    }
    mask
}

/// A PNG of any colour type and depth as 8-bit grey (luma of colour, alpha ignored: the
/// reference loads region images as one channel).
pub fn decode_gray(bytes: &[u8]) -> Result<Gray, String> {
    let limits = png::Limits {
        bytes: MAX_DECODE_BYTES,
    };
    let mut decoder = png::Decoder::new_with_limits(std::io::Cursor::new(bytes), limits);
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let size = reader.output_buffer_size().ok_or("it is too large")?;
    if size > MAX_DECODE_BYTES {
        return Err("it is too large".into());
    }
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err("its palette was not expanded".into()),
    };
    let (w, h) = (info.width as usize, info.height as usize);
    let mut pixels = Vec::with_capacity(w * h);
    for row in buf.chunks(info.line_size.max(1)).take(h) {
        for px in row.chunks_exact(channels).take(w) {
            pixels.push(match *px {
                [r, g, b, ..] if channels >= 3 => {
                    ((r as u32 * 77 + g as u32 * 150 + b as u32 * 29) >> 8) as u8
                }
                [v, ..] => v,
                [] => 0,
            });
        }
    }
    if pixels.len() != w * h {
        return Err("its pixel data is short".into());
    }
    Ok(Gray { w, h, pixels })
}

/// `layers.txt`: the region id of each saved region (in file order) and the depth order (region
/// ids, back to front).
fn parse_layers(text: &str, saved: usize) -> Result<(Vec<usize>, Vec<usize>), String> {
    let mut t = Tokens::new(text);
    if t.next() != Some("v.") {
        return Err("it does not start with a version".into());
    }
    t.next();
    let slots = t.count("the number of region slots", MAX_REGIONS)?;
    let ids = (0..saved)
        .map(|_| t.count("a region id", slots.max(1) - 1))
        .collect::<Result<Vec<_>, _>>()?;
    let n = t.count("the number of layers", MAX_REGIONS)?;
    let layers = (0..n)
        .map(|_| t.count("a layer's region id", slots.max(1) - 1))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((ids, layers))
}

/// A pin as `cps.txt` states it.
struct FilePin {
    region: usize,
    back: bool,
    rest: DVec2,
    current: DVec2,
}

/// A keypose track of `cps.txt`.
struct FileAnim {
    pin: usize,
    speedup: f64,
    offset: f64,
    keyposes: Vec<DVec2>,
}

struct FilePins {
    pins: Vec<FilePin>,
    anims: Vec<FileAnim>,
    master: usize,
}

fn parse_pins(text: &str) -> Result<FilePins, String> {
    let mut t = Tokens::new(text);
    let mut out = FilePins {
        pins: Vec::new(),
        anims: Vec::new(),
        master: 0,
    };
    match t.next() {
        None => return Ok(out), // Never left Draw mode: an empty file.
        Some("v.") => {}
        Some(_) => return Err("it does not start with a version".into()),
    }
    let version = t.count("the version", usize::MAX)? as u64;
    if t.at_end() {
        return Ok(out);
    }
    let n = t.count("the number of pins", MAX_PINS)?;
    for _ in 0..n {
        t.count("a vertex id", usize::MAX)?;
        let part = t.count("a part id", usize::MAX)?;
        let (region, back) = if version >= CPS_REGION_COLUMNS_SINCE {
            (
                t.count("a region id", usize::MAX)?,
                t.count("a side", 1)? == 1,
            )
        } else {
            (part / 2, part % 2 == 1)
        };
        let rest = t.point3("a pin's rest position")?;
        let current = t.point3("a pin's position")?;
        out.pins.push(FilePin {
            region,
            back,
            rest,
            current,
        });
    }
    if t.at_end() {
        return Ok(out);
    }
    let anims = t.count("the number of motions", n)?;
    out.master = t.count("the master motion", usize::MAX)?;
    for _ in 0..anims {
        let pin = t.count("a motion's pin", n.max(1) - 1)?;
        t.label("speedup")?;
        let speedup = t.number("a motion's speed")?;
        t.label("offset")?;
        let offset = t.number("a motion's offset")?;
        t.label("have_timestamps")?;
        let stamps = t.count("the timestamp flag", 1)? == 1;
        let k = t.count("the number of keyposes", usize::MAX)?;
        // Each keypose is at least three tokens: a count beyond what is left is damage.
        if k > t.left() / 3 {
            return Err(format!(
                "a motion claims {k} keyposes, more than the file holds"
            ));
        }
        let mut keyposes = Vec::with_capacity(k);
        for _ in 0..k {
            keyposes.push(t.point3("a keypose")?);
            if stamps {
                t.number("a keypose's time")?;
            }
        }
        out.anims.push(FileAnim {
            pin,
            speedup,
            offset,
            keyposes,
        });
    }
    Ok(out)
}

/// The file's pins bound by region name, with their motions: the master (`syncIndex`) gets the
/// smallest `order`, the others follow in file order; one keypose per rendered frame is taken as
/// one 60 Hz sample.
fn bind_pins(
    file: FilePins,
    part_of_region: &HashMap<usize, String>,
    notes: &mut Vec<String>,
) -> Vec<PinSpec> {
    let mut pins: Vec<Option<PinSpec>> = file
        .pins
        .iter()
        .enumerate()
        .map(|(i, p)| match part_of_region.get(&p.region) {
            Some(name) => Some(PinSpec {
                to: Some(p.current),
                side: if p.back { Side::Back } else { Side::Front },
                part: Some(name.clone()),
                ..PinSpec::at(p.rest)
            }),
            None => {
                notes.push(format!(
                    "pin {i} was left out: its region {} is not in the project",
                    p.region
                ));
                None
            }
        })
        .collect();
    let mut next_order = 1;
    for a in file.anims {
        let Some(Some(pin)) = pins.get_mut(a.pin) else {
            continue;
        };
        if a.keyposes.is_empty() || a.keyposes.len() > MAX_SAMPLES {
            notes.push(format!(
                "the motion of pin {} was left out: it has {} keyposes (1 to {MAX_SAMPLES} are kept)",
                a.pin,
                a.keyposes.len()
            ));
            continue;
        }
        let order = if a.pin == file.master {
            0
        } else {
            next_order += 1;
            next_order - 1
        };
        let mut track = Track::new(a.keyposes, order);
        let n = track.len() as i64;
        track.offset = (a.offset.round() as i64).rem_euclid(n);
        if a.speedup > 0.0 {
            let k = a.speedup.log2().round().clamp(
                *SPEED_LOG2_RANGE.start() as f64,
                *SPEED_LOG2_RANGE.end() as f64,
            ) as i32;
            if 2f64.powi(k) != a.speedup {
                notes.push(format!(
                    "the speed {}x of pin {}'s motion is kept as {}x (speeds are powers of two)",
                    a.speedup,
                    a.pin,
                    2f64.powi(k)
                ));
            }
            track.speed_log2 = k;
        }
        pin.motion = Some(track);
    }
    pins.into_iter().flatten().collect()
}

fn read_settings(text: &str, settings: &mut Settings) {
    let mut t = Tokens::new(text);
    if t.next() != Some("v.") {
        return;
    }
    t.next();
    while let (Some(key), Some(value)) = (t.next(), t.next()) {
        match (key, value) {
            ("animRecMode", "timescaled") => settings.record_mode = RecordMode::TimeScaled,
            ("animRecMode", "overwrite") => settings.record_mode = RecordMode::Overwrite,
            ("showControlPoints", v) => settings.show_pins = v != "0",
            // The reference turns texturing on with the template's visibility.
            ("showTemplateImg", v) => {
                settings.show_template = v != "0";
                settings.texture = v != "0";
            }
            ("showTextureUseMatcapShading", v) => settings.shading = v != "0",
            _ => {}
        }
    }
}

/// Whitespace-separated tokens (the reference pads numbers with spaces).
struct Tokens<'a> {
    all: Vec<&'a str>,
    at: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Self {
        Tokens {
            all: text.split_whitespace().collect(),
            at: 0,
        }
    }

    fn next(&mut self) -> Option<&'a str> {
        let t = self.all.get(self.at).copied();
        self.at += 1;
        t
    }

    fn at_end(&self) -> bool {
        self.at >= self.all.len()
    }

    fn left(&self) -> usize {
        self.all.len().saturating_sub(self.at)
    }

    fn count(&mut self, what: &str, max: usize) -> Result<usize, String> {
        let t = self
            .next()
            .ok_or_else(|| format!("it ends before {what}"))?;
        match t.parse::<usize>() {
            Ok(v) if v <= max => Ok(v),
            _ => Err(format!("{what} is \"{t}\"")),
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, String> {
        let t = self
            .next()
            .ok_or_else(|| format!("it ends before {what}"))?;
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("{what} is \"{t}\"")),
        }
    }

    /// An x y z triple; z (the reference's depth) is dropped: pins are 2D targets here.
    fn point3(&mut self, what: &str) -> Result<DVec2, String> {
        let p = DVec2::new(self.number(what)?, self.number(what)?);
        self.number(what)?;
        Ok(p)
    }

    fn label(&mut self, expected: &str) -> Result<(), String> {
        match self.next() {
            Some(t) if t == expected => Ok(()),
            Some(t) => Err(format!("\"{expected}\" expected, found \"{t}\"")),
            None => Err(format!("it ends before \"{expected}\"")),
        }
    }
}
