//! Timing cases behind `ibmdem bench-step`, `bench-poisson` and `bench-ibm` (the criterion
//! benches in `benches/` measure the same kernels).

use super::taylor_green::vortex_3d;
use ibm::poisson::{End, LineBc, LineLocation, Operator, PoissonSolver, Problem, SpectralSolver};
use ibm::{Diffusion, TimeStepControl};
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug, Serialize)]
pub struct StepBench {
    pub n: usize,
    pub steps: usize,
    pub threads: usize,
    pub implicit: bool,
    pub ns_per_cell_step: f64,
    /// Fraction of the step spent in the pressure solves (Poisson only, not divergence
    /// or projection).
    pub poisson_share: f64,
    pub helmholtz_share: f64,
    pub predictor_share: f64,
    pub projection_share: f64,
    pub boundaries_share: f64,
}

/// `steps` steps after `warm_up` untimed ones: the wall time (s) and where it went.
fn timed_steps(
    fluid: &mut ibm::Fluid,
    warm_up: usize,
    steps: usize,
) -> ibm::Result<(f64, ibm::Timings)> {
    for _ in 0..warm_up {
        fluid.step()?;
    }
    fluid.reset_timings();
    let start = Instant::now();
    for _ in 0..steps {
        fluid.step()?;
    }
    Ok((start.elapsed().as_secs_f64(), fluid.timings()))
}

/// Full RK3 steps of a 3-D periodic n³ box with a Taylor–Green field (Re 1600), timed
/// after one warm-up step.
pub fn step(n: usize, steps: usize, implicit: bool) -> ibm::Result<StepBench> {
    super::check_count("n", n, 8, 512)?;
    super::check_count("steps", steps, 1, 100_000)?;
    let diffusion = if implicit {
        Diffusion::CrankNicolson
    } else {
        Diffusion::Explicit
    };
    let mut fluid = vortex_3d(n, 1600.0, diffusion, TimeStepControl::default())?;
    let (wall, t) = timed_steps(&mut fluid, 1, steps)?;
    let share = |d: std::time::Duration| d.as_secs_f64() / t.total().as_secs_f64();
    Ok(StepBench {
        n,
        steps,
        threads: rayon::current_num_threads(),
        implicit,
        ns_per_cell_step: wall * 1e9 / ((n * n * n) as f64 * steps as f64),
        poisson_share: share(t.poisson),
        helmholtz_share: share(t.helmholtz),
        predictor_share: share(t.predictor),
        projection_share: share(t.projection),
        boundaries_share: share(t.boundaries),
    })
}

#[derive(Clone, Debug, Serialize)]
pub struct IbmBench {
    pub lattice: String,
    pub phi: f64,
    pub re: f64,
    pub d_over_dx: f64,
    pub particles: usize,
    /// Lagrangian markers over all bodies.
    pub markers: usize,
    pub cells: usize,
    pub threads: usize,
    pub steps: usize,
    pub ns_per_cell_step: f64,
    /// Fraction of the step's timed stages (as `bench-step`'s shares) spent in the
    /// immersed boundary: interpolation, forcing, spreading and the loads
    /// (`Fluid::timings().immersed`).
    pub ibm_share: f64,
    pub poisson_share: f64,
    pub predictor_share: f64,
    pub projection_share: f64,
    pub boundaries_share: f64,
    /// Where the forcing's correction passes ran: "markers" (through the marker
    /// coupling) or "grid".
    pub corrections: String,
    /// Stored marker couplings (0 on the grid).
    pub marker_couplings: usize,
}

/// Full RK3 steps of the periodic fixed array that `ibmdem array` runs (the same set-up,
/// `ibm::arrays::array_flow`, explicit diffusion), timed after two warm-up steps: the
/// share of the immersed boundary in the step.
pub fn ibm(
    lattice: &ibm::arrays::Lattice,
    phi: f64,
    re: f64,
    d_over_dx: f64,
    steps: usize,
    marker_space_corrections: bool,
) -> ibm::Result<IbmBench> {
    super::check_count("steps", steps, 1, 100_000)?;
    let array = ibm::arrays::array_flow(
        lattice,
        phi,
        re,
        d_over_dx,
        ibm::arrays::ViscousStepping::Explicit,
    )?;
    let mut fluid = array.fluid;
    fluid.set_marker_space_corrections(marker_space_corrections);
    let (wall, t) = timed_steps(&mut fluid, 2, steps)?;
    let share = |d: std::time::Duration| d.as_secs_f64() / t.total().as_secs_f64();
    let ib = fluid.immersed().expect("the array has bodies");
    let cells = fluid.grid().cells();
    Ok(IbmBench {
        lattice: lattice.name().into(),
        phi,
        re,
        d_over_dx: array.diameter / fluid.grid().h,
        particles: ib.bodies().len(),
        markers: ib.markers().iter().map(|m| m.offsets.len()).sum(),
        cells,
        threads: rayon::current_num_threads(),
        steps,
        ns_per_cell_step: wall * 1e9 / (cells as f64 * steps as f64),
        ibm_share: share(t.immersed),
        poisson_share: share(t.poisson),
        predictor_share: share(t.predictor),
        projection_share: share(t.projection),
        boundaries_share: share(t.boundaries),
        corrections: if marker_space_corrections {
            "markers"
        } else {
            "grid"
        }
        .into(),
        marker_couplings: ib.marker_couplings().unwrap_or(0),
    })
}

#[derive(Clone, Debug, Serialize)]
pub struct PoissonBench {
    pub n: usize,
    pub bc: String,
    pub threads: usize,
    /// Median over the timed solves (ms).
    pub ms_per_solve: f64,
    pub ms_best: f64,
    pub solves: usize,
}

/// The pressure problems benchmarked: fully periodic, or walls (Neumann) in z.
pub fn poisson_problem(n: usize, walls: bool) -> ibm::Result<Problem> {
    super::check_count("n", n, 4, 512)?;
    let p = LineBc::periodic(LineLocation::Cell);
    let z = if walls {
        LineBc::new(LineLocation::Cell, End::Neumann, End::Neumann)
    } else {
        p
    };
    Ok(Problem::new([n; 3], [p, p, z], 1.0 / n as f64)?)
}

pub fn poisson(n: usize, walls: bool, solves: usize) -> ibm::Result<PoissonBench> {
    super::check_count("solves", solves, 1, 100_000)?;
    let problem = poisson_problem(n, walls)?;
    let mut solver =
        SpectralSolver::new(problem.clone(), Operator::POISSON).map_err(ibm::Error::from)?;
    let rhs: Vec<f64> = (0..problem.len())
        .map(|i| ((i * 7919) % 1013) as f64 - 506.0)
        .collect();
    let mut work = rhs.clone();
    solver.solve(&mut work)?;
    let mut times = Vec::with_capacity(solves);
    for _ in 0..solves {
        work.copy_from_slice(&rhs);
        let t = Instant::now();
        solver.solve(&mut work)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok(PoissonBench {
        n,
        bc: if walls { "walls" } else { "periodic" }.into(),
        threads: rayon::current_num_threads(),
        ms_per_solve: times[times.len() / 2],
        ms_best: times[0],
        solves,
    })
}
