//! Periodic fixed arrays in Stokes flow. One sphere per simple-cubic unit cell, flow
//! along x held at the superficial velocity U_s (mean of u over all cells, fluid and
//! particle) by the mean-pressure-gradient controller. Zick & Homsy's K is the total
//! force per sphere over 6πμaU_s, and the total force balances the driving force over
//! the cell: F_total = G V_cell (reference README §4).
//!
//! The solid fraction is honoured exactly: the cell is rounded to whole cells and the
//! diameter adjusted; the D/h actually used is reported.

use ibm::body::{Body, Motion, Shape};
use ibm::immersed::{ForcingParams, ImmersedBoundaries};
use ibm::{
    Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, MeanFlowControl, TimeStepControl,
};
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Clone, Debug, Serialize)]
pub struct ArrayReport {
    pub lattice: String,
    pub phi: f64,
    pub re: f64,
    pub d_over_dx: f64,
    pub cells_per_side: usize,
    pub n_particles: usize,
    /// Total force per particle / (6πμ a U_s): the immersed-boundary reaction on the
    /// sphere, averaged over the step with the stage weights 2α_k.
    pub k_total: f64,
    /// The same from the mean pressure gradient, G V_cell / (6πμ a U_s). It differs from
    /// `k_total` by the stage dependence of direct forcing in a fractional step (the
    /// marker slip left by the projection, divided by each stage's Δt): 1–3 % here.
    pub k_pressure_gradient: f64,
    /// Drag-only force / (3πμ d U_s) = (1 − φ) K.
    pub f_drag: f64,
    pub u_superficial: f64,
    pub mean_pressure_gradient: f64,
    pub marker_slip_max: f64,
    pub steps: u64,
    pub wall_s: f64,
}

/// Simple-cubic array at solid fraction `phi`, about `d_over_dx` cells per diameter.
pub fn simple_cubic_stokes(phi: f64, d_over_dx: f64) -> ibm::Result<ArrayReport> {
    let start = Instant::now();
    let cells = (d_over_dx * (PI / (6.0 * phi)).cbrt()).round() as usize;
    let h = 1.0;
    let length = cells as f64 * h;
    let diameter = length * (6.0 * phi / PI).cbrt();
    let (mu, rho, u_s) = (1.0, 1.0, 1.0);
    let grid = Grid::new([cells; 3], h)?;
    let params = FluidParams {
        density: rho,
        viscosity: mu,
        advection: false,
        diffusion: Diffusion::Explicit,
        time_step: TimeStepControl::Adaptive {
            cfl: 0.8,
            fourier: 0.15,
            max_dt: f64::INFINITY,
        },
        mean_flow: Some(MeanFlowControl {
            axis: Axis::X,
            bulk_velocity: u_s,
        }),
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid.clone(), BoundaryConditions::periodic(), params)?;
    // Off-centre by a fraction of a cell so that the sphere does not sit symmetric to the grid.
    let c = 0.5 * length + 0.137 * h;
    let body = Body {
        shape: Shape::Sphere {
            radius: 0.5 * diameter,
        },
        centre: [c, c - 0.071 * h, c + 0.053 * h],
        motion: Motion::Fixed,
    };
    fluid.set_immersed(ImmersedBoundaries::new(
        &grid,
        vec![body],
        ForcingParams::default(),
    )?);
    fluid.set_velocity(|a, _| if a == Axis::X { u_s } else { 0.0 });
    let stokes = 6.0 * PI * mu * 0.5 * diameter * u_s;
    let cell_volume = length.powi(3);
    let k_of = |f: &Fluid| -f.mean_pressure_gradient().unwrap() * cell_volume / stokes;
    let k_ibm = |f: &Fluid| f.immersed().unwrap().loads()[0].force[0] / stokes;
    let mut previous = f64::INFINITY;
    let max_steps = 200_000;
    loop {
        for _ in 0..100 {
            fluid.step()?;
        }
        let k = k_ibm(&fluid);
        if (k - previous).abs() < 1e-7 * k || fluid.steps() >= max_steps {
            break;
        }
        previous = k;
    }
    let ib = fluid.immersed().unwrap();
    let k_total = ib.loads()[0].force[0] / stokes;
    Ok(ArrayReport {
        lattice: "sc".into(),
        phi,
        re: 0.0,
        d_over_dx: diameter / h,
        cells_per_side: cells,
        n_particles: 1,
        k_total,
        k_pressure_gradient: k_of(&fluid),
        f_drag: (1.0 - phi) * k_total,
        u_superficial: u_s,
        mean_pressure_gradient: fluid.mean_pressure_gradient().unwrap(),
        marker_slip_max: ib.max_slip / u_s,
        steps: fluid.steps(),
        wall_s: start.elapsed().as_secs_f64(),
    })
}
