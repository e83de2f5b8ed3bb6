// Model surface: a procedural matcap (our own: soft key light, fill, rim) tinted per part, with a
// darkened silhouette band for a subtle outline; or the tracing image as its texture (the x-ray
// projection: uv is the rest xy over the canvas, front and back alike) under a headlight, the
// reference's 0.25 + 0.75·max(0, n·l); or either unlit. Written to the WebGL2 downlevel limits.

struct Uniforms {
    clip_from_model: mat4x4<f32>,
    eye_from_model: mat4x4<f32>,
    // x: outline strength, y: alpha, z: textured (0 or 1), w: shaded (0 or 1)
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var image: texture_2d<f32>;
@group(0) @binding(2) var image_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_eye: vec3<f32>,
    @location(1) color: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = u.clip_from_model * vec4<f32>(v.position, 1.0);
    out.normal_eye = (u.eye_from_model * vec4<f32>(v.normal, 0.0)).xyz;
    out.color = v.color;
    out.uv = v.uv;
    return out;
}

@fragment
fn fs_main(v: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    // Sampled first, in uniform control flow (WGSL requires it for implicit derivatives).
    let t = textureSample(image, image_sampler, v.uv);
    var n = normalize(v.normal_eye);
    if (!front) {
        n = -n;
    }
    // View space: x right, y up, z toward the viewer.
    let key = normalize(vec3<f32>(-0.45, 0.6, 0.66));
    let diffuse = max(dot(n, key), 0.0);
    let fill = 0.5 + 0.5 * n.y;
    let h = normalize(key + vec3<f32>(0.0, 0.0, 1.0));
    let spec = pow(max(dot(n, h), 0.0), 40.0);
    let facing = clamp(n.z, 0.0, 1.0);
    let rim = pow(1.0 - facing, 3.0);
    var matcap = v.color * (0.28 + 0.62 * diffuse + 0.18 * fill) + vec3<f32>(0.35) * spec;
    matcap = matcap + vec3<f32>(0.10, 0.12, 0.16) * rim;
    // Where the fitted image leaves the canvas empty (alpha 0) the part colour shows.
    let base = mix(v.color, t.rgb, t.a * u.params.z);
    let headlight = base * (0.25 + 0.75 * facing);
    var c = mix(matcap, headlight, u.params.z);
    // Outline: darken where the surface turns away from the viewer.
    let edge = smoothstep(0.0, 0.22, facing);
    c = mix(c * (1.0 - u.params.x), c, edge);
    // Unshaded: the flat colour or texture.
    c = mix(base, c, u.params.w);
    return vec4<f32>(c, u.params.y);
}
