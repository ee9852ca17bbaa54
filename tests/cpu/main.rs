//! The tests that need no GPU: the CPU reference, spacing, strokes, tubes and shader validation
//! through naga.

#[path = "../common/mod.rs"]
mod common;

mod local_origin;
mod reference;
mod shader_layout;
mod spacing;
mod stroke;
mod tube;
