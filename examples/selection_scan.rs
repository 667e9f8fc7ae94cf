//! Times face selection (CBC) on 36 generator buildings (12 kinds × 3
//! seeds, noise 0 to 0.3, closed and open) and the shared real meshes, and
//! prints each program's time, energy and chosen faces, then the total.
//! Used to choose CBC's settings (docs/benchmarks.md, "CBC settings"):
//!
//! ```sh
//! cargo run --release --example selection_scan
//! ```

use std::path::Path;

use structura::pipeline::params::Params;
use structura::pipeline::simplify::simplify;
use structura::synth::{Kind, SynthParams, generate};

fn main() {
    let mut meshes = Vec::new();
    for kind in Kind::ALL {
        for (seed, noise, open_bottom) in [(1, 0.0, false), (2, 0.15, true), (3, 0.3, false)] {
            let params = SynthParams {
                kind,
                seed,
                noise,
                open_bottom,
                ..SynthParams::default()
            };
            let mesh = generate(&params).expect("a generator building").mesh;
            meshes.push((format!("{kind} seed {seed}"), mesh));
        }
    }
    let real = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/real");
    for file in [
        "easy3d-building.off",
        "easy3d-domik.obj",
        "easy3d-house.obj",
    ] {
        match structura::mesh::load(&real.join(file)) {
            Ok(loaded) => meshes.push((file.to_string(), loaded.cleaned.mesh)),
            Err(e) => eprintln!("skipped: {e}"),
        }
    }
    let mut total = 0.0;
    for (name, mesh) in &meshes {
        match simplify(mesh, &Params::default()) {
            Ok(r) => {
                let seconds = r.times.selection.as_secs_f64();
                total += seconds;
                println!(
                    "{name}: {:.1} ms, energy {:.12}, {} faces",
                    seconds * 1e3,
                    r.selection.energy,
                    r.selection.faces.len()
                );
            }
            Err(e) => println!("{name}: {e}"),
        }
    }
    println!("total {:.1} ms", total * 1e3);
}
