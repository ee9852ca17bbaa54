// #import tube/common

// The `work` buffer, vec4 words the passes hand on to each other (laid out by `tables` in
// src/gpu/tube/mesh.rs: SAMPLE_WORDS a sample from word 0, SEGMENT_WORDS a segment from
// params.segment_work, CURVE_WORDS a curve from params.curve_work, two status words at
// params.status_work), each word named and read and written through the functions below.
//
// A known tangent is a word (unit tangent, its sample as f32 bits, or NONE when there is none);
// a carried tangent a word (unit tangent, 1.0 when there is one, else all zero).

fn load_work(i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(work[i]);
}
fn store_work(i: u32, v: vec4<f32>) {
    work[i] = bitcast<vec4<u32>>(v);
}

fn has_tangent(v: vec4<f32>) -> bool {
    return bitcast<u32>(v.w) != NONE;
}

// A sample's words.

const SAMPLE_WORDS: u32 = 3u;
// (position, segment + u): sample_segments.
const SAMPLE_POINT: u32 = 0u;
// (unit tangent, segment index as u32): sample_segments, zero tangents fixed by fix_tangents.
const SAMPLE_TANGENT: u32 = 1u;
// (frame from perpendicular(t) at the segment's first sample, arc from that sample):
// segment_frames; fix_tangents's scratch (the carried tangent after the sample) before it.
const SAMPLE_FRAME: u32 = 2u;

fn sample_word(i: u32, k: u32) -> u32 {
    return SAMPLE_WORDS * i + k;
}
fn sample_position(i: u32) -> vec3<f32> {
    return load_work(sample_word(i, SAMPLE_POINT)).xyz;
}
fn sample_tangent_unit(i: u32) -> vec3<f32> {
    return load_work(sample_word(i, SAMPLE_TANGENT)).xyz;
}
// The segment sample i belongs to.
fn sample_segment(i: u32) -> u32 {
    return work[sample_word(i, SAMPLE_TANGENT)].w;
}
fn store_sample_tangent(i: u32, t: vec3<f32>, s: u32) {
    work[sample_word(i, SAMPLE_TANGENT)] = vec4<u32>(bitcast<vec3<u32>>(t), s);
}

// A segment's words.

const SEGMENT_WORDS: u32 = 6u;
// The segment's first and last non-zero tangents (known tangents): sample_segments.
const SEGMENT_FIRST_TANGENT: u32 = 0u;
const SEGMENT_LAST_TANGENT: u32 = 1u;
// The nearest non-zero tangents before and after the segment along its curve (carried
// tangents): tangents_before and tangents_after.
const SEGMENT_TANGENT_BEFORE: u32 = 2u;
const SEGMENT_TANGENT_AFTER: u32 = 3u;
// segment_frames: (the rotation to carry into the next segment, chord length to it, -);
// curve_frames then: (the rotation at the segment's start, the arc length at its start, -).
const SEGMENT_FRAME: u32 = 4u;
// x: 1 when every sample is at the segment's first position, else 0 (sample_segments).
const SEGMENT_SAME: u32 = 5u;

fn segment_word(s: u32, k: u32) -> u32 {
    return params.segment_work + SEGMENT_WORDS * s + k;
}

fn segment_is_same(s: u32) -> bool {
    return work[segment_word(s, SEGMENT_SAME)].x == 1u;
}
fn set_segment_same(s: u32, same: u32) {
    work[segment_word(s, SEGMENT_SAME)] = vec4<u32>(same, 0u, 0u, 0u);
}

// A curve's words, carried between the blocks of the curve walks (tube/blocks.wgsl).

const CURVE_WORDS: u32 = 5u;
// The curve's first and last non-zero tangents (known tangents): find_tangents.
const CURVE_FIRST_TANGENT: u32 = 0u;
const CURVE_LAST_TANGENT: u32 = 1u;
// The tangent carried from one block to the next (a carried tangent): tangents_before, then
// tangents_after.
const CURVE_CARRIED: u32 = 2u;
// (the rotation so far as (cos, sin) f32 bits, 1 when every sample so far is at the curve's
// first sample, 1 when the curve is degenerate), as u32: find_tangents, tangents_before,
// curve_frames.
const CURVE_STATE: u32 = 3u;
// (the seam angle phi, the curve's length, 0, 0) as f32; the length so far while curve_frames
// walks.
const CURVE_TOTALS: u32 = 4u;

fn curve_word(c: u32, k: u32) -> u32 {
    return params.curve_work + CURVE_WORDS * c + k;
}

fn curve_first_tangent(c: u32) -> vec4<f32> {
    return load_work(curve_word(c, CURVE_FIRST_TANGENT));
}
fn curve_last_tangent(c: u32) -> vec4<f32> {
    return load_work(curve_word(c, CURVE_LAST_TANGENT));
}
fn set_curve_tangents(c: u32, first: vec4<f32>, last: vec4<f32>) {
    store_work(curve_word(c, CURVE_FIRST_TANGENT), first);
    store_work(curve_word(c, CURVE_LAST_TANGENT), last);
}

fn curve_carried(c: u32) -> vec4<f32> {
    return load_work(curve_word(c, CURVE_CARRIED));
}
fn set_curve_carried(c: u32, carried: vec4<f32>) {
    store_work(curve_word(c, CURVE_CARRIED), carried);
}

fn curve_state(c: u32) -> vec4<u32> {
    return work[curve_word(c, CURVE_STATE)];
}
fn curve_is_same(c: u32) -> bool {
    return curve_state(c).z == 1u;
}
fn curve_is_degenerate(c: u32) -> bool {
    return curve_state(c).w != 0u;
}
fn curve_rotation(c: u32) -> vec2<f32> {
    return load_work(curve_word(c, CURVE_STATE)).xy;
}
// The whole state: no rotation yet (zero bits), `same`, not degenerate.
fn reset_curve_state(c: u32, same: bool) {
    work[curve_word(c, CURVE_STATE)] = vec4<u32>(0u, 0u, select(0u, 1u, same), 0u);
}
// The whole state: no rotation yet (zero bits), the same flag kept, degenerate.
fn set_curve_degenerate(c: u32) {
    work[curve_word(c, CURVE_STATE)] = vec4<u32>(0u, 0u, curve_state(c).z, 1u);
}
// The rotation so far, the flags kept.
fn set_curve_rotation(c: u32, z: vec2<f32>) {
    let state = curve_state(c);
    work[curve_word(c, CURVE_STATE)] = vec4<u32>(bitcast<vec2<u32>>(z), state.zw);
}

fn curve_seam_angle(c: u32) -> f32 {
    return load_work(curve_word(c, CURVE_TOTALS)).x;
}
fn curve_length(c: u32) -> f32 {
    return load_work(curve_word(c, CURVE_TOTALS)).y;
}
fn set_curve_totals(c: u32, phi: f32, arc: f32) {
    store_work(curve_word(c, CURVE_TOTALS), vec4<f32>(phi, arc, 0.0, 0.0));
}

// The status words.

// x: the whole curves drawn (finish_tube), which write_rings and write_ends read.
const WORK_CURVES_DRAWN: u32 = 0u;
// x: the block the curve walks are at (tube/blocks.wgsl).
const WORK_BLOCK: u32 = 1u;

fn curves_drawn() -> u32 {
    return work[params.status_work + WORK_CURVES_DRAWN].x;
}
fn set_curves_drawn(drawn: u32) {
    work[params.status_work + WORK_CURVES_DRAWN] = vec4<u32>(drawn, 0u, 0u, 0u);
}

fn block() -> u32 {
    return work[params.status_work + WORK_BLOCK].x;
}
fn set_block(b: u32) {
    work[params.status_work + WORK_BLOCK] = vec4<u32>(b, 0u, 0u, 0u);
}
