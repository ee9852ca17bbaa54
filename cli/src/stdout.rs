//! Lines for the user on stdout, treated as `tessellate` treats its output: a reader that has
//! gone (`| head`) is a quiet success (later lines are dropped and the command's work goes on),
//! any other failure (a full disk) an error.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once a write found the reader gone.
static CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes one line to stdout (use [`say!`]).
pub fn line(args: std::fmt::Arguments) -> Result<(), String> {
    if CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    // Flushed per line, so a failure shows at the line that caused it.
    match out.write_fmt(args).and_then(|()| out.write_all(b"\n")).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(format!("cannot write to stdout: {e}")),
        Ok(()) => Ok(()),
    }
}

/// `println!` that returns the [`line`] result instead of panicking on a closed or full stdout.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::stdout::line(format_args!($($arg)*))
    };
}
pub(crate) use say;
