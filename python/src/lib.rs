//! `cardinal_tess._native`: the library for Python. NumPy arrays in (flat points and per-curve
//! offsets, or a list of curves) and out; the GPU (one device per process) or the CPU; the GIL
//! released while computing. Every failure is a Python exception, never a panic across FFI.

mod backend;
mod bench;
mod errors;
mod geo;
mod info;
mod input;
mod options;
mod output;

use std::panic::{AssertUnwindSafe, catch_unwind};

use cardinal_tess::{CurveBatch, bezier::to_bezier};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use crate::errors::{to_py, value_error};
use crate::options::Backend;
use crate::output::{Parts, PyTessellation};

/// Runs `f` (without the GIL), turning a panic, which the library never means to raise, into
/// a RuntimeError rather than relying on PyO3's PanicException.
fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(PyRuntimeError::new_err(format!("cardinal_tess failed internally (a bug, please report it): {what}")))
    })
}

/// Tessellates Cardinal splines: S samples per segment (u = j / S, j = 0..S-1) and an open
/// curve's end point; endpoints equal the control points bit for bit.
///
/// points: an (N, D) float32 or float64 array (D = 2, 3 or 4, any layout), or a list of
///     (n_i, D) arrays, one per curve (offsets must then be None).
/// offsets: integers, one per curve plus one, non-decreasing from 0 to N; None: one curve.
/// tension: k in [0, 1] (0.5 is Catmull-Rom). samples: S in 1..=65536.
/// ends: "reflect", "clamp", "phantom" or "closed".
/// alpha: in [0, 1], or param: "uniform", "centripetal" or "chordal".
/// tangents: also output dF/du. backend: "auto", "gpu" or "cpu".
/// tolerance: instead of samples, each segment's own count n_i, so that the polyline strays at
///     most this far from the curve (u = j / n_i); on either backend.
/// spacing: instead of samples, a point every D of arc length from each curve's first point
///     (an open curve also ends with its end point); u is each point's own; on either backend.
///
/// Returns a Tessellation with the NPZ output's arrays: points (float32 (M, D)), offsets
/// (int64), curve (int64), segment (int32), u (float32) and tangents (float32 (M, D) or None).
/// Raises ValueError naming the curve and point for bad input (TypeError for a wrong type or
/// dtype), RuntimeError when the GPU is missing (backend="gpu") or fails. The GIL is released
/// while computing.
#[pyfunction]
#[pyo3(signature = (points, offsets=None, *, tension=0.5, samples=None, ends="reflect", alpha=0.0, param=None, tangents=false, backend="auto", tolerance=None, spacing=None),
    // samples is taken as any object (to word a bad one as the library does); its default is 16.
    text_signature = "(points, offsets=None, *, tension=0.5, samples=16, ends='reflect', alpha=0.0, param=None, tangents=False, backend='auto', tolerance=None, spacing=None)")]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments
fn tessellate(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    offsets: Option<&Bound<'_, PyAny>>,
    tension: f64,
    samples: Option<&Bound<'_, PyAny>>,
    ends: &str,
    alpha: f64,
    param: Option<&str>,
    tangents: bool,
    backend: &str,
    tolerance: Option<f64>,
    spacing: Option<f64>,
) -> PyResult<PyTessellation> {
    let backend = Backend::parse(backend)?;
    let ends = options::ends(ends)?;
    let modes = [samples.is_some(), tolerance.is_some(), spacing.is_some()];
    if modes.iter().filter(|&&m| m).count() > 1 {
        return Err(value_error(
            "samples, tolerance and spacing are exclusive: give one (tolerance and spacing choose each segment's samples)",
        ));
    }
    let samples = samples.map(options::samples).transpose()?.unwrap_or(16);
    let options = options::build(tension, options::alpha(alpha, param)?, samples, tangents, (tolerance, spacing))?;
    let mut flat = input::read(points, offsets)?;
    let (parts, ran) = py.detach(|| {
        guarded(|| {
            let batch = CurveBatch::from_flat(flat.dims, std::mem::take(&mut flat.coords), flat.offsets.clone(), ends)
                .map_err(|e| flat.explain(e))?;
            let (result, ran) =
                backend::run(backend, batch.point_count(), |gpu| backend::tessellate(gpu, &batch, &options))
                    .map_err(PyRuntimeError::new_err)?;
            let parts = Parts::new(result.map_err(to_py)?, ends.is_open()).map_err(value_error)?;
            Ok((parts, ran))
        })
    })?;
    PyTessellation::new(py, parts, ran)
}

/// Every segment as its exact cubic Bézier: (controls, offsets), controls float32 of shape
/// (S, 4, D) (B0 = P_i, B1 = P_i + T_i / 3, B2 = P_{i+1} - T_{i+1} / 3, B3 = P_{i+1}) and
/// offsets int64, curve c owning segments offsets[c]:offsets[c + 1]. Inputs and errors as for
/// tessellate; it runs on the CPU (backend="gpu" is a ValueError: there is no GPU path).
#[pyfunction]
#[pyo3(signature = (points, offsets=None, *, tension=0.5, ends="reflect", alpha=0.0, param=None, backend="auto"))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments
fn bezier<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    offsets: Option<&Bound<'py, PyAny>>,
    tension: f64,
    ends: &str,
    alpha: f64,
    param: Option<&str>,
    backend: &str,
) -> PyResult<output::BezierArrays<'py>> {
    // The Bézier form is a few multiply-adds per segment and has no GPU path (as the CLI's).
    if Backend::parse(backend)? == Backend::Gpu {
        return Err(value_error("bezier has no GPU path: use backend=\"auto\" or \"cpu\""));
    }
    let ends = options::ends(ends)?;
    let options = options::build(tension, options::alpha(alpha, param)?, 1, false, (None, None))?;
    let mut flat = input::read(points, offsets)?;
    let (controls, segments) = py.detach(|| {
        guarded(|| {
            let batch = CurveBatch::from_flat(flat.dims, std::mem::take(&mut flat.coords), flat.offsets.clone(), ends)
                .map_err(|e| flat.explain(e))?;
            Ok(to_bezier(&batch, &options).map_err(to_py)?.into_parts())
        })
    })?;
    output::beziers(py, controls, segments, flat.dims)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(tessellate, m)?)?;
    m.add_function(wrap_pyfunction!(bezier, m)?)?;
    m.add_function(wrap_pyfunction!(geo::smooth_lines, m)?)?;
    m.add_function(wrap_pyfunction!(info::info, m)?)?;
    m.add_function(wrap_pyfunction!(bench::_library_seconds, m)?)?;
    m.add_class::<PyTessellation>()?;
    m.add("MAX_COORDINATE", cardinal_tess::MAX_COORDINATE)?;
    m.add("MAX_SAMPLES", cardinal_tess::TessellateOptions::MAX_SAMPLES)?;
    Ok(())
}
