// Draws a stroke mesh (cardinal_tess::stroke::StrokeVertex, see gpu::vertex_layout::stroke)
// in one flat colour: ndc = position * scale + offset. Coverage comes from the triangles (with
// MSAA for antialiasing), so overlapping triangles (the inner side of tight bends) never darken.
// Keep `View` in sync with `StrokeView` in src/gpu/stroke/draw.rs.

struct View {
    scale: vec2<f32>,
    offset: vec2<f32>,
    color: vec4<f32>,
}

@group(0) @binding(0) var<uniform> view: View;

@vertex
fn vs_main(@location(0) position: vec2<f32>) -> @builtin(position) vec4<f32> {
    return vec4<f32>(position * view.scale + view.offset, 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return view.color;
}
