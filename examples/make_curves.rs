//! Writes a reproducible batch of random-walk curves as CSV to stdout, for trying the streaming
//! CLI at scale:
//!
//!     cargo run --release --example make_curves -- 60000 64 > big.csv
//!     cardinal-tess tessellate big.csv -o big-out.csv
//!
//! Arguments: curve count (default 1000), points per curve (default 64, at least 2), dimension
//! (2, 3 or 4; default 2).

use std::io::{BufWriter, Write};
use std::process::ExitCode;

const USAGE: &str = "usage: make_curves [CURVES [POINTS [DIMS]]]
Writes CURVES random-walk curves (default 1000) of POINTS points (default 64, at least 2) in DIMS
dimensions (2, 3 or 4; default 2) as CSV `curve,x,y[,z[,w]]` to stdout, the same on every machine.";

/// The three numbers, or a message for a bad argument.
fn parse(args: &[String]) -> Result<(usize, usize, usize), String> {
    if args.len() > 3 {
        return Err(format!("at most 3 arguments, not {}", args.len()));
    }
    let mut values = [1000, 64, 2];
    for (value, arg) in values.iter_mut().zip(args) {
        *value = arg.parse().map_err(|_| format!("`{arg}` is not a whole number"))?;
    }
    let [curves, points, dims] = values;
    if points < 2 {
        return Err(format!("a curve needs at least 2 points, not {points}"));
    }
    if !(2..=4).contains(&dims) {
        return Err(format!("the dimension is 2, 3 or 4, not {dims}"));
    }
    Ok((curves, points, dims))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "-h" || a == "--help") {
        println!("{USAGE}");
        return ExitCode::SUCCESS;
    }
    let (curves, points, dims) = match parse(&args) {
        Ok(values) => values,
        Err(message) => {
            eprintln!("make_curves: {message}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match write(curves, points, dims) {
        // A reader that stops early (`| head`) is not an error.
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("make_curves: cannot write to stdout: {e}");
            ExitCode::FAILURE
        }
        _ => ExitCode::SUCCESS,
    }
}

fn write(curves: usize, points: usize, dims: usize) -> std::io::Result<()> {
    let mut out = BufWriter::new(std::io::stdout().lock());
    writeln!(out, "curve,{}", ["x", "y", "z", "w"][..dims].join(","))?;
    // A fixed-seed xorshift: the same file on every machine.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5
    };
    for c in 0..curves {
        let mut p = [0.0f32; 4];
        for v in &mut p[..dims] {
            *v = 100.0 * next();
        }
        for _ in 0..points {
            write!(out, "{c}")?;
            for (k, v) in p[..dims].iter_mut().enumerate() {
                write!(out, ",{v}")?;
                *v += 4.0 * next() + if k == 0 { 1.0 } else { 0.0 };
            }
            writeln!(out)?;
        }
    }
    out.flush()
}
