//! Peak resident memory of this process, per stage.
//!
//! Linux keeps the high-water mark of the resident set (`VmHWM` in
//! `/proc/self/status`) and resets it to the current resident set when `5`
//! is written to `/proc/self/clear_refs` (Linux 4.0 and later). Resetting at
//! the start of a stage and reading at its end gives the stage's peak: the
//! most memory resident at any moment of it, including what earlier stages
//! still hold. Elsewhere the probe reports nothing rather than a guess.

use std::fs;

/// Reads and resets the peak resident memory of this process.
#[derive(Debug)]
pub struct PeakProbe {
    available: bool,
}

impl PeakProbe {
    /// A probe; [`PeakProbe::available`] tells whether this system supports it.
    pub fn new() -> Self {
        let available = peak_bytes().is_some() && reset();
        PeakProbe { available }
    }

    /// Whether peaks can be measured here (Linux with a writable `clear_refs`).
    pub fn available(&self) -> bool {
        self.available
    }

    /// The peak since the last reset (or the process start), then resets it.
    /// None where peaks cannot be measured.
    pub fn take(&self) -> Option<u64> {
        if !self.available {
            return None;
        }
        let peak = peak_bytes();
        reset();
        peak
    }
}

impl Default for PeakProbe {
    fn default() -> Self {
        Self::new()
    }
}

/// The resident memory of this process now (`VmRSS`), in bytes; None where it cannot be read.
pub fn resident_bytes() -> Option<u64> {
    let status = fs::read_to_string("/proc/self/status").ok()?;
    status_field_bytes(&status, "VmRSS:")
}

/// `VmHWM` of this process in bytes.
fn peak_bytes() -> Option<u64> {
    let status = fs::read_to_string("/proc/self/status").ok()?;
    status_field_bytes(&status, "VmHWM:")
}

fn reset() -> bool {
    fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// A `kB` field of `/proc/PID/status`, in bytes.
fn status_field_bytes(status: &str, field: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with(field))?;
    let mut words = line[field.len()..].split_whitespace();
    let value: u64 = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then_some(value * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_fields_are_read_in_bytes() {
        let status = "Name:\tx\nVmPeak:\t  100 kB\nVmHWM:\t    1936 kB\nVmRSS:\t 12 kB\n";
        assert_eq!(status_field_bytes(status, "VmHWM:"), Some(1936 * 1024));
        assert_eq!(status_field_bytes(status, "VmSwap:"), None);
        assert_eq!(status_field_bytes("VmHWM: 12 MB\n", "VmHWM:"), None);
    }

    #[test]
    fn a_stage_that_allocates_shows_in_its_peak() {
        let probe = PeakProbe::new();
        if !probe.available() {
            return;
        }
        probe.take();
        let before = probe.take().unwrap();
        let block = vec![1u8; 64 << 20];
        std::hint::black_box(&block);
        let during = probe.take().unwrap();
        drop(block);
        assert!(during >= before + (60 << 20), "{before} -> {during}");
    }
}
