//! Plane Poiseuille flow: walls at y = 0 and y = H, periodic x (2-D, nz = 1), driven by a
//! body force G (N/m³) or by the bulk-velocity controller.
//!
//! Continuous solution u(y) = G y (H − y) / (2μ). On the MAC grid the wall is a cell face
//! and the no-slip ghost is the linear `u_g = −u_0`; the second difference of a
//! quadratic is exact in the interior, but at the first cell the ghost condition is
//! not satisfied by the parabola, and the discrete steady solution is exactly
//!
//!   u_j = G y_j (H − y_j) / (2μ) + G h² / (8μ),
//!
//! the parabola shifted by a uniform O(h²) offset (its relative size is (h/H)²). That
//! closed form is what the solver must reproduce to round-off; the offset itself
//! converges at second order. The bulk velocity of the discrete solution is
//! `G (H² + 2h²) / (12μ)`.

use ibm::{
    Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, Location, MeanFlowControl,
    TimeStepControl, VelocityBc,
};
use serde::Serialize;

#[derive(Clone, Copy, Debug)]
pub enum Drive {
    /// Body force per unit volume (N/m³) along x.
    BodyForce(f64),
    /// Bulk velocity (m/s) held by the mean-pressure-gradient controller.
    BulkVelocity(f64),
}

#[derive(Clone, Debug, Serialize)]
pub struct ChannelReport {
    pub ny: usize,
    pub steps: u64,
    pub time: f64,
    /// max_j |u_j − u_discrete(y_j)| / max u.
    pub error_vs_discrete: f64,
    /// max_j |u_j − u_exact(y_j)| / max u (the O(h²) wall offset).
    pub error_vs_continuous: f64,
    pub bulk_velocity: f64,
    /// Driving force per unit volume at the end (N/m³): the body force, or −dp/dx.
    pub driving_force: f64,
}

/// Channel of height 1 m with ny cells, μ = 1 Pa s, ρ = 1 kg/m³, run to `time`.
pub fn run(ny: usize, drive: Drive, diffusion: Diffusion, time: f64) -> ibm::Result<ChannelReport> {
    let (height, mu) = (1.0, 1.0);
    let h = height / ny as f64;
    let grid = Grid::new([4, ny, 1], h)?;
    let bcs = BoundaryConditions::periodic().with_both(Axis::Y, VelocityBc::no_slip());
    let (body_force, mean_flow) = match drive {
        Drive::BodyForce(g) => ([g, 0.0, 0.0], None),
        Drive::BulkVelocity(u) => (
            [0.0; 3],
            Some(MeanFlowControl {
                axis: Axis::X,
                bulk_velocity: u,
            }),
        ),
    };
    let params = FluidParams {
        density: 1.0,
        viscosity: mu,
        diffusion,
        body_force,
        mean_flow,
        time_step: TimeStepControl::Adaptive {
            cfl: 0.8,
            fourier: 0.15,
            max_dt: 0.02,
        },
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid, bcs, params)?;
    fluid.advance_to(time)?;
    let g = match drive {
        Drive::BodyForce(g) => g,
        Drive::BulkVelocity(_) => -fluid.mean_pressure_gradient().expect("controlled"),
    };
    let u = &fluid.velocity()[0];
    let mut e_discrete: f64 = 0.0;
    let mut e_continuous: f64 = 0.0;
    let umax = u.max_abs();
    for j in 0..ny as isize {
        let y = fluid.grid().position(Location::Face(Axis::X), 0, j, 0)[1];
        let exact = g * y * (height - y) / (2.0 * mu);
        let discrete = exact + g * h * h / (8.0 * mu);
        for i in 0..4 {
            e_discrete = e_discrete.max((u.at(i, j, 0) - discrete).abs() / umax);
            e_continuous = e_continuous.max((u.at(i, j, 0) - exact).abs() / umax);
        }
    }
    Ok(ChannelReport {
        ny,
        steps: fluid.steps(),
        time: fluid.time(),
        error_vs_discrete: e_discrete,
        error_vs_continuous: e_continuous,
        bulk_velocity: u.sum() / fluid.grid().cells() as f64,
        driving_force: g,
    })
}
