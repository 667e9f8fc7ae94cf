//! Floating-point filters in front of the exact predicates.
//!
//! A filter evaluates a predicate in f64 on the correctly rounded values of
//! its exact inputs, together with a bound on the distance between the f64
//! result and the exact one. When the f64 value lies farther from zero
//! than the bound, its sign is the exact sign and the filter answers;
//! otherwise it answers `None` and the caller decides exactly. So a filter
//! never decides a sign it cannot prove, and every answer, filtered or not,
//! is the exact one: outputs do not depend on whether filters run
//! ([`set_filters`]), only speed does. This is the scheme of CGAL's
//! filtered kernels (an interval per value) with a forward error bound
//! carried by each value ([`Bounded`]), as Shewchuk's predicates carry a
//! static one.
//!
//! The bound of every operation is computed in f64 and then enlarged by a
//! relative `8u` (`u = 2^-53`) and an absolute 2^-1022, which covers the
//! rounding of the bound's own arithmetic and values below the normal
//! range. A value or bound that is not finite never decides.
//!
//! **Counting.** Each filtered predicate counts, on its thread, whether
//! the filter decided it or the exact backend had to; [`triple_point`]
//! counts the exact points it constructs, and [`Line::of`] its line's
//! point (the point of its two planes and a coordinate plane). [`counted`] runs a closure and
//! returns what it counted on its thread (nested calls report their own
//! counts, not their caller's, so a stage that runs parts in parallel
//! measures each part where it runs and adds the results).
//!
//! [`triple_point`]: super::triple_point
//! [`Line::of`]: super::Line::of

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};

use super::number::{Number, Sign};

/// Half an ulp of 1: the unit roundoff of f64.
const U: f64 = f64::EPSILON / 2.0;
/// The relative enlargement of every computed bound.
const ENLARGE: f64 = 1.0 + 8.0 * U;
/// The absolute allowance added to every bound (values below the normal
/// range have absolute, not relative, rounding errors).
const TINY: f64 = f64::MIN_POSITIVE;

static FILTERS: AtomicBool = AtomicBool::new(true);

/// Turns the filters on (the default) or off for the whole process. Off,
/// every filtered predicate is decided by the exact backend. Results are
/// the same either way; this is for benchmarks and for the tests that
/// prove it.
pub fn set_filters(on: bool) {
    FILTERS.store(on, AtomicOrdering::Relaxed);
}

/// Whether the filters run.
pub fn filters_on() -> bool {
    FILTERS.load(AtomicOrdering::Relaxed)
}

/// What the exact kernel did: predicates the filter decided, predicates
/// decided exactly (filter off or inconclusive), exact points constructed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct KernelCounts {
    /// Filtered predicates answered in f64.
    pub filtered: u64,
    /// Filtered predicates that fell back to exact arithmetic.
    pub exact: u64,
    /// Exact points constructed: plane-triple points and lines' points.
    pub constructions: u64,
}

impl KernelCounts {
    /// The share of filtered predicates that fell back (0 when none ran).
    pub fn fallback_rate(&self) -> f64 {
        let all = self.filtered + self.exact;
        if all == 0 {
            0.0
        } else {
            self.exact as f64 / all as f64
        }
    }
}

impl std::ops::Add for KernelCounts {
    type Output = KernelCounts;
    fn add(self, other: KernelCounts) -> KernelCounts {
        KernelCounts {
            filtered: self.filtered + other.filtered,
            exact: self.exact + other.exact,
            constructions: self.constructions + other.constructions,
        }
    }
}

impl std::ops::AddAssign for KernelCounts {
    fn add_assign(&mut self, other: KernelCounts) {
        *self = *self + other;
    }
}

impl std::iter::Sum for KernelCounts {
    fn sum<I: Iterator<Item = KernelCounts>>(iter: I) -> KernelCounts {
        iter.fold(KernelCounts::default(), |a, b| a + b)
    }
}

thread_local! {
    static COUNTS: Cell<KernelCounts> = const {
        Cell::new(KernelCounts { filtered: 0, exact: 0, constructions: 0 })
    };
}

/// Runs `work` and returns what the kernel counted on this thread while
/// it ran (see the module docs; work `work` hands to other threads counts
/// there, inside its own [`counted`]).
pub fn counted<R>(work: impl FnOnce() -> R) -> (R, KernelCounts) {
    let outer = COUNTS.with(|c| c.replace(KernelCounts::default()));
    let result = work();
    let inner = COUNTS.with(|c| c.replace(outer));
    (result, inner)
}

/// Maps `items` in parallel (rayon), keeping their order, and credits the
/// kernel's counts of the work done on other threads to this one, so that
/// an enclosing [`counted`] reports all of it.
pub fn par_counted<I, R>(items: I, work: impl Fn(I::Item) -> R + Sync + Send) -> Vec<R>
where
    I: rayon::iter::IntoParallelIterator,
    I::Iter: rayon::iter::IndexedParallelIterator,
    R: Send,
{
    use rayon::iter::ParallelIterator;
    let (results, counts): (Vec<R>, Vec<KernelCounts>) = items
        .into_par_iter()
        .map(|item| counted(|| work(item)))
        .unzip();
    credit(counts.into_iter().sum());
    results
}

/// Adds counts measured elsewhere (by [`counted`] on other threads) to
/// this thread's, so that an enclosing [`counted`] reports them.
pub fn credit(counts: KernelCounts) {
    note(|c| *c += counts);
}

fn note(change: impl FnOnce(&mut KernelCounts)) {
    COUNTS.with(|c| {
        let mut counts = c.get();
        change(&mut counts);
        c.set(counts);
    });
}

/// Counts an exact construction.
pub(crate) fn note_construction() {
    note(|c| c.constructions += 1);
}

/// Decides a sign: the filter's when it is on and conclusive, else `exact`'s.
pub(crate) fn decide(
    filtered: impl FnOnce() -> Option<Sign>,
    exact: impl FnOnce() -> Sign,
) -> Sign {
    if filters_on()
        && let Some(sign) = filtered()
    {
        note(|c| c.filtered += 1);
        return sign;
    }
    note(|c| c.exact += 1);
    exact()
}

/// An f64 value with a bound on its distance from an exact value.
///
/// Built from an exact number ([`Bounded::of`]) or from the correctly
/// rounded f64 of one ([`Bounded::rounded`]), and combined by `+`, `−`
/// and `×`, each of which bounds its result's error from its operands'
/// bounds and its own rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounded {
    /// The f64 value.
    pub value: f64,
    /// `|value − exact| ≤ error`.
    pub error: f64,
}

impl Bounded {
    /// The f64 nearest to an exact number.
    pub fn of<N: Number>(x: &N) -> Bounded {
        Bounded::rounded(x.to_f64())
    }

    /// A value known to be the correctly rounded f64 of an exact number
    /// (as [`Number::to_f64`] gives it): off by at most half an ulp.
    pub fn rounded(value: f64) -> Bounded {
        Bounded {
            value,
            error: U * value.abs() * ENLARGE + TINY,
        }
    }

    /// An f64 that is exactly the value.
    pub fn exact(value: f64) -> Bounded {
        Bounded { value, error: 0.0 }
    }

    /// The exact value's sign when the bound proves it.
    pub fn sign(self) -> Option<Sign> {
        sign_beyond(self.value, self.error)
    }

    fn enlarged(value: f64, error: f64) -> Bounded {
        Bounded {
            value,
            error: (error + U * value.abs()) * ENLARGE + TINY,
        }
    }
}

impl std::ops::Add for Bounded {
    type Output = Bounded;
    fn add(self, other: Bounded) -> Bounded {
        Bounded::enlarged(self.value + other.value, self.error + other.error)
    }
}

impl std::ops::Sub for Bounded {
    type Output = Bounded;
    fn sub(self, other: Bounded) -> Bounded {
        Bounded::enlarged(self.value - other.value, self.error + other.error)
    }
}

impl std::ops::Mul for Bounded {
    type Output = Bounded;
    fn mul(self, other: Bounded) -> Bounded {
        let error = self.value.abs() * other.error
            + other.value.abs() * self.error
            + self.error * other.error;
        Bounded::enlarged(self.value * other.value, error)
    }
}

/// The sign of `value` when it lies farther than `bound` from zero (both
/// finite); None otherwise.
pub(crate) fn sign_beyond(value: f64, bound: f64) -> Option<Sign> {
    if !(value.is_finite() && bound.is_finite()) || value.abs() <= bound {
        None
    } else if value > 0.0 {
        Some(Sign::Positive)
    } else {
        Some(Sign::Negative)
    }
}

/// `u · v` with bounds.
pub fn dot3(u: &[Bounded; 3], v: &[Bounded; 3]) -> Bounded {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// The correctly rounded coordinates of an exact vector, with bounds.
pub fn bounded3<N: Number>(v: &[N; 3]) -> [Bounded; 3] {
    [0, 1, 2].map(|i| Bounded::of(&v[i]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Rational;

    fn r(text: &str) -> Rational {
        Rational::parse(text).unwrap()
    }

    #[test]
    fn a_bound_holds_where_f64_cancels() {
        // 1e16 + 1 − 1e16 is 0 in f64 but 1 exactly: the filter must not decide.
        let big = Bounded::of(&r("10000000000000000"));
        let one = Bounded::of(&r("1"));
        assert_eq!((big + one - big).sign(), None);
        // 3 − 1 is decided.
        assert_eq!((Bounded::of(&r("3")) - one).sign(), Some(Sign::Positive));
        // 1/3 · 3 − 1 is exactly 0: never decided.
        let third = Bounded::of(&r("1/3"));
        assert_eq!((third * Bounded::of(&r("3")) - one).sign(), None);
    }

    #[test]
    fn non_finite_values_never_decide() {
        let huge = Bounded::of(&r(&format!("1{}", "0".repeat(400))));
        assert_eq!(huge.sign(), None);
        assert_eq!((huge - huge).sign(), None);
    }

    #[test]
    fn par_counted_keeps_the_order_and_credits_every_worker() {
        let (squares, counts) = counted(|| {
            par_counted(0..1000usize, |i| {
                note_construction();
                i * i
            })
        });
        assert_eq!(squares, (0..1000usize).map(|i| i * i).collect::<Vec<_>>());
        assert_eq!(counts.constructions, 1000);
    }

    #[test]
    fn counted_reports_its_own_work_only() {
        let (_, outer) = counted(|| {
            note_construction();
            let (_, inner) = counted(|| {
                note_construction();
                note_construction();
            });
            assert_eq!(inner.constructions, 2);
            note_construction();
        });
        assert_eq!(outer.constructions, 2);
    }
}
