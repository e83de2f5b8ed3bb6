//! The tracing image as the model's texture (the paper's x-ray projection): UVs of known
//! points, the textured GLB (accessor counts and bounds, UVs from the rest xy on front and back,
//! the image embedded as given), the textured OBJ (`vt`, material, image beside it, from `mm`),
//! and the look settings in the project file (round trip, old files, bad values).

mod common;

use common::mm;

use glam::DVec2;
use monster_mash::bake::{bake_loop, BakeParams};
use monster_mash::formats::animated_glb::{write_animated_glb, write_pose_glb, AnimatedGlbOptions};
use monster_mash::formats::obj::{write_mtl, write_obj_with, ObjTexture};
use monster_mash::formats::project::{self, Image, Project};
use monster_mash::formats::space::{space_from_model, Space};
use monster_mash::formats::texture::{Placement, Texture, TextureError};
use monster_mash::reconstruct::ReconstructParams;
use monster_mash::sketch::{format, Side};
use serde_json::Value;

const WALK: &str = include_str!("fixtures/quadruped-walk.json");
/// 100 × 80 px: the left half red, the right half blue (the canvas is 1000 × 800, so it fills
/// it at 10 canvas px per image px).
const TWO_COLOUR: &[u8] = include_bytes!("fixtures/two-colour.png");

fn image() -> Image {
    Image::from_bytes(TWO_COLOUR).expect("a PNG")
}

fn walk_project() -> Project {
    let mut p = Project::from_sketch(format::parse(WALK).expect("fixture parses"));
    p.tracing_image = Some(image());
    p
}

fn texture() -> Texture {
    Texture::of_project(&walk_project()).expect("a texture")
}

/// Dense float accessor `i` of a GLB as rows.
fn floats(json: &Value, bin: &[u8], i: usize) -> Vec<Vec<f32>> {
    let a = &json["accessors"][i];
    assert_eq!(a["componentType"], 5126, "float");
    let n = match a["type"].as_str().unwrap() {
        "VEC2" => 2,
        "VEC3" => 3,
        t => panic!("type {t}"),
    };
    let view = &json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize
        + a["byteOffset"].as_u64().unwrap_or(0) as usize;
    let stride = view["byteStride"].as_u64().map_or(4 * n, |s| s as usize);
    (0..a["count"].as_u64().unwrap() as usize)
        .map(|r| {
            (0..n)
                .map(|c| {
                    let at = start + r * stride + 4 * c;
                    f32::from_le_bytes(bin[at..at + 4].try_into().unwrap())
                })
                .collect()
        })
        .collect()
}

fn parse_glb(bytes: &[u8]) -> (Value, Vec<u8>) {
    let glb = gltf::binary::Glb::from_slice(bytes).expect("a GLB container");
    (
        serde_json::from_slice(&glb.json).expect("JSON chunk"),
        glb.bin.map(|b| b.into_owned()).unwrap_or_default(),
    )
}

#[test]
fn known_canvas_points_map_to_their_place_in_the_image() {
    let t = texture();
    // The image fills the 1000 × 800 canvas exactly: uv = xy / canvas.
    assert_eq!(t.placement.scale, 10.0);
    assert_eq!(t.placement.origin, DVec2::ZERO);
    for (xy, uv) in [
        ((0.0, 0.0), [0.0, 0.0]),
        ((500.0, 400.0), [0.5, 0.5]),
        ((250.0, 600.0), [0.25, 0.75]),
        ((1000.0, 800.0), [1.0, 1.0]),
    ] {
        assert_eq!(t.placement.uv(DVec2::new(xy.0, xy.1)), uv, "{xy:?}");
    }
    // A 2:1 image on the same canvas is letterboxed: 1000 × 500, 150 px above and below.
    let p = Placement::contain(DVec2::new(200.0, 100.0), DVec2::new(1000.0, 800.0)).unwrap();
    assert_eq!(p.uv(DVec2::new(0.0, 150.0)), [0.0, 0.0]);
    assert_eq!(p.uv(DVec2::new(500.0, 400.0)), [0.5, 0.5]);
    assert_eq!(p.uv(DVec2::new(1000.0, 650.0)), [1.0, 1.0]);
    // Without an image there is nothing to texture with, and a damaged header is said so.
    let mut none = walk_project();
    none.tracing_image = None;
    assert_eq!(Texture::of_project(&none), Err(TextureError::NoImage));
    let cut = Image {
        mime: "image/png".into(),
        bytes: TWO_COLOUR[..16].into(),
    };
    assert_eq!(
        Texture::new(&cut, DVec2::new(1000.0, 800.0)),
        Err(TextureError::UnreadableSize)
    );
}

#[test]
fn the_textured_glb_projects_the_rest_pose_onto_front_and_back_and_embeds_the_image() {
    let params = BakeParams {
        reconstruct: ReconstructParams::with_density(30.0),
        fps: 10.0,
        ..Default::default()
    };
    let clip = bake_loop(&walk_project().sketch, &params, &mut |_| true).expect("bakes");
    let t = texture();
    let plain = write_animated_glb(&clip, &AnimatedGlbOptions::default()).unwrap();
    let textured = write_animated_glb(
        &clip,
        &AnimatedGlbOptions {
            texture: Some(t.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    // The texture changes the file, not the animation.
    assert_eq!(textured.targets, plain.targets);
    assert_eq!(textured.max_error_px, plain.max_error_px);
    let (pj, _) = parse_glb(&plain.bytes);
    assert!(pj.get("images").is_none() && pj.get("textures").is_none());
    let (j, bin) = parse_glb(&textured.bytes);
    // The image as given, in a view of its own, typed.
    let img = &j["images"][0];
    assert_eq!(img["mimeType"], "image/png");
    let v = &j["bufferViews"][img["bufferView"].as_u64().unwrap() as usize];
    let at = v["byteOffset"].as_u64().unwrap_or(0) as usize;
    let len = v["byteLength"].as_u64().unwrap() as usize;
    assert_eq!(&bin[at..at + len], TWO_COLOUR);
    assert_eq!(j["textures"][0]["source"], 0);
    for m in j["materials"].as_array().unwrap() {
        assert_eq!(m["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
    }
    // Every side: TEXCOORD_0 with one uv per position, each the projection of its vertex's
    // rest xy (the sides list their vertices in model order).
    let model = &clip.model;
    let mut checked = [0usize; 2];
    let mut lo = [f32::INFINITY; 2];
    let mut hi = [f32::NEG_INFINITY; 2];
    for (si, surface) in model.surfaces.iter().enumerate() {
        let mut verts: Vec<usize> = model
            .faces
            .iter()
            .zip(&model.face_surface)
            .filter(|(_, &s)| s as usize == si)
            .flat_map(|(f, _)| f.iter().map(|&v| v as usize))
            .collect();
        verts.sort_unstable();
        verts.dedup();
        if verts.is_empty() {
            continue;
        }
        let name = format!("{}/{}", model.parts[surface.part].name, surface.side.name());
        let mesh = j["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name.as_str())
            .unwrap_or_else(|| panic!("mesh {name}"));
        let attrs = &mesh["primitives"][0]["attributes"];
        let pos = attrs["POSITION"].as_u64().unwrap() as usize;
        let tex = attrs["TEXCOORD_0"].as_u64().expect("TEXCOORD_0") as usize;
        assert_eq!(j["accessors"][tex]["type"], "VEC2");
        assert_eq!(
            j["accessors"][tex]["count"], j["accessors"][pos]["count"],
            "{name}: one uv per vertex"
        );
        let uvs = floats(&j, &bin, tex);
        assert_eq!(uvs.len(), verts.len());
        for (uv, &v) in uvs.iter().zip(&verts) {
            let want = t.placement.uv(model.positions[v].truncate());
            assert_eq!(uv.as_slice(), want.as_slice(), "{name} vertex {v}");
            for k in 0..2 {
                lo[k] = lo[k].min(uv[k]);
                hi[k] = hi[k].max(uv[k]);
            }
        }
        checked[(surface.side == Side::Back) as usize] += uvs.len();
    }
    assert!(checked[0] > 100 && checked[1] > 100, "{checked:?}");
    // The quadruped lies inside the canvas, so inside the image; it spans most of its width.
    assert!(
        lo[0] > 0.2 && hi[0] < 0.8 && lo[1] > 0.2 && hi[1] < 0.8,
        "{lo:?} {hi:?}"
    );
    // The file is as deterministic with a texture as without.
    let again = write_animated_glb(
        &clip,
        &AnimatedGlbOptions {
            texture: Some(t.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(again.bytes, textured.bytes);
    // A pose takes its uvs from the rest positions given, not from where it is posed.
    let mut posed = model.clone();
    for p in &mut posed.positions {
        p.x += 40.0;
    }
    let m = space_from_model(model, Space::Export);
    let pose = write_pose_glb(&posed, m, Some((&t, &model.positions))).unwrap();
    let (pj, pbin) = parse_glb(&pose);
    let tex = pj["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"]
        .as_u64()
        .unwrap() as usize;
    let first = floats(&pj, &pbin, tex);
    let (j0, bin0) = parse_glb(&textured.bytes);
    let tex0 = j0["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"]
        .as_u64()
        .unwrap() as usize;
    assert_eq!(first, floats(&j0, &bin0, tex0));
    assert!(write_pose_glb(&posed, m, Some((&t, &model.positions[1..]))).is_err());
}

#[test]
fn the_textured_obj_has_a_uv_per_vertex_and_a_material_naming_the_image() {
    let s = common::quadruped();
    let rec = common::model(&s);
    let model = &rec.model;
    let t = texture();
    let uvs: Vec<[f32; 2]> = model
        .positions
        .iter()
        .map(|p| t.placement.obj_uv(p.truncate()))
        .collect();
    let m = space_from_model(model, Space::Export);
    let text = write_obj_with(
        model,
        m,
        Space::Export,
        Some(ObjTexture {
            uvs: &uvs,
            mtl_file: "pose.mtl",
        }),
    );
    let count = |prefix: &str| text.lines().filter(|l| l.starts_with(prefix)).count();
    assert_eq!(count("v "), model.positions.len());
    assert_eq!(count("vt "), model.positions.len());
    assert_eq!(count("mtllib pose.mtl"), 1);
    assert_eq!(count("usemtl "), 1);
    // Faces name the same index for position, uv and normal.
    for f in text.lines().filter(|l| l.starts_with("f ")) {
        for corner in f.split_whitespace().skip(1) {
            let ids: Vec<&str> = corner.split('/').collect();
            assert!(
                ids.len() == 3 && ids[0] == ids[1] && ids[1] == ids[2],
                "{f}"
            );
        }
    }
    // OBJ's v is up: a vertex at canvas y has vt v = 1 − y / 800.
    let (k, p) = model
        .positions
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.y.total_cmp(&b.1.y))
        .unwrap();
    let vt: Vec<f64> = text
        .lines()
        .filter(|l| l.starts_with("vt "))
        .nth(k)
        .unwrap()
        .split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((vt[0] - p.x / 1000.0).abs() < 1e-6 && (vt[1] - (1.0 - p.y / 800.0)).abs() < 1e-6);
    let mtl = write_mtl("pose.png");
    assert!(mtl.contains("newmtl tracing-image") && mtl.contains("map_Kd pose.png"));
    // A uv list that does not fit the model writes it untextured.
    let short = write_obj_with(
        model,
        m,
        Space::Export,
        Some(ObjTexture {
            uvs: &uvs[1..],
            mtl_file: "pose.mtl",
        }),
    );
    assert!(!short.contains("vt ") && !short.contains("mtllib"));
}

#[test]
fn mm_export_texture_writes_the_material_and_image_beside_the_objs_and_needs_an_image() {
    let dir = std::env::temp_dir().join(format!("mm-texture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let proj = dir.join("walk.mmproj");
    std::fs::write(&proj, project::save(&walk_project()).unwrap()).unwrap();
    let p = proj.to_str().unwrap();
    let pose = dir.join("pose.obj");
    let (code, stdout, stderr) = mm(&[
        "export",
        p,
        "--out",
        pose.to_str().unwrap(),
        "--time",
        "0.5",
        "--density",
        "30",
        "--texture",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let stats: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(stats["textured"], true);
    assert_eq!(std::fs::read(dir.join("pose.png")).unwrap(), TWO_COLOUR);
    let mtl = std::fs::read_to_string(dir.join("pose.mtl")).unwrap();
    assert!(mtl.contains("map_Kd pose.png"), "{mtl}");
    let obj = std::fs::read_to_string(&pose).unwrap();
    assert!(obj.contains("mtllib pose.mtl") && obj.contains("\nvt "));
    // An OBJ per frame shares one material and image.
    let frames = dir.join("frames/");
    let (code, _, stderr) = mm(&[
        "export",
        p,
        "--out",
        frames.to_str().unwrap(),
        "--fps",
        "5",
        "--density",
        "30",
        "--texture",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        std::fs::read(frames.join("texture.png")).unwrap(),
        TWO_COLOUR
    );
    let first = std::fs::read_to_string(frames.join("frame-0000.obj")).unwrap();
    assert!(first.contains("mtllib texture.mtl"));
    // A sketch has no image: --texture says what is missing.
    let sketch = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/quadruped-walk.json"
    );
    let (code, _, stderr) = mm(&[
        "export",
        sketch,
        "--out",
        dir.join("x.glb").to_str().unwrap(),
        "--texture",
    ]);
    assert_ne!(code, 0);
    assert!(stderr.contains("no tracing image"), "{stderr}");
}

#[test]
fn look_settings_round_trip_and_old_files_open_with_defaults() {
    let mut p = walk_project();
    p.background_image = Some(image());
    p.settings.texture = true;
    p.settings.shading = false;
    p.settings.show_template = false;
    let bytes = project::save(&p).unwrap();
    let (back, notes) = project::open(&bytes).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(back, p);
    assert_eq!(project::save(&back).unwrap(), bytes, "save → open → save");
    // A file from before these settings opens with the defaults (untextured, shaded, template
    // shown); a value of the wrong type is a note and the default.
    let mut v: Value = serde_json::from_slice(&bytes).unwrap();
    let s = v["settings"].as_object_mut().unwrap();
    s.remove("texture");
    s.remove("shading");
    s.insert("show_template".into(), Value::from("yes"));
    s.insert("from_the_future".into(), Value::from(3));
    let (old, notes) = project::open(&serde_json::to_vec(&v).unwrap()).unwrap();
    assert!(!old.settings.texture && old.settings.shading && old.settings.show_template);
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(notes[0].contains("show_template"), "{notes:?}");
    assert!(old.background_image.is_some());
    // A bare sketch opens untextured.
    let (sketch, _) = project::open(WALK.as_bytes()).unwrap();
    assert!(!sketch.settings.texture);
}
