//! A miniature drag-curve campaign: two Re values on a coarse grid and a small domain.
//! The files exist and parse, every number is finite, C_d lies in a band around
//! Schiller–Naumann, and a rerun skips the finished points.

use closures::campaign::{drag_curve, Progress};

/// Band around Schiller–Naumann for D/h = 6 in a 10 × 6 × 6 D box (blockage 2.2 %): the
/// coarse diffuse interface, the blockage and Schiller–Naumann's own −5 % at Re 20 all
/// push C_d up; measured +17.0 % (Re 20) and +13.3 % (Re 50). Accuracy is asserted by
/// the isolated-body validation tests; this one checks the campaign pipeline.
const BAND: f64 = 0.22;

#[test]
fn miniature_drag_curve_campaign_writes_its_files_and_resumes() {
    let out = std::env::temp_dir().join(format!("ibmdem-drag-curve-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let params = drag_curve::DragCurveParams {
        re: vec![50.0, 20.0],
        d_over_dx: 6.0,
        domain: [10.0, 6.0, 6.0],
        upstream: 3.0,
        max_time: 30.0,
        out: out.clone(),
    };
    let points = drag_curve::run(&params, |_| {}).unwrap();
    assert_eq!(points.iter().map(|p| p.re).collect::<Vec<_>>(), [20.0, 50.0]);
    for file in ["results.csv", "results.json", "drag_curve.svg", "report.md"] {
        assert!(out.join(file).metadata().unwrap().len() > 100, "{file}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in ["re", "cd", "cl", "st", "d_over_dx", "wall_s"] {
        assert!(header.contains(&column), "column {column} in {header:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in &rows {
        for (h, v) in header.iter().zip(row) {
            if *h == "st" {
                assert!(v.is_empty(), "steady points have no Strouhal number");
                continue;
            }
            let x: f64 = v.parse().unwrap_or_else(|_| panic!("{h} = {v:?}"));
            assert!(x.is_finite(), "{h} = {x}");
        }
        let re: f64 = row[col("re")].parse().unwrap();
        let cd: f64 = row[col("cd")].parse().unwrap();
        let sn: f64 = row[col("schiller-naumann")].parse().unwrap();
        eprintln!("Re {re}: C_d {cd:.4} vs Schiller–Naumann {sn:.4} ({:+.1} %)", 100.0 * (cd / sn - 1.0));
        assert!((cd / sn - 1.0).abs() < BAND, "Re {re}: C_d {cd} vs {sn}");
    }
    let svg = std::fs::read_to_string(out.join("drag_curve.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("clift-grace-weber"));
    // A rerun finds both points and skips them.
    let mut skipped = 0;
    drag_curve::run(&params, |p| {
        if let Progress::Finished { skipped: true, .. } = p {
            skipped += 1
        }
    })
    .unwrap();
    assert_eq!(skipped, 2);
}
