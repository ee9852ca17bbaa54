//! Points on the GPU: a batch uploaded for recording ([`prepared`]), where its points go
//! ([`output`]), the uniform kernel ([`pipeline`]), tolerance and spacing mode's per-segment
//! counts, scan and evaluation made on the GPU ([`adaptive`], its passes in
//! [`adaptive_pipelines`]; spacing mode's own in [`spacing`]), embedded and headless alike;
//! [`preview`] draws points as lines.

pub(crate) mod adaptive;
pub(crate) mod adaptive_pipelines;
pub(crate) mod output;
pub(crate) mod pipeline;
pub(crate) mod prepared;
pub(crate) mod preview;
pub(crate) mod product;
pub(crate) mod spacing;
