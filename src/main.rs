//! The `cardinal-tess` command line: thin, it parses, calls the library and reports.

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use cardinal_tess::{Ends, TessellateOptions};
use cli::backend::Backend;

/// Tessellate Cardinal (Catmull-Rom) splines on the GPU, checked against a CPU reference.
#[derive(Parser)]
#[command(name = "cardinal-tess", version)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: a bundled sample batch on the GPU, checked against the CPU, drawn as SVG.
    Demo {
        /// Where to write the picture.
        #[arg(short, long, default_value = "demo.svg")]
        output: PathBuf,
    },
    /// Tessellate curves from CSV (`curve,x,y[,z[,w]]`) into CSV (`curve,segment,u,x,y[,z[,w]]`).
    Tessellate {
        /// Input CSV; `-` or nothing reads stdin.
        input: Option<PathBuf>,
        /// Output CSV; `-` or nothing writes stdout.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Tension k in [0, 1]: the tangent at P_i is k (P_{i+1} - P_{i-1}); 0.5 is Catmull-Rom.
        #[arg(long, default_value_t = 0.5, value_parser = parse_tension)]
        tension: f32,
        /// Samples per segment, 1..=65536.
        #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=65536))]
        samples: u32,
        /// End mode of every curve: reflect, clamp, phantom or closed.
        #[arg(long, default_value = "reflect")]
        ends: Ends,
        /// Where to run.
        #[arg(long, value_enum, default_value_t = Backend::Auto)]
        backend: Backend,
    },
    /// List the GPU adapters, the one chosen and its limits.
    Info,
}

fn parse_tension(text: &str) -> Result<f32, String> {
    let k: f32 = text.parse().map_err(|_| format!("`{text}` is not a number"))?;
    TessellateOptions::DEFAULT.with_tension(k).validate().map_err(|e| e.to_string())?;
    Ok(k)
}

fn main() -> ExitCode {
    // Mesa's device-select layer prints noise about XDG_RUNTIME_DIR and picks nothing we use.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: the process is single-threaded here; nothing reads the environment concurrently.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    let cli = Cli::parse();
    let result = match cli.command.unwrap_or(Command::Demo { output: PathBuf::from("demo.svg") }) {
        Command::Demo { output } => cli::demo::run(&output),
        Command::Tessellate { input, output, tension, samples, ends, backend } => {
            let options = TessellateOptions::DEFAULT.with_tension(tension).with_samples(samples);
            cli::tessellate::run(cli::tessellate::Args { input, output, options, ends, backend })
        }
        Command::Info => cli::info::run(),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cardinal-tess: {message}");
            ExitCode::from(1)
        }
    }
}
