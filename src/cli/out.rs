//! Writing to the standard streams. `println!` panics when its reader has gone away
//! (`dyad schema | head`, `dyad monitor … --trace | head`), with a backtrace for a user who
//! did nothing wrong; every line a subcommand prints goes through [`out!`]/[`outln!`] (and
//! [`errln!`] for standard error) instead, and a closed stream ends the command quietly, as
//! Unix tools end on SIGPIPE.

use std::io::Write;

/// The exit status for "the reader went away": 128 + SIGPIPE, what a shell reports for a
/// Unix tool that SIGPIPE ended (`head` closing `cat`), so `set -o pipefail` scripts see
/// the same thing from Dyad as from any other tool.
pub const CLOSED: i32 = 141;

/// Writes to standard output; a closed or failing stream ends the process (see [`gone`]).
pub fn stdout(args: std::fmt::Arguments<'_>) {
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        gone(&e)
    }
}

/// Writes to standard error; the same rule as [`stdout`].
pub fn stderr(args: std::fmt::Arguments<'_>) {
    if let Err(e) = std::io::stderr().lock().write_fmt(args) {
        gone(&e)
    }
}

/// Ends the process after a failed write: quietly with [`CLOSED`] when the reader went away,
/// else (a full disk behind a redirection) with a message and exit code 2. Nothing a command
/// holds open is lost by ending here: traces are written under a temporary name and renamed
/// only when complete.
fn gone(e: &std::io::Error) -> ! {
    if e.kind() != std::io::ErrorKind::BrokenPipe {
        let _ = writeln!(std::io::stderr(), "error: cannot write the output: {e}");
        std::process::exit(2)
    }
    std::process::exit(CLOSED)
}

/// `print!` that ends quietly when standard output is closed.
macro_rules! out {
    ($($t:tt)*) => { $crate::cli::out::stdout(format_args!($($t)*)) };
}

/// `println!` that ends quietly when standard output is closed.
macro_rules! outln {
    () => { $crate::cli::out::stdout(format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::out::stdout(format_args!("{}\n", format_args!($($t)*))) };
}

/// `eprint!` that ends quietly when standard error is closed.
macro_rules! err {
    ($($t:tt)*) => { $crate::cli::out::stderr(format_args!($($t)*)) };
}

/// `eprintln!` that ends quietly when standard error is closed.
macro_rules! errln {
    () => { $crate::cli::out::stderr(format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::out::stderr(format_args!("{}\n", format_args!($($t)*))) };
}

pub(crate) use {err, errln, out, outln};
