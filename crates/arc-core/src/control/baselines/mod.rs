//! The baselines the paper compares the ARC law with (docs/model.md §4.4), each a
//! [`Controller`](crate::control::Controller) over the same model interface:
//!
//! | file | content | reference |
//! |---|---|---|
//! | `io_pd.rs` | [`IoPd`] (Case 1, IO-PD): computed torque with PD feedback, nominal β̂0 | docs/model.md §4.4 |
//! | `adaptive.rs` | [`AdaptiveControl`] (Case 2, AC): the ARC law without projection and robust term | docs/model.md §4.4 |
//! | `robust.rs` | [`RobustControl`] (Case 3, RC): the ARC law with β̂ frozen at β̂(0) | docs/model.md §4.4 |
//!
//! AC and RC are configurations of the ARC law body (`control/shared_law.rs`), so their torque
//! and adaptation are the functions of eq. (18) and eq. (14)–(15) in `control/adaptive_robust.rs`.

mod adaptive;
mod io_pd;
mod robust;

pub use adaptive::AdaptiveControl;
pub use io_pd::IoPd;
pub use robust::RobustControl;
