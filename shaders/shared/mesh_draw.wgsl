// The draw buffer of a GPU-made mesh (the stroke's and the tube's; `DRAW_BYTES` in
// src/gpu/device/mesh_buffers.rs): DrawIndexedIndirectArgs in words [0, 5), then from word
// STATUS_OFFSET / 4 the status words, which `read_status` reads in this order.
// tests/cpu/shader_layout.rs checks them against Rust.
const STATUS_VERTICES_NEEDED: u32 = 8u;
const STATUS_INDICES_NEEDED: u32 = 9u;
const STATUS_VERTICES_DRAWN: u32 = 10u;
const STATUS_INDICES_DRAWN: u32 = 11u;
const STATUS_CURVES_DRAWN: u32 = 12u;
// The tube's: its first degenerate curve and their count (the stroke writes 0).
const STATUS_FIRST_DEGENERATE: u32 = 13u;
const STATUS_DEGENERATE: u32 = 14u;
// Unused (0).
const STATUS_UNUSED: u32 = 15u;
