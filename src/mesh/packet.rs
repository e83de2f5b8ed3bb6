//! A [`Model`] as one byte buffer, so one worker can build it and hand it to the other
//! (transferred, not rebuilt). Little-endian; a version tag first; every count and index is
//! checked on reading, so a damaged buffer is refused with a reason rather than trusted.

use super::{Attachment, Model, ModelPart, Seam, Surface, VertexRole};
use crate::sketch::Side;
use glam::DVec3;
use std::fmt;

const MAGIC: &[u8; 8] = b"MMMODEL3";

#[derive(Debug, Clone, PartialEq)]
pub struct PacketError(String);

impl fmt::Display for PacketError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the model could not be handed over: {}", self.0)
    }
}

impl std::error::Error for PacketError {}

struct Writer(Vec<u8>);

impl Writer {
    fn u32(&mut self, v: usize) {
        self.0.extend_from_slice(&(v as u32).to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn side(&mut self, s: Side) {
        self.0.push(u8::from(s == Side::Back));
    }
    fn str(&mut self, s: &str) {
        self.u32(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], PacketError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| PacketError("it ends early".into()))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, PacketError> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    /// A count of items each at least `min_bytes` long: larger than what is left is damage.
    fn count(&mut self, min_bytes: usize) -> Result<usize, PacketError> {
        let n = self.u32()? as usize;
        if n.saturating_mul(min_bytes) > self.bytes.len() - self.at {
            return Err(PacketError(format!("a count of {n} is more than it holds")));
        }
        Ok(n)
    }
    fn f64(&mut self) -> Result<f64, PacketError> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }
    fn side(&mut self) -> Result<Side, PacketError> {
        match self.take(1)?[0] {
            0 => Ok(Side::Front),
            1 => Ok(Side::Back),
            v => Err(PacketError(format!("{v} is not a side"))),
        }
    }
    fn str(&mut self) -> Result<String, PacketError> {
        let n = self.count(1)?;
        String::from_utf8(self.take(n)?.to_vec())
            .map_err(|_| PacketError("a name is not text".into()))
    }
    fn index(&mut self, below: usize, what: &str) -> Result<u32, PacketError> {
        let v = self.u32()?;
        if (v as usize) < below {
            Ok(v)
        } else {
            Err(PacketError(format!(
                "{what} {v} is out of range (< {below})"
            )))
        }
    }
}

/// The model as bytes.
pub fn encode(m: &Model) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(
        64 + m.positions.len() * 29 + m.faces.len() * 16,
    ));
    w.0.extend_from_slice(MAGIC);
    w.u32(m.positions.len());
    for p in &m.positions {
        w.f64(p.x);
        w.f64(p.y);
        w.f64(p.z);
    }
    for (&part, &role) in m.vertex_part.iter().zip(&m.vertex_role) {
        w.u32(part as usize);
        w.0.push(match role {
            VertexRole::Contour => 0,
            VertexRole::Seam => 1,
            VertexRole::Interior => 2,
            VertexRole::Joining => 3,
        });
    }
    w.u32(m.parts.len());
    for p in &m.parts {
        w.str(&p.name);
        w.u32(p.sketch_index);
        w.f64(p.inflation);
        w.f64(p.stiffness);
        // Breathing: amplitude and beats, (0, 0) when the part does not breathe.
        let (a, n) = p.breathing.map_or((0.0, 0), |b| (b.amplitude, b.beats));
        w.f64(a);
        w.u32(n as usize);
    }
    w.u32(m.surfaces.len());
    for s in &m.surfaces {
        w.u32(s.part);
        w.side(s.side);
    }
    w.u32(m.faces.len());
    for (f, &s) in m.faces.iter().zip(&m.face_surface) {
        for &v in f {
            w.u32(v as usize);
        }
        w.u32(s as usize);
    }
    w.u32(m.seams.len());
    for s in &m.seams {
        w.u32(s.child);
        w.u32(s.host);
        w.side(s.side);
        w.u32(s.vertices.len());
        s.vertices.iter().for_each(|&v| w.u32(v as usize));
        w.u32(s.closed.len());
        s.closed.iter().for_each(|&v| w.u32(v as usize));
    }
    w.u32(m.attachments.len());
    for a in &m.attachments {
        w.u32(a.part);
        w.u32(a.host);
        w.side(a.host_side);
        w.u32(a.anchors.len());
        for &(v, f, b) in &a.anchors {
            w.u32(v as usize);
            w.u32(f as usize);
            b.iter().for_each(|&x| w.f64(x));
        }
    }
    w.0
}

/// The model back from [`encode`]'s bytes, checked.
pub fn decode(bytes: &[u8]) -> Result<Model, PacketError> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(MAGIC.len())? != MAGIC {
        return Err(PacketError(
            "it is not a model packet of this version".into(),
        ));
    }
    let n = r.count(29)?;
    let mut positions = Vec::with_capacity(n);
    for _ in 0..n {
        let p = DVec3::new(r.f64()?, r.f64()?, r.f64()?);
        if !p.is_finite() {
            return Err(PacketError("a position is not finite".into()));
        }
        positions.push(p);
    }
    let mut raw_parts = Vec::with_capacity(n);
    let mut vertex_role = Vec::with_capacity(n);
    for _ in 0..n {
        raw_parts.push(r.u32()?);
        vertex_role.push(match r.take(1)?[0] {
            0 => VertexRole::Contour,
            1 => VertexRole::Seam,
            2 => VertexRole::Interior,
            3 => VertexRole::Joining,
            v => return Err(PacketError(format!("{v} is not a vertex role"))),
        });
    }
    let np = r.count(36)?;
    let mut parts = Vec::with_capacity(np);
    for _ in 0..np {
        let (name, sketch_index, inflation, stiffness) =
            (r.str()?, r.u32()? as usize, r.f64()?, r.f64()?);
        let (amplitude, beats) = (r.f64()?, r.u32()?);
        let breathing = if beats == 0 {
            None
        } else {
            Some(
                crate::sketch::breathing::Breathing::new(amplitude, beats)
                    .map_err(|e| PacketError(format!("part {name}: {e}")))?,
            )
        };
        parts.push(ModelPart {
            name,
            sketch_index,
            inflation,
            stiffness,
            breathing,
        });
    }
    if raw_parts.iter().any(|&p| p as usize >= np.max(1)) {
        return Err(PacketError(
            "a vertex names a part that is not there".into(),
        ));
    }
    let ns = r.count(5)?;
    let mut surfaces = Vec::with_capacity(ns);
    for _ in 0..ns {
        surfaces.push(Surface {
            part: r.index(np, "part")? as usize,
            side: r.side()?,
        });
    }
    let nf = r.count(16)?;
    let mut faces = Vec::with_capacity(nf);
    let mut face_surface = Vec::with_capacity(nf);
    for _ in 0..nf {
        faces.push([
            r.index(n, "vertex")?,
            r.index(n, "vertex")?,
            r.index(n, "vertex")?,
        ]);
        face_surface.push(r.index(ns, "surface")?);
    }
    let nseams = r.count(13)?;
    let mut seams = Vec::with_capacity(nseams);
    for _ in 0..nseams {
        let child = r.index(np, "part")? as usize;
        let host = r.index(np, "part")? as usize;
        let side = r.side()?;
        let k = r.count(4)?;
        let vertices = (0..k)
            .map(|_| r.index(n, "vertex"))
            .collect::<Result<_, _>>()?;
        let k = r.count(4)?;
        let closed = (0..k)
            .map(|_| r.index(n, "vertex"))
            .collect::<Result<_, _>>()?;
        seams.push(Seam {
            child,
            host,
            side,
            vertices,
            closed,
        });
    }
    let na = r.count(13)?;
    let mut attachments = Vec::with_capacity(na);
    for _ in 0..na {
        let part = r.index(np, "part")? as usize;
        let host = r.index(np, "part")? as usize;
        let host_side = r.side()?;
        let k = r.count(32)?;
        let mut anchors = Vec::with_capacity(k);
        for _ in 0..k {
            let v = r.index(n, "vertex")?;
            let f = r.index(nf, "face")?;
            let b = [r.f64()?, r.f64()?, r.f64()?];
            anchors.push((v, f, b));
        }
        attachments.push(Attachment {
            part,
            host,
            host_side,
            anchors,
        });
    }
    if r.at != bytes.len() {
        return Err(PacketError("there is more after the model".into()));
    }
    Ok(Model {
        positions,
        faces,
        face_surface,
        surfaces,
        parts,
        vertex_part: raw_parts,
        vertex_role,
        seams,
        attachments,
    })
}
