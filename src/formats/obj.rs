//! Wavefront OBJ: one vertex list, faces grouped per surface as `g <part>/front|back`; with a
//! texture, `vt` lines (the tracing image's x-ray projection of the rest pose, one per vertex)
//! and a material file naming the image beside it ([`write_mtl`]).

use super::space::{space_from_model, vertex_normals, Space};
use crate::mesh::Model;
use std::fmt::Write;

/// Writes the model in `space`.
pub fn write_obj(model: &Model, space: Space) -> String {
    write_obj_in(model, space_from_model(model, space), space)
}

/// Writes the model through `m` (output from model), labelled as `space`: for frames of one
/// clip, which must share one transform (centred on the rest pose) rather than each its own.
pub fn write_obj_in(model: &Model, m: glam::DMat4, space: Space) -> String {
    write_obj_with(model, m, space, None)
}

/// What a textured OBJ refers to.
#[derive(Debug, Clone, Copy)]
pub struct ObjTexture<'a> {
    /// Per vertex, OBJ's uv (origin bottom-left, v up: `Placement::obj_uv` of the rest xy).
    pub uvs: &'a [[f32; 2]],
    /// The material file's name, beside the OBJ (`mtllib`).
    pub mtl_file: &'a str,
}

/// The material the textured OBJ uses.
pub const MATERIAL: &str = "tracing-image";

/// [`write_obj_in`], textured when `texture` is given (faces `v/vt/vn`, `usemtl`); a uv list
/// of the wrong length writes the model untextured rather than a file that points past its
/// `vt` lines.
pub fn write_obj_with(
    model: &Model,
    m: glam::DMat4,
    space: Space,
    texture: Option<ObjTexture<'_>>,
) -> String {
    let texture = texture.filter(|t| t.uvs.len() == model.positions.len());
    let positions: Vec<_> = model
        .positions
        .iter()
        .map(|p| m.transform_point3(*p))
        .collect();
    let normals = vertex_normals(&positions, &model.faces);
    let mut s = String::with_capacity(model.positions.len() * 64 + model.faces.len() * 32);
    let units = match space {
        Space::Canvas => "canvas px, x right, y down, z into the screen",
        Space::Export => "metres, +Y up, +Z toward the viewer, centred",
    };
    let _ = writeln!(s, "# Monster Mash model ({units})");
    if let Some(t) = texture {
        let _ = writeln!(s, "mtllib {}", t.mtl_file);
    }
    for p in &positions {
        let _ = writeln!(s, "v {:.6} {:.6} {:.6}", p.x, p.y, p.z);
    }
    for n in &normals {
        let _ = writeln!(s, "vn {:.6} {:.6} {:.6}", n.x, n.y, n.z);
    }
    if let Some(t) = texture {
        for [u, v] in t.uvs {
            let _ = writeln!(s, "vt {u:.6} {v:.6}");
        }
        let _ = writeln!(s, "usemtl {MATERIAL}");
    }
    for (si, surface) in model.surfaces.iter().enumerate() {
        let _ = writeln!(
            s,
            "g {}/{}",
            model.parts[surface.part].name,
            surface.side.name()
        );
        for (f, _) in model
            .faces
            .iter()
            .zip(&model.face_surface)
            .filter(|(_, &fs)| fs as usize == si)
        {
            let [a, b, c] = f.map(|v| v + 1);
            if texture.is_some() {
                let _ = writeln!(s, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
            } else {
                let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}");
            }
        }
    }
    s
}

/// The material file of a textured OBJ: one unlit-white material whose diffuse map is
/// `image_file` (beside it).
pub fn write_mtl(image_file: &str) -> String {
    format!(
        "# Monster Mash material: the tracing image, projected front and back\n\
         newmtl {MATERIAL}\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\n\
         map_Ka {image_file}\nmap_Kd {image_file}\n"
    )
}

/// Vertices, faces and (group name, face count) pairs.
pub type ObjContents = (Vec<glam::DVec3>, Vec<[u32; 3]>, Vec<(String, usize)>);

/// Reads back the vertices, faces and group names of an OBJ this module wrote (for tests and
/// round trips; not a general OBJ reader).
pub fn read_obj(text: &str) -> ObjContents {
    let mut v = Vec::new();
    let mut f = Vec::new();
    let mut groups: Vec<(String, usize)> = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.filter_map(|t| t.parse().ok()).collect();
                if c.len() >= 3 {
                    v.push(glam::DVec3::new(c[0], c[1], c[2]));
                }
            }
            Some("f") => {
                let idx: Vec<u32> = it
                    .filter_map(|t| t.split('/').next()?.parse::<u32>().ok())
                    .map(|i| i - 1)
                    .collect();
                if idx.len() == 3 {
                    f.push([idx[0], idx[1], idx[2]]);
                    if let Some(g) = groups.last_mut() {
                        g.1 += 1;
                    }
                }
            }
            Some("g") => groups.push((it.collect::<Vec<_>>().join(" "), 0)),
            _ => {}
        }
    }
    (v, f, groups)
}
