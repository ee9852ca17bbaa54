//! The keyword arguments shared by `tessellate` and `bezier`, checked as the library checks them.

use std::str::FromStr;

use cardinal_tess::{Ends, Parameterization, TessellateOptions};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyInt};

use crate::errors::{to_py, type_error, value_error};

/// Where to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// The process's GPU when there is one, else the CPU.
    Auto,
    /// The process's GPU, or an error.
    Gpu,
    /// The CPU on all cores.
    Cpu,
}

impl Backend {
    pub fn parse(name: &str) -> PyResult<Self> {
        match name {
            "auto" => Ok(Backend::Auto),
            "gpu" => Ok(Backend::Gpu),
            "cpu" => Ok(Backend::Cpu),
            _ => Err(value_error(format!("unknown backend {name:?} (expected \"auto\", \"gpu\" or \"cpu\")"))),
        }
    }
}

/// The end mode named `name`, with the library's message otherwise.
pub fn ends(name: &str) -> PyResult<Ends> {
    Ends::from_str(name).map_err(value_error)
}

/// The parameterization exponent: `param` by name, else `alpha`; both given is ambiguous.
pub fn alpha(alpha: f64, param: Option<&str>) -> PyResult<f32> {
    let Some(name) = param else { return unit("alpha", alpha) };
    let named = Parameterization::from_str(name).map_err(value_error)?;
    if alpha != 0.0 && alpha as f32 != named.alpha() {
        return Err(value_error(format!(
            "param {name:?} is alpha {}, but alpha={alpha} was also given",
            named.alpha()
        )));
    }
    Ok(named.alpha())
}

/// Samples per segment from a Python int or a NumPy integer (any size: out-of-range values get
/// the library's error).
pub fn samples(value: &Bound<'_, PyAny>) -> PyResult<u32> {
    let integer = value.is_instance_of::<PyInt>()
        || value.py().import("numpy")?.getattr("integer").and_then(|t| value.is_instance(&t))?;
    if value.is_instance_of::<PyBool>() || !integer {
        let kind = value.get_type().name()?;
        return Err(type_error(format!("samples must be an int, not {kind}")));
    }
    match value.extract::<i64>() {
        Ok(s) => u32::try_from(s).map_err(|_| value_error(format!("samples per segment {s} is outside 1..=65536"))),
        Err(_) => Err(value_error(format!("samples per segment {value} is outside 1..=65536"))),
    }
}

/// Options with every field set and validated (tension, alpha, samples, tolerance and spacing in
/// range).
pub fn build(
    tension: f64,
    alpha: f32,
    samples: u32,
    tangents: bool,
    (tolerance, spacing): (Option<f64>, Option<f64>),
) -> PyResult<TessellateOptions> {
    let mut options = TessellateOptions::DEFAULT
        .with_tension(unit("tension", tension)?)
        .with_alpha(alpha)
        .with_samples(samples)
        .with_tangents(tangents);
    if let Some(t) = tolerance {
        options = options.with_tolerance(to_f32("tolerance", t)?);
    }
    if let Some(d) = spacing {
        options = options.with_spacing(to_f32("spacing", d)?);
    }
    options.validate().map_err(to_py)?;
    Ok(options)
}

/// `value` of keyword `name` as an f32, refused naming the value given where f32 cannot hold it
/// (past its largest, or below its smallest normal number: it would turn into inf or 0 and be
/// reported as that).
fn to_f32(name: &str, value: f64) -> PyResult<f32> {
    if value.is_finite() && value.abs() > f64::from(f32::MAX) {
        return Err(value_error(format!("{name}={value:e} is past the largest f32 ({:e})", f32::MAX)));
    }
    if value != 0.0 && value.abs() < f64::from(f32::MIN_POSITIVE) {
        return Err(value_error(format!(
            "{name}={value:e} is below the smallest normal f32 ({:e})",
            f32::MIN_POSITIVE
        )));
    }
    Ok(value as f32)
}

/// `value` of keyword `name`, a number in [0, 1], as an f32: one past f32's range is refused
/// naming it as given (it would read as inf), the rest is the library's to check.
fn unit(name: &str, value: f64) -> PyResult<f32> {
    if value.is_finite() && value.abs() > f64::from(f32::MAX) {
        return Err(value_error(format!("{name} {value:e} is not a finite number in [0, 1]")));
    }
    Ok(value as f32)
}
