// A caller's own stroke pipeline (examples/render_png.rs, tests/gpu_stroke.rs): antialiasing from
// the signed distance across the stroke (StrokeVertex.distance, location 1), no MSAA needed.
// The mesh is stroked half a pixel wider than the pen (width + 1 px) so the ramp has room:
// coverage = clamp((half_width - |distance|) * pixels + 0.5, 0, 1) is 0 at the mesh's edge and
// 0.5 on the pen's. Output premultiplied; blend with Max so the overlapping triangles of tight
// bends never darken.

struct View {
    // ndc = position * scale + offset.
    scale: vec2<f32>,
    offset: vec2<f32>,
    color: vec4<f32>,
    // The pen's half width in the curve's units, and pixels per unit.
    half_width: f32,
    pixels: f32,
    _pad: vec2<f32>,
}

@group(0) @binding(0) var<uniform> view: View;

struct Varyings {
    @builtin(position) position: vec4<f32>,
    @location(0) distance: f32,
}

@vertex
fn vs_main(@location(0) position: vec2<f32>, @location(1) distance: f32) -> Varyings {
    return Varyings(vec4<f32>(position * view.scale + view.offset, 0.0, 1.0), distance);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let coverage = clamp((view.half_width - abs(in.distance)) * view.pixels + 0.5, 0.0, 1.0);
    return view.color * coverage;
}
