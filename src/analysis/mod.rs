//! Analysis of the input mesh: per-vertex planarity, planar segmentation,
//! supporting planes and the structure graph of adjacent planes (thesis
//! §3.2). Everything here is f64; the exact stages start with the planes.
//! The stages read [`AnalysisParams`].

pub mod params;
pub(crate) mod pca;
pub mod planarity;
pub mod importance;
pub mod segment;
pub mod supporting;
pub mod structure;

pub use params::{AnalysisParams, ClosingParams};
