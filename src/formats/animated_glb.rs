//! The baked loop as an animated binary glTF: morph targets with per-target normals and one
//! weights animation, one node per part side (`<part>/front|back`) with a material per part.
//!
//! Encoding (see `docs/ARCHITECTURE.md`, "Exports", for the measurements behind it):
//! - the base mesh is the clip's first frame, in float positions and normals;
//! - the targets are a low-rank basis of the frame deltas ([`super::morph_basis`]), far fewer
//!   than frames, and the animation's keyframes (one per frame, the last equal to the first)
//!   hold each frame's weights: a player interpolating them linearly reproduces the baked
//!   positions within the tolerance at every frame and loops without a jump;
//! - targets are stored as normalized int16 positions and int8 normals (`KHR_mesh_quantization`,
//!   listed as required) unless floats are asked for, densely or as sparse accessors over the
//!   vertices that move, whichever is smaller, and as accessors without data where a part side
//!   does not move in a target at all;
//! - with a texture ([`AnimatedGlbOptions::texture`]: the tracing image, the paper's x-ray
//!   projection, [`super::texture`]), every side has `TEXCOORD_0` from its rest xy and every
//!   material the image (embedded as given, PNG or JPEG) as `baseColorTexture`;
//! - each part side has its own vertices (the vertices it shares with another side are
//!   repeated; all sides use the same basis rows for them, so the mesh stays closed in every
//!   frame) and indices of 16 bits where it has fewer than 65,535 vertices, else 32.
//!
//! Everything is derived from the clip alone with no clock or randomness: the same clip gives
//! the same bytes.

use super::morph_basis::{fit, BasisOptions, Encoding, MorphBasis};
use super::space::{space_from_model, vertex_normals, Space};
use super::texture::Texture;
use crate::bake::BakedClip;
use crate::mesh::Model;
use glam::{DMat4, DVec3};
use gltf_json as json;
use json::validation::{Checked, USize64};

/// The most morph targets written (players blend every target each frame; 32 is far more than
/// a loop of one or two motions needs at 0.1 px).
pub const MAX_TARGETS: usize = 32;
/// Default largest position error of any vertex in any frame (model px; 1 px = 0.01 m in
/// export space): a quarter of a canvas pixel, below what a converged bake itself differs by
/// from a more tightly converged one (~0.5 px), and 10 instead of 17 targets on the quadruped.
pub const DEFAULT_TOLERANCE_PX: f64 = 0.25;

#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedGlbOptions {
    pub space: Space,
    /// Largest position error allowed (model px).
    pub tolerance_px: f64,
    pub max_targets: usize,
    /// int16/int8 targets (`KHR_mesh_quantization`); `false` writes floats (about twice the
    /// size, for readers without the extension).
    pub quantize: bool,
    /// The tracing image as the model's texture (UVs from the rest pose's xy); `None` writes
    /// the part colours alone.
    pub texture: Option<Texture>,
}

impl Default for AnimatedGlbOptions {
    fn default() -> Self {
        AnimatedGlbOptions {
            space: Space::Export,
            tolerance_px: DEFAULT_TOLERANCE_PX,
            max_targets: MAX_TARGETS,
            quantize: true,
            texture: None,
        }
    }
}

/// A written file and what went into it.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedGlb {
    pub bytes: Vec<u8>,
    /// Morph targets.
    pub targets: usize,
    /// Keyframes (frames + the closing one).
    pub keyframes: usize,
    /// Largest position error of the decoded file against the baked frames (model px).
    pub max_error_px: f64,
    /// Largest angle between decoded and baked normals (degrees).
    pub max_normal_error_deg: f64,
    pub warnings: Vec<String>,
}

/// Writes `clip` as an animated GLB. The space is centred on the clip's settled rest pose, the
/// same for every frame (and for a pose exported alone), so nothing jitters.
pub fn write_animated_glb(
    clip: &BakedClip,
    options: &AnimatedGlbOptions,
) -> Result<AnimatedGlb, String> {
    if clip.frames.is_empty() || clip.times_s.len() != clip.frames.len() {
        return Err("the clip has no frames, or not one time per frame".into());
    }
    let out_from_model = space_from_model(&clip.model, options.space);
    let per_px = units_per_px(options.space);
    let frames: Vec<Vec<DVec3>> = clip.frames[..clip.frame_count().max(1)]
        .iter()
        .map(|f| {
            f.iter()
                .map(|p| out_from_model.transform_point3(*p))
                .collect()
        })
        .collect();
    if frames.iter().any(|f| f.len() != clip.model.vertex_count()) {
        return Err("the baked frames do not match the model".into());
    }
    let normals: Vec<Vec<DVec3>> = frames
        .iter()
        .map(|f| vertex_normals(f, &clip.model.faces))
        .collect();
    let basis = fit(
        &frames,
        &normals,
        &BasisOptions {
            tolerance: options.tolerance_px * per_px,
            max_targets: options.max_targets.clamp(1, MAX_TARGETS),
            quantize: options.quantize,
        },
    )?;
    let mut warnings = Vec::new();
    if basis.capped {
        warnings.push(format!(
            "the loop has more independent motion than {} morph targets hold: vertices are off \
             by up to {:.2} px",
            basis.target_count(),
            basis.max_error / per_px
        ));
    }
    let times: Vec<f32> = clip.times_s.iter().map(|&t| t as f32).collect();
    let uvs = options
        .texture
        .as_ref()
        .map(|t| (t, t.placement.uvs(&clip.model.positions)));
    let bytes = encode(
        &clip.model,
        &frames[0],
        &normals[0],
        &basis,
        &times,
        uvs.as_ref().map(|(t, uv)| (*t, uv.as_slice())),
    )?;
    Ok(AnimatedGlb {
        bytes,
        targets: basis.target_count(),
        keyframes: if basis.target_count() > 0 {
            times.len()
        } else {
            0
        },
        max_error_px: basis.max_error / per_px,
        max_normal_error_deg: basis.max_normal_error_deg,
        warnings,
    })
}

/// Writes one pose (no animation) with the same nodes and materials, in the space of
/// `space_from_model` (e.g. centred on the rest pose, so it lands where the clip has it).
/// `texture`: the texture and the rest positions (model px) its UVs are projected from (the
/// pose's own positions would make the image slide over the surface).
pub fn write_pose_glb(
    model: &Model,
    out_from_model: DMat4,
    texture: Option<(&Texture, &[DVec3])>,
) -> Result<Vec<u8>, String> {
    let positions: Vec<DVec3> = model
        .positions
        .iter()
        .map(|p| out_from_model.transform_point3(*p))
        .collect();
    let normals = vertex_normals(&positions, &model.faces);
    let basis = MorphBasis {
        positions: Vec::new(),
        position_encodings: Vec::new(),
        normals: Vec::new(),
        normal_encoding: Encoding::Float,
        weights: Vec::new(),
        max_error: 0.0,
        max_normal_error_deg: 0.0,
        capped: false,
    };
    if texture.is_some_and(|(_, rest)| rest.len() != model.vertex_count()) {
        return Err("the rest positions do not match the posed model".into());
    }
    let uvs = texture.map(|(t, rest)| (t, t.placement.uvs(rest)));
    encode(
        model,
        &positions,
        &normals,
        &basis,
        &[],
        uvs.as_ref().map(|(t, uv)| (*t, uv.as_slice())),
    )
}

/// Model px → output units.
fn units_per_px(space: Space) -> f64 {
    match space {
        Space::Canvas => 1.0,
        Space::Export => super::space::METRES_PER_PX,
    }
}

/// The buffer views, one per layout of data (accessors of one layout share a view; vertex
/// views hold several accessors, so they need a stride, elements padded to 4 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// f32 VEC3: base positions and normals, float targets.
    Stride12 = 0,
    /// int16 VEC3 targets.
    Stride8 = 1,
    /// int8 VEC3 targets.
    Stride4 = 2,
    Index = 3,
    /// Sparse indices and values (no stride, no target).
    Sparse = 4,
    /// Animation times and weights.
    Animation = 5,
    /// f32 VEC2 texture coordinates.
    Uv = 6,
    /// The embedded image's bytes.
    Image = 7,
}

const KINDS: usize = 8;

impl Kind {
    fn of(e: Encoding) -> Kind {
        match e {
            Encoding::Float => Kind::Stride12,
            Encoding::Short => Kind::Stride8,
            Encoding::Byte => Kind::Stride4,
        }
    }
}

struct Buffers {
    chunks: [Vec<u8>; KINDS],
}

impl Buffers {
    /// Appends `bytes` to `kind`'s view (4-byte aligned) and returns their offset in it.
    fn put(&mut self, kind: Kind, bytes: &[u8]) -> usize {
        let c = &mut self.chunks[kind as usize];
        while !c.len().is_multiple_of(4) {
            c.push(0);
        }
        let at = c.len();
        c.extend_from_slice(bytes);
        at
    }
}

fn view_index(kind: Kind) -> json::Index<json::buffer::View> {
    json::Index::new(kind as u32)
}

fn component(c: json::accessor::ComponentType) -> Checked<json::accessor::GenericComponentType> {
    Checked::Valid(json::accessor::GenericComponentType(c))
}

fn accessor(
    count: usize,
    c: json::accessor::ComponentType,
    type_: json::accessor::Type,
) -> json::Accessor {
    json::Accessor {
        buffer_view: None,
        byte_offset: None,
        count: USize64(count as u64),
        component_type: component(c),
        extensions: None,
        extras: Default::default(),
        type_: Checked::Valid(type_),
        min: None,
        max: None,
        name: None,
        normalized: false,
        sparse: None,
    }
}

fn vec3_bounds(values: impl Iterator<Item = [f64; 3]>) -> (json::Value, json::Value) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for v in values {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    for k in 0..3 {
        if lo[k] > hi[k] {
            lo[k] = 0.0;
            hi[k] = 0.0;
        }
    }
    (
        json::Value::from(lo.to_vec()),
        json::Value::from(hi.to_vec()),
    )
}

/// One target attribute of one part side: values per local vertex as stored.
fn target_accessor(
    root: &mut json::Root,
    buffers: &mut Buffers,
    values: &[[f32; 3]],
    enc: Encoding,
    with_bounds: bool,
) -> json::Index<json::Accessor> {
    use json::accessor::ComponentType as C;
    let n = values.len();
    let stored: Vec<[i64; 3]> = values
        .iter()
        .map(|v| match enc.scale() {
            Some(s) => v.map(|x| (x * s).round() as i64),
            None => [0; 3],
        })
        .collect();
    let nonzero: Vec<usize> = (0..n).filter(|&i| values[i] != [0.0; 3]).collect();
    let (ctype, elem, dense_elem) = match enc {
        Encoding::Float => (C::F32, 12, 12),
        Encoding::Short => (C::I16, 6, 8),
        Encoding::Byte => (C::I8, 3, 4),
    };
    let encode_value = |i: usize, out: &mut Vec<u8>, pad: bool| match enc {
        Encoding::Float => {
            for x in values[i] {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        Encoding::Short => {
            for x in stored[i] {
                out.extend_from_slice(&(x as i16).to_le_bytes());
            }
            if pad {
                out.extend_from_slice(&[0, 0]);
            }
        }
        Encoding::Byte => {
            for x in stored[i] {
                out.push(x as i8 as u8);
            }
            if pad {
                out.push(0);
            }
        }
    };
    let mut a = accessor(n, ctype, json::accessor::Type::Vec3);
    a.normalized = enc != Encoding::Float;
    if with_bounds {
        let (lo, hi) = match enc {
            Encoding::Float => vec3_bounds(values.iter().map(|v| v.map(f64::from))),
            _ => vec3_bounds(stored.iter().map(|v| v.map(|x| x as f64))),
        };
        a.min = Some(lo);
        a.max = Some(hi);
    }
    let index_size = if n <= u16::MAX as usize + 1 { 2 } else { 4 };
    let sparse_bytes = nonzero.len() * (index_size + elem) + 8;
    let dense_bytes = n * dense_elem;
    if nonzero.is_empty() {
        // No data: an accessor without a view reads as zeros.
    } else if sparse_bytes < dense_bytes {
        let mut idx = Vec::with_capacity(nonzero.len() * index_size);
        for &i in &nonzero {
            if index_size == 2 {
                idx.extend_from_slice(&(i as u16).to_le_bytes());
            } else {
                idx.extend_from_slice(&(i as u32).to_le_bytes());
            }
        }
        let mut vals = Vec::with_capacity(nonzero.len() * elem);
        for &i in &nonzero {
            encode_value(i, &mut vals, false);
        }
        let idx_at = buffers.put(Kind::Sparse, &idx);
        let val_at = buffers.put(Kind::Sparse, &vals);
        a.sparse = Some(json::accessor::sparse::Sparse {
            count: USize64(nonzero.len() as u64),
            indices: json::accessor::sparse::Indices {
                buffer_view: view_index(Kind::Sparse),
                byte_offset: USize64(idx_at as u64),
                component_type: Checked::Valid(json::accessor::IndexComponentType(
                    if index_size == 2 { C::U16 } else { C::U32 },
                )),
                extensions: None,
                extras: Default::default(),
            },
            values: json::accessor::sparse::Values {
                buffer_view: view_index(Kind::Sparse),
                byte_offset: USize64(val_at as u64),
                extensions: None,
                extras: Default::default(),
            },
            extensions: None,
            extras: Default::default(),
        });
    } else {
        let mut data = Vec::with_capacity(dense_bytes);
        for i in 0..n {
            encode_value(i, &mut data, true);
        }
        let at = buffers.put(Kind::of(enc), &data);
        a.buffer_view = Some(view_index(Kind::of(enc)));
        a.byte_offset = Some(USize64(at as u64));
    }
    root.push(a)
}

/// The whole file: base frame `base`/`base_normals` (output space), `basis` targets, and
/// keyframes at `times` (s) when there are targets; `texture` with a uv per model vertex.
fn encode(
    model: &Model,
    base: &[DVec3],
    base_normals: &[DVec3],
    basis: &MorphBasis,
    times: &[f32],
    texture: Option<(&Texture, &[[f32; 2]])>,
) -> Result<Vec<u8>, String> {
    use json::accessor::ComponentType as C;
    use json::accessor::Type as T;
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
    let mut buffers = Buffers {
        chunks: Default::default(),
    };
    let k_targets = basis.target_count();
    let animated = k_targets > 0 && times.len() >= 2;
    if texture.is_some_and(|(_, uv)| uv.len() != base.len()) {
        return Err("the texture coordinates do not match the model".into());
    }
    // The image, embedded as given, sampled linearly and clamped at its edges (the canvas
    // around a fitted image takes the colour of its border, not a repeat of it).
    let texture_info = texture.map(|(t, _)| {
        // The image is the only thing in its view.
        buffers.put(Kind::Image, &t.image.bytes);
        let image = root.push(json::Image {
            buffer_view: Some(view_index(Kind::Image)),
            mime_type: Some(json::image::MimeType(t.image.mime.clone())),
            name: Some("tracing image".into()),
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        let sampler = root.push(json::texture::Sampler {
            mag_filter: Some(Checked::Valid(json::texture::MagFilter::Linear)),
            min_filter: Some(Checked::Valid(json::texture::MinFilter::Linear)),
            name: None,
            wrap_s: Checked::Valid(json::texture::WrappingMode::ClampToEdge),
            wrap_t: Checked::Valid(json::texture::WrappingMode::ClampToEdge),
            extensions: None,
            extras: Default::default(),
        });
        let texture = root.push(json::Texture {
            name: None,
            sampler: Some(sampler),
            source: image,
            extensions: None,
            extras: Default::default(),
        });
        json::texture::Info {
            index: texture,
            tex_coord: 0,
            extensions: None,
            extras: Default::default(),
        }
    });
    // A material per part that has faces: its colour, or white under the texture.
    let mut material_of = vec![None; model.parts.len()];
    for s in &model.surfaces {
        if material_of[s.part].is_none() {
            let [r, g, b] = match texture_info {
                Some(_) => [1.0; 3],
                None => super::palette::part_color(s.part),
            };
            material_of[s.part] = Some(root.push(json::Material {
                name: Some(model.parts[s.part].name.clone()),
                pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                    base_color_factor: json::material::PbrBaseColorFactor([r, g, b, 1.0]),
                    base_color_texture: texture_info.clone(),
                    metallic_factor: json::material::StrengthFactor(0.0),
                    roughness_factor: json::material::StrengthFactor(0.6),
                    ..Default::default()
                },
                ..Default::default()
            }));
        }
    }
    let mut faces_of: Vec<Vec<[u32; 3]>> = vec![Vec::new(); model.surfaces.len()];
    for (f, &s) in model.faces.iter().zip(&model.face_surface) {
        if let Some(list) = faces_of.get_mut(s as usize) {
            list.push(*f);
        }
    }
    let mut nodes = Vec::new();
    let mut animated_nodes = Vec::new();
    for (si, surface) in model.surfaces.iter().enumerate() {
        let faces = &faces_of[si];
        if faces.is_empty() {
            continue;
        }
        // This side's vertices, in the model's order.
        let mut local = vec![u32::MAX; base.len()];
        let mut verts: Vec<usize> = faces.iter().flatten().map(|&v| v as usize).collect();
        verts.sort_unstable();
        verts.dedup();
        if verts.last().is_some_and(|&v| v >= base.len()) {
            return Err("a face refers to a vertex the model does not have".into());
        }
        for (l, &v) in verts.iter().enumerate() {
            local[v] = l as u32;
        }
        let n = verts.len();
        let mut data = Vec::with_capacity(n * 12);
        for &v in &verts {
            for c in base[v].as_vec3().to_array() {
                data.extend_from_slice(&c.to_le_bytes());
            }
        }
        let at = buffers.put(Kind::Stride12, &data);
        let mut pa = accessor(n, C::F32, T::Vec3);
        pa.buffer_view = Some(view_index(Kind::Stride12));
        pa.byte_offset = Some(USize64(at as u64));
        let (lo, hi) = vec3_bounds(verts.iter().map(|&v| {
            let p = base[v].as_vec3();
            [p.x as f64, p.y as f64, p.z as f64]
        }));
        pa.min = Some(lo);
        pa.max = Some(hi);
        let pa = root.push(pa);
        let mut data = Vec::with_capacity(n * 12);
        for &v in &verts {
            for c in base_normals[v]
                .as_vec3()
                .normalize_or(glam::Vec3::Z)
                .to_array()
            {
                data.extend_from_slice(&c.to_le_bytes());
            }
        }
        let at = buffers.put(Kind::Stride12, &data);
        let mut na = accessor(n, C::F32, T::Vec3);
        na.buffer_view = Some(view_index(Kind::Stride12));
        na.byte_offset = Some(USize64(at as u64));
        let na = root.push(na);
        let ta = texture.map(|(_, uv)| {
            let mut data = Vec::with_capacity(n * 8);
            for &v in &verts {
                for c in uv[v] {
                    data.extend_from_slice(&c.to_le_bytes());
                }
            }
            let at = buffers.put(Kind::Uv, &data);
            let mut ta = accessor(n, C::F32, T::Vec2);
            ta.buffer_view = Some(view_index(Kind::Uv));
            ta.byte_offset = Some(USize64(at as u64));
            root.push(ta)
        });
        let wide = n > u16::MAX as usize;
        let mut data = Vec::with_capacity(faces.len() * 3 * if wide { 4 } else { 2 });
        for &v in faces.iter().flatten() {
            let l = local[v as usize];
            if wide {
                data.extend_from_slice(&l.to_le_bytes());
            } else {
                data.extend_from_slice(&(l as u16).to_le_bytes());
            }
        }
        let at = buffers.put(Kind::Index, &data);
        let mut ia = accessor(
            faces.len() * 3,
            if wide { C::U32 } else { C::U16 },
            T::Scalar,
        );
        ia.buffer_view = Some(view_index(Kind::Index));
        ia.byte_offset = Some(USize64(at as u64));
        let ia = root.push(ia);
        // Targets, unless this side does not move in any of them.
        let moves = animated
            && (0..k_targets).any(|k| {
                verts
                    .iter()
                    .any(|&v| basis.positions[k][v] != [0.0; 3] || basis.normals[k][v] != [0.0; 3])
            });
        let targets = if moves {
            let mut t = Vec::with_capacity(k_targets);
            for k in 0..k_targets {
                let p: Vec<[f32; 3]> = verts.iter().map(|&v| basis.positions[k][v]).collect();
                let nn: Vec<[f32; 3]> = verts.iter().map(|&v| basis.normals[k][v]).collect();
                let positions = target_accessor(
                    &mut root,
                    &mut buffers,
                    &p,
                    basis.position_encodings[k],
                    true,
                );
                let normals =
                    target_accessor(&mut root, &mut buffers, &nn, basis.normal_encoding, false);
                t.push(json::mesh::MorphTarget {
                    positions: Some(positions),
                    normals: Some(normals),
                    tangents: None,
                });
            }
            Some(t)
        } else {
            None
        };
        let name = format!("{}/{}", model.parts[surface.part].name, surface.side.name());
        let mut attributes = std::collections::BTreeMap::new();
        attributes.insert(Checked::Valid(json::mesh::Semantic::Positions), pa);
        attributes.insert(Checked::Valid(json::mesh::Semantic::Normals), na);
        if let Some(ta) = ta {
            attributes.insert(Checked::Valid(json::mesh::Semantic::TexCoords(0)), ta);
        }
        let mesh = root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(ia),
                material: material_of[surface.part],
                mode: Checked::Valid(json::mesh::Mode::Triangles),
                targets: targets.clone(),
            }],
            weights: targets.as_ref().map(|_| basis.weights[0].clone()),
        });
        let node = root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name),
            ..Default::default()
        });
        nodes.push(node);
        if targets.is_some() {
            animated_nodes.push(node);
        }
    }
    if !animated_nodes.is_empty() {
        let mut data = Vec::with_capacity(times.len() * 4);
        for t in times {
            data.extend_from_slice(&t.to_le_bytes());
        }
        let at = buffers.put(Kind::Animation, &data);
        let mut input = accessor(times.len(), C::F32, T::Scalar);
        input.buffer_view = Some(view_index(Kind::Animation));
        input.byte_offset = Some(USize64(at as u64));
        input.min = Some(json::Value::from(vec![times[0]]));
        input.max = Some(json::Value::from(vec![times[times.len() - 1]]));
        let input = root.push(input);
        let mut data = Vec::with_capacity(times.len() * k_targets * 4);
        for j in 0..times.len() {
            let w = basis.weights.get(j).ok_or("fewer weights than keyframes")?;
            for x in w {
                data.extend_from_slice(&x.to_le_bytes());
            }
        }
        let at = buffers.put(Kind::Animation, &data);
        let mut output = accessor(times.len() * k_targets, C::F32, T::Scalar);
        output.buffer_view = Some(view_index(Kind::Animation));
        output.byte_offset = Some(USize64(at as u64));
        let output = root.push(output);
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        for &node in &animated_nodes {
            // One sampler per channel (they share the accessors): each channel its own, as
            // some readers expect.
            samplers.push(json::animation::Sampler {
                extensions: None,
                extras: Default::default(),
                input,
                interpolation: Checked::Valid(json::animation::Interpolation::Linear),
                output,
            });
            channels.push(json::animation::Channel {
                sampler: json::Index::new(samplers.len() as u32 - 1),
                target: json::animation::Target {
                    extensions: None,
                    extras: Default::default(),
                    node,
                    path: Checked::Valid(json::animation::Property::MorphTargetWeights),
                },
                extensions: None,
                extras: Default::default(),
            });
        }
        root.push(json::Animation {
            extensions: None,
            extras: Default::default(),
            channels,
            name: Some("loop".into()),
            samplers,
        });
        if basis.normal_encoding != Encoding::Float
            || basis
                .position_encodings
                .iter()
                .any(|&e| e != Encoding::Float)
        {
            root.extensions_used = vec!["KHR_mesh_quantization".into()];
            root.extensions_required = vec!["KHR_mesh_quantization".into()];
        }
    }
    // Lay the views out in one buffer and point the accessors at their real indices.
    let mut bin = Vec::new();
    let mut real = [None; KINDS];
    let strides = [Some(12), Some(8), Some(4), None, None, None, Some(8), None];
    let view_targets = [
        Some(json::buffer::Target::ArrayBuffer),
        Some(json::buffer::Target::ArrayBuffer),
        Some(json::buffer::Target::ArrayBuffer),
        Some(json::buffer::Target::ElementArrayBuffer),
        None,
        None,
        Some(json::buffer::Target::ArrayBuffer),
        None,
    ];
    for k in 0..KINDS {
        let chunk = &buffers.chunks[k];
        if chunk.is_empty() {
            continue;
        }
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        real[k] = Some(root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64(chunk.len() as u64),
            byte_offset: Some(USize64(bin.len() as u64)),
            byte_stride: strides[k].map(json::buffer::Stride),
            name: None,
            target: view_targets[k].map(Checked::Valid),
            extensions: None,
            extras: Default::default(),
        }));
        bin.extend_from_slice(chunk);
    }
    let remap =
        |v: json::Index<json::buffer::View>| -> Result<json::Index<json::buffer::View>, String> {
            real.get(v.value())
                .copied()
                .flatten()
                .ok_or_else(|| "an accessor points at an empty view".to_string())
        };
    for a in &mut root.accessors {
        if let Some(v) = a.buffer_view {
            a.buffer_view = Some(remap(v)?);
        }
        if let Some(s) = &mut a.sparse {
            s.indices.buffer_view = remap(s.indices.buffer_view)?;
            s.values.buffer_view = remap(s.values.buffer_view)?;
        }
    }
    for i in &mut root.images {
        if let Some(v) = i.buffer_view {
            i.buffer_view = Some(remap(v)?);
        }
    }
    super::glb::finish(root, bin, nodes)
}
