//! PLY, binary little endian: vertices (x, y, z, nx, ny, nz, s, t as float) and faces (uchar
//! count 3, uint indices). The header holds both counts, so vertices and faces are spooled to
//! two scratch files and the file assembled at the end.

use std::io::{self, Write};
use std::path::Path;

use cardinal_tess::tube::TubeMesh;

use crate::output_file::{TempFile, bad_data};

pub struct Writer<'a> {
    out: &'a mut dyn Write,
    vertices: TempFile,
    faces: TempFile,
    vertex_count: u64,
    face_count: u64,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write, scratch: &Path) -> io::Result<Self> {
        let (vertices, faces) = (TempFile::new(scratch)?, TempFile::new(scratch)?);
        Ok(Writer { out, vertices, faces, vertex_count: 0, face_count: 0 })
    }
}

/// The header for `vertices` and `faces`.
pub fn header(vertices: u64, faces: u64) -> String {
    format!(
        "ply\nformat binary_little_endian 1.0\ncomment cardinal-tess tube mesh\nelement vertex {vertices}\n\
         property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         property float s\nproperty float t\nelement face {faces}\nproperty list uchar uint vertex_indices\nend_header\n"
    )
}

impl super::MeshWriter for Writer<'_> {
    fn write_part(&mut self, mesh: &TubeMesh) -> io::Result<()> {
        let base = self.vertex_count;
        if base + mesh.vertex_count() as u64 > u64::from(u32::MAX) {
            return Err(bad_data("the mesh has more vertices than PLY's uint indices address: split the input"));
        }
        let mut record = [0u8; 32];
        let w = self.vertices.writer();
        for ((p, n), uv) in mesh.positions.iter().zip(&mesh.normals).zip(&mesh.texcoords) {
            for (k, v) in p.iter().chain(n).chain(uv).enumerate() {
                record[4 * k..4 * k + 4].copy_from_slice(&v.to_le_bytes());
            }
            w.write_all(&record)?;
        }
        let w = self.faces.writer();
        let mut face = [3u8; 13];
        for t in mesh.indices.chunks_exact(3) {
            for (k, &i) in t.iter().enumerate() {
                face[1 + 4 * k..5 + 4 * k].copy_from_slice(&(base as u32 + i).to_le_bytes());
            }
            w.write_all(&face)?;
        }
        self.vertex_count += mesh.vertex_count() as u64;
        self.face_count += mesh.triangle_count() as u64;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        self.out.write_all(header(self.vertex_count, self.face_count).as_bytes())?;
        self.vertices.copy_to(self.out)?;
        self.faces.copy_to(self.out)?;
        Ok(())
    }
}
