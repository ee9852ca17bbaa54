// A caller's lit tube pipeline (examples/tube_png.rs): world-space positions and unit normals
// from the tube mesh, a colour per vertex; one directional light (Lambert), a little ambient
// and hemisphere fill, and a Blinn-Phong highlight. Output is gamma-encoded by hand (the
// target is Rgba8Unorm, which the GL backend also resolves from 4x MSAA).

struct Scene {
    view_proj: mat4x4<f32>,
    // The camera's position (w unused).
    eye: vec4<f32>,
    // Unit direction towards the light (w unused).
    light: vec4<f32>,
}

@group(0) @binding(0) var<uniform> scene: Scene;

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) color: vec3<f32>) -> Varyings {
    return Varyings(scene.view_proj * vec4<f32>(position, 1.0), position, normal, color);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let l = scene.light.xyz;
    let v = normalize(scene.eye.xyz - in.world);
    let h = normalize(l + v);
    let lambert = max(dot(n, l), 0.0);
    // Sky-from-above fill, so faces turned from the light keep their shape.
    let fill = 0.12 + 0.10 * (0.5 + 0.5 * n.y);
    let specular = select(0.0, pow(max(dot(n, h), 0.0), 48.0) * 0.45, lambert > 0.0);
    let linear = in.color * (0.85 * lambert + fill) + vec3<f32>(specular);
    return vec4<f32>(pow(clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0)), vec3<f32>(1.0 / 2.2)), 1.0);
}
