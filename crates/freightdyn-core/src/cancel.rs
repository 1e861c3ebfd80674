//! Cooperative cancellation for long computations: the token of the contact crate, shared so
//! that one token stops contact and core computations alike (see [`freightdyn_contact::cancel`]
//! for the explicit and the ambient way of handing it to a run).

pub use freightdyn_contact::cancel::{ambient, cancelled, with_token, CancelToken};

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
}
