//! Wavefront OBJ: `v`, `vn` and `vt` lines, then `f a/a/a b/b/b c/c/c` (1-based, counting from
//! the file's first vertex) per part. OBJ needs no counts up front, so it streams directly.

use std::io::{self, Write};

use cardinal_tess::tube::TubeMesh;

pub struct Writer<'a> {
    out: &'a mut dyn Write,
    vertex_count: u64,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut dyn Write) -> io::Result<Self> {
        out.write_all(b"# cardinal-tess tube mesh\n")?;
        Ok(Writer { out, vertex_count: 0 })
    }
}

impl super::MeshWriter for Writer<'_> {
    fn write_part(&mut self, mesh: &TubeMesh) -> io::Result<()> {
        let out = &mut *self.out;
        // `{}` on f32 is the shortest text that reads back as the same f32.
        for p in &mesh.positions {
            writeln!(out, "v {} {} {}", p[0], p[1], p[2])?;
        }
        for n in &mesh.normals {
            writeln!(out, "vn {} {} {}", n[0], n[1], n[2])?;
        }
        for t in &mesh.texcoords {
            writeln!(out, "vt {} {}", t[0], t[1])?;
        }
        let base = self.vertex_count + 1;
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| base + u64::from(t[k]));
            writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
        }
        self.vertex_count += mesh.vertex_count() as u64;
        Ok(())
    }

    fn finish(self: Box<Self>) -> io::Result<()> {
        Ok(())
    }
}
