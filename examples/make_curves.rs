//! Writes a reproducible batch of random-walk curves as CSV to stdout, for trying the streaming
//! CLI at scale:
//!
//!     cargo run --release --example make_curves -- 60000 64 > big.csv
//!     cardinal-tess tessellate big.csv -o big-out.csv
//!
//! Arguments: curve count (default 1000), points per curve (default 64), dimension (default 2).

use std::io::{BufWriter, Write};

fn main() -> std::io::Result<()> {
    let args: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().expect("a whole number")).collect();
    let curves = args.first().copied().unwrap_or(1000);
    let points = args.get(1).copied().unwrap_or(64);
    let dims = args.get(2).copied().unwrap_or(2).clamp(2, 4);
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
