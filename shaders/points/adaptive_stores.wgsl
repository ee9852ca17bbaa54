// An adaptive output's binding (evaluate stores its points float by float: see
// evaluate_points.wgsl).

@group(1) @binding(1) var<storage, read_write> out_floats: array<f32>;

fn store_float(f: u32, value: f32, tangent: bool) {
    out_floats[f] = value;
}
