//! Points on the GPU: a batch uploaded for recording ([`prepared`]), where its points go
//! ([`output`]), the uniform kernel ([`pipeline`]), tolerance mode's per-segment counts made on the
//! GPU ([`adaptive`], its passes in [`adaptive_pipelines`]), spacing mode on the engine
//! ([`spacing`]) and, still separate, the headless path's own spacing passes
//! ([`headless_spacing`]); [`preview`] draws points as lines.

pub(crate) mod adaptive;
pub(crate) mod adaptive_pipelines;
pub(crate) mod headless_spacing;
pub(crate) mod headless_spacing_plan;
pub(crate) mod output;
pub(crate) mod pipeline;
pub(crate) mod prepared;
pub(crate) mod preview;
pub(crate) mod spacing;
