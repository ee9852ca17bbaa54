//! CSV exactly as docs/FORMATS.md says: `curve,x,y[,z[,w]]` in, `curve,segment,u,x,y[,z[,w]]` out,
//! floats as the shortest text that reads back to the same f32. Both sides stream.

use std::collections::BTreeMap;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::ops::Range;

use cardinal_tess::{Dims, Ends, Error, MAX_COORDINATE, Tessellation, sample_u};

use crate::formats::chunk::{ChunkBudget, ChunkBuilder, InputChunk, PushError};
use crate::formats::text::Text;
use crate::formats::{ChunkReader, out_of_range, quote, write_parallel};

/// The longest line read: anything longer is not a point, and reading it whole could use any
/// amount of memory.
const MAX_LINE: usize = 1 << 20;

/// Streams curves out of CSV text.
pub struct Reader {
    lines: Lines,
    source: String,
    ends: Ends,
    budget: ChunkBudget,
    state: Option<State>,
}

/// What is known once the header is read.
struct State {
    columns: Columns,
    builder: ChunkBuilder,
    /// The curve being read: its id and first line.
    current: Option<(i64, usize)>,
    seen: IdRuns,
    done: bool,
}

/// Lines of bounded length, numbered from 1.
struct Lines {
    input: BufReader<Box<dyn Read + Send>>,
    source: String,
    number: usize,
    buf: Vec<u8>,
}

impl Lines {
    /// The next line without its end, or `None` at the end of the input.
    fn next_line(&mut self) -> Result<Option<(usize, &str)>, String> {
        self.buf.clear();
        let n = (&mut self.input)
            .take(MAX_LINE as u64 + 1)
            .read_until(b'\n', &mut self.buf)
            .map_err(|e| format!("cannot read {}: {e}", self.source))?;
        if n == 0 {
            return Ok(None);
        }
        self.number += 1;
        if self.buf.len() > MAX_LINE {
            return Err(format!("{} line {}: the line is longer than {} bytes", self.source, self.number, MAX_LINE));
        }
        let text = std::str::from_utf8(&self.buf)
            .map_err(|_| format!("{} line {}: the line is not UTF-8 text", self.source, self.number))?;
        Ok(Some((self.number, text.trim_end_matches(['\n', '\r']))))
    }
}

impl Reader {
    pub fn new(input: Box<dyn Read + Send>, source: &str, ends: Ends, budget: ChunkBudget) -> Self {
        let input = BufReader::with_capacity(1 << 16, input);
        Reader {
            lines: Lines { input, source: source.to_string(), number: 0, buf: Vec::new() },
            source: source.to_string(),
            ends,
            budget,
            state: None,
        }
    }

    fn read_header(&mut self) -> Result<Columns, String> {
        let source = &self.source;
        let (n, header) = loop {
            match self.lines.next_line()? {
                None => {
                    return Err(format!(
                        "{source} is empty: expected a header `curve,x,y`, `curve,x,y,z` or `curve,x,y,z,w`"
                    ));
                }
                Some((_, l)) if l.trim().is_empty() => continue,
                Some((n, l)) => break (n, l.trim_start_matches('\u{feff}')),
            }
        };
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        Columns::of_header(&columns).ok_or_else(|| {
            format!(
                "{source} line {n}: the header must be `curve,x,y[,z[,w]]` (or tessellate's `curve,segment,u,x,y..`), not `{}`",
                quote(header)
            )
        })
    }
}

/// Where a row's fields are: the id first, then `skip` ignored columns, the point, and
/// `ignore_after` more ignored columns.
#[derive(Clone, Copy)]
struct Columns {
    dims: Dims,
    skip: usize,
    ignore_after: usize,
}

impl Columns {
    /// The columns of `curve,x,y[,z[,w]]`, or of tessellate's own output
    /// `curve,segment,u,x,y[,z[,w]][,dx,dy[,dz[,dw]]]`, whose point columns are read as control points.
    fn of_header(columns: &[&str]) -> Option<Columns> {
        const NAMES: [&str; 4] = ["x", "y", "z", "w"];
        let (skip, rest) = match columns {
            ["curve", "segment", "u", rest @ ..] => (2, rest),
            ["curve", rest @ ..] => (0, rest),
            _ => return None,
        };
        let d = rest.iter().zip(NAMES).take_while(|(c, n)| *c == n).count();
        let dims = Dims::from_count(d).ok()?;
        let tangents = &rest[d..];
        let ignore_after = match tangents.len() {
            0 => 0,
            t if skip == 2 && t == d && tangents.iter().zip(NAMES).all(|(c, n)| c.strip_prefix('d') == Some(n)) => d,
            _ => return None,
        };
        Some(Columns { dims, skip, ignore_after })
    }

    /// Every column of a row.
    fn count(&self) -> usize {
        1 + self.skip + self.dims.count() + self.ignore_after
    }
}

impl ChunkReader for Reader {
    fn next_chunk(&mut self) -> Result<Option<InputChunk>, String> {
        if self.state.is_none() {
            let columns = self.read_header()?;
            let builder = ChunkBuilder::new(columns.dims, self.ends, self.budget);
            let state = State { columns, builder, current: None, seen: IdRuns::default(), done: false };
            self.state = Some(state);
        }
        let mut row = [0.0f32; 4];
        let source = &self.source;
        let state = self.state.as_mut().expect("the header is read");
        let d = state.builder.dims().count();
        loop {
            if let Some(chunk) = state.builder.take_ready().map_err(|e| placed(&e, state.current, source))? {
                return Ok(Some(chunk));
            }
            if state.done {
                return Ok(None);
            }
            let Some((n, line)) = self.lines.next_line()? else {
                state.done = true;
                if state.current.is_some() {
                    state.builder.end().map_err(|e| placed(&e, state.current, source))?;
                }
                state.builder.finish();
                continue;
            };
            if line.trim().is_empty() {
                continue;
            }
            let id = parse_row(line, n, source, state.columns, &mut row[..d])?;
            if state.current.map(|(c, _)| c) != Some(id) {
                if state.current.is_some() {
                    state.builder.end().map_err(|e| placed(&e, state.current, source))?;
                }
                match state.seen.insert(id) {
                    Seen::New => {}
                    Seen::Again => {
                        return Err(format!(
                            "{source} line {n}: curve {id} appears again after other curves (the rows of a curve must be contiguous)"
                        ));
                    }
                    Seen::Unknown => {
                        return Err(format!(
                            "{source} line {n}: curve {id} comes after larger ids, and past {} runs of ids with gaps between them, whether it appeared before is no longer tracked; sort the rows by curve id",
                            IdRuns::MAX_RUNS
                        ));
                    }
                }
                state.current = Some((id, n));
                state.builder.begin(id);
            }
            state.builder.extend(&row[..d]).map_err(|e| placed(&e, state.current, source))?;
        }
    }
}

/// Parses one data row into `row`; returns its curve id. Ignored columns must be there but are
/// not read.
fn parse_row(line: &str, n: usize, source: &str, columns: Columns, row: &mut [f32]) -> Result<i64, String> {
    let mut fields = line.split(',').map(str::trim);
    let id_text = fields.next().unwrap_or("");
    let id: i64 =
        id_text.parse().map_err(|_| format!("{source} line {n}: curve id `{}` is not an integer", quote(id_text)))?;
    let count = columns.count();
    let missing =
        |name: &str| format!("{source} line {n}, curve {id}: missing column `{name}` (expected {count} columns)");
    for name in ["segment", "u"].iter().take(columns.skip) {
        fields.next().ok_or_else(|| missing(name))?;
    }
    for (c, value) in row.iter_mut().enumerate() {
        let name = ["x", "y", "z", "w"][c];
        let text = fields.next().ok_or_else(|| missing(name))?;
        *value = text
            .parse()
            .map_err(|_| format!("{source} line {n}, curve {id}: `{name}` value `{}` is not a number", quote(text)))?;
        if !value.is_finite() {
            return Err(format!("{source} line {n}, curve {id}: `{name}` value `{}` is not finite", quote(text)));
        }
        if value.abs() > MAX_COORDINATE {
            return Err(format!("{source} line {n}, curve {id}: `{name}` value `{}` {}", quote(text), out_of_range()));
        }
    }
    for name in ["dx", "dy", "dz", "dw"].iter().take(columns.ignore_after) {
        fields.next().ok_or_else(|| missing(name))?;
    }
    if fields.next().is_some() {
        return Err(format!("{source} line {n}, curve {id}: more than the header's {count} columns"));
    }
    Ok(id)
}

/// The library's error about the curve that starts at `line`, as a sentence with the file, line and id.
fn placed(e: &PushError, current: Option<(i64, usize)>, source: &str) -> String {
    let (id, line) = current.unwrap_or_default();
    match e {
        PushError::Curve(Error::CurveTooShort { points, ends, needed, .. }) => format!(
            "{source} line {line}: curve {id} has {points} point{} but ends `{ends}` need at least {needed}",
            if *points == 1 { "" } else { "s" }
        ),
        other => format!("{source} line {line}, curve {id}: {other}"),
    }
}

/// The ids seen so far, as disjoint runs of consecutive ids (start -> end, inclusive): ids that
/// count up cost one entry in all, so checking contiguity needs no memory per curve. Ids with
/// gaps cost an entry per run, up to [`IdRuns::MAX_RUNS`]; past that, an id above every id seen
/// is still known to be new, but an id below them can no longer be checked.
#[derive(Default)]
pub struct IdRuns {
    runs: BTreeMap<i64, i64>,
    max: Option<i64>,
    /// Whether runs were dropped to stay within `MAX_RUNS`.
    forgot: bool,
}

/// What [`IdRuns::insert`] knows of an id.
#[derive(Debug, PartialEq)]
pub enum Seen {
    New,
    Again,
    /// Below the largest id seen, after too many runs to remember them all.
    Unknown,
}

impl IdRuns {
    /// Runs remembered at most (about 64 MiB).
    pub const MAX_RUNS: usize = 1 << 20;

    /// Records `id`.
    pub fn insert(&mut self, id: i64) -> Seen {
        let above_all = self.max.is_none_or(|max| id > max);
        if !above_all && self.forgot {
            return Seen::Unknown;
        }
        if !self.insert_run(id) {
            return Seen::Again;
        }
        self.max = Some(self.max.map_or(id, |max| max.max(id)));
        if self.runs.len() > Self::MAX_RUNS {
            // Ids above every id seen stay checkable without the runs.
            self.runs.clear();
            self.forgot = true;
        }
        Seen::New
    }

    fn insert_run(&mut self, id: i64) -> bool {
        let before = self.runs.range(..=id).next_back().map(|(&s, &e)| (s, e));
        if before.is_some_and(|(_, end)| end >= id) {
            return false;
        }
        let after = id.checked_add(1).and_then(|next| self.runs.get(&next).copied().map(|end| (next, end)));
        match (before.filter(|&(_, end)| end.checked_add(1) == Some(id)), after) {
            (Some((start, _)), Some((next, end))) => {
                self.runs.remove(&next);
                self.runs.insert(start, end);
            }
            (Some((start, _)), None) => {
                self.runs.insert(start, id);
            }
            (None, Some((next, end))) => {
                self.runs.remove(&next);
                self.runs.insert(id, end);
            }
            (None, None) => {
                self.runs.insert(id, id);
            }
        }
        true
    }

    /// How many runs are stored.
    #[cfg(test)]
    pub fn runs(&self) -> usize {
        self.runs.len()
    }
}

/// Streams the tessellation out as CSV, naming curves by their input ids; with tangents, their
/// columns `dx,dy[,dz[,dw]]` follow the position.
pub struct Writer<'a> {
    out: &'a mut dyn Write,
    tangents: bool,
    header_written: bool,
    /// The text of every u = j / S, made once per job: only S + 1 values exist.
    u_text: Vec<Vec<u8>>,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, tangents: bool) -> Self {
        Writer { out, tangents, header_written: false, u_text: Vec::new() }
    }

    fn header(&mut self, dims: Dims) -> io::Result<()> {
        self.header_written = true;
        let names = &["x", "y", "z", "w"][..dims.count()];
        write!(self.out, "curve,segment,u,{}", names.join(","))?;
        if self.tangents {
            let d: Vec<String> = names.iter().map(|n| format!("d{n}")).collect();
            write!(self.out, ",{}", d.join(","))?;
        }
        writeln!(self.out)
    }
}

impl crate::formats::ChunkWriter for Writer<'_> {
    fn write_chunk(&mut self, input: &InputChunk, t: &Tessellation) -> io::Result<()> {
        let ids = &input.ids;
        if !self.header_written {
            self.header(t.dims())?;
        }
        let samples = t.samples();
        // Only uniform rows use the table (the other modes' u are per segment or per point).
        if t.segment_samples().is_none() && self.u_text.len() != samples as usize + 1 {
            let mut text = Text::default();
            self.u_text = (0..=samples)
                .map(|j| {
                    let mut out = Vec::new();
                    text.push_f32(&mut out, sample_u(j, samples));
                    out
                })
                .collect();
        }
        let u_text = &self.u_text;
        let base = input.segment_base(0);
        write_parallel(self.out, t.len(), |points, buf| write_rows(t, ids, base, u_text, points, buf))
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        if !self.header_written {
            self.header(Dims::D2)?;
        }
        Ok(())
    }
}

/// The rows of output points `points`. `u_text[j]` is the text of u = j / S; the first curve's
/// segments count from `base` (the rest of a cut curve).
fn write_rows(
    t: &Tessellation,
    ids: &[i64],
    base: u64,
    u_text: &[Vec<u8>],
    points: Range<usize>,
    buf: &mut Vec<u8>,
) -> io::Result<()> {
    let mut text = Text::default();
    let (s, d, offsets) = (t.samples() as usize, t.dims().count(), t.curve_offsets());
    let mut id_text = Vec::new();
    let mut c = offsets.partition_point(|&o| o <= points.start) - 1;
    let mut start = points.start;
    while start < points.end {
        let (first, end) = (offsets[c], offsets[c + 1].min(points.end));
        let last_segment = t.segment_count(c).expect("in range") - 1;
        id_text.clear();
        text.push_int(&mut id_text, ids[c]);
        id_text.push(b',');
        for i in start..end {
            buf.extend_from_slice(&id_text);
            if t.segment_samples().is_some() {
                // Tolerance mode (each segment has its own n_i) and spacing mode (each point its
                // own u): ask the tessellation.
                let info = t.point_info(i).expect("in range");
                text.push_int(buf, info.segment as u64 + if c == 0 { base } else { 0 });
                buf.push(b',');
                text.push_f32(buf, info.u);
            } else {
                // Every segment has S samples; an open curve's end point is its last segment's u = 1.
                let segment = ((i - first) / s).min(last_segment);
                let j = i - first - segment * s;
                text.push_int(buf, segment as u64 + if c == 0 { base } else { 0 });
                buf.push(b',');
                buf.extend_from_slice(&u_text[j]);
            }
            let tangent = t.tangents().map(|all| &all[i * d..(i + 1) * d]);
            for &v in t.positions()[i * d..(i + 1) * d].iter().chain(tangent.into_iter().flatten()) {
                buf.push(b',');
                text.push_f32(buf, v);
            }
            buf.push(b'\n');
        }
        start = end;
        c += 1;
    }
    Ok(())
}
