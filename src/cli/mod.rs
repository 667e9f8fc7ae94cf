//! Subcommands of the `structura` binary that need more than a few lines.

pub mod batch;
pub mod bench;
pub mod segment;
pub mod simplify;
pub mod synth;
pub mod tile;

use std::sync::atomic::{AtomicBool, Ordering};

/// Prints a line to standard output, as `println!` does, except that a
/// closed output (`structura info --json F | head -1`) ends the process
/// quietly with exit 0, as ripgrep and other tools users know do, instead of
/// a panic. Every command writes its files before it prints, so nothing
/// is left half-done.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::cli::print_line(format_args!($($arg)*))
    };
}
pub(crate) use say;

/// Whether the command's product is its files, standard output carrying
/// only a summary of them (`simplify`, `synth`, `batch`, `baseline`), set
/// by [`summary_only`]. Otherwise (`info`, `compare`, `--help`) what is
/// printed is the product.
static SUMMARY_ONLY: AtomicBool = AtomicBool::new(false);
/// Set when standard output is the product's (`batch -o -`): the
/// summary then goes to standard error.
static SUMMARY_ON_STDERR: AtomicBool = AtomicBool::new(false);
/// Set once a summary line could not be written: the rest is dropped.
static SUMMARY_LOST: AtomicBool = AtomicBool::new(false);

/// Says that standard output only summarises files already written: a
/// summary it cannot take (`> /dev/full`) is then a warning, and the exit
/// code stays that of the files (it was exit 1 after a certified model
/// had been written: issue 34).
pub(crate) fn summary_only() {
    SUMMARY_ONLY.store(true, Ordering::Relaxed);
}

/// Sends the summary to standard error: standard output carries the
/// product (a CityJSONSeq stream).
pub(crate) fn summary_on_stderr() {
    SUMMARY_ON_STDERR.store(true, Ordering::Relaxed);
}

/// The body of [`say!`].
pub(crate) fn print_line(line: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if SUMMARY_LOST.load(Ordering::Relaxed) {
        return;
    }
    if SUMMARY_ON_STDERR.load(Ordering::Relaxed) {
        let mut err = std::io::stderr().lock();
        let _ = err.write_fmt(line).and_then(|()| err.write_all(b"\n"));
        return;
    }
    let mut out = std::io::stdout().lock();
    let written = out
        .write_fmt(line)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush());
    match written {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) if SUMMARY_ONLY.load(Ordering::Relaxed) => {
            SUMMARY_LOST.store(true, Ordering::Relaxed);
            eprintln!(
                "warning: cannot write the summary to standard output ({e}); the files are written"
            );
        }
        Err(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            std::process::exit(1);
        }
    }
}

/// Exit codes shared by the subcommands (see `src/main.rs`).
pub(crate) const EXIT_USAGE: u8 = 2;
pub(crate) const EXIT_BAD_INPUT: u8 = 3;

/// Prints `error: e` on stderr and gives the exit code `code`.
pub(crate) fn fail(code: u8, e: &dyn std::fmt::Display) -> std::process::ExitCode {
    eprintln!("error: {e}");
    std::process::ExitCode::from(code)
}
