//! Tubes on the GPU: the sweep pass with rotation-minimizing frames ([`mesh`]) and where it
//! writes ([`output`]).

pub(crate) mod mesh;
pub(crate) mod output;
