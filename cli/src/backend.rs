//! Choosing where to tessellate: `--backend auto|gpu|cpu`.

use cardinal_tess::gpu::{AutoChoice, GpuContext, GpuTessellator, JobSize, Pending};
use cardinal_tess::{CurveBatch, TessellateOptions, Tessellation, cpu};

use crate::formats::InputChunk;

/// Where to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// A hardware GPU for jobs big enough to pay for starting it, else the CPU (the library's
    /// `AutoChoice`: software adapters such as lavapipe never pay).
    Auto,
    /// A GPU adapter (the best one, software or not), or fail.
    Gpu,
    /// The CPU path (f32 on all cores, the same layout as the GPU's).
    Cpu,
}

/// A chosen backend, ready to run.
pub enum Runner {
    Gpu(Box<GpuTessellator>),
    /// The CPU, with why `auto` chose it (`None` when asked for).
    Cpu(Option<String>),
}

impl Runner {
    /// Opens `backend` for a job of `size`; `auto` picks as [`AutoChoice::for_job`] does, and
    /// falls back to the CPU when its GPU does not open, saying why on stderr (unless `quiet`).
    pub fn open(backend: Backend, quiet: bool, size: JobSize) -> Result<Runner, String> {
        let gpu = match backend {
            Backend::Cpu => return Ok(Runner::Cpu(None)),
            Backend::Gpu => GpuContext::new(),
            Backend::Auto => match AutoChoice::for_job(size) {
                AutoChoice::Cpu(why) => return Ok(Runner::Cpu(Some(why))),
                AutoChoice::Gpu(adapter) => GpuContext::from_adapter(&adapter),
            },
        };
        match gpu.and_then(|c| GpuTessellator::new(&c)) {
            Ok(gpu) => Ok(Runner::Gpu(Box::new(gpu))),
            Err(e) if backend == Backend::Auto => {
                if !quiet {
                    eprintln!("cardinal-tess: {e}; using the CPU");
                }
                Ok(Runner::Cpu(Some(format!("the GPU did not open: {e}"))))
            }
            Err(e) => Err(e.to_string()),
        }
    }

    /// Which backend this is, for messages: "GPU name (Vulkan)", "CPU", or "CPU (auto: why)".
    pub fn describe(&self) -> String {
        match self {
            Runner::Gpu(gpu) => {
                let info = gpu.context().adapter_info();
                format!("GPU {} ({:?})", info.name, info.backend)
            }
            Runner::Cpu(None) => "CPU".to_string(),
            Runner::Cpu(Some(why)) => format!("CPU (auto: {why})"),
        }
    }

    /// Tessellates `batch`.
    pub fn run(&mut self, batch: &CurveBatch, options: &TessellateOptions) -> cardinal_tess::Result<Tessellation> {
        let started = self.start(batch, options)?;
        self.finish(started)
    }

    /// Starts a chunk of the stream. In spacing mode a chunk whose first curve goes on from the
    /// previous chunk starts that curve at `carry`, the arc length where the previous piece
    /// ended, so that the marks carry on across pieces; `carry` is then set to where this
    /// chunk's last curve ends if it goes on in the next chunk.
    pub fn start_chunk(
        &mut self,
        chunk: &InputChunk,
        options: &TessellateOptions,
        carry: &mut Option<cpu::SpacingCarry>,
    ) -> cardinal_tess::Result<Started> {
        if options.spacing.is_none() {
            return self.start(&chunk.batch, options);
        }
        debug_assert!(chunk.continues.is_none() || carry.is_some(), "a piece follows its predecessor");
        let start = if chunk.continues.is_some() { *carry } else { None };
        let (started, end) = match self {
            Runner::Cpu(_) => {
                let (t, end) = cpu::tessellate_spacing_piece(&chunk.batch, options, start)?;
                (Started::Done(t), end)
            }
            Runner::Gpu(gpu) => {
                let (pending, end) = gpu.start_spacing_piece(&chunk.batch, options, start)?;
                (Started::Gpu(Box::new(pending)), end)
            }
        };
        *carry = chunk.continued.then_some(end);
        Ok(started)
    }

    /// Starts `batch`: the GPU returns once the work is submitted, the CPU when it is done.
    pub fn start(&mut self, batch: &CurveBatch, options: &TessellateOptions) -> cardinal_tess::Result<Started> {
        match self {
            Runner::Gpu(gpu) => gpu.start(batch, options).map(|p| Started::Gpu(Box::new(p))),
            Runner::Cpu(_) => cpu::tessellate_parallel(batch, options).map(Started::Done),
        }
    }

    /// The points of a started batch.
    pub fn finish(&mut self, started: Started) -> cardinal_tess::Result<Tessellation> {
        match (self, started) {
            (_, Started::Done(t)) => Ok(t),
            (Runner::Gpu(gpu), Started::Gpu(pending)) => gpu.finish(*pending),
            (Runner::Cpu(_), Started::Gpu(_)) => unreachable!("the CPU runner starts nothing on a GPU"),
        }
    }
}

/// A batch begun by [`Runner::start`].
pub enum Started {
    Gpu(Box<Pending>),
    Done(Tessellation),
}

impl Started {
    pub fn is_done(&self) -> bool {
        matches!(self, Started::Done(_))
    }
}
