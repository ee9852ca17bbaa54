//! Upper bounds on the points each segment emits, to plan memory before tessellating: the CLI
//! cuts a chunk whose output would outgrow its budget (in tolerance and spacing modes the counts
//! follow the points, so only they tell).

use crate::error::Result;
use crate::spline::{CurveBatch, TessellateOptions};

/// Per segment of `batch` (curve after curve): at most how many points it emits, its end point
/// not counted (an open curve emits one more). Uniform mode: S. Tolerance mode: n_i as the f32
/// paths count it, plus one (a GPU's count may be one more at a rounding edge). Spacing mode:
/// floor(L / D) + 2 with L the length of the segment's Bézier control polygon, which is never
/// shorter than its arc (widened by 1e-5 for its own rounding).
pub fn segment_point_bounds(batch: &CurveBatch, options: &TessellateOptions) -> Result<Vec<u64>> {
    options.validate()?;
    if let Some(t) = options.tolerance {
        let (counts, _) = crate::cpu::tolerance::segment_counts(batch, options, t);
        return Ok(counts.into_iter().map(|n| u64::from(n) + 1).collect());
    }
    let segments = batch.curves().map(|(coords, ends)| ends.segments(coords.len() / batch.dims().count())).sum();
    let Some(spacing) = options.spacing else { return Ok(vec![u64::from(options.samples); segments]) };
    let beziers = crate::bezier::to_bezier(batch, options)?;
    let d = batch.dims().count();
    let distance = |a: &[f32], b: &[f32]| {
        a.iter().zip(b).map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2)).sum::<f64>().sqrt()
    };
    Ok((0..segments)
        .map(|s| {
            let [b0, b1, b2, b3] = beziers.segment(s).expect("one Bézier per segment");
            let polygon = distance(b0, b1) + distance(b1, b2) + distance(b2, b3);
            debug_assert_eq!(b0.len(), d);
            // Saturates for absurd lengths (the tessellation refuses those itself).
            (polygon * (1.0 + 1e-5) / f64::from(spacing)).floor() as u64 + 2
        })
        .collect())
}
