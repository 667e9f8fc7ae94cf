//! Tools around the pipeline: batch runs over many buildings, benchmarks,
//! baselines to compare with, distance metrics, reference documents and
//! debug output.

pub mod baseline;
pub mod batch;
pub mod bench;
pub mod debug;
pub mod metrics;
pub mod reference;
