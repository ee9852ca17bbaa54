//! glTF 2.0 binary (.glb): one mesh with a primitive per streamed part (a part holds whole
//! curves, about a million vertices), each with POSITION (with min/max), NORMAL, TEXCOORD_0 and
//! u32 indices. The binary chunk's length goes in the header, so the parts are spooled to a
//! scratch file and the file assembled at the end; glTF sizes are 32-bit, and outputs past
//! [`MAX_BYTES`] are refused.

use std::io::{self, Write};
use std::path::Path;

use cardinal_tess::tube::TubeMesh;
use serde_json::{Value, json};

use crate::output_file::{TempFile, bad_data};

/// The largest .glb written: 2 GiB - 1 (glTF's byteLength and GLB's length are 32-bit, and
/// many readers take them as signed).
pub const MAX_BYTES: u64 = (1 << 31) - 1;

/// Where each part's data sits in the binary chunk.
struct Part {
    vertices: usize,
    indices: usize,
    offset: u64,
    min: [f32; 3],
    max: [f32; 3],
}

pub struct Writer<'a> {
    out: &'a mut dyn Write,
    bin: TempFile,
    bin_len: u64,
    parts: Vec<Part>,
    max_bytes: u64,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, scratch: &Path) -> io::Result<Self> {
        Ok(Writer { out, bin: TempFile::new(scratch)?, bin_len: 0, parts: Vec::new(), max_bytes: MAX_BYTES })
    }

    /// The same refusing outputs past `bytes` (tests of the limit without writing 2 GiB).
    pub fn with_max_bytes(mut self, bytes: u64) -> Self {
        self.max_bytes = bytes;
        self
    }

    /// Refuses a part that would take the file past the limit, before it is written: the
    /// JSON holds about 600 bytes per part, the headers 28.
    fn refuse_if_too_large(&self, bin_len: u64, parts: usize) -> io::Result<()> {
        let estimate = 28 + 1024 + 600 * parts as u64 + bin_len;
        if estimate > self.max_bytes { Err(too_large(self.max_bytes)) } else { Ok(()) }
    }
}

fn too_large(max: u64) -> io::Error {
    bad_data(format!(
        "the mesh needs more than {max} bytes of glTF: .glb sizes are 32-bit (at most 2 GiB here); write .ply or .obj, or use fewer --radial segments or --samples"
    ))
}

fn write_le<T: bytemuck::Pod>(w: &mut dyn Write, values: &[T]) -> io::Result<()> {
    let bytes: &[u8] = bytemuck::cast_slice(values);
    if cfg!(target_endian = "little") {
        return w.write_all(bytes);
    }
    for word in bytes.chunks_exact(4) {
        w.write_all(&[word[3], word[2], word[1], word[0]])?;
    }
    Ok(())
}

impl super::MeshWriter for Writer<'_> {
    fn write_part(&mut self, mesh: &TubeMesh) -> io::Result<()> {
        let (v, i) = (mesh.vertex_count(), mesh.indices.len());
        let size = (v * (12 + 12 + 8) + i * 4) as u64;
        self.refuse_if_too_large(self.bin_len + size, self.parts.len() + 1)?;
        let mut min = [f32::INFINITY; 3];
        let mut max = [f32::NEG_INFINITY; 3];
        for p in &mesh.positions {
            for c in 0..3 {
                min[c] = min[c].min(p[c]);
                max[c] = max[c].max(p[c]);
            }
        }
        let w = self.bin.writer();
        write_le(w, &mesh.positions)?;
        write_le(w, &mesh.normals)?;
        write_le(w, &mesh.texcoords)?;
        write_le(w, &mesh.indices)?;
        self.parts.push(Part { vertices: v, indices: i, offset: self.bin_len, min, max });
        self.bin_len += size;
        Ok(())
    }

    fn make_room(&self, vertices: u64, indices: u64) -> io::Result<()> {
        self.refuse_if_too_large(self.bin_len + vertices * (12 + 12 + 8) + indices * 4, self.parts.len() + 1)
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        let json = serde_json::to_vec(&document(&self.parts, self.bin_len)).map_err(io::Error::other)?;
        let json_len = json.len().next_multiple_of(4) as u64;
        let bin_chunk = if self.parts.is_empty() { 0 } else { 8 + self.bin_len };
        let total = 12 + 8 + json_len + bin_chunk;
        if total > self.max_bytes {
            return Err(too_large(self.max_bytes));
        }
        let out = &mut *self.out;
        out.write_all(b"glTF")?;
        out.write_all(&2u32.to_le_bytes())?;
        out.write_all(&(total as u32).to_le_bytes())?;
        out.write_all(&(json_len as u32).to_le_bytes())?;
        out.write_all(b"JSON")?;
        out.write_all(&json)?;
        out.write_all(&b"   "[..json_len as usize - json.len()])?;
        if !self.parts.is_empty() {
            // Every part's arrays are 4-byte multiples: no padding needed.
            out.write_all(&(self.bin_len as u32).to_le_bytes())?;
            out.write_all(b"BIN\0")?;
            let copied = self.bin.copy_to(out)?;
            debug_assert_eq!(copied, self.bin_len);
        }
        Ok(())
    }
}

/// The glTF JSON: a scene of one node holding one mesh, a primitive per part.
fn document(parts: &[Part], bin_len: u64) -> Value {
    let asset = json!({"version": "2.0", "generator": concat!("cardinal-tess ", env!("CARGO_PKG_VERSION"))});
    if parts.is_empty() {
        // No curves: a valid file with an empty scene (a mesh needs a primitive).
        return json!({"asset": asset, "scene": 0, "scenes": [{}]});
    }
    let (mut accessors, mut views, mut primitives) = (Vec::new(), Vec::new(), Vec::new());
    for part in parts {
        let v = part.vertices as u64;
        let arrays = [(12 * v, "VEC3", 5126, 34962), (12 * v, "VEC3", 5126, 34962), (8 * v, "VEC2", 5126, 34962)];
        let first = accessors.len();
        let mut offset = part.offset;
        for (k, (len, kind, component, target)) in arrays.into_iter().enumerate() {
            views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": len, "target": target}));
            let mut accessor =
                json!({"bufferView": views.len() - 1, "componentType": component, "count": v, "type": kind});
            if k == 0 {
                // Written as the f32 values exactly (f64 text of an f32 parses back to it).
                accessor["min"] = json!(part.min.map(f64::from));
                accessor["max"] = json!(part.max.map(f64::from));
            }
            accessors.push(accessor);
            offset += len;
        }
        let len = 4 * part.indices as u64;
        views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": len, "target": 34963}));
        accessors.push(
            json!({"bufferView": views.len() - 1, "componentType": 5125, "count": part.indices, "type": "SCALAR"}),
        );
        primitives.push(json!({
            "attributes": {"POSITION": first, "NORMAL": first + 1, "TEXCOORD_0": first + 2},
            "indices": first + 3,
            "mode": 4,
        }));
    }
    json!({
        "asset": asset,
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "tubes"}],
        "meshes": [{"name": "tubes", "primitives": primitives}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin_len}],
    })
}
