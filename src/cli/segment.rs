//! `structura segment`: planarity, segmentation and the structure graph of a mesh.

use std::path::PathBuf;
use std::process::ExitCode;

use super::{EXIT_BAD_INPUT, EXIT_USAGE, fail, say};
use clap::Args;
use structura::analysis::structure::{Analysis, analyse};
use structura::mesh;
use structura::pipeline::params::{Distance, Params};

/// Arguments of `structura segment`.
#[derive(Args)]
pub struct SegmentArgs {
    /// Mesh file: .off, .obj, .ply or .stl.
    file: PathBuf,
    /// Write inspection files (coloured PLY, graph OBJ, summary JSON) into this directory.
    #[arg(long, value_name = "DIR")]
    debug_dir: Option<PathBuf>,
    #[command(flatten)]
    model: ModelArgs,
}

/// The modelling parameters, shared by `segment` and `simplify`.
#[derive(Args)]
pub struct ModelArgs {
    /// Read parameters from a TOML or JSON file; flags given as well override it.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// k-ring size of planarity and seed planes (default 3).
    #[arg(long)]
    k_ring: Option<usize>,
    /// Distance threshold in model units.
    #[arg(long, value_name = "D", conflicts_with = "distance_multiple")]
    distance: Option<f64>,
    /// Distance threshold as a multiple of the mean edge length (default 1).
    #[arg(long, value_name = "M")]
    distance_multiple: Option<f64>,
    /// Least area of an important region, as a share of its building's surface area (default 0.01).
    #[arg(long)]
    importance: Option<f64>,
    /// Angle (degrees) within which a face counts in its region's plane fit (default 20).
    #[arg(long, value_name = "DEGREES")]
    fit_angle: Option<f64>,
    /// Largest normal angle (degrees) of two regions that refinement merges (default 10).
    #[arg(long, value_name = "DEGREES")]
    merge_angle: Option<f64>,
    /// Least share of a region's faces on the other's plane for a merge (default 0.2).
    #[arg(long, value_name = "SHARE")]
    merge_fraction: Option<f64>,
    /// Coplanar regions get one plane when it lies within this RMS distance
    /// of each, in model units (0: never).
    #[arg(long, value_name = "D", conflicts_with = "coplanar_multiple")]
    coplanar: Option<f64>,
    /// The same as a multiple of the mean edge length (default 0.25).
    #[arg(long, value_name = "M")]
    coplanar_multiple: Option<f64>,
    /// Coplanar regions facing opposite ways (the two sides of a slab too
    /// thin to model) get one plane when it lies within this RMS distance
    /// of each, in model units (0: never).
    #[arg(long, value_name = "D", conflicts_with = "opposite_coplanar_multiple")]
    opposite_coplanar: Option<f64>,
    /// The same as a multiple of the mean edge length (default 0.025).
    #[arg(long, value_name = "M")]
    opposite_coplanar_multiple: Option<f64>,
    /// Snap supporting planes within this angle (degrees) of vertical or
    /// horizontal to exactly vertical or horizontal planes (default 1; 0: off).
    #[arg(long, value_name = "DEGREES")]
    snap_angle: Option<f64>,
    /// Make near-concurrent corners exact: corner points of plane triples
    /// within this distance are one corner, and no plane moves by more
    /// (model units; 0 turns it off; default 0.25 × the mean edge length).
    #[arg(long, value_name = "D", conflicts_with = "corners_multiple")]
    corners: Option<f64>,
    /// The same as a multiple of the mean edge length.
    #[arg(long, value_name = "M")]
    corners_multiple: Option<f64>,
    /// Normals of corner planes within this angle (degrees) of vertical,
    /// horizontal or an adjacent wall are regularised (default 2).
    #[arg(long, value_name = "DEGREES")]
    corner_angle: Option<f64>,
    /// Make horizontal directions (of walls, and of roofs in plan) within
    /// this angle (degrees) of one another exactly parallel (default 0: off).
    #[arg(long, value_name = "DEGREES")]
    parallel: Option<f64>,
    /// Make directions within this angle (degrees) of perpendicular to a
    /// larger plane's exactly perpendicular (default 0: off).
    #[arg(long, value_name = "DEGREES")]
    orthogonal: Option<f64>,
    /// Give sloped planes whose slopes are within this angle (degrees) one
    /// slope (default 0: off).
    #[arg(long, value_name = "DEGREES")]
    symmetric: Option<f64>,
}

impl ModelArgs {
    /// The parameters: the file's (or the defaults), then the flags.
    pub fn params(&self) -> Result<Params, structura::pipeline::params::ParamsError> {
        let mut p = match &self.params {
            Some(path) => Params::from_file(path)?,
            None => Params::default(),
        };
        if let Some(d) = self.distance {
            p.distance = Distance::Absolute(d);
        }
        if let Some(m) = self.distance_multiple {
            p.distance = Distance::MeanEdgeLength(m);
        }
        if let Some(d) = self.coplanar {
            p.coplanar = Distance::Absolute(d);
        }
        if let Some(m) = self.coplanar_multiple {
            p.coplanar = Distance::MeanEdgeLength(m);
        }
        if let Some(d) = self.opposite_coplanar {
            p.opposite_coplanar = Distance::Absolute(d);
        }
        if let Some(m) = self.opposite_coplanar_multiple {
            p.opposite_coplanar = Distance::MeanEdgeLength(m);
        }
        p.k_ring = self.k_ring.unwrap_or(p.k_ring);
        p.importance = self.importance.unwrap_or(p.importance);
        p.fit_angle_degrees = self.fit_angle.unwrap_or(p.fit_angle_degrees);
        p.merge_angle_degrees = self.merge_angle.unwrap_or(p.merge_angle_degrees);
        p.merge_fraction = self.merge_fraction.unwrap_or(p.merge_fraction);
        p.snap_angle_degrees = self.snap_angle.unwrap_or(p.snap_angle_degrees);
        if let Some(d) = self.corners {
            p.corners.tolerance = Distance::Absolute(d);
        }
        if let Some(m) = self.corners_multiple {
            p.corners.tolerance = Distance::MeanEdgeLength(m);
        }
        p.corners.angle_degrees = self.corner_angle.unwrap_or(p.corners.angle_degrees);
        let r = &mut p.regularity;
        r.parallel_degrees = self.parallel.unwrap_or(r.parallel_degrees);
        r.orthogonal_degrees = self.orthogonal.unwrap_or(r.orthogonal_degrees);
        r.symmetric_degrees = self.symmetric.unwrap_or(r.symmetric_degrees);
        p.validate()?;
        Ok(p)
    }
}

/// Runs `structura segment`.
pub fn run(args: SegmentArgs) -> ExitCode {
    let params = match args.model.params() {
        Ok(p) => p,
        Err(e @ structura::pipeline::params::ParamsError::OutOfRange { .. }) => {
            return fail(EXIT_USAGE, &e);
        }
        Err(e) => return fail(EXIT_BAD_INPUT, &e),
    };
    let loaded = match mesh::load(&args.file) {
        Ok(l) => l,
        Err(e) => return fail(EXIT_BAD_INPUT, &e),
    };
    let mesh = &loaded.cleaned.mesh;
    let analysis = match analyse(mesh, &params.analysis()) {
        Ok(a) => a,
        Err(e) => return fail(EXIT_BAD_INPUT, &format!("{}: {e}", args.file.display())),
    };
    print_report(&args, mesh.face_count(), &analysis);
    if let Some(dir) = &args.debug_dir {
        if let Err(e) = structura::tools::debug::write_debug(dir, mesh, &analysis) {
            return fail(1, &e);
        }
        say!("debug files     {}", dir.display());
    }
    ExitCode::SUCCESS
}

fn print_report(args: &SegmentArgs, faces: usize, a: &Analysis) {
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let (seg, g) = (&a.segmentation, &a.structure.graph);
    say!("{}", args.file.display());
    say!("faces           {faces}");
    say!(
        "distance        {:.4} (mean edge length {:.4})",
        seg.distance,
        seg.mean_edge_length
    );
    say!("grown regions   {}", seg.grown_count);
    say!("refined regions {}", seg.regions.len());
    let closing = g.node_weights().filter(|n| n.closing).count();
    say!(
        "important       {} (area >= {:.3}){}",
        g.node_count() - closing,
        a.structure.min_area,
        match closing {
            0 => String::new(),
            n => format!(", and {n} closing planes"),
        }
    );
    say!(
        "planes          {} (coplanar regions share one)",
        a.structure.planes.len()
    );
    say!("graph edges     {}", g.edge_count());
    let t = &a.times;
    say!(
        "times (ms)      topology {:.1}, planarity {:.1}, segmentation {:.1}, structure {:.1}",
        ms(t.topology),
        ms(t.planarity),
        ms(t.segmentation),
        ms(t.structure)
    );
}
