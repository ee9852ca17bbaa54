//! Lines in float64 far from the origin, for `cardinal_tess.geo`: each curve pushed relative
//! to its first point (the library's `CurveBatch::push_curve_f64`), the points back in float64
//! (`Tessellation::curve_points_f64`: the input's own at u = 0 and at the ends), a closed
//! curve's first point repeated after its last, as shapely's rings hold it.

use cardinal_tess::{CurveBatch, Dims, Ends};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use crate::errors::{to_py, value_error};
use crate::options::{self, Backend};
use crate::{backend, guarded};

/// Smoothed points and the offsets of their curves.
type Smoothed<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// (points float64 (M, D), offsets int64 (curves + 1,)): the smoothed lines of `points` (float64 (N, D),
/// C order) cut by `offsets` (int64), closed ones (rings, without their closing repeat)
/// closed again. Options as `tessellate`'s; the GIL released while computing.
#[pyfunction]
#[pyo3(signature = (points, offsets, *, closed, tension=0.5, samples=None, alpha=0.0, backend="auto", tolerance=None, spacing=None))]
#[allow(clippy::too_many_arguments)] // Python's keyword arguments
pub fn smooth_lines<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    offsets: PyReadonlyArray1<'py, i64>,
    closed: bool,
    tension: f64,
    samples: Option<&Bound<'py, PyAny>>,
    alpha: f64,
    backend: &str,
    tolerance: Option<f64>,
    spacing: Option<f64>,
) -> PyResult<Smoothed<'py>> {
    let backend = Backend::parse(backend)?;
    let samples = samples.map(options::samples).transpose()?.unwrap_or(16);
    let options = options::build(tension, options::alpha(alpha, None)?, samples, false, (tolerance, spacing))?;
    let dims = Dims::from_count(points.shape()[1]).map_err(to_py)?;
    let (coords, offsets) = (points.as_slice()?, offsets.as_slice()?);
    let ends = if closed { Ends::Closed } else { Ends::Reflect };
    let d = dims.count();
    let lines: Vec<&[f64]> = offsets
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0] as usize, w[1] as usize);
            coords.get(a * d..b * d).filter(|_| a <= b)
        })
        .collect::<Option<_>>()
        .ok_or_else(|| value_error("offsets must be non-decreasing and within the points"))?;
    let (flat, out_offsets) = py.detach(|| {
        guarded(|| {
            let total: usize = lines.iter().map(|l| l.len() / d).sum();
            let (result, _) = backend::run(backend, total, |gpu| smooth(gpu, dims, &lines, ends, &options))
                .map_err(PyRuntimeError::new_err)?;
            result.map_err(to_py)
        })
    })?;
    let rows = flat.len() / dims.count();
    let points = Array2::from_shape_vec((rows, dims.count()), flat).map_err(|e| value_error(e.to_string()))?;
    Ok((points.into_pyarray(py), out_offsets.into_pyarray(py)))
}

/// The smoothed `lines` (f64) and their output offsets: on the GPU in one batch, on the CPU in
/// pieces of about 32 768 control points, whose f32 tessellation stays in the cache (and in
/// memory the allocator reuses) on its way to f64.
fn smooth(
    mut gpu: Option<&mut cardinal_tess::gpu::GpuTessellator>,
    dims: Dims,
    lines: &[&[f64]],
    ends: Ends,
    options: &cardinal_tess::TessellateOptions,
) -> cardinal_tess::Result<(Vec<f64>, Vec<i64>)> {
    let d = dims.count();
    let piece = if gpu.is_some() { usize::MAX } else { 1 << 15 };
    let (mut flat, mut out_offsets) = (Vec::new(), vec![0i64]);
    let mut rest = lines;
    while !rest.is_empty() {
        let mut batch = CurveBatch::new(dims);
        let mut taken = 0;
        while taken < rest.len() && (taken == 0 || batch.point_count() + rest[taken].len() / d <= piece) {
            batch.push_curve_f64(rest[taken], ends)?;
            taken += 1;
        }
        let t = backend::tessellate(gpu.as_deref_mut(), &batch, options)?;
        for (c, line) in rest[..taken].iter().enumerate() {
            t.curve_points_f64(c, line, ends, &mut flat);
            if ends == Ends::Closed {
                flat.extend_from_slice(&line[..d]);
            }
            out_offsets.push((flat.len() / d) as i64);
        }
        rest = &rest[taken..];
    }
    Ok((flat, out_offsets))
}
