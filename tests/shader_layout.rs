//! Shader validation and Rust/WGSL struct layout through naga, with no GPU.

use cardinal_tess::gpu::preview::PREVIEW_SOURCE;
use cardinal_tess::internals::gpu_types::{
    BLOCK_POINTS, DRAW_ARGS_BUFFER_SIZE, DRAW_ARGS_OFFSET, DRAW_INDEXED_ARGS_OFFSET, DrawCounts, OutputParams, Params,
    SegmentRecord, WORKGROUP_SIZE,
};
use cardinal_tess::internals::{DRAW_ARGS_SOURCE, SCALAR_STORES_SHADER_SOURCE, SHADER_SOURCE, STORE_LIMIT_SOURCE};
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
    let entries = ["tessellate", "tessellate_variable"];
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
    assert_eq!(validate(STORE_LIMIT_SOURCE), ["store_limit"]);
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
fn indirect_args_offsets_match_wgpu() {
    // The shader writes 9 u32: DrawIndexedIndirectArgs (5) then DrawIndirectArgs (4).
    assert_eq!(DRAW_INDEXED_ARGS_OFFSET, 0);
    assert_eq!(DRAW_ARGS_OFFSET as usize, size_of::<wgpu::util::DrawIndexedIndirectArgs>());
    assert_eq!(DRAW_ARGS_BUFFER_SIZE as usize, DRAW_ARGS_OFFSET as usize + size_of::<wgpu::util::DrawIndirectArgs>());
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
fn segment_records_are_three_u32_words_as_the_shader_reads_them() {
    // The shader reads a record as records[3 r], records[3 r + 1], records[3 r + 2].
    assert_eq!(size_of::<SegmentRecord>(), 12);
    assert_eq!(std::mem::offset_of!(SegmentRecord, first_point), 0);
    assert_eq!(std::mem::offset_of!(SegmentRecord, out_offset), 4);
    assert_eq!(std::mem::offset_of!(SegmentRecord, count), 8);
    assert!(SHADER_SOURCE.contains("let r = record * 3u;"));
}

#[test]
fn shader_constants_match_rust() {
    let module = module();
    let value = |name: &str| {
        let (_, c) = module.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name)).expect(name);
        match module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::U32(v)) => v,
            ref other => panic!("{name} is {other:?}"),
        }
    };
    assert_eq!(value("WORKGROUP_SIZE"), WORKGROUP_SIZE);
    assert_eq!(value("BLOCK_POINTS"), BLOCK_POINTS);
}
