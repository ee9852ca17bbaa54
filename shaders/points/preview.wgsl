// Entry points: draw tessellated curves as lines, (x, y) mapped from a view rectangle to clip
// space. Used by the headless preview (src/gpu/points/preview.rs); keep View in sync with it.

struct View {
    // (min x, min y, max x, max y) of the rectangle that fills the target.
    rect: vec4<f32>,
    color: vec4<f32>,
}

@group(0) @binding(0) var<uniform> view: View;

@vertex
fn vs_main(@location(0) position: vec2<f32>) -> @builtin(position) vec4<f32> {
    let t = (position - view.rect.xy) / (view.rect.zw - view.rect.xy);
    return vec4<f32>(t * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return view.color;
}
