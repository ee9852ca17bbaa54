//! CSV in and out, exactly as DESIGN.md says: `curve,x,y[,z[,w]]` in,
//! `curve,segment,u,x,y[,z[,w]]` out, floats as the shortest text that reads back the same.

use std::collections::HashSet;
use std::io::{Read, Write};
use std::path::Path;

use cardinal_tess::{CurveBatch, Dims, Ends, Error, Tessellation};

/// A batch read from CSV, with what is needed to name curves in messages and output.
pub struct CsvBatch {
    pub batch: CurveBatch,
    /// The input's own id of each curve.
    pub ids: Vec<i64>,
}

/// Reads CSV from `path`, or stdin for `None` or `-`. Every curve gets `ends`.
pub fn read_input(path: Option<&Path>, ends: Ends) -> Result<CsvBatch, String> {
    match path.filter(|p| p.as_os_str() != "-") {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            read(&text, &path.display().to_string(), ends)
        }
        None => {
            let mut text = String::new();
            std::io::stdin().read_to_string(&mut text).map_err(|e| format!("cannot read stdin: {e}"))?;
            read(&text, "stdin", ends)
        }
    }
}

/// Parses CSV text; `source` names the input in messages. Every curve gets `ends`.
pub fn read(text: &str, source: &str, ends: Ends) -> Result<CsvBatch, String> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
    let header = loop {
        match lines.next() {
            None => {
                return Err(format!(
                    "{source} is empty: expected a header `curve,x,y`, `curve,x,y,z` or `curve,x,y,z,w`"
                ));
            }
            Some((_, l)) if l.trim().is_empty() => continue,
            Some((n, l)) => break (n, l.trim_start_matches('\u{feff}')),
        }
    };
    let columns: Vec<&str> = header.1.split(',').map(str::trim).collect();
    let dims = match columns.as_slice() {
        ["curve", "x", "y"] => Dims::D2,
        ["curve", "x", "y", "z"] => Dims::D3,
        ["curve", "x", "y", "z", "w"] => Dims::D4,
        _ => {
            return Err(format!(
                "{source} line {}: the header must be `curve,x,y`, `curve,x,y,z` or `curve,x,y,z,w`, not `{}`",
                header.0, header.1
            ));
        }
    };
    let d = dims.count();
    let mut out = CsvBatch { batch: CurveBatch::new(dims), ids: Vec::new() };
    let mut seen = HashSet::new();
    let mut coords: Vec<f32> = Vec::new();
    let mut current: Option<(i64, usize)> = None;
    let mut row = vec![0.0f32; d];
    for (n, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let mut fields = line.split(',').map(str::trim);
        let id_text = fields.next().unwrap_or("");
        let id: i64 =
            id_text.parse().map_err(|_| format!("{source} line {n}: curve id `{id_text}` is not an integer"))?;
        for (c, value) in row.iter_mut().enumerate() {
            let name = ["x", "y", "z", "w"][c];
            let text = fields.next().ok_or_else(|| {
                format!("{source} line {n}, curve {id}: missing column `{name}` (expected {} columns)", d + 1)
            })?;
            *value = text
                .parse()
                .map_err(|_| format!("{source} line {n}, curve {id}: `{name}` value `{text}` is not a number"))?;
            if !value.is_finite() {
                return Err(format!("{source} line {n}, curve {id}: `{name}` value `{text}` is not finite"));
            }
        }
        if fields.next().is_some() {
            return Err(format!("{source} line {n}, curve {id}: more than the header's {} columns", d + 1));
        }
        if current.map(|(c, _)| c) != Some(id) {
            if let Some((prev, first_line)) = current {
                push(&mut out, &coords, prev, first_line, ends, source)?;
                coords.clear();
            }
            if !seen.insert(id) {
                return Err(format!(
                    "{source} line {n}: curve {id} appears again after other curves (the rows of a curve must be contiguous)"
                ));
            }
            current = Some((id, n));
        }
        coords.extend_from_slice(&row);
    }
    if let Some((prev, first_line)) = current {
        push(&mut out, &coords, prev, first_line, ends, source)?;
    }
    Ok(out)
}

/// Adds one curve, turning the library's error into a sentence with the file, line and id.
fn push(out: &mut CsvBatch, coords: &[f32], id: i64, line: usize, ends: Ends, source: &str) -> Result<(), String> {
    out.batch.push_curve_flat(coords, ends).map_err(|e| match e {
        Error::CurveTooShort { points, ends, needed, .. } => format!(
            "{source} line {line}: curve {id} has {points} point{} but ends `{ends}` need at least {needed}",
            if points == 1 { "" } else { "s" }
        ),
        other => format!("{source} line {line}, curve {id}: {other}"),
    })?;
    out.ids.push(id);
    Ok(())
}

/// Writes the tessellation as CSV, naming curves by their input ids; with tangents, their
/// columns `dx,dy[,dz[,dw]]` follow the position.
pub fn write(t: &Tessellation, ids: &[i64], out: &mut dyn Write) -> std::io::Result<()> {
    let names = &["x", "y", "z", "w"][..t.dims().count()];
    write!(out, "curve,segment,u,{}", names.join(","))?;
    if t.tangents().is_some() {
        let d: Vec<String> = names.iter().map(|n| format!("d{n}")).collect();
        write!(out, ",{}", d.join(","))?;
    }
    writeln!(out)?;
    for (c, id) in ids.iter().enumerate() {
        let first = t.curve_offsets()[c];
        for (i, (segment, u, p)) in t.curve_points(c).enumerate() {
            write!(out, "{id},{segment},{u}")?;
            for v in p.iter().chain(t.tangent(first + i).into_iter().flatten()) {
                write!(out, ",{v}")?;
            }
            writeln!(out)?;
        }
    }
    Ok(())
}
