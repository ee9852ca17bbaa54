// #import shared/cardinal
// #import points/spacing_common

// Equal arc-length spacing on the GPU, shared by the headless and the embedding engine's passes:
// a segment's arc length (GL8 on doubling panels) and its inversion by guarded Newton/bisection,
// mirroring `SegmentArc` in src/cpu/spacing.rs op for op. Needs from the
// importing module `params: SpacingParams` and `override DIMS`.

// |v| over DIMS components, scaled by 2^-64 (2^64) past 2^60 (below 2^-60) so the squares
// neither overflow nor underflow. Mirrors `length` in src/cpu/spacing.rs.
fn scaled_length(v: vec4<f32>) -> f32 {
    var m = 0.0;
    for (var i = 0u; i < DIMS; i++) {
        m = max(m, abs(v[i]));
    }
    var scale = 1.0;
    var back = 1.0;
    if m > 0x1p60f {
        scale = 0x1p-64f;
        back = 0x1p64f;
    } else if m < 0x1p-60f && m > 0.0 {
        scale = 0x1p64f;
        back = 0x1p-64f;
    }
    var squared = 0.0;
    for (var i = 0u; i < DIMS; i++) {
        let c = v[i] * scale;
        squared = squared + c * c;
    }
    return sqrt(squared) * back;
}

// A segment's basis inputs relative to P_i (see `relative_inputs` in src/cpu/spacing.rs: the
// derivative weights of the points sum to 0, so F' is the same over the differences).
fn relative_inputs(q: Window, origin: vec4<f32>) -> Window {
    if params.alpha == 0.0 {
        return Window(q.p0 - origin, q.p1 - origin, q.p2 - origin, q.p3 - origin);
    }
    return Window(q.p0 - origin, q.p1, q.p2 - origin, q.p3);
}

// The segment's tangents (zero, unused, for alpha = 0). Mirrors `segment_step` in src/cpu.rs.
fn tangents_of(w: Window) -> array<vec4<f32>, 2> {
    if params.alpha != 0.0 {
        return nonuniform_tangents(w, params.tension, params.alpha);
    }
    return array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
}

// |F'(u)| from the relative inputs. Mirrors `SegmentArc::speed`.
fn speed(q: Window, u: f32) -> f32 {
    var basis: vec4<f32>;
    if params.alpha == 0.0 {
        basis = cardinal_basis_derivative(u, params.tension);
    } else {
        basis = hermite_basis_derivative(u);
    }
    return scaled_length(weighted(q.p0, q.p1, q.p2, q.p3, basis));
}

// GL8 over [a, b]. Mirrors `SegmentArc::gauss`.
fn gauss(q: Window, a: f32, b: f32) -> f32 {
    let half = (b - a) * 0.5;
    let mid = (a + b) * 0.5;
    var sum = 0.0;
    for (var i = 0u; i < 4u; i++) {
        let x = params.nodes[i];
        sum = sum + params.weights[i] * (speed(q, mid - half * x) + speed(q, mid + half * x));
    }
    return sum * half;
}

// Panel p of 2^log2 panels: [p / 2^log2, (p + 1) / 2^log2], exact (ldexp in place of the CPU's
// exact division by a power of two; a GPU's division need not be correctly rounded).
fn panel(p: u32, log2: u32) -> vec2<f32> {
    let e = -i32(log2);
    return vec2<f32>(ldexp(f32(p), e), ldexp(f32(p + 1u), e));
}

// The GL8 sums of 2^log2 equal panels, added left to right. Mirrors `SegmentArc::sum_panels`.
fn sum_panels(q: Window, log2: u32) -> f32 {
    var s = 0.0;
    for (var p = 0u; p < (1u << log2); p++) {
        let ab = panel(p, log2);
        s = s + gauss(q, ab.x, ab.y);
    }
    return s;
}

// L_i and the log2 of its panels. Mirrors `SegmentArc::new`.
fn segment_arc(q: Window) -> vec2<f32> {
    var log2 = 0u;
    var coarse = sum_panels(q, 0u);
    loop {
        let fine = sum_panels(q, log2 + 1u);
        log2 += 1u;
        if (1u << log2) >= params.max_panels || abs(fine - coarse) <= params.refine * fine {
            return vec2<f32>(fine, f32(log2));
        }
        coarse = fine;
    }
    return vec2<f32>();
}

// Where invert's panel search stands: panel p, the sum of the panels before it (added left to
// right), and panel p's own GL8 sum.
struct PanelSearch {
    p: u32,
    before: f32,
    sum: f32,
}

// The panel holding r > 0: the search of `SegmentArc::invert`, from `resume` (panel 0 with nothing
// before it, or where the search for a smaller r stopped: every panel it passed is passed for
// this r too, with the same sums, so the result is the same as from panel 0).
fn find_panel(q: Window, log2: u32, r: f32, resume: PanelSearch) -> PanelSearch {
    let panels = 1u << log2;
    var before = resume.before;
    var p = resume.p;
    var sum = 0.0;
    loop {
        if p >= panels {
            break;
        }
        let ab = panel(p, log2);
        sum = gauss(q, ab.x, ab.y);
        if before + sum > r || p + 1u == panels {
            break;
        }
        before = before + sum;
        p += 1u;
    }
    return PanelSearch(p, before, sum);
}

// The u in [0, 1] at arc length r from the segment's start. Mirrors `SegmentArc::invert`.
fn invert(q: Window, log2: u32, r: f32) -> f32 {
    if r <= 0.0 {
        return 0.0;
    }
    return invert_in(q, log2, r, find_panel(q, log2, r, PanelSearch(0u, 0.0, 0.0)));
}

// The rest of `invert` for r > 0 in the panel `found` (from find_panel): guarded Newton steps.
fn invert_in(q: Window, log2: u32, r: f32, found: PanelSearch) -> f32 {
    let p = found.p;
    let before = found.before;
    let sum = found.sum;
    let ab = panel(p, log2);
    var lo = ab.x;
    var hi = ab.y;
    var u = ab.x;
    if sum > 0.0 {
        u = ab.x + (ab.y - ab.x) * ((r - before) / sum);
    }
    if !(u > lo && u < hi) {
        u = (lo + hi) * 0.5;
    }
    for (var i = 0u; i < params.max_steps; i++) {
        let g = before + gauss(q, ab.x, u) - r;
        if g == 0.0 {
            break;
        }
        if g < 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        let v = speed(q, u);
        var next = (lo + hi) * 0.5;
        if v > 0.0 {
            let newton = u - g / v;
            if newton > lo && newton < hi {
                next = newton;
            }
        }
        let step = abs(next - u);
        u = next;
        if step <= EPSILON || hi - lo <= EPSILON {
            break;
        }
    }
    return u;
}

