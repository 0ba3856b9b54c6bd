// Copies the 3-D canvas's picture into egui's render pass (appended to common.wgsl for
// `output`): one triangle covering the callback's viewport, each pixel read from the
// texture (same size as the viewport, premultiplied sRGB).

@group(1) @binding(0) var picture: texture_2d<f32>;

struct CopyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_copy(@builtin(vertex_index) i: u32) -> CopyOut {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: CopyOut;
    out.clip = vec4<f32>(xy * 2.0 - 1.0, 0.0, 1.0);
    out.uv = vec2<f32>(xy.x, 1.0 - xy.y);
    return out;
}

@fragment
fn fs_copy(in: CopyOut) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(picture));
    let texel = vec2<i32>(clamp(floor(in.uv * size), vec2<f32>(0.0), size - 1.0));
    return output(textureLoad(picture, texel, 0));
}
