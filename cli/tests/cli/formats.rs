//! The real binary on every format: round trips between formats, streaming in many chunks on
//! both backends, bad input of every kind, a full disk, --quiet and the progress bar.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::common::{files_in, run_binary, scratch};

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
}

/// Runs the binary with `args` and `stdin`.
fn run_bytes(args: &[&str], stdin: &[u8]) -> Output {
    run_binary(args, stdin)
}

fn run(args: &[&str]) -> Output {
    run_bytes(args, b"")
}

fn ok(o: &Output) -> &Output {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    o
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// 40 curves of 2 to 9 points in 3D, ids 0.. (as NPZ input numbers them).
fn sample_csv() -> String {
    let mut text = String::from("curve,x,y,z\n");
    for c in 0..40 {
        for i in 0..(2 + c % 8) {
            let (x, y, z) = (i as f32 * 1.25 + c as f32, ((c * 7 + i * 3) % 11) as f32 * 0.5, -(i as f32) / 3.0);
            text += &format!("{c},{x},{y},{z}\n");
        }
    }
    text
}

/// The same curves in 2D (without z), for SVG, which draws 2D only.
fn sample_csv_2d() -> String {
    sample_csv().lines().map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n").collect()
}

/// The same curves as JSON, half as bare arrays and half as objects with ids.
fn sample_json() -> String {
    let csv = sample_csv();
    let mut curves: Vec<(i64, Vec<String>)> = Vec::new();
    for line in csv.lines().skip(1) {
        let (id, rest) = line.split_once(',').unwrap();
        let id: i64 = id.parse().unwrap();
        if curves.last().is_none_or(|c| c.0 != id) {
            curves.push((id, Vec::new()));
        }
        curves.last_mut().unwrap().1.push(format!("[{rest}]"));
    }
    let items: Vec<String> = curves
        .iter()
        .map(|(id, points)| {
            if id % 2 == 0 {
                format!("[{}]", points.join(", "))
            } else {
                format!("{{\"curve\": {id}, \"extra\": {{\"a\": [1, 2]}}, \"points\": [{}]}}", points.join(", "))
            }
        })
        .collect();
    format!("[\n  {}\n]\n", items.join(",\n  "))
}

#[test]
fn csv_output_with_tangents_reads_back_as_its_points() {
    let dir = scratch("csv-back");
    let (csv, out) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&csv, sample_csv()).unwrap();
    ok(&run(&["tessellate", s(&csv), "-o", s(&out), "--samples", "3", "--tangents", "--backend", "cpu", "-q"]));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("curve,segment,u,x,y,z,dx,dy,dz\n"), "{}", &text[..40]);
    let back = ok(&run(&["tessellate", s(&out), "--samples", "1", "--backend", "cpu", "-q"])).stdout.clone();
    let points = |text: &str, columns: usize| -> Vec<String> {
        text.lines().skip(1).map(|l| l.split(',').skip(3).take(columns).collect::<Vec<_>>().join(",")).collect()
    };
    assert_eq!(points(&String::from_utf8_lossy(&back), 3), points(&text, 3), "the x,y,z columns are the points");
    // The ids come back as they were: the rows of each output curve are contiguous.
    let ids =
        |text: &str| -> Vec<String> { text.lines().skip(1).map(|l| l.split(',').next().unwrap().into()).collect() };
    assert_eq!(ids(&String::from_utf8_lossy(&back)), ids(&text));
}

#[test]
fn every_input_format_gives_the_same_output() {
    let dir = scratch("inputs");
    let (csv, json, npz) = (dir.join("in.csv"), dir.join("in.json"), dir.join("in.npz"));
    std::fs::write(&csv, sample_csv()).unwrap();
    std::fs::write(&json, sample_json()).unwrap();
    // With one sample per segment the output points are the control points, bit for bit: an NPZ
    // input made by the tool itself.
    ok(&run(&["tessellate", s(&csv), "-o", s(&npz), "--samples", "1", "--backend", "cpu", "-q"]));
    let args = ["tessellate", "--samples", "7", "--tension", "0.3", "--backend", "cpu", "-q"];
    let from_csv = ok(&run(&[&args[..], &[s(&csv)]].concat())).stdout.clone();
    assert_eq!(
        String::from_utf8_lossy(&from_csv).lines().count(),
        1 + (0..40).map(|c| (1 + c % 8) * 7 + 1).sum::<usize>()
    );
    assert_eq!(ok(&run(&[&args[..], &[s(&json)]].concat())).stdout, from_csv, "JSON input");
    assert_eq!(ok(&run(&[&args[..], &[s(&npz)]].concat())).stdout, from_csv, "NPZ input");
    let piped = run_bytes(&[&args[..], &["--from", "npz"]].concat(), &std::fs::read(&npz).unwrap());
    assert_eq!(ok(&piped).stdout, from_csv, "NPZ on stdin");
    let piped = run_bytes(&[&args[..], &["--from", "json"]].concat(), sample_json().as_bytes());
    assert_eq!(ok(&piped).stdout, from_csv, "JSON on stdin");
    assert_eq!(files_in(&dir), ["in.csv", "in.json", "in.npz"]);
}

#[test]
fn every_output_format_reads_back_or_converts_to_the_same_csv() {
    let dir = scratch("outputs");
    let csv = dir.join("in.csv");
    std::fs::write(&csv, sample_csv()).unwrap();
    let base = ["tessellate", s(&csv), "--samples", "5", "--backend", "cpu", "-q"];
    let expected = ok(&run(&base)).stdout.clone();
    // CSV, JSON and NPZ outputs hold the points of the tessellation: read back with S = 1 they
    // give the same points again (as new curves, one per input curve).
    let outputs = [
        ("out.csv", None),
        ("out.json", None),
        ("out.npz", None),
        ("out.bin", Some("npz")),
        ("out.txt", Some("json")),
        ("out.data", Some("csv")),
    ];
    for (name, flag) in outputs {
        let out = dir.join(name);
        let mut args = [&base[..], &["-o", s(&out)]].concat();
        if let Some(to) = flag {
            args.extend(["--to", to]);
        }
        ok(&run(&args));
        let mut back = vec!["tessellate", s(&out), "--samples", "1", "--backend", "cpu", "-q"];
        if let Some(from) = flag {
            back.extend(["--from", from]);
        }
        let points = ok(&run(&back)).stdout.clone();
        let strip = |text: &[u8]| -> Vec<String> {
            String::from_utf8_lossy(text)
                .lines()
                .skip(1)
                .map(|l| l.splitn(4, ',').nth(3).unwrap().to_string())
                .collect()
        };
        assert_eq!(strip(&points), strip(&expected), "{name}: the points read back exactly");
    }
    // SVG draws 2D only: the 3D input is refused, naming its dimension, and nothing is written.
    let svg = dir.join("out.svg");
    let o = run(&[&base[..], &["-o", s(&svg)]].concat());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("SVG draws 2D curves, but the input is 3D"), "{}", stderr(&o));
    assert!(!svg.exists());
    // In 2D: one polyline per curve, in data coordinates (y up through the flipped group), the
    // viewBox fitted around every point.
    let csv_2d = dir.join("in2.csv");
    std::fs::write(&csv_2d, sample_csv_2d()).unwrap();
    let base = ["tessellate", s(&csv_2d), "--samples", "5", "--backend", "cpu", "-q"];
    let expected = ok(&run(&base)).stdout.clone();
    ok(&run(&[&base[..], &["-o", s(&svg)]].concat()));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(text.matches("<polyline ").count(), 40);
    let view: Vec<f32> = text
        .split("viewBox=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    for row in String::from_utf8_lossy(&expected).lines().skip(1) {
        let f: Vec<f32> = row.split(',').skip(3).map(|v| v.parse().unwrap()).collect();
        assert!(
            f[0] > view[0] && f[0] < view[0] + view[2] && -f[1] > view[1] && -f[1] < view[1] + view[3],
            "{row} in view"
        );
    }
    let mut names = files_in(&dir);
    names.retain(|n| n.starts_with('.'));
    assert!(names.is_empty(), "no scratch or temporary files left: {names:?}");
}

/// The output of `args` in one chunk and in chunks of a few curves must be the same bytes.
fn assert_chunking_invisible(args: &[&str], to: &str) {
    let dir = scratch(&format!("chunks-{to}-{}", args.join("").len()));
    let input = dir.join("in.csv");
    std::fs::write(&input, if to == "svg" { sample_csv_2d() } else { sample_csv() }).unwrap();
    let (one, many) = (dir.join(format!("one.{to}")), dir.join(format!("many.{to}")));
    ok(&run(&[&["tessellate", s(&input), "-o", s(&one), "-q"], args].concat()));
    ok(&run(&[&["tessellate", s(&input), "-o", s(&many), "-q", "--chunk-bytes", "200"], args].concat()));
    assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&many).unwrap(), "{args:?} to {to}");
}

#[test]
fn streaming_in_many_chunks_changes_nothing_on_the_cpu() {
    for to in ["csv", "json", "npz", "svg"] {
        assert_chunking_invisible(&["--backend", "cpu", "--samples", "6", "--tangents"], to);
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn streaming_in_many_chunks_changes_nothing_on_the_gpu() {
    for to in ["csv", "npz"] {
        assert_chunking_invisible(
            &["--backend", "gpu", "--samples", "6", "--tangents", "--ends", "clamp", "--tension", "0.8"],
            to,
        );
    }
}

/// Bad input: exit 1, one sentence naming the parts, the existing output untouched, nothing left.
fn assert_rejected(input: &[u8], args: &[&str], expected: &[&str]) {
    let dir = scratch(&format!("bad-{:x}", input.len() * 131 + expected.iter().map(|e| e.len()).sum::<usize>()));
    let path = dir.join("input.data");
    std::fs::write(&path, input).unwrap();
    let output = dir.join("out.npz");
    std::fs::write(&output, "keep me\n").unwrap();
    let o = run(&[&["tessellate", s(&path), "-o", s(&output), "--backend", "cpu"], args].concat());
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{expected:?}: {message}");
    for part in expected {
        assert!(message.contains(part), "message {message:?} lacks {part:?}");
    }
    assert_eq!(message.trim().lines().count(), 1, "one sentence: {message:?}");
    assert_eq!(std::fs::read_to_string(&output).unwrap(), "keep me\n", "output not clobbered");
    assert_eq!(files_in(&dir), ["input.data", "out.npz"], "no temporary file left behind");
}

#[test]
fn bad_json_is_one_sentence_and_exit_1() {
    let json = ["--from", "json"];
    assert_rejected(b"", &json, &["input.data is empty", "JSON array"]);
    assert_rejected(b"  \n", &json, &["is empty"]);
    assert_rejected(b"{\"curves\": []}", &json, &["input.data", "array of curves", "line 1"]);
    assert_rejected(b"[[[0,0],[1,1]],\n [[0,0],[1,1],[2]]]", &json, &["curve number 2", "1 coordinates"]);
    assert_rejected(b"[[[0,0],[1,1]],\n [[0,0,1],[1,1,1]]]", &json, &["mixed dimensions", "line 2"]);
    assert_rejected(b"[[[0,0],[1,1]],\n[[5,5]]]", &json, &["curve 1 (number 2)", "1 point", "line 2"]);
    assert_rejected(
        b"[{\"curve\": 9, \"points\": [[0,0],[0,1],[0,2]]}]",
        &["--from", "json", "--ends", "phantom"],
        &["curve 9", "3 points", "phantom", "at least 4"],
    );
    assert_rejected(b"[[[0,0],[1,x]]]", &json, &["line 1"]);
    assert_rejected(b"[[[0,0],[1,1e400]]]", &json, &["line 1"]);
    assert_rejected(b"[[[0,0],[1,1]]", &json, &["EOF", "line 1"]);
}

/// A `.npz` of the given arrays, each (name, descr, shape, raw little-endian data).
fn npz(arrays: &[(&str, &str, &str, Vec<u8>)]) -> Vec<u8> {
    let entries: Vec<(String, Vec<u8>)> =
        arrays.iter().map(|(name, descr, shape, data)| (format!("{name}.npy"), npy(descr, shape, data))).collect();
    zip_of(&entries, zip::CompressionMethod::Deflated)
}

/// A `.npy` file: header, then `data` as it is.
fn npy(descr: &str, shape: &str, data: &[u8]) -> Vec<u8> {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    while (header.len() + 11) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    bytes.extend_from_slice(data);
    bytes
}

/// A zip archive of the given entries, all stored or all deflated.
fn zip_of(entries: &[(String, Vec<u8>)], method: zip::CompressionMethod) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), zip::write::SimpleFileOptions::default().compression_method(method)).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap().into_inner()
}

fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn i64s(v: &[i64]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

#[test]
fn npz_inputs_of_any_integer_offsets_and_both_float_widths_read() {
    let dir = scratch("npz-dtypes");
    let points = [0.0f32, 1.0, 1.0, 3.0, 2.0, 1.0, 3.0, 3.0, 5.0, 5.0, 6.0, 6.0];
    let reference = {
        let file = dir.join("ref.npz");
        std::fs::write(
            &file,
            npz(&[("points", "<f4", "(6, 2)", f32s(&points)), ("offsets", "<i8", "(3,)", i64s(&[0, 4, 6]))]),
        )
        .unwrap();
        ok(&run(&["tessellate", s(&file), "--backend", "cpu", "-q"])).stdout.clone()
    };
    let f64s: Vec<u8> = points.iter().flat_map(|&x| (x as f64).to_be_bytes()).collect();
    let offsets: [(&str, Vec<u8>); 6] = [
        ("|u1", vec![0, 4, 6]),
        ("|i1", vec![0, 4, 6]),
        ("<u2", vec![0, 0, 4, 0, 6, 0]),
        (">i2", vec![0, 0, 0, 4, 0, 6]),
        ("<i4", [0i32, 4, 6].iter().flat_map(|x| x.to_le_bytes()).collect()),
        (">u8", [0u64, 4, 6].iter().flat_map(|x| x.to_be_bytes()).collect()),
    ];
    for (descr, data) in offsets {
        let file = dir.join("in.npz");
        std::fs::write(&file, npz(&[("offsets", descr, "(3,)", data), ("points", ">f8", "(6, 2)", f64s.clone())]))
            .unwrap();
        assert_eq!(ok(&run(&["tessellate", s(&file), "--backend", "cpu", "-q"])).stdout, reference, "offsets {descr}");
    }
}

#[test]
fn bad_npz_is_one_sentence_and_exit_1() {
    let points = f32s(&[0.0, 0.0, 1.0, 1.0, 2.0, 0.0]);
    let p = |data: Vec<u8>| ("points", "<f4", "(3, 2)", data);
    let cases: Vec<(Vec<u8>, Vec<&str>)> = vec![
        (b"".to_vec(), vec!["input.data is not a NumPy .npz archive"]),
        (b"PK\x03\x04 not really".to_vec(), vec!["not a NumPy .npz archive"]),
        (npz(&[p(points.clone())]), vec!["no array `offsets`", "points.npy"]),
        (npz(&[p(points.clone()), ("offsets", "<f8", "(2,)", vec![0; 16])]), vec!["`offsets` must be integers"]),
        (npz(&[p(points.clone()), ("offsets", "<i8", "(1, 2)", i64s(&[0, 3]))]), vec!["one-dimensional"]),
        (npz(&[p(points.clone()), ("offsets", "<i8", "(2,)", i64s(&[1, 3]))]), vec!["must start at 0, not 1"]),
        (npz(&[p(points.clone()), ("offsets", "<i8", "(3,)", i64s(&[0, 2, 1]))]), vec!["must not decrease", "curve 1"]),
        (npz(&[p(points.clone()), ("offsets", "<i8", "(2,)", i64s(&[0, 9]))]), vec!["past the 3 rows", "curve 0"]),
        (npz(&[p(points.clone()), ("offsets", "<i8", "(2,)", i64s(&[0, 2]))]), vec!["ends at 2", "3 rows"]),
        (
            npz(&[p(points.clone()), ("offsets", "<i8", "(3,)", i64s(&[0, 1, 3]))]),
            vec!["curve 0 (points 0..1)", "1 point", "reflect"],
        ),
        (
            npz(&[("points", "<f4", "(3, 5)", vec![0; 60]), ("offsets", "<i8", "(2,)", i64s(&[0, 3]))]),
            vec!["shape (N, D)", "[3, 5]"],
        ),
        (
            npz(&[("points", "<i4", "(3, 2)", vec![0; 24]), ("offsets", "<i8", "(2,)", i64s(&[0, 3]))]),
            vec!["float32 or float64"],
        ),
        (
            npz(&[("points", "<c8", "(3, 2)", vec![0; 48]), ("offsets", "<i8", "(2,)", i64s(&[0, 3]))]),
            vec!["dtype `<c8` is not supported"],
        ),
        (
            npz(&[p(f32s(&[0.0, 0.0, f32::NAN, 1.0, 2.0, 0.0])), ("offsets", "<i8", "(2,)", i64s(&[0, 3]))]),
            vec!["points[1, 0]", "not a finite", "curve 0"],
        ),
        (npz(&[p(points[..8].to_vec()), ("offsets", "<i8", "(2,)", i64s(&[0, 3]))]), vec!["`points` is cut short"]),
    ];
    for (bytes, parts) in cases {
        assert_rejected(&bytes, &["--from", "npz"], &parts);
    }
}

/// 60 curves of 4 points in 2D, as `offsets` and `points` (float32) entries: many chunks at
/// `--chunk-bytes 100`. Point 1 of curve 0 is (1, 1).
fn many_curves_npz(points: &[f32]) -> Vec<(String, Vec<u8>)> {
    let offsets: Vec<i64> = (0..=60).map(|c| c * 4).collect();
    vec![
        ("offsets.npy".to_string(), npy("<i8", "(61,)", &i64s(&offsets))),
        ("points.npy".to_string(), npy("<f4", "(240, 2)", &f32s(points))),
    ]
}

fn many_curves_points() -> Vec<f32> {
    (0..480).map(|v| if v < 4 { [0.0, 0.0, 1.0, 1.0][v] } else { (v % 37) as f32 * 0.25 }).collect()
}

/// A corrupt entry whose CRC-32 is known only at its end, after many chunks have been written:
/// exit 1, one sentence naming the entry and its CRC-32, and no output file.
fn assert_crc_refused(archive: &[u8], what: &str) {
    let dir = scratch(&format!("crc-{what}"));
    let input = dir.join("in.npz");
    std::fs::write(&input, archive).unwrap();
    for to in ["out.csv", "out.npz"] {
        let output = dir.join(to);
        let args = ["tessellate", s(&input), "-o", s(&output), "--backend", "cpu", "--samples", "3"];
        let o = run(&[&args[..], &["--chunk-bytes", "100"]].concat());
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{what} to {to}: {message}");
        for part in ["in.npz", "`points.npy`", "CRC-32", "corrupt"] {
            assert!(message.contains(part), "{what} to {to}: message {message:?} lacks {part:?}");
        }
        assert_eq!(message.trim().lines().count(), 1, "one sentence: {message:?}");
        assert_eq!(files_in(&dir), ["in.npz"], "{what} to {to}: no output, no temporary file");
    }
    let piped = run_bytes(&["tessellate", "--from", "npz", "--backend", "cpu", "-q", "--chunk-bytes", "100"], archive);
    assert_eq!(piped.status.code(), Some(1), "{what} on stdin");
    assert!(stderr(&piped).contains("CRC-32"), "{what} on stdin: {}", stderr(&piped));
}

#[test]
fn npz_entries_that_fail_their_crc_are_refused_and_leave_no_output() {
    let points = many_curves_points();
    // The intact archives read, stored and deflated.
    for method in [zip::CompressionMethod::Stored, zip::CompressionMethod::Deflated] {
        let dir = scratch(&format!("crc-intact-{method:?}"));
        let (input, output) = (dir.join("in.npz"), dir.join("out.csv"));
        std::fs::write(&input, zip_of(&many_curves_npz(&points), method)).unwrap();
        ok(&run(&["tessellate", s(&input), "-o", s(&output), "--backend", "cpu", "-q", "--chunk-bytes", "100"]));
        assert!(std::fs::read_to_string(&output).unwrap().contains("\n0,1,0,1,1\n"), "point (1, 1) of curve 0");
    }
    // Stored, as numpy.savez writes: one data byte flipped makes points[1, 0] 1.0625 for 1.
    let mut stored = zip_of(&many_curves_npz(&points), zip::CompressionMethod::Stored);
    let one = stored.windows(8).position(|w| w == f32s(&[1.0, 1.0])).expect("points[1] in the archive");
    stored[one + 2] ^= 0x08;
    assert_crc_refused(&stored, "stored");
    // Deflated, as numpy.savez_compressed writes: the data that inflates differs from what the
    // CRC-32 was taken of (here the flipped points, with the intact points' CRC-32 recorded).
    let intact = many_curves_npz(&points);
    let mut flipped_points = points.clone();
    flipped_points[2] = 1.0625;
    let flipped = many_curves_npz(&flipped_points);
    let mut deflated = zip_of(&flipped, zip::CompressionMethod::Deflated);
    let (crc_of_flipped, crc_of_intact) = (crc32fast::hash(&flipped[1].1), crc32fast::hash(&intact[1].1));
    let mut patched = 0;
    for at in 0..deflated.len() - 4 {
        if deflated[at..at + 4] == crc_of_flipped.to_le_bytes() {
            deflated[at..at + 4].copy_from_slice(&crc_of_intact.to_le_bytes());
            patched += 1;
        }
    }
    assert_eq!(patched, 2, "the CRC-32 of `points.npy` in its local header and in the directory");
    assert_crc_refused(&deflated, "deflated");
}

#[test]
fn npz_holding_an_array_under_two_names_is_refused_as_ambiguous() {
    let points = f32s(&[0.0, 0.0, 1.0, 1.0, 2.0, 0.0]);
    let tenfold = f32s(&[0.0, 0.0, 10.0, 10.0, 20.0, 0.0]);
    let offsets = npy("<i8", "(2,)", &i64s(&[0, 3]));
    for method in [zip::CompressionMethod::Stored, zip::CompressionMethod::Deflated] {
        let archive = zip_of(
            &[
                ("offsets.npy".into(), offsets.clone()),
                ("points.npy".into(), npy("<f4", "(3, 2)", &points)),
                ("points".into(), npy("<f4", "(3, 2)", &tenfold)),
            ],
            method,
        );
        assert_rejected(&archive, &["--from", "npz"], &["input.data is ambiguous", "`points.npy` and `points`"]);
    }
    let archive = zip_of(
        &[
            ("offsets".into(), offsets.clone()),
            ("offsets.npy".into(), offsets.clone()),
            ("points.npy".into(), npy("<f4", "(3, 2)", &points)),
        ],
        zip::CompressionMethod::Stored,
    );
    assert_rejected(&archive, &["--from", "npz"], &["ambiguous", "`offsets.npy` and `offsets`"]);
    // Either name alone reads.
    let dir = scratch("npz-bare-names");
    let input = dir.join("in.npz");
    let bare = [("offsets".into(), offsets), ("points".into(), npy("<f4", "(3, 2)", &points))];
    std::fs::write(&input, zip_of(&bare, zip::CompressionMethod::Stored)).unwrap();
    ok(&run(&["tessellate", s(&input), "--backend", "cpu", "-q"]));
}

#[test]
fn bad_csv_of_the_streaming_reader_is_one_sentence_and_exit_1() {
    // Errors far into a file come after earlier chunks were tessellated: still no output file.
    let mut long = String::from("curve,x,y\n");
    for c in 0..500 {
        long += &format!("{c},0,0\n{c},1,1\n");
    }
    long += "500,1,oops\n500,2,2\n";
    assert_rejected(long.as_bytes(), &["--chunk-bytes", "100"], &["line 1002", "curve 500", "`oops`"]);
    assert_rejected(
        b"curve,x,y\n0,0,0\n0,1,1\n1,0,0\n1,1,1\n0,2,2\n",
        &["--chunk-bytes", "1"],
        &["line 6", "curve 0", "contiguous"],
    );
    assert_rejected(b"curve,x,y,z\n0,0,0,0\n0,1,1\n", &[], &["line 3", "missing column `z`"]);
    assert_rejected(b"curve,x,y\n0,0,0\n0,1,1,1\n", &[], &["line 3", "more than"]);
    assert_rejected(b"id,x,y\n", &[], &["line 1", "header must be"]);
    assert_rejected(b"\xff\xfe,x,y\n", &[], &["line 1", "not UTF-8"]);
}

#[test]
fn missing_and_unreadable_inputs_are_exit_1() {
    let dir = scratch("unreadable");
    for (path, expect) in [("/nonexistent/in.json", "cannot read /nonexistent/in.json"), (s(&dir), "cannot read")] {
        let o = run(&["tessellate", path, "--from", "json", "--backend", "cpu"]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains(expect), "{}", stderr(&o));
        assert_eq!(stderr(&o).trim().lines().count(), 1);
    }
    let o = run(&["tessellate", "/nonexistent/in.npz", "--backend", "cpu"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot read /nonexistent/in.npz"), "{}", stderr(&o));
}

#[test]
fn svg_is_not_an_input_and_that_is_bad_usage() {
    for args in [&["tessellate", "--from", "svg"][..], &["tessellate", "picture.svg"], &["tessellate", "--to", "png"]] {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn a_full_disk_is_one_sentence_and_exit_1() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full exists on Linux");
    for to in ["csv", "npz", "json", "svg"] {
        let o = binary()
            .args(["tessellate", "--backend", "cpu", "--samples", "2000", "--to", to])
            .stdin(Stdio::piped())
            .stdout(full.try_clone().unwrap())
            .stderr(Stdio::piped())
            .spawn()
            .and_then(|mut child| {
                let input = if to == "svg" { sample_csv_2d() } else { sample_csv() };
                child.stdin.take().unwrap().write_all(input.as_bytes())?;
                child.wait_with_output()
            })
            .unwrap();
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{to}: {message}");
        assert!(message.contains("cannot write to stdout") && message.contains("No space left"), "{to}: {message}");
        assert_eq!(message.trim().lines().count(), 1, "{to}: one sentence: {message:?}");
    }
}

#[test]
fn quiet_leaves_stderr_empty_and_stdout_is_only_data() {
    let o = run_bytes(&["tessellate", "--backend", "cpu", "-q"], sample_csv().as_bytes());
    assert!(ok(&o).stderr.is_empty(), "{}", stderr(&o));
    let o = run_bytes(&["tessellate", "--backend", "cpu"], sample_csv().as_bytes());
    assert_eq!(stderr(ok(&o)).trim(), "cardinal-tess: 40 curves -> 2920 points on the CPU");
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("curve,segment,u,x,y,z\n"));
}

/// `script` (util-linux) gives the binary a terminal for stderr.
fn in_a_terminal(command: &str) -> String {
    let o = Command::new("script")
        .args(["-qec", command, "/dev/null"])
        .env("CARDINAL_TESS_PROGRESS_DELAY_MS", "0")
        .stdin(Stdio::null())
        .output()
        .expect("`script` from util-linux runs (Debian: bsdutils)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn a_terminal_gets_a_progress_bar_with_rate_and_eta_unless_quiet() {
    let dir = scratch("progress");
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, sample_csv()).unwrap();
    let bin = env!("CARGO_BIN_EXE_cardinal-tess");
    let job = format!("{bin} tessellate {} -o {} --backend cpu --chunk-bytes 100", s(&input), s(&output));
    let shown = in_a_terminal(&job);
    assert!(shown.contains("read") && shown.contains("/s") && shown.contains("ETA"), "{shown:?}");
    assert!(shown.contains("points written"), "{shown:?}");
    let quiet = in_a_terminal(&format!("{job} --quiet"));
    assert!(quiet.trim().is_empty(), "{quiet:?}");
}

/// How many files in `folder` process `pid` has open.
fn open_files_in(pid: u32, folder: &Path) -> usize {
    let Ok(fds) = std::fs::read_dir(format!("/proc/{pid}/fd")) else { return 0 };
    fds.flatten().filter(|fd| std::fs::read_link(fd.path()).is_ok_and(|target| target.starts_with(folder))).count()
}

#[test]
fn an_interrupted_run_leaves_no_files_and_exits_130() {
    let dir = scratch("interrupt");
    let output = dir.join("out.npz");
    std::fs::write(&output, "keep me\n").unwrap();
    let mut child = binary()
        .args(["tessellate", "-o", s(&output), "--to", "npz", "--backend", "cpu", "--chunk-bytes", "100"])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Some curves, and stdin left open: the job waits for more, its files half-written (the
    // temporary output, and scratch files, which have no name: seen as open files).
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(sample_csv().as_bytes()).unwrap();
    stdin.flush().unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
    while open_files_in(child.id(), &dir) < 3 {
        assert!(std::time::Instant::now() < deadline, "scratch files are open: {:?}", files_in(&dir));
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    drop(stdin);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    assert_eq!(files_in(&dir), ["out.npz"], "temporary and scratch files removed");
    assert_eq!(std::fs::read_to_string(&output).unwrap(), "keep me\n", "output not clobbered");
}

#[test]
fn bezier_reads_every_input_format() {
    let dir = scratch("bezier");
    let (csv, json) = (dir.join("in.csv"), dir.join("in.json"));
    std::fs::write(&csv, sample_csv()).unwrap();
    std::fs::write(&json, sample_json()).unwrap();
    let from_csv = ok(&run(&["bezier", s(&csv)])).stdout.clone();
    assert!(String::from_utf8_lossy(&from_csv).starts_with("curve,segment,x0,y0,z0,"));
    assert_eq!(ok(&run(&["bezier", s(&json)])).stdout, from_csv);
    let o = run_bytes(&["bezier", "--from", "json"], sample_json().as_bytes());
    assert_eq!(ok(&o).stdout, from_csv);
}

#[test]
fn devices_are_written_in_place_never_replaced() {
    use std::os::unix::fs::FileTypeExt;
    for to in ["csv", "npz"] {
        let o = run_bytes(
            &["tessellate", "-o", "/dev/null", "--to", to, "--backend", "cpu", "-q"],
            sample_csv().as_bytes(),
        );
        ok(&o);
        let o = run_bytes(&["tessellate", "-o", "/dev/full", "--to", to, "--backend", "cpu"], sample_csv().as_bytes());
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("cannot write /dev/full") && stderr(&o).contains("No space left"),
            "{}",
            stderr(&o)
        );
    }
    for device in ["/dev/null", "/dev/full"] {
        assert!(std::fs::metadata(device).unwrap().file_type().is_char_device(), "{device} is still a device");
    }
    let leftovers: Vec<String> =
        files_in(Path::new("/dev")).into_iter().filter(|n| n.contains("cardinal-tess")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn npz_from_stdin_leaves_no_copy_behind_even_on_error() {
    let dir = scratch("stdin-npz");
    let (csv, npz) = (dir.join("in.csv"), dir.join("in.npz"));
    std::fs::write(&csv, sample_csv()).unwrap();
    ok(&run(&["tessellate", s(&csv), "-o", s(&npz), "--samples", "1", "--backend", "cpu", "-q"]));
    for output in ["/nonexistent/out.csv", "/dev/full", "-"] {
        let mut child = binary()
            .args(["tessellate", "--from", "npz", "--backend", "cpu", "-q", "-o", output])
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let pid = child.id();
        child.stdin.take().unwrap().write_all(&std::fs::read(&npz).unwrap()).unwrap();
        child.wait().unwrap();
        let left: Vec<String> = files_in(&std::env::temp_dir())
            .into_iter()
            .filter(|n| n.starts_with(&format!(".cardinal-tess-{pid}-")))
            .collect();
        assert!(left.is_empty(), "-o {output}: {left:?}");
    }
}

/// An output extension that names no format the command writes is a usage error (exit 2, the
/// command's usage line) naming the formats it writes, and nothing is written; `--to` (where
/// the command has it) says which format instead. `-o out.png` used to write CSV.
#[test]
fn an_output_extension_the_command_does_not_write_is_a_usage_error() {
    let dir = scratch("unknown-extensions");
    let input = dir.join("in.csv");
    std::fs::write(&input, sample_csv_2d()).unwrap();
    let input = s(&input);
    let cases: [(&[&str], &str, &str); 8] = [
        (
            &["tessellate", input, "--backend", "cpu"],
            "-o",
            "tessellate writes .csv, .json, .npz, .svg, .geojson, .geojsons or .geojsonl, not .png",
        ),
        (
            &["tessellate", input, "--backend", "cpu"],
            "-o",
            "tessellate writes .csv, .json, .npz, .svg, .geojson, .geojsons or .geojsonl, not .xyz",
        ),
        (&["bezier", input], "-o", "bezier writes .csv or .svg, not .json"),
        (&["render", input], "-o", "render writes .png, not .svg"),
        (&["mesh", input], "-o", "mesh writes .glb, .ply or .obj, not .stl"),
        (&["demo"], "-o", "demo writes .svg, not .png"),
        (&["bench", "--max-points", "1000"], "--json", "bench writes .json, not .csv"),
        (&["bench", "--max-points", "1000"], "--svg", "bench writes .svg, not .png"),
    ];
    for (args, flag, message) in cases {
        let extension = message.rsplit_once('.').unwrap().1;
        let out = dir.join(format!("out.{extension}"));
        let o = run(&[args, &[flag, s(&out)]].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let command = args[0];
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(&format!("Usage: cardinal-tess {command}")), "{args:?}: {}", stderr(&o));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    // --to names the format: written, whatever the extension.
    let out = dir.join("out.png");
    ok(&run(&["tessellate", input, "-o", s(&out), "--to", "csv", "--backend", "cpu", "-q"]));
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("curve,segment,u,x,y\n"));
    let out = dir.join("out.xyz");
    ok(&run(&["mesh", input, "-o", s(&out), "--to", "obj", "--radius", "0.1", "-q"]));
    assert!(std::fs::read_to_string(&out).unwrap().contains("\nv "));
    // No extension: the command's default format (CSV), as for stdout.
    let out = dir.join("out");
    ok(&run(&["tessellate", input, "-o", s(&out), "--backend", "cpu", "-q"]));
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("curve,segment,u,x,y\n"));
}
