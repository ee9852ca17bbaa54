//! A row of the stroke and tube sections of `cardinal-tess bench`: a batch's mesh size and the
//! seconds of each way it was timed, printed as M vertices/s and written to the JSON.

/// One timed batch.
pub(super) struct MeshRow {
    pub(super) curves: usize,
    pub(super) vertices: usize,
    pub(super) triangles: usize,
    /// Each way timed, in column order: its JSON key and its seconds (`None`: not timed).
    pub(super) seconds: Vec<(&'static str, Option<f64>)>,
}

impl serde::Serialize for MeshRow {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut row = serializer.serialize_struct("MeshRow", 3 + self.seconds.len())?;
        row.serialize_field("curves", &self.curves)?;
        row.serialize_field("vertices", &self.vertices)?;
        row.serialize_field("triangles", &self.triangles)?;
        for (key, seconds) in &self.seconds {
            row.serialize_field(key, seconds)?;
        }
        row.end()
    }
}

/// The column heads over [`MeshRow::line`]s with these timing columns.
pub(super) fn header(timings: &[&str]) -> String {
    let mut line = format!("{:>7} {:>10} {:>10}", "curves", "vertices", "triangles");
    for name in timings {
        line += &format!(" {name:>12}");
    }
    line
}

impl MeshRow {
    /// The row under [`header`]: each timing as M vertices/s, `-` where not timed.
    pub(super) fn line(&self) -> String {
        let mut line = format!("{:>7} {:>10} {:>10}", self.curves, self.vertices, self.triangles);
        for (_, seconds) in &self.seconds {
            let rate = seconds.map_or("-".to_string(), |s| format!("{:.1}", self.vertices as f64 / s / 1e6));
            line += &format!(" {rate:>12}");
        }
        line
    }
}

/// The line for a batch of `curves` whose mesh, predicted from the last row (the batches are
/// walks of one length, so the mesh grows with the curves), would pass `max_points` vertices:
/// it and the larger are not timed. `None` for the first batch, always timed.
pub(super) fn over_max_points(rows: &[MeshRow], curves: usize, max_points: usize) -> Option<String> {
    let last = rows.last()?;
    let predicted = last.vertices * curves / last.curves.max(1);
    (predicted > max_points).then(|| {
        format!("{curves:>7} {predicted:>10} not timed (about that many vertices, over --max-points), nor the larger")
    })
}
