//! `cardinal-tess tessellate`: CSV in, CSV out.

use std::io::Read;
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

/// `-` or nothing means the standard stream.
fn named(path: &Option<PathBuf>) -> Option<&PathBuf> {
    path.as_ref().filter(|p| p.as_os_str() != "-")
}

pub fn run(args: Args) -> Result<(), String> {
    let (text, source) = match named(&args.input) {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            (text, path.display().to_string())
        }
        None => {
            let mut text = String::new();
            std::io::stdin().read_to_string(&mut text).map_err(|e| format!("cannot read stdin: {e}"))?;
            (text, "stdin".to_string())
        }
    };
    let input = csv::read(&text, &source, args.ends)?;
    drop(text);
    let mut runner = Runner::open(args.backend)?;
    let tessellation = runner.run(&input.batch, &args.options).map_err(|e| e.to_string())?;
    eprintln!(
        "cardinal-tess: {} curves -> {} points on the {}",
        input.batch.len(),
        tessellation.len(),
        runner.describe()
    );
    let write = |w: &mut dyn std::io::Write| csv::write(&tessellation, &input.ids, &mut &mut *w);
    match named(&args.output) {
        Some(path) => output_file::write_atomically(path, |w| write(w)),
        None => output_file::write_stdout(|w| write(w)),
    }
}
