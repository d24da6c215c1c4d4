//! Joint-space tracking controllers: the adaptive robust law of the paper (Section III) and the
//! baselines of MODEL.md §4.4, all behind the [`Controller`] interface.

pub mod controller;
pub mod error;

pub use controller::{Controller, ReferenceSample};
pub use error::ControlError;
