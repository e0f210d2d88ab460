//! Pressure-solver input errors. (The solver against faer's direct solve for every line-BC
//! combination and on odd and flat grids, and the manufactured solutions, are the
//! `poisson-*` validation cases.)

use ibm::poisson::{
    DirectSolver, End, LineBc, LineLocation, Operator, PoissonSolver, Problem, SpectralSolver,
};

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

/// The Helmholtz problem of the wall-normal velocity between two walls in y (a face line
/// with two Dirichlet ends: DST-I along y), on grids of the sizes flows use, against the
/// direct solve (48 × 47 differed by 3e-8, 48 × 48 by 7e-3, before the DST-I scratch was
/// cleared per call; the validation case's 12 × 10 × 8 grid never showed it).
#[test]
fn wall_normal_helmholtz_matches_the_direct_solve() {
    let face = LineBc::new(LineLocation::Face, End::Dirichlet, End::Dirichlet);
    let periodic = LineBc::periodic(LineLocation::Cell);
    for (nx, ny) in [(8, 9), (8, 31), (48, 31), (48, 47), (48, 48)] {
        let h = 0.125;
        let problem = Problem::new([nx, ny, 8], [periodic, face, periodic], h).unwrap();
        let op = Operator::helmholtz(0.0067 * h * h);
        let f: Vec<f64> = (0..problem.len())
            .map(|i| ((i * 31 + 7) % 97) as f64 / 97.0 - 0.4)
            .collect();
        let (mut spectral, mut direct) = (f.clone(), f.clone());
        SpectralSolver::new(problem.clone(), op)
            .unwrap()
            .solve(&mut spectral)
            .unwrap();
        DirectSolver::new(problem, op)
            .unwrap()
            .solve(&mut direct)
            .unwrap();
        let worst = spectral
            .iter()
            .zip(&direct)
            .map(|(s, d)| (s - d).abs())
            .fold(0.0, f64::max);
        let scale = direct.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            worst < 1e-12 * scale,
            "{nx} x {ny}: spectral and direct differ by {worst} (scale {scale})"
        );
    }
}
