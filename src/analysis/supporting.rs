//! Coplanar regularisation (not in the thesis): important regions that lie
//! on one plane get one supporting plane.
//!
//! Refinement merges only regions that touch, so separate patches of one
//! true plane stay separate regions with nearly equal fitted planes: the
//! aligned roofs and facades of a row of houses, or a facade that a
//! protruding wing cuts in two. Given to the scaffold as they are, nearly
//! equal planes cut each other along lines at arbitrary places and give the
//! model two planes where there is one; the corners they should share do
//! not coincide.
//!
//! **The test.** A set of regions is coplanar when one plane fits them all
//! closely. That plane has the area-weighted mean of the regions' normals
//! and passes through the centroid of their vertices, each projected onto
//! its own region's plane; it must lie within [`Params::coplanar`](crate::pipeline::params::Params::coplanar) of each
//! region's plane in root-mean-square distance over that region's
//! vertices, and agree with each region's orientation. Projecting first
//! keeps a region's part as its own fit made it (the segmentation fits
//! planes to chosen faces only; see [`crate::analysis::segment`]). A free fit
//! (principal component analysis of the projected vertices) would tilt to
//! pass through parallel planes far apart: two flat roofs 10 m apart and
//! 0.3 m different in height would become one plane tilted by 1.7°, within
//! 0.05 of each. The RMS distance over a region's own vertices weighs an
//! offset and a tilt as the region sees them: two planes 1° apart that
//! agree at a house are metres apart across a city, and do not merge there.
//!
//! The default, a quarter of the mean edge length (a quarter of the
//! default distance threshold), is below what separates real planes the
//! segmentation resolves: the parallel roofs of a `twin` building, 0.44 m
//! apart at a 0.5 m threshold, stay two planes (their merged plane is
//! 0.22 m from each); noisy fits of one plane differ by far less.
//! `coplanar = { absolute = 0 }` turns regularisation off.
//!
//! **Clustering.** Regions are taken in decreasing area (ties by node
//! index); each joins the class it fits best (least worst RMS distance of
//! the class's members and itself from the merged plane) among those that
//! pass the test with it, or starts a class. Every member is tested against
//! the class's merged plane, so a class cannot drift by chaining. Each pass
//! tries the classes whose normal is within [`Params::merge_angle_degrees`](crate::pipeline::params::Params::merge_angle_degrees)
//! of the region's, so the cost is O(R · C · m) for R regions, C classes
//! and m members a class has.
//!
//! **Opposite sides of one plane.** A class never takes a region facing
//! the other way, but two classes facing opposite ways may share a plane:
//! the two sides of a slab too thin to model, such as the wall two parts
//! of a building share, which CAD and LoD2 meshes give both ways (fitted
//! to different extents, a Den Haag building's sides of one wall are
//! 0.0017° and 0.1 mm apart). Given as two planes, they make the model a
//! slit 0.1 mm wide, which no file's rounding keeps; given as one exact
//! plane (the second oriented as the reverse of the first), they make one
//! wall or none. Classes are taken in decreasing area, and each pairs with
//! the unpaired opposite class whose members, with its own, lie closest to
//! one plane, when all lie within [`Params::opposite_coplanar`](crate::pipeline::params::Params::opposite_coplanar)
//! of it (the same RMS test as above). Its default, a tenth of
//! `coplanar`, keeps the two sides of any slab more than a twentieth of
//! the mean edge length thick: a real parapet or thin wall is modelled.

use crate::analysis::pca::Moments;
use crate::analysis::segment::FittedPlane;
use crate::geometry::vector::{add, dot, sub};
use crate::mesh::{FaceId, Point3, TriangleMesh};

/// One region as regularisation sees it.
pub(crate) struct Member<'a> {
    /// Its fitted plane (unit normal, oriented like its faces).
    pub plane: FittedPlane,
    /// Its area.
    pub area: f64,
    /// Its faces.
    pub faces: &'a [FaceId],
}

/// Moments of a region's vertices projected onto its plane, relative to an origin.
struct Projected {
    moments: Moments,
    /// The region's normal times its area (the class's orientation).
    weighted_normal: Point3,
}

/// What [`supporting_planes`] gives.
pub(crate) struct Supporting {
    /// One plane per class, in order of the class's first member by index.
    pub planes: Vec<FittedPlane>,
    /// Each member's class.
    pub class_of: Vec<usize>,
    /// How many planes were snapped to exactly vertical or horizontal.
    pub snapped: usize,
    /// How many pairs of classes facing opposite ways share one plane.
    pub opposite_pairs: usize,
}

/// The tolerances of [`supporting_planes`].
pub(crate) struct Tolerances {
    /// RMS distance within which regions facing one way share a plane (0: none do).
    pub coplanar: f64,
    /// RMS distance within which classes facing opposite ways (the two
    /// sides of a slab too thin to model) share a plane (0: none do).
    pub opposite: f64,
    /// Classes are compared only with normals within this angle (or of
    /// its negation, for opposite ones).
    pub merge_angle_degrees: f64,
    /// Normals within this angle of horizontal or vertical are snapped (0: none are).
    pub snap_degrees: f64,
}

/// A class of members: their indices, summed moments and area-weighted normal.
type Class = (Vec<usize>, Moments, Point3);

/// The supporting planes of `members` and each member's class. A
/// coplanar tolerance of 0 gives every member a class of its own, with its
/// own plane. Two classes facing opposite ways whose planes agree within
/// the opposite tolerance (the two sides of a wall between two parts of a
/// building, fitted to slightly different extents) are given one plane,
/// oriented each its own way, so that the scaffold sees one exact plane
/// and no sliver between two. Then each plane whose normal is within the
/// snap angle of horizontal (a wall) or of vertical (a flat roof or floor)
/// is snapped: its normal's vertical component, or both horizontal ones,
/// become exactly zero, and the plane passes through the centroid of its
/// regions' projected vertices.
pub(crate) fn supporting_planes(
    mesh: &TriangleMesh,
    members: &[Member],
    tolerances: &Tolerances,
) -> Supporting {
    let origin = crate::mesh::bounding_box(&mesh.positions).centre();
    let projected: Vec<Projected> = members.iter().map(|m| project(mesh, m, origin)).collect();
    let near = tolerances.merge_angle_degrees.to_radians().cos();
    let tolerance = tolerances.coplanar;
    let mut order: Vec<usize> = (0..members.len()).collect();
    order.sort_by(|&a, &b| members[b].area.total_cmp(&members[a].area).then(a.cmp(&b)));

    let mut classes: Vec<Class> = Vec::new();
    for &m in &order {
        let own = &projected[m];
        let mut best: Option<(f64, usize)> = None;
        let tried = if tolerance > 0.0 { classes.len() } else { 0 };
        for (c, (list, moments, normal)) in classes.iter().enumerate().take(tried) {
            if dot(unit(*normal), members[m].plane.normal) <= near {
                continue;
            }
            let merged_moments = moments.merged(&own.moments);
            let merged_normal = add(*normal, own.weighted_normal);
            let Some(plane) = fit(&merged_moments, merged_normal) else {
                continue;
            };
            let worst = list
                .iter()
                .chain(std::iter::once(&m))
                .map(|&i| deviation(&projected[i], &members[i].plane, &plane))
                .fold(0.0, f64::max);
            if worst <= tolerance && best.is_none_or(|(b, _)| worst < b) {
                best = Some((worst, c));
            }
        }
        match best {
            Some((_, c)) => {
                let class = &mut classes[c];
                class.0.push(m);
                class.1 = class.1.merged(&own.moments);
                class.2 = add(class.2, own.weighted_normal);
            }
            None => classes.push((vec![m], own.moments, own.weighted_normal)),
        }
    }

    // Classes in order of their first member.
    for class in &mut classes {
        class.0.sort_unstable();
    }
    classes.sort_by_key(|c| c.0[0]);
    let mut class_of = vec![0; members.len()];
    for (c, (list, _, _)) in classes.iter().enumerate() {
        list.iter().for_each(|&m| class_of[m] = c);
    }
    let partner = opposite_partners(&classes, &projected, members, near, tolerances.opposite);

    // Each class's plane (a class of one keeps its member's), then snapped;
    // the second of a pair takes the first's plane reversed.
    let mut snapped = 0;
    let mut planes: Vec<Option<FittedPlane>> = vec![None; classes.len()];
    for (c, (list, moments, normal)) in classes.iter().enumerate() {
        let (plane, moments) = match partner[c] {
            Some(p) if p < c => continue,
            Some(p) => {
                let merged = moments.merged(&classes[p].1);
                let local = fit(&merged, sub(*normal, classes[p].2))
                    .expect("a pair that passed the test has a plane");
                (global(&local, origin), merged)
            }
            None => match list.as_slice() {
                [single] => (members[*single].plane, *moments),
                _ => {
                    let local =
                        fit(moments, *normal).expect("a class that passed the test has a plane");
                    (global(&local, origin), *moments)
                }
            },
        };
        let centroid = moments.centroid().map(|c| add(c, origin));
        let plane = match centroid.and_then(|c| snap(&plane, c, tolerances.snap_degrees)) {
            Some(s) => {
                snapped += 1 + usize::from(partner[c].is_some());
                s
            }
            None => plane,
        };
        planes[c] = Some(plane);
        if let Some(p) = partner[c] {
            planes[p] = Some(FittedPlane {
                normal: plane.normal.map(|x| -x),
                offset: -plane.offset,
            });
        }
    }
    Supporting {
        planes: planes
            .into_iter()
            .map(|p| p.expect("every class has a plane"))
            .collect(),
        class_of,
        snapped,
        opposite_pairs: partner.iter().flatten().count() / 2,
    }
}

/// For each class, the class facing the opposite way it shares a plane
/// with: classes are taken in decreasing area (ties by index), and each
/// pairs with the unpaired one whose members, with the first's, lie
/// closest to one plane (least worst RMS distance, each member from the
/// plane oriented its way), if that is within `tolerance`.
fn opposite_partners(
    classes: &[Class],
    projected: &[Projected],
    members: &[Member],
    near: f64,
    tolerance: f64,
) -> Vec<Option<usize>> {
    let mut partner = vec![None; classes.len()];
    if tolerance <= 0.0 {
        return partner;
    }
    let area = |c: &Class| c.0.iter().map(|&m| members[m].area).sum::<f64>();
    let mut order: Vec<usize> = (0..classes.len()).collect();
    order.sort_by(|&a, &b| {
        area(&classes[b])
            .total_cmp(&area(&classes[a]))
            .then(a.cmp(&b))
    });
    for (i, &a) in order.iter().enumerate() {
        if partner[a].is_some() {
            continue;
        }
        let (first, moments, normal) = &classes[a];
        let mut best: Option<(f64, usize)> = None;
        for &b in &order[i + 1..] {
            let (second, other_moments, other_normal) = &classes[b];
            if partner[b].is_some() || dot(unit(*normal), unit(*other_normal)) >= -near {
                continue;
            }
            let Some(plane) = fit(&moments.merged(other_moments), sub(*normal, *other_normal))
            else {
                continue;
            };
            let reversed = LocalPlane {
                normal: plane.normal.map(|x| -x),
                offset: -plane.offset,
            };
            let worst = first
                .iter()
                .map(|&m| deviation(&projected[m], &members[m].plane, &plane))
                .chain(
                    second
                        .iter()
                        .map(|&m| deviation(&projected[m], &members[m].plane, &reversed)),
                )
                .fold(0.0, f64::max);
            if worst <= tolerance && best.is_none_or(|(w, _)| worst < w) {
                best = Some((worst, b));
            }
        }
        if let Some((_, b)) = best {
            partner[a] = Some(b);
            partner[b] = Some(a);
        }
    }
    partner
}

/// A plane relative to `origin` in absolute coordinates.
fn global(local: &LocalPlane, origin: Point3) -> FittedPlane {
    FittedPlane {
        normal: local.normal,
        offset: local.offset - dot(local.normal, origin),
    }
}

/// `plane` snapped to a vertical or horizontal plane through `centroid`
/// when its normal is within `degrees` of horizontal or vertical (and not
/// already exactly so); `None` otherwise.
fn snap(plane: &FittedPlane, centroid: Point3, degrees: f64) -> Option<FittedPlane> {
    if degrees <= 0.0 {
        return None;
    }
    let [x, y, z] = plane.normal;
    let sine = degrees.to_radians().sin();
    let normal = if z.abs() <= sine && z != 0.0 {
        let length = (x * x + y * y).sqrt();
        [x / length, y / length, 0.0]
    } else if z.abs() >= degrees.to_radians().cos() && (x != 0.0 || y != 0.0) {
        [0.0, 0.0, z.signum()]
    } else {
        return None;
    };
    Some(FittedPlane {
        normal,
        offset: -dot(normal, centroid),
    })
}

/// A plane in coordinates relative to the origin.
struct LocalPlane {
    normal: Point3,
    offset: f64,
}

fn project(mesh: &TriangleMesh, member: &Member, origin: Point3) -> Projected {
    let mut vertices: Vec<_> = member
        .faces
        .iter()
        .flat_map(|f| mesh.triangles[f.index()])
        .collect();
    vertices.sort_unstable();
    vertices.dedup();
    let n = member.plane.normal;
    let local_offset = member.plane.offset + dot(n, origin);
    let mut moments = Moments::default();
    for v in vertices {
        let p = sub(mesh.positions[v.index()], origin);
        let d = dot(n, p) + local_offset;
        moments.add([0, 1, 2].map(|i| p[i] - d * n[i]));
    }
    Projected {
        moments,
        weighted_normal: n.map(|c| c * member.area),
    }
}

/// The plane of normal `weighted_normal` (normalised) through the
/// centroid of `moments`; `None` without points or for a zero normal.
fn fit(moments: &Moments, weighted_normal: Point3) -> Option<LocalPlane> {
    let length = dot(weighted_normal, weighted_normal).sqrt();
    let centroid = moments.centroid()?;
    (length > 0.0).then(|| {
        let normal = weighted_normal.map(|c| c / length);
        LocalPlane {
            normal,
            offset: -dot(normal, centroid),
        }
    })
}

/// RMS distance of a member's projected vertices from `plane`, or infinity
/// when the plane faces the other way.
fn deviation(projected: &Projected, own: &FittedPlane, plane: &LocalPlane) -> f64 {
    if dot(own.normal, plane.normal) <= 0.0 {
        return f64::INFINITY;
    }
    projected
        .moments
        .mean_square_distance(plane.normal, plane.offset)
        .sqrt()
}

fn unit(v: Point3) -> Point3 {
    let length = dot(v, v).sqrt();
    if length > 0.0 {
        v.map(|c| c / length)
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 square with corner `(x, y, z)`, facing up or down, whose
    /// region's fitted plane passes through the square's centre raised by
    /// `lift` and is tilted by `tilt` radians about the x axis.
    struct Square {
        corner: Point3,
        up: bool,
        lift: f64,
        tilt: f64,
    }

    fn flat(corner: Point3) -> Square {
        Square {
            corner,
            up: true,
            lift: 0.0,
            tilt: 0.0,
        }
    }

    impl Square {
        fn plane(&self) -> FittedPlane {
            let s = if self.up { 1.0 } else { -1.0 };
            let normal = [0.0, s * self.tilt.sin(), s * self.tilt.cos()];
            let [x, y, z] = self.corner;
            let centre = [x + 1.0, y + 1.0, z + self.lift];
            FittedPlane {
                normal,
                offset: -dot(normal, centre),
            }
        }

        fn add_to(&self, mesh: &mut TriangleMesh) -> Vec<FaceId> {
            let base = mesh.positions.len() as u32;
            let [x, y, z] = self.corner;
            for (dx, dy) in [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)] {
                mesh.positions.push([x + dx, y + dy, z]);
            }
            let v = |i: u32| crate::mesh::VertexId(base + i);
            let first = mesh.triangles.len() as u32;
            if self.up {
                mesh.triangles
                    .extend([[v(0), v(1), v(2)], [v(0), v(2), v(3)]]);
            } else {
                mesh.triangles
                    .extend([[v(0), v(2), v(1)], [v(0), v(3), v(2)]]);
            }
            vec![FaceId(first), FaceId(first + 1)]
        }
    }

    fn tolerances(coplanar: f64, opposite: f64, snap_degrees: f64) -> Tolerances {
        Tolerances {
            coplanar,
            opposite,
            merge_angle_degrees: 10.0,
            snap_degrees,
        }
    }

    /// What regularisation makes of regions on `squares`.
    fn supporting(squares: &[Square], tolerances: &Tolerances) -> Supporting {
        let mut mesh = TriangleMesh::default();
        let faces: Vec<Vec<FaceId>> = squares.iter().map(|s| s.add_to(&mut mesh)).collect();
        let members: Vec<Member> = squares
            .iter()
            .zip(&faces)
            .map(|(s, f)| Member {
                plane: s.plane(),
                area: 4.0,
                faces: f,
            })
            .collect();
        supporting_planes(&mesh, &members, tolerances)
    }

    /// The supporting planes of regions on `squares`, and each one's class.
    fn classes(squares: &[Square], tolerance: f64) -> (Vec<FittedPlane>, Vec<usize>) {
        let s = supporting(squares, &tolerances(tolerance, 0.0, 0.0));
        (s.planes, s.class_of)
    }

    #[test]
    fn near_vertical_and_near_horizontal_planes_snap_to_exact_ones() {
        let members = |normal: Point3| {
            let n = (dot(normal, normal)).sqrt();
            let normal = normal.map(|c| c / n);
            // Four points on the plane through (1, 2, 3).
            let mut mesh = TriangleMesh::default();
            let u = if normal[2].abs() < 0.9 {
                [0.0, 0.0, 1.0]
            } else {
                [1.0, 0.0, 0.0]
            };
            let u = sub(u, normal.map(|c| c * dot(u, normal)));
            let un = dot(u, u).sqrt();
            let u = u.map(|c| c / un);
            let v = [
                normal[1] * u[2] - normal[2] * u[1],
                normal[2] * u[0] - normal[0] * u[2],
                normal[0] * u[1] - normal[1] * u[0],
            ];
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                mesh.positions
                    .push([0, 1, 2].map(|i| [1.0, 2.0, 3.0][i] + a * u[i] + b * v[i]));
            }
            mesh.triangles = vec![[0, 1, 2], [0, 2, 3]]
                .into_iter()
                .map(|t: [u32; 3]| t.map(crate::mesh::VertexId))
                .collect();
            let plane = FittedPlane {
                normal,
                offset: -dot(normal, [1.0, 2.0, 3.0]),
            };
            (mesh, plane)
        };
        let faces = [FaceId(0), FaceId(1)];
        for (normal, snaps, expected) in [
            ([1.0, 0.0, 0.01], true, [1.0, 0.0, 0.0]), // a wall 0.57° off
            ([0.01, 0.0, -1.0], true, [0.0, 0.0, -1.0]), // a floor 0.57° off
            ([1.0, 0.0, 0.05], false, [0.0; 3]),       // 2.9° off: left alone
            ([0.6, 0.8, 0.0], false, [0.0; 3]),        // exactly vertical already
        ] {
            let (mesh, plane) = members(normal);
            let member = Member {
                plane,
                area: 4.0,
                faces: &faces,
            };
            let Supporting {
                planes, snapped, ..
            } = supporting_planes(
                &mesh,
                std::slice::from_ref(&member),
                &tolerances(0.0, 0.0, 1.0),
            );
            assert_eq!(snapped == 1, snaps, "{normal:?}");
            if snaps {
                assert_eq!(planes[0].normal, expected);
                // Through the centroid (1, 2, 3) of the projected corners.
                assert!((dot(expected, [1.0, 2.0, 3.0]) + planes[0].offset).abs() < 1e-12);
            } else {
                assert_eq!(planes[0], plane);
            }
        }
        // Off by default: nothing snaps at 0°.
        let (mesh, plane) = members([1.0, 0.0, 0.01]);
        let member = Member {
            plane,
            area: 4.0,
            faces: &faces,
        };
        let tolerances = tolerances(0.0, 0.0, 0.0);
        assert_eq!(supporting_planes(&mesh, &[member], &tolerances).snapped, 0);
    }

    #[test]
    fn separate_patches_of_one_plane_share_a_supporting_plane() {
        // Two noisy fits of z = 1, 10 apart: 0.5° and 0.3° off, 3 mm high and low.
        let squares = [
            Square {
                lift: 0.003,
                tilt: 0.5f64.to_radians(),
                ..flat([0.0, 0.0, 1.0])
            },
            Square {
                lift: -0.003,
                tilt: -0.3f64.to_radians(),
                ..flat([0.0, 10.0, 1.0])
            },
        ];
        let (planes, class) = classes(&squares, 0.05);
        assert_eq!((planes.len(), class), (1, vec![0, 0]));
        let n = planes[0].normal;
        let angle = n[2].acos().to_degrees();
        assert!(n[2] > 0.0 && (angle - 0.1).abs() < 1e-9, "{n:?}");
        assert!(planes[0].distance([1.0, 6.0, 1.0]).abs() < 0.01);
    }

    #[test]
    fn parallel_planes_further_apart_than_the_tolerance_stay_apart() {
        // A twin's roofs: 0.44 apart, so a plane between is 0.22 from each.
        let squares = [flat([0.0, 0.0, 1.0]), flat([0.0, 2.0, 1.44])];
        let own: Vec<FittedPlane> = squares.iter().map(Square::plane).collect();
        assert_eq!(classes(&squares, 0.125), (own, vec![0, 1]));
        // A tolerance above half the distance merges them.
        assert_eq!(classes(&squares, 0.25).1, vec![0, 0]);
    }

    #[test]
    fn flat_roofs_far_apart_at_different_heights_are_not_tilted_into_one() {
        // A free fit through both would tilt by 1.7° and lie within 0.05 of each.
        let squares = [flat([0.0, 0.0, 1.0]), flat([0.0, 10.0, 1.3])];
        assert_eq!(classes(&squares, 0.125).1, vec![0, 1]);
    }

    #[test]
    fn opposite_orientations_never_merge() {
        // The two sides of a slab 1 mm thick are never one class (with the
        // opposite tolerance they may share a plane: the next test).
        let squares = [
            flat([0.0, 0.0, 1.0]),
            Square {
                up: false,
                ..flat([0.0, 0.0, 0.999])
            },
        ];
        let (planes, class) = classes(&squares, 1.0);
        assert_eq!((planes.len(), class), (2, vec![0, 1]));
    }

    #[test]
    fn the_two_sides_of_a_wall_too_thin_to_model_share_one_plane() {
        // The wall two parts of a building share, fitted from each side:
        // 0.1 mm apart and 0.002° off.
        let sides = |gap: f64| {
            [
                flat([0.0, 0.0, 1.0]),
                Square {
                    up: false,
                    lift: gap,
                    tilt: 0.002f64.to_radians(),
                    ..flat([0.0, 0.0, 1.0])
                },
            ]
        };
        let classes_with = |squares: &[Square], opposite: f64| {
            supporting(squares, &tolerances(0.05, opposite, 0.0))
        };
        let thin = classes_with(&sides(1e-4), 0.0125);
        assert_eq!(
            (thin.class_of.as_slice(), thin.opposite_pairs),
            ([0, 1].as_slice(), 1)
        );
        let [a, b] = [thin.planes[0], thin.planes[1]];
        assert_eq!(b.normal, a.normal.map(|x| -x));
        assert_eq!(b.offset, -a.offset);
        assert!(a.normal[2] > 0.0 && a.distance([1.0, 1.0, 1.0]).abs() < 1e-4);
        // Off at 0, and a slab 0.2 thick keeps its two sides.
        let own: Vec<FittedPlane> = sides(1e-4).iter().map(Square::plane).collect();
        assert_eq!(classes_with(&sides(1e-4), 0.0).planes, own);
        let slab = classes_with(&sides(-0.2), 0.0125);
        assert_eq!(slab.opposite_pairs, 0);
        assert_eq!(slab.planes, sides(-0.2).map(|s| s.plane()));
    }

    #[test]
    fn a_class_does_not_drift_by_chaining() {
        // Each neighbour pair is within the tolerance of a plane between
        // them, but the first and the last are not.
        let squares = [0.0, 0.1, 0.2].map(|z| flat([0.0, 0.0, z]));
        let (planes, class) = classes(&squares, 0.08);
        assert_eq!(class, vec![0, 0, 1]);
        assert!((planes[0].distance([0.0, 0.0, 0.05])).abs() < 1e-9);
        assert_eq!(planes[1], squares[2].plane());
    }

    #[test]
    fn a_zero_tolerance_keeps_every_plane() {
        let squares = [flat([0.0, 0.0, 1.0]), flat([5.0, 0.0, 1.0])];
        let own: Vec<FittedPlane> = squares.iter().map(Square::plane).collect();
        assert_eq!(classes(&squares, 0.0), (own, vec![0, 1]));
        assert_eq!(classes(&squares, 1e-9).1, vec![0, 0]);
    }

    #[test]
    fn the_test_weighs_a_tilt_by_the_distance_between_the_regions() {
        // Planes 1° apart through (1, 1, 1): a patch 3 away agrees with
        // the first's plane, one 40 away does not (0.7 off).
        let tilted = |y: f64| Square {
            tilt: 1f64.to_radians(),
            lift: (y * 1f64.to_radians().tan()),
            ..flat([0.0, y, 1.0])
        };
        assert_eq!(
            classes(&[flat([0.0, 0.0, 1.0]), tilted(3.0)], 0.05).1,
            vec![0, 0]
        );
        assert_eq!(
            classes(&[flat([0.0, 0.0, 1.0]), tilted(40.0)], 0.05).1,
            vec![0, 1]
        );
    }
}
