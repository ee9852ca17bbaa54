// #import shared/cardinal

// Reading window points from the `points` binding (declared by the module that imports this,
// with DIMS components per point).

fn load_point(i: u32) -> vec4<f32> {
    let b = i * DIMS;
    var p = vec4<f32>(points[b], points[b + 1u], 0.0, 0.0);
    if DIMS > 2u {
        p.z = points[b + 2u];
    }
    if DIMS > 3u {
        p.w = points[b + 3u];
    }
    return p;
}

// The four window points of a segment from window point `first`.
fn load_window(first: u32) -> Window {
    return Window(load_point(first), load_point(first + 1u), load_point(first + 2u), load_point(first + 3u));
}
