// #import shared/cardinal
// #import shared/dispatch

// The evaluation of tolerance mode, whose segments have their own sample counts (the evaluate
// pass, after the GPU's counts and scan; embedded and headless alike): one invocation per
// segment (per block of SEGMENT_BLOCK of its points) loads it once (window, tangents, basis
// inputs) and writes its points in order, float by float. Measured on lavapipe (8.8 M points of
// random walks, n_i up to 23):
// twice the points per second of runs of 16 points per invocation found by binary search (whose
// runs cross segments at different points, so every invocation waited on every segment load),
// and four times one point per invocation; workgroup-shared records (barriers) and 16-byte
// stores of staged points were no faster there. The cost: a segment of many samples is one
// invocation's loop (65536 at most).
// The including file provides point_first(r) (the first output point of record r, and for
// r = the record count the end), point_samples(r) (n_i), segment_window(r), and the output's
// store_float.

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

// Block `block` of record r's points in [begin, end) of the batch's, with tension k and exponent
// alpha: point p's position at binding float `point_base + (p - begin) * DIMS` when `points`, its
// tangent at `tangent_base + (p - begin) * DIMS` when `tangents`.
fn evaluate_segment(
    r: u32,
    block: u32,
    begin: u32,
    end: u32,
    k: f32,
    alpha: f32,
    point_base: u32,
    tangent_base: u32,
    points: bool,
    tangents: bool,
) {
    let s = load_record(r, k, alpha);
    let first = s.start + block * SEGMENT_BLOCK;
    let stop = min(min(s.next, end), first + SEGMENT_BLOCK);
    for (var p = max(first, begin); p < stop; p++) {
        let j = p - s.start;
        let at = (p - begin) * DIMS;
        if points {
            let v = sample_point_from(s.q, s.p1, s.p2, j, s.samples, k, alpha);
            for (var i = 0u; i < DIMS; i++) {
                store_float(point_base + at + i, v[i], false);
            }
        }
        if tangents {
            let v = sample_tangent_from(s.q, j, s.samples, k, alpha);
            for (var i = 0u; i < DIMS; i++) {
                store_float(tangent_base + at + i, v[i], true);
            }
        }
    }
}
