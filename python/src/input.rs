//! NumPy input as the library's flat points and offsets. float32 C-contiguous points are
//! borrowed as one slice and copied once into the vector the batch owns (`CurveBatch::from_flat`
//! takes it by value); float64 or any other layout is converted once, element by element.

use cardinal_tess::{Dims, Error, MAX_COORDINATE};
use numpy::{PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::errors::{to_py, type_error, value_error};

/// Points and offsets ready for `CurveBatch::from_flat` (which checks the values).
pub struct Flat {
    pub dims: Dims,
    pub coords: Vec<f32>,
    pub offsets: Vec<usize>,
    /// The first float64 value that is finite but beyond f32 (its row and value): stored as
    /// ±f32::MAX, which the library refuses as out of range, then named with its own value.
    pub overflow: Option<(usize, f64)>,
}

impl Flat {
    /// The library's error, with a float64 value that overflowed f32 named as given.
    pub fn explain(&self, error: Error) -> PyErr {
        if let (Error::CoordinateOutOfRange { curve, point, .. }, Some((row, value))) = (&error, self.overflow) {
            if self.offsets.get(*curve).is_some_and(|&o| o + point == row) {
                return value_error(format!(
                    "curve {curve}, point {point}: coordinate {value:e} is outside the accepted range ±{MAX_COORDINATE:e}"
                ));
            }
        }
        to_py(error)
    }
}

/// Reads `points` (an (N, D) array, or a list of (n_i, D) arrays) and `offsets`.
pub fn read(points: &Bound<'_, PyAny>, offsets: Option<&Bound<'_, PyAny>>) -> PyResult<Flat> {
    if points.is_instance_of::<PyList>() || points.is_instance_of::<PyTuple>() {
        if offsets.is_some() {
            return Err(type_error("offsets must be None when points is a list of curves"));
        }
        return read_curves(points);
    }
    let array = as_array(points, "points")?;
    let (dims, rows) = shape_of(&array, None)?;
    let mut coords = Vec::new();
    let overflow = append_coords(&array, dims, &mut coords)?;
    let offsets = match offsets {
        Some(offsets) => read_offsets(offsets)?,
        None => vec![0, rows],
    };
    Ok(Flat { dims, coords, offsets, overflow })
}

/// A list of curves, each an (n_i, D) array of one D.
fn read_curves(curves: &Bound<'_, PyAny>) -> PyResult<Flat> {
    let mut coords = Vec::new();
    let mut offsets = vec![0];
    let mut dims = None;
    let mut overflow = None;
    for (curve, item) in curves.try_iter()?.enumerate() {
        let array = as_array(&item?, &format!("points[{curve}]"))?;
        let (d, rows) = shape_of(&array, Some(curve))?;
        if let Some(expected) = dims.filter(|&e| e != d) {
            let found = d.count();
            return Err(to_py(Error::DimensionMismatch { curve, expected: Dims::count(expected), found }));
        }
        dims = Some(d);
        let rows_before = offsets[curve];
        let found = append_coords(&array, d, &mut coords)?;
        overflow = overflow.or(found.map(|(row, v)| (rows_before + row, v)));
        offsets.push(offsets[curve] + rows);
    }
    // No curve at all: an empty 2D batch.
    Ok(Flat { dims: dims.unwrap_or(Dims::D2), coords, offsets, overflow })
}

/// `value` as a NumPy array: arrays as they are (a float array in the other byte order
/// converted to this machine's), anything else through `numpy.asarray`. A masked array with a
/// masked value is refused: its mask would be ignored.
fn as_array<'py>(value: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    let numpy = value.py().import("numpy")?;
    if numpy.getattr("ma")?.call_method1("is_masked", (value,))?.is_truthy()? {
        return Err(value_error(format!(
            "{what} is a masked array with masked values, which would be ignored: fill them or drop those curves first"
        )));
    }
    if let Ok(array) = value.cast::<PyUntypedArray>() {
        let dtype = array.dtype();
        if dtype.kind() == b'f' && !dtype.is_native_byteorder().unwrap_or(true) {
            // `>f8` on a little-endian machine: the same values in native order.
            let native = dtype.call_method1("newbyteorder", ("=",))?;
            return Ok(array.call_method1("astype", (native,))?.cast_into::<PyUntypedArray>()?);
        }
        return Ok(array.clone());
    }
    let converted = numpy.call_method1("asarray", (value,)).map_err(|e| {
        let kind = value.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        type_error(format!("{what} must be a NumPy array, not {kind} ({e})"))
    })?;
    Ok(converted.cast_into::<PyUntypedArray>()?)
}

/// The dimension and row count of an (N, D) float array.
fn shape_of(array: &Bound<'_, PyUntypedArray>, curve: Option<usize>) -> PyResult<(Dims, usize)> {
    let what = curve.map_or("points".to_string(), |c| format!("points[{c}]"));
    let kind = array.dtype().kind();
    if !matches!(kind, b'f') || !(is::<f32>(array) || is::<f64>(array)) {
        return Err(type_error(format!("{what} must be float32 or float64, not {}", array.dtype())));
    }
    match array.shape() {
        &[rows, d] => Ok((Dims::from_count(d).map_err(to_py)?, rows)),
        shape => Err(value_error(format!("{what} must have shape (N, D) with D in 2..=4, not {shape:?}"))),
    }
}

fn is<T: numpy::Element>(array: &Bound<'_, PyUntypedArray>) -> bool {
    array.dtype().is_equiv_to(&numpy::dtype::<T>(array.py()))
}

/// Appends the coordinates of an (N, D) float array, row after row: float32 C-contiguous as one
/// slice, anything else converted once. A float64 finite beyond f32's range becomes ±f32::MAX
/// (see [`Flat::overflow`]); its row among these and value are returned.
fn append_coords(array: &Bound<'_, PyUntypedArray>, dims: Dims, out: &mut Vec<f32>) -> PyResult<Option<(usize, f64)>> {
    if is::<f32>(array) {
        let array = array.cast::<PyArrayDyn<f32>>()?.readonly();
        // as_slice also takes Fortran order (columns first): only C order is rows first.
        match array.as_slice() {
            Ok(slice) if array.is_c_contiguous() => out.extend_from_slice(slice),
            _ => out.extend(array.as_array().iter().copied()),
        }
        return Ok(None);
    }
    let array = array.cast::<PyArrayDyn<f64>>()?.readonly();
    let view = array.as_array();
    out.reserve(view.len());
    let mut overflow = None;
    for (i, &v) in view.iter().enumerate() {
        let mut rounded = v as f32;
        if v.is_finite() && !rounded.is_finite() {
            rounded = f32::MAX.copysign(rounded);
            overflow = overflow.or(Some((i / dims.count(), v)));
        }
        out.push(rounded);
    }
    Ok(overflow)
}

/// Offsets from any integer array (or a sequence numpy reads as one), as the library's usize.
fn read_offsets(value: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    let array = as_array(value, "offsets")?;
    if array.ndim() != 1 {
        return Err(value_error(format!("offsets must be one-dimensional, not shape {:?}", array.shape())));
    }
    let numpy = value.py().import("numpy")?;
    let (signed, unsigned) = match array.dtype().kind() {
        b'i' => (true, false),
        b'u' => (false, true),
        _ if array.len() == 0 => (true, false), // [] is float64 to numpy; it holds no value to misread
        _ => return Err(type_error(format!("offsets must be an integer array, not {}", array.dtype()))),
    };
    let target = if unsigned { "uint64" } else { "int64" };
    let cast = array.call_method1("astype", (numpy.getattr(target)?,))?;
    let mut offsets = Vec::with_capacity(array.len());
    if signed {
        let cast = cast.cast_into::<PyArrayDyn<i64>>()?.readonly();
        for (i, &o) in cast.as_array().iter().enumerate() {
            // A negative offset is either a first offset other than 0 or a decrease (every
            // offset before it is at least 0): the library's own messages.
            let Ok(o) = usize::try_from(o) else {
                let reason = if i == 0 { "the first offset must be 0" } else { "offsets must not decrease" };
                return Err(to_py(Error::InvalidOffsets { curve: i.saturating_sub(1), reason }));
            };
            offsets.push(o);
        }
    } else {
        let cast = cast.cast_into::<PyArrayDyn<u64>>()?.readonly();
        offsets.extend(cast.as_array().iter().map(|&o| usize::try_from(o).unwrap_or(usize::MAX)));
    }
    Ok(offsets)
}
