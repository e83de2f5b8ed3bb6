// The image a user traces over: a textured quad under the strokes, at partial opacity.

struct ImageUniforms {
    // Clip-space rectangle: x0, y0 (top-left), x1, y1 (bottom-right).
    rect: vec4<f32>,
    // x: opacity
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: ImageUniforms;
@group(0) @binding(1) var image: texture_2d<f32>;
@group(0) @binding(2) var image_sampler: sampler;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VertexOut {
    // Two triangles over the rectangle, from the vertex index alone.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(0.0, 1.0),
        vec2<f32>(0.0, 1.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
    );
    let c = corners[i];
    var out: VertexOut;
    out.clip = vec4<f32>(mix(u.rect.x, u.rect.z, c.x), mix(u.rect.y, u.rect.w, c.y), 0.0, 1.0);
    out.uv = c;
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    let c = textureSample(image, image_sampler, v.uv);
    return vec4<f32>(c.rgb, c.a * u.params.x);
}
