//! The real `cardinal-tess` binary: CSV contract, backends, exit codes, no partial or clobbered output.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use crate::common::{NO_ADAPTER_FIX, files_in, run_binary, scratch};

use cardinal_tess::{CurveBatch, Ends, TessellateOptions, cpu};

const GOLDEN_CSV: &str = "curve,x,y\n0,0,1\n0,1,3\n0,2,1\n0,3,3\n";

/// Runs the binary with `args` and `stdin`.
fn run(args: &[&str], stdin: &str) -> Output {
    run_binary(args, stdin.as_bytes())
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}
fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

#[test]
fn tessellates_stdin_to_stdout_with_the_golden_values() {
    let o = run(&["tessellate", "--samples", "4", "--backend", "cpu"], GOLDEN_CSV);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "curve,segment,u,x,y");
    assert_eq!(lines.len(), 1 + 3 * 4 + 1);
    assert_eq!(lines[1], "0,0,0,0,1");
    assert_eq!(lines[2], "0,0,0.25,0.25,1.59375");
    assert_eq!(lines[3], "0,0,0.5,0.5,2.25");
    assert_eq!(lines[13], "0,2,1,3,3", "the open curve ends on its end point at u = 1");
    assert!(stderr(&o).contains("on the CPU"), "says which backend ran: {}", stderr(&o));
}

#[test]
fn floats_are_the_shortest_text_of_the_library_values() {
    let input = "curve,x,y,z\n7,0.1,0.2,0.3\n7,1.7,-2.25,1e-3\n7,3.3,0.001,-7\n-3,5,5,5\n-3,6,1,2\n";
    let o = run(&["tessellate", "--samples", "5", "--tension", "0.3", "--ends", "clamp", "--backend", "cpu"], input);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut batch = CurveBatch::new(cardinal_tess::Dims::D3);
    batch.push_curve(&[[0.1f32, 0.2, 0.3], [1.7, -2.25, 1e-3], [3.3, 0.001, -7.0]], Ends::Clamp).unwrap();
    batch.push_curve(&[[5.0f32, 5.0, 5.0], [6.0, 1.0, 2.0]], Ends::Clamp).unwrap();
    let t = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(0.3).with_samples(5)).unwrap();
    let out = stdout(&o);
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), t.len());
    for (i, row) in rows.iter().enumerate() {
        let fields: Vec<&str> = row.split(',').collect();
        let info = t.point_info(i).unwrap();
        assert_eq!(fields[0], if info.curve == 0 { "7" } else { "-3" }, "input ids are kept");
        assert_eq!(fields[1].parse::<usize>().unwrap(), info.segment);
        assert_eq!(fields[2].parse::<f32>().unwrap(), info.u);
        for (c, text) in fields[3..].iter().enumerate() {
            let v: f32 = text.parse().unwrap();
            assert_eq!(v.to_bits(), t.point(i).unwrap()[c].to_bits(), "row {i}");
            assert_eq!(*text, v.to_string(), "shortest round-trip text");
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_and_cpu_backends_agree() {
    let mut input = String::from("curve,x,y,z,w\n");
    for c in 0..50 {
        for i in 0..(3 + c % 5) {
            input += &format!("{c},{},{},{},{}\n", i as f32 * 1.5, (c * i % 7) as f32, c as f32 * 0.25, -(i as f32));
        }
    }
    let gpu = run(&["tessellate", "--ends", "closed", "--backend", "gpu", "--samples", "9"], &input);
    let cpu = run(&["tessellate", "--ends", "closed", "--backend", "cpu", "--samples", "9"], &input);
    assert!(gpu.status.success(), "GPU backend failed: {}; {NO_ADAPTER_FIX}", stderr(&gpu));
    assert!(stderr(&gpu).contains("on the GPU"), "{}", stderr(&gpu));
    let (g, c) = (stdout(&gpu), stdout(&cpu));
    assert_eq!(g.lines().count(), c.lines().count());
    for (a, b) in g.lines().zip(c.lines()).skip(1) {
        let (a, b): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        assert_eq!(a[..3], b[..3], "same curve, segment and u");
        for (x, y) in a[3..].iter().zip(&b[3..]) {
            let (x, y): (f32, f32) = (x.parse().unwrap(), y.parse().unwrap());
            assert!((x - y).abs() <= 1e-5 * 10.0, "{x} vs {y}");
        }
    }
}

#[test]
fn file_to_file_leaves_only_the_output() {
    let dir = scratch("files");
    std::fs::write(dir.join("in.csv"), GOLDEN_CSV).unwrap();
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    let o = run(&["tessellate", input.to_str().unwrap(), "-o", output.to_str().unwrap(), "--backend", "cpu"], "");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).is_empty(), "nothing but data on stdout, and the data went to the file");
    assert_eq!(std::fs::read_to_string(&output).unwrap().lines().count(), 1 + 3 * 16 + 1);
    assert_eq!(files_in(&dir), ["in.csv", "out.csv"]);
    // A second run replaces it whole.
    let o = run(
        &["tessellate", input.to_str().unwrap(), "-o", output.to_str().unwrap(), "--samples", "2", "--backend", "cpu"],
        "",
    );
    assert!(o.status.success());
    assert_eq!(std::fs::read_to_string(&output).unwrap().lines().count(), 1 + 3 * 2 + 1);
}

/// Bad data: exit 1, one sentence naming what and where, no output, existing output untouched.
fn assert_rejected(input: &str, args: &[&str], expected: &[&str]) {
    let dir = scratch(&format!("bad-{:x}", input.len() * 31 + expected[0].len()));
    let output = dir.join("out.csv");
    std::fs::write(&output, "keep me\n").unwrap();
    let mut all = vec!["tessellate", "-o", output.to_str().unwrap(), "--backend", "cpu"];
    all.extend_from_slice(args);
    let o = run(&all, input);
    assert_eq!(o.status.code(), Some(1), "input {input:?}: {}", stderr(&o));
    let message = stderr(&o);
    for part in expected {
        assert!(message.contains(part), "message {message:?} lacks {part:?}");
    }
    assert_eq!(message.trim().lines().count(), 1, "one sentence: {message:?}");
    assert_eq!(std::fs::read_to_string(&output).unwrap(), "keep me\n", "output not clobbered");
    assert_eq!(files_in(&dir), ["out.csv"], "no temporary file left behind");
}

#[test]
fn bad_data_is_one_sentence_and_exit_1() {
    assert_rejected("", &[], &["stdin is empty", "header"]);
    assert_rejected("curve,x\n0,1\n", &[], &["stdin line 1", "header"]);
    assert_rejected("curve,x,y\n0,1,zz\n0,2,3\n", &[], &["line 2", "curve 0", "`y`", "zz"]);
    assert_rejected("curve,x,y\n0,1,2\n0,2\n", &[], &["line 3", "curve 0", "missing column `y`"]);
    assert_rejected("curve,x,y\n0,1,2,3\n", &[], &["line 2", "more than"]);
    assert_rejected("curve,x,y\nA,1,2\n", &[], &["line 2", "`A`", "not an integer"]);
    assert_rejected("curve,x,y\n0,1,NaN\n0,2,3\n", &[], &["line 2", "curve 0", "not finite"]);
    assert_rejected("curve,x,y\n0,inf,1\n0,2,3\n", &[], &["line 2", "not finite"]);
    assert_rejected("curve,x,y\n0,0,0\n0,1,1\n1,0,0\n1,1,1\n0,5,5\n", &[], &["line 6", "curve 0", "contiguous"]);
    assert_rejected(
        "curve,x,y\n0,0,0\n0,1,1\n0,2,2\n",
        &["--ends", "phantom"],
        &["line 2", "curve 0", "3 points", "phantom", "at least 4"],
    );
    assert_rejected("curve,x,y\n4,0,0\n", &[], &["line 2", "curve 4", "1 point ", "reflect"]);
}

#[test]
fn a_missing_input_file_is_exit_1() {
    let o = run(&["tessellate", "/nonexistent/in.csv"], "");
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot read /nonexistent/in.csv"), "{}", stderr(&o));
}

#[test]
fn an_unwritable_output_is_exit_1() {
    let o = run(&["tessellate", "-o", "/nonexistent/dir/out.csv", "--backend", "cpu"], GOLDEN_CSV);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot write /nonexistent/dir/out.csv"), "{}", stderr(&o));
}

#[test]
fn bad_flags_are_exit_2() {
    for args in [
        &["tessellate", "--tension", "1.5"][..],
        &["tessellate", "--tension", "-0.1"],
        &["tessellate", "--tension", "NaN"],
        &["tessellate", "--tension", "abc"],
        &["tessellate", "--samples", "0"],
        &["tessellate", "--samples", "65537"],
        &["tessellate", "--ends", "open"],
        &["tessellate", "--backend", "tpu"],
        &["tessellate", "--frobnicate"],
        &["frobnicate"],
    ] {
        let o = run(args, GOLDEN_CSV);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stdout(&o).is_empty());
    }
}

#[test]
fn header_only_gives_header_only() {
    let o = run(&["tessellate", "--backend", "cpu"], "curve,x,y,z,w\n");
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), "curve,segment,u,x,y,z,w\n");
}

#[test]
fn closed_curves_do_not_repeat_their_first_point() {
    let o = run(&["tessellate", "--ends", "closed", "--samples", "3", "--backend", "cpu"], GOLDEN_CSV);
    assert!(o.status.success());
    let out = stdout(&o);
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), 4 * 3);
    assert_eq!(rows[0], "0,0,0,0,1");
    assert!(rows[11].starts_with("0,3,0.6666667,"), "{}", rows[11]);
}

#[test]
fn demo_writes_the_svg_and_the_summary() {
    let dir = scratch("demo");
    let svg = dir.join("demo.svg");
    let o = run(&["demo", "-o", svg.to_str().unwrap()], "");
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for part in ["2400 curves", "tessellated", "adapter:", "CPU time", "max error", "adaptive panel, tolerance"] {
        assert!(out.contains(part), "summary lacks {part:?}: {out}");
    }
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.trim_end().ends_with("</svg>"));
    assert_eq!(
        picture.matches("<polyline").count() + picture.matches("<polygon").count(),
        2400 + 3 * 2 + 2,
        "the sample batch, two figures in three parameterizations, the adaptive and uniform meander"
    );
    // The adaptive panel writes both counts, the same as the summary's.
    let line = out.lines().find(|l| l.contains("adaptive panel")).unwrap();
    let word_before = |marker: &str| line.split(marker).next().unwrap().rsplit(' ').next().unwrap().to_string();
    let (adaptive, uniform) = (word_before(" points (n_i"), word_before(" uniform with S"));
    let (a, u): (usize, usize) = (adaptive.parse().unwrap(), uniform.parse().unwrap());
    assert!(a < u, "fewer points adaptive: {line}");
    assert!(picture.contains(&format!(">{adaptive} points<")), "adaptive count in the panel");
    assert!(picture.contains(&format!(">{uniform} points, S = ")), "uniform count in the panel");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn demo_runs_on_the_gpu() {
    let dir = scratch("demo-gpu");
    let o = run(&["demo", "-o", dir.join("demo.svg").to_str().unwrap()], "");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("GPU time"), "the demo ran on the GPU: {}; {NO_ADAPTER_FIX}", stdout(&o));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn info_names_the_chosen_adapter() {
    let o = run(&["info"], "");
    assert!(o.status.success(), "info needs an adapter: {}; {NO_ADAPTER_FIX}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("chosen: ") && out.contains("max_storage_buffer_binding_size"), "{out}");
}

/// `--backend auto` runs where it pays and says so: the CPU for a small file whatever the
/// adapters (a device's start-up costs more than the job), and the CPU whenever the only
/// adapters are software (lavapipe, llvmpipe); `info` states the rule's choice. Both give the
/// bytes `--backend gpu` gives.
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn auto_runs_small_jobs_and_software_adapters_on_the_cpu_and_says_why() {
    let dir = scratch("auto");
    let input = dir.join("in.csv");
    std::fs::write(&input, GOLDEN_CSV).unwrap();
    let input = input.to_str().unwrap();
    let auto = run(&["tessellate", input], "");
    assert!(auto.status.success(), "{}", stderr(&auto));
    let summary = stderr(&auto);
    assert!(summary.contains("points on the CPU (auto: an input this small is done before a GPU starts"), "{summary}");
    let gpu = run(&["tessellate", input, "--backend", "gpu"], "");
    assert!(gpu.status.success(), "{}; {NO_ADAPTER_FIX}", stderr(&gpu));
    assert_eq!(auto.stdout, gpu.stdout, "the same bytes");
    let info = stdout(&run(&["info"], ""));
    let software_only = info
        .lines()
        .filter(|l| l.starts_with("  ") && l.contains(", driver "))
        .all(|l| l.contains(", Cpu, ") || l.contains(", Other, "));
    if software_only {
        assert!(info.contains("\nauto: the CPU (the only adapters are software: "), "{info}");
        // Even a stream of unknown size (stdin) runs on the CPU then.
        let o = run(&["tessellate"], GOLDEN_CSV);
        assert!(stderr(&o).contains("points on the CPU (auto: the only adapters are software: "), "{}", stderr(&o));
    } else {
        assert!(info.contains("\nauto: the GPU "), "{info}");
    }
}

#[test]
fn tangents_add_derivative_columns() {
    let o = run(&["tessellate", "--samples", "4", "--tangents", "--backend", "cpu"], GOLDEN_CSV);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "curve,segment,u,x,y,dx,dy");
    // docs/GOLDEN.md: reflect, k = 0.5, segment 0, u = 0.25: (0.25, 1.59375), dF/du (1, 2.625).
    assert_eq!(lines[2], "0,0,0.25,0.25,1.59375,1,2.625");
    let o = run(&["tessellate", "--tangents", "--backend", "cpu"], "curve,x,y,z\n0,0,0,0\n0,1,1,1\n");
    assert!(stdout(&o).starts_with("curve,segment,u,x,y,z,dx,dy,dz\n"));
}

#[test]
fn param_and_alpha_choose_the_parameterization() {
    let input = "curve,x,y\n0,0,0\n0,3,6\n0,3.5,6.2\n0,8,1\n";
    let rows = |args: &[&str]| {
        let mut all = vec!["tessellate", "--backend", "cpu", "--samples", "4"];
        all.extend_from_slice(args);
        let o = run(&all, input);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        stdout(&o)
    };
    assert_eq!(rows(&["--param", "centripetal"]), rows(&["--alpha", "0.5"]));
    assert_eq!(rows(&["--param", "chordal"]), rows(&["--alpha", "1"]));
    assert_eq!(rows(&["--param", "uniform"]), rows(&[]));
    assert_ne!(rows(&["--param", "centripetal"]), rows(&[]), "uneven points: the curves differ");
    for bad in
        [&["--alpha", "1.5"][..], &["--alpha", "x"], &["--param", "bogus"], &["--param", "chordal", "--alpha", "1"]]
    {
        let mut all = vec!["tessellate"];
        all.extend_from_slice(bad);
        assert_eq!(run(&all, input).status.code(), Some(2), "{bad:?}");
    }
}

#[test]
fn bezier_writes_csv_and_svg() {
    let o = run(&["bezier"], GOLDEN_CSV);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "curve,segment,x0,y0,x1,y1,x2,y2,x3,y3");
    assert_eq!(lines.len(), 1 + 3);
    // d3's golden middle segment: B1 = (4/3, 3), B2 = (5/3, 1).
    assert_eq!(lines[2], format!("0,1,1,3,{},3,{},1,2,1", 4.0f32 / 3.0, 5.0f32 / 3.0));
    let o = run(&["bezier", "--ends", "closed"], "curve,x,y,z\n5,0,0,0\n5,1,0,1\n5,0,1,2\n");
    assert!(stdout(&o).starts_with("curve,segment,x0,y0,z0,x1,y1,z1,x2,y2,z2,x3,y3,z3\n5,0,0,0,0,"));
    assert_eq!(stdout(&o).lines().count(), 1 + 3, "a closed curve of 3 points has 3 segments");

    let dir = scratch("bezier");
    let svg = dir.join("curve.svg");
    let o = run(&["bezier", "-o", svg.to_str().unwrap()], GOLDEN_CSV);
    assert!(o.status.success(), "{}", stderr(&o));
    let picture = std::fs::read_to_string(&svg).unwrap();
    let expected = format!(
        "M0,1C{},{},{},3,1,3C{},3,{},1,2,1C",
        1.0f32 / 3.0,
        5.0f32 / 3.0,
        2.0f32 / 3.0,
        4.0f32 / 3.0,
        5.0f32 / 3.0
    );
    assert!(picture.contains(&expected), "{picture}");
    // 3D cannot be an SVG path: exit 1, nothing written.
    let svg3 = dir.join("three.svg");
    let o = run(&["bezier", "-o", svg3.to_str().unwrap()], "curve,x,y,z\n0,0,0,0\n0,1,1,1\n");
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("2D"), "{}", stderr(&o));
    assert!(!svg3.exists());
}

#[test]
fn bench_writes_json_and_svg() {
    let dir = scratch("bench");
    let (json, svg) = (dir.join("bench.json"), dir.join("bench.svg"));
    let o =
        run(&["bench", "--max-points", "10000", "--json", json.to_str().unwrap(), "--svg", svg.to_str().unwrap()], "");
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("adapter: ") && out.contains("fill all cores"), "{out}");
    // "the GPU end to end overtakes ..." or, without an adapter, "no GPU adapter to compare".
    assert!(out.contains("2D: ") && out.contains("3D: "), "{out}");
    let text = std::fs::read_to_string(&json).unwrap();
    assert!(text.starts_with("{\"adapter\": ") && text.contains("\"cores\": "));
    for key in [
        "dims",
        "points",
        "bytes",
        "gpu_kernel_s",
        "gpu_end_to_end_s",
        "cpu_1t_s",
        "cpu_all_s",
        "fill_1t_s",
        "fill_all_s",
        "auto",
    ] {
        assert_eq!(text.matches(&format!("\"{key}\": ")).count(), 4, "{key} in each of 2 sizes x 2 dims: {text}");
    }
    // The adaptive section: counts at 3 tolerances on 2 batches, the demo batch's first timed.
    assert!(out.contains("target: adaptive at least 2x fewer points than uniform on the demo batch"), "{out}");
    for (key, rows) in
        [("adaptive_points", 6), ("uniform_samples", 6), ("adaptive_cpu_1t_s", 1), ("uniform_cpu_all_s", 1)]
    {
        assert_eq!(text.matches(&format!("\"{key}\": ")).count(), rows, "{key}: {text}");
    }
    assert!(text.contains("\"adaptive_targets\": {\"points_ratio_target\": 2.0"), "{text}");
    // The stroke section: its first batch timed (the larger are over --max-points).
    assert!(
        out.contains("strokes: random walks") && text.contains("\"strokes\": [") && text.contains("{\"curves\": 100, "),
        "{text}"
    );
    assert_eq!(text.matches("\"stroke_cpu_1t_s\": ").count(), 1, "{text}");
    // The tube section: likewise its first batch.
    assert!(out.contains("tubes: 3D random walks") && text.contains("\"tubes\": ["), "{text}");
    assert_eq!(text.matches("\"tube_cpu_s\": ").count(), 1, "{text}");
    assert_eq!(text.matches("{\"curves\": 100, ").count(), 2, "the stroke and tube rows of 100 curves: {text}");
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.starts_with("<svg") && picture.contains("fill all cores (limit)"));
    assert!(picture.matches("<polyline").count() >= 8, "a line per path and panel");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn bench_compares_the_gpu() {
    let json = scratch("bench-gpu").join("bench.json");
    let o = run(&["bench", "--max-points", "10000", "--json", json.to_str().unwrap()], "");
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("2D: the GPU end to end"), "{out}; {NO_ADAPTER_FIX}");
    let text = std::fs::read_to_string(&json).unwrap();
    assert!(!text.contains("null"), "GPU figures present: {text}");
    assert!(out.contains("target: adaptive GPU kernel at least 0.5 of uniform's points/s"), "{out}");
    assert_eq!(text.matches("\"adaptive_gpu_kernel_s\": ").count(), 1, "the demo batch's first row timed: {text}");
    assert_eq!(text.matches("\"gpu_kernel_rate_ratio\": ").count(), 1, "{text}");
}

#[test]
fn an_empty_or_folder_output_path_is_exit_2() {
    for path in ["", "/tmp/", "/tmp"] {
        let o = run(&["tessellate", "-o", path, "--backend", "cpu"], GOLDEN_CSV);
        assert_eq!(o.status.code(), Some(2), "-o {path:?}: {}", stderr(&o));
    }
}

#[test]
fn a_reader_that_stops_early_is_not_an_error() {
    // Like `| head -1`: the pipe closes while much output is still to come.
    let mut child = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args(["tessellate", "--samples", "65536", "--backend", "cpu"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(GOLDEN_CSV.as_bytes()).unwrap();
    let mut first = [0u8; 16];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut first).unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(&first, b"curve,segment,u,");
}

/// Runs the binary with its stdout a pipe whose reader is gone before it writes (as `| head`
/// after its lines), or with stdout on `/dev/full`.
fn run_with_stdout(args: &[&str], full: bool) -> Output {
    let stdout = if full {
        Stdio::from(std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full"))
    } else {
        Stdio::piped()
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary starts");
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn every_command_treats_a_closed_stdout_as_done_and_a_full_one_as_an_error() {
    let dir = scratch("stdout-everywhere");
    let svg = dir.join("demo.svg");
    let svg_arg = svg.to_str().unwrap();
    let commands: [&[&str]; 3] = [&["info"], &["demo", "-o", svg_arg], &["bench", "--max-points", "1000"]];
    for args in commands {
        let closed = run_with_stdout(args, false);
        // `info` fails without an adapter, after its lines: only a panic or a pipe error is wrong.
        let quiet = closed.status.success() || (args[0] == "info" && closed.status.code() == Some(1));
        assert!(quiet, "{args:?} with a closed stdout: {:?} {}", closed.status, stderr(&closed));
        assert!(!stderr(&closed).contains("panicked") && !stderr(&closed).contains("stdout"), "{}", stderr(&closed));
        let full = run_with_stdout(args, true);
        assert_eq!(full.status.code(), Some(1), "{args:?} on a full stdout: {}", stderr(&full));
        assert!(stderr(&full).contains("cannot write to stdout"), "{}", stderr(&full));
        assert!(!stderr(&full).contains("panicked"), "{}", stderr(&full));
    }
    // The demo still writes its picture when nobody reads its summary.
    let _ = std::fs::remove_file(&svg);
    assert!(run_with_stdout(&["demo", "-o", svg_arg], false).status.success());
    assert!(std::fs::metadata(&svg).is_ok_and(|m| m.len() > 0), "demo.svg written");
}

#[test]
fn json_with_a_byte_order_mark_reads_like_without() {
    let json = b"[[[0,1],[1,3],[2,1],[3,3]]]";
    let plain = run_binary(&["tessellate", "--from", "json", "--samples", "4", "-q"], json);
    let mut with_bom = b"\xEF\xBB\xBF".to_vec();
    with_bom.extend_from_slice(json);
    let bom = run_binary(&["tessellate", "--from", "json", "--samples", "4", "-q"], &with_bom);
    assert!(plain.status.success() && bom.status.success(), "{}", stderr(&bom));
    assert_eq!(bom.stdout, plain.stdout);
    // Half a mark is no mark: one sentence, exit 1.
    let broken = run_binary(&["tessellate", "--from", "json", "-q"], b"\xEF\xBB[[[0,1],[1,3]]]");
    assert_eq!(broken.status.code(), Some(1));
    assert!(stderr(&broken).contains("expected a JSON array of curves"), "{}", stderr(&broken));
}

#[test]
fn an_unknown_wgpu_backend_names_the_valid_ones() {
    let o =
        Command::new(env!("CARGO_BIN_EXE_cardinal-tess")).arg("info").env("WGPU_BACKEND", "bogus").output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let message = stderr(&o);
    assert!(message.contains("WGPU_BACKEND=\"bogus\"") && message.contains("use vulkan, gl"), "{message}");
    assert!(!message.contains("Backends(0x0)"), "{message}");
}

#[test]
fn the_issues_reproduction_near_the_f32_limit_is_exit_1_not_nan() {
    for backend in ["auto", "cpu"] {
        let o = run(&["tessellate", "--samples", "4", "-q", "--backend", backend], "curve,x,y\n0,2e38,0\n0,-2e38,0\n");
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert_eq!(
            stderr(&o),
            "cardinal-tess: stdin line 2, curve 0: `x` value `2e38` is outside the accepted range ±1e30\n"
        );
        assert!(!stdout(&o).contains("NaN") && !stdout(&o).contains("inf"), "{}", stdout(&o));
    }
}

#[test]
fn coordinates_just_past_the_range_are_refused_in_every_input_format() {
    let past = "1.0000001e30";
    for (input, from, expected) in [
        (format!("curve,x,y\n0,0,0\n0,1,{past}\n"), "csv", vec!["stdin line 3", "curve 0", "`y`", past]),
        (format!("curve,x,y\n0,0,0\n0,-{past},1\n"), "csv", vec!["stdin line 3", "`x`", "-1.0000001e30"]),
        (
            format!("[[[0, 0], [1e30, -1e30]], [[0, 0], [{past}, 0]]]"),
            "json",
            vec!["stdin: the coordinate 1.0000001e30", "line 1 column"],
        ),
    ] {
        let mut parts = expected;
        parts.push("is outside the accepted range ±1e30");
        assert_rejected(&input, &["--from", from], &parts);
    }
}

/// A ±1e30 zigzag (with reflect its phantom points are 3e30) in `dims` components.
fn largest_coordinates_csv(dims: usize) -> String {
    let mut input = format!("curve,{}\n", ["x", "y", "z", "w"][..dims].join(","));
    for (i, sign) in [1.0f32, -1.0, 1.0, -1.0, -1.0].iter().enumerate() {
        let p: Vec<String> =
            (0..dims).map(|c| format!("{}", if (i + c) % 2 == 0 { sign * 1e30 } else { -sign * 1e30 })).collect();
        input += &format!("0,{}\n", p.join(","));
    }
    input
}

/// Runs tessellate on `backend` at the range's top for every parameterization, tension 0 and 1,
/// and every output format: exit 0 and only finite numbers.
fn assert_the_largest_coordinates_tessellate(backend: &str) {
    let dir = scratch(&format!("edge-{backend}"));
    for dims in [2, 4] {
        let input = largest_coordinates_csv(dims);
        for param in ["uniform", "centripetal", "chordal"] {
            for k in ["0", "1"] {
                let args = ["tessellate", "--backend", backend, "--param", param, "--tension", k, "--tangents", "-q"];
                let o = run(&args, &input);
                assert!(o.status.success(), "{dims}D {param} k {k}: {}; {NO_ADAPTER_FIX}", stderr(&o));
                for row in stdout(&o).lines().skip(1) {
                    for v in row.split(',').skip(3) {
                        let v: f32 = v.parse().unwrap();
                        assert!(v.is_finite() && v.to_bits() != (-0.0f32).to_bits(), "{dims}D {param} k {k}: {row}");
                    }
                }
                for to in ["json", "npz", "svg"].iter().filter(|&&f| f != "svg" || dims == 2) {
                    let out = dir.join(format!("out-{dims}-{param}-{k}.{to}"));
                    let mut all = args.to_vec();
                    all.extend(["-o", out.to_str().unwrap()]);
                    let o = run(&all, &input);
                    assert!(o.status.success(), "{dims}D {param} k {k} {to}: {}", stderr(&o));
                    let bytes = std::fs::read(&out).unwrap();
                    let text = String::from_utf8_lossy(&bytes);
                    assert!(!text.contains("NaN") && !text.contains("inf"), "{to}: {text}");
                }
            }
        }
    }
}

#[test]
fn the_largest_coordinates_tessellate_to_finite_numbers_on_the_cpu() {
    assert_the_largest_coordinates_tessellate("cpu");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_largest_coordinates_tessellate_to_finite_numbers_on_the_gpu() {
    assert_the_largest_coordinates_tessellate("gpu");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn with_tension_0_zero_tangents_print_as_0_on_both_backends() {
    let input = "curve,x,y\n0,0,0\n0,-1,2\n0,3,-4\n0,5,1\n1,-1,-2\n1,-3,-4\n1,-2,-7\n";
    for param in ["uniform", "centripetal", "chordal"] {
        let mut outputs = Vec::new();
        for backend in ["gpu", "cpu"] {
            let o = run(&["tessellate", "--tension", "0", "--tangents", "--param", param, "--backend", backend], input);
            assert!(o.status.success(), "{backend}: {}; {NO_ADAPTER_FIX}", stderr(&o));
            let text = stdout(&o);
            assert!(text.lines().all(|l| !l.split(',').any(|v| v == "-0")), "{backend} {param}: {text}");
            outputs.push(text);
        }
        let zeros = |text: &str| -> Vec<bool> {
            text.lines().flat_map(|l| l.split(',').map(|v| v == "0").collect::<Vec<_>>()).collect()
        };
        assert_eq!(zeros(&outputs[0]), zeros(&outputs[1]), "{param}: the same values are 0");
    }
}

/// A few curves of every kind for tolerance mode, as CSV, and the same batch for the library.
fn tolerance_input(ends: Ends) -> (String, CurveBatch) {
    let mut csv = String::from("curve,x,y\n");
    let mut curves = Vec::new();
    for c in 0..3 {
        let points: Vec<[f32; 2]> =
            (0..8 + 70 * c).map(|i| [i as f32 * 0.7, ((i * (c + 2)) as f32 * 0.9).sin() * (1 + c) as f32]).collect();
        for p in &points {
            csv.push_str(&format!("{c},{},{}\n", p[0], p[1]));
        }
        curves.push(points);
    }
    (csv, CurveBatch::from_curves(curves, ends).unwrap())
}

#[test]
fn tolerance_rows_carry_each_segments_own_u_in_csv_json_and_npz() {
    for ends in [Ends::Reflect, Ends::Closed] {
        let (csv, batch) = tolerance_input(ends);
        let expected = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tolerance(0.01)).unwrap();
        assert!(expected.segment_samples().unwrap().windows(2).any(|n| n[0] != n[1]), "counts vary");
        let args = ["tessellate", "--tolerance", "0.01", "--ends", ends.name(), "-q"];
        // CSV, whole and streamed in small chunks (long curves cut into pieces): the same rows.
        let whole = run(&args, &csv);
        assert!(whole.status.success(), "{}", stderr(&whole));
        let cut = run(&[&args[..], &["--chunk-bytes", "300"]].concat(), &csv);
        assert_eq!(stdout(&cut), stdout(&whole), "chunking changes nothing");
        let rows: Vec<Vec<String>> =
            stdout(&whole).lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
        assert_eq!(rows.len(), expected.len());
        for (i, row) in rows.iter().enumerate() {
            let info = expected.point_info(i).unwrap();
            assert_eq!(row[1].parse::<usize>().unwrap(), info.segment, "row {i}");
            assert_eq!(row[2].parse::<f32>().unwrap(), info.u, "row {i}");
        }
        // JSON, whole and cut: per curve, the same segment and u arrays.
        for chunk in ["16777216", "300"] {
            let o = run(&[&args[..], &["--to", "json", "--chunk-bytes", chunk]].concat(), &csv);
            let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            for (c, curve) in json.as_array().unwrap().iter().enumerate() {
                let (segments, us): (Vec<usize>, Vec<f32>) = expected.curve_points(c).map(|(s, u, _)| (s, u)).unzip();
                let got_s: Vec<usize> =
                    curve["segment"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
                let got_u: Vec<f32> =
                    curve["u"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
                assert_eq!((got_s, got_u), (segments, us), "JSON curve {c}, chunks of {chunk} bytes");
            }
        }
        // NPZ: the `segment` and `u` arrays.
        let dir = scratch("tolerance-npz");
        let path = dir.join("out.npz");
        let o = run(&[&args[..], &["-o", path.to_str().unwrap()]].concat(), &csv);
        assert!(o.status.success(), "{}", stderr(&o));
        let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut array = |name: &str| {
            let mut bytes = Vec::new();
            std::io::Read::read_to_end(&mut archive.by_name(name).unwrap(), &mut bytes).unwrap();
            let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
            bytes[10 + header..].chunks_exact(4).map(|b| [b[0], b[1], b[2], b[3]]).collect::<Vec<_>>()
        };
        let segments: Vec<i32> = array("segment.npy").into_iter().map(i32::from_le_bytes).collect();
        let us: Vec<f32> = array("u.npy").into_iter().map(f32::from_le_bytes).collect();
        let expected_s: Vec<i32> =
            (0..expected.len()).map(|i| expected.point_info(i).unwrap().segment as i32).collect();
        let expected_u: Vec<f32> = (0..expected.len()).map(|i| expected.point_info(i).unwrap().u).collect();
        assert_eq!((segments, us), (expected_s, expected_u), "NPZ");
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn tolerance_usage_errors_are_exit_2() {
    for bad in ["0", "-1", "nan", "inf", "x"] {
        let o = run(&["tessellate", "--tolerance", bad], GOLDEN_CSV);
        assert_eq!(o.status.code(), Some(2), "--tolerance {bad}: {}", stderr(&o));
    }
    let o = run(&["tessellate", "--tolerance", "0.1", "--samples", "4"], GOLDEN_CSV);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn tolerance_runs_on_the_gpu_with_the_cpus_output() {
    let cpu = run(&["tessellate", "--tolerance", "0.1", "--backend", "cpu", "-q"], GOLDEN_CSV);
    assert!(cpu.status.success(), "{}", stderr(&cpu));
    for backend in ["gpu", "auto"] {
        let o = run(&["tessellate", "--tolerance", "0.1", "--backend", backend, "-q"], GOLDEN_CSV);
        assert!(o.status.success(), "--backend {backend}: {}", stderr(&o));
        assert_eq!((stdout(&o), stderr(&o)), (stdout(&cpu), String::new()), "--backend {backend}");
    }
}

#[test]
fn a_tiny_tolerance_clamps_and_says_so_once() {
    let o = run(&["tessellate", "--tolerance", "1e-12", "--backend", "cpu", "-q"], GOLDEN_CSV);
    assert!(o.status.success(), "{}", stderr(&o));
    let said = stderr(&o);
    assert_eq!(said.lines().count(), 1, "{said}");
    assert!(said.contains("clamped") && said.contains("3 segments"), "{said}");
    assert_eq!(stdout(&o).lines().count(), 1 + 3 * 65536 + 1);
}

/// The rows' segment and u (CSV, JSON, NPZ) in spacing mode are the library's per point, and a
/// long curve cut into pieces (small chunks; a closed one through its scratch file) gives the
/// same bytes as whole, tangents included.
#[test]
fn spacing_rows_carry_each_points_own_u_whole_or_cut() {
    for ends in Ends::ALL {
        let (csv, batch) = tolerance_input(ends);
        let expected = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(0.05)).unwrap();
        let args = ["tessellate", "--spacing", "0.05", "--ends", ends.name(), "-q"];
        let whole = run(&args, &csv);
        assert!(whole.status.success(), "{}", stderr(&whole));
        for (chunk, extra) in [("300", &[][..]), ("300", &["--tangents"]), ("5000", &["--tangents"])] {
            let cut = run(&[&args[..], &["--chunk-bytes", chunk], extra].concat(), &csv);
            let again = run(&[&args[..], extra].concat(), &csv);
            assert!(cut.status.success(), "{}", stderr(&cut));
            assert_eq!(stdout(&cut), stdout(&again), "{ends}: chunks of {chunk} bytes change nothing ({extra:?})");
        }
        let rows: Vec<Vec<String>> =
            stdout(&whole).lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
        assert_eq!(rows.len(), expected.len(), "{ends}");
        for (i, row) in rows.iter().enumerate() {
            let info = expected.point_info(i).unwrap();
            assert_eq!(row[1].parse::<usize>().unwrap(), info.segment, "{ends} row {i}");
            assert_eq!(row[2].parse::<f32>().unwrap(), info.u, "{ends} row {i}");
            assert_eq!(row[3].parse::<f32>().unwrap(), expected.point(i).unwrap()[0], "{ends} row {i}");
        }
        for chunk in ["16777216", "300"] {
            let o = run(&[&args[..], &["--to", "json", "--tangents", "--chunk-bytes", chunk]].concat(), &csv);
            assert!(o.status.success(), "{}", stderr(&o));
            let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            for (c, curve) in json.as_array().unwrap().iter().enumerate() {
                let (segments, us): (Vec<usize>, Vec<f32>) = expected.curve_points(c).map(|(s, u, _)| (s, u)).unzip();
                let got_s: Vec<usize> =
                    curve["segment"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
                let got_u: Vec<f32> =
                    curve["u"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
                assert_eq!(curve["tangents"].as_array().unwrap().len(), us.len());
                assert_eq!((got_s, got_u), (segments, us), "{ends}: JSON curve {c}, chunks of {chunk} bytes");
            }
        }
        let dir = scratch("spacing-npz");
        let path = dir.join("out.npz");
        let o = run(&[&args[..], &["--chunk-bytes", "300", "-o", path.to_str().unwrap()]].concat(), &csv);
        assert!(o.status.success(), "{}", stderr(&o));
        let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut array = |name: &str| {
            let mut bytes = Vec::new();
            std::io::Read::read_to_end(&mut archive.by_name(name).unwrap(), &mut bytes).unwrap();
            let header = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
            bytes[10 + header..].chunks_exact(4).map(|b| [b[0], b[1], b[2], b[3]]).collect::<Vec<_>>()
        };
        let segments: Vec<i32> = array("segment.npy").into_iter().map(i32::from_le_bytes).collect();
        let us: Vec<f32> = array("u.npy").into_iter().map(f32::from_le_bytes).collect();
        let expected_s: Vec<i32> =
            (0..expected.len()).map(|i| expected.point_info(i).unwrap().segment as i32).collect();
        assert_eq!((segments, us), (expected_s, expected.point_u().unwrap().to_vec()), "{ends}: NPZ");
        let _ = std::fs::remove_dir_all(dir);
    }
}

/// `--spacing` on the GPU (and auto): the CPU's rows within f32 noise, whole or cut into pieces
/// (which give the same bytes), and the same refusal of too many points.
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn spacing_runs_on_the_gpu_whole_or_cut() {
    let (csv, _) = tolerance_input(Ends::Closed);
    let args = ["tessellate", "--spacing", "0.05", "--ends", "closed", "--tangents", "-q"];
    let on_cpu = run(&[&args[..], &["--backend", "cpu"]].concat(), &csv);
    let rows = |o: &Output| -> Vec<Vec<f64>> {
        stdout(o).lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
    };
    for backend in ["gpu", "auto"] {
        let whole = run(&[&args[..], &["--backend", backend]].concat(), &csv);
        assert!(whole.status.success(), "{}", stderr(&whole));
        let cut = run(&[&args[..], &["--backend", backend, "--chunk-bytes", "300"]].concat(), &csv);
        assert_eq!(stdout(&cut), stdout(&whole), "--backend {backend}: pieces change nothing");
        let (got, expected) = (rows(&whole), rows(&on_cpu));
        // At most a point per curve apart where f32 rounding differs (README); here none.
        assert!(got.len().abs_diff(expected.len()) <= 3, "--backend {backend}");
        if got.len() == expected.len() {
            for (a, b) in got.iter().zip(&expected) {
                assert_eq!(a[..2], b[..2], "curve and segment");
                assert!(a[2..].iter().zip(&b[2..]).all(|(x, y)| (x - y).abs() <= 1e-4), "{a:?} vs {b:?}");
            }
        }
    }
    let o = run(&["tessellate", "--spacing", "1e-9", "--backend", "gpu"], GOLDEN_CSV);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("needs more than 16777216 points at spacing"), "{}", stderr(&o));
}

#[test]
fn spacing_usage_errors_are_exit_2_and_too_many_points_exit_1() {
    for bad in ["0", "-1", "nan", "inf", "x"] {
        let o = run(&["tessellate", "--spacing", bad], GOLDEN_CSV);
        assert_eq!(o.status.code(), Some(2), "--spacing {bad}: {}", stderr(&o));
    }
    for other in [&["--samples", "4"][..], &["--tolerance", "0.1"]] {
        let o = run(&[&["tessellate", "--spacing", "0.1"][..], other].concat(), GOLDEN_CSV);
        assert_eq!(o.status.code(), Some(2), "{other:?}: {}", stderr(&o));
    }
    let o = run(&["tessellate", "--spacing", "0.5", "--backend", "cpu"], GOLDEN_CSV);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).ends_with("on the CPU\n"), "{}", stderr(&o));
    let o = run(&["tessellate", "--spacing", "1e-9", "--backend", "cpu"], GOLDEN_CSV);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("needs more than 16777216 points at spacing"), "{}", stderr(&o));
}

/// Flag values f32 cannot hold are refused naming the text given and the real limit, not the
/// inf, 0 or subnormal they would round to; mesh's own usage errors show mesh's usage line.
#[test]
fn messages_name_the_values_the_user_gave() {
    let cases: [(&[&str], &str); 8] = [
        (&["mesh", "-o", "x.ply", "--width", "1", "--tolerance", "1e-9"], "give at least 1e-6"),
        (&["render", "-o", "x.png", "--miter-limit", "1e300"], "`1e300` is past the largest f32"),
        (&["render", "-o", "x.png", "--tolerance", "1e-7"], "1e-7 pixels is finer than an image shows"),
        (
            &["render", "-o", "x.png", "--view=-1e308,-1e308,1e308,1e308"],
            "must be finite (below 1.7976931348623157e308)",
        ),
        (&["mesh", "-o", "x.glb", "--radius", "1e-40"], "`1e-40` is below the smallest normal f32"),
        (&["tessellate", "--tolerance", "1e-300"], "`1e-300` is below the smallest normal f32"),
        (&["tessellate", "--spacing", "1e300"], "`1e300` is past the largest f32"),
        (&["mesh", "-o", "o"], "Usage: cardinal-tess mesh "),
    ];
    for (args, message) in cases {
        let o = run(args, GOLDEN_CSV);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains(" inf ") && !stderr(&o).contains("x1 must exceed x0"), "{args:?}: {}", stderr(&o));
    }
    let o = run(&["mesh", "-o", "x.glb", "--radius", "1", "--tolerance", "1e-9"], GOLDEN_CSV);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("Usage: cardinal-tess mesh "), "{}", stderr(&o));
}
