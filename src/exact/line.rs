//! The line of two planes, and order along it.

use std::cmp::Ordering;

use super::filter::{Bounded, decide, dot3};
use super::number::{Number, Sign, cross, dot};
use super::plane::{ApproxPlane, ExactPlane};
use super::point::ExactPoint;

/// The line where two non-parallel planes meet.
///
/// Its direction is exactly the cross product of the two normals, and its
/// point where it crosses the coordinate plane `x_k = 0` of the axis `k`
/// of the direction's largest component (the first such axis on ties):
/// a point that depends on the line only, whose coordinates are quotients
/// by a 2 × 2 minor of the normals (smaller numbers than the foot of the
/// perpendicular from the origin, whose denominator is `|d|²`). Points
/// on it are not constructed here: the crossing of `line(a, b)` with a plane
/// `c` is [`triple_point`](super::triple_point)`(a, b, c)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Line<N> {
    planes: [ExactPlane<N>; 2],
    direction: [N; 3],
    point: ExactPoint<N>,
}

impl<N: Number> Line<N> {
    /// The line of planes `p` and `q`; None when they are parallel or coincide.
    pub fn of(p: &ExactPlane<N>, q: &ExactPlane<N>) -> Option<Self> {
        let direction = cross(&p.normal(), &q.normal());
        if direction.iter().all(Number::is_zero) {
            return None;
        }
        let magnitude = |c: &N| {
            if c.sign() == Sign::Negative {
                c.neg()
            } else {
                c.clone()
            }
        };
        let abs = direction.clone().map(|c| magnitude(&c));
        let k = (0..3).fold(0, |best, i| if abs[i] > abs[best] { i } else { best });
        // With x_k = 0, the planes leave a 2 × 2 system in x_i, x_j (i, j, k
        // cyclic) whose determinant p_i q_j − p_j q_i is d_k (Cramer).
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let ([pi, pj, pd], [qi, qj, qd]) = (
            [i, j, 3].map(|c| &p.coefficients()[c]),
            [i, j, 3].map(|c| &q.coefficients()[c]),
        );
        let mut coords = [N::zero(), N::zero(), N::zero()];
        coords[i] = qd.mul(pj).sub(&pd.mul(qj)).div(&direction[k]);
        coords[j] = pd.mul(qi).sub(&qd.mul(pi)).div(&direction[k]);
        let point = ExactPoint { coords };
        super::filter::note_construction();
        Some(Line {
            planes: [p.clone(), q.clone()],
            direction,
            point,
        })
    }

    /// The two planes, in the order given.
    pub fn planes(&self) -> &[ExactPlane<N>; 2] {
        &self.planes
    }

    /// The direction `n_p × n_q`.
    pub fn direction(&self) -> &[N; 3] {
        &self.direction
    }

    /// A point on the line.
    pub fn point(&self) -> &ExactPoint<N> {
        &self.point
    }

    /// Whether `p` lies exactly on the line.
    pub fn contains(&self, p: &ExactPoint<N>) -> bool {
        self.planes.iter().all(|plane| plane.contains(p))
    }

    /// The order of two points of the line along its direction: `Less` when
    /// `a` comes before `b`. A total order on the line's points (the
    /// projection onto the direction is injective there); for points off the
    /// line it orders their projections.
    pub fn cmp_along(&self, a: &ExactPoint<N>, b: &ExactPoint<N>) -> Ordering {
        debug_assert!(
            self.contains(a) && self.contains(b),
            "cmp_along needs points on the line"
        );
        dot(&self.direction, &a.coords).cmp(&dot(&self.direction, &b.coords))
    }

    /// [`Line::cmp_along`], filtered: `direction` is
    /// `filter::bounded3(self.direction())` and `a_approx`, `b_approx` are
    /// the points' `to_f64()`. The same answer ([`super::filter`]).
    pub fn cmp_along_filtered(
        &self,
        direction: &[Bounded; 3],
        (a, a_approx): (&ExactPoint<N>, [f64; 3]),
        (b, b_approx): (&ExactPoint<N>, [f64; 3]),
    ) -> Ordering {
        let sign = decide(
            || along_sign(direction, a_approx, b_approx),
            || Sign::of(self.cmp_along(a, b)),
        );
        sign_to_ordering(sign)
    }

    /// The order along the line of its point `p` and its crossing with
    /// `plane`, without constructing the crossing: `Less` when `p` comes
    /// first, `Equal` when `p` lies on the plane; None when the plane is
    /// parallel to the line (there is no crossing). Filtered as
    /// [`Line::cmp_along_filtered`], with `approx` = [`ApproxPlane::of`]
    /// the plane.
    ///
    /// Why it is exact: along `x(t) = x₀ + t·d`, the plane's value
    /// `n·x(t) + e` grows at the rate `d·n` and is zero at the crossing
    /// `t_c`, so its value at `p` is `(t_p − t_c)·(d·n)`.
    pub fn cmp_crossing(
        &self,
        direction: &[Bounded; 3],
        (plane, approx): (&ExactPlane<N>, &ApproxPlane),
        (p, p_approx): (&ExactPoint<N>, [f64; 3]),
    ) -> Option<Ordering> {
        let rate = self.rate(direction, (plane, approx));
        if rate == Sign::Zero {
            return None;
        }
        let value = plane.side_filtered(approx, p, p_approx);
        let before = if rate == Sign::Positive {
            value
        } else {
            value.flip()
        };
        Some(sign_to_ordering(before))
    }

    /// Whether `plane` crosses the line (is not parallel to it), filtered
    /// as [`Line::cmp_crossing`].
    pub fn crosses(&self, direction: &[Bounded; 3], plane: (&ExactPlane<N>, &ApproxPlane)) -> bool {
        self.rate(direction, plane) != Sign::Zero
    }

    /// The sign of `d·n`: how the plane's value changes along the line.
    fn rate(
        &self,
        direction: &[Bounded; 3],
        (plane, approx): (&ExactPlane<N>, &ApproxPlane),
    ) -> Sign {
        decide(
            || dot3(direction, &approx.normal_bounded()).sign(),
            || dot(&self.direction, &plane.normal()).sign(),
        )
    }

    /// Whether two lines are the same set of points (directions parallel,
    /// in either sense, and a common point).
    pub fn coincides(&self, other: &Line<N>) -> bool {
        cross(&self.direction, &other.direction)
            .iter()
            .all(Number::is_zero)
            && other.contains(&self.point)
    }
}

/// The sign of `d·a − d·b` from the rounded direction and points, when a
/// static bound proves it. Each of the six products is off by at most
/// about `3u` of its size (two rounded factors and the product) and the
/// five sums add `5u` of the total, so the computed value is within
/// `8u · Σ|products|` of the exact one; the bound takes `12u` (and 2^-1000
/// for values below the normal range), as [`ApproxPlane::side`] does.
fn along_sign(direction: &[Bounded; 3], a: [f64; 3], b: [f64; 3]) -> Option<Sign> {
    let d = direction.map(|c| c.value);
    let (da, db) = (
        [0, 1, 2].map(|i| d[i] * a[i]),
        [0, 1, 2].map(|i| d[i] * b[i]),
    );
    let value = (da[0] + da[1] + da[2]) - (db[0] + db[1] + db[2]);
    let magnitude: f64 = da.iter().chain(&db).map(|t| t.abs()).sum();
    let tiny = (d[0].abs() + d[1].abs() + d[2].abs() + 1.0) * f64::powi(2.0, -1000);
    super::filter::sign_beyond(value, 6.0 * f64::EPSILON * magnitude + tiny)
}

fn sign_to_ordering(sign: Sign) -> Ordering {
    match sign {
        Sign::Negative => Ordering::Less,
        Sign::Zero => Ordering::Equal,
        Sign::Positive => Ordering::Greater,
    }
}
