//! Acceptance run of issue 3 for the simple-cubic Stokes array (Zick & Homsy 1982):
//! c = 0.064 and 0.216 at D/h ≈ 8, 12, 16, error against the table and observed order.
//! Cost: about 1 minute on 2 cores. Exits with status 1 if D/h = 16 misses 3 %.
//!
//! `cargo run --release --example validate_sc_array`

use ibm::arrays::{periodic_array, Lattice};

fn simple_cubic_stokes(phi: f64, d_over_dx: f64) -> ibm::arrays::PeriodicArrayReport {
    periodic_array(Lattice::SimpleCubic, phi, 0.0, d_over_dx).expect("run")
}

fn main() {
    let mut ok = true;
    println!("| c | D/h | cells | K (IBM) | K (∇p) | Zick & Homsy | error | steps | wall s |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (c, zh) in [(0.064, 2.810), (0.216, 7.442)] {
        let mut errors = Vec::new();
        for d in [8.0, 12.0, 16.0] {
            let r = simple_cubic_stokes(c, d);
            let e = r.k_total / zh - 1.0;
            errors.push((r.d_over_dx, e.abs()));
            println!(
                "| {c} | {:.2} | {}³ | {:.4} | {:.4} | {zh} | {:+.2} % | {} | {:.1} |",
                r.d_over_dx,
                r.cells[0],
                r.k_total,
                r.k_pressure_gradient,
                100.0 * e,
                r.steps,
                r.wall_s
            );
            if d == 16.0 && e.abs() > 0.03 {
                ok = false;
            }
        }
        let order = (errors[0].1 / errors[2].1).ln() / (errors[2].0 / errors[0].0).ln();
        println!(
            "c = {c}: observed order between D/h {:.1} and {:.1}: {order:.2}",
            errors[0].0, errors[2].0
        );
    }
    std::process::exit(if ok { 0 } else { 1 });
}
