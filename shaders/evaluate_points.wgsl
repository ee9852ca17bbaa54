// The evaluation shared by the kernels whose segments have their own sample counts (tolerance
// mode: tessellate_variable with host-made offsets, evaluate with GPU-made ones). Each
// invocation evaluates a run of RUN consecutive output points: it finds the segment record of
// its first point by binary search, loads that segment once (window, tangents, basis inputs),
// steps to the next record where its run crosses one, and stores its points float by float.
// Measured on lavapipe (8.8 M points of random walks): twice the speed of one point per
// invocation; workgroup-shared records (barriers) and 16-byte stores of staged runs were no
// faster there. What remains is per point: its own basis (u = j / n_i differs across
// invocations, unlike uniform mode's shared weights) and the divergent segment loads.
// The including file provides point_first(r) (the first output point of record r, and for
// r = the record count the end), point_samples(r) (n_i), segment_window(r), and the output's
// store_float.

// Output points an invocation evaluates; a workgroup covers WORKGROUP_SIZE * RUN of them. Keep
// in sync with GROUP_POINTS in src/gpu_types.rs and shaders/adaptive_draw.wgsl.
const RUN: u32 = 16u;

// The last record in lo..hi whose first point is at most `index` (lo's is).
fn last_record_at_most(index: u32, lo_in: u32, hi_in: u32) -> u32 {
    var lo = lo_in;
    var hi = hi_in;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if point_first(mid) <= index {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// A loaded segment: what its basis weights multiply, its end points, its first point, the
// next record's first point and its n_i.
struct Loaded {
    q: Window,
    p1: vec4<f32>,
    p2: vec4<f32>,
    start: u32,
    next: u32,
    samples: u32,
}

fn load_record(r: u32, k: f32, alpha: f32) -> Loaded {
    let w = segment_window(r);
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if alpha != 0.0 {
        t = nonuniform_tangents(w, k, alpha);
    }
    return Loaded(basis_inputs(w, t, alpha), w.p1, w.p2, point_first(r), point_first(r + 1u), point_samples(r));
}

// Points first .. min(first + RUN, end) of `records` records with tension k and exponent alpha:
// their positions from binding float `point_base + index * DIMS` when `points`, their tangents
// from `tangent_base + index * DIMS` when `tangents`.
fn evaluate_run(
    first: u32,
    end: u32,
    records: u32,
    k: f32,
    alpha: f32,
    point_base: u32,
    tangent_base: u32,
    points: bool,
    tangents: bool,
) {
    if first >= end {
        return;
    }
    let stop = min(first + RUN, end);
    var r = last_record_at_most(first, 0u, records);
    var s = load_record(r, k, alpha);
    for (var p = first; p < stop; p++) {
        // Every record holds a point, so one step reaches the next point's record.
        if p >= s.next {
            r += 1u;
            s = load_record(r, k, alpha);
        }
        let j = p - s.start;
        if points {
            let v = sample_point_from(s.q, s.p1, s.p2, j, s.samples, k, alpha);
            for (var i = 0u; i < DIMS; i++) {
                store_float(point_base + p * DIMS + i, v[i], false);
            }
        }
        if tangents {
            let v = sample_tangent_from(s.q, j, s.samples, k, alpha);
            for (var i = 0u; i < DIMS; i++) {
                store_float(tangent_base + p * DIMS + i, v[i], true);
            }
        }
    }
}
