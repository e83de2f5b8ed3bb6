//! The tracing image as the model's texture: the paper's orthographic "x-ray" projection
//! (§4, Figs. 8–9). A mesh point's canvas xy at rest *is* its place in the image, so front and
//! back get the same texel (the back shows the image mirrored through the body) and the texture
//! follows the surface as it is posed.
//!
//! Placement (the page's, `web/work.js` `showImage`): the image is fitted inside the canvas
//! keeping its aspect ratio and centred ("contain"); the canvas area it does not cover is empty.
//! UV space is glTF's and WebGPU's: (0, 0) the image's top-left corner, u right, v down, 1 its
//! far edge. OBJ flips v (its origin is bottom-left); see [`Placement::obj_uv`].

use super::project::{Image, Project};
use glam::{DVec2, DVec3};
use std::fmt;

/// Where an image of `image` px lies on a `canvas` px canvas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The image's top-left corner (canvas px).
    pub origin: DVec2,
    /// Canvas px per image px (the same along x and y).
    pub scale: f64,
    /// The image's size (its own px).
    pub image: DVec2,
}

impl Placement {
    /// The page's fit of an `image`-sized picture in a `canvas`: as large as fits, centred.
    /// `None` for an empty or non-finite size.
    pub fn contain(image: DVec2, canvas: DVec2) -> Option<Placement> {
        let ok = |v: DVec2| v.is_finite() && v.x > 0.0 && v.y > 0.0;
        if !ok(image) || !ok(canvas) {
            return None;
        }
        let scale = (canvas.x / image.x).min(canvas.y / image.y);
        Some(Placement {
            origin: (canvas - image * scale) * 0.5,
            scale,
            image,
        })
    }

    /// The uv (glTF / WebGPU: top-left origin, v down) of canvas point `xy` (px).
    pub fn uv(&self, xy: DVec2) -> [f32; 2] {
        let t = (xy - self.origin) / (self.image * self.scale);
        [t.x as f32, t.y as f32]
    }

    /// The uv of `xy` for OBJ (`vt`: bottom-left origin, v up).
    pub fn obj_uv(&self, xy: DVec2) -> [f32; 2] {
        let [u, v] = self.uv(xy);
        [u, 1.0 - v]
    }

    /// The uv of every rest position (model px; only xy matters: the projection is along z).
    pub fn uvs(&self, rest: &[DVec3]) -> Vec<[f32; 2]> {
        rest.iter().map(|p| self.uv(p.truncate())).collect()
    }
}

/// Why a texture cannot be made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TextureError {
    /// The project has no tracing image to texture with.
    NoImage,
    /// The image's header does not say how large it is.
    UnreadableSize,
}

impl fmt::Display for TextureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TextureError::NoImage => write!(
                f,
                "the project has no tracing image to texture the model with (add one in the app)"
            ),
            TextureError::UnreadableSize => write!(
                f,
                "the tracing image's size cannot be read from its header (a damaged PNG or JPEG)"
            ),
        }
    }
}

impl std::error::Error for TextureError {}

/// The tracing image as a texture: the encoded bytes as the user gave them (embedded in files
/// unchanged) and where they lie on the canvas.
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub image: Image,
    pub placement: Placement,
}

impl Texture {
    /// The texture of `image` on a `canvas` px canvas, placed as the page places it.
    pub fn new(image: &Image, canvas: DVec2) -> Result<Texture, TextureError> {
        let (w, h) = image_size(&image.bytes).ok_or(TextureError::UnreadableSize)?;
        let placement = Placement::contain(DVec2::new(w as f64, h as f64), canvas)
            .ok_or(TextureError::UnreadableSize)?;
        Ok(Texture {
            image: image.clone(),
            placement,
        })
    }

    /// The project's tracing image as a texture.
    pub fn of_project(project: &Project) -> Result<Texture, TextureError> {
        let image = project
            .tracing_image
            .as_ref()
            .ok_or(TextureError::NoImage)?;
        Texture::new(image, project.sketch.canvas)
    }

    /// The file extension of the image's type (`png` or `jpg`).
    pub fn extension(&self) -> &'static str {
        if self.image.mime == "image/jpeg" {
            "jpg"
        } else {
            "png"
        }
    }
}

/// Width and height (px) from a PNG's IHDR or a JPEG's first frame header; `None` if the
/// bytes are neither or the header is cut short.
pub fn image_size(bytes: &[u8]) -> Option<(u32, u32)> {
    let be32 = |b: &[u8]| -> Option<u32> { Some(u32::from_be_bytes(b.try_into().ok()?)) };
    let be16 = |b: &[u8]| -> Option<u16> { Some(u16::from_be_bytes(b.try_into().ok()?)) };
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        if bytes.get(12..16)? != b"IHDR" {
            return None;
        }
        let (w, h) = (be32(bytes.get(16..20)?)?, be32(bytes.get(20..24)?)?);
        return (w > 0 && h > 0).then_some((w, h));
    }
    if !bytes.starts_with(b"\xFF\xD8") {
        return None;
    }
    // Walk the markers up to the first start-of-frame (SOF0–SOF15 but DHT, JPG and DAC).
    let mut at = 2;
    loop {
        while *bytes.get(at)? == 0xFF && *bytes.get(at + 1)? == 0xFF {
            at += 1; // fill bytes
        }
        if *bytes.get(at)? != 0xFF {
            return None;
        }
        let marker = *bytes.get(at + 1)?;
        if marker == 0xD8 || marker == 0x01 || (0xD0..=0xD7).contains(&marker) {
            at += 2; // markers without a length
            continue;
        }
        if marker == 0xD9 || marker == 0xDA {
            return None; // end of image or scan data before any frame header
        }
        let len = be16(bytes.get(at + 2..at + 4)?)? as usize;
        if len < 2 {
            return None;
        }
        if (0xC0..=0xCF).contains(&marker) && !matches!(marker, 0xC4 | 0xC8 | 0xCC) {
            let h = be16(bytes.get(at + 5..at + 7)?)? as u32;
            let w = be16(bytes.get(at + 7..at + 9)?)? as u32;
            return (w > 0 && h > 0).then_some((w, h));
        }
        at += 2 + len;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contain_centres_and_keeps_aspect() {
        // A square image on a 1000 × 800 canvas: 800 px tall, 100 px of margin either side.
        let p = Placement::contain(DVec2::new(50.0, 50.0), DVec2::new(1000.0, 800.0)).unwrap();
        assert_eq!(p.scale, 16.0);
        assert_eq!(p.origin, DVec2::new(100.0, 0.0));
        assert_eq!(p.uv(DVec2::new(100.0, 0.0)), [0.0, 0.0]);
        assert_eq!(p.uv(DVec2::new(900.0, 800.0)), [1.0, 1.0]);
        assert_eq!(p.uv(DVec2::new(500.0, 200.0)), [0.5, 0.25]);
        assert_eq!(p.obj_uv(DVec2::new(500.0, 200.0)), [0.5, 0.75]);
        assert!(Placement::contain(DVec2::ZERO, DVec2::ONE).is_none());
        assert!(Placement::contain(DVec2::ONE, DVec2::new(f64::NAN, 1.0)).is_none());
    }

    #[test]
    fn sizes_from_headers() {
        let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR".to_vec();
        png.extend_from_slice(&300u32.to_be_bytes());
        png.extend_from_slice(&200u32.to_be_bytes());
        assert_eq!(image_size(&png), Some((300, 200)));
        assert_eq!(image_size(&png[..20]), None);
        // JPEG: SOI, an APP0 segment, then SOF0 with height 40 and width 64.
        let mut jpg = vec![0xFF, 0xD8, 0xFF, 0xE0, 0, 4, 0, 0];
        jpg.extend_from_slice(&[0xFF, 0xC0, 0, 11, 8, 0, 40, 0, 64, 1, 1, 0x11, 0]);
        assert_eq!(image_size(&jpg), Some((64, 40)));
        assert_eq!(image_size(&jpg[..12]), None);
        assert_eq!(image_size(b"GIF89a"), None);
        // A segment claiming a length below its own 2 bytes stops the walk.
        assert_eq!(image_size(&[0xFF, 0xD8, 0xFF, 0xE0, 0, 1]), None);
    }
}
