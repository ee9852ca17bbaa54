//! The one SVG writer through the real binary: tessellate, bezier and the demo all draw y up,
//! with width, height and a background; no `-0`, no non-finite number, 2D only; and bezier's
//! --to, --quiet and --backend.

use std::process::Output;

use crate::common::{run_binary, scratch};

const GOLDEN_CSV: &str = "curve,x,y\n0,0,1\n0,1,3\n0,2,1\n0,3,3\n";

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), String::from_utf8_lossy(&o.stderr));
    o
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The value of the first `name="..."` attribute in `svg`.
fn attribute<'a>(svg: &'a str, name: &str) -> &'a str {
    let start = svg.find(&format!(" {name}=\"")).unwrap_or_else(|| panic!("no {name} in {svg}")) + name.len() + 3;
    &svg[start..start + svg[start..].find('"').unwrap()]
}

/// Every picture opens the same way: size, viewBox, background, then the y-up group.
fn assert_picture(svg: &str) {
    let lines: Vec<&str> = svg.lines().collect();
    assert!(lines[0].starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\""), "{}", lines[0]);
    for name in ["width", "height"] {
        let px: f64 = attribute(lines[0], name).parse().unwrap();
        assert!((1.0..=1000.0).contains(&px), "{name} {px}");
    }
    assert!(lines[1].starts_with("<rect ") && lines[1].contains("fill=\"white\""), "{}", lines[1]);
    assert!(lines[2].starts_with("<g transform=\"scale(1 -1)\""), "{}", lines[2]);
    assert_eq!(lines.last(), Some(&"</svg>"));
    let numbers = svg.split(|c: char| !(c.is_ascii_digit() || c == '-' || c == '.')).filter(|t| !t.is_empty());
    for number in numbers {
        assert!(number != "-0" && !number.starts_with("-0,"), "no -0: {number}");
    }
    assert!(!svg.contains("inf") && !svg.contains("NaN"));
}

#[test]
fn tessellate_and_bezier_draw_the_same_data_the_same_way_up() {
    let polyline = text(
        &ok(run_binary(
            &["tessellate", "--to", "svg", "--samples", "1", "--backend", "cpu", "-q"],
            GOLDEN_CSV.as_bytes(),
        ))
        .stdout,
    );
    let path = text(&ok(run_binary(&["bezier", "--to", "svg", "-q"], GOLDEN_CSV.as_bytes())).stdout);
    assert_picture(&polyline);
    assert_picture(&path);
    // S = 1 gives the control points; the path starts at the first and ends at the last, in the
    // same data coordinates, and both viewBoxes fit the same points the same way.
    assert!(polyline.contains(r#"<polyline points="0,1 1,3 2,1 3,3"/>"#), "{polyline}");
    assert!(attribute(&path, "d").starts_with("M0,1C") && attribute(&path, "d").ends_with(",3,3"), "{path}");
    assert_eq!(attribute(&polyline, "viewBox"), attribute(&path, "viewBox"));
    let view: Vec<f64> = attribute(&path, "viewBox").split(' ').map(|v| v.parse().unwrap()).collect();
    // y up: the top of the view is -(max y + margin), above the highest point y = 3.
    assert!(view[1] < -3.0 && view[1] + view[3] > -1.0, "{view:?}");
}

#[test]
fn a_zero_is_never_written_as_minus_zero() {
    let input = "curve,x,y\n0,-0,0\n0,1,0\n0,2,-0\n";
    for args in [&["tessellate", "--to", "svg", "--backend", "cpu", "-q"][..], &["bezier", "--to", "svg", "-q"]] {
        let svg = text(&ok(run_binary(args, input.as_bytes())).stdout);
        assert_picture(&svg);
        assert!(!svg.contains("-0,") && !svg.contains(",-0 ") && !svg.contains(",-0\""), "{args:?}: {svg}");
    }
}

#[test]
fn a_curve_near_the_f32_limit_is_an_error_not_inf_in_the_picture() {
    let dir = scratch("svg-inf");
    let input = format!("curve,x,y\n0,0,0\n0,{},0\n0,{},0\n", f32::MAX, -f32::MAX);
    for (command, name) in [("tessellate", "t.svg"), ("bezier", "b.svg")] {
        let out = dir.join(name);
        let o = run_binary(&[command, "-o", out.to_str().unwrap(), "--backend", "cpu"], input.as_bytes());
        let message = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{command}: {message}");
        assert!(message.contains("is outside the accepted range ±1e30"), "{command}: {message}");
        assert_eq!(message.trim().lines().count(), 1, "{message}");
        assert!(!out.exists(), "{command}: no picture");
    }
}

#[test]
fn svg_refuses_3d_and_4d_alike_in_tessellate_and_bezier() {
    for (input, dims) in [("curve,x,y,z\n0,0,0,0\n0,1,1,1\n", "3D"), ("curve,x,y,z,w\n0,0,0,0,0\n0,1,1,1,1\n", "4D")] {
        for command in ["tessellate", "bezier"] {
            let o = run_binary(&[command, "--to", "svg", "--backend", "cpu"], input.as_bytes());
            let message = text(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "{command} {dims}: {message}");
            assert!(message.contains(&format!("SVG draws 2D curves, but the input is {dims}")), "{message}");
            assert!(o.stdout.is_empty(), "{command} {dims}: nothing on stdout");
        }
    }
}

#[test]
fn the_demo_picture_is_drawn_the_same_way() {
    let dir = scratch("svg-demo");
    let out = dir.join("demo.svg");
    ok(run_binary(&["demo", "-o", out.to_str().unwrap()], b""));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_picture(&svg);
    assert!(svg.contains(r#"transform="scale(1 -1)" fill="black""#), "labels are upright text");
}

#[test]
fn bezier_has_to_quiet_and_backend_like_tessellate() {
    let golden = GOLDEN_CSV.as_bytes();
    let csv = ok(run_binary(&["bezier", "--to", "csv"], golden));
    assert!(text(&csv.stdout).starts_with("curve,segment,x0,y0,x1,y1,x2,y2,x3,y3\n"));
    assert_eq!(text(&csv.stderr).trim(), "cardinal-tess: 1 curve -> 3 segments as cubic Béziers on the CPU");
    for backend in ["auto", "cpu"] {
        let o = ok(run_binary(&["bezier", "-q", "--backend", backend], golden));
        assert!(o.stderr.is_empty(), "{}", text(&o.stderr));
        assert_eq!(o.stdout, csv.stdout, "--backend {backend} is the same CPU path");
    }
    let gpu = run_binary(&["bezier", "--backend", "gpu"], golden);
    assert_eq!(gpu.status.code(), Some(2));
    assert!(text(&gpu.stderr).contains("bezier runs on the CPU only"), "{}", text(&gpu.stderr));
    for args in [&["bezier", "--to", "json"][..], &["bezier", "-o", "out.npz"], &["bezier", "--to", "npz"]] {
        let o = run_binary(args, golden);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        let message = text(&o.stderr);
        assert!(message.contains("csv or svg") || message.contains(".csv or .svg"), "{args:?}: {message}");
    }
    // --to beats the extension.
    let dir = scratch("bezier-to");
    let out = dir.join("picture.txt");
    ok(run_binary(&["bezier", "-o", out.to_str().unwrap(), "--to", "svg", "-q"], golden));
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("<svg "));
}
