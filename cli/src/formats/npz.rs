//! NumPy `.npz` archives, as `numpy.load` reads them without custom code.
//!
//! Input: `points` (float32 or float64, shape (N, D), D in 2..=4) and `offsets` (any integer
//! dtype, one per curve plus one, starting at 0 and ending at N); curve ids are their indices.
//! Output: `points` (float32, (M, D)), `offsets` (int64, one per output curve plus one),
//! `curve` (int64, the input curve of each point), `segment` (int32) and `u` (float32) per point,
//! and `tangents` (float32, (M, D)) when asked. Both sides stream: the input's arrays are read
//! side by side through two handles on the archive; the output's arrays are written to scratch
//! files (with their CRC-32) and stored, uncompressed, into the archive at the end
//! (`zip_store.rs`, ZIP64 where sizes or offsets pass 4 GiB).

use std::fs::File;
use std::io::{self, BufReader, Read, Seek, SeekFrom, Write};
use std::os::unix::fs::FileExt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use cardinal_tess::{Dims, Ends, Error, MAX_COORDINATE, Tessellation};
use zip::ZipArchive;

use crate::formats::chunk::{BytesRead, ChunkBudget, ChunkBuilder, Counting, Emit, InputChunk, PushError, Threaded};
use crate::formats::npy::{self, DType, Kind, Values};
use crate::formats::zip_store::{StoredZip, ZIP64_ABOVE};
use crate::formats::{ChunkWriter, Source, out_of_range, quote};
use crate::output_file::{TempFile, bad_data};

/// Streams curves out of an `.npz`; stdin, a FIFO or any other input that is not a regular
/// file is first copied to a scratch file (zip needs to seek).
pub fn reader(source: &Source, ends: Ends, budget: ChunkBudget, progress: &BytesRead) -> Result<Threaded, String> {
    let name = source.name.clone();
    // A path that is missing is opened as a file, to fail saying so.
    let file_path = source.path.as_ref().filter(|p| !std::fs::metadata(p).is_ok_and(|m| !m.is_file()));
    let copied = file_path.is_none();
    let file = match file_path {
        Some(path) => File::open(path).map_err(|e| format!("cannot read {name}: {e}"))?,
        None => copy_to_scratch(source, progress)?,
    };
    // Two handles, one per array, each with its own position in the one file.
    let file = Arc::new(file);
    let files = (At { file: file.clone(), pos: 0 }, At { file, pos: 0 });
    // Copying already counted the bytes; a file is counted as its points are read.
    let counter = if copied { BytesRead::default() } else { progress.clone() };
    Ok(Threaded::spawn(move |emit| read_archive(files, &name, ends, budget, &counter, emit)))
}

/// Copies the whole input into a nameless scratch file in the system's temporary folder.
fn copy_to_scratch(source: &Source, progress: &BytesRead) -> Result<File, String> {
    let failed = |e: io::Error| format!("cannot store {} to read it as .npz: {e}", source.name);
    let mut input = source.open(progress)?;
    let mut temp = TempFile::new(&std::env::temp_dir()).map_err(failed)?;
    io::copy(&mut input, temp.writer()).map_err(failed)?;
    temp.into_file().map_err(failed)
}

/// A reading position in a file shared with another: the two arrays are read side by side.
struct At {
    file: Arc<File>,
    pos: u64,
}

impl Read for At {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.file.read_at(buf, self.pos)?;
        self.pos += n as u64;
        Ok(n)
    }
}

impl Seek for At {
    fn seek(&mut self, to: SeekFrom) -> io::Result<u64> {
        let (base, delta) = match to {
            SeekFrom::Start(pos) => (pos, 0),
            SeekFrom::Current(delta) => (self.pos, delta),
            SeekFrom::End(delta) => (self.file.metadata()?.len(), delta),
        };
        let before_start = || io::Error::new(io::ErrorKind::InvalidInput, "seek before the start of the file");
        self.pos = base.checked_add_signed(delta).ok_or_else(before_start)?;
        Ok(self.pos)
    }
}

/// The most entries an input archive may hold: a NumPy archive has a few arrays, and the zip
/// reader keeps every entry's record in memory (two million empty entries took 1.95 GB).
const MAX_ENTRIES: u64 = 1024;

/// The entry count an archive's end-of-central-directory record declares (its ZIP64 form when
/// the classic one says 0xFFFF), or `None` when there is no such record (the zip reader then
/// says what is wrong).
fn declared_entries(file: &File) -> Option<u64> {
    const EOCD: [u8; 4] = *b"PK\x05\x06";
    const ZIP64_LOCATOR: [u8; 4] = *b"PK\x06\x07";
    const ZIP64_EOCD: [u8; 4] = *b"PK\x06\x06";
    let len = file.metadata().ok()?.len();
    // The record is 22 bytes plus a comment of at most 65535.
    let tail_len = len.min(22 + 65535);
    let mut tail = vec![0u8; tail_len as usize];
    file.read_exact_at(&mut tail, len - tail_len).ok()?;
    let at = (0..tail.len().checked_sub(21)?).rev().find(|&i| tail[i..i + 4] == EOCD)?;
    let entries = u16::from_le_bytes([tail[at + 10], tail[at + 11]]);
    if entries != u16::MAX {
        return Some(u64::from(entries));
    }
    let locator = tail.get(at.checked_sub(20)?..at)?;
    if locator[..4] != ZIP64_LOCATOR {
        return Some(u64::from(entries));
    }
    let record_at = u64::from_le_bytes(locator[8..16].try_into().ok()?);
    let mut record = [0u8; 40];
    file.read_exact_at(&mut record, record_at).ok()?;
    (record[..4] == ZIP64_EOCD).then(|| u64::from_le_bytes(record[32..40].try_into().expect("8 bytes")))
}

/// The two arrays of an input archive, each read through its own handle on the file.
fn read_archive(
    (offsets_handle, points_handle): (At, At),
    name: &str,
    ends: Ends,
    budget: ChunkBudget,
    progress: &BytesRead,
    emit: &Emit,
) -> Result<(), String> {
    if let Some(entries) = declared_entries(&offsets_handle.file).filter(|&n| n > MAX_ENTRIES) {
        return Err(format!(
            "{name} holds {entries} entries, more than the {MAX_ENTRIES} a NumPy archive of curves needs; keep only `points` and `offsets`"
        ));
    }
    let open = |file: At, count: BytesRead| -> Result<ZipArchive<Counting<At>>, String> {
        ZipArchive::new(Counting { inner: file, count }).map_err(|e| format!("{name} is not a NumPy .npz archive: {e}"))
    };
    // Progress counts the points' side only: it is nearly all of the file.
    let (mut offsets_zip, mut points_zip) =
        (open(offsets_handle, BytesRead::default())?, open(points_handle, progress.clone())?);
    // numpy.load takes `points` for the array `points` before `points.npy`; readers that try
    // `points.npy` first read another array from the same archive, so one holding both is refused.
    let entry = |zip: &ZipArchive<Counting<At>>, array: &str| -> Result<String, String> {
        let (npy, bare) = (format!("{array}.npy"), array.to_string());
        match (zip.index_for_name(&npy).is_some(), zip.index_for_name(&bare).is_some()) {
            (true, true) => Err(format!(
                "{name} is ambiguous: it holds both `{npy}` and `{bare}`, and readers differ on which is the array `{array}` (numpy.load takes `{bare}`); keep only one of them"
            )),
            (true, false) => Ok(npy),
            (false, true) => Ok(bare),
            (false, false) => {
                let names: Vec<String> = zip.file_names().take(8).map(quote).collect();
                let more = if zip.len() > 8 { ", ..." } else { "" };
                Err(format!("{name} has no array `{array}` (it has: {}{more})", names.join(", ")))
            }
        }
    };
    let (offsets_name, points_name) = (entry(&offsets_zip, "offsets")?, entry(&points_zip, "points")?);
    let offsets_file = offsets_zip.by_name(&offsets_name).map_err(|e| format!("{name}: array `offsets`: {e}"))?;
    let points_file = points_zip.by_name(&points_name).map_err(|e| format!("{name}: array `points`: {e}"))?;
    let (offsets_size, points_size) = (offsets_file.size(), points_file.size());
    let mut offsets = BufReader::with_capacity(1 << 16, Checked::new(offsets_file));
    let mut points = BufReader::with_capacity(1 << 16, Checked::new(points_file));
    let offsets_header = npy::read_header(&mut offsets).map_err(|e| format!("{name}: array `offsets`: {e}"))?;
    let points_header = npy::read_header(&mut points).map_err(|e| format!("{name}: array `points`: {e}"))?;

    let curves = match (offsets_header.dtype.kind, offsets_header.shape.as_slice()) {
        (Kind::Int | Kind::UInt, &[n]) if n >= 1 => n - 1,
        (Kind::Float, _) => return Err(format!("{name}: `offsets` must be integers, not floats")),
        (_, shape) => {
            return Err(format!(
                "{name}: `offsets` must be one-dimensional with one entry per curve plus one (at least [0]), not shape {shape:?}"
            ));
        }
    };
    let (rows, d) = match (points_header.dtype.kind, points_header.shape.as_slice()) {
        (Kind::Float, &[rows, d]) if (2..=4).contains(&d) => (rows, d as usize),
        (Kind::Float, shape) => {
            return Err(format!("{name}: `points` must have shape (N, D) with D 2, 3 or 4, not {shape:?}"));
        }
        _ => return Err(format!("{name}: `points` must be float32 or float64")),
    };
    // Shapes must fit the entries' real sizes: a header may claim anything.
    let fits = |elements: Option<u64>, item: usize, size: u64| {
        elements.and_then(|n| n.checked_mul(item as u64)).is_some_and(|b| b <= size)
    };
    if !fits(rows.checked_mul(d as u64), points_header.dtype.size, points_size) {
        return Err(format!("{name}: `points` claims shape ({rows}, {d}) but holds only {points_size} bytes"));
    }
    if !fits(curves.checked_add(1), offsets_header.dtype.size, offsets_size) {
        return Err(format!(
            "{name}: `offsets` claims {} entries but holds only {offsets_size} bytes",
            curves as u128 + 1
        ));
    }
    if points_header.fortran_order && rows > 1 {
        return Err(format!("{name}: `points` is in Fortran order; save numpy.ascontiguousarray(points) instead"));
    }
    let dims = Dims::from_count(d).expect("2..=4");
    let mut offsets = Values::new(offsets, offsets_header.dtype);
    let mut points = Values::new(points, points_header.dtype);
    let cut_short = |array: &str, e: io::Error| {
        let entry = if array == "points" { &points_name } else { &offsets_name };
        match Corrupt::of(&e) {
            Some(corrupt) => format!("{name}: array `{array}`: {corrupt}"),
            None => format!("{name}: array `{array}` is cut short or unreadable (entry `{}`: {e})", quote(entry)),
        }
    };

    let first = offsets.next_integer().map_err(|e| cut_short("offsets", e))?;
    if first != 0 {
        return Err(format!("{name}: `offsets` must start at 0, not {first}"));
    }
    let mut builder = ChunkBuilder::new(dims, ends, budget);
    let send_ready = |builder: &mut ChunkBuilder, c: u64| -> Result<(), String> {
        while let Some(chunk) = builder.take_ready().map_err(|e| format!("{name}: curve {c}: {e}"))? {
            emit.send(chunk).map_err(|_| "the reader was closed".to_string())?;
        }
        Ok(())
    };
    // Points go to the builder a block at a time, so a curve of any length streams.
    const BLOCK: usize = 4096;
    let mut coords = Vec::with_capacity(BLOCK * d);
    let mut start = 0i128;
    for c in 0..curves {
        let end = offsets.next_integer().map_err(|e| cut_short("offsets", e))?;
        if end < start {
            return Err(format!(
                "{name}: `offsets` must not decrease, but offsets[{}] = {end} follows {start} (curve {c})",
                c + 1
            ));
        }
        if end > rows as i128 {
            return Err(format!("{name}: offsets[{}] = {end} is past the {rows} rows of `points` (curve {c})", c + 1));
        }
        builder.begin(c as i64);
        let values = (end - start) as usize * d;
        for k in 0..values {
            let v = points.next_f64().map_err(|e| cut_short("points", e))?;
            let value = v as f32;
            if !value.is_finite() {
                let row = start as usize + k / d;
                return Err(format!("{name}: points[{row}, {}] = {v} is not a finite f32 (curve {c})", k % d));
            }
            if value.abs() > MAX_COORDINATE {
                let row = start as usize + k / d;
                return Err(format!("{name}: points[{row}, {}] = {value:e} {} (curve {c})", k % d, out_of_range()));
            }
            coords.push(value);
            if coords.len() == BLOCK * d || k + 1 == values {
                builder.extend(&coords).map_err(|e| format!("{name}: curve {c}: {e}"))?;
                coords.clear();
                send_ready(&mut builder, c)?;
            }
        }
        builder.end().map_err(|e| match e {
            PushError::Curve(Error::CurveTooShort { points, ends, needed, .. }) => format!(
                "{name}: curve {c} (points {start}..{end}) has {points} point{} but ends `{ends}` need at least {needed}",
                if points == 1 { "" } else { "s" }
            ),
            other => format!("{name}: curve {c}: {other}"),
        })?;
        send_ready(&mut builder, c)?;
        start = end;
    }
    if start != rows as i128 {
        return Err(format!("{name}: `offsets` ends at {start}, but `points` has {rows} rows"));
    }
    // An entry's CRC-32 is known only at its end (bytes a buffer holds unread were hashed as
    // they came in): both are checked before the last chunk goes out, and a mismatch ends the
    // job with an error, which removes the output however many chunks it already holds.
    offsets.into_inner().into_inner().verify().map_err(|e| format!("{name}: array `offsets`{e}"))?;
    points.into_inner().into_inner().verify().map_err(|e| format!("{name}: array `points`{e}"))?;
    builder.finish();
    send_ready(&mut builder, curves)
}

/// An archive entry as it is read, with the CRC-32 of what has passed, to check against the
/// archive's at the end.
struct Checked<'a> {
    file: zip::read::ZipFile<'a, Counting<At>>,
    crc: crc32fast::Hasher,
    read: u64,
}

impl<'a> Checked<'a> {
    fn new(file: zip::read::ZipFile<'a, Counting<At>>) -> Self {
        Checked { file, crc: crc32fast::Hasher::new(), read: 0 }
    }

    /// Reads what is left of the entry (bytes past the array's data included) and compares
    /// the CRC-32 of all of it with the archive's; the error is the rest of a sentence, from
    /// right after the array's name.
    fn verify(mut self) -> Result<(), String> {
        let drained = io::copy(&mut self, &mut io::sink());
        let (entry, size) = (quote(self.file.name()), self.file.size());
        let (expected, found) = (self.file.crc32(), self.crc.clone().finalize());
        // The zip crate fails the read at the end of an entry whose CRC-32 is wrong: with all of
        // the entry read, a mismatch is the CRC's; before that, the error is the data's.
        match drained {
            Err(e) if Corrupt::of(&e).is_some() => Err(format!(": {e}")),
            Err(e) if self.read < size => Err(format!(" is cut short or unreadable (entry `{entry}`: {e})")),
            _ if found != expected => Err(format!(
                " is corrupt: entry `{entry}` fails its CRC-32 check (the archive records {expected:08x}, its data gives {found:08x})"
            )),
            Err(e) => Err(format!(" is unreadable (entry `{entry}`: {e})")),
            Ok(_) => Ok(()),
        }
    }

    /// A compressed entry that fails before its end has compressed data that does not inflate
    /// (a bad CRC-32 fails only at the end): said so, naming the entry, rather than leaving the
    /// reader to call the array too short.
    fn inflate_failed(&self, e: io::Error) -> io::Error {
        if self.file.compression() == zip::CompressionMethod::Stored || self.read >= self.file.size() {
            return e;
        }
        let entry = quote(self.file.name());
        io::Error::new(
            io::ErrorKind::InvalidData,
            Corrupt(format!("the compressed data of entry `{entry}` is corrupt ({e})")),
        )
    }
}

/// Compressed data that does not inflate: a sentence fragment naming the entry.
#[derive(Debug)]
struct Corrupt(String);

impl Corrupt {
    fn of(e: &io::Error) -> Option<&Corrupt> {
        e.get_ref()?.downcast_ref::<Corrupt>()
    }
}

impl std::fmt::Display for Corrupt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Corrupt {}

impl Read for Checked<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.file.read(buf).map_err(|e| self.inflate_failed(e))?;
        self.crc.update(&buf[..n]);
        self.read += n as u64;
        Ok(n)
    }
}

/// One output array being written: its name, type, and data so far in a scratch file, with
/// the data's CRC-32 (the archive needs it before the data).
struct Array {
    name: &'static str,
    dtype: DType,
    /// Components per row: 0 for a one-dimensional array.
    columns: usize,
    data: TempFile,
    crc: crc32fast::Hasher,
}

impl Array {
    fn new(scratch: &Path, name: &'static str, dtype: DType, columns: usize) -> io::Result<Array> {
        Ok(Array { name, dtype, columns, data: TempFile::new(scratch)?, crc: crc32fast::Hasher::new() })
    }

    fn write(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.crc.update(bytes);
        self.data.writer().write_all(bytes)
    }

    /// Little-endian f32s, as the `<f4` arrays say.
    fn write_f32s(&mut self, values: &[f32]) -> io::Result<()> {
        if cfg!(target_endian = "little") {
            self.write(bytemuck::cast_slice(values))
        } else {
            values.iter().try_for_each(|v| self.write(&v.to_le_bytes()))
        }
    }

    fn shape(&mut self) -> io::Result<Vec<u64>> {
        let elements = self.data.len()? / self.dtype.size as u64;
        Ok(if self.columns == 0 { vec![elements] } else { vec![elements / self.columns as u64, self.columns as u64] })
    }
}

/// Streams the tessellation into the arrays described above.
pub struct Writer<'a> {
    out: &'a mut dyn Write,
    scratch: PathBuf,
    tangents: bool,
    /// Made at the first chunk, which fixes the dimension.
    arrays: Option<Vec<Array>>,
    /// Output points written so far: the next offset.
    written: i64,
    /// Sizes and offsets from here on are ZIP64 (`CARDINAL_TESS_ZIP64_ABOVE` lowers it, for tests).
    zip64_above: u64,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, scratch: &Path, tangents: bool) -> io::Result<Self> {
        let zip64_above = std::env::var("CARDINAL_TESS_ZIP64_ABOVE").ok().and_then(|v| v.parse().ok());
        let zip64_above = zip64_above.unwrap_or(ZIP64_ABOVE);
        Ok(Writer { out, scratch: scratch.to_path_buf(), tangents, arrays: None, written: 0, zip64_above })
    }

    /// Writes sizes and offsets from `bytes` on in ZIP64 form (tests use 0: everything).
    #[cfg(test)]
    pub fn with_zip64_above(mut self, bytes: u64) -> Self {
        self.zip64_above = bytes;
        self
    }

    fn arrays(&mut self, dims: Dims) -> io::Result<&mut Vec<Array>> {
        if self.arrays.is_none() {
            let (s, d) = (&self.scratch, dims.count());
            let mut arrays = vec![
                Array::new(s, "points", DType::F32, d)?,
                Array::new(s, "offsets", DType::I64, 0)?,
                Array::new(s, "curve", DType::I64, 0)?,
                Array::new(s, "segment", DType::I32, 0)?,
                Array::new(s, "u", DType::F32, 0)?,
            ];
            if self.tangents {
                arrays.push(Array::new(s, "tangents", DType::F32, d)?);
            }
            arrays[1].write(&0i64.to_le_bytes())?;
            self.arrays = Some(arrays);
        }
        Ok(self.arrays.as_mut().expect("just made"))
    }
}

impl ChunkWriter for Writer<'_> {
    fn write_chunk(&mut self, input: &InputChunk, t: &Tessellation) -> io::Result<()> {
        let mut written = self.written;
        let arrays = self.arrays(t.dims())?;
        arrays[0].write_f32s(t.positions())?;
        let (mut curve, mut segment, mut u) = (Vec::new(), Vec::new(), Vec::new());
        for (c, &id) in input.ids.iter().enumerate() {
            let base = input.segment_base(c);
            for (s, v, _) in t.curve_points(c) {
                curve.extend_from_slice(&id.to_le_bytes());
                let s = i32::try_from(s as u64 + base).map_err(|_| {
                    bad_data(format!("curve {id} has more segments than NPZ's int32 `segment` holds: write CSV"))
                })?;
                segment.extend_from_slice(&s.to_le_bytes());
                u.extend_from_slice(&v.to_le_bytes());
            }
            written += (t.curve_offsets()[c + 1] - t.curve_offsets()[c]) as i64;
            // A curve that goes on in the next chunk gets its offset there.
            if input.ends_here(c) {
                arrays[1].write(&written.to_le_bytes())?;
            }
        }
        arrays[2].write(&curve)?;
        arrays[3].write(&segment)?;
        arrays[4].write(&u)?;
        if let (Some(tangents), Some(array)) = (t.tangents(), arrays.get_mut(5)) {
            array.write_f32s(tangents)?;
        }
        self.written = written;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        self.arrays(Dims::D2)?;
        let mut zip = StoredZip::new(&mut *self.out, self.zip64_above);
        for array in self.arrays.as_mut().expect("made above") {
            let header = npy::header_bytes(array.dtype, &array.shape()?);
            let size = header.len() as u64 + array.data.len()?;
            let mut crc = crc32fast::Hasher::new();
            crc.update(&header);
            crc.combine(&array.crc);
            zip.add(&format!("{}.npy", array.name), crc.finalize(), size, |out| {
                out.write_all(&header)?;
                Ok(header.len() as u64 + array.data.copy_to(out)?)
            })?;
        }
        zip.finish()
    }
}
