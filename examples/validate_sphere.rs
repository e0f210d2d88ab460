//! Acceptance run of issue 4 for the isolated sphere (Fornberg 1988): Re 100 and 200 at
//! D/h = 16 in the default 15 × 10 × 10 D domain, error against the reference values in
//! `validation/isolated_bodies.toml`. Cost: about 25 minutes per Reynolds number on two
//! cores (6.1 M cells, ~900 steps). Exits with status 1 if a point misses 3 %.
//!
//! `cargo run --release --example validate_sphere [D/h]`

use ibm::isolated::{BodyKind, IsolatedBody, IsolatedSetup};

fn main() {
    let table: toml::Table = include_str!("../validation/isolated_bodies.toml")
        .parse()
        .unwrap();
    let sphere = &table["sphere"];
    let tolerance = sphere["tolerance_d16"].as_float().unwrap();
    let d_over_dx: f64 = std::env::args()
        .nth(1)
        .map_or(16.0, |a| a.parse().expect("D/h"));
    let res = sphere["re"].as_array().unwrap();
    let cds = sphere["cd"].as_array().unwrap();
    let mut ok = true;
    println!(
        "| Re | D/h | domain (D) | cells | C_d | Fornberg | error | wake L/d | steps | wall s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (re, reference) in res.iter().zip(cds) {
        let (re, reference) = (re.as_float().unwrap(), reference.as_float().unwrap());
        let setup = IsolatedSetup::new(BodyKind::Sphere, re, d_over_dx);
        let r = IsolatedBody::new(setup)
            .expect("set-up")
            .run(|_, _| {})
            .expect("run");
        let e = r.cd / reference - 1.0;
        ok &= e.abs() < tolerance;
        println!(
            "| {re} | {d_over_dx} | {:?} | {} | {:.4} | {reference} | {:+.2} % | {:.3} | {} | {:.0} |",
            r.setup.domain, r.cells, r.cd, 100.0 * e, r.wake_length, r.steps, r.wall_s
        );
    }
    if !ok {
        eprintln!("a point misses the {:.0} % tolerance", 100.0 * tolerance);
        std::process::exit(1);
    }
}
