//! A small single-sphere drag curve through the library API, the way another solver
//! would call ibmdem.
//!
//! Physics: a fixed sphere of diameter d in a uniform stream U (uniform inflow, convective
//! outflow, free-slip sides), Re = U d / ν. Each run goes to a steady state (C_d and the
//! lift change by less than 1e-4 C_d per d/U) or, for an unsteady wake, averages over the
//! second half of its record. C_d = F_x / (½ ρ U² π d²/4) from the step-averaged
//! direct-forcing reaction.
//!
//! Expected output (D/h = 8 in a 12 × 8 × 8 d box, blockage 1.2 %): C_d ≈ 2.89 at Re 20
//! (+6 % against Clift–Grace–Weber) and ≈ 1.13 at Re 100 (+4 % against Fornberg's
//! 1.0852), and the four campaign files in `target/sphere_drag_curve/`. Cost: about
//! 70 s on two cores.
//!
//! `cargo run --release --example sphere_drag_curve`

use closures::campaign::{drag_curve, Progress};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from("target/sphere_drag_curve");
    let mut params = drag_curve::DragCurveParams::quick(out.clone());
    params.re = vec![20.0, 100.0];
    params.d_over_dx = 8.0;
    let points = drag_curve::run(&params, |p| {
        if let Progress::Finished { label, wall_s, .. } = p {
            eprintln!("{label} done in {wall_s:.1} s");
        }
    })?;
    for p in &points {
        let cgw = p.correlation("clift-grace-weber").unwrap_or(f64::NAN);
        println!(
            "Re {:>5}: C_d = {:.4}  (Clift–Grace–Weber {:.4}, {:+.1} %{})",
            p.re,
            p.cd,
            cgw,
            100.0 * (p.cd / cgw - 1.0),
            p.reference.map_or(String::new(), |f| format!(
                "; Fornberg {f}, {:+.1} %",
                100.0 * (p.cd / f - 1.0)
            ))
        );
    }
    println!("files in {}", out.display());
    Ok(())
}
