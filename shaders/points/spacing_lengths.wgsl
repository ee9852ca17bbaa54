// #import points/spacing_embedded

// Entry point: each segment's L_i and the log2 of its panels (step 1 of src/cpu/spacing.rs, by
// spacing_arc.wgsl's functions), into words 0 and 3 of its spacing data for the per-curve pass
// (spacing_marks.wgsl).

// Per segment its point count (written by spacing_marks), then from params.info_base its
// spacing data. Binding 1 (the status) is the count layout's, unused here.
@group(1) @binding(0) var<storage, read_write> segment_data: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn segment_lengths(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = record_index(group, local);
    if i >= params.count {
        return;
    }
    let w = load_window(records[i].first_point - params.point_base);
    let arc = segment_arc(relative_inputs(basis_inputs(w, tangents_of(w), params.alpha), w.p1));
    let at = spacing_word(params.out_base + i);
    segment_data[at] = bitcast<u32>(arc.x);
    segment_data[at + 3u] = u32(arc.y);
}
