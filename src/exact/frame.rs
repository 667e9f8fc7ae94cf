//! The 2D frame of a plane and the predicates inside it.

use std::cmp::Ordering;

use super::filter::{Bounded, decide};
use super::number::{Number, Sign};
use super::plane::ExactPlane;
use super::point::ExactPoint;

/// A plane's 2D frame: drop the coordinate of the normal's largest
/// component (in absolute value; the first such axis on ties).
///
/// The projection is exact but not isometric. It keeps orientation as seen
/// from the side the normal points to: when the dropped component is
/// negative, the two kept coordinates are swapped. So a polygon that is
/// counter-clockwise seen from the normal side has positive 2D area, and
/// true 3D areas are 2D areas times [`Frame::area_factor`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The dropped axis.
    pub dropped: usize,
    /// The two kept axes, in 2D order (x of the frame, then y).
    pub kept: [usize; 2],
    area_factor: f64,
}

impl Frame {
    /// The frame of `plane`.
    pub fn of<N: Number>(plane: &ExactPlane<N>) -> Frame {
        let n = plane.normal();
        let magnitude = |c: &N| {
            if c.sign() == Sign::Negative {
                c.neg()
            } else {
                c.clone()
            }
        };
        let abs = [0, 1, 2].map(|i| magnitude(&n[i]));
        let dropped = (0..3).fold(0, |best, i| if abs[i] > abs[best] { i } else { best });
        let (u, v) = ((dropped + 1) % 3, (dropped + 2) % 3);
        let kept = if n[dropped].sign() == Sign::Negative {
            [v, u]
        } else {
            [u, v]
        };
        let f = n.map(|c| c.to_f64());
        let area_factor = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt() / f[dropped].abs();
        Frame {
            dropped,
            kept,
            area_factor,
        }
    }

    /// The 2D coordinates of a point (or a direction) of the plane.
    pub fn project<N: Number>(&self, p: &[N; 3]) -> [N; 2] {
        [p[self.kept[0]].clone(), p[self.kept[1]].clone()]
    }

    /// The 2D coordinates of a point.
    pub fn project_point<N: Number>(&self, p: &ExactPoint<N>) -> [N; 2] {
        self.project(&p.coords)
    }

    /// The 2D coordinates of an f64 point in this frame, for scores only
    /// (coverage, debug output): the same projection, in f64.
    pub fn project_f64(&self, p: &[f64; 3]) -> [f64; 2] {
        [p[self.kept[0]], p[self.kept[1]]]
    }

    /// `|n| / |n_dropped|`: a 2D area in this frame times this factor is the
    /// true 3D area (in f64: areas are scores, not topology).
    pub fn area_factor(&self) -> f64 {
        self.area_factor
    }
}

/// Twice the signed area of the closed ring of f64 2D `corners`
/// (counter-clockwise positive), a score, not a sign. Summed about the
/// first corner, so that a small face far from the origin (a 1e-8 m
/// building 18 m away, a 1 m face at national-grid coordinates) does not
/// lose its area to the cancellation of products of large coordinates.
pub fn twice_area_f64(corners: impl IntoIterator<Item = [f64; 2]>) -> f64 {
    let mut corners = corners.into_iter();
    let Some(o) = corners.next() else {
        return 0.0;
    };
    let mut twice = 0.0;
    let mut last = [0.0; 2];
    for c in corners {
        let p = [c[0] - o[0], c[1] - o[1]];
        twice += last[0] * p[1] - last[1] * p[0];
        last = p;
    }
    twice
}

/// The orientation of the 2D triangle `(a, b, c)`: positive when counter-clockwise.
pub fn orient2d<N: Number>(a: &[N; 2], b: &[N; 2], c: &[N; 2]) -> Sign {
    let (ux, uy) = (b[0].sub(&a[0]), b[1].sub(&a[1]));
    let (vx, vy) = (c[0].sub(&a[0]), c[1].sub(&a[1]));
    Sign::of(ux.mul(&vy).cmp(&uy.mul(&vx)))
}

/// The counter-clockwise angular order of two non-zero 2D directions,
/// measuring angles in `[0, 2π)` from the +x axis. Equal directions (same
/// sense, any length) compare `Equal`.
pub fn cmp_angle<N: Number>(a: &[N; 2], b: &[N; 2]) -> Ordering {
    let half = |d: &[N; 2]| match (d[1].sign(), d[0].sign()) {
        (Sign::Positive, _) | (Sign::Zero, Sign::Positive) => 0,
        _ => 1,
    };
    half(a).cmp(&half(b)).then_with(|| {
        let turn = a[0].mul(&b[1]).cmp(&a[1].mul(&b[0]));
        turn.reverse()
    })
}

/// A 2D point with its correctly rounded f64 coordinates.
pub type Point2<'a, N> = (&'a [N; 2], [f64; 2]);

/// A 2D direction with its correctly rounded f64 components.
pub type Direction2<'a, N> = (&'a [N; 2], [f64; 2]);

/// [`cmp_angle`], filtered: the same order. [`angle_half`] is exact (the
/// signs of the components), the turn between directions in the same half
/// is [`cmp_turn_filtered`].
pub fn cmp_angle_filtered<N: Number>(a: Direction2<'_, N>, b: Direction2<'_, N>) -> Ordering {
    angle_half(a.0)
        .cmp(&angle_half(b.0))
        .then_with(|| cmp_turn_filtered(a, b))
}

/// Which half of the turn the non-zero direction `d` lies in, as
/// [`cmp_angle`] splits it: 0 for angles in `[0, π)`, 1 for `[π, 2π)`.
/// [`cmp_angle_filtered`] is the order of this, then of
/// [`cmp_turn_filtered`]; a caller sorting many directions can compute it
/// once per direction.
pub fn angle_half<N: Number>(d: &[N; 2]) -> u8 {
    match (d[1].sign(), d[0].sign()) {
        (Sign::Positive, _) | (Sign::Zero, Sign::Positive) => 0,
        _ => 1,
    }
}

/// The order of two directions in the same half of the turn (see
/// [`angle_half`]): `Less` when `b` is counter-clockwise of `a`
/// (filtered).
pub fn cmp_turn_filtered<N: Number>(a: Direction2<'_, N>, b: Direction2<'_, N>) -> Ordering {
    let bounded = |d: &Direction2<'_, N>, i: usize| Bounded::rounded(d.1[i]);
    let turn = decide(
        || (bounded(&a, 0) * bounded(&b, 1) - bounded(&a, 1) * bounded(&b, 0)).sign(),
        || Sign::of(a.0[0].mul(&b.0[1]).cmp(&a.0[1].mul(&b.0[0]))),
    );
    match turn {
        Sign::Positive => Ordering::Less,
        Sign::Zero => Ordering::Equal,
        Sign::Negative => Ordering::Greater,
    }
}

/// The sign of twice the signed area enclosed by closed chains of 2D
/// segments `(p, q)` (a polygon's sides in order, or any set of closed
/// walks), `Σ p × q`, filtered: exact coordinates with their correctly
/// rounded f64. (The f64 sum is taken about the first segment's start,
/// so that the bound scales with the chains' size rather than their
/// distance from the origin; for closed chains the sum is the same.)
pub fn area_sign_filtered<'a, N: Number + 'a>(
    segments: impl Iterator<Item = (Point2<'a, N>, Point2<'a, N>)> + Clone,
) -> Sign {
    decide(
        || {
            let origin = segments.clone().next()?.0.1.map(Bounded::rounded);
            let local = |p: [f64; 2]| [0, 1].map(|i| Bounded::rounded(p[i]) - origin[i]);
            segments
                .clone()
                .fold(Bounded::exact(0.0), |acc, (p, q)| {
                    let ([px, py], [qx, qy]) = (local(p.1), local(q.1));
                    acc + (px * qy - py * qx)
                })
                .sign()
        },
        || {
            segments
                .clone()
                .fold(N::zero(), |acc, (p, q)| {
                    acc.add(&p.0[0].mul(&q.0[1]).sub(&p.0[1].mul(&q.0[0])))
                })
                .sign()
        },
    )
}

/// The sides of the closed polygon through `points`, for
/// [`area_sign_filtered`].
pub fn sides<'a, N: Number>(
    points: &'a [Point2<'a, N>],
) -> impl Iterator<Item = (Point2<'a, N>, Point2<'a, N>)> + Clone + 'a {
    (0..points.len()).map(move |k| (points[k], points[(k + 1) % points.len()]))
}

/// Whether two closed 2D segments `p q` and `a b` share a point (exact).
pub fn segments_meet<N: Number>(p: &[N; 2], q: &[N; 2], a: &[N; 2], b: &[N; 2]) -> bool {
    let (o1, o2, o3, o4) = (
        orient2d(p, q, a),
        orient2d(p, q, b),
        orient2d(a, b, p),
        orient2d(a, b, q),
    );
    if o1 != o2 && o3 != o4 && ![o1, o2, o3, o4].contains(&Sign::Zero) {
        return true;
    }
    let within = |s: &[N; 2], t: &[N; 2], x: &[N; 2]| {
        (0..2).all(|i| {
            s[i].clone().min(t[i].clone()) <= x[i] && x[i] <= s[i].clone().max(t[i].clone())
        })
    };
    (o1 == Sign::Zero && within(p, q, a))
        || (o2 == Sign::Zero && within(p, q, b))
        || (o3 == Sign::Zero && within(a, b, p))
        || (o4 == Sign::Zero && within(a, b, q))
}

/// Whether `q` lies inside the closed polygon through `points` (in order),
/// by the exact crossing number; `q` must not lie on the polygon.
pub fn inside_polygon<N: Number>(points: impl Iterator<Item = [N; 2]> + Clone, q: &[N; 2]) -> bool {
    let first = points.clone().next();
    let mut inside = false;
    let mut previous: Option<[N; 2]> = None;
    for r in points.chain(first) {
        if let Some(p) = previous {
            let (p_above, r_above) = (p[1] > q[1], r[1] > q[1]);
            if p_above != r_above {
                let turn = orient2d(&p, &r, q);
                if (r_above && turn == Sign::Positive) || (!r_above && turn == Sign::Negative) {
                    inside = !inside;
                }
            }
        }
        previous = Some(r);
    }
    inside
}
