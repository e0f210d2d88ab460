//! Issue-3 finite-Re check: random arrays at φ = 0.2, Re = 20, 30 spheres, K
//! realisations (seeds 1..=K, default 3), D/h ≈ 8 (or the second argument). The mean drag-only F must fall inside
//! ±10 % of the mean of Beetstra, Tenneti and Tang (in the drag-only convention); the
//! scatter between realisations is reported. Cost: about 20 s per realisation at
//! D/h 8, several minutes at D/h 16.
//!
//! `cargo run --release --example validate_random_array [-- K [D/h]]`

use closures::correlations::drag_model;
use ibm::arrays::{periodic_array, Lattice};

fn main() {
    let k: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(3);
    let d_over_dx: f64 = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(8.0);
    let (phi, re) = (0.2, 20.0);
    let mut values = Vec::new();
    for seed in 1..=k {
        let r = periodic_array(
            Lattice::Random {
                particles: 30,
                seed,
            },
            phi,
            re,
            d_over_dx,
        )
        .expect("run");
        println!("seed {seed}: F_drag = {:.4} (D/h {:.2}, {:?} cells, {} steps, {:.0} s, residual {:.1e})", r.f_drag, r.d_over_dx, r.cells, r.steps, r.wall_s, r.residual);
        values.push(r.f_drag);
    }
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>()
        / (values.len().max(2) - 1) as f64)
        .sqrt();
    let laws: Vec<f64> = ["beetstra", "tenneti", "tang"]
        .iter()
        .map(|m| drag_model(m).unwrap().evaluate(re, phi).unwrap().f_drag)
        .collect();
    let band = laws.iter().sum::<f64>() / 3.0;
    let inside = (mean / band - 1.0).abs() <= 0.10;
    println!("mean F_drag {mean:.4} ± {sd:.4} (sample s.d., {k} realisations); Beetstra/Tenneti/Tang {laws:.4?}, mean {band:.4}: {:+.1} % -> {}", 100.0 * (mean / band - 1.0), if inside { "inside ±10 %" } else { "OUTSIDE ±10 %" });
    std::process::exit(if inside { 0 } else { 1 });
}
