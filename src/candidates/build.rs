//! The one switch between the two ways to candidate faces: the adaptive
//! convex partition ([`Extent::Local`], which builds its scaffold and its
//! facets together) or the scaffold of lines ([`Extent::Box`],
//! [`Extent::Vertices`]) and its per-plane arrangements.

use std::time::{Duration, Instant};

use crate::candidates::arrangement::{Candidates, arrange_within};
use crate::candidates::partition::{PartitionFigures, partition_within};
use crate::candidates::scaffold::{
    Extent, Scaffold, ScaffoldError, ScaffoldInput, ScaffoldParams, build_scaffold_within,
};
use crate::exact::Number;

/// A step of candidate construction: the partition, or the scaffold of
/// lines and then its arrangements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// The adaptive convex partition, scaffold and candidates together.
    Partition,
    /// The scaffold of lines.
    Scaffold,
    /// The per-plane arrangements of the scaffold of lines.
    Arrangements,
}

impl Step {
    /// The step's name in messages ("the time limit passed during …").
    pub fn name(self) -> &'static str {
        match self {
            Step::Partition => "partition",
            Step::Scaffold => "the scaffold",
            Step::Arrangements => "the arrangements",
        }
    }
}

/// The scaffold and the candidate faces of one input.
#[derive(Clone, Debug)]
pub struct Built<N> {
    /// The scaffold: every vertex, line and edge the candidates use.
    pub scaffold: Scaffold<N>,
    /// The candidate faces, with the fan of every edge.
    pub candidates: Candidates,
    /// The partition's figures ([`Extent::Local`] only).
    pub partition: Option<PartitionFigures>,
    /// The time the arrangements took (zero for the partition, which has
    /// no separate step).
    pub arrangements: Duration,
}

/// The scaffold and candidates of `input` by the method of
/// `params.extent`.
///
/// # Errors
/// The scaffold's or the partition's [`ScaffoldError`].
pub fn build_candidates<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
) -> Result<Built<N>, ScaffoldError> {
    build_candidates_within(input, params, None, &mut |_| {}).map_err(|(_, e)| e)
}

/// As [`build_candidates`], giving up with [`ScaffoldError::TimeLimit`]
/// once `deadline` has passed, and calling `starts` with each step as it
/// starts.
///
/// # Errors
/// The step that failed, with its [`ScaffoldError`].
pub fn build_candidates_within<N: Number>(
    input: &ScaffoldInput<N>,
    params: &ScaffoldParams,
    deadline: Option<Instant>,
    starts: &mut dyn FnMut(Step),
) -> Result<Built<N>, (Step, ScaffoldError)> {
    match params.extent {
        Extent::Local => {
            starts(Step::Partition);
            let (scaffold, candidates, figures) =
                partition_within(input, params, deadline).map_err(|e| (Step::Partition, e))?;
            Ok(Built {
                scaffold,
                candidates,
                partition: Some(figures),
                arrangements: Duration::ZERO,
            })
        }
        Extent::Box | Extent::Vertices => {
            starts(Step::Scaffold);
            let scaffold =
                build_scaffold_within(input, params, deadline).map_err(|e| (Step::Scaffold, e))?;
            starts(Step::Arrangements);
            let started = Instant::now();
            let candidates =
                arrange_within(&scaffold, deadline).map_err(|e| (Step::Arrangements, e))?;
            Ok(Built {
                scaffold,
                candidates,
                partition: None,
                arrangements: started.elapsed(),
            })
        }
    }
}
