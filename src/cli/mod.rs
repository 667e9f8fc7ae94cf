//! Subcommands of the `structura` binary that need more than a few lines.

pub mod batch;
pub mod bench;
pub mod segment;
pub mod simplify;
pub mod synth;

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

/// The body of [`say!`].
pub(crate) fn print_line(line: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let written = out.write_fmt(line).and_then(|()| out.write_all(b"\n"));
    match written {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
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
