//! The run's one wall-clock budget (`--time-limit`,
//! [`SelectionParams::time_limit_seconds`](crate::selection::SelectionParams::time_limit_seconds)):
//! every stage checks it when it ends, the long ones while they run, and
//! selection ends early enough to leave assembly and the certificates a
//! share of it.

use std::time::{Duration, Instant};

use crate::candidates::scaffold::ScaffoldError;

/// The run's wall-clock budget ([`crate::selection::SelectionParams::time_limit_seconds`]).
pub(crate) struct Budget {
    /// The limit, in seconds.
    seconds: f64,
    started: Instant,
    /// When the budget is spent.
    pub(crate) deadline: Instant,
}

/// The share of the budget kept for assembly and the certificate after
/// selection, and for the certificate of the written file that follows
/// (they take a small, bounded part of a run: under a fifth of the
/// selection's time on every input of docs/results.md). Selection itself
/// ends at its deadline: [`CbcSolver`](crate::selection::CbcSolver) stops waiting for CBC there.
const ASSEMBLY_SHARE: f64 = 0.1;

impl Budget {
    /// The budget of a run that started at `started`.
    pub(crate) fn since(started: Instant, seconds: f64) -> Budget {
        let span = Duration::try_from_secs_f64(seconds).unwrap_or(Duration::MAX / 4);
        Budget {
            seconds,
            started,
            deadline: started + span,
        }
    }

    /// An error when the budget is spent after `stage`.
    pub(crate) fn check(&self, stage: &'static str) -> Result<(), TimeLimit> {
        match Instant::now() >= self.deadline {
            true => Err(self.spent(stage)),
            false => Ok(()),
        }
    }

    pub(crate) fn spent(&self, stage: &'static str) -> TimeLimit {
        TimeLimit {
            stage,
            seconds: self.seconds,
            elapsed: self.started.elapsed().as_secs_f64(),
        }
    }

    /// A stage's error, or the budget's when the stage stopped for it.
    pub(crate) fn stopped(&self, stage: &'static str, e: ScaffoldError) -> crate::Error {
        match e {
            ScaffoldError::TimeLimit => self.spent(stage).into(),
            other => other.into(),
        }
    }

    /// When selection must be done: the deadline, less the share kept for assembly.
    pub(crate) fn for_selection(&self) -> Instant {
        let keep = Duration::try_from_secs_f64(self.seconds * ASSEMBLY_SHARE).unwrap_or_default();
        self.deadline.checked_sub(keep).unwrap_or(self.deadline)
    }
}

/// The run's time limit passed before a model was found (`--time-limit`).
#[derive(Debug, thiserror::Error, PartialEq)]
#[error(
    "the time limit of {seconds} s passed in {stage} ({elapsed:.1} s elapsed): raise --time-limit, or raise the importance to model fewer planes"
)]
pub struct TimeLimit {
    /// The stage running when it passed.
    pub stage: &'static str,
    /// The limit.
    pub seconds: f64,
    /// Seconds elapsed when it was noticed.
    pub elapsed: f64,
}
