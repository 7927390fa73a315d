//! When a compilation must give up before it finishes: at a deadline (a
//! service's time per request) or when another thread cancels it (an
//! editor's work on a text that has changed since). The lowering checks
//! it as it goes, the optimizer between passes and in each attempt to
//! unroll a loop; a stopped compilation is an error diagnostic, never a
//! partial kernel.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A deadline and a cancel flag, either optional; the default never stops.
#[derive(Clone, Debug, Default)]
pub struct Stop {
    pub deadline: Option<Instant>,
    pub cancel: Option<Arc<AtomicBool>>,
}

/// Why a compilation stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stopped {
    /// Past [`Stop::deadline`].
    Deadline,
    /// [`Stop::cancel`] was set.
    Cancelled,
}

impl Stop {
    /// A stop at `deadline`.
    pub fn at(deadline: Instant) -> Stop {
        Stop {
            deadline: Some(deadline),
            cancel: None,
        }
    }

    /// Whether (and why) the compilation must stop now.
    pub fn check(&self) -> Result<(), Stopped> {
        if self
            .cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
        {
            return Err(Stopped::Cancelled);
        }
        match self.deadline {
            Some(d) if Instant::now() >= d => Err(Stopped::Deadline),
            Some(_) | None => Ok(()),
        }
    }
}

impl std::fmt::Display for Stopped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stopped::Deadline => "compilation stopped: it took longer than its time limit",
            Stopped::Cancelled => "compilation cancelled",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_at_the_deadline_and_when_cancelled() {
        assert_eq!(Stop::default().check(), Ok(()));
        let later = Instant::now() + std::time::Duration::from_secs(3600);
        assert_eq!(Stop::at(later).check(), Ok(()));
        assert_eq!(Stop::at(Instant::now()).check(), Err(Stopped::Deadline));
        let flag = Arc::new(AtomicBool::new(false));
        let s = Stop {
            deadline: Some(later),
            cancel: Some(flag.clone()),
        };
        assert_eq!(s.check(), Ok(()));
        flag.store(true, Ordering::Relaxed);
        assert_eq!(s.check(), Err(Stopped::Cancelled));
    }
}
