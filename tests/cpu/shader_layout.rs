//! Shader validation and Rust/WGSL struct layout through naga, with no GPU.

use cardinal_tess::internals::PREVIEW_SOURCE;
use cardinal_tess::internals::gpu_types::{
    AdaptiveDrawParams, AdaptiveParams, AdaptiveRecord, AdaptiveTarget, IndexTarget, RECORD_CLOSED, RECORD_CURVE_LAST,
    RECORD_END_POINT, SCAN_TILE, SEGMENT_BLOCK, ScanParams,
};
use cardinal_tess::internals::gpu_types::{
    BLOCK_POINTS, DRAW_ARGS_BUFFER_SIZE, DRAW_ARGS_OFFSET, DRAW_INDEXED_ARGS_OFFSET, DrawCounts, OutputParams, Params,
    SegmentRecord, WORKGROUP_SIZE,
};
use cardinal_tess::internals::{
    COUNT_SOURCE, DRAW_ARGS_SOURCE, DRAW_SOURCE, EVALUATE_SOURCE, INDICES_SOURCE, SCALAR_STORES_SHADER_SOURCE,
    SCAN_SOURCE, SHADER_SOURCE,
};
use cardinal_tess::internals::{LENGTHS_SOURCE, MARKS_SOURCE, SHADER_SOURCES, SPACING_EVALUATE_SOURCE, SPACING_WORDS};
use wgpu::naga;

fn parse(source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)))
}

fn module() -> naga::Module {
    parse(SHADER_SOURCE)
}

/// Parses and validates `source`; returns its entry points' names.
fn validate(source: &str) -> Vec<String> {
    let module = parse(source);
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    module.entry_points.iter().map(|e| e.name.clone()).collect()
}

#[test]
fn shader_parses_and_validates() {
    let entries = ["tessellate"];
    assert_eq!(validate(SHADER_SOURCE), entries, "the uniform and tolerance-mode entry points");
    assert_eq!(validate(SCALAR_STORES_SHADER_SOURCE), entries, "the f32-store variant");
    let module = module();
    for name in entries {
        let entry = module.entry_points.iter().find(|e| e.name == name).expect("entry point");
        assert_eq!(entry.workgroup_size, [WORKGROUP_SIZE, 1, 1], "{name}: workgroup size matches gpu_types");
    }
}

#[test]
fn draw_args_and_preview_shaders_validate() {
    assert_eq!(validate(DRAW_ARGS_SOURCE), ["write_draw_args"]);
    assert_eq!(validate(PREVIEW_SOURCE), ["vs_main", "fs_main"]);
}

#[test]
fn output_params_and_draw_counts_match_rust() {
    let (size, members) = wgsl_layout(&module(), "OutputParams");
    assert_eq!(size as usize, size_of::<OutputParams>());
    assert_eq!(members[0], ("float_offset".to_string(), std::mem::offset_of!(OutputParams, float_offset) as u32));
    assert_eq!(
        members[1],
        ("tangent_float_offset".to_string(), std::mem::offset_of!(OutputParams, tangent_float_offset) as u32)
    );
    let (size, members) = wgsl_layout(&parse(DRAW_ARGS_SOURCE), "DrawCounts");
    assert_eq!(size as usize, size_of::<DrawCounts>());
    assert_eq!(members[0], ("index_count".to_string(), std::mem::offset_of!(DrawCounts, index_count) as u32));
    assert_eq!(members[1], ("vertex_count".to_string(), std::mem::offset_of!(DrawCounts, vertex_count) as u32));
}

#[test]
fn adaptive_shaders_validate_and_their_structs_match_rust() {
    assert_eq!(validate(COUNT_SOURCE), ["count_samples"]);
    assert_eq!(validate(EVALUATE_SOURCE), ["evaluate"]);
    assert_eq!(validate(INDICES_SOURCE), ["write_indices"]);
    assert_eq!(validate(DRAW_SOURCE), ["clear_status", "write_dispatch_args", "finish"]);
    assert_eq!(validate(SCAN_SOURCE), ["reduce_tiles", "scan_tile_sums", "add_tile_sums"]);
    let check = check_struct;
    use std::mem::offset_of;
    let p = [
        offset_of!(AdaptiveParams, tension),
        offset_of!(AdaptiveParams, alpha),
        offset_of!(AdaptiveParams, scale),
        offset_of!(AdaptiveParams, _pad),
        offset_of!(AdaptiveParams, point_base),
        offset_of!(AdaptiveParams, segment_base),
        offset_of!(AdaptiveParams, records),
        offset_of!(AdaptiveParams, groups_x),
    ];
    check(COUNT_SOURCE, "AdaptiveParams", size_of::<AdaptiveParams>(), &p);
    let r = [
        offset_of!(AdaptiveRecord, first_point),
        offset_of!(AdaptiveRecord, index_base),
        offset_of!(AdaptiveRecord, flags),
        offset_of!(AdaptiveRecord, curve_first_segment),
    ];
    check(EVALUATE_SOURCE, "AdaptiveRecord", size_of::<AdaptiveRecord>(), &r);
    let t = [
        offset_of!(AdaptiveTarget, float_offset),
        offset_of!(AdaptiveTarget, capacity),
        offset_of!(AdaptiveTarget, first_point),
        offset_of!(AdaptiveTarget, _pad),
    ];
    check(EVALUATE_SOURCE, "AdaptiveTarget", size_of::<AdaptiveTarget>(), &t);
    let i = [
        offset_of!(IndexTarget, capacity),
        offset_of!(IndexTarget, first_index),
        offset_of!(IndexTarget, count),
        offset_of!(IndexTarget, _pad),
    ];
    check(INDICES_SOURCE, "IndexTarget", size_of::<IndexTarget>(), &i);
    check(SPACING_EVALUATE_SOURCE, "AdaptiveTarget", size_of::<AdaptiveTarget>(), &t);
    let d = [
        offset_of!(AdaptiveDrawParams, segments),
        offset_of!(AdaptiveDrawParams, curves),
        offset_of!(AdaptiveDrawParams, capacity),
        offset_of!(AdaptiveDrawParams, chunks),
    ];
    check(DRAW_SOURCE, "DrawParams", size_of::<AdaptiveDrawParams>(), &d);
    let s = [offset_of!(ScanParams, n), offset_of!(ScanParams, tile_base), 8, 12];
    check(SCAN_SOURCE, "ScanParams", size_of::<ScanParams>(), &s);
}

#[test]
fn embedded_spacing_shaders_validate_and_share_the_headless_params() {
    assert_eq!(validate(LENGTHS_SOURCE), ["segment_lengths"]);
    assert_eq!(validate(MARKS_SOURCE), ["spacing_totals", "spacing_marks"]);
    assert_eq!(validate(SPACING_EVALUATE_SOURCE), ["spacing_evaluate"]);
    // One SpacingParams (shaders/points/spacing_common.wgsl) in all three, as in the headless passes.
    let (size, members) = wgsl_layout(&parse(MARKS_SOURCE), "SpacingParams");
    for source in [LENGTHS_SOURCE, SPACING_EVALUATE_SOURCE] {
        assert_eq!(wgsl_layout(&parse(source), "SpacingParams"), (size, members.clone()));
    }
    assert_eq!(size, 96);
    let (_, record) = wgsl_layout(&parse(SPACING_EVALUATE_SOURCE), "AdaptiveRecord");
    assert_eq!(record.len(), size_of::<AdaptiveRecord>() / 4);
}

#[test]
fn indirect_args_offsets_match_wgpu() {
    // The shader writes 9 u32: DrawIndexedIndirectArgs (5) then DrawIndirectArgs (4).
    assert_eq!(DRAW_INDEXED_ARGS_OFFSET, 0);
    assert_eq!(DRAW_ARGS_OFFSET as usize, size_of::<wgpu::util::DrawIndexedIndirectArgs>());
    assert_eq!(DRAW_ARGS_BUFFER_SIZE as usize, DRAW_ARGS_OFFSET as usize + size_of::<wgpu::util::DrawIndirectArgs>());
}

/// The WGSL struct `name` of `source` has Rust's size and member offsets, member by member in
/// order.
fn check_struct(source: &str, name: &str, size: usize, offsets: &[usize]) {
    let (wgsl_size, members) = wgsl_layout(&parse(source), name);
    assert_eq!(wgsl_size as usize, size, "{name}: size");
    let wgsl: Vec<usize> = members.iter().map(|(_, offset)| *offset as usize).collect();
    assert_eq!(wgsl, offsets, "{name}: member offsets");
}

/// Size and member offsets of the WGSL struct `name`.
fn wgsl_layout(module: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (handle, ty) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).expect(name);
    let naga::TypeInner::Struct { members, span } = &ty.inner else { panic!("{name} is not a struct") };
    assert_eq!(layouter[handle].size, *span);
    (*span, members.iter().map(|m| (m.name.clone().unwrap(), m.offset)).collect())
}

#[test]
fn params_layout_matches_rust() {
    let (size, members) = wgsl_layout(&module(), "Params");
    assert_eq!(size as usize, size_of::<Params>());
    let rust = [
        ("tension", std::mem::offset_of!(Params, tension)),
        ("samples", std::mem::offset_of!(Params, samples)),
        ("alpha", std::mem::offset_of!(Params, alpha)),
        ("flags", std::mem::offset_of!(Params, flags)),
        ("point_base", std::mem::offset_of!(Params, point_base)),
        ("out_base", std::mem::offset_of!(Params, out_base)),
        ("chunk_records", std::mem::offset_of!(Params, chunk_records)),
        ("groups_x", std::mem::offset_of!(Params, groups_x)),
        ("record_base", std::mem::offset_of!(Params, record_base)),
        ("record_stride", std::mem::offset_of!(Params, record_stride)),
        ("record_count", std::mem::offset_of!(Params, record_count)),
        ("block_base", std::mem::offset_of!(Params, block_base)),
        ("owned", std::mem::offset_of!(Params, owned)),
    ];
    let members: Vec<(String, u32)> = members.into_iter().filter(|(n, _)| !n.starts_with('_')).collect();
    let rust: Vec<(String, u32)> = rust.iter().map(|(n, o)| (n.to_string(), *o as u32)).collect();
    assert_eq!(members, rust);
    assert_eq!(size % 16, 0, "a uniform's size is a multiple of 16");
}

#[test]
fn segment_records_match_rust() {
    use std::mem::offset_of;
    let r = [
        offset_of!(SegmentRecord, first_point),
        offset_of!(SegmentRecord, out_offset),
        offset_of!(SegmentRecord, count),
    ];
    for source in [SHADER_SOURCE, SCALAR_STORES_SHADER_SOURCE] {
        check_struct(source, "SegmentRecord", size_of::<SegmentRecord>(), &r);
    }
    // An array of them has Rust's stride (12 bytes: no padding).
    assert_eq!(size_of::<SegmentRecord>(), 12);
}

#[test]
fn the_adaptive_status_words_match_rust() {
    use cardinal_tess::internals::gpu_types::{AdaptiveStatus, STATUS_BUFFER_SIZE};
    use std::mem::offset_of;
    // The public AdaptiveStatus, then the largest segment's points and padding.
    let rust = [
        ("needed_points", offset_of!(AdaptiveStatus, needed_points)),
        ("drawn_points", offset_of!(AdaptiveStatus, drawn_points)),
        ("drawn_curves", offset_of!(AdaptiveStatus, drawn_curves)),
        ("clamped_segments", offset_of!(AdaptiveStatus, clamped_segments)),
        ("largest_segment", size_of::<AdaptiveStatus>()),
    ];
    for source in [COUNT_SOURCE, DRAW_SOURCE, MARKS_SOURCE] {
        let (size, members) = wgsl_layout(&parse(source), "AdaptiveStatus");
        assert_eq!(u64::from(size), STATUS_BUFFER_SIZE);
        let named: Vec<(String, u32)> = members.into_iter().filter(|(n, _)| !n.starts_with('_')).collect();
        let rust: Vec<(String, u32)> = rust.iter().map(|(n, o)| (n.to_string(), *o as u32)).collect();
        assert_eq!(named, rust);
    }
}

/// The WGSL constants that have a Rust copy, with the Rust value.
fn shared_constants() -> Vec<(&'static str, u64)> {
    use cardinal_tess::internals::gpu_types::{FLAG_TANGENTS, SEGMENT_CLOSED};
    use cardinal_tess::internals::{CURVE_BLOCK, CURVE_CLOSED, CURVE_DEGENERATE, CURVE_WORDS, SEGMENT_LAST_OPEN};
    use cardinal_tess::internals::{DRAW_BYTES, STATUS_OFFSET};
    let status = STATUS_OFFSET / 4;
    assert!(status + 8 <= DRAW_BYTES / 4, "the status fits the draw buffer");
    vec![
        ("WORKGROUP_SIZE", WORKGROUP_SIZE.into()),
        ("SEGMENT_BLOCK", SEGMENT_BLOCK.into()),
        ("BLOCK_POINTS", BLOCK_POINTS.into()),
        ("FLAG_TANGENTS", FLAG_TANGENTS.into()),
        ("RECORD_END_POINT", RECORD_END_POINT.into()),
        ("RECORD_CURVE_LAST", RECORD_CURVE_LAST.into()),
        ("RECORD_CLOSED", RECORD_CLOSED.into()),
        ("MAX_SAMPLES", cardinal_tess::spline::TessellateOptions::MAX_SAMPLES.into()),
        ("SPACING_WORDS", SPACING_WORDS),
        ("MAX_SPACING_POINTS", cardinal_tess::internals::spacing::MAX_SPACING_POINTS.into()),
        ("SCAN_TILE", SCAN_TILE.into()),
        ("SEGMENT_CLOSED", SEGMENT_CLOSED.into()),
        ("CURVE_CLOSED", CURVE_CLOSED.into()),
        ("SEGMENT_LAST_OPEN", SEGMENT_LAST_OPEN.into()),
        ("CURVE_DEGENERATE", CURVE_DEGENERATE.into()),
        ("CURVE_BLOCK", CURVE_BLOCK),
        ("CURVE_WORDS", CURVE_WORDS),
        // The mesh status words in the order the stroke's and the tube's read_status read them.
        ("STATUS_VERTICES_NEEDED", status),
        ("STATUS_INDICES_NEEDED", status + 1),
        ("STATUS_VERTICES_DRAWN", status + 2),
        ("STATUS_INDICES_DRAWN", status + 3),
        ("STATUS_CURVES_DRAWN", status + 4),
        ("STATUS_FIRST_DEGENERATE", status + 5),
        ("STATUS_DEGENERATE", status + 6),
        ("STATUS_UNUSED", status + 7),
    ]
}

#[test]
fn every_composed_shader_validates() {
    for (name, source) in SHADER_SOURCES {
        assert!(!validate(source).is_empty(), "{name} has entry points");
    }
}

#[test]
fn shared_constants_match_rust_in_every_shader() {
    let rust = shared_constants();
    let mut found = std::collections::BTreeSet::new();
    for (shader, source) in SHADER_SOURCES {
        let module = parse(source);
        for (_, c) in module.constants.iter() {
            let Some(name) = c.name.as_deref() else { continue };
            let Some(&(name, value)) = rust.iter().find(|(n, _)| *n == name) else { continue };
            match module.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => {
                    assert_eq!(u64::from(v), value, "{name} in {shader}")
                }
                ref other => panic!("{name} in {shader} is {other:?}"),
            }
            found.insert(name);
        }
    }
    for (name, _) in &rust {
        assert!(found.contains(name), "no shader holds {name}");
    }
}

#[test]
fn shared_constants_are_defined_by_one_module() {
    // Composition includes a module once, so one definition in shaders/ is one in every shader.
    let mut files = Vec::new();
    let mut dirs = vec![std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else {
                files.push((path.display().to_string(), std::fs::read_to_string(&path).unwrap()));
            }
        }
    }
    for (name, _) in shared_constants() {
        let declaration = format!("const {name}:");
        let defining: Vec<&str> = files
            .iter()
            .filter(|(_, text)| text.lines().any(|l| l.starts_with(&declaration)))
            .map(|(p, _)| p.as_str())
            .collect();
        assert_eq!(defining.len(), 1, "{name} is defined in {defining:?}");
    }
}

#[test]
fn stroke_shaders_validate_and_their_structs_match_rust() {
    use cardinal_tess::internals::gpu_types::{ControlParams, StrokeParams, StrokeSegment};
    use cardinal_tess::internals::{STROKE_CONTROLS_SOURCE, STROKE_SOURCE};
    use std::mem::offset_of;
    assert_eq!(validate(STROKE_SOURCE), ["count_stroke", "write_stroke", "finish_stroke"]);
    assert_eq!(validate(STROKE_CONTROLS_SOURCE), ["stroke_controls"]);
    let check = check_struct;
    let p = [
        offset_of!(StrokeParams, h),
        offset_of!(StrokeParams, wang_scale),
        offset_of!(StrokeParams, cos_half_turn),
        offset_of!(StrokeParams, round_step),
        offset_of!(StrokeParams, join_sine),
        offset_of!(StrokeParams, miter_limit),
        offset_of!(StrokeParams, join),
        offset_of!(StrokeParams, start_cap),
        offset_of!(StrokeParams, end_cap),
        offset_of!(StrokeParams, segments),
        offset_of!(StrokeParams, index_table),
        offset_of!(StrokeParams, groups_x),
        offset_of!(StrokeParams, vertex_capacity),
        offset_of!(StrokeParams, index_capacity),
        offset_of!(StrokeParams, _pad),
        offset_of!(StrokeParams, _pad) + 4,
    ];
    check(STROKE_SOURCE, "StrokeParams", size_of::<StrokeParams>(), &p);
    // B0, B1 then B2, B3 as two vec4s, then the topology.
    let points = offset_of!(StrokeSegment, points);
    let s = [
        points,
        points + 16,
        offset_of!(StrokeSegment, curve),
        offset_of!(StrokeSegment, first),
        offset_of!(StrokeSegment, last),
        offset_of!(StrokeSegment, flags),
    ];
    // One struct for both passes: the controls pass writes what the stroke pass reads.
    check(STROKE_SOURCE, "Segment", size_of::<StrokeSegment>(), &s);
    check(STROKE_CONTROLS_SOURCE, "Segment", size_of::<StrokeSegment>(), &s);
    let c = [
        offset_of!(ControlParams, tension),
        offset_of!(ControlParams, alpha),
        offset_of!(ControlParams, segments),
        offset_of!(ControlParams, groups_x),
    ];
    check(STROKE_CONTROLS_SOURCE, "ControlParams", size_of::<ControlParams>(), &c);
    // The controls pass reads 2D window points.
    assert!(STROKE_CONTROLS_SOURCE.contains("const DIMS: u32 = 2u;"));
}

#[test]
fn tube_shader_validates_and_its_params_match_rust() {
    use cardinal_tess::internals::TUBE_SOURCE;
    use cardinal_tess::internals::TubeParams;
    let entries = [
        "clear_status",
        "sample_segments",
        "block_reset_forward",
        "block_reset_backward",
        "block_forward",
        "block_backward",
        "find_tangents",
        "tangents_before",
        "tangents_after",
        "fix_tangents",
        "segment_frames",
        "curve_frames",
        "finish_tube",
        "write_rings",
        "write_ends",
    ];
    assert_eq!(validate(TUBE_SOURCE), entries);
    let (size, members) = wgsl_layout(&parse(TUBE_SOURCE), "TubeParams");
    assert_eq!(size as usize, size_of::<TubeParams>());
    macro_rules! offsets {
        ($($field:ident),*) => { vec![$((stringify!($field).to_string(), std::mem::offset_of!(TubeParams, $field) as u32)),*] };
    }
    let rust = offsets!(
        radius,
        radial,
        latitudes,
        caps,
        along,
        segments,
        curves,
        tension,
        alpha,
        segment_table,
        curve_table,
        around_table,
        segment_work,
        curve_work,
        status_work,
        vertex_capacity,
        index_capacity,
        samples,
        blocks
    );
    let members: Vec<(String, u32)> = members.into_iter().filter(|(n, _)| !n.starts_with('_')).collect();
    assert_eq!(members, rust);
    assert_eq!(size % 16, 0, "a uniform's size is a multiple of 16");
    // The vertex the shader writes as two vec4 is TubeVertex's 32 bytes.
    assert_eq!(size_of::<cardinal_tess::gpu::TubeVertex>(), 32);
    // The work words a sample and a segment (shaders/tube/work.wgsl) are the Rust work layout's
    // (src/gpu/tube/mesh.rs), and its two status words hold the shader's.
    let module = parse(TUBE_SOURCE);
    let (samples, segments) = (cardinal_tess::internals::SAMPLE_WORDS, cardinal_tess::internals::SEGMENT_WORDS);
    assert_eq!(u64::from(wgsl_u32_const(&module, "SAMPLE_WORDS")), samples);
    assert_eq!(u64::from(wgsl_u32_const(&module, "SEGMENT_WORDS")), segments);
    assert!(wgsl_u32_const(&module, "WORK_CURVES_DRAWN") < 2 && wgsl_u32_const(&module, "WORK_BLOCK") < 2);
}

/// The value of the u32 constant `name` of `module`.
fn wgsl_u32_const(module: &naga::Module, name: &str) -> u32 {
    let (_, c) = module.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name)).expect(name);
    match module.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::U32(v)) => v,
        ref other => panic!("{name} is {other:?}"),
    }
}
