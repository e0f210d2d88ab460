//! The Crank–Nicolson Helmholtz problem of each velocity component, built from real
//! boundary-condition sets, solved spectrally and with faer: same answer to ≤ 1e-10.
//! The face-located (wall-normal) component uses DST-I, the others DST-II/DCT-II/IV.

use ibm::poisson::{DirectSolver, Operator, PoissonSolver, Problem, SpectralSolver};
use ibm::{Axis, BoundaryConditions, Grid, InflowProfile, Side, VelocityBc};

#[test]
fn every_velocity_component_helmholtz_matches_direct() {
    let grid = Grid::new([12, 10, 8], 0.1).unwrap();
    let sets = [
        // channel: walls in y
        BoundaryConditions::periodic().with_both(Axis::Y, VelocityBc::no_slip()),
        // cavity-like: walls everywhere in x, y; moving lid; free-slip z
        BoundaryConditions::periodic()
            .with_both(Axis::X, VelocityBc::no_slip())
            .with(Axis::Y, Side::Low, VelocityBc::no_slip())
            .with(
                Axis::Y,
                Side::High,
                VelocityBc::Wall {
                    velocity: [1.0, 0.0, 0.0],
                },
            )
            .with_both(Axis::Z, VelocityBc::FreeSlip),
        // open stream: inflow/outflow in x, free-slip y, walls in z
        BoundaryConditions::periodic()
            .with(
                Axis::X,
                Side::Low,
                VelocityBc::Inflow(InflowProfile::Uniform([1.0, 0.0, 0.0])),
            )
            .with(Axis::X, Side::High, VelocityBc::ConvectiveOutflow)
            .with_both(Axis::Y, VelocityBc::FreeSlip)
            .with_both(Axis::Z, VelocityBc::no_slip()),
    ];
    let op = Operator::helmholtz(0.4 * grid.h * grid.h);
    for bcs in &sets {
        bcs.validate(&grid).unwrap();
        for c in Axis::ALL {
            let lines = Axis::ALL.map(|a| bcs.velocity_line(c, a));
            let problem = Problem::new(grid.n, lines, grid.h).unwrap();
            let f: Vec<f64> = (0..problem.len())
                .map(|i| ((i * 31 + 7) % 97) as f64 / 97.0 - 0.4)
                .collect();
            let (mut s, mut d) = (f.clone(), f);
            SpectralSolver::new(problem.clone(), op)
                .unwrap()
                .solve(&mut s)
                .unwrap();
            DirectSolver::new(problem.clone(), op)
                .unwrap()
                .solve(&mut d)
                .unwrap();
            let scale = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = s
                .iter()
                .zip(&d)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                / scale;
            assert!(err <= 1e-10, "component {c:?}, lines {lines:?}: {err:e}");
        }
    }
}
