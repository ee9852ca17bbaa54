//! The library's output as NumPy arrays, the NPZ output's names and dtypes. `points` and
//! `tangents` take over the library's vectors (no copy). `curve`, `segment` and `u` are derived
//! from the per-curve layout, as the library's `point_info` derives them, on first access (and
//! kept): 16 bytes a point that a caller who needs only the points never pays for.

use std::sync::OnceLock;

use cardinal_tess::{Dims, Tessellation, sample_u};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::backend::Ran;
use crate::errors::value_error;

/// What `curve`, `segment` and `u` are derived from: per curve, not per point.
struct Layout {
    /// Output offsets, one per curve plus one.
    offsets: Vec<usize>,
    /// Segments of each curve.
    segments: Vec<usize>,
    samples: u32,
    /// Whether every segment has `samples` (false in tolerance mode, where each has its own).
    uniform: bool,
    /// Whether curves emit their end point after the last segment.
    open: bool,
}

/// `curve`, `segment` and `u` as NumPy arrays.
type PerPointArrays = (Py<PyArray1<i64>>, Py<PyArray1<i32>>, Py<PyArray1<f32>>);

/// Bézier control points (S, 4, D) and per-curve segment offsets.
pub type BezierArrays<'py> = (Bound<'py, PyArray3<f32>>, Bound<'py, PyArray1<i64>>);

/// The per-point arrays.
struct PerPoint {
    curve: Vec<i64>,
    segment: Vec<i32>,
    u: Vec<f32>,
}

impl Layout {
    fn of(t: &Tessellation, open: bool) -> Result<Layout, String> {
        let segments: Vec<usize> = (0..t.curve_count()).map(|c| t.segment_count(c).unwrap_or(0)).collect();
        if let Some(c) = segments.iter().position(|&s| s > i32::MAX as usize + 1) {
            return Err(format!("curve {c} has more segments than the int32 `segment` array holds"));
        }
        let uniform = t.segment_samples().is_none();
        Ok(Layout { offsets: t.curve_offsets().to_vec(), segments, samples: t.samples(), uniform, open })
    }

    /// Whether every segment has S samples and every open curve its end point (uniform mode; a
    /// tolerance-mode layout never is, even where its counts happen to add up the same): then the
    /// per-point arrays follow from this table alone.
    fn is_regular(&self) -> bool {
        let s = self.samples as usize;
        self.uniform
            && self
                .segments
                .iter()
                .enumerate()
                .all(|(c, &n)| self.offsets[c + 1] - self.offsets[c] == n * s + usize::from(self.open && n > 0))
    }

    /// The per-point arrays of a regular layout; `curve` on one core, `segment` and `u` on another.
    fn per_point(&self) -> PerPoint {
        let m = *self.offsets.last().unwrap_or(&0);
        let samples = self.samples as usize;
        let u_of_segment: Vec<f32> = (0..self.samples).map(|j| sample_u(j, self.samples)).collect();
        let end_u = sample_u(self.samples, self.samples);
        let (curve, (segment, u)) = rayon::join(
            || {
                let mut curve = Vec::with_capacity(m);
                for (c, &end) in self.offsets.iter().skip(1).enumerate() {
                    curve.resize(end, c as i64);
                }
                curve
            },
            || {
                let (mut segment, mut u) = (Vec::with_capacity(m), Vec::with_capacity(m));
                for &n in &self.segments {
                    // n <= 2^31 (checked in `of`), so every index fits an i32.
                    for s in 0..n {
                        segment.resize(segment.len() + samples, s as i32);
                        u.extend_from_slice(&u_of_segment);
                    }
                    if self.open && n > 0 {
                        segment.push((n - 1) as i32);
                        u.push(end_u);
                    }
                }
                (segment, u)
            },
        );
        PerPoint { curve, segment, u }
    }
}

/// The per-point arrays of any layout, point by point through the library's own table.
fn per_point_of(t: &Tessellation) -> PerPoint {
    let m = t.len();
    let (mut curve, mut segment, mut u) = (Vec::with_capacity(m), Vec::with_capacity(m), Vec::with_capacity(m));
    for c in 0..t.curve_count() {
        for (s, v, _) in t.curve_points(c) {
            curve.push(c as i64);
            segment.push(s as i32);
            u.push(v);
        }
    }
    PerPoint { curve, segment, u }
}

/// Everything a `Tessellation` holds, still in Rust (made without the GIL).
pub struct Parts {
    dims: Dims,
    points: Vec<f32>,
    tangents: Option<Vec<f32>>,
    layout: Layout,
    /// Made now only when the layout is not regular (the library's table is needed then).
    per_point: Option<PerPoint>,
}

impl Parts {
    /// Takes `t` apart; `open` says whether its curves emit their end point.
    pub fn new(t: Tessellation, open: bool) -> Result<Parts, String> {
        let layout = Layout::of(&t, open)?;
        let per_point = (!layout.is_regular()).then(|| per_point_of(&t));
        let dims = t.dims();
        let (points, tangents) = t.into_parts();
        Ok(Parts { dims, points, tangents, layout, per_point })
    }
}

/// The result of `cardinal_tess.tessellate`: NumPy arrays, as in the NPZ output.
#[pyclass(frozen, module = "cardinal_tess", name = "Tessellation")]
pub struct PyTessellation {
    /// float32 (M, D): every output point, curve after curve.
    #[pyo3(get)]
    points: Py<PyArray2<f32>>,
    /// int64 (curves + 1,): curve c emits points offsets[c]..offsets[c + 1].
    #[pyo3(get)]
    offsets: Py<PyArray1<i64>>,
    /// float32 (M, D) dF/du at each point, or None unless tangents=True.
    #[pyo3(get)]
    tangents: Option<Py<PyArray2<f32>>>,
    /// "gpu" or "cpu": where it ran.
    #[pyo3(get)]
    backend: &'static str,
    layout: Layout,
    per_point: OnceLock<PerPointArrays>,
}

impl PyTessellation {
    pub fn new(py: Python<'_>, parts: Parts, ran: Ran) -> PyResult<Self> {
        let d = parts.dims.count();
        let offsets: Vec<i64> = parts.layout.offsets.iter().map(|&o| o as i64).collect();
        let made = Self {
            points: matrix(py, parts.points, d)?.unbind(),
            tangents: parts.tangents.map(|t| matrix(py, t, d)).transpose()?.map(Bound::unbind),
            offsets: offsets.into_pyarray(py).unbind(),
            backend: match ran {
                Ran::Gpu => "gpu",
                Ran::Cpu => "cpu",
            },
            layout: parts.layout,
            per_point: OnceLock::new(),
        };
        if let Some(per_point) = parts.per_point {
            made.keep(py, per_point);
        }
        Ok(made)
    }

    fn keep(&self, py: Python<'_>, p: PerPoint) {
        let arrays =
            (p.curve.into_pyarray(py).unbind(), p.segment.into_pyarray(py).unbind(), p.u.into_pyarray(py).unbind());
        // Two threads may race here; the first one's arrays are kept, and equal the other's.
        let _ = self.per_point.set(arrays);
    }

    fn per_point(&self, py: Python<'_>) -> &PerPointArrays {
        if self.per_point.get().is_none() {
            let made = py.detach(|| self.layout.per_point());
            self.keep(py, made);
        }
        self.per_point.get().expect("set just above")
    }
}

#[pymethods]
impl PyTessellation {
    /// int64 (M,): the input curve of each point.
    #[getter]
    fn curve(&self, py: Python<'_>) -> Py<PyArray1<i64>> {
        self.per_point(py).0.clone_ref(py)
    }
    /// int32 (M,): the segment of each point within its curve.
    #[getter]
    fn segment(&self, py: Python<'_>) -> Py<PyArray1<i32>> {
        self.per_point(py).1.clone_ref(py)
    }
    /// float32 (M,): the segment's own parameter j / S (1 for an open curve's end point).
    #[getter]
    fn u(&self, py: Python<'_>) -> Py<PyArray1<f32>> {
        self.per_point(py).2.clone_ref(py)
    }

    fn __len__(&self) -> usize {
        *self.layout.offsets.last().unwrap_or(&0)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let shape = self.points.bind(py).shape().to_vec();
        let curves = self.layout.offsets.len().saturating_sub(1);
        let tangents = if self.tangents.is_some() { " with tangents" } else { "" };
        format!(
            "<cardinal_tess.Tessellation of {} {}D points{tangents} in {curves} curves, on the {}>",
            shape[0],
            shape[1],
            self.backend.to_uppercase()
        )
    }
}

/// An (rows, d) array over `values` (rows * d of them), without a copy.
fn matrix<'py>(py: Python<'py>, values: Vec<f32>, d: usize) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let rows = values.len() / d;
    let array = Array2::from_shape_vec((rows, d), values).map_err(|e| value_error(e.to_string()))?;
    Ok(array.into_pyarray(py))
}

/// Bézier control points as an (S, 4, D) array and per-curve segment offsets, without a copy.
pub fn beziers<'py>(
    py: Python<'py>,
    controls: Vec<f32>,
    segments: Vec<usize>,
    dims: Dims,
) -> PyResult<BezierArrays<'py>> {
    let d = dims.count();
    let count = controls.len() / (4 * d);
    let controls = Array3::from_shape_vec((count, 4, d), controls).map_err(|e| value_error(e.to_string()))?;
    let offsets: Vec<i64> = segments.into_iter().map(|s| s as i64).collect();
    Ok((controls.into_pyarray(py), offsets.into_pyarray(py)))
}
