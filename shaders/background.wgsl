// Background fill and metric grid.
//
// The fill is one grid line as wide as the viewport (src/render/grid.rs). Grid lines
// are instanced quads around pixel-snapped lines with colours already mixed over the background (opaque), so
// crossings do not darken and a 1 px line is one crisp pixel wide; only the pixels
// near a line are shaded, which matters on software rasterisers.

struct GridIn {
    @builtin(vertex_index) corner: u32,
    // Centre of the line (x for vertical lines, y for horizontal ones) and width, px;
    // orientation (1 vertical, 0 horizontal).
    @location(0) line: vec4<f32>,
    @location(1) colour: vec4<f32>,
};

struct GridOut {
    @builtin(position) clip: vec4<f32>,
    // Distance from the line centre (px) at this corner.
    @location(0) offset: f32,
    @location(1) @interpolate(flat) half_width: f32,
    @location(2) @interpolate(flat) colour: vec4<f32>,
};

@vertex
fn vs_grid(in: GridIn) -> GridOut {
    // Coverage is non-zero within half a pixel of the edges; 0.49 keeps the quad of a
    // snapped 1 px line to exactly one pixel column.
    let ext = 0.5 * in.line.y + 0.49;
    let across = select(-ext, ext, (in.corner & 1u) == 1u);
    let vertical = in.line.z > 0.5;
    let length = select(globals.viewport.x, globals.viewport.y, vertical);
    let along = select(0.0, length, (in.corner & 2u) == 2u);
    var s = vec2<f32>(along, in.line.x + across);
    if vertical {
        s = vec2<f32>(in.line.x + across, along);
    }
    var out: GridOut;
    out.clip = screen_to_clip(s);
    out.offset = across;
    out.half_width = 0.5 * in.line.y;
    out.colour = in.colour;
    return out;
}

@fragment
fn fs_grid(in: GridOut) -> @location(0) vec4<f32> {
    let cov = coverage(abs(in.offset) - in.half_width);
    if cov <= 0.0 {
        discard;
    }
    return output(premultiply(in.colour) * cov);
}
