//! `tessellate` on GeoJSON and GeoJSON Text Sequences: every geometry type, members kept as
//! they came, rings closed again, f64 precision wherever the data lies, streaming, and errors
//! naming the feature.

use serde_json::Value;

use crate::common::{gpu, run_binary, scratch};

/// A FeatureCollection of every geometry type, with ids, properties, foreign members and 3D.
const COLLECTION: &str = r#"{"type":"FeatureCollection","name":"roads","features":[
{"type":"Feature","id":"r1","properties":{"name":"A","z":1.50},"geometry":{"type":"LineString","coordinates":[[100.0,0.0],[101.0,1.0],[102.0,0.5]]}},
{"type":"Feature","properties":null,"geometry":{"type":"Polygon","coordinates":[[[0,0],[4,0],[4,4],[0,4],[0,0]],[[1,1],[1,2],[2,2],[2,1],[1,1]]]},"foreign":{"x":[1,2]}},
{"type":"Feature","id":3,"properties":{},"geometry":{"type":"MultiLineString","coordinates":[[[0,0],[1,1],[2,0]],[[5,5],[6,5]]]}},
{"type":"Feature","id":4,"properties":{},"geometry":{"type":"MultiPolygon","coordinates":[[[[0,0],[1,0],[0,1],[0,0]]],[[[5,5],[7,5],[7,7],[5,5]]]]}},
{"type":"Feature","id":5,"properties":{"deep":{"a":[1,{"b":null}]}},"geometry":{"type":"GeometryCollection","geometries":[{"type":"LineString","coordinates":[[0,0,1],[1,1,2],[2,0,3]]},{"type":"Point","coordinates":[1,2]},{"type":"MultiPoint","coordinates":[[1,2],[3,4]]}]}},
{"type":"Feature","id":6,"properties":{},"geometry":null}
],"bbox":[0,0,7,7]}"#;

fn run(args: &[&str], stdin: &str) -> std::process::Output {
    run_binary(&[&["tessellate"][..], args].concat(), stdin.as_bytes())
}

fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// Every line's positions in a geometry, in order (rings with their closing position).
fn lines(geometry: &Value) -> Vec<Vec<Vec<f64>>> {
    let positions = |v: &Value| -> Vec<Vec<f64>> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|p| p.as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect())
            .collect()
    };
    match geometry["type"].as_str() {
        Some("LineString") => vec![positions(&geometry["coordinates"])],
        Some("MultiLineString" | "Polygon") => {
            geometry["coordinates"].as_array().unwrap().iter().map(positions).collect()
        }
        Some("MultiPolygon") => geometry["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|p| p.as_array().unwrap().iter().map(positions))
            .collect(),
        Some("GeometryCollection") => geometry["geometries"].as_array().unwrap().iter().flat_map(lines).collect(),
        _ => Vec::new(),
    }
}

/// Everything but the lines' positions, which must be the same: the feature with them removed.
fn without_lines(mut v: Value) -> Value {
    fn strip(g: &mut Value) {
        match g["type"].as_str() {
            Some("LineString" | "MultiLineString" | "Polygon" | "MultiPolygon") => g["coordinates"] = Value::Null,
            Some("GeometryCollection") => g["geometries"].as_array_mut().unwrap().iter_mut().for_each(strip),
            _ => {}
        }
    }
    if v["type"] == "Feature" {
        strip(&mut v["geometry"]);
    } else {
        strip(&mut v);
    }
    v
}

#[test]
fn every_geometry_keeps_its_members_and_samples_1_gives_the_input_back() {
    let input: Value = serde_json::from_str(COLLECTION).unwrap();
    let text = ok(&run(&["--from", "geojson", "--samples", "1", "--backend", "cpu", "-q"], COLLECTION));
    let output: Value = serde_json::from_str(&text).unwrap();
    // The collection's own members, in order, and every feature's non-geometry members as text.
    assert!(text.starts_with(r#"{"type":"FeatureCollection","name":"roads","features":["#), "{text}");
    assert!(text.trim_end().ends_with(r#"],"bbox":[0,0,7,7]}"#));
    assert!(text.contains(r#""properties":{"name":"A","z":1.50}"#), "properties as they came: {text}");
    assert!(text.contains(r#""foreign":{"x":[1,2]}"#));
    assert!(text.contains(r#"{"type":"Point","coordinates":[1,2]}"#));
    let (inputs, outputs) = (input["features"].as_array().unwrap(), output["features"].as_array().unwrap());
    assert_eq!(inputs.len(), outputs.len());
    for (a, b) in inputs.iter().zip(outputs) {
        assert_eq!(without_lines(a.clone()), without_lines(b.clone()));
        // One sample a segment: the input positions exactly (rings closed again).
        assert_eq!(lines(&a["geometry"]), lines(&b["geometry"]), "{a}");
    }
}

#[test]
fn lines_are_smoothed_and_rings_stay_closed_rings() {
    let text = ok(&run(&["--from", "geojson", "--samples", "8", "--backend", "cpu", "-q"], COLLECTION));
    let output: Value = serde_json::from_str(&text).unwrap();
    let input: Value = serde_json::from_str(COLLECTION).unwrap();
    for (a, b) in input["features"].as_array().unwrap().iter().zip(output["features"].as_array().unwrap()) {
        let geometry = &a["geometry"];
        let rings = matches!(geometry["type"].as_str(), Some("Polygon" | "MultiPolygon"));
        for (before, after) in lines(geometry).iter().zip(lines(&b["geometry"])) {
            let segments = before.len() - 1; // a ring's closing repeat, or an open line's last
            assert_eq!(after.len(), 8 * segments + 1, "{geometry}");
            // Every input position is an output position (u = 0), 8 apart; dims kept.
            for (i, p) in before.iter().enumerate() {
                assert_eq!(&after[8 * i], p);
            }
            if rings {
                assert_eq!(after.first(), after.last(), "a ring closes");
            }
        }
    }
}

/// The cardinal segment through p1 and p2 at u (tension 1/2), in f64.
fn catmull_rom(p: [&[f64]; 4], u: f64) -> Vec<f64> {
    let (u2, u3) = (u * u, u * u * u);
    let (h00, h10, h01, h11) = (2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u, -2.0 * u3 + 3.0 * u2, u3 - u2);
    (0..p[0].len())
        .map(|c| {
            let (m1, m2) = (0.5 * (p[2][c] - p[0][c]), 0.5 * (p[3][c] - p[1][c]));
            h00 * p[1][c] + h10 * m1 + h01 * p[2][c] + h11 * m2
        })
        .collect()
}

/// A line near longitude 100, latitude 40 whose extent (2e-4 degrees) is far below f32's step
/// there (7.6e-6): its new vertices are within 1e-6 of its extent of the f64 curve.
fn check_precision(backend: &str) {
    let points =
        [[100.0000001, 40.0000002], [100.0000501, 40.0000902], [100.0001301, 40.0000402], [100.0002001, 40.0001202]];
    let input = format!(r#"{{"type":"LineString","coordinates":{}}}"#, serde_json::to_string(&points).unwrap());
    let out: Value =
        serde_json::from_str(&ok(&run(&["--from", "geojson", "--samples", "10", "--backend", backend, "-q"], &input)))
            .unwrap();
    let got = &lines(&out)[0];
    let p: Vec<&[f64]> = points.iter().map(|p| &p[..]).collect();
    let reflect = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(a, b)| 2.0 * a - b).collect() };
    let (before, after) = (reflect(p[0], p[1]), reflect(p[3], p[2]));
    let window: Vec<&[f64]> = [&before[..]].into_iter().chain(p.iter().copied()).chain([&after[..]]).collect();
    let extent = 2e-4;
    assert_eq!(got.len(), 31);
    for (k, q) in got.iter().enumerate() {
        let (s, j) = ((k / 10).min(2), if k == 30 { 10 } else { k % 10 });
        let want = catmull_rom([window[s], window[s + 1], window[s + 2], window[s + 3]], j as f64 / 10.0);
        let error = q.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(error <= 1e-6 * extent, "{backend}: point {k} {q:?} is {error:e} from {want:?}");
        if j == 0 || k == 30 {
            assert_eq!(q, &points[s + usize::from(k == 30)], "{backend}: an input vertex comes out exactly");
        }
    }
}

#[test]
fn positions_keep_f64_precision_far_from_the_origin_on_the_cpu() {
    check_precision("cpu");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn positions_keep_f64_precision_far_from_the_origin_on_the_gpu() {
    let _gpu = gpu();
    check_precision("gpu");
}

#[test]
fn sequences_stream_in_and_out_and_small_chunks_change_nothing() {
    let features: Vec<String> = (0..300)
        .map(|i| {
            let (x, y) = (i as f64 * 0.37, (i % 7) as f64);
            format!(
                r#"{{"type":"Feature","id":{i},"properties":{{"i":{i}}},"geometry":{{"type":"LineString","coordinates":[[{x},{y}],[{},{}],[{},{y}]]}}}}"#,
                x + 1.0,
                y + 2.0,
                x + 3.0
            )
        })
        .collect();
    let sequence = features.iter().map(|f| format!("\x1e{f}\n")).collect::<String>();
    let collection = format!(r#"{{"type":"FeatureCollection","features":[{}]}}"#, features.join(","));
    let args = ["--samples", "4", "--backend", "cpu", "-q"];
    let whole = ok(&run(&[&args[..], &["--from", "geojson"]].concat(), &collection));
    let cut = ok(&run(&[&args[..], &["--from", "geojson", "--chunk-bytes", "100"]].concat(), &collection));
    assert_eq!(whole, cut, "chunks of a few features write the same");
    let lines_out = ok(&run(&[&args[..], &["--from", "geojsonseq"]].concat(), &sequence));
    assert_eq!(lines_out.lines().count(), 300, "a feature per line");
    let as_sequence = ok(&run(&[&args[..], &["--from", "geojson", "--to", "geojsonseq"]].concat(), &collection));
    assert_eq!(lines_out, as_sequence);
    let features_out: Value = serde_json::from_str(&whole).unwrap();
    for (line, feature) in lines_out.lines().zip(features_out["features"].as_array().unwrap()) {
        assert_eq!(&serde_json::from_str::<Value>(line).unwrap(), feature);
    }
    // A sequence file named .geojsons gets RFC 8142's RS before each text.
    let dir = scratch("geojson-seq");
    let path = dir.join("o.geojsons");
    ok(&run(&[&args[..], &["--from", "geojsonseq", "-o", path.to_str().unwrap()]].concat(), &sequence));
    let written = std::fs::read_to_string(&path).unwrap();
    assert!(written.lines().all(|l| l.starts_with('\x1e')));
    assert_eq!(written.replace('\x1e', ""), lines_out);
}

#[test]
fn precision_rounds_coordinates() {
    let input = r#"{"type":"LineString","coordinates":[[0.123456,1],[1.5,2.25],[3,0]]}"#;
    let text = ok(&run(&["--from", "geojson", "--samples", "3", "--precision", "2", "--backend", "cpu", "-q"], input));
    let out: Value = serde_json::from_str(&text).unwrap();
    for p in lines(&out).concat() {
        for v in p {
            assert_eq!((v * 100.0).round() / 100.0, v, "{v} has at most 2 decimals");
        }
    }
}

#[test]
fn bad_input_names_the_feature_and_writes_nothing() {
    let dir = scratch("geojson-bad");
    let out = dir.join("o.geojson");
    let feature = |id: &str, geometry: &str| {
        format!(
            r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","id":0,"properties":{{}},"geometry":{{"type":"Point","coordinates":[0,0]}}}},{{"type":"Feature"{id},"properties":{{}},"geometry":{geometry}}}]}}"#
        )
    };
    let cases = [
        (
            feature(r#","id":"x7""#, r#"{"type":"Polygon","coordinates":[[[0,0],[1,1],[0,0],[0,0]]]}"#),
            vec!["feature 1", "x7", "3 distinct"],
        ),
        (feature("", r#"{"type":"Circle","coordinates":[0,0]}"#), vec!["feature 1", "unknown geometry type `Circle`"]),
        (feature("", r#"{"type":"LineString","coordinates":[[0,0],[1,1e31]]}"#), vec!["feature 1", "1e31", "outside"]),
        (feature("", r#"{"type":"LineString","coordinates":[[0,0,0,0],[1,1,1,1]]}"#), vec!["feature 1", "4 numbers"]),
        (
            feature("", r#"{"type":"LineString","coordinates":[[0,0],[1,1,1]]}"#),
            vec!["feature 1", "position 1 has 3 numbers"],
        ),
        (feature("", r#"{"type":"LineString"}"#), vec!["feature 1", "no `coordinates`"]),
        (r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"#.to_string(), vec!["EOF"]),
        ("[1,2]".to_string(), vec!["GeoJSON object"]),
        ("".to_string(), vec!["stdin is empty: expected a GeoJSON object"]),
    ];
    for (input, words) in cases {
        let o = run(&["--from", "geojson", "-o", out.to_str().unwrap(), "--backend", "cpu", "-q"], &input);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{input}: {err}");
        for w in words {
            assert!(err.contains(w), "{input}: `{w}` not in: {err}");
        }
        assert!(!out.exists(), "nothing half-written");
    }
    // --keep-degenerate passes the degenerate ring through as it came.
    let input = feature("", r#"{"type":"Polygon","coordinates":[[[0,0],[1,1],[0,0],[0,0]]]}"#);
    let text = ok(&run(&["--from", "geojson", "--keep-degenerate", "--backend", "cpu", "-q"], &input));
    let out: Value = serde_json::from_str(&text).unwrap();
    let unchanged = vec![vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![0.0, 0.0], vec![0.0, 0.0]]];
    assert_eq!(lines(&out["features"][1]["geometry"]), unchanged);
}

#[test]
fn geojson_goes_only_to_geojson_and_flags_that_do_not_fit_are_refused() {
    let line = r#"{"type":"LineString","coordinates":[[0,0],[1,1]]}"#;
    for args in [
        &["--from", "geojson", "--to", "csv"][..],
        &["--to", "geojson"],
        &["--from", "geojson", "--tangents"],
        &["--precision", "3"],
        &["--keep-degenerate"],
    ] {
        let o = run(&[args, &["-q", "--backend", "cpu"]].concat(), line);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn bezier_render_and_mesh_read_geojson_lines_and_rings() {
    let dir = scratch("geojson-commands");
    let input = dir.join("in.geojson");
    std::fs::write(&input, COLLECTION.replace("[[0,0,1],[1,1,2],[2,0,3]]", "[[0,0],[1,1],[2,0]]")).unwrap();
    let input = input.to_str().unwrap();
    // bezier: every line a curve (ids the feature index), rings closed (segments = positions).
    let o = run_binary(&["bezier", input, "-q"], b"");
    let csv = ok(&o);
    let curves: Vec<&str> = csv.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    let count = |id: &str| curves.iter().filter(|&&c| c == id).count();
    // Feature 0: 3 positions, 2 segments; 1: two rings of 4; 2: 2 + 1; 3: rings of 3; 4: 2.
    assert_eq!([count("0"), count("1"), count("2"), count("3"), count("4")], [2, 8, 3, 6, 2], "{csv}");
    let ply = dir.join("o.ply");
    ok(&run_binary(&["mesh", input, "-o", ply.to_str().unwrap(), "--width", "0.1", "-q"], b""));
    assert!(std::fs::metadata(&ply).unwrap().len() > 100);
    // One dimension a file for these commands (tessellate takes both).
    let o = run_binary(&["mesh", "--from", "geojson", "-o", ply.to_str().unwrap(), "-q"], COLLECTION.as_bytes());
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("feature 4 (id 5): line 0 is 3D after 2D lines"), "{err}");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn render_draws_geojson() {
    let _gpu = gpu();
    let dir = scratch("geojson-render");
    let png = dir.join("o.png");
    let input = COLLECTION.replace("[[0,0,1],[1,1,2],[2,0,3]]", "[[0,0],[1,1],[2,0]]");
    ok(&run_binary(
        &["render", "--from", "geojson", "-o", png.to_str().unwrap(), "--size", "64x64", "-q"],
        input.as_bytes(),
    ));
    assert!(std::fs::metadata(&png).unwrap().len() > 100);
}
