//! Round trips for every format, chunking, and a fuzz harness (proptest) over every parser: no
//! panic, no hang, and an error or a valid batch for any bytes.

use std::io::Write;
use std::path::PathBuf;

use cardinal_tess::{CurveBatch, Dims, Ends, MAX_COORDINATE, TessellateOptions, Tessellation, cpu};
use proptest::prelude::*;

use super::chunk::{BytesRead, ChunkBudget, InputChunk};
use super::csv::{IdRuns, Seen};
use super::{ChunkReader, Format, Source, csv, json, npz, open_writer};

/// A small budget: a chunk closes after nearly every curve.
const TINY: ChunkBudget = ChunkBudget { output_bytes: 64, samples: 4, tangents: false };

/// Every chunk of a reader, or its error.
fn read_chunks(mut reader: Box<dyn ChunkReader>) -> Result<Vec<InputChunk>, String> {
    let mut chunks = Vec::new();
    while let Some(chunk) = reader.next_chunk()? {
        chunks.push(chunk);
    }
    Ok(chunks)
}

/// The chunks' curves, concatenated: ids and each curve's coordinates.
fn curves_of(chunks: &[InputChunk]) -> Vec<(i64, Vec<f32>)> {
    chunks.iter().flat_map(|c| c.ids.iter().copied().zip(c.batch.curves().map(|(p, _)| p.to_vec()))).collect()
}

fn csv_reader(text: &[u8], budget: ChunkBudget) -> Box<dyn ChunkReader> {
    Box::new(csv::Reader::new(Box::new(std::io::Cursor::new(text.to_vec())), "test.csv", Ends::Reflect, budget))
}

fn json_reader(text: &[u8], budget: ChunkBudget) -> Box<dyn ChunkReader> {
    Box::new(json::reader(Box::new(std::io::Cursor::new(text.to_vec())), "test.json", Ends::Reflect, budget))
}

/// A fresh scratch folder (tests run in parallel: each call gets its own).
fn scratch(name: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("cardinal-tess-unit-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn npz_reader(bytes: &[u8], dir: &std::path::Path, budget: ChunkBudget) -> Result<Box<dyn ChunkReader>, String> {
    let path = dir.join("test.npz");
    std::fs::write(&path, bytes).unwrap();
    Ok(Box::new(npz::reader(&Source::new(Some(&path)), Ends::Reflect, budget, &BytesRead::default())?))
}

/// Input CSV text for curves of `dims` components.
fn input_csv(curves: &[(i64, Vec<f32>)], dims: usize) -> String {
    let mut text = format!("curve,{}\n", ["x", "y", "z", "w"][..dims].join(","));
    for (id, coords) in curves {
        for p in coords.chunks(dims) {
            let fields: Vec<String> = p.iter().map(f32::to_string).collect();
            text += &format!("{id},{}\n", fields.join(","));
        }
    }
    text
}

/// Input JSON text: curves as objects with ids.
fn input_json(curves: &[(i64, Vec<f32>)], dims: usize) -> String {
    let items: Vec<String> = curves
        .iter()
        .map(|(id, coords)| {
            let points: Vec<String> = coords
                .chunks(dims)
                .map(|p| format!("[{}]", p.iter().map(f32::to_string).collect::<Vec<_>>().join(",")))
                .collect();
            format!("{{\"curve\":{id},\"points\":[{}]}}", points.join(","))
        })
        .collect();
    format!("[{}]", items.join(",\n"))
}

/// Curves with ids counting up with gaps, 2-9 points each, any coordinates the library accepts.
fn curves_strategy() -> impl Strategy<Value = (usize, Vec<(i64, Vec<f32>)>)> {
    curves_within(MAX_COORDINATE)
}

/// Curves whose coordinates stay within `limit` (at most the library's `MAX_COORDINATE`).
fn curves_within(limit: f32) -> impl Strategy<Value = (usize, Vec<(i64, Vec<f32>)>)> {
    (2usize..=4).prop_flat_map(move |dims| {
        let value = prop_oneof![
            -1e3f32..1e3,
            any::<f32>().prop_filter("finite", move |v| v.abs() <= limit),
            Just(0.0f32),
            Just(-0.0f32),
            Just(f32::MIN_POSITIVE),
            Just(limit)
        ];
        let curve = (1i64..5, proptest::collection::vec(value, 2 * dims..10 * dims))
            .prop_map(move |(gap, mut v)| (gap, v.drain(..v.len() / dims * dims).collect::<Vec<f32>>()));
        proptest::collection::vec(curve, 0..6).prop_map(move |curves| {
            let mut id = -3;
            let curves = curves
                .into_iter()
                .map(|(gap, coords)| {
                    id += gap;
                    (id, coords)
                })
                .collect();
            (dims, curves)
        })
    })
}

/// Tessellates `curves` on the CPU.
fn tessellate(curves: &[(i64, Vec<f32>)], dims: usize, options: &TessellateOptions) -> (InputChunk, Tessellation) {
    let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
    for (_, coords) in curves {
        batch.push_curve_flat(coords, Ends::Reflect).unwrap();
    }
    let t = cpu::tessellate(&batch, options).unwrap();
    let mut input = InputChunk::whole(batch, Ends::Reflect);
    input.ids = curves.iter().map(|c| c.0).collect();
    (input, t)
}

/// The output of `format` for `t`, written in one chunk.
fn write_output(format: Format, input: &InputChunk, t: &Tessellation, tangents: bool) -> Vec<u8> {
    let dir = scratch(&format!("write-{format:?}"));
    let mut out = Vec::new();
    let mut writer = open_writer(format, &mut out, &dir, tangents).unwrap();
    writer.write_chunk(input, t).unwrap();
    writer.finish().unwrap();
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "scratch files are removed");
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn csv_and_json_inputs_read_back_exactly_in_any_chunking((dims, curves) in curves_strategy()) {
        for budget in [TINY, ChunkBudget::UNLIMITED] {
            let from_csv = curves_of(&read_chunks(csv_reader(input_csv(&curves, dims).as_bytes(), budget)).unwrap());
            prop_assert_eq!(&from_csv, &curves);
            let from_json = curves_of(&read_chunks(json_reader(input_json(&curves, dims).as_bytes(), budget)).unwrap());
            prop_assert_eq!(&from_json, &curves);
        }
    }

    // Within 1e29: a curve may overshoot its control points, and outputs past 1e30 are no input.
    #[test]
    fn outputs_read_back_to_the_same_bits((dims, curves) in curves_within(1e29), samples in 1u32..6) {
        let options = TessellateOptions::DEFAULT.with_samples(samples).with_tangents(true);
        let (input, t) = tessellate(&curves, dims, &options);
        let d = dims;
        let expected: Vec<(i64, Vec<f32>)> = (0..t.curve_count())
            .map(|c| (input.ids[c], t.positions()[t.curve_offsets()[c] * d..t.curve_offsets()[c + 1] * d].to_vec()))
            .collect();

        // CSV: every row's values parse back to the library's bits.
        let text = String::from_utf8(write_output(Format::Csv, &input, &t, true)).unwrap();
        let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
        prop_assert_eq!(rows.len(), t.len());
        for (i, row) in rows.iter().enumerate() {
            let info = t.point_info(i).unwrap();
            prop_assert_eq!(row[0].parse::<i64>().unwrap(), input.ids[info.curve]);
            prop_assert_eq!(row[1].parse::<usize>().unwrap(), info.segment);
            prop_assert_eq!(row[2].parse::<f32>().unwrap().to_bits(), info.u.to_bits());
            let values: Vec<u32> = row[3..].iter().map(|v| v.parse::<f32>().unwrap().to_bits()).collect();
            let library: Vec<u32> = t.point(i).unwrap().iter().chain(t.tangent(i).unwrap()).map(|v| v.to_bits()).collect();
            prop_assert_eq!(values, library);
        }

        // JSON: the output is itself an input whose curves are the tessellated points.
        let json = write_output(Format::Json, &input, &t, true);
        let back = curves_of(&read_chunks(json_reader(&json, ChunkBudget::UNLIMITED)).unwrap());
        prop_assert_eq!(&back, &expected);

        // NPZ: `points` and `offsets` read back as an input; the other arrays as written.
        let dir = scratch("npz-round-trip");
        let npz = write_output(Format::Npz, &input, &t, true);
        let back = curves_of(&read_chunks(npz_reader(&npz, &dir, TINY).unwrap()).unwrap());
        let positions: Vec<Vec<f32>> = back.into_iter().map(|c| c.1).collect();
        prop_assert_eq!(positions, expected.iter().map(|c| c.1.clone()).collect::<Vec<_>>());
        let arrays = npz_arrays(&npz);
        let infos: Vec<_> = (0..t.len()).map(|i| t.point_info(i).unwrap()).collect();
        prop_assert_eq!(&arrays["curve.npy"], &infos.iter().map(|p| input.ids[p.curve] as f64).collect::<Vec<_>>());
        prop_assert_eq!(&arrays["segment.npy"], &infos.iter().map(|p| p.segment as f64).collect::<Vec<_>>());
        prop_assert_eq!(&arrays["u.npy"], &infos.iter().map(|p| p.u as f64).collect::<Vec<_>>());
        prop_assert_eq!(&arrays["tangents.npy"], &t.tangents().unwrap().iter().map(|&v| v as f64).collect::<Vec<_>>());

        // SVG: 2D only; one polyline per curve whose points are the positions (y up comes from
        // the flipped group, not from the numbers), with no `-0`.
        if dims != 2 {
            let dir = scratch("svg-3d");
            let mut out = Vec::new();
            let mut writer = open_writer(Format::Svg, &mut out, &dir, false).unwrap();
            let error = writer.write_chunk(&input, &t).unwrap_err().to_string();
            prop_assert!(error.contains(&format!("the input is {dims}D")), "{}", error);
            return Ok(());
        }
        let svg = String::from_utf8(write_output(Format::Svg, &input, &t, false)).unwrap();
        prop_assert!(svg.starts_with("<svg ") && svg.contains("viewBox=") && svg.trim_end().ends_with("</svg>"));
        prop_assert!(!svg.contains("-0,") && !svg.contains(",-0 ") && !svg.contains(",-0\""));
        let lines: Vec<Vec<f32>> = svg
            .lines()
            .filter_map(|l| l.strip_prefix("<polyline points=\""))
            .map(|l| l.trim_end_matches("\"/>").split([' ', ',']).filter(|v| !v.is_empty()).map(|v| v.parse().unwrap()).collect())
            .collect();
        prop_assert_eq!(lines, expected.iter().map(|c| c.1.clone()).collect::<Vec<_>>());
    }

}

/// Cases per fuzz property: `CARDINAL_TESS_FUZZ_CASES=100000` runs a long campaign.
fn fuzz_config() -> ProptestConfig {
    let cases = std::env::var("CARDINAL_TESS_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256);
    ProptestConfig::with_cases(cases)
}

proptest! {
    #![proptest_config(fuzz_config())]

    #[test]
    fn csv_parser_survives_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = read_chunks(csv_reader(&bytes, TINY));
    }

    #[test]
    fn csv_parser_survives_mutated_files((dims, curves) in curves_strategy(), edits in edits()) {
        let _ = read_chunks(csv_reader(&mutate(input_csv(&curves, dims).into_bytes(), &edits), TINY));
    }

    #[test]
    fn json_parser_survives_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = read_chunks(json_reader(&bytes, TINY));
    }

    #[test]
    fn json_parser_survives_mutated_files((dims, curves) in curves_strategy(), edits in edits()) {
        let _ = read_chunks(json_reader(&mutate(input_json(&curves, dims).into_bytes(), &edits), TINY));
    }

    #[test]
    fn npz_parser_survives_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let dir = scratch("npz-bytes");
        if let Ok(reader) = npz_reader(&bytes, &dir, TINY) {
            let _ = read_chunks(reader);
        }
    }

    #[test]
    fn npz_parser_survives_mutated_files((dims, curves) in curves_strategy(), edits in edits()) {
        // A valid input archive: the output of a tessellation with S = 1 has `points` and `offsets`.
        let (input, t) = tessellate(&curves, dims, &TessellateOptions::DEFAULT.with_samples(1));
        let npz = mutate(write_output(Format::Npz, &input, &t, false), &edits);
        let dir = scratch("npz-mutated");
        if let Ok(reader) = npz_reader(&npz, &dir, TINY) {
            let _ = read_chunks(reader);
        }
    }

    #[test]
    fn npy_header_parser_survives_any_text(text in "\\PC{0,120}") {
        let _ = super::npy::parse_header(&text);
    }
}

/// Byte edits: (position as a fraction of the length, new byte or a cut).
fn edits() -> impl Strategy<Value = Vec<(f64, Option<u8>)>> {
    proptest::collection::vec((0.0f64..1.0, proptest::option::of(any::<u8>())), 1..4)
}

/// Applies `edits`: overwrite a byte, or cut the file there.
fn mutate(mut bytes: Vec<u8>, edits: &[(f64, Option<u8>)]) -> Vec<u8> {
    for &(at, byte) in edits {
        if bytes.is_empty() {
            break;
        }
        let i = ((at * bytes.len() as f64) as usize).min(bytes.len() - 1);
        match byte {
            Some(b) => bytes[i] = b,
            None => bytes.truncate(i),
        }
    }
    bytes
}

/// Every array of an archive as f64 values, read with the zip crate and the .npy header parser.
fn npz_arrays(bytes: &[u8]) -> std::collections::HashMap<String, Vec<f64>> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes.to_vec())).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    names
        .into_iter()
        .map(|name| {
            let mut file = zip.by_name(&name).unwrap();
            let header = super::npy::read_header(&mut file).unwrap();
            let count: u64 = header.shape.iter().product();
            let mut values = super::npy::Values::new(file, header.dtype);
            let data = (0..count).map(|_| values.next_f64().unwrap()).collect();
            (name, data)
        })
        .collect()
}

#[test]
fn chunks_hold_whole_curves_in_input_order() {
    let curves: Vec<(i64, Vec<f32>)> =
        (0..50).map(|c| (c, (0..2 * (2 + c as usize % 5)).map(|v| v as f32).collect())).collect();
    let chunks = read_chunks(csv_reader(input_csv(&curves, 2).as_bytes(), TINY)).unwrap();
    assert!(chunks.len() > 10, "a tiny budget gives many chunks, not {}", chunks.len());
    assert_eq!(curves_of(&chunks), curves);
    let one = read_chunks(csv_reader(input_csv(&curves, 2).as_bytes(), ChunkBudget::UNLIMITED)).unwrap();
    assert_eq!(one.len(), 1);
}

#[test]
fn an_input_without_curves_still_gives_its_dimension() {
    let chunks = read_chunks(csv_reader(b"curve,x,y,z\n", TINY)).unwrap();
    assert_eq!(chunks.len(), 1);
    assert_eq!(chunks[0].batch.dims(), Dims::D3);
    assert!(chunks[0].ids.is_empty());
    assert_eq!(read_chunks(json_reader(b" [ ] ", TINY)).unwrap().len(), 1);
}

#[test]
fn id_runs_remember_every_id_in_few_runs() {
    let mut seen = IdRuns::default();
    let new = |seen: &mut IdRuns, id| seen.insert(id) == Seen::New;
    for id in 0..10_000 {
        assert!(new(&mut seen, id));
    }
    assert_eq!(seen.runs(), 1, "ids counting up are one run");
    assert_eq!(seen.insert(5_000), Seen::Again);
    assert!(new(&mut seen, 20_000) && new(&mut seen, 19_999) && new(&mut seen, 10_000));
    assert_eq!(seen.runs(), 2);
    assert!([19_999, 0, 10_000].into_iter().all(|id| seen.insert(id) == Seen::Again));
    assert!(new(&mut seen, i64::MAX) && new(&mut seen, i64::MIN) && seen.insert(i64::MAX) == Seen::Again);
}

#[test]
fn id_runs_stay_bounded_with_gaps_and_never_accept_a_repeat() {
    let mut seen = IdRuns::default();
    let runs = IdRuns::MAX_RUNS as i64;
    for id in 0..runs + 10 {
        assert_eq!(seen.insert(2 * id), Seen::New);
    }
    assert!(seen.runs() <= IdRuns::MAX_RUNS, "{} runs", seen.runs());
    // Ids above all are still new; below them they cannot be checked, and are not accepted.
    assert_eq!(seen.insert(4 * runs), Seen::New);
    assert_eq!(seen.insert(2), Seen::Unknown);
    assert_eq!(seen.insert(3), Seen::Unknown);
}

#[test]
fn json_errors_name_the_curve_and_the_line() {
    let cases: [(&str, &[&str]); 12] = [
        ("", &["test.json is empty"]),
        ("[[0,0],[1,1]]", &["expected an array of curves", "one curve", "wrap it in [ ]", "line 1"]),
        ("[[0.5,0,1],[1,1,1]]", &["expected an array of curves", "one curve"]),
        ("{\"curve\": 1, \"points\": [[0,0],[1,1]]}", &["expected an array of curves, not an object"]),
        ("[[[0,0],[1,1]],[[0,0],2]]", &["curve number 2", "not a number"]),
        ("[[[0,0],[1,1]],\n[[0,0]]]", &["curve 1 (number 2)", "1 point", "reflect", "line 2"]),
        ("[[[0,0],[1,1]],\n[[0,0,0],[1,1,1]]]", &["curve number 2", "3 coordinates", "have 2", "mixed dimensions"]),
        ("[[[0,0],[1,\"a\"]]]", &["line 1"]),
        ("[[[0,0],[1,1e39]]]", &["not a finite f32"]),
        ("[[[0],[1]]]", &["1 coordinates", "expected 2, 3 or 4"]),
        ("[{\"curve\": 3}]", &["has no `points`"]),
        ("[[[0,0],[1,1]]] x", &["trailing"]),
    ];
    for (text, parts) in cases {
        let message = match read_chunks(json_reader(text.as_bytes(), TINY)) {
            Ok(_) => panic!("{text:?} was accepted"),
            Err(message) => message,
        };
        for part in parts {
            assert!(message.contains(part), "{text:?}: {message:?} lacks {part:?}");
        }
    }
}

#[test]
fn a_failing_writer_leaves_no_scratch_files() {
    struct Full;
    impl Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::from(std::io::ErrorKind::StorageFull))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let (input, t) = tessellate(&[(0, vec![0.0, 0.0, 1.0, 1.0, 2.0, 0.0])], 2, &TessellateOptions::DEFAULT);
    for format in [Format::Npz, Format::Svg] {
        let dir = scratch(&format!("full-{format:?}"));
        let mut out = Full;
        let mut writer = open_writer(format, &mut out, &dir, false).unwrap();
        writer.write_chunk(&input, &t).unwrap();
        assert!(writer.finish().is_err());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "{format:?} scratch files are removed");
    }
}

#[test]
fn json_refuses_to_write_infinity() {
    // In-range inputs never overflow (the pipeline refuses a chunk that did): corrupt one here.
    let (input, mut t) = tessellate(&[(0, vec![0.0, 0.0, 1.0, 0.0, 2.0, 0.0])], 2, &TessellateOptions::DEFAULT);
    t.positions_mut()[3] = f32::INFINITY;
    let mut out = Vec::new();
    let dir = scratch("json-inf");
    let mut writer = open_writer(Format::Json, &mut out, &dir, false).unwrap();
    let error = writer.write_chunk(&input, &t).unwrap_err();
    assert!(error.to_string().contains("JSON cannot hold it; please report this"), "{error}");
}

#[test]
fn readers_refuse_coordinates_beyond_the_range_naming_where() {
    let csv = b"curve,x,y\n0,0,0\n\n0,1e30,-1e30\n0,2,1.0000001e30\n";
    let error = read_chunks(csv_reader(csv, TINY)).err().unwrap();
    assert_eq!(error, "test.csv line 5, curve 0: `y` value `1.0000001e30` is outside the accepted range ±1e30");
    let json = b"[[[0, 0], [1e30, -1e30]], [[0, 0], [-2e38, 0]]]";
    let error = read_chunks(json_reader(json, TINY)).err().unwrap();
    assert!(error.contains("the coordinate -2e38 is outside the accepted range ±1e30"), "{error}");
    let (input, mut t) = tessellate(&[(0, vec![0.0, 0.0, 1.0, 0.0])], 2, &TessellateOptions::DEFAULT.with_samples(1));
    t.positions_mut()[3] = 3e30;
    let npz = write_output(Format::Npz, &input, &t, false);
    let error = read_chunks(npz_reader(&npz, &scratch("npz-range"), TINY).unwrap()).err().unwrap();
    assert!(error.contains("points[1, 1] = 3e30 is outside the accepted range ±1e30 (curve 0)"), "{error}");
}

#[test]
fn inputs_that_would_take_unbounded_memory_are_refused() {
    let mut long = b"curve,x,y\n0,1,".to_vec();
    long.resize(3 << 20, b'7');
    let error = read_chunks(csv_reader(&long, TINY)).err().unwrap();
    assert!(error.contains("line 2") && error.contains("longer than"), "{error}");
    let deep = "[".repeat(100_000);
    let error = read_chunks(json_reader(deep.as_bytes(), TINY)).err().unwrap();
    assert!(error.contains("line 1 column 4"), "{error}");
    // A header that claims a huge array over a few bytes of data fails at the end of the data.
    let (input, t) = tessellate(&[(0, vec![0.0, 0.0, 1.0, 1.0])], 2, &TessellateOptions::DEFAULT.with_samples(1));
    let mut npz = write_output(Format::Npz, &input, &t, false);
    let at = npz.windows(6).position(|w| w == b"(2, 2)").expect("points shape in the archive");
    npz[at..at + 6].copy_from_slice(b"(9, 2)");
    let dir = scratch("npz-huge");
    let error = read_chunks(npz_reader(&npz, &dir, TINY).unwrap()).err().unwrap();
    assert!(error.contains("`offsets` ends at 2, but `points` has 9 rows"), "{error}");
}

#[test]
fn a_bad_crc_surfaces_at_the_end_of_the_entry_after_its_chunks() {
    let curves: Vec<(i64, Vec<f32>)> = (0..20).map(|c| (c, vec![c as f32, 0.0, 1.0, 1.0, 2.0, 0.5])).collect();
    let (input, t) = tessellate(&curves, 2, &TessellateOptions::DEFAULT.with_samples(1));
    let mut npz = write_output(Format::Npz, &input, &t, false);
    // points[1, 0] of curve 0: 1.0 becomes 1.0625, still a valid point.
    let at = npz.windows(8).position(|w| w == [0, 0, 0x80, 0x3f, 0, 0, 0x80, 0x3f]).expect("points[1]");
    npz[at + 2] ^= 0x08;
    let dir = scratch("npz-crc");
    let mut reader = npz_reader(&npz, &dir, TINY).unwrap();
    let mut chunks = 0;
    let error = loop {
        match reader.next_chunk() {
            Ok(Some(_)) => chunks += 1,
            Ok(None) => panic!("a corrupt archive read to its end"),
            Err(e) => break e,
        }
    };
    assert!(chunks >= 2, "the error comes at the end of the entry, after {chunks} chunks");
    assert!(error.contains("array `points` is corrupt: entry `points.npy` fails its CRC-32 check"), "{error}");
}

#[test]
fn zip64_records_read_back_as_the_same_archive() {
    let curves: Vec<(i64, Vec<f32>)> =
        (0..30).map(|c| (c, (0..2 * (3 + c as usize % 4)).map(|v| v as f32 * 0.5).collect())).collect();
    let (input, t) = tessellate(&curves, 2, &TessellateOptions::DEFAULT.with_samples(5).with_tangents(true));
    let write = |zip64_above: u64| {
        let dir = scratch("zip64");
        let mut out = Vec::new();
        let mut writer: Box<dyn super::ChunkWriter> =
            Box::new(npz::Writer::new(&mut out, &dir, true).unwrap().with_zip64_above(zip64_above));
        writer.write_chunk(&input, &t).unwrap();
        writer.finish().unwrap();
        out
    };
    let (plain, zip64) = (write(u64::MAX), write(0));
    assert!(zip64.windows(4).any(|w| w == 0x0606_4b50u32.to_le_bytes()), "a ZIP64 end record");
    assert!(!plain.windows(4).any(|w| w == 0x0606_4b50u32.to_le_bytes()));
    assert_eq!(npz_arrays(&plain), npz_arrays(&zip64), "the same arrays either way");
    let dir = scratch("zip64-read");
    let back = curves_of(&read_chunks(npz_reader(&zip64, &dir, TINY).unwrap()).unwrap());
    assert_eq!(back.len(), 30);
}

#[test]
fn hostile_sizes_are_refused_before_memory_is_spent() {
    // Strings: refused past 1 KiB, not buffered and echoed whole.
    let long = format!("[[[\"{}\"]]]", "a".repeat(100_000));
    let error = read_chunks(json_reader(long.as_bytes(), TINY)).err().unwrap();
    assert!(error.contains("longer than 1024 bytes") && error.len() < 200, "{error}");
    // Nesting: refused past 64 levels, inside an ignored key too (serde_json skips it with a
    // byte per level, however deep).
    let deep = format!("[{{\"x\":{}{},\"points\":[[0,0],[1,1]]}}]", "[".repeat(100_000), "]".repeat(100_000));
    let error = read_chunks(json_reader(deep.as_bytes(), TINY)).err().unwrap();
    assert!(error.contains("nest more than 64 deep"), "{error}");
    let shallow = format!("[{{\"x\":{}{},\"points\":[[0,0],[1,1]]}}]", "[".repeat(50), "]".repeat(50));
    assert_eq!(curves_of(&read_chunks(json_reader(shallow.as_bytes(), TINY)).unwrap()).len(), 1);
    let rows: Vec<(i64, Vec<f32>)> = vec![(7, (0..2 * 2100).map(|v| v as f32).collect())];
    let (input, t) = tessellate(&rows, 2, &TessellateOptions::DEFAULT.with_samples(1));
    let dir = scratch("npz-long");
    // A shape far past the entry's bytes (and past u64 when multiplied out).
    let mut npz = write_output(Format::Npz, &input, &t, false);
    let at = npz.windows(9).position(|w| w == b"(2100, 2)").expect("points shape in the archive");
    npz[at..at + 9].copy_from_slice(b"(9999, 2)");
    let error = read_chunks(npz_reader(&npz, &dir, TINY).unwrap()).err().unwrap();
    assert!(error.contains("claims shape (9999, 2) but holds only"), "{error}");
}

#[test]
fn echoed_input_is_cut_to_one_short_line() {
    let header = format!("curve,x,{}\r\n", "y".repeat(500));
    let error = read_chunks(csv_reader(header.as_bytes(), TINY)).err().unwrap();
    assert!(error.len() < 200 && error.contains("...") && !error.contains('\r'), "{error}");
    let field = format!("curve,x,y\n0,1,{}\n", "9x".repeat(300));
    let error = read_chunks(csv_reader(field.as_bytes(), TINY)).err().unwrap();
    assert!(error.len() < 200 && error.contains("..."), "{error}");
}

#[test]
fn tessellate_csv_output_reads_as_control_points() {
    let curves = |text: &str| read_chunks(csv_reader(text.as_bytes(), TINY)).map(|c| curves_of(&c));
    let expected = vec![(7, vec![0.0, 1.0, 2.0, 3.0])];
    assert_eq!(curves("curve,segment,u,x,y\n7,0,0,0,1\n7,0,1,2,3\n").unwrap(), expected);
    assert_eq!(curves("curve,segment,u,x,y,dx,dy\n7,0,0,0,1,9,9\n7,0,1,2,3,x,-\n").unwrap(), expected);
    for bad in ["curve,segment,u,x,y,dx\n", "curve,x,y,dx,dy\n", "curve,segment,x,y\n", "curve,u,segment,x,y\n"] {
        let error = curves(bad).err().unwrap_or_else(|| panic!("{bad:?} accepted"));
        assert!(error.contains("the header must be"), "{error}");
    }
    let error = curves("curve,segment,u,x,y,dx,dy\n7,0,0,0,1,9\n").err().unwrap();
    assert!(
        error.contains("line 2") && error.contains("missing column `dy`") && error.contains("7 columns"),
        "{error}"
    );
    let error = curves("curve,segment,u,x,y\n7,0\n").err().unwrap();
    assert!(error.contains("missing column `u`"), "{error}");
}

/// A budget whose pieces hold the fewest window points (64): long curves are cut many times.
const PIECES: ChunkBudget = ChunkBudget { output_bytes: 1, samples: 4, tangents: true };

/// Curves of these point counts, 2D, on a wiggly path.
fn wiggly(counts: &[usize]) -> Vec<(i64, Vec<f32>)> {
    counts
        .iter()
        .enumerate()
        .map(|(c, &n)| {
            let coords = (0..n).flat_map(|i| [i as f32 * 0.5 + c as f32, (i as f32 * 0.7).sin() * 3.0]).collect();
            (3 * c as i64 + 1, coords)
        })
        .collect()
}

/// The output of `format` for chunks tessellated one by one on the CPU, as the pipeline does.
fn write_chunked(format: Format, chunks: &[InputChunk], options: &TessellateOptions) -> Vec<u8> {
    let dir = scratch(&format!("chunked-{format:?}"));
    let mut out = Vec::new();
    let mut writer = open_writer(format, &mut out, &dir, options.tangents).unwrap();
    for chunk in chunks {
        let mut t = cpu::tessellate(&chunk.batch, options).unwrap();
        chunk.trim(&mut t);
        writer.write_chunk(chunk, &t).unwrap();
    }
    writer.finish().unwrap();
    out
}

#[test]
fn long_curves_cut_into_pieces_write_the_same_bytes_as_whole_ones_in_every_format_and_end_mode() {
    let curves = wiggly(&[5, 1000, 7, 131, 68, 4]);
    let options = TessellateOptions::DEFAULT.with_samples(3).with_tangents(true);
    for ends in Ends::ALL {
        let csv = |budget| {
            let text = input_csv(&curves, 2).into_bytes();
            read_chunks(Box::new(csv::Reader::new(Box::new(std::io::Cursor::new(text)), "t.csv", ends, budget)))
                .unwrap()
        };
        let json = |budget| {
            let text = input_json(&curves, 2).into_bytes();
            read_chunks(Box::new(json::reader(Box::new(std::io::Cursor::new(text)), "t.json", ends, budget))).unwrap()
        };
        let whole = csv(ChunkBudget::UNLIMITED);
        assert_eq!(whole.len(), 1);
        for cut in [csv(PIECES), json(PIECES)] {
            assert!(cut.len() > 20, "{ends}: {} chunks", cut.len());
            assert!(cut.iter().any(|c| c.continues.is_some() && c.continued), "{ends}: a middle piece");
            // No piece holds more than about one piece of window points.
            assert!(cut.iter().all(|c| c.batch.point_count() <= 2 * 68), "{ends}");
            for format in [Format::Csv, Format::Json, Format::Npz, Format::Svg] {
                let options = options.with_tangents(format != Format::Svg);
                let (expected, found) =
                    (write_chunked(format, &whole, &options), write_chunked(format, &cut, &options));
                assert!(expected == found, "{ends} {format:?}: the cut curves' output differs");
            }
        }
    }
}

#[test]
fn npz_input_cuts_long_curves_too() {
    let curves = wiggly(&[3, 1000]);
    let (input, t) = tessellate(&curves, 2, &TessellateOptions::DEFAULT.with_samples(1));
    // The tessellated points of the two curves, read back as control points.
    let archive = write_output(Format::Npz, &input, &t, false);
    let dir = scratch("npz-cut");
    let cut = read_chunks(npz_reader(&archive, &dir, PIECES).unwrap()).unwrap();
    assert!(cut.len() > 10 && cut.iter().any(|c| c.continued));
    let whole = read_chunks(npz_reader(&archive, &dir, ChunkBudget::UNLIMITED).unwrap()).unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(5);
    assert!(write_chunked(Format::Csv, &whole, &options) == write_chunked(Format::Csv, &cut, &options));
}

#[test]
fn a_json_curve_named_after_too_many_points_is_refused_saying_why() {
    let points: Vec<String> = (0..200).map(|i| format!("[{i},0]")).collect();
    let late = format!("[{{\"points\":[{}],\"curve\":5}}]", points.join(","));
    let error = read_chunks(json_reader(late.as_bytes(), PIECES)).err().unwrap();
    assert!(error.contains("put `curve` before `points`"), "{error}");
    // A short curve may name itself last.
    let short = "[{\"points\":[[0,0],[1,1]],\"curve\":5}]";
    assert_eq!(curves_of(&read_chunks(json_reader(short.as_bytes(), PIECES)).unwrap())[0].0, 5);
}

#[test]
fn an_archive_of_many_entries_is_refused_before_its_directory_is_read() {
    use super::zip_store::StoredZip;
    let dir = scratch("npz-entries");
    for zip64_above in [u64::MAX, 0] {
        for entries in [1000, 2000] {
            let mut bytes = Vec::new();
            let mut zip = StoredZip::new(&mut bytes, zip64_above);
            for e in 0..entries {
                zip.add(&format!("e{e}"), 0, 0, |_| Ok(0)).unwrap();
            }
            zip.finish().unwrap();
            let error = match npz_reader(&bytes, &dir, TINY) {
                Ok(reader) => read_chunks(reader).err().unwrap(),
                Err(e) => e,
            };
            if entries > 1024 {
                assert!(error.contains(&format!("holds {entries} entries, more than the 1024")), "{error}");
            } else {
                assert!(error.contains("has no array `offsets`"), "{error}");
            }
        }
    }
}

/// The chunks of `chunks` cut again by their output to at most `max_points` (tolerance mode).
fn output_bounded(chunks: Vec<InputChunk>, options: &TessellateOptions, max_points: u64) -> Vec<InputChunk> {
    struct Given(std::vec::IntoIter<InputChunk>);
    impl ChunkReader for Given {
        fn next_chunk(&mut self) -> Result<Option<InputChunk>, String> {
            Ok(self.0.next())
        }
    }
    let reader = super::resplit::OutputBounded::new(Box::new(Given(chunks.into_iter())), *options, max_points);
    read_chunks(Box::new(reader)).unwrap()
}

#[test]
fn chunks_past_their_output_budget_are_cut_again_and_write_the_same_bytes() {
    // A fine tolerance: dozens of samples a segment, where the readers budget for 4.
    let curves = wiggly(&[5, 300, 7, 131, 68, 4]);
    let options = TessellateOptions::DEFAULT.with_tolerance(1e-4).with_tangents(true);
    for ends in Ends::ALL {
        let csv = |budget| {
            let text = input_csv(&curves, 2).into_bytes();
            read_chunks(Box::new(csv::Reader::new(Box::new(std::io::Cursor::new(text)), "t.csv", ends, budget)))
                .unwrap()
        };
        let whole = csv(ChunkBudget::UNLIMITED);
        // Whole curves, and pieces cut by the reader (PIECES), each cut again.
        for (input, max) in [(csv(ChunkBudget::UNLIMITED), 500), (csv(ChunkBudget::UNLIMITED), 1), (csv(PIECES), 200)] {
            let before = input.len();
            let cut = output_bounded(input, &options, max);
            assert!(cut.len() > before, "{ends}: {before} chunks cut into {}", cut.len());
            assert!(cut.iter().any(|c| c.continues.is_some() && c.continued), "{ends}: a middle piece");
            for chunk in &cut {
                let t = cpu::tessellate(&chunk.batch, &options).unwrap();
                // One segment alone may exceed the bound; more than one never does.
                assert!(t.len() as u64 <= max + 1 || t.segment_samples().unwrap().len() == 1, "{ends}: {}", t.len());
            }
            for format in [Format::Csv, Format::Json, Format::Npz, Format::Svg] {
                let options = options.with_tangents(format != Format::Svg);
                let (expected, found) =
                    (write_chunked(format, &whole, &options), write_chunked(format, &cut, &options));
                assert!(expected == found, "{ends} {format:?} max {max}: the cut chunks' output differs");
            }
        }
    }
}

#[test]
fn uniform_chunks_are_never_cut_again() {
    let curves = wiggly(&[5, 300]);
    let text = input_csv(&curves, 2).into_bytes();
    let reader = csv::Reader::new(Box::new(std::io::Cursor::new(text)), "t.csv", Ends::Clamp, ChunkBudget::UNLIMITED);
    let chunks = read_chunks(Box::new(reader)).unwrap();
    assert_eq!(output_bounded(chunks, &TessellateOptions::DEFAULT, 1).len(), 1);
}
