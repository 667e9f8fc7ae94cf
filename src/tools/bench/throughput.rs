//! The throughput section of `docs/results.md`: many buildings per run,
//! `structura batch` on one and on two threads, and the Dask example on
//! one and on two worker processes, measured side by side in one run.

use std::fmt::Write;

use super::median;

/// One way of running the batch, with its wall-clock times over the runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Way {
    /// What ran (a command line).
    pub command: String,
    /// Threads or worker processes.
    pub workers: usize,
    /// Seconds per run.
    pub seconds: Vec<f64>,
}

/// The section's title; [`replace_section`] finds it by this.
pub const TITLE: &str = "## Throughput: many buildings per run";

/// The section: the input, each way's median time and buildings per
/// second, and each speed-up over the same engine on one worker.
pub fn section(input: &str, buildings: usize, ways: &[Way], measured: &str) -> String {
    let mut out = format!(
        "{TITLE}\n\nMeasured {measured}. {buildings} buildings: {input}. Each way runs alternately with the others \
         (median of the runs); the speed-up is over the same engine with one worker, \
         measured in the same run. Times are of the whole command for `structura batch` \
         (reading, modelling, writing), and of reading, the map, the gather and writing for Dask (the cluster's \
         start-up left out).\n\n\
         | Run | Workers | Time (s) | Buildings/s | Speed-up |\n\
         |---|---:|---:|---:|---:|\n"
    );
    for way in ways {
        let Some(t) = median(&way.seconds) else {
            continue;
        };
        let one = ways
            .iter()
            .find(|w| w.workers == 1 && same_engine(w, way))
            .and_then(|w| median(&w.seconds));
        let speedup = one.map_or("–".into(), |o| format!("{:.2}×", o / t));
        let _ = writeln!(
            out,
            "| `{}` | {} | {t:.2} | {:.1} | {speedup} |",
            way.command,
            way.workers,
            buildings as f64 / t
        );
    }
    out.push('\n');
    out
}

fn same_engine(a: &Way, b: &Way) -> bool {
    a.command.split_whitespace().next() == b.command.split_whitespace().next()
}

/// `document` with its throughput section replaced by `section` (or
/// inserted before the targets, or at the end when there are none).
pub fn replace_section(document: &str, section: &str) -> String {
    replace_titled(document, TITLE, section)
}

/// `document` with its section titled `title` (a `## ` heading) replaced
/// by `section` (or inserted before the targets, or at the end when there
/// are none).
pub fn replace_titled(document: &str, title: &str, section: &str) -> String {
    let start = document
        .find(title)
        .or_else(|| document.find("\n## Targets").map(|i| i + 1));
    let Some(start) = start else {
        return format!("{document}\n{section}");
    };
    let rest = &document[start..];
    let end = match rest.strip_prefix(title) {
        Some(after) => after
            .find("\n## ")
            .map_or(document.len(), |i| start + title.len() + i + 1),
        None => start,
    };
    format!("{}{section}{}", &document[..start], &document[end..])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speedups_are_over_one_worker_of_the_same_engine() {
        let way = |command: &str, workers, seconds: f64| Way {
            command: command.into(),
            workers,
            seconds: vec![seconds],
        };
        let text = section(
            "thirty",
            30,
            &[
                way("structura batch --jobs 1", 1, 4.0),
                way("structura batch --jobs 2", 2, 2.0),
                way("python dask_tile.py --workers 1", 1, 5.0),
                way("python dask_tile.py --workers 2", 2, 4.0),
            ],
            "today",
        );
        assert!(text.contains("| 2 | 2.00 | 15.0 | 2.00× |"), "{text}");
        assert!(text.contains("| 2 | 4.00 | 7.5 | 1.25× |"), "{text}");
    }

    #[test]
    fn the_section_is_replaced_in_place_or_put_before_the_targets() {
        let doc = "# R\n\n## A\n\nx\n\n## Targets (issue 8)\n\ny\n";
        let once = replace_section(doc, "## Throughput: many buildings per run\n\nold\n\n");
        assert_eq!(
            once,
            "# R\n\n## A\n\nx\n\n## Throughput: many buildings per run\n\nold\n\n## Targets (issue 8)\n\ny\n"
        );
        let twice = replace_section(&once, "## Throughput: many buildings per run\n\nnew\n\n");
        assert_eq!(twice, once.replace("old", "new"));
        assert_eq!(replace_section("# R\n", "S\n"), "# R\n\nS\n");
    }
}
