//! Procedural buildings: the kinds of `structura synth --kind`.
//!
//! Every kind is built from a [`Dimensions`] value as loose planar
//! polygons whose shared corners are computed by the same expressions (so
//! they are bit-identical), then turned into a closed model by
//! [`PolygonalModel::from_polygons`]. Parts other than the main block
//! (annexes, chimneys, dormers, parapets, the second building of `twin`
//! and `pair`) are sized by fixed fractions of the main block, documented
//! on each [`Kind`].

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::rng::{Purpose, Stream};
use super::{ModelError, SynthError};
use crate::io::model::{Polygon3, PolygonalModel};
use crate::mesh::Point3;

/// A procedural building kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// A box with a flat roof at the eave height.
    Box,
    /// A gable roof, ridge along the length (x) at the ridge height.
    Gable,
    /// A hip roof: four slopes of equal pitch; needs length > width.
    Hip,
    /// A mono-pitch roof rising from the eave height (y = 0) to the ridge height (y = width).
    Shed,
    /// A gable main block with a lower gable annex (0.6 width wide, 0.8 width
    /// long, eaves at 0.7 of the main eave) flush with its west end.
    LGable,
    /// A hip main block with a lower annex, hipped at its free end, flush with its west end.
    LHip,
    /// As `l-gable`, with the annex centred on the main block's north side.
    TGable,
    /// As `l-hip`, with the annex centred on the main block's north side.
    THip,
    /// A flat roof at the eave height inside a parapet 0.1 width thick and 0.1 eave high.
    Parapet,
    /// A gable house with a chimney through the south slope (rising
    /// 0.15 width above the ridge) and a flat-roofed dormer on the north slope.
    ChimneyDormer,
    /// Two gable buildings touching along a wall: the second 0.8 length
    /// long, eaves at 0.75 of the first's, same pitch. One closed surface.
    Twin,
    /// Two buildings 0.5 width apart: a gable house and a hip house of the same size.
    Pair,
    /// `count` houses of the other kinds placed apart on flat ground
    /// ([`district`]); not in [`Kind::ALL`], which lists single buildings.
    District,
}

impl Kind {
    /// Every single-building kind, in the order of the documentation
    /// ([`Kind::District`] is made of them).
    pub const ALL: [Kind; 12] = [
        Kind::Box,
        Kind::Gable,
        Kind::Hip,
        Kind::Shed,
        Kind::LGable,
        Kind::LHip,
        Kind::TGable,
        Kind::THip,
        Kind::Parapet,
        Kind::ChimneyDormer,
        Kind::Twin,
        Kind::Pair,
    ];

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Box => "box",
            Kind::Gable => "gable",
            Kind::Hip => "hip",
            Kind::Shed => "shed",
            Kind::LGable => "l-gable",
            Kind::LHip => "l-hip",
            Kind::TGable => "t-gable",
            Kind::THip => "t-hip",
            Kind::Parapet => "parapet",
            Kind::ChimneyDormer => "chimney-dormer",
            Kind::Twin => "twin",
            Kind::Pair => "pair",
            Kind::District => "district",
        }
    }

    fn needs_long_footprint(self) -> bool {
        matches!(self, Kind::Hip | Kind::LHip | Kind::THip | Kind::Pair)
    }

    fn is_pitched(self) -> bool {
        !matches!(self, Kind::Box | Kind::Parapet)
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Kind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Kind::ALL
            .into_iter()
            .chain([Kind::District])
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown building kind '{s}'"))
    }
}

/// The main block's size, in model units (metres for the defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dimensions {
    /// Footprint extent along x.
    pub length: f64,
    /// Footprint extent along y; at most `length` (less for hip roofs).
    pub width: f64,
    /// Eave height (the flat roof's height for `box` and `parapet`).
    pub eave: f64,
    /// Ridge height (the high side of `shed`); above `eave` for pitched
    /// roofs, ignored for flat ones. The pitch is `(ridge - eave) / (width / 2)`.
    pub ridge: f64,
}

impl Default for Dimensions {
    /// A 12 × 8 m house, eaves at 3 m, ridge at 6 m.
    fn default() -> Self {
        Self {
            length: 12.0,
            width: 8.0,
            eave: 3.0,
            ridge: 6.0,
        }
    }
}

impl Dimensions {
    /// Random dimensions: length 8–20, width 5–12 (at most 0.8 length),
    /// eaves 2.5–6.5, pitch 0.35–1.0.
    pub(crate) fn random(rng: &mut Stream) -> Self {
        let length = rng.uniform(8.0, 20.0);
        let width = rng.uniform(5.0, 12.0).min(0.8 * length);
        let eave = rng.uniform(2.5, 6.5);
        let ridge = eave + width / 2.0 * rng.uniform(0.35, 1.0);
        Self {
            length,
            width,
            eave,
            ridge,
        }
    }

    /// Checks the dimensions for `kind`.
    ///
    /// # Errors
    /// [`SynthError::InvalidParams`] naming the offending value.
    pub fn validate(&self, kind: Kind) -> Result<(), SynthError> {
        let bad = |m: String| Err(SynthError::InvalidParams(m));
        let all = [self.length, self.width, self.eave, self.ridge];
        if all.iter().any(|v| !v.is_finite()) || self.length <= 0.0 || self.width <= 0.0 {
            return bad(format!("dimensions must be finite and positive: {self:?}"));
        }
        if self.eave <= 0.0 {
            return bad(format!("eave height {} must be positive", self.eave));
        }
        if self.width > self.length {
            return bad(format!(
                "width {} exceeds length {} (the ridge runs along the length)",
                self.width, self.length
            ));
        }
        if kind.needs_long_footprint() && self.width >= self.length {
            return bad(format!("a {kind} roof needs length > width"));
        }
        if kind.is_pitched() && self.ridge <= self.eave {
            return bad(format!(
                "ridge height {} must exceed eave height {} for a {kind} roof",
                self.ridge, self.eave
            ));
        }
        Ok(())
    }
}

/// The roof of a rectangular block.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Roof {
    Flat,
    /// Ridge along x.
    GableX,
    /// Ridge along y.
    GableY,
    /// Hip roof, ridge along x.
    HipX,
    /// Ridge along y, hipped at the y1 end only.
    HalfHipY,
    /// Rising from y0 (eave) to y1 (ridge).
    Shed,
}

/// A rectangular block `[x0, x1] × [y0, y1]` standing on z = 0.
#[derive(Clone, Copy, Debug)]
struct Block {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    eave: f64,
    ridge: f64,
    roof: Roof,
}

/// The sides of a block, each walked counter-clockwise seen from above.
#[derive(Clone, Copy, PartialEq)]
enum Side {
    South,
    East,
    North,
    West,
}

const SIDES: [Side; 4] = [Side::South, Side::East, Side::North, Side::West];

fn p(x: f64, y: f64, z: f64) -> Point3 {
    [x, y, z]
}

impl Block {
    fn xm(&self) -> f64 {
        (self.x0 + self.x1) / 2.0
    }

    fn ym(&self) -> f64 {
        (self.y0 + self.y1) / 2.0
    }

    /// The side's ground corners `(a, b)`, counter-clockwise from above.
    fn corners(&self, side: Side) -> ([f64; 2], [f64; 2]) {
        let (x0, x1, y0, y1) = (self.x0, self.x1, self.y0, self.y1);
        match side {
            Side::South => ([x0, y0], [x1, y0]),
            Side::East => ([x1, y0], [x1, y1]),
            Side::North => ([x1, y1], [x0, y1]),
            Side::West => ([x0, y1], [x0, y0]),
        }
    }

    /// The roof's outline above a side, from above `b` back to above `a`.
    fn tops(&self, side: Side) -> Vec<Point3> {
        let (a, b) = self.corners(side);
        let e = self.eave;
        let (ea, eb) = match (self.roof, side) {
            (Roof::Shed, Side::North) => (self.ridge, self.ridge),
            (Roof::Shed, Side::East) => (e, self.ridge),
            (Roof::Shed, Side::West) => (self.ridge, e),
            _ => (e, e),
        };
        let peak = match (self.roof, side) {
            (Roof::GableX, Side::East | Side::West) => Some(p(a[0], self.ym(), self.ridge)),
            (Roof::GableY | Roof::HalfHipY, Side::South) => Some(p(self.xm(), a[1], self.ridge)),
            (Roof::GableY, Side::North) => Some(p(self.xm(), a[1], self.ridge)),
            _ => None,
        };
        let mut tops = vec![p(b[0], b[1], eb)];
        tops.extend(peak);
        tops.push(p(a[0], a[1], ea));
        tops
    }

    /// The wall below a side: ground corners, then the roof outline.
    fn wall(&self, side: Side) -> Polygon3 {
        let (a, b) = self.corners(side);
        let mut ring = vec![p(a[0], a[1], 0.0), p(b[0], b[1], 0.0)];
        ring.extend(self.tops(side));
        Polygon3::new(ring)
    }

    fn ground(&self) -> Polygon3 {
        Polygon3::new(
            SIDES
                .map(|s| {
                    let (a, _) = self.corners(s);
                    p(a[0], a[1], 0.0)
                })
                .to_vec(),
        )
    }

    fn roof_faces(&self) -> Vec<Polygon3> {
        let (x0, x1, y0, y1) = (self.x0, self.x1, self.y0, self.y1);
        let (e, r, xm, ym) = (self.eave, self.ridge, self.xm(), self.ym());
        let rings: Vec<Vec<Point3>> = match self.roof {
            Roof::Flat => vec![vec![p(x0, y0, e), p(x1, y0, e), p(x1, y1, e), p(x0, y1, e)]],
            Roof::Shed => vec![vec![p(x0, y0, e), p(x1, y0, e), p(x1, y1, r), p(x0, y1, r)]],
            Roof::GableX => vec![
                vec![p(x0, y0, e), p(x1, y0, e), p(x1, ym, r), p(x0, ym, r)],
                vec![p(x0, y1, e), p(x1, y1, e), p(x1, ym, r), p(x0, ym, r)],
            ],
            Roof::GableY => vec![
                vec![p(x0, y0, e), p(x0, y1, e), p(xm, y1, r), p(xm, y0, r)],
                vec![p(x1, y0, e), p(x1, y1, e), p(xm, y1, r), p(xm, y0, r)],
            ],
            Roof::HipX => {
                let h = (y1 - y0) / 2.0;
                let (xa, xb) = (x0 + h, x1 - h);
                vec![
                    vec![p(x0, y0, e), p(x1, y0, e), p(xb, ym, r), p(xa, ym, r)],
                    vec![p(x1, y1, e), p(x0, y1, e), p(xa, ym, r), p(xb, ym, r)],
                    vec![p(x1, y0, e), p(x1, y1, e), p(xb, ym, r)],
                    vec![p(x0, y1, e), p(x0, y0, e), p(xa, ym, r)],
                ]
            }
            Roof::HalfHipY => {
                let yb = y1 - (x1 - x0) / 2.0;
                vec![
                    vec![p(x0, y0, e), p(x0, y1, e), p(xm, yb, r), p(xm, y0, r)],
                    vec![p(x1, y0, e), p(x1, y1, e), p(xm, yb, r), p(xm, y0, r)],
                    vec![p(x0, y1, e), p(x1, y1, e), p(xm, yb, r)],
                ]
            }
        };
        rings.into_iter().map(Polygon3::new).collect()
    }

    /// The block as a closed solid on its own.
    fn solid(&self) -> Vec<Polygon3> {
        let mut faces = self.roof_faces();
        faces.extend(SIDES.map(|s| self.wall(s)));
        faces.push(self.ground());
        faces
    }
}

/// Builds the true model of a procedural building.
///
/// # Errors
/// [`SynthError::InvalidParams`] for dimensions that do not suit the kind;
/// [`SynthError::Model`] would mean a bug in a builder (tests check every kind).
pub fn build(kind: Kind, d: &Dimensions) -> Result<PolygonalModel, SynthError> {
    if kind == Kind::District {
        return Err(SynthError::InvalidParams(
            "a district is built from a count and a seed (synth::generate, or district)".into(),
        ));
    }
    d.validate(kind)?;
    PolygonalModel::from_polygons(&polygons(kind, d), 1e-9 * d.length).map_err(bug)
}

/// The loose polygons of one building of `kind` (not a district).
fn polygons(kind: Kind, d: &Dimensions) -> Vec<Polygon3> {
    let main = |roof| Block {
        x0: 0.0,
        x1: d.length,
        y0: 0.0,
        y1: d.width,
        eave: d.eave,
        ridge: d.ridge,
        roof,
    };
    match kind {
        Kind::Box => main(Roof::Flat).solid(),
        Kind::Gable => main(Roof::GableX).solid(),
        Kind::Hip => main(Roof::HipX).solid(),
        Kind::Shed => main(Roof::Shed).solid(),
        Kind::LGable => with_annex(&main(Roof::GableX), Roof::GableY, false),
        Kind::LHip => with_annex(&main(Roof::HipX), Roof::HalfHipY, false),
        Kind::TGable => with_annex(&main(Roof::GableX), Roof::GableY, true),
        Kind::THip => with_annex(&main(Roof::HipX), Roof::HalfHipY, true),
        Kind::Parapet => parapet(&main(Roof::Flat)),
        Kind::ChimneyDormer => chimney_dormer(&main(Roof::GableX)),
        Kind::Twin => twin(&main(Roof::GableX)),
        Kind::Pair => pair(&main(Roof::GableX)),
        Kind::District => Vec::new(),
    }
}

/// One house of a district, as placed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DistrictHouse {
    /// Its kind.
    pub kind: Kind,
    /// Its main block's size.
    pub dimensions: Dimensions,
    /// Where its footprint's centre stands (x, y).
    pub centre: [f64; 2],
    /// Its rotation about z, in degrees.
    pub rotation_degrees: f64,
}

/// The kinds a district mixes: single houses with dormers and chimneys,
/// L and T plans, hip, gable, shed and flat roofs.
const DISTRICT_KINDS: [Kind; 10] = [
    Kind::Gable,
    Kind::Hip,
    Kind::LGable,
    Kind::LHip,
    Kind::TGable,
    Kind::THip,
    Kind::ChimneyDormer,
    Kind::Parapet,
    Kind::Shed,
    Kind::Box,
];

/// Distance between the centres of neighbouring district plots (model
/// units): the largest house (20 m long, its annex 9.6 m deep) turned any
/// way fits in a circle of 15 m radius, so neighbours stay at least 15 m apart.
pub const DISTRICT_PLOT: f64 = 45.0;

/// A district of `count` houses drawn from `seed`: kinds from
/// gable, hip, L and T plans of both, chimney-dormer, parapet, shed and
/// box, random dimensions and rotations, on a square grid
/// of [`DISTRICT_PLOT`] plots (with up to 3 m of jitter), all standing on
/// z = 0, so that 1…30 houses have about 10…400 planes.
///
/// # Errors
/// [`SynthError::InvalidParams`] for a count of 0 or above 10,000.
pub fn district(
    count: usize,
    seed: u64,
) -> Result<(PolygonalModel, Vec<DistrictHouse>), SynthError> {
    if !(1..=10_000).contains(&count) {
        return Err(SynthError::InvalidParams(format!(
            "a district has 1 to 10000 houses, not {count}"
        )));
    }
    let mut rng = Stream::new(seed, Purpose::Shape);
    let columns = (count as f64).sqrt().ceil() as usize;
    let mut houses = Vec::with_capacity(count);
    let mut all = Vec::new();
    for i in 0..count {
        let kind = DISTRICT_KINDS[(rng.uniform(0.0, DISTRICT_KINDS.len() as f64) as usize).min(9)];
        let dimensions = Dimensions::random(&mut rng);
        let centre = [
            (i % columns) as f64 * DISTRICT_PLOT + rng.uniform(-3.0, 3.0),
            (i / columns) as f64 * DISTRICT_PLOT + rng.uniform(-3.0, 3.0),
        ];
        let rotation_degrees = rng.uniform(0.0, 360.0);
        let angle = rotation_degrees.to_radians();
        let (sin, cos) = (libm::sin(angle), libm::cos(angle));
        let (cx, cy) = (dimensions.length / 2.0, dimensions.width / 2.0);
        let place = |q: Point3| {
            let (x, y) = (q[0] - cx, q[1] - cy);
            [
                centre[0] + cos * x - sin * y,
                centre[1] + sin * x + cos * y,
                q[2],
            ]
        };
        for mut polygon in polygons(kind, &dimensions) {
            polygon.outer.iter_mut().for_each(|q| *q = place(*q));
            polygon
                .holes
                .iter_mut()
                .flatten()
                .for_each(|q| *q = place(*q));
            all.push(polygon);
        }
        houses.push(DistrictHouse {
            kind,
            dimensions,
            centre,
            rotation_degrees,
        });
    }
    let model = PolygonalModel::from_polygons(&all, 1e-9 * DISTRICT_PLOT).map_err(bug)?;
    Ok((model, houses))
}

fn bug(e: ModelError) -> SynthError {
    SynthError::Model(e)
}

/// A main block with a lower annex on its north side, either flush with the
/// west end (L) or centred (T). The annex's south gable sits inside the
/// main block's north wall; the coplanar west walls of an L merge.
fn with_annex(m: &Block, roof: Roof, centred: bool) -> Vec<Polygon3> {
    let w = 0.6 * (m.y1 - m.y0);
    let x0 = if centred {
        (m.x0 + m.x1 - w) / 2.0
    } else {
        m.x0
    };
    let eave = 0.7 * m.eave;
    let pitch = (m.ridge - m.eave) / ((m.y1 - m.y0) / 2.0);
    let ridge = eave + (pitch * w / 2.0).min(0.8 * (m.eave - eave));
    let a = Block {
        x0,
        x1: x0 + w,
        y0: m.y1,
        y1: m.y1 + 0.8 * (m.y1 - m.y0),
        eave,
        ridge,
        roof,
    };
    let flush = a.x0 == m.x0;
    let mut faces = m.roof_faces();
    faces.extend(a.roof_faces());
    faces.extend([
        m.wall(Side::South),
        m.wall(Side::East),
        a.wall(Side::East),
        a.wall(Side::North),
    ]);
    // The main north wall, with the annex's gable profile cut out of its foot.
    let mut north = vec![p(m.x1, m.y1, 0.0), p(a.x1, m.y1, 0.0)];
    north.extend(a.tops(Side::South));
    if !flush {
        north.extend([p(a.x0, m.y1, 0.0), p(m.x0, m.y1, 0.0)]);
    }
    north.extend(m.tops(Side::North));
    faces.push(Polygon3::new(north));
    let mut ground = vec![p(m.x0, m.y0, 0.0), p(m.x1, m.y0, 0.0), p(m.x1, m.y1, 0.0)];
    ground.extend([p(a.x1, a.y0, 0.0), p(a.x1, a.y1, 0.0), p(a.x0, a.y1, 0.0)]);
    if flush {
        // One west wall for both blocks: annex foot, main foot, main outline, annex outline.
        let mut west = vec![p(m.x0, a.y1, 0.0), p(m.x0, m.y0, 0.0)];
        west.extend(m.tops(Side::West));
        west.extend(a.tops(Side::West));
        faces.push(Polygon3::new(west));
    } else {
        faces.extend([m.wall(Side::West), a.wall(Side::West)]);
        ground.extend([p(a.x0, a.y0, 0.0), p(m.x0, m.y1, 0.0)]);
    }
    faces.push(Polygon3::new(ground));
    faces
}

/// A flat roof inside a parapet: outer walls to the parapet top, a parapet
/// top with the roof's outline as a hole, inner walls down to the roof.
fn parapet(m: &Block) -> Vec<Polygon3> {
    let t = 0.1 * (m.y1 - m.y0);
    let top = m.eave * 1.1;
    let outer = Block { eave: top, ..*m };
    let inner = Block {
        x0: m.x0 + t,
        x1: m.x1 - t,
        y0: m.y0 + t,
        y1: m.y1 - t,
        ..*m
    };
    let mut faces: Vec<Polygon3> = SIDES.map(|s| outer.wall(s)).to_vec();
    faces.push(outer.ground());
    let ring = |b: &Block, z: f64| {
        SIDES
            .map(|s| {
                let (a, _) = b.corners(s);
                p(a[0], a[1], z)
            })
            .to_vec()
    };
    faces.push(Polygon3 {
        outer: ring(&outer, top),
        holes: vec![ring(&inner, top)],
        semantic: None,
    });
    faces.extend(inner.roof_faces());
    for s in SIDES {
        let (a, b) = inner.corners(s);
        faces.push(Polygon3::new(vec![
            p(a[0], a[1], m.eave),
            p(b[0], b[1], m.eave),
            p(b[0], b[1], top),
            p(a[0], a[1], top),
        ]));
    }
    faces
}

/// A gable house with a chimney through the south slope and a dormer on the north slope.
fn chimney_dormer(m: &Block) -> Vec<Polygon3> {
    let (w, l) = (m.y1 - m.y0, m.x1 - m.x0);
    let (e, r, ym) = (m.eave, m.ridge, m.ym());
    let south = |y: f64| e + (r - e) * ((y - m.y0) / (ym - m.y0));
    let north = |y: f64| e + (r - e) * ((m.y1 - y) / (m.y1 - ym));
    let mut faces = SIDES.map(|s| m.wall(s)).to_vec();
    faces.push(m.ground());
    let [mut roof_s, mut roof_n]: [Polygon3; 2] = m.roof_faces().try_into().expect("two slopes");
    // Chimney: a box standing on the south slope.
    let c = 0.1 * w;
    let (cx0, cy1) = (m.x0 + 0.2 * l, ym - 0.1 * w);
    let (cx1, cy0) = (cx0 + c, cy1 - c);
    let (zs0, zs1, zc) = (south(cy0), south(cy1), r + 0.15 * w);
    let foot = vec![
        p(cx0, cy0, zs0),
        p(cx1, cy0, zs0),
        p(cx1, cy1, zs1),
        p(cx0, cy1, zs1),
    ];
    for i in 0..4 {
        let (a, b) = (foot[i], foot[(i + 1) % 4]);
        faces.push(Polygon3::new(vec![
            a,
            b,
            p(b[0], b[1], zc),
            p(a[0], a[1], zc),
        ]));
    }
    faces.push(Polygon3::new(
        foot.iter().map(|q| p(q[0], q[1], zc)).collect(),
    ));
    roof_s.holes.push(foot);
    // Dormer: vertical front and sides, a flat top meeting the north slope.
    let (dx0, dx1, yf) = (m.x0 + 0.5 * l, m.x0 + 0.75 * l, m.y1 - 0.15 * w);
    let zf = north(yf);
    let zt = zf + 0.6 * (r - zf);
    let yb = m.y1 - (zt - e) / (r - e) * (m.y1 - ym);
    let (f0, f1) = (p(dx0, yf, zf), p(dx1, yf, zf));
    let (t0, t1, b0, b1) = (
        p(dx0, yf, zt),
        p(dx1, yf, zt),
        p(dx0, yb, zt),
        p(dx1, yb, zt),
    );
    faces.push(Polygon3::new(vec![f0, f1, t1, t0]));
    faces.push(Polygon3::new(vec![f0, t0, b0]));
    faces.push(Polygon3::new(vec![f1, t1, b1]));
    faces.push(Polygon3::new(vec![t0, t1, b1, b0]));
    roof_n.holes.push(vec![f0, f1, b1, b0]);
    faces.extend([roof_s, roof_n]);
    faces
}

/// Two gable buildings touching along the wall x = length; the second is lower.
fn twin(a: &Block) -> Vec<Polygon3> {
    let eave = 0.75 * a.eave;
    let b = Block {
        x0: a.x1,
        x1: a.x1 + 0.8 * (a.x1 - a.x0),
        eave,
        ridge: eave + (a.ridge - a.eave),
        ..*a
    };
    let mut faces = a.roof_faces();
    faces.extend(b.roof_faces());
    faces.extend([a.wall(Side::West), b.wall(Side::East)]);
    let merged = |first: &Block, second: &Block, side: Side| {
        let (from, _) = first.corners(side);
        let (_, to) = second.corners(side);
        let mut ring = vec![p(from[0], from[1], 0.0), p(to[0], to[1], 0.0)];
        ring.extend(second.tops(side));
        ring.extend(first.tops(side));
        Polygon3::new(ring)
    };
    faces.push(merged(a, &b, Side::South));
    faces.push(merged(&b, a, Side::North));
    // The exposed part of the taller gable end, above the lower one.
    let mut shared = a.tops(Side::East);
    shared.extend(b.tops(Side::West));
    faces.push(Polygon3::new(shared));
    faces.push(Polygon3::new(vec![
        p(a.x0, a.y0, 0.0),
        p(b.x1, a.y0, 0.0),
        p(b.x1, a.y1, 0.0),
        p(a.x0, a.y1, 0.0),
    ]));
    faces
}

/// A gable house and a hip house of the same size, 0.5 width apart.
fn pair(a: &Block) -> Vec<Polygon3> {
    let gap = 0.5 * (a.y1 - a.y0);
    let shift = a.x1 - a.x0 + gap;
    let b = Block {
        x0: a.x0 + shift,
        x1: a.x1 + shift,
        roof: Roof::HipX,
        ..*a
    };
    let mut faces = a.solid();
    faces.extend(b.solid());
    faces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_is_a_closed_outward_model() {
        for kind in Kind::ALL {
            let m = build(kind, &Dimensions::default()).unwrap_or_else(|e| panic!("{kind}: {e}"));
            m.validate().unwrap();
            assert!(m.volume() > 0.0, "{kind}");
            for plane in &m.planes {
                assert!(plane.max_deviation <= 1e-12 * m.size(), "{kind}: {plane:?}");
            }
        }
    }

    #[test]
    fn volumes_match_closed_forms() {
        let d = Dimensions::default();
        let (l, w, e, r) = (d.length, d.width, d.eave, d.ridge);
        let gable = l * w * e + l * w * (r - e) / 2.0;
        let hip = l * w * e + (r - e) * w * (3.0 * l - w) / 6.0;
        for (kind, volume) in [
            (Kind::Box, l * w * e),
            (Kind::Gable, gable),
            (Kind::Hip, hip),
            (Kind::Shed, gable),
            (Kind::Pair, gable + hip),
        ] {
            let m = build(kind, &d).unwrap();
            assert!(
                (m.volume() - volume).abs() < 1e-9 * volume,
                "{kind}: {} vs {volume}",
                m.volume()
            );
        }
    }

    #[test]
    fn bad_dimensions_are_refused() {
        let d = Dimensions {
            width: 12.0,
            ..Dimensions::default()
        };
        assert!(matches!(
            build(Kind::Hip, &d),
            Err(SynthError::InvalidParams(_))
        ));
        let d = Dimensions {
            ridge: 2.0,
            ..Dimensions::default()
        };
        assert!(build(Kind::Gable, &d).is_err());
        assert!(build(Kind::Box, &d).is_ok());
        let d = Dimensions {
            length: f64::NAN,
            ..Dimensions::default()
        };
        assert!(build(Kind::Box, &d).is_err());
    }

    #[test]
    fn kind_names_round_trip() {
        for kind in Kind::ALL.into_iter().chain([Kind::District]) {
            assert_eq!(kind.name().parse::<Kind>(), Ok(kind));
        }
        assert!("igloo".parse::<Kind>().is_err());
    }

    #[test]
    fn a_district_has_closed_houses_apart_and_planes_growing_with_its_count() {
        let mut planes = Vec::new();
        for count in [1, 3, 10, 30] {
            let (model, houses) = district(count, 4).unwrap();
            assert_eq!(houses.len(), count);
            assert!(model.volume() > 0.0, "closed and outward");
            // Each house within its plot: neighbours at least 15 m apart.
            for (i, a) in houses.iter().enumerate() {
                for b in &houses[i + 1..] {
                    let d = (a.centre[0] - b.centre[0]).hypot(a.centre[1] - b.centre[1]);
                    assert!(d >= DISTRICT_PLOT - 6.0, "{a:?} and {b:?}");
                }
            }
            planes.push(model.planes.len());
        }
        assert!(
            planes[0] >= 6 && planes[3] >= 200 && planes[3] <= 500,
            "{planes:?}"
        );
        assert!(planes.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(district(5, 9).unwrap(), district(5, 9).unwrap());
        assert!(district(0, 1).is_err() && build(Kind::District, &Dimensions::default()).is_err());
    }
}
