//! The app side of every mode, one file or folder per line of `crate::registry::MODES`:
//! its `JobModeView` (panel, summary, plots, scene, legend, what a canvas click means) or,
//! for Learning (α), its whole view.

pub mod compare;
pub mod contrast;
#[cfg(test)]
pub mod dummy;
pub mod geodesic;
pub mod handwriting;
pub mod learning;
pub mod reach;
pub mod sweep;
pub mod variability;
