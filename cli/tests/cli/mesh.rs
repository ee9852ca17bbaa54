//! `cardinal-tess mesh`: the .glb, .ply and .obj byte layouts read back here and compared with
//! the library's mesh, streaming (curves cut into pieces, many parts), limits and exit codes.

use std::path::Path;

use crate::common::{files_in, run_binary, scratch};

#[allow(dead_code)]
#[path = "../../../tests/common/tube.rs"]
mod tube_checks;
use tube_checks::triangle_bits;

use cardinal_tess::tube::{self, TubeCap, TubeMesh, TubeOptions};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions};
use serde_json::Value;

/// Two 3D curves as CSV, and the same as a batch.
fn input(ends: Ends, points_per_curve: usize) -> (String, CurveBatch) {
    let mut csv = String::from("curve,x,y,z\n");
    let mut curves = Vec::new();
    for c in 0..2 {
        let pts: Vec<glam::Vec3> = (0..points_per_curve)
            .map(|i| {
                let a = i as f32 * 0.7 + c as f32;
                glam::Vec3::new(3.0 * a.cos() + 0.05 * i as f32, 3.0 * a.sin(), 0.4 * a + 5.0 * c as f32)
            })
            .collect();
        for p in &pts {
            csv += &format!("{c},{},{},{}\n", p.x, p.y, p.z);
        }
        curves.push(pts);
    }
    (csv, CurveBatch::from_curves(curves, ends).unwrap())
}

fn library_mesh(batch: &CurveBatch, tube: TubeOptions) -> TubeMesh {
    tube::tessellate(batch, &TessellateOptions::DEFAULT.with_samples(16), &tube).unwrap()
}

fn run_ok(args: &[&str], stdin: &str) -> String {
    let o = run_binary(args, stdin.as_bytes());
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{args:?}: {err}");
    err
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}
fn f32s(b: &[u8]) -> Vec<f32> {
    b.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
}

/// A .glb read back: its JSON, and per primitive the mesh its accessors hold.
fn read_glb(path: &Path) -> (Value, Vec<TubeMesh>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[0..4], b"glTF");
    assert_eq!(u32_at(&b, 4), 2, "version");
    assert_eq!(u32_at(&b, 8) as usize, b.len(), "the header's length is the file's");
    let json_len = u32_at(&b, 12) as usize;
    assert_eq!(json_len % 4, 0, "the JSON chunk is padded to 4 bytes");
    assert_eq!(&b[16..20], b"JSON");
    let json: Value = serde_json::from_slice(&b[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    if bin_at == b.len() {
        assert!(json.get("buffers").is_none());
        return (json, Vec::new());
    }
    let bin_len = u32_at(&b, bin_at) as usize;
    assert_eq!(&b[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_at + 8 + bin_len, b.len(), "the BIN chunk ends the file");
    assert_eq!(json["buffers"][0]["byteLength"].as_u64().unwrap() as usize, bin_len);
    let bin = &b[bin_at + 8..];
    let view = |accessor: &Value| -> &[u8] {
        let v = &json["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
        let (offset, len) = (v["byteOffset"].as_u64().unwrap() as usize, v["byteLength"].as_u64().unwrap() as usize);
        assert!(offset % 4 == 0 && offset + len <= bin.len(), "view in the buffer, aligned");
        &bin[offset..offset + len]
    };
    let mut parts = Vec::new();
    for p in json["meshes"][0]["primitives"].as_array().unwrap() {
        assert_eq!(p["mode"], 4, "triangles");
        let acc = |name: &str| &json["accessors"][p["attributes"][name].as_u64().unwrap() as usize];
        let (pos, nrm, uv) = (acc("POSITION"), acc("NORMAL"), acc("TEXCOORD_0"));
        let idx = &json["accessors"][p["indices"].as_u64().unwrap() as usize];
        assert_eq!((pos["componentType"].as_u64(), pos["type"].as_str()), (Some(5126), Some("VEC3")));
        assert_eq!((uv["componentType"].as_u64(), uv["type"].as_str()), (Some(5126), Some("VEC2")));
        assert_eq!((idx["componentType"].as_u64(), idx["type"].as_str()), (Some(5125), Some("SCALAR")));
        let three = |v: Vec<f32>| v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect::<Vec<_>>();
        let mesh = TubeMesh {
            positions: three(f32s(view(pos))),
            normals: three(f32s(view(nrm))),
            texcoords: f32s(view(uv)).chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
            indices: view(idx).chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect(),
        };
        let count = pos["count"].as_u64().unwrap() as usize;
        assert_eq!(mesh.positions.len(), count);
        assert_eq!(mesh.normals.len(), count);
        assert_eq!(nrm["count"].as_u64(), Some(count as u64));
        assert_eq!(idx["count"].as_u64().unwrap() as usize, mesh.indices.len());
        assert!(mesh.indices.iter().all(|&i| (i as usize) < count), "indices within the primitive");
        // min and max are the positions' own (written as the f32's exact f64 text; serde_json's
        // default parser may miss the last f64 bit, so this compares as f32 and to 1e-15).
        for c in 0..3 {
            let lo = mesh.positions.iter().map(|p| p[c]).fold(f32::INFINITY, f32::min);
            let hi = mesh.positions.iter().map(|p| p[c]).fold(f32::NEG_INFINITY, f32::max);
            for (got, want) in [(&pos["min"][c], lo), (&pos["max"][c], hi)] {
                let got = got.as_f64().unwrap();
                assert_eq!(got as f32, want, "min/max[{c}]");
                assert!((got - f64::from(want)).abs() <= 1e-15 * f64::from(want).abs(), "{got} is not the f32 {want}");
            }
        }
        parts.push(mesh);
    }
    (json, parts)
}

/// Parts joined into one mesh (indices made global).
fn join(parts: &[TubeMesh]) -> TubeMesh {
    let mut all = TubeMesh::new();
    for p in parts {
        let base = all.vertex_count() as u32;
        all.positions.extend(&p.positions);
        all.normals.extend(&p.normals);
        all.texcoords.extend(&p.texcoords);
        all.indices.extend(p.indices.iter().map(|i| i + base));
    }
    all
}

#[test]
fn glb_holds_the_library_mesh_with_exact_min_max() {
    let dir = scratch("mesh-glb");
    let (csv, batch) = input(Ends::Reflect, 12);
    let out = dir.join("t.glb");
    run_ok(&["mesh", "-", "-o", out.to_str().unwrap(), "--radius", "0.3", "--radial", "10", "--caps", "round"], &csv);
    let (json, parts) = read_glb(&out);
    assert_eq!(parts.len(), 1);
    assert_eq!(json["asset"]["version"], "2.0");
    let expected =
        library_mesh(&batch, TubeOptions::DEFAULT.with_radius(0.3).with_radial_segments(10).with_caps(TubeCap::Round));
    assert_eq!(parts[0], expected);
}

#[test]
fn cut_curves_and_many_parts_give_the_same_mesh() {
    let dir = scratch("mesh-parts");
    for ends in [Ends::Reflect, Ends::Closed] {
        let (csv, batch) = input(ends, 200); // pieces hold at least 64 points
        let expected = library_mesh(&batch, TubeOptions::DEFAULT.with_radius(0.2).with_caps(TubeCap::Flat));
        let name = ends.to_string();
        let mesh = |out: &Path, more: &[&str]| {
            let args = ["mesh", "-", "-o", out.to_str().unwrap(), "--ends", &name, "--radius", "0.2", "--caps", "flat"];
            run_ok(&[&args[..], &["--chunk-bytes", "2000"], more].concat(), &csv);
        };
        // Tiny chunks cut every curve into pieces: the pieces' mesh is the whole curves' mesh.
        let (glb, ply) = (dir.join("t.glb"), dir.join("t.ply"));
        mesh(&glb, &[]);
        assert_eq!(read_glb(&glb).1, std::slice::from_ref(&expected), "{ends}: .glb");
        mesh(&ply, &[]);
        assert_eq!(read_ply(&ply), expected, "{ends}: .ply");
        // Small parts cut each curve's mesh too: every part stands alone (read_glb checks its
        // indices), no bigger than about twice its size, and they hold the same triangles.
        mesh(&glb, &["--part-vertices", "1000"]);
        let (_, parts) = read_glb(&glb);
        assert!(parts.len() > 10, "{ends}: {} parts", parts.len());
        assert!(parts.iter().all(|p| p.vertex_count() < 3100), "{ends}: parts stay small");
        let joined = join(&parts);
        assert_eq!(triangle_bits(&joined), triangle_bits(&expected), "{ends}: the parts' triangles");
        mesh(&ply, &["--part-vertices", "1000"]);
        assert_eq!(read_ply(&ply), joined, "{ends}: .ply of the same parts");
    }
}

/// A binary PLY read back, checking the header's counts against the file's size.
fn read_ply(path: &Path) -> TubeMesh {
    let b = std::fs::read(path).unwrap();
    let end = b.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = std::str::from_utf8(&b[..end]).unwrap();
    assert!(header.starts_with("ply\nformat binary_little_endian 1.0\n"));
    let count = |element: &str| -> usize {
        let line = header.lines().find(|l| l.starts_with(&format!("element {element} "))).unwrap();
        line.rsplit(' ').next().unwrap().parse().unwrap()
    };
    let (v, f) = (count("vertex"), count("face"));
    assert_eq!(b.len(), end + 32 * v + 13 * f, "header counts match the body");
    let values = f32s(&b[end..end + 32 * v]);
    let mut mesh = TubeMesh::new();
    for r in values.chunks_exact(8) {
        mesh.positions.push([r[0], r[1], r[2]]);
        mesh.normals.push([r[3], r[4], r[5]]);
        mesh.texcoords.push([r[6], r[7]]);
    }
    for face in b[end + 32 * v..].chunks_exact(13) {
        assert_eq!(face[0], 3);
        mesh.indices.extend((0..3).map(|k| u32_at(face, 1 + 4 * k)));
    }
    mesh
}

#[test]
fn obj_has_every_vertex_and_face() {
    let dir = scratch("mesh-obj");
    let (csv, batch) = input(Ends::Reflect, 8);
    let expected = library_mesh(&batch, TubeOptions::DEFAULT.with_radius(0.25).with_caps(TubeCap::Flat));
    let (obj, ply) = (dir.join("t.obj"), dir.join("t.ply"));
    let mesh = |out: &Path, more: &[&str]| {
        let args = ["mesh", "-", "-o", out.to_str().unwrap(), "--radius", "0.25", "--caps", "flat"];
        run_ok(&[&args[..], more].concat(), &csv);
    };
    // Whole parts: the library's mesh; many parts (each curve's mesh cut too): the PLY's.
    for (more, want) in [(&[][..], None), (&["--part-vertices", "50"][..], Some(&ply))] {
        mesh(&obj, more);
        let want = want.map_or(expected.clone(), |ply| {
            mesh(ply, more);
            read_ply(ply)
        });
        let text = std::fs::read_to_string(&obj).unwrap();
        let lines = |tag: &str| text.lines().filter(|l| l.starts_with(&format!("{tag} "))).collect::<Vec<_>>();
        let v: Vec<[f32; 3]> = lines("v")
            .iter()
            .map(|l| {
                let c: Vec<f32> = l[2..].split(' ').map(|x| x.parse().unwrap()).collect();
                [c[0], c[1], c[2]]
            })
            .collect();
        assert_eq!(v, want.positions, "{more:?}: positions read back exactly");
        assert_eq!(lines("vn").len(), want.vertex_count());
        assert_eq!(lines("vt").len(), want.vertex_count());
        let faces: Vec<u32> = lines("f")
            .iter()
            .flat_map(|l| {
                l[2..].split(' ').map(|c| c.split('/').next().unwrap().parse::<u32>().unwrap() - 1).collect::<Vec<_>>()
            })
            .collect();
        assert_eq!(faces, want.indices, "{more:?}");
    }
    assert_eq!(triangle_bits(&read_ply(&ply)), triangle_bits(&expected), "many parts, the same triangles");
}

#[test]
fn two_d_input_lies_at_z_0_and_tolerance_mode_runs() {
    let dir = scratch("mesh-2d");
    let out = dir.join("t.glb");
    let err = run_ok(
        &["mesh", "-", "-o", out.to_str().unwrap(), "--radius", "0.1", "--tolerance", "0.01"],
        "curve,x,y\n0,0,0\n0,1,1\n0,2,0\n",
    );
    assert!(err.contains("vertices/s"), "{err}");
    let (_, parts) = read_glb(&out);
    assert!(parts[0].positions.iter().all(|p| p[2].abs() <= 0.1 + 1e-6));
}

#[test]
fn empty_input_is_an_empty_scene() {
    let dir = scratch("mesh-empty");
    let out = dir.join("t.glb");
    run_ok(&["mesh", "-", "-o", out.to_str().unwrap()], "curve,x,y,z\n");
    let (json, parts) = read_glb(&out);
    assert!(parts.is_empty());
    assert!(json.get("meshes").is_none());
}

#[test]
fn bad_flags_exit_2_and_bad_data_exit_1_leaving_no_file() {
    let dir = scratch("mesh-errors");
    let (csv, _) = input(Ends::Reflect, 6);
    let out = dir.join("t.glb");
    let o = out.to_str().unwrap();
    for flags in [
        &["--radius", "0"][..],
        &["--radius", "nan"],
        &["--radial", "2"],
        &["--tolerance", "0"],
        &["--tolerance", "1e-9"],
        &["--caps", "pointy"],
        &["--radial", "8", "--tolerance", "0.1"],
        // Flat strokes: the width, and the tube's flags beside it.
        &["--width", "0"],
        &["--width=-1"],
        &["--width", "inf"],
        &["--width", "nan"],
        &["--width", "1", "--radius", "2"],
        &["--width", "1", "--radial", "12"],
        &["--width", "1", "--caps", "round"],
        &["--width", "1", "--miter-limit", "0.5"],
        &["--width", "1", "--join", "curly"],
        // The stroke style without --width would be ignored (--cap is not the tube's --caps).
        &["--cap", "round"],
        &["--join", "bevel"],
        &["--miter-limit", "2"],
    ] {
        let r = run_binary(&[&["mesh", "-", "-o", o][..], flags].concat(), csv.as_bytes());
        assert_eq!(r.status.code(), Some(2), "{flags:?}: {}", String::from_utf8_lossy(&r.stderr));
        assert!(files_in(&dir).is_empty(), "{flags:?}");
    }
    let r = run_binary(&["mesh", "-", "-o", dir.join("t.stl").to_str().unwrap()], csv.as_bytes());
    assert_eq!(r.status.code(), Some(2));
    // Bad data, found after good curves were written to the temporary file: exit 1, nothing left.
    std::fs::write(&out, b"old").unwrap();
    for (flags, data, says) in [
        (&[][..], format!("{csv}2,1,1,1\n2,1,1,1\n"), "curve 2 has no direction"),
        (&[], "curve,x,y,z,w\n0,0,0,0,0\n0,1,1,1,1\n".to_string(), "tubes are 3D"),
        (
            &["--width", "0.5"],
            csv.clone(),
            "2D curves flat in the plane z = 0 (--radius sweeps tubes around 3D ones), but the input has 3-component points",
        ),
    ] {
        let r = run_binary(&[&["mesh", "-", "-o", o][..], flags].concat(), data.as_bytes());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{err}");
        assert!(err.contains(says), "{err}");
        assert_eq!(std::fs::read(&out).unwrap(), b"old", "the old file is kept");
        assert_eq!(files_in(&dir), ["t.glb"], "no temporary left");
    }
}

#[test]
fn glb_past_its_size_limit_is_refused() {
    let dir = scratch("mesh-limit");
    let (csv, _) = input(Ends::Reflect, 6);
    let out = dir.join("t.glb");
    let r = run_binary(&["mesh", "-", "-o", out.to_str().unwrap(), "--max-glb-bytes", "5000"], csv.as_bytes());
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{err}");
    assert!(err.contains("32-bit") && err.contains(".ply"), "{err}");
    assert!(files_in(&dir).is_empty());
    // PLY has no such limit.
    run_ok(&["mesh", "-", "-o", dir.join("t.ply").to_str().unwrap()], &csv);
}

#[test]
fn the_readme_example_gives_its_figures() {
    let dir = scratch("mesh-readme");
    let out = dir.join("tubes.glb");
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/data/tubes.csv");
    let o = out.to_str().unwrap();
    let err = run_ok(&["mesh", data, "-o", o, "--radius", "0.15", "--tolerance", "0.002", "--caps", "round"], "");
    assert!(
        err.contains("2 curves") && err.contains("(10840 vertices, 20640 triangles in 1 part, 20 around)"),
        "{err}"
    );
    let (_, parts) = read_glb(&out);
    assert_eq!(parts[0].vertex_count(), 10840);
}

/// Two 2D curves as CSV (a wave, and a zigzag with sharp corners), and the same as a batch.
fn input_2d(ends: Ends, points_per_curve: usize) -> (String, CurveBatch) {
    let mut csv = String::from("curve,x,y\n");
    let mut curves = Vec::new();
    for c in 0..2 {
        let pts: Vec<glam::Vec2> = (0..points_per_curve)
            .map(|i| {
                let x = i as f32 * 0.5;
                let y = if c == 0 { (x * 1.3).sin() } else { 3.0 + (i % 2) as f32 * 0.8 };
                glam::Vec2::new(x, y)
            })
            .collect();
        for p in &pts {
            csv += &format!("{c},{},{}\n", p.x, p.y);
        }
        curves.push(pts);
    }
    (csv, CurveBatch::from_curves(curves, ends).unwrap())
}

/// The flat-stroke export of `stroke` checked against the library's stroke mesh of `batch`:
/// the same vertices (at z = 0, normal +z, texture coordinates from the distance across and
/// segment + u), the same triangles, each wound counter-clockwise seen from +z.
fn assert_flat_stroke(mesh: &TubeMesh, batch: &CurveBatch, stroke: &cardinal_tess::stroke::StrokeOptions) {
    let lib = cardinal_tess::stroke::tessellate(batch, &TessellateOptions::DEFAULT, stroke).unwrap();
    assert_eq!(mesh.vertex_count(), lib.vertices.len());
    let beziers = cardinal_tess::bezier::to_bezier(batch, &TessellateOptions::DEFAULT).unwrap();
    let first_segment = beziers.curve_segments();
    for (i, v) in lib.vertices.iter().enumerate() {
        assert_eq!(mesh.positions[i], [v.position[0], v.position[1], 0.0], "vertex {i}");
        assert_eq!(mesh.normals[i], [0.0, 0.0, 1.0]);
        let (u, along) = (mesh.texcoords[i][0], mesh.texcoords[i][1]);
        assert!((0.0..=1.0).contains(&u), "{u}");
        assert!((u - (v.distance / stroke.width + 0.5)).abs() <= 1e-6);
        let segment = v.segment - first_segment[v.curve as usize] as u32;
        assert_eq!(along, segment as f32 + v.u, "vertex {i}");
    }
    assert_eq!(mesh.indices.len(), lib.indices.len());
    let sorted = |t: &[u32]| {
        let mut t = [t[0], t[1], t[2]];
        t.sort();
        t
    };
    for (k, (got, want)) in mesh.indices.chunks_exact(3).zip(lib.indices.chunks_exact(3)).enumerate() {
        assert_eq!(sorted(got), sorted(want), "triangle {k}");
        let p = |i: u32| mesh.positions[i as usize].map(f64::from);
        let (a, b, c) = (p(got[0]), p(got[1]), p(got[2]));
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        assert!(area >= 0.0, "triangle {k} is wound clockwise seen from +z");
    }
}

#[test]
fn width_gives_the_flat_stroke_mesh_in_z_0() {
    use cardinal_tess::stroke::{LineCap, LineJoin, StrokeOptions};
    let dir = scratch("mesh-flat");
    for (ends, join, cap) in [(Ends::Reflect, "miter", "square"), (Ends::Closed, "round", "round")] {
        let (csv, batch) = input_2d(ends, 9);
        let out = dir.join("t.glb");
        let name = ends.to_string();
        let args = ["mesh", "-", "-o", out.to_str().unwrap(), "--ends", &name, "--width", "0.25"];
        let err = run_ok(&[&args[..], &["--join", join, "--cap", cap, "--tolerance", "0.002"]].concat(), &csv);
        assert!(err.contains("flat strokes"), "{err}");
        let (json, parts) = read_glb(&out);
        assert_eq!(parts.len(), 1);
        assert_eq!(json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"], 1);
        let stroke = StrokeOptions::DEFAULT
            .with_width(0.25)
            .with_join(join.parse::<LineJoin>().unwrap())
            .with_caps(cap.parse::<LineCap>().unwrap())
            .with_tolerance(0.002);
        assert_flat_stroke(&parts[0], &batch, &stroke);
        // The same in PLY (one vertex list).
        let ply = dir.join("t.ply");
        let args = ["mesh", "-", "-o", ply.to_str().unwrap(), "--ends", &name, "--width", "0.25"];
        run_ok(&[&args[..], &["--join", join, "--cap", cap, "--tolerance", "0.002"]].concat(), &csv);
        assert_eq!(read_ply(&ply).positions, parts[0].positions, "{ends}: PLY");
    }
}

#[test]
fn flat_strokes_stream_in_pieces_and_parts() {
    let dir = scratch("mesh-flat-parts");
    let (csv, batch) = input_2d(Ends::Reflect, 300);
    let out = dir.join("t.glb");
    let o = out.to_str().unwrap();
    run_ok(&["mesh", "-", "-o", o, "--width", "0.1", "--chunk-bytes", "2000", "--part-vertices", "500"], &csv);
    let (_, parts) = read_glb(&out);
    assert!(parts.len() > 2, "{} parts", parts.len());
    let all = join(&parts);
    assert!(all.positions.iter().all(|p| p[2] == 0.0) && all.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
    // Measured against the centre line (the CPU tessellation, finely sampled): every vertex
    // lies within w / 2 of it (plus the tolerance and the polyline's own error), every triangle
    // faces +z, and the cuts add only their few vertices to the whole curves' mesh.
    let fine = cardinal_tess::cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(64)).unwrap();
    let lines: Vec<Vec<[f32; 2]>> =
        (0..batch.len()).map(|c| fine.curve_points(c).map(|(_, _, p)| [p[0], p[1]]).collect()).collect();
    for (i, p) in all.positions.iter().enumerate() {
        let d = lines
            .iter()
            .flat_map(|l| {
                // The curves run left to right: only the polyline near x matters.
                let from = l.partition_point(|q| q[0] < p[0] - 0.2);
                let to = l.partition_point(|q| q[0] <= p[0] + 0.2);
                l[from.saturating_sub(1)..to.min(l.len() - 1) + 1].windows(2).map(|w| segment_distance(*p, w[0], w[1]))
            })
            .fold(f64::INFINITY, f64::min);
        assert!(d <= 0.05 + 0.002, "vertex {i} at {p:?} is {d} from the curve");
    }
    for (k, t) in all.indices.chunks_exact(3).enumerate() {
        let q = |i: u32| all.positions[i as usize].map(f64::from);
        let (a, b, c) = (q(t[0]), q(t[1]), q(t[2]));
        assert!((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) >= 0.0, "triangle {k}");
    }
    let whole = cardinal_tess::stroke::tessellate(
        &batch,
        &TessellateOptions::DEFAULT,
        &cardinal_tess::stroke::StrokeOptions::DEFAULT
            .with_width(0.1)
            .with_join(cardinal_tess::stroke::LineJoin::Round)
            .with_caps(cardinal_tess::stroke::LineCap::Round)
            .with_tolerance(0.001),
    )
    .unwrap();
    let extra = all.vertex_count() as f64 / whole.vertices.len() as f64 - 1.0;
    assert!((0.0..0.01).contains(&extra), "{} vertices in pieces, {} whole", all.vertex_count(), whole.vertices.len());
}

/// The distance from `p` (z ignored) to the segment `a` `b`.
fn segment_distance(p: [f32; 3], a: [f32; 2], b: [f32; 2]) -> f64 {
    let (p, a, b) = ([f64::from(p[0]), f64::from(p[1])], a.map(f64::from), b.map(f64::from));
    let (d, e) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 { ((e[0] * d[0] + e[1] * d[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (e[0] - t * d[0]).hypot(e[1] - t * d[1])
}
