//! The command-line tool's pieces (not part of the library).

pub mod backend;
pub mod bench;
pub mod bezier;
pub mod demo;
pub mod formats;
pub mod info;
pub mod output_file;
pub mod pipeline;
pub mod progress;
pub mod svg;
pub mod tessellate;
