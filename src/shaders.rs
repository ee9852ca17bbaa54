//! The crate's WGSL, each shader composed by build.rs from its entry module under shaders/ and
//! the modules it imports (`// #import dir/name` lines), every module once.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
