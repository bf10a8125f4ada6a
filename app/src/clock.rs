//! The editor's clock for its timed work (the autosave deadline): the system's monotonic
//! clock, or one a test moves by hand, so a test can step past a deadline without waiting
//! for it.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Where the editor reads the time. Clones share one manual clock.
#[derive(Clone, Debug, Default)]
pub struct Clock {
    /// None: the system's clock.
    manual: Option<Arc<Mutex<Instant>>>,
}

impl Clock {
    /// The system's monotonic clock.
    pub fn system() -> Clock {
        Clock { manual: None }
    }

    /// A clock that stands still at the time it was made until [`Clock::advance`] moves it.
    pub fn manual() -> Clock {
        Clock { manual: Some(Arc::new(Mutex::new(Instant::now()))) }
    }

    pub fn now(&self) -> Instant {
        match &self.manual {
            Some(time) => *time.lock().unwrap_or_else(|e| e.into_inner()),
            None => Instant::now(),
        }
    }

    /// Move a manual clock on by `by` (the system's clock moves by itself: nothing to do).
    pub fn advance(&self, by: Duration) {
        if let Some(time) = &self.manual {
            *time.lock().unwrap_or_else(|e| e.into_inner()) += by;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_manual_clock_moves_only_when_advanced_and_clones_share_it() {
        let clock = Clock::manual();
        let shared = clock.clone();
        let start = clock.now();
        std::thread::sleep(Duration::from_millis(5));
        assert_eq!(clock.now(), start);
        shared.advance(Duration::from_secs(31));
        assert_eq!(clock.now() - start, Duration::from_secs(31));
    }
}
