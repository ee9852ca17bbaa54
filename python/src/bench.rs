//! `_native._library_seconds`: the Rust library's own time for a batch (building the batch and
//! tessellating it, nothing Python needs), the baseline that `benches/overhead.py` compares
//! the Python call against.

use std::time::Instant;

use cardinal_tess::{CurveBatch, Ends, TessellateOptions};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use crate::backend;
use crate::errors::to_py;
use crate::input;
use crate::options::Backend;

/// Seconds of each of `repeats` runs of `CurveBatch::from_flat` + tessellate, on `backend`.
#[pyfunction]
#[pyo3(signature = (points, offsets, samples, backend="cpu", repeats=5))]
pub fn _library_seconds(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    offsets: &Bound<'_, PyAny>,
    samples: u32,
    backend: &str,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let backend = Backend::parse(backend)?;
    let flat = input::read(points, Some(offsets))?;
    let options = TessellateOptions::DEFAULT.with_samples(samples);
    py.detach(|| {
        let mut seconds = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            // The caller's own vectors, as a Rust user has them: not timed.
            let (coords, offsets) = (flat.coords.clone(), flat.offsets.clone());
            let start = Instant::now();
            let batch = CurveBatch::from_flat(flat.dims, coords, offsets, Ends::Reflect).map_err(to_py)?;
            let (t, _) = backend::run(backend, batch.point_count(), |gpu| backend::tessellate(gpu, &batch, &options))
                .map_err(PyRuntimeError::new_err)?;
            let t = t.map_err(to_py)?;
            seconds.push(start.elapsed().as_secs_f64());
            drop(t); // freed outside the timing, as the Python call's arrays are
        }
        Ok(seconds)
    })
}
