// #import shared/mesh_draw
// #import tube/work

// Pass 7, one invocation: the whole curves that fit the capacities (and come before the first
// degenerate one), the status and DrawIndexedIndirectArgs; the curves drawn also into the work
// word WORK_CURVES_DRAWN for the passes that write the mesh.
@compute @workgroup_size(1)
fn finish_tube() {
    // The most whole curves within both capacities: curve records' bases rise with c.
    var lo = 0u;
    var hi = params.curves;
    while lo < hi {
        let mid = hi - (hi - lo) / 2u;
        let m = curve_record(mid);
        if m.vertex_base <= params.vertex_capacity && m.index_base <= params.index_capacity {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    let drawn = min(lo, atomicLoad(&draw[STATUS_FIRST_DEGENERATE]));
    let totals = curve_record(params.curves);
    let ends = curve_record(drawn);
    atomicStore(&draw[0], ends.index_base);
    atomicStore(&draw[1], 1u);
    atomicStore(&draw[2], 0u);
    atomicStore(&draw[3], 0u);
    atomicStore(&draw[4], 0u);
    atomicStore(&draw[STATUS_VERTICES_NEEDED], totals.vertex_base);
    atomicStore(&draw[STATUS_INDICES_NEEDED], totals.index_base);
    atomicStore(&draw[STATUS_VERTICES_DRAWN], ends.vertex_base);
    atomicStore(&draw[STATUS_INDICES_DRAWN], ends.index_base);
    atomicStore(&draw[STATUS_CURVES_DRAWN], drawn);
    set_curves_drawn(drawn);
}
