//! The integration tests in one binary: each file of tests/ is a module
//! here, so they are compiled and linked once and run side by side on
//! every test thread, sharing one `common` (`use crate::common;`). Apart
//! stay the tests the pure-Rust step of `make test` runs (`reference`,
//! `exact_kernel`: `reference` also switches the kernel's filters, a
//! global) and the property tests that need `--features testing`.
//! docs/benchmarks.md, "The time of make test", says what this saves.

mod common;

#[path = "assembly.rs"]
mod assembly;
#[path = "batch.rs"]
mod batch;
#[path = "cgal.rs"]
mod cgal;
#[path = "cli.rs"]
mod cli;
#[path = "closing.rs"]
mod closing;
#[path = "corners.rs"]
mod corners;
#[path = "coverage.rs"]
mod coverage;
#[path = "filter.rs"]
mod filter;
#[path = "fixtures.rs"]
mod fixtures;
#[path = "flags.rs"]
mod flags;
#[path = "formats.rs"]
mod formats;
#[path = "fuzz_corpus.rs"]
mod fuzz_corpus;
#[path = "hardening.rs"]
mod hardening;
#[path = "hostile.rs"]
mod hostile;
#[path = "layout.rs"]
mod layout;
#[path = "partition.rs"]
mod partition;
#[path = "regularity.rs"]
mod regularity;
#[path = "robustness.rs"]
mod robustness;
#[path = "scaffold.rs"]
mod scaffold;
#[path = "scaffold_buildings.rs"]
mod scaffold_buildings;
#[path = "segment.rs"]
mod segment;
#[path = "selection.rs"]
mod selection;
#[path = "shared_data.rs"]
mod shared_data;
#[path = "simplify.rs"]
mod simplify;
#[path = "synth.rs"]
mod synth;
#[path = "synth_cityjson.rs"]
mod synth_cityjson;
