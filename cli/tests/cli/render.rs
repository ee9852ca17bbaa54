//! `cardinal-tess render`: the pixel mapping, colours, defaults, streaming of long curves, and
//! bad flags (exit 2) and bad data (exit 1) leaving no output behind.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn tool() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"));
    c.env("NODEVICE_SELECT", "1");
    c
}

/// A fresh folder for one test's files.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cardinal-tess-render-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn render(input: &[u8], args: &[&str]) -> Output {
    let mut child = tool()
        .arg("render")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // A run refused at its flags exits before reading: a broken pipe then is no failure.
    let _ = stdin.write_all(input);
    drop(stdin);
    child.wait_with_output().unwrap()
}

/// Decoded RGBA pixels and the size.
fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(image: &(u32, u32, Vec<u8>), x: u32, y: u32) -> [u8; 4] {
    let i = ((y * image.0 + x) * 4) as usize;
    image.2[i..i + 4].try_into().unwrap()
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "render failed: {}", String::from_utf8_lossy(&o.stderr));
    o
}

/// Only `keep` (if any) is left in `dir`: no temporary file.
fn only(dir: &Path, keep: &[&str]) {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, keep.iter().map(|s| s.to_string()).collect::<Vec<_>>());
}

const LINE: &[u8] = b"curve,x,y\n0,0,5\n0,10,5\n";

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_horizontal_line_lights_exactly_the_rows_the_mapping_says() {
    let _gpu = crate::common::gpu();
    let dir = folder("mapping");
    let out = dir.join("line.png");
    // y = 5 in the view 0..10 of a 20-pixel-high image lands at pixel y (10 - 5) / 10 * 20 = 10:
    // a 2-pixel stroke covers [9, 11), rows 9 and 10, every sample of them.
    let args =
        ["-", "-o", out.to_str().unwrap(), "--view", "0,0,10,10", "--size", "20x20", "--width", "2", "--cap", "butt"];
    ok(render(LINE, &args));
    let image = read_png(&out);
    assert_eq!((image.0, image.1), (20, 20));
    for y in 0..20 {
        for x in 0..20 {
            let want = if y == 9 || y == 10 { [0, 0, 0, 255] } else { [255, 255, 255, 255] };
            assert_eq!(pixel(&image, x, y), want, "pixel ({x}, {y})");
        }
    }
    // Moved up by a quarter of the view: y = 7.5 lands at pixel 5, rows 4 and 5; and a
    // 4-pixel stroke at y = 5 covers rows 8..=11.
    let up = b"curve,x,y\n0,0,7.5\n0,10,7.5\n";
    ok(render(up, &args));
    let image = read_png(&out);
    for y in 0..20 {
        assert_eq!(pixel(&image, 7, y)[0] == 0, y == 4 || y == 5, "row {y}");
    }
    let mut wide = args.to_vec();
    wide[8] = "4";
    ok(render(LINE, &wide));
    let image = read_png(&out);
    for y in 0..20 {
        assert_eq!(pixel(&image, 7, y)[0] == 0, (8..=11).contains(&y), "row {y}");
    }
    // A vertical line at x = 2.5 of a 0..10 view 40 pixels wide lands at pixel x 10.
    let vertical = b"curve,x,y\n0,2.5,0\n0,2.5,10\n";
    let args = ["-", "-o", out.to_str().unwrap(), "--view", "0,0,10,10", "--size", "40x10", "--width", "2"];
    ok(render(vertical, &args));
    let image = read_png(&out);
    for x in 0..40 {
        assert_eq!(pixel(&image, x, 5)[0] == 0, x == 9 || x == 10, "column {x}");
    }
    only(&dir, &["line.png"]);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn colours_background_and_antialiased_edges() {
    let _gpu = crate::common::gpu();
    let dir = folder("colours");
    let out = dir.join("c.png");
    let o = out.to_str().unwrap();
    // Half a pixel off the grid: the edge rows are half covered, 2 of 4 samples.
    let line = b"curve,x,y\n0,0,5.25\n0,10,5.25\n";
    let args = ["-", "-o", o, "--view", "0,0,10,10", "--size", "20x20", "--color", "#1f77b4", "--background", "#fe0"];
    ok(render(line, &args));
    let image = read_png(&out);
    assert_eq!(pixel(&image, 5, 0), [0xff, 0xee, 0x00, 0xff]);
    // Centre at pixel y 9.5: [8.5, 10.5) covers row 9 whole, rows 8 and 10 by half.
    assert_eq!(pixel(&image, 5, 9), [0x1f, 0x77, 0xb4, 0xff]);
    for y in [8, 10] {
        let p = pixel(&image, 5, y);
        let mix = |a: u8, b: u8| (u16::from(a) + u16::from(b)) / 2;
        for c in 0..3 {
            let want = mix([0x1f, 0x77, 0xb4][c], [0xff, 0xee, 0x00][c]);
            assert!((i32::from(p[c]) - i32::from(want as u8)).abs() <= 2, "row {y} channel {c}: {p:?}");
        }
    }
}

/// Translucent colours blend source-over onto the background, edges too; the strokes are one
/// shape painted once, so overlaps (a crossing, the inside of a bend) do not darken; a
/// transparent background stays transparent where nothing is drawn. `#ff000080` used to be
/// written as (255, 0, 0, 128), and `#00000000` cut holes.
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn translucent_colours_blend_once_over_the_background() {
    let _gpu = crate::common::gpu();
    let dir = folder("blend");
    let out = dir.join("b.png");
    let o = out.to_str().unwrap();
    let near = |got: [u8; 4], want: [u8; 4], at: &str| {
        assert!(
            got.iter().zip(want).all(|(&g, w)| (i32::from(g) - i32::from(w)).abs() <= 1),
            "{at}: {got:?} vs {want:?}"
        );
    };
    // A horizontal line and a vertical one crossing at (5, 5), 4 pixels wide, on 20x20.
    let cross = b"curve,x,y\n0,0,5\n0,10,5\n1,5,0\n1,5,10\n";
    let view = ["--view", "0,0,10,10", "--size", "20x20", "--width", "4", "--cap", "butt"];
    ok(render(cross, &[&["-", "-o", o, "--color", "#ff000080"][..], &view].concat()));
    let image = read_png(&out);
    near(pixel(&image, 0, 0), [255, 255, 255, 255], "background");
    near(pixel(&image, 2, 10), [255, 127, 127, 255], "the line");
    near(pixel(&image, 10, 10), [255, 127, 127, 255], "the crossing, painted once");
    // Half-covered edge rows: half the blend.
    let line = b"curve,x,y\n0,0,5.25\n0,10,5.25\n";
    ok(render(line, &["-", "-o", o, "--view", "0,0,10,10", "--size", "20x20", "--color", "#ff000080"]));
    let image = read_png(&out);
    near(pixel(&image, 5, 9), [255, 127, 127, 255], "the covered row");
    near(pixel(&image, 5, 8), [255, 191, 191, 255], "a half-covered row");
    // A transparent background: nothing drawn stays (0, 0, 0, 0), the stroke keeps its colour.
    ok(render(cross, &[&["-", "-o", o, "--color", "#ff000080", "--background", "#00000000"][..], &view].concat()));
    let image = read_png(&out);
    near(pixel(&image, 0, 0), [0, 0, 0, 0], "transparent background");
    near(pixel(&image, 10, 10), [255, 0, 0, 128], "the crossing over nothing");
    // A transparent stroke draws nothing: no holes.
    ok(render(cross, &[&["-", "-o", o, "--color", "#00000000"][..], &view].concat()));
    let image = read_png(&out);
    near(pixel(&image, 10, 10), [255, 255, 255, 255], "a transparent stroke");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_default_view_holds_every_curve_with_a_margin_at_1024_wide() {
    let _gpu = crate::common::gpu();
    let dir = folder("default");
    let (input, out) = (dir.join("in.csv"), dir.join("out.png"));
    // Bounds 0..20 x 0..5 (the peak's tangent is level), a margin of 5% of 20 around: the
    // view is 22 x 7, so the image 1024 x round(1024 * 7 / 22) = 326.
    std::fs::write(&input, "curve,x,y\n0,0,0\n0,10,5\n0,20,0\n").unwrap();
    ok(tool().args(["render", input.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "4"]).output().unwrap());
    let image = read_png(&out);
    assert_eq!((image.0, image.1), (1024, 326));
    let dark = |x: u32, y: u32| pixel(&image, x, y)[0] < 128;
    let border = (0..image.0).any(|x| dark(x, 0) || dark(x, image.1 - 1))
        || (0..image.1).any(|y| dark(0, y) || dark(image.0 - 1, y));
    assert!(!border, "the stroke reaches the image's border");
    let lit = image.2.chunks_exact(4).filter(|p| p[0] < 128).count();
    assert!(lit > 1000, "{lit} pixels lit");
    // The same from stdin (spooled for its two readings).
    let o2 = dir.join("stdin.png");
    ok(render(&std::fs::read(&input).unwrap(), &["-o", o2.to_str().unwrap(), "--width", "4"]));
    assert_eq!(read_png(&o2), image);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_long_curve_streams_in_pieces_without_gaps_at_the_cuts() {
    let _gpu = crate::common::gpu();
    let dir = folder("long");
    let out = dir.join("long.png");
    // 400k collinear points on y = 5: cut into several chunks; every column of rows 9 and 10
    // must still be lit, and nothing else (square caps at the cuts would show at the ends).
    let n = 400_000;
    let mut csv = String::from("curve,x,y\n");
    for i in 0..n {
        csv.push_str(&format!("0,{},5\n", 10.0 * i as f64 / (n - 1) as f64));
    }
    let args = [
        "-",
        "-o",
        out.to_str().unwrap(),
        "--view",
        "-1,0,11,10",
        "--size",
        "24x20",
        "--cap",
        "square",
        "--tension",
        "0",
    ];
    ok(render(csv.as_bytes(), &args));
    let image = read_png(&out);
    for y in 0..20 {
        for x in 0..24 {
            // x from 0 to 10 is pixel 2 to 22; square caps add a pixel either side.
            let want = (y == 9 || y == 10) && (1..23).contains(&x);
            assert_eq!(pixel(&image, x, y)[0] == 0, want, "pixel ({x}, {y}): {:?}", pixel(&image, x, y));
        }
    }
}

#[test]
fn bad_flags_exit_2_and_leave_nothing() {
    let dir = folder("flags");
    let out = dir.join("out.png");
    let o = out.to_str().unwrap();
    for flags in [
        &["--width", "0"][..],
        &["--width", "nan"],
        &["--width", "-1"],
        &["--tolerance", "0"],
        &["--miter-limit", "0.5"],
        &["--view", "1,0,0,1"],
        &["--view", "0,0,1"],
        &["--view", "0,1,1,1"],
        &["--size", "0x10"],
        &["--size", "100000x10"],
        &["--size", "16384x16384"],
        &["--size", "ten"],
        &["--color", "red"],
        &["--color", "#12345"],
        &["--background", "#gggggg"],
        &["--join", "sharp"],
        &["--cap", "pointy"],
    ] {
        let o = render(LINE, &[&["-", "-o", o][..], flags].concat());
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {}", String::from_utf8_lossy(&o.stderr));
        only(&dir, &[]);
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn bad_data_exits_1_and_leaves_no_png() {
    let _gpu = crate::common::gpu();
    let dir = folder("data");
    let out = dir.join("out.png");
    let o = out.to_str().unwrap();
    for (input, says) in [
        (&b"curve,x,y,z\n0,0,0,0\n0,1,1,1\n"[..], "2D"),
        (b"curve,x,y\n0,0,0\n0,nan,1\n", "curve"),
        (b"curve,x,y\n0,0,0\n0,zz,1\n", "line 3"),
        (b"curve,x,y\n0,0,0\n", "point"),
    ] {
        for view in [None, Some("0,0,1,1")] {
            let mut args = vec!["-", "-o", o];
            if let Some(v) = view {
                args.extend(["--view", v]);
            }
            let result = render(input, &args);
            let stderr = String::from_utf8_lossy(&result.stderr);
            assert_eq!(result.status.code(), Some(1), "{stderr}");
            assert!(stderr.contains(says) && stderr.lines().count() == 1, "{says}: {stderr}");
            only(&dir, &[]);
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_large_image_is_drawn_in_bands_without_seams() {
    let _gpu = crate::common::gpu();
    let dir = folder("bands");
    let out = dir.join("bands.png");
    // 16384 x 300 pixels, one data unit a pixel: bands of 256 rows (2^22 pixels), so the input
    // (stdin, spooled) is read twice. The horizontal line at y = 44 lands at pixel row 256, its
    // 2-pixel stroke on rows 255 and 256, one either side of the bands' edge; the vertical line
    // at x = 101 covers columns 100 and 101 through both bands.
    let lines = b"curve,x,y\n0,0,44\n0,16384,44\n1,101,-10\n1,101,310\n";
    let args = [
        "-",
        "-o",
        out.to_str().unwrap(),
        "--view",
        "0,0,16384,300",
        "--size",
        "16384x300",
        "--width",
        "2",
        "--cap",
        "butt",
    ];
    ok(render(lines, &args));
    let image = read_png(&out);
    assert_eq!((image.0, image.1), (16384, 300));
    for y in 0..300 {
        assert_eq!(pixel(&image, 5000, y)[0] == 0, y == 255 || y == 256, "row {y}");
        for x in [99, 100, 101, 102] {
            let dark = x == 100 || x == 101 || y == 255 || y == 256;
            assert_eq!(pixel(&image, x, y)[0] == 0, dark, "pixel ({x}, {y})");
        }
    }
    only(&dir, &["bands.png"]);
}
