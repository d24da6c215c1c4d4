//! Cooperative cancellation of native runs (Ctrl-C from Python, docs/conventions.md
//! "Budgets and cancellation").
//!
//! One process-wide request counter: [`request_cancel`] increments it, and a [`CancelToken`]
//! taken before a piece of work is cancelled once the counter has moved past the value it
//! saw. So a request stops every run in flight (each checks its token at every right-hand-side
//! evaluation and before each run of a batch), while work started after the request is not
//! affected and nothing needs resetting. The check is one relaxed atomic load.

use std::sync::atomic::{AtomicU64, Ordering};

/// The number of cancellation requests so far.
static REQUESTS: AtomicU64 = AtomicU64::new(0);

/// Asks every run in flight (every [`CancelToken`] taken before this call) to stop.
pub fn request_cancel() {
    REQUESTS.fetch_add(1, Ordering::Relaxed);
}

/// Whether a cancellation was requested since the token was taken (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CancelToken {
    seen: u64,
}

impl CancelToken {
    /// A token for work starting now.
    #[must_use]
    pub fn now() -> Self {
        Self {
            seen: REQUESTS.load(Ordering::Relaxed),
        }
    }

    /// True once [`request_cancel`] was called after the token was taken.
    #[must_use]
    pub fn is_cancelled(&self) -> bool {
        REQUESTS.load(Ordering::Relaxed) != self.seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_cancels_earlier_tokens_only() {
        let before = CancelToken::now();
        assert!(!before.is_cancelled());
        request_cancel();
        let after = CancelToken::now();
        assert!(before.is_cancelled());
        assert!(!after.is_cancelled());
    }
}
