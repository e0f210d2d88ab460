//! Flow cases and benchmarks of the Navier–Stokes core: `taylor-green`, `cavity`,
//! `bench-step`, `bench-poisson`, and of the immersed boundary in an array, `bench-ibm`.

use super::DiffusionArg;
use super::{emit, CliResult};
use clap::{Subcommand, ValueEnum};
use ibmdem::cases;

#[derive(Subcommand)]
pub enum FlowCommand {
    /// 2-D Taylor–Green vortex: L2 velocity error at t = 1 and the observed spatial order.
    TaylorGreen {
        /// Grid sizes, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "16,32,64")]
        n: Vec<usize>,
        #[arg(long)]
        json: bool,
    },
    /// Lid-driven cavity to steady state; compares with Ghia et al. (1982) at Re = 100.
    Cavity {
        #[arg(long, default_value_t = 100.0)]
        re: f64,
        #[arg(long, default_value_t = 64)]
        n: usize,
        /// How diffusion is advanced.
        #[arg(long, value_enum, default_value_t = DiffusionArg::CrankNicolson)]
        diffusion: DiffusionArg,
        #[arg(long)]
        json: bool,
    },
    /// Time full RK3 steps of an n³ periodic Taylor–Green box.
    BenchStep {
        #[arg(long, default_value_t = 64)]
        n: usize,
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// Crank–Nicolson diffusion (three Helmholtz solves per stage).
        #[arg(long)]
        implicit: bool,
        #[arg(long)]
        json: bool,
    },
    /// Time full RK3 steps of a periodic fixed array (as `ibmdem array` sets it up): ns per
    /// cell-step and the immersed boundary's share of the step.
    BenchIbm {
        #[arg(long, value_enum)]
        lattice: BenchLattice,
        /// Solid fraction.
        #[arg(long)]
        phi: f64,
        /// Cells per sphere diameter.
        #[arg(long, default_value_t = 16.0)]
        d_over_dx: f64,
        /// Spheres of a random array (default 30).
        #[arg(long)]
        particles: Option<usize>,
        /// Reynolds number ρ d U_s/μ of the mean flow (0: Stokes flow, advection off).
        #[arg(long, default_value_t = 20.0)]
        re: f64,
        /// Where the forcing's correction passes run: in marker space through the marker
        /// coupling (the default) or on the grid (the same forcing to round-off).
        #[arg(long, value_enum, default_value_t = CorrectionSpace::Markers)]
        corrections: CorrectionSpace,
        #[arg(long, default_value_t = 10)]
        steps: usize,
        #[arg(long)]
        json: bool,
    },
    /// Time the spectral pressure solver on an n³ grid.
    BenchPoisson {
        #[arg(long, default_value_t = 64)]
        n: usize,
        #[arg(long, value_enum, default_value_t = PoissonBc::Periodic)]
        bc: PoissonBc,
        #[arg(long, default_value_t = 20)]
        solves: usize,
        #[arg(long)]
        json: bool,
    },
}

/// Where the forcing's correction passes run (`ibm::ForcingParams::marker_space_corrections`).
#[derive(Clone, Copy, PartialEq, ValueEnum)]
pub enum CorrectionSpace {
    Markers,
    Grid,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum BenchLattice {
    Sc,
    Bcc,
    Fcc,
    /// Random periodic packing (dem), seed 1.
    Random,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum PoissonBc {
    /// Periodic in x, y and z.
    Periodic,
    /// Periodic in x and y, walls (Neumann) in z.
    Walls,
}

pub fn run(command: FlowCommand) -> CliResult {
    match command {
        FlowCommand::TaylorGreen { n, json } => {
            let r = cases::taylor_green::spatial_convergence(&n)?;
            emit(json, &r, |r| {
                let mut s = format!(
                    "2-D Taylor–Green, ν = {}, t = {}, CFL {}\n   n   L2 error    order\n",
                    r.nu, r.final_time, r.cfl
                );
                for (i, (n, e)) in r.n.iter().zip(&r.error_l2).enumerate() {
                    let o = if i > 0 {
                        format!("{:.3}", r.order[i - 1])
                    } else {
                        "-".into()
                    };
                    s += &format!("{n:4}   {e:.3e}   {o}\n");
                }
                s
            })?;
        }
        FlowCommand::Cavity {
            re,
            n,
            diffusion,
            json,
        } => {
            let r = cases::cavity::run(n, re, diffusion.scheme(), |step, t, res| {
                eprintln!("cavity: step {step:6}  t = {t:8.3}  residual {res:.3e}");
            })?;
            emit(json, &r, |r| {
                let mut s = format!(
                    "lid-driven cavity Re = {}, {}², {} steps to t = {:.2} ({}), residual {:.2e}, {:.2} s\n",
                    r.re, r.n, r.steps, r.time, if r.converged { "steady" } else { "NOT converged" }, r.residual, r.wall_s
                );
                if let Some(g) = &r.ghia {
                    s += &format!(
                        "vs Ghia et al. (1982): max |Δu| = {:.4}, max |Δv| = {:.4} (tolerance {}): {}\n",
                        g.max_abs_error_u, g.max_abs_error_v, g.tolerance, if g.within_tolerance { "PASS" } else { "FAIL" }
                    );
                }
                s
            })?;
        }
        FlowCommand::BenchStep {
            n,
            steps,
            implicit,
            json,
        } => {
            let r = cases::bench::step(n, steps, implicit)?;
            emit(json, &r, |r| {
                format!(
                    "{}³ RK3 step ({}), {} threads: {:.1} ns/cell-step; shares: poisson {:.0} %, helmholtz {:.0} %, predictor {:.0} %, projection {:.0} %, boundaries {:.0} %",
                    r.n, if r.implicit { "Crank–Nicolson" } else { "explicit" }, r.threads, r.ns_per_cell_step,
                    100.0 * r.poisson_share, 100.0 * r.helmholtz_share, 100.0 * r.predictor_share, 100.0 * r.projection_share, 100.0 * r.boundaries_share
                )
            })?;
        }
        FlowCommand::BenchIbm {
            lattice,
            phi,
            d_over_dx,
            particles,
            re,
            corrections,
            steps,
            json,
        } => {
            use ibm::arrays::Lattice;
            let lattice = match (lattice, particles) {
                (BenchLattice::Random, particles) => Lattice::Random {
                    particles: particles.unwrap_or(30),
                    seed: 1,
                    min_gap: None,
                    mixture: None,
                },
                (_, Some(_)) => {
                    return Err("--particles applies to --lattice random only (an ordered lattice has one unit cell)".into())
                }
                (BenchLattice::Sc, None) => Lattice::SimpleCubic,
                (BenchLattice::Bcc, None) => Lattice::BodyCentredCubic,
                (BenchLattice::Fcc, None) => Lattice::FaceCentredCubic,
            };
            let markers = corrections == CorrectionSpace::Markers;
            let r = cases::bench::ibm(&lattice, phi, re, d_over_dx, steps, markers)?;
            emit(json, &r, |r| {
                format!(
                    "{} array φ {} Re {}, D/h {:.2}, {} spheres, {} markers, {} cells, {} threads, correction passes on the {}: {:.1} ns/cell-step; shares: immersed boundary {:.0} %, poisson {:.0} %, predictor {:.0} %, projection {:.0} %, boundaries {:.0} %",
                    r.lattice, r.phi, r.re, r.d_over_dx, r.particles, r.markers, r.cells, r.threads, r.corrections, r.ns_per_cell_step,
                    100.0 * r.ibm_share, 100.0 * r.poisson_share, 100.0 * r.predictor_share, 100.0 * r.projection_share, 100.0 * r.boundaries_share
                )
            })?;
        }
        FlowCommand::BenchPoisson {
            n,
            bc,
            solves,
            json,
        } => {
            let r = cases::bench::poisson(n, matches!(bc, PoissonBc::Walls), solves)?;
            emit(json, &r, |r| {
                format!(
                    "{}³ {} Poisson, {} threads: median {:.2} ms, best {:.2} ms",
                    r.n, r.bc, r.threads, r.ms_per_solve, r.ms_best
                )
            })?;
        }
    }
    Ok(())
}
