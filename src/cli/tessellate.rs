//! `cardinal-tess tessellate`: CSV in, CSV out.

use std::path::PathBuf;

use cardinal_tess::{Ends, TessellateOptions};

use crate::cli::backend::{Backend, Runner};
use crate::cli::{csv, output_file};

pub struct Args {
    pub input: Option<PathBuf>,
    pub output: Option<PathBuf>,
    pub options: TessellateOptions,
    pub ends: Ends,
    pub backend: Backend,
}

pub fn run(args: Args) -> Result<(), String> {
    let input = csv::read_input(args.input.as_deref(), args.ends)?;
    let mut runner = Runner::open(args.backend)?;
    let tessellation = runner.run(&input.batch, &args.options).map_err(|e| e.to_string())?;
    eprintln!(
        "cardinal-tess: {} curves -> {} points on the {}",
        input.batch.len(),
        tessellation.len(),
        runner.describe()
    );
    output_file::write_to(args.output.as_deref(), |w| csv::write(&tessellation, &input.ids, w))
}
