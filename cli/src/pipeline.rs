//! The streaming job behind `tessellate`: a reader thread parses chunks of curves, a
//! compute thread tessellates them on the chosen backend, and the calling thread writes them, in
//! input order. Bounded channels keep at most a few chunks in memory and let parsing, the GPU and
//! writing run at the same time; on the GPU the next chunk is uploaded and dispatched before the
//! previous one is read back.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, sync_channel};
use std::time::Duration;

use cardinal_tess::{TessellateOptions, Tessellation};

use crate::backend::{Runner, Started};
use crate::formats::chunk::BytesRead;
use crate::formats::{ChunkReader, ChunkWriter, InputChunk};
use crate::output_file::Failed;
use crate::progress::Progress;

/// What a finished job did.
pub struct Summary {
    pub curves: u64,
    pub points: u64,
    /// Segments whose tolerance count was clamped to 65536 samples.
    pub clamped: u64,
}

/// Runs the job to the end, or to the first error (input, GPU or write), which is returned.
pub fn run(
    mut reader: Box<dyn ChunkReader>,
    mut runner: Runner,
    options: TessellateOptions,
    mut writer: Box<dyn ChunkWriter + '_>,
    read: &BytesRead,
    progress: &mut Progress,
) -> Result<Summary, Failed> {
    // One chunk waits in each channel while its neighbours are parsed and written. Each side
    // ends with an explicit `Ok(None)`: a channel that closes without it means a thread died,
    // and is an error rather than a silently shorter output.
    let (input_tx, input_rx) = sync_channel::<Result<Option<InputChunk>, String>>(1);
    let (output_tx, output_rx) = sync_channel::<Result<Option<(InputChunk, Tessellation)>, String>>(1);
    // The reader is detached, not joined: after an error nobody waits for a reader still blocked
    // on its input (stdin that never ends); it stops at its next send.
    std::thread::spawn(move || {
        loop {
            let next = reader.next_chunk();
            let more = matches!(next, Ok(Some(_)));
            if input_tx.send(next).is_err() || !more {
                break;
            }
        }
    });
    // The compute thread is always joined: it owns the GPU device, which must be gone before the
    // process exits (the driver's exit-time cleanup and a live device on another thread crash).
    let stop = Arc::new(AtomicBool::new(false));
    let stopped = stop.clone();
    let compute = std::thread::spawn(move || {
        // The next input; None when the writer has stopped the job.
        let next_input = || loop {
            match input_rx.recv_timeout(Duration::from_millis(50)) {
                Ok(input) => return Some(input),
                Err(RecvTimeoutError::Timeout) if !stopped.load(Ordering::Relaxed) => continue,
                Err(RecvTimeoutError::Timeout) => return None,
                Err(RecvTimeoutError::Disconnected) => {
                    return Some(Err("the input's reader stopped unexpectedly".to_string()));
                }
            }
        };
        // Sends one result; false when the job is over (an error, or the writer is gone).
        let send = |result: Result<Option<(InputChunk, Tessellation)>, String>| {
            let failed = result.is_err();
            output_tx.send(result).is_ok() && !failed
        };
        let finish = |runner: &mut Runner, (chunk, started): (InputChunk, Started)| {
            runner.finish(started).map(|t| Some((chunk, t))).map_err(|e| e.to_string())
        };
        // A chunk on the GPU is finished (waited for, read back) only after the next one is
        // started, so that the GPU computes one while the host reads the other.
        let mut on_gpu: Option<(InputChunk, Started)> = None;
        // Spacing mode: the arc length where the last chunk's cut curve stopped.
        let mut carry = None;
        while let Some(input) = next_input() {
            let started = match input {
                Ok(Some(chunk)) => match runner.start_chunk(&chunk, &options, &mut carry) {
                    Ok(started) => Ok(Some((chunk, started))),
                    Err(e) => Err(e.to_string()),
                },
                Ok(None) => Ok(None),
                Err(e) => Err(e),
            };
            if let Some(previous) = on_gpu.take()
                && !send(finish(&mut runner, previous))
            {
                return;
            }
            match started {
                Ok(Some(done)) if done.1.is_done() => {
                    if !send(finish(&mut runner, done)) {
                        return;
                    }
                }
                Ok(Some(pending)) => on_gpu = Some(pending),
                Ok(None) => {
                    send(Ok(None));
                    return;
                }
                Err(e) => {
                    send(Err(e));
                    return;
                }
            }
        }
    });
    let mut summary = Summary { curves: 0, points: 0, clamped: 0 };
    let written: Result<(), Failed> = (|| {
        loop {
            let message =
                output_rx.recv().unwrap_or_else(|_| Err("the tessellation thread stopped unexpectedly".into()));
            let Some((chunk, mut t)) = message.map_err(Failed::Other)? else { break };
            chunk.trim(&mut t);
            check_finite(&chunk, &t).map_err(Failed::Other)?;
            writer.write_chunk(&chunk, &t)?;
            summary.curves += (chunk.ids.len() - usize::from(chunk.continues.is_some())) as u64;
            summary.points += t.len() as u64;
            summary.clamped += t.clamped_segments() as u64;
            progress.update(read.get(), summary.points);
        }
        writer.finish()?;
        Ok(())
    })();
    stop.store(true, Ordering::Relaxed);
    drop(output_rx);
    if compute.join().is_err() {
        return Err(Failed::Other("the tessellation thread stopped unexpectedly".to_string()));
    }
    written?;
    progress.finish();
    Ok(summary)
}

/// Refuses a tessellated chunk holding a non-finite position or tangent, naming its curve, so
/// that no writer ever sees one. Inputs within `MAX_COORDINATE` cannot produce one: this is a
/// guard against a bug, cheap beside writing.
fn check_finite(chunk: &InputChunk, t: &Tessellation) -> Result<(), String> {
    let d = t.dims().count();
    let bad = |values: &[f32]| values.iter().position(|v| !v.is_finite()).map(|i| i / d);
    let Some(point) = bad(t.positions()).or_else(|| t.tangents().and_then(bad)) else { return Ok(()) };
    // The curve whose output holds `point`: the last whose output starts at or before it.
    let curve = t.curve_offsets().partition_point(|&start| start <= point).saturating_sub(1);
    let id = chunk.ids.get(curve).copied().unwrap_or(curve as i64);
    Err(format!(
        "internal error: the tessellation of curve {id} holds a value that is not finite, though its control points are in range; please report this"
    ))
}

#[cfg(test)]
mod tests {
    use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, cpu};

    use super::*;

    #[test]
    fn a_chunk_with_a_value_that_is_not_finite_is_refused_naming_its_curve() {
        let mut batch = CurveBatch::new(Dims::D2);
        for _ in 0..3 {
            batch.push_curve_flat(&[0.0, 0.0, 1.0, 1.0, 2.0, 0.0], Ends::Reflect).unwrap();
        }
        let options = TessellateOptions::DEFAULT.with_samples(4).with_tangents(true);
        let mut t = cpu::tessellate(&batch, &options).unwrap();
        let mut chunk = InputChunk::whole(batch, Ends::Reflect);
        chunk.ids = vec![7, 8, 9];
        assert_eq!(check_finite(&chunk, &t), Ok(()));
        // The first point of curve 1 (id 8): its first output point.
        let first = t.curve_offsets()[1] * 2;
        t.positions_mut()[first] = f32::NAN;
        let error = check_finite(&chunk, &t).unwrap_err();
        assert!(
            error.starts_with("internal error: the tessellation of curve 8 ") && error.ends_with("please report this")
        );
    }
}
