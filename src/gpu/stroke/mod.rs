//! Strokes on the GPU: the engine's strokes from control points ([`engine`]), the stroke mesh pass
//! over Bézier segments ([`mesh`]), where it writes ([`output`]), the structs it shares with WGSL
//! ([`types`]) and drawing stroke meshes ([`draw`]).

pub(crate) mod draw;
pub(crate) mod engine;
pub(crate) mod mesh;
pub(crate) mod output;
pub(crate) mod types;
