// The 3-D canvas (render::space): one lit triangle mesh with a reversed depth buffer,
// drawn into an Rgba8Unorm texture that receives sRGB-encoded values (as egui's own
// Unorm targets do). Kinds: 0 solid (lit), 1 flat (ink: its own colour), 2 paper (lit,
// grid lines at the integers of the chart coordinates).

struct Space {
    view_projection: mat4x4<f32>,
    eye: vec4<f32>,
    // Direction towards the light (world), w unused.
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> space: Space;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
    @location(3) chart: vec2<f32>,
    @location(4) kind: f32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
    @location(3) chart: vec2<f32>,
    @location(4) kind: f32,
};

@vertex
fn vs_space(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = space.view_projection * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    // Lit in linear light: the colour decoded once per vertex, not per pixel.
    out.colour = vec4<f32>(to_linear(v.colour.rgb), v.colour.a);
    out.chart = v.chart;
    out.kind = v.kind;
    return out;
}

fn to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

// sRGB encoding without pow (a software rasteriser pays for every pow): the
// three-square-root fit of the transfer curve, within 0.4/255 of it over [0, 1] (linear
// below 0.0031308).
fn to_srgb(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    let s1 = sqrt(x);
    let s2 = sqrt(s1);
    let s3 = sqrt(s2);
    let curve = 0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3;
    return select(curve, x * 12.92, x <= vec3<f32>(0.0031308));
}

// Ambient plus Lambert from the light, plus a soft highlight; both sides lit alike.
fn lit(base: vec3<f32>, world: vec3<f32>, normal: vec3<f32>, shine: f32) -> vec3<f32> {
    let v = normalize(space.eye.xyz - world);
    var n = normalize(normal);
    if dot(n, v) < 0.0 {
        n = -n;
    }
    let l = normalize(space.light.xyz);
    let diffuse = max(dot(n, l), 0.0);
    let h = normalize(l + v);
    // max(n·h, 0)^48 by squaring.
    let c1 = max(dot(n, h), 0.0);
    let c3 = c1 * c1 * c1;
    let c6 = c3 * c3;
    let c12 = c6 * c6;
    let c24 = c12 * c12;
    let highlight = shine * c24 * c24;
    return base * (0.38 + 0.62 * diffuse) + vec3<f32>(highlight);
}

@fragment
fn fs_space(in: VertexOut) -> @location(0) vec4<f32> {
    let base = in.colour.rgb;
    var c: vec3<f32>;
    if in.kind < 0.5 {
        c = lit(base, in.world, in.normal, 0.25);
    } else if in.kind < 1.5 {
        c = base;
    } else {
        // Grid lines one pixel wide at integer chart coordinates, fading where they
        // crowd (far away or at a grazing angle).
        let w = fwidth(in.chart);
        let g = abs(fract(in.chart - 0.5) - 0.5) / max(w, vec2<f32>(1e-6));
        let line = 1.0 - min(min(g.x, g.y), 1.0);
        let crowd = clamp(2.5 - 8.0 * max(w.x, w.y), 0.0, 1.0);
        // The grid lines' colour, sRGB (0.62, 0.70, 0.82) in linear light.
        let ink = vec3<f32>(0.3424, 0.4480, 0.6383);
        c = lit(mix(base, ink, 0.55 * line * crowd), in.world, in.normal, 0.04);
    }
    return vec4<f32>(to_srgb(c) * in.colour.a, in.colour.a);
}
