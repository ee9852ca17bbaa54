// #import points/adaptive_common
// #import points/flags
// #import points/status

// Entry point: each segment's tolerance sample count n_i, written as its output point count
// (n_i, plus one for an open curve's end point) for the scan. Mirrors `tolerance_samples` in
// src/cpu/tolerance.rs operation for operation (see its comment on why the counts agree).

@group(1) @binding(0) var<storage, read_write> segment_points: array<u32>;
@group(1) @binding(1) var<storage, read_write> status: AdaptiveStatus;

const MAX_SAMPLES: u32 = 65536u;

// |v| of nonnegative components, scaled by 2^-64 when the largest exceeds 2^60 and by 2^64 when
// it is below 2^-60. Mirrors `norm`: the squares summed in component order from 0 (a missing
// component adds an exact +0).
fn scaled_norm(v: vec4<f32>) -> f32 {
    let largest = max(max(max(0.0, v.x), v.y), max(v.z, v.w));
    let big = largest > 0x1p60f;
    let small = largest < 0x1p-60f;
    let scale = select(select(1.0, 0x1p64f, small), 0x1p-64f, big);
    let back = select(select(1.0, 0x1p-64f, small), 0x1p64f, big);
    let s = v * scale;
    var squared = 0.0;
    squared = squared + s.x * s.x;
    squared = squared + s.y * s.y;
    squared = squared + s.z * s.z;
    squared = squared + s.w * s.w;
    return sqrt(squared) * back;
}

// The least n in 1..=MAX_SAMPLES with n * n >= x by bisection; (MAX_SAMPLES, 1) when none is.
fn least_square_root(x: f32) -> vec2<u32> {
    let top = f32(MAX_SAMPLES);
    if !(top * top >= x) {
        return vec2<u32>(MAX_SAMPLES, 1u);
    }
    var lo = 0u;
    var hi = MAX_SAMPLES;
    while hi - lo > 1u {
        let mid = lo + (hi - lo) / 2u;
        let m = f32(mid);
        if m * m >= x {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    return vec2<u32>(max(hi, 1u), 0u);
}

// n_i of the segment with window w and whether it was clamped.
fn tolerance_samples(w: Window) -> vec2<u32> {
    var t = array<vec4<f32>, 2>(params.tension * (w.p2 - w.p0), params.tension * (w.p3 - w.p1));
    if params.alpha != 0.0 {
        t = nonuniform_tangents(w, params.tension, params.alpha);
    }
    // 8 eps and 1 + 32 eps of f32, as the CPU's margins.
    let margin = 0x1p-20f;
    let d = w.p2 - w.p1;
    let dm = abs(d) * 6.0;
    let t0 = abs(t[0]);
    let t1 = abs(t[1]);
    let start = abs((d * 6.0 - t[0] * 4.0) - t[1] * 2.0) + margin * ((dm + t0 * 4.0) + t1 * 2.0);
    let end = abs((t[0] * 2.0 + t[1] * 4.0) - d * 6.0) + margin * ((dm + t0 * 2.0) + t1 * 4.0);
    let m = max(scaled_norm(start), scaled_norm(end));
    var x = m;
    if m > 0.0 {
        x = m * params.scale * (1.0 + 0x1p-18f);
    }
    return least_square_root(x);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn count_samples(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = record_index(group, local);
    if i >= params.records {
        return;
    }
    let r = records[i];
    let n = tolerance_samples(record_window(r));
    let points = n.x + select(0u, 1u, (r.flags & RECORD_END_POINT) != 0u);
    segment_points[params.segment_base + i] = points;
    atomicMax(&status.largest_segment, points);
    if n.y != 0u {
        atomicAdd(&status.clamped_segments, 1u);
    }
}
