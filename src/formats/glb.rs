//! Binary glTF 2.0: one buffer with positions, normals and 32-bit indices (no 65,535-vertex
//! limit), one node per part surface named `<part>/front|back`, all sharing the vertex data.

use super::space::{space_from_model, vertex_normals, Space};
use crate::mesh::Model;
use gltf_json as json;
use json::validation::{Checked, USize64};
use std::borrow::Cow;

fn view(
    root: &mut json::Root,
    offset: usize,
    len: usize,
    target: json::buffer::Target,
) -> json::Index<json::buffer::View> {
    root.push(json::buffer::View {
        buffer: json::Index::new(0),
        byte_length: USize64(len as u64),
        byte_offset: Some(USize64(offset as u64)),
        byte_stride: None,
        name: None,
        target: Some(Checked::Valid(target)),
        extensions: None,
        extras: Default::default(),
    })
}

fn accessor(
    root: &mut json::Root,
    view: json::Index<json::buffer::View>,
    count: usize,
    component: json::accessor::ComponentType,
    type_: json::accessor::Type,
    minmax: Option<([f32; 3], [f32; 3])>,
) -> json::Index<json::Accessor> {
    root.push(json::Accessor {
        buffer_view: Some(view),
        byte_offset: Some(USize64(0)),
        count: USize64(count as u64),
        component_type: Checked::Valid(json::accessor::GenericComponentType(component)),
        extensions: None,
        extras: Default::default(),
        type_: Checked::Valid(type_),
        min: minmax.map(|m| json::Value::from(m.0.to_vec())),
        max: minmax.map(|m| json::Value::from(m.1.to_vec())),
        name: None,
        normalized: false,
        sparse: None,
    })
}

/// Writes the model in `space` as a `.glb` byte vector.
pub fn write_glb(model: &Model, space: Space) -> Result<Vec<u8>, String> {
    let m = space_from_model(model, space);
    let positions: Vec<glam::DVec3> = model
        .positions
        .iter()
        .map(|p| m.transform_point3(*p))
        .collect();
    let normals = vertex_normals(&positions, &model.faces);
    let mut bin: Vec<u8> = Vec::new();
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in &positions {
        let q = p.as_vec3().to_array();
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
        for c in q {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let pos_len = bin.len();
    for n in &normals {
        for c in n.as_vec3().to_array() {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let mut root = json::Root {
        asset: json::Asset {
            copyright: None,
            extensions: None,
            extras: Default::default(),
            generator: Some("monster-mash (Rust)".into()),
            min_version: None,
            version: "2.0".into(),
        },
        ..Default::default()
    };
    let n = positions.len();
    let pv = view(&mut root, 0, pos_len, json::buffer::Target::ArrayBuffer);
    let nv = view(
        &mut root,
        pos_len,
        pos_len,
        json::buffer::Target::ArrayBuffer,
    );
    let pa = accessor(
        &mut root,
        pv,
        n,
        json::accessor::ComponentType::F32,
        json::accessor::Type::Vec3,
        (n > 0).then_some((lo, hi)),
    );
    let na = accessor(
        &mut root,
        nv,
        n,
        json::accessor::ComponentType::F32,
        json::accessor::Type::Vec3,
        None,
    );
    let mut nodes = Vec::new();
    for (si, surface) in model.surfaces.iter().enumerate() {
        let start = bin.len();
        let mut count = 0;
        for (f, _) in model
            .faces
            .iter()
            .zip(&model.face_surface)
            .filter(|(_, &fs)| fs as usize == si)
        {
            for &v in f {
                bin.extend_from_slice(&v.to_le_bytes());
            }
            count += 3;
        }
        if count == 0 {
            continue;
        }
        let iv = view(
            &mut root,
            start,
            bin.len() - start,
            json::buffer::Target::ElementArrayBuffer,
        );
        let ia = accessor(
            &mut root,
            iv,
            count,
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            None,
        );
        let name = format!("{}/{}", model.parts[surface.part].name, surface.side.name());
        let mut attributes = std::collections::BTreeMap::new();
        attributes.insert(Checked::Valid(json::mesh::Semantic::Positions), pa);
        attributes.insert(Checked::Valid(json::mesh::Semantic::Normals), na);
        let mesh = root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(ia),
                material: None,
                mode: Checked::Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        nodes.push(root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name),
            ..Default::default()
        }));
    }
    finish(root, bin, nodes)
}

/// Pads the binary chunk to 4 bytes, adds its buffer (when there is one) and the scene of
/// `nodes`, and writes the GLB container: the end of every GLB this crate writes.
pub(crate) fn finish(
    mut root: json::Root,
    mut bin: Vec<u8>,
    nodes: Vec<json::Index<json::Node>>,
) -> Result<Vec<u8>, String> {
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    if !bin.is_empty() {
        root.push(json::Buffer {
            byte_length: USize64(bin.len() as u64),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
    }
    let scene = root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: None,
        nodes,
    });
    root.scene = Some(scene);
    let json_text = json::serialize::to_vec(&root).map_err(|e| e.to_string())?;
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: Cow::Owned(json_text),
        bin: (!bin.is_empty()).then_some(Cow::Owned(bin)),
    };
    glb.to_vec().map_err(|e| e.to_string())
}
