//! `cardinal_tess.info()`: the adapters wgpu sees, the device the process uses (created here if
//! not yet), and where backend="auto" runs.

use cardinal_tess::gpu::{adapter_candidates, create_instance, preferred_backends};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::backend;

/// What `info` tells of an adapter.
struct Adapter {
    name: String,
    backend: String,
    device_type: String,
    driver: String,
    driver_info: String,
    vendor: u32,
    device: u32,
}

/// An `Adapter` from a `wgpu::AdapterInfo` (a macro: this crate does not name wgpu).
macro_rules! adapter {
    ($info:expr) => {{
        let info = $info;
        Adapter {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
            vendor: info.vendor,
            device: info.device,
        }
    }};
}

/// The GPU this process uses and where backend="auto" runs, as a dict: backend ("gpu" or
/// "cpu", what "auto" picks for a big job), auto (the rule's choice and why, a sentence), adapter (the device's name, backend, device_type, driver,
/// driver_info, vendor and device, or None), error (why there is no GPU, or None), adapters
/// (every usable adapter wgpu sees, best first), wgpu_backends and version. Creates the
/// process's GPU device if no call has yet.
#[pyfunction]
pub fn info(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    // Enumerating adapters and creating the device are slow: without the GIL.
    let (candidates, device) = py.detach(|| {
        let candidates: Vec<_> =
            adapter_candidates(&create_instance()).iter().map(|a| adapter!(&a.get_info())).collect();
        let device = backend::gpu().map(|g| {
            let gpu = g.lock().unwrap_or_else(|p| p.into_inner());
            adapter!(gpu.context().adapter_info())
        });
        (candidates, device)
    });
    let describe = |info: &Adapter| -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("name", &info.name)?;
        d.set_item("backend", &info.backend)?;
        d.set_item("device_type", &info.device_type)?;
        d.set_item("driver", &info.driver)?;
        d.set_item("driver_info", &info.driver_info)?;
        d.set_item("vendor", info.vendor)?;
        d.set_item("device", info.device)?;
        Ok(d)
    };
    let out = PyDict::new(py);
    let (auto, why) = backend::auto_choice();
    let auto = match (auto, &device) {
        (backend::Ran::Gpu, Ok(_)) => "gpu",
        _ => "cpu",
    };
    out.set_item("backend", auto)?;
    out.set_item("auto", why)?;
    match &device {
        Ok(adapter) => {
            out.set_item("adapter", describe(adapter)?)?;
            out.set_item("error", py.None())?;
        }
        Err(why) => {
            out.set_item("adapter", py.None())?;
            out.set_item("error", *why)?;
        }
    }
    let list = PyList::empty(py);
    for candidate in &candidates {
        list.append(describe(candidate)?)?;
    }
    out.set_item("adapters", list)?;
    out.set_item("wgpu_backends", format!("{:?}", preferred_backends()))?;
    out.set_item("version", env!("CARGO_PKG_VERSION"))?;
    Ok(out)
}
