//! The library's errors as Python exceptions: its one-sentence message, as ValueError for bad
//! input and RuntimeError for the GPU failing.

use cardinal_tess::Error;
use pyo3::PyErr;
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyValueError};

/// The exception for a library error.
pub fn to_py(error: Error) -> PyErr {
    let message = error.to_string();
    match error {
        Error::InvalidTension(_)
        | Error::InvalidAlpha(_)
        | Error::InvalidSamples(_)
        | Error::InvalidTolerance(_)
        | Error::InvalidSpacing(_)
        | Error::ToleranceWithSpacing
        | Error::TooManySpacingPoints { .. }
        | Error::CoordinateCountChanged { .. }
        | Error::UnsupportedDimension(_)
        | Error::DimensionMismatch { .. }
        | Error::RaggedCoordinates { .. }
        | Error::InvalidOffsets { .. }
        | Error::EndsCountMismatch { .. }
        | Error::NonFinitePoint { .. }
        | Error::CoordinateOutOfRange { .. }
        | Error::CurveTooShort { .. }
        | Error::BatchTooLarge { .. }
        | Error::BufferTooLarge { .. } => PyValueError::new_err(message),
        Error::OutOfMemory(_) => PyMemoryError::new_err(message),
        _ => PyRuntimeError::new_err(message),
    }
}

/// A ValueError with `message`.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A TypeError with `message`.
pub fn type_error(message: impl Into<String>) -> PyErr {
    pyo3::exceptions::PyTypeError::new_err(message.into())
}
