//! Cooperative cancellation for long computations.
//!
//! A long run polls between chunks of work (never inside the innermost step), stops at the next
//! poll after [`CancelToken::cancel`], and returns [`ContactError::Cancelled`] (or what it has
//! completed, where the caller keeps partial results). Two ways to hand a token to a run:
//!
//! - explicitly, as an argument (the friction integrators, the modal sweep);
//! - ambiently, for the calling thread: [`with_token`] runs a closure with a token installed,
//!   and every long loop of the contact crate and of the core's analyses polls it with
//!   [`cancelled`] / [`check`]. This is how the Python bindings make every long Rust call
//!   interruptible by Ctrl-C without threading a token through each signature.

use crate::error::{ContactError, Result};
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A shareable flag that asks a running computation to stop.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A fresh, un-cancelled token.
    pub fn new() -> Self {
        Self::default()
    }

    /// Ask every holder of this token to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether cancellation was asked for.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

thread_local! {
    static AMBIENT: RefCell<Option<CancelToken>> = const { RefCell::new(None) };
}

/// Run `body` with `token` installed as the calling thread's ambient token (restored afterwards,
/// also when `body` panics).
pub fn with_token<T>(token: &CancelToken, body: impl FnOnce() -> T) -> T {
    struct Restore(Option<CancelToken>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            AMBIENT.with(|a| *a.borrow_mut() = previous);
        }
    }
    let previous = AMBIENT.with(|a| a.borrow_mut().replace(token.clone()));
    let _restore = Restore(previous);
    body()
}

/// The calling thread's ambient token, if one is installed (to hand to worker threads).
pub fn ambient() -> Option<CancelToken> {
    AMBIENT.with(|a| a.borrow().clone())
}

/// Whether the calling thread's ambient token asks to stop (false without one).
pub fn cancelled() -> bool {
    AMBIENT.with(|a| a.borrow().as_ref().is_some_and(CancelToken::is_cancelled))
}

/// `Err(ContactError::Cancelled { completed })` when the ambient token asks to stop.
pub fn check(completed: usize) -> Result<()> {
    if cancelled() {
        Err(ContactError::Cancelled { completed })
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_flag() {
        let t = CancelToken::new();
        let u = t.clone();
        assert!(!u.is_cancelled());
        t.cancel();
        assert!(u.is_cancelled());
    }

    #[test]
    fn the_ambient_token_is_scoped_to_the_closure_and_thread() {
        assert!(!cancelled());
        let t = CancelToken::new();
        t.cancel();
        with_token(&t, || {
            assert!(cancelled());
            assert_eq!(check(3), Err(ContactError::Cancelled { completed: 3 }));
            std::thread::scope(|s| s.spawn(|| assert!(!cancelled())).join().unwrap());
        });
        assert!(!cancelled());
        assert!(check(0).is_ok());
    }
}
