//! Spectral solver against the faer direct solver for every supported line-BC
//! combination, and second-order convergence on manufactured solutions.

use ibm::poisson::{
    DirectSolver, End, LineBc, LineLocation, Operator, PoissonSolver, Problem, SpectralSolver,
};
use std::f64::consts::PI;

fn line_bcs() -> Vec<LineBc> {
    use End::*;
    use LineLocation::*;
    vec![
        LineBc::periodic(Cell),
        LineBc::new(Cell, Neumann, Neumann),
        LineBc::new(Cell, Dirichlet, Dirichlet),
        LineBc::new(Cell, Neumann, Dirichlet),
        LineBc::new(Cell, Dirichlet, Neumann),
        LineBc::new(Face, Dirichlet, Dirichlet),
    ]
}

/// A deterministic, non-smooth right-hand side.
fn rhs(len: usize) -> Vec<f64> {
    (0..len)
        .map(|i| ((i * 7919 + 13) % 1009) as f64 / 1009.0 - 0.5)
        .collect()
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Every combination of the six line kinds in x, y and z on a 16³ grid, for the Poisson
/// operator and a Crank–Nicolson Helmholtz operator: spectral == direct to ≤ 1e-10.
#[test]
fn spectral_matches_direct_for_every_bc_combination() {
    let h = 0.1;
    let ops = [Operator::POISSON, Operator::helmholtz(0.7 * h * h)];
    let mut cases = 0;
    let mut worst: f64 = 0.0;
    for bx in line_bcs() {
        for by in line_bcs() {
            for bz in line_bcs() {
                let problem = Problem::new([16, 16, 16], [bx, by, bz], h).unwrap();
                for op in ops {
                    let f = rhs(problem.len());
                    let mut spectral = f.clone();
                    let mut direct = f.clone();
                    let si = SpectralSolver::new(problem.clone(), op)
                        .unwrap()
                        .solve(&mut spectral)
                        .unwrap();
                    let di = DirectSolver::new(problem.clone(), op)
                        .unwrap()
                        .solve(&mut direct)
                        .unwrap();
                    assert_eq!(si.zero_mean_gauge, di.zero_mean_gauge);
                    if si.zero_mean_gauge {
                        assert!(
                            (si.rhs_mean - di.rhs_mean).abs() < 1e-12,
                            "{bx:?} {by:?} {bz:?}"
                        );
                    }
                    let err = max_rel_diff(&spectral, &direct);
                    worst = worst.max(err);
                    assert!(
                        err <= 1e-10,
                        "{bx:?} {by:?} {bz:?} {op:?}: relative difference {err:e}"
                    );
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 432);
    eprintln!("worst spectral-direct relative difference over {cases} cases: {worst:e}");
}

/// Odd sizes and single-cell directions (2-D scenes) use the same machinery.
#[test]
fn spectral_matches_direct_on_odd_and_flat_grids() {
    let h = 1.0;
    for shape in [[7, 5, 3], [9, 6, 1], [1, 8, 5], [12, 1, 1]] {
        for bx in line_bcs() {
            for bz in [
                LineBc::periodic(LineLocation::Cell),
                LineBc::new(LineLocation::Cell, End::Neumann, End::Dirichlet),
            ] {
                let by = LineBc::new(LineLocation::Cell, End::Neumann, End::Neumann);
                let cells = [shape[0] + 1, shape[1], shape[2]];
                let Ok(problem) = Problem::new(
                    [
                        if bx.location == LineLocation::Face {
                            cells[0]
                        } else {
                            shape[0]
                        },
                        shape[1],
                        shape[2],
                    ],
                    [bx, by, bz],
                    h,
                ) else {
                    continue;
                };
                let f = rhs(problem.len());
                let (mut s, mut d) = (f.clone(), f);
                SpectralSolver::new(problem.clone(), Operator::POISSON)
                    .unwrap()
                    .solve(&mut s)
                    .unwrap();
                DirectSolver::new(problem.clone(), Operator::POISSON)
                    .unwrap()
                    .solve(&mut d)
                    .unwrap();
                let err = max_rel_diff(&s, &d);
                assert!(err <= 1e-10, "{shape:?} {bx:?} {bz:?}: {err:e}");
            }
        }
    }
}

/// ∇²p = f with p = sin(2πx/L) cos(πy/L) sin(πz/L)-type exact solutions (periodic,
/// Neumann, Dirichlet): the error falls at second order.
#[test]
fn manufactured_solution_converges_at_second_order() {
    use End::*;
    use LineLocation::*;
    let combos = [
        [
            LineBc::periodic(Cell),
            LineBc::new(Cell, Neumann, Neumann),
            LineBc::new(Cell, Dirichlet, Dirichlet),
        ],
        [
            LineBc::new(Cell, Neumann, Dirichlet),
            LineBc::new(Cell, Dirichlet, Neumann),
            LineBc::periodic(Cell),
        ],
        [
            LineBc::periodic(Cell),
            LineBc::periodic(Cell),
            LineBc::new(Cell, Neumann, Neumann),
        ],
    ];
    for lines in combos {
        // Exact 1-D eigenfunctions on [0, 1] with their wavenumbers.
        let mode = |bc: LineBc| -> (Box<dyn Fn(f64) -> f64>, f64) {
            match (bc.lo, bc.hi) {
                (Periodic, _) => (Box::new(|x: f64| (2.0 * PI * x).sin()), 2.0 * PI),
                (Neumann, Neumann) => (Box::new(|x: f64| (PI * x).cos()), PI),
                (Dirichlet, Dirichlet) => (Box::new(|x: f64| (PI * x).sin()), PI),
                (Neumann, Dirichlet) => (Box::new(|x: f64| (0.5 * PI * x).cos()), 0.5 * PI),
                (Dirichlet, Neumann) => (Box::new(|x: f64| (0.5 * PI * x).sin()), 0.5 * PI),
                _ => unreachable!(),
            }
        };
        let modes: Vec<_> = lines.iter().map(|&l| mode(l)).collect();
        let k2: f64 = modes.iter().map(|m| m.1 * m.1).sum();
        let mut errors = Vec::new();
        for n in [16usize, 32] {
            let h = 1.0 / n as f64;
            let problem = Problem::new([n; 3], lines, h).unwrap();
            let exact: Vec<f64> = (0..n * n * n)
                .map(|o| {
                    let (i, j, k) = (o % n, (o / n) % n, o / (n * n));
                    let x = |m: usize| (m as f64 + 0.5) * h;
                    (modes[0].0)(x(i)) * (modes[1].0)(x(j)) * (modes[2].0)(x(k))
                })
                .collect();
            let mut p: Vec<f64> = exact.iter().map(|v| -k2 * v).collect();
            SpectralSolver::new(problem, Operator::POISSON)
                .unwrap()
                .solve(&mut p)
                .unwrap();
            errors.push(max_rel_diff(&p, &exact));
        }
        let order = (errors[0] / errors[1]).log2();
        assert!(order >= 1.9, "{lines:?}: errors {errors:?}, order {order}");
    }
}

/// Bad input to the solvers is a typed error, not a panic.
#[test]
fn solver_input_errors() {
    let face_neumann = LineBc::new(LineLocation::Face, End::Neumann, End::Dirichlet);
    assert!(Problem::new([8, 8, 8], [face_neumann; 3], 1.0).is_err());
    let half_periodic = LineBc::new(LineLocation::Cell, End::Periodic, End::Neumann);
    assert!(Problem::new([8, 8, 8], [half_periodic; 3], 1.0).is_err());
    let p = Problem::new([8, 8, 8], [LineBc::periodic(LineLocation::Cell); 3], 1.0).unwrap();
    let mut s = SpectralSolver::new(p.clone(), Operator::POISSON).unwrap();
    assert!(s.solve(&mut vec![0.0; 7]).is_err());
    assert!(SpectralSolver::new(
        p.clone(),
        Operator {
            shift: 1.0,
            scale: 1.0
        }
    )
    .is_err());
    let big = Problem::new([64, 64, 64], [LineBc::periodic(LineLocation::Cell); 3], 1.0).unwrap();
    assert!(DirectSolver::new(big, Operator::POISSON).is_err());
}
