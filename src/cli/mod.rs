//! The command-line tool's pieces (not part of the library).

pub mod backend;
pub mod bench;
pub mod bezier;
pub mod demo;
pub mod formats;
pub mod info;
pub mod mesh;
pub mod output_file;
pub mod pipeline;
pub mod progress;
pub mod render;
pub mod stdout;
pub mod strokes;
pub mod svg;
pub mod tessellate;

/// `1 curve`, `2 curves`: a count and its noun, for messages.
pub fn count(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    if n == 1 { format!("1 {noun}") } else { format!("{n} {noun}s") }
}
