//! The tests that need a GPU adapter (lavapipe in CI): the GPU against the CPU reference, embedding,
//! strokes and tubes. Without an adapter they fail naming the fix, unless CARDINAL_TESS_SKIP_GPU=1
//! (then they show as ignored). A few CPU-only checks live beside the GPU ones of their file.

#[path = "../common/mod.rs"]
mod common;

mod coordinate_range;
mod embed;
mod golden;
mod parameterization;
mod parity;
mod spacing;
mod spacing_embedded;
mod stroke;
mod tolerance;
mod tolerance_counts;
mod tube;
