//! The README's free-particle figures, from runs made beforehand:
//!
//! ```sh
//! # ten Cate E2 (the JSON of `ibmdem settling ... --json`, one file per D/h):
//! cargo run --release --example free_particle_figures -- ten-cate e2 docs/ten_cate_e2 out/free/e2_d16.json ...
//! # drafting–kissing–tumbling (the loads.csv of `ibmdem run examples/scenes/dkt.toml`):
//! cargo run --release --example free_particle_figures -- dkt docs/dkt examples/scenes/out-dkt/loads.csv
//! ```
//!
//! writes `PREFIX_gap.svg` and `PREFIX_speed.svg` (ten Cate: the sphere's gap above the
//! floor and its settling speed against the experiment, digitised in
//! `validation/data/`), or `PREFIX.svg` (DKT: both discs' heights against time).

use closures::report::{linear_plot, Series};
use std::path::Path;

type Error = Box<dyn std::error::Error>;

/// (t, value) rows of a CSV whose first data line follows a `t,value` header (comment
/// lines starting with `#` skipped).
fn read_curve(path: &Path) -> Result<Vec<(f64, f64)>, Error> {
    let text = std::fs::read_to_string(path)?;
    let mut points = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
    {
        let mut it = line.split(',').map(|v| v.trim().parse::<f64>());
        if let (Some(t), Some(v)) = (it.next(), it.next()) {
            points.push((t?, v?));
        }
    }
    Ok(points)
}

fn ten_cate(case: &str, prefix: &str, runs: &[String]) -> Result<(), Error> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/data");
    let upper = case.to_uppercase();
    let radius = 0.0075;
    let mut gap = vec![Series {
        label: format!("ten Cate et al. (2002) {upper} (digitised)"),
        points: read_curve(&data.join(format!("{upper}_gap_vs_t.csv")))?
            .into_iter()
            .map(|(t, g)| (t, 1e3 * g))
            .collect(),
        markers: true,
    }];
    let mut speed = vec![Series {
        label: format!("ten Cate et al. (2002) {upper} (digitised)"),
        points: read_curve(&data.join(format!("{upper}_velocity_vs_t.csv")))?
            .into_iter()
            .map(|(t, w)| (t, -1e3 * w))
            .collect(),
        markers: true,
    }];
    for run in runs {
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(run)?)?;
        let column = |key: &str| -> Vec<f64> {
            report["trajectory"][key]
                .as_array()
                .map(|a| a.iter().filter_map(|v| v.as_f64()).collect())
                .unwrap_or_default()
        };
        let (t, z, w) = (column("t"), column("z"), column("w"));
        let label = format!("ibmdem, D/h {}", report["d_over_dx"]);
        gap.push(Series {
            label: label.clone(),
            points: t
                .iter()
                .zip(&z)
                .map(|(&t, &z)| (t, 1e3 * (z - radius)))
                .collect(),
            markers: false,
        });
        speed.push(Series {
            label,
            points: t.iter().zip(&w).map(|(&t, &w)| (t, -1e3 * w)).collect(),
            markers: false,
        });
    }
    let title = format!("Settling sphere, ten Cate {upper}");
    linear_plot(
        Path::new(&format!("{prefix}_gap.svg")),
        &title,
        "t (s)",
        "gap above the floor (mm)",
        &gap,
    )?;
    linear_plot(
        Path::new(&format!("{prefix}_speed.svg")),
        &title,
        "t (s)",
        "settling speed (mm/s)",
        &speed,
    )?;
    Ok(())
}

fn dkt(prefix: &str, loads: &str) -> Result<(), Error> {
    let text = std::fs::read_to_string(loads)?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("empty loads.csv")?.split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("no column {name}"))
    };
    let (time, body, y) = (col("time")?, col("body")?, col("y")?);
    let mut heights = [Vec::new(), Vec::new()];
    for line in lines {
        let v: Vec<&str> = line.split(',').collect();
        let b: usize = v[body].parse()?;
        if b < 2 {
            heights[b].push((v[time].parse::<f64>()?, 1e2 * v[y].parse::<f64>()?));
        }
    }
    let series: Vec<Series> = heights
        .into_iter()
        .zip(["disc 0 (starts above)", "disc 1 (starts below)"])
        .map(|(points, label)| Series {
            label: label.into(),
            points,
            markers: false,
        })
        .collect();
    linear_plot(
        Path::new(&format!("{prefix}.svg")),
        "Drafting, kissing, tumbling (Uhlmann 2005 set-up, D/h 16)",
        "t (s)",
        "height of the centre (cm)",
        &series,
    )?;
    Ok(())
}

fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ten-cate") if args.len() >= 4 => ten_cate(&args[1], &args[2], &args[3..]),
        Some("dkt") if args.len() == 3 => dkt(&args[1], &args[2]),
        _ => Err(
            "usage: free_particle_figures ten-cate e1|e2 PREFIX RUN.json... | dkt PREFIX loads.csv"
                .into(),
        ),
    }
}
