//! The `cardinal-tess` binary, run as a user runs it: every command, format, flag and error.

mod common;

mod commands;
mod formats;
mod geojson;
mod mesh;
mod output_files;
mod render;
mod svg;
