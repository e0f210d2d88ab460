//! Taylor–Green vortices: the 2-D exact decaying solution (spatial and temporal
//! convergence) and the 3-D decaying vortex (stability, energy decay, benchmarks).
//!
//! 2-D on [0, 2π]²: u = sin x cos y F, v = −cos x sin y F, p = (ρ/4)(cos 2x + cos 2y) F²,
//! F = exp(−2νt) (reference README §1).

use super::observed_orders;
use ibm::diagnostics::kinetic_energy;
use ibm::{
    Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, Location, TimeStepControl,
};
use serde::Serialize;
use std::f64::consts::PI;

/// Kinematic viscosity (m²/s) and final time (s) of the 2-D convergence case.
pub const NU: f64 = 0.1;
pub const FINAL_TIME: f64 = 1.0;

/// The 2-D Taylor–Green flow on an n × n grid (nz = 1), initialised with the exact
/// velocity and pressure at t = 0.
pub fn vortex_2d(n: usize, diffusion: Diffusion, time_step: TimeStepControl) -> ibm::Result<Fluid> {
    let h = 2.0 * PI / n as f64;
    let grid = Grid::new([n, n, 1], h)?;
    let params = FluidParams {
        density: 1.0,
        viscosity: NU,
        diffusion,
        time_step,
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid, BoundaryConditions::periodic(), params)?;
    fluid.set_velocity(|c, x| exact_velocity(c, x, 0.0));
    fluid.set_pressure(|x| 0.25 * ((2.0 * x[0]).cos() + (2.0 * x[1]).cos()));
    Ok(fluid)
}

pub fn exact_velocity(c: Axis, x: [f64; 3], t: f64) -> f64 {
    let f = (-2.0 * NU * t).exp();
    match c {
        Axis::X => x[0].sin() * x[1].cos() * f,
        Axis::Y => -x[0].cos() * x[1].sin() * f,
        Axis::Z => 0.0,
    }
}

/// RMS over the faces of the velocity error against the exact solution (m/s).
pub fn l2_error(fluid: &Fluid, t: f64) -> f64 {
    let grid = fluid.grid();
    let mut sum = 0.0;
    for c in [Axis::X, Axis::Y] {
        let field = &fluid.velocity()[c.index()];
        sum += field.reduce_interior(
            0.0,
            |v, [i, j, k]| {
                let x = grid.position(Location::Face(c), i as isize, j as isize, k as isize);
                (v - exact_velocity(c, x, t)).powi(2)
            },
            |a, b| a + b,
        );
    }
    (sum / (2 * grid.cells()) as f64).sqrt()
}

#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceReport {
    pub n: Vec<usize>,
    /// Cells of each grid.
    pub cells: Vec<usize>,
    pub error_l2: Vec<f64>,
    /// Observed order between successive n.
    pub order: Vec<f64>,
    pub final_time: f64,
    pub nu: f64,
    pub cfl: f64,
}

/// Spatial convergence: error at t = 1 for each n. Δt follows a small CFL (0.2) so that
/// the third-order time error stays far below the second-order space error.
pub fn spatial_convergence(ns: &[usize]) -> ibm::Result<ConvergenceReport> {
    if ns.is_empty() {
        return Err(ibm::error::invalid("n", "[]", "one or more grid sizes"));
    }
    convergence(ns, 4, |n, control| {
        vortex_2d(n, Diffusion::Explicit, control)
    })
}

/// The error at t = 1 of the flows `build(n, Δt control)` for each n (at least `min_n`).
fn convergence(
    ns: &[usize],
    min_n: usize,
    build: impl Fn(usize, TimeStepControl) -> ibm::Result<Fluid>,
) -> ibm::Result<ConvergenceReport> {
    for &n in ns {
        super::check_count("n", n, min_n, 2048)?;
    }
    let cfl = 0.2;
    let (mut errors, mut cells) = (Vec::new(), Vec::new());
    for &n in ns {
        let mut fluid = build(n, TimeStepControl::adaptive(cfl))?;
        fluid.advance_to(FINAL_TIME)?;
        errors.push(l2_error(&fluid, FINAL_TIME));
        cells.push(fluid.grid().cells());
    }
    Ok(ConvergenceReport {
        n: ns.to_vec(),
        cells,
        order: observed_orders(ns, &errors),
        error_l2: errors,
        final_time: FINAL_TIME,
        nu: NU,
        cfl,
    })
}

/// Largest growth ratio of the stretched Taylor–Green grid at n = 16 (the ratio that
/// lands the cells on the faces is 1.165); finer grids double the stretched cells and
/// refine the same mapping.
pub const STRETCHED_GROWTH_AT_16: f64 = 1.2;

/// The 2-D vortex in the quarter box [0, π]², whose four faces are free-slip symmetry
/// lines of the exact solution (u = 0 and ∂v/∂x = 0 at x = 0, π; likewise in y), on a
/// grid stretched in x and y: a uniform core over the middle quarter (n/4 cells of π/n)
/// and geometric growth over the 3π/8 out to each face, with fewer, larger cells than a
/// uniform grid would put there (4 instead of 6 a side at n = 16).
pub fn stretched_vortex_2d(n: usize, time_step: TimeStepControl) -> ibm::Result<Fluid> {
    use ibm::grid::AxisSpacing;
    let h = PI / n as f64;
    let (core, extent) = (n / 4, 0.375 * PI);
    // As many stretched cells as the growth bound needs at n = 16, scaled with n: every
    // grid of the family samples the same mapping.
    let coarse = AxisSpacing::stretched(PI / 16.0, 4, extent, extent, STRETCHED_GROWTH_AT_16)?;
    let side = (coarse.cells() - 4) / 2 * n / 16;
    let axis = || AxisSpacing::with_stretched_cells(h, core, [side; 2], [extent; 2]);
    let grid = Grid::stretched(h, [axis(), axis(), AxisSpacing::uniform(1, h)])?;
    let params = FluidParams {
        density: 1.0,
        viscosity: NU,
        diffusion: Diffusion::Explicit,
        time_step,
        ..Default::default()
    };
    let bcs = BoundaryConditions::periodic()
        .with_both(Axis::X, ibm::VelocityBc::FreeSlip)
        .with_both(Axis::Y, ibm::VelocityBc::FreeSlip);
    let mut fluid = Fluid::new(grid, bcs, params)?;
    fluid.set_velocity(|c, x| exact_velocity(c, x, 0.0));
    fluid.set_pressure(|x| 0.25 * ((2.0 * x[0]).cos() + (2.0 * x[1]).cos()));
    Ok(fluid)
}

/// [`spatial_convergence`] on the stretched quarter box ([`stretched_vortex_2d`]).
pub fn stretched_convergence(ns: &[usize]) -> ibm::Result<ConvergenceReport> {
    convergence(ns, 16, stretched_vortex_2d)
}

#[derive(Clone, Debug, Serialize)]
pub struct TemporalReport {
    pub dt: Vec<f64>,
    /// RMS difference from a run with Δt/16 on the same grid.
    pub error_l2: Vec<f64>,
    pub order: Vec<f64>,
}

/// Temporal self-convergence on a fixed grid: runs with Δt, Δt/2, Δt/4 against Δt/16.
pub fn temporal_convergence(
    n: usize,
    dt: f64,
    diffusion: Diffusion,
) -> ibm::Result<TemporalReport> {
    let run = |dt: f64| -> ibm::Result<Fluid> {
        let mut f = vortex_2d(n, diffusion, TimeStepControl::Fixed(dt))?;
        f.advance_to(FINAL_TIME)?;
        Ok(f)
    };
    let reference = run(dt / 16.0)?;
    let dts = [dt, dt / 2.0, dt / 4.0];
    let mut errors = Vec::new();
    for &d in &dts {
        let f = run(d)?;
        let mut sum = 0.0;
        for c in 0..2 {
            let (a, b) = (&f.velocity()[c], &reference.velocity()[c]);
            sum += a.reduce_interior(
                0.0,
                |v, [i, j, k]| (v - b.at(i as isize, j as isize, k as isize)).powi(2),
                |x, y| x + y,
            );
        }
        errors.push((sum / (2 * f.grid().cells()) as f64).sqrt());
    }
    let order = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    Ok(TemporalReport {
        dt: dts.to_vec(),
        error_l2: errors,
        order,
    })
}

/// 3-D decaying Taylor–Green vortex in a periodic (2π)³ box at Reynolds number `re`
/// (= 1/ν with unit velocity and length): u = sin x cos y cos z, v = −cos x sin y cos z.
pub fn vortex_3d(
    n: usize,
    re: f64,
    diffusion: Diffusion,
    time_step: TimeStepControl,
) -> ibm::Result<Fluid> {
    let grid = Grid::new([n; 3], 2.0 * PI / n as f64)?;
    let params = FluidParams {
        density: 1.0,
        viscosity: 1.0 / re,
        diffusion,
        time_step,
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid, BoundaryConditions::periodic(), params)?;
    fluid.set_velocity(|c, x| match c {
        Axis::X => x[0].sin() * x[1].cos() * x[2].cos(),
        Axis::Y => -x[0].cos() * x[1].sin() * x[2].cos(),
        Axis::Z => 0.0,
    });
    Ok(fluid)
}

/// Kinetic-energy history of the 3-D vortex: `(time, energy)` per step.
pub fn energy_history(fluid: &mut Fluid, steps: usize) -> ibm::Result<Vec<(f64, f64)>> {
    let mut history = vec![(fluid.time(), kinetic_energy(fluid.velocity(), fluid.grid()))];
    for _ in 0..steps {
        fluid.step()?;
        history.push((fluid.time(), kinetic_energy(fluid.velocity(), fluid.grid())));
    }
    Ok(history)
}
