//! The Navier–Stokes core: pressure and Helmholtz solvers against faer's direct solve and
//! manufactured solutions, Taylor–Green orders, Poiseuille and the bulk controller,
//! the lid-driven cavity against Ghia et al., incompressibility and open boundaries.
//! References and tolerances: `validation/analytic_flows.toml`, `ghia1982_cavity_re100.toml`.

use super::{Case, Criterion, Result, Row, Tier};
use crate::cases::{cavity, channel, taylor_green};
use closures::reference::{text, value, File};
use ibm::diagnostics::{kinetic_energy, scaled_divergence};
use ibm::poisson::{
    DirectSolver, End, LineBc, LineLocation, Operator, PoissonSolver, Problem, SpectralSolver,
};
use ibm::{
    Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, InflowProfile, PoissonBackend,
    Side, TimeStepControl, VelocityBc,
};
use std::f64::consts::PI;
use std::time::Instant;

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "poisson-vs-direct",
            tier: Tier::Quick,
            description: "spectral Poisson and Helmholtz solves against faer's sparse direct solve of the same matrix, every line-BC combination",
            run: poisson_vs_direct,
        },
        Case {
            name: "helmholtz-components",
            tier: Tier::Quick,
            description: "the Crank–Nicolson Helmholtz problem of every velocity component for channel, cavity and open-stream BC sets, spectral vs direct",
            run: helmholtz_components,
        },
        Case {
            name: "poisson-manufactured",
            tier: Tier::Quick,
            description: "manufactured solutions of the Poisson problem: second-order convergence",
            run: poisson_manufactured,
        },
        Case {
            name: "taylor-green-space",
            tier: Tier::Quick,
            description: "2-D Taylor–Green vortex, spatial order of the velocity error at t = 1",
            run: taylor_green_space,
        },
        Case {
            name: "taylor-green-stretched",
            tier: Tier::Quick,
            description: "2-D Taylor–Green vortex in a free-slip quarter box stretched in x and y (growth 1.1 at n 16): spatial order of the velocity error at t = 1",
            run: taylor_green_stretched,
        },
        Case {
            name: "taylor-green-time",
            tier: Tier::Quick,
            description: "2-D Taylor–Green vortex, temporal self-convergence (Crank–Nicolson second order, explicit RK3 third)",
            run: taylor_green_time,
        },
        Case {
            name: "taylor-green-energy",
            tier: Tier::Quick,
            description: "2-D Taylor–Green kinetic energy against E(0) exp(−4νt): second-order convergence",
            run: taylor_green_energy,
        },
        Case {
            name: "poiseuille",
            tier: Tier::Quick,
            description: "plane Poiseuille flow against the exact discrete solution, and the O(h²) wall offset",
            run: poiseuille,
        },
        Case {
            name: "bulk-controller",
            tier: Tier::Quick,
            description: "mean-pressure-gradient controller in a channel: bulk held, G = 12μU/(H² + 2h²)",
            run: bulk_controller,
        },
        Case {
            name: "cavity-ghia",
            tier: Tier::Quick,
            description: "lid-driven cavity at Re 100 against Ghia, Ghia & Shin (1982)",
            run: cavity_ghia,
        },
        Case {
            name: "incompressibility",
            tier: Tier::Quick,
            description: "divergence after the projection (periodic box, cavity, open stream) and the outflow flux balance",
            run: incompressibility,
        },
        Case {
            name: "taylor-green-3d",
            tier: Tier::Quick,
            description: "3-D Taylor–Green vortex at Re 1600 and CFL 0.8: kinetic energy never rises over the breakdown",
            run: taylor_green_3d,
        },
        Case {
            name: "pressure-backends",
            tier: Tier::Quick,
            description: "a full flow with the spectral and the direct pressure solver",
            run: pressure_backends,
        },
    ]
}

fn analytic(key: &str) -> Result<f64> {
    Ok(value(File::AnalyticFlows, key)?)
}

/// A deterministic, non-smooth right-hand side.
fn rough(len: usize) -> Vec<f64> {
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

/// Spectral and direct solutions of one problem: their largest relative difference, and
/// the difference of the right-hand-side means they removed (both zero-mean gauges: the
/// same mean; otherwise 0, and a different gauge choice is infinite).
fn spectral_vs_direct(problem: &Problem, op: Operator, f: &[f64]) -> Result<(f64, f64)> {
    let (mut spectral, mut direct) = (f.to_vec(), f.to_vec());
    let s = SpectralSolver::new(problem.clone(), op)?.solve(&mut spectral)?;
    let d = DirectSolver::new(problem.clone(), op)?.solve(&mut direct)?;
    let gauge = match (s.zero_mean_gauge, d.zero_mean_gauge) {
        (true, true) => (s.rhs_mean - d.rhs_mean).abs(),
        (false, false) => 0.0,
        _ => f64::INFINITY,
    };
    Ok((max_rel_diff(&spectral, &direct), gauge))
}

fn round_off() -> Result<f64> {
    analytic("solvers.round_off_tolerance")
}

fn poisson_vs_direct() -> Result<Vec<Row>> {
    let start = Instant::now();
    let h = 0.1;
    let (mut worst, mut gauge, mut cases): (f64, f64, usize) = (0.0, 0.0, 0);
    for bx in LineBc::supported() {
        for by in LineBc::supported() {
            for bz in LineBc::supported() {
                let problem = Problem::new([16, 16, 16], [bx, by, bz], h)?;
                for op in [Operator::POISSON, Operator::helmholtz(0.7 * h * h)] {
                    let (d, g) = spectral_vs_direct(&problem, op, &rough(problem.len()))?;
                    worst = worst.max(d);
                    gauge = gauge.max(g);
                    cases += 1;
                }
            }
        }
    }
    // Odd sizes and flat (single-cell) directions use the same machinery.
    let (mut odd, mut odd_cases): (f64, usize) = (0.0, 0);
    for shape in [[7, 5, 3], [9, 6, 1], [1, 8, 5], [12, 1, 1]] {
        for bx in LineBc::supported() {
            use ibm::poisson::{End, LineLocation};
            for bz in [
                LineBc::periodic(LineLocation::Cell),
                LineBc::new(LineLocation::Cell, End::Neumann, End::Dirichlet),
            ] {
                let by = LineBc::new(LineLocation::Cell, End::Neumann, End::Neumann);
                // A face-located line of n unknowns spans n + 1 cells.
                let nx = shape[0] + usize::from(bx.location == LineLocation::Face);
                let Ok(problem) = Problem::new([nx, shape[1], shape[2]], [bx, by, bz], 1.0) else {
                    continue; // too few cells for this line kind
                };
                odd = odd
                    .max(spectral_vs_direct(&problem, Operator::POISSON, &rough(problem.len()))?.0);
                odd_cases += 1;
            }
        }
    }
    // Stretched lines (geometric growth 1.1 around a 6-cell core): dense transforms in x
    // and y, the variable-coefficient Thomas sweep in z (kept uniform when periodic).
    let stretched = ibm::grid::AxisSpacing::stretched(h, 6, 0.5, 0.8, 1.1)?;
    let (mut stretched_worst, mut stretched_cases): (f64, usize) = (0.0, 0);
    for bx in LineBc::supported() {
        for by in LineBc::supported() {
            for bz in LineBc::supported() {
                let widths = stretched.widths().to_vec();
                let z = if bz.is_periodic() {
                    vec![h; 8]
                } else {
                    widths.clone()
                };
                let problem = Problem::with_widths([bx, by, bz], [widths.clone(), widths, z])?;
                for op in [Operator::POISSON, Operator::helmholtz(0.7 * h * h)] {
                    let (d, g) = spectral_vs_direct(&problem, op, &rough(problem.len()))?;
                    stretched_worst = stretched_worst.max(d);
                    gauge = gauge.max(g);
                    stretched_cases += 1;
                }
            }
        }
    }
    let stretched_n = stretched.cells();
    let wall = start.elapsed().as_secs_f64();
    let source = "faer sparse Cholesky of the same 7-point matrix";
    Ok(vec![
        Row::new(
            format!("max rel. difference over {cases} BC/operator combinations"),
            worst,
            Criterion::at_most(round_off()?),
            source,
        )
        .resolution("16³")
        .cells(4096)
        .wall_s(wall),
        Row::new(
            "max difference of the removed right-hand-side mean (singular cases)",
            gauge,
            Criterion::at_most(1e-12),
            "the same zero-mean gauge in both solvers",
        )
        .resolution("16³")
        .cells(4096)
        .wall_s(wall),
        Row::new(
            format!("max rel. difference, {odd_cases} odd-sized and flat grids"),
            odd,
            Criterion::at_most(round_off()?),
            source,
        )
        .resolution("7×5×3 … 12×1×1")
        .cells(105)
        .wall_s(wall),
        Row::new(
            format!(
                "max rel. difference over {stretched_cases} BC/operator combinations, \
                 stretched x, y, z (growth ≤ 1.1)"
            ),
            stretched_worst,
            Criterion::at_most(round_off()?),
            source,
        )
        .resolution(format!("{stretched_n}³"))
        .cells(stretched_n.pow(3))
        .wall_s(wall),
    ])
}

fn helmholtz_components() -> Result<Vec<Row>> {
    let grid = Grid::new([12, 10, 8], 0.1)?;
    let sets = [
        BoundaryConditions::periodic().with_both(Axis::Y, VelocityBc::no_slip()),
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
    let mut worst: f64 = 0.0;
    for bcs in &sets {
        bcs.validate(&grid)?;
        for c in Axis::ALL {
            let lines = Axis::ALL.map(|a| bcs.velocity_line(c, a));
            let problem = Problem::new(grid.n, lines, grid.h)?;
            let f: Vec<f64> = (0..problem.len())
                .map(|i| ((i * 31 + 7) % 97) as f64 / 97.0 - 0.4)
                .collect();
            worst = worst.max(spectral_vs_direct(&problem, op, &f)?.0);
        }
    }
    Ok(vec![Row::new(
        "max rel. difference, 3 BC sets × 3 components",
        worst,
        Criterion::at_most(round_off()?),
        "faer sparse Cholesky of the same matrix",
    )
    .resolution("12×10×8")
    .cells(960)])
}

fn poisson_manufactured() -> Result<Vec<Row>> {
    use End::*;
    use LineLocation::*;
    let combos = [
        (
            "P/N/D",
            [
                LineBc::periodic(Cell),
                LineBc::new(Cell, Neumann, Neumann),
                LineBc::new(Cell, Dirichlet, Dirichlet),
            ],
        ),
        (
            "N-D/D-N/P",
            [
                LineBc::new(Cell, Neumann, Dirichlet),
                LineBc::new(Cell, Dirichlet, Neumann),
                LineBc::periodic(Cell),
            ],
        ),
        (
            "P/P/N",
            [
                LineBc::periodic(Cell),
                LineBc::periodic(Cell),
                LineBc::new(Cell, Neumann, Neumann),
            ],
        ),
    ];
    let mut rows = Vec::new();
    for (name, lines) in combos {
        // Exact 1-D eigenfunctions on [0, 1] and their wavenumbers.
        let mode = |bc: LineBc| -> (fn(f64) -> f64, f64) {
            match (bc.lo, bc.hi) {
                (Periodic, _) => (|x| (2.0 * PI * x).sin(), 2.0 * PI),
                (Neumann, Neumann) => (|x| (PI * x).cos(), PI),
                (Dirichlet, Dirichlet) => (|x| (PI * x).sin(), PI),
                (Neumann, Dirichlet) => (|x| (0.5 * PI * x).cos(), 0.5 * PI),
                _ => (|x| (0.5 * PI * x).sin(), 0.5 * PI),
            }
        };
        let modes: Vec<_> = lines.iter().map(|&l| mode(l)).collect();
        let k2: f64 = modes.iter().map(|m| m.1 * m.1).sum();
        let mut errors = Vec::new();
        for n in [16usize, 32] {
            let h = 1.0 / n as f64;
            let problem = Problem::new([n; 3], lines, h)?;
            let x = |m: usize| (m as f64 + 0.5) * h;
            let exact: Vec<f64> = (0..n * n * n)
                .map(|o| {
                    (modes[0].0)(x(o % n))
                        * (modes[1].0)(x((o / n) % n))
                        * (modes[2].0)(x(o / (n * n)))
                })
                .collect();
            let mut p: Vec<f64> = exact.iter().map(|v| -k2 * v).collect();
            SpectralSolver::new(problem, Operator::POISSON)?.solve(&mut p)?;
            errors.push(max_rel_diff(&p, &exact));
        }
        rows.push(
            Row::new(
                format!(
                    "observed order, {name} (error {:.2e} → {:.2e})",
                    errors[0], errors[1]
                ),
                (errors[0] / errors[1]).log2(),
                Criterion::at_least(analytic("solvers.min_order")?),
                "exact trigonometric solutions; second-order scheme",
            )
            .resolution("16³ → 32³")
            .cells(32768),
        );
    }
    Ok(rows)
}

fn taylor_green_stretched() -> Result<Vec<Row>> {
    let start = Instant::now();
    // Each grid doubles the previous one's stretched cells (one mapping refined).
    let ns = [32, 64, 128];
    let r = taylor_green::stretched_convergence(&ns)?;
    let source = format!(
        "{}, free-slip quarter box, stretched x and y",
        text(File::AnalyticFlows, "taylor_green_2d.short")?
    );
    spatial_order_rows(&r, &source, |n| format!("core π/{n}"), start)
}

fn taylor_green_space() -> Result<Vec<Row>> {
    let start = Instant::now();
    let r = taylor_green::spatial_convergence(&[16, 32, 64, 128])?;
    let source = text(File::AnalyticFlows, "taylor_green_2d.short")?;
    spatial_order_rows(&r, source, |n| format!("{n}²"), start)
}

/// One row per grid pair of a Taylor–Green convergence study: the observed order at
/// least the bound of `analytic_flows.toml`.
fn spatial_order_rows(
    r: &taylor_green::ConvergenceReport,
    source: &str,
    resolution: impl Fn(usize) -> String,
    start: Instant,
) -> Result<Vec<Row>> {
    let bound = analytic("taylor_green_2d.min_spatial_order")?;
    let wall = start.elapsed().as_secs_f64();
    let ns = &r.n;
    Ok(r.order
        .iter()
        .enumerate()
        .map(|(i, &order)| {
            Row::new(
                format!(
                    "spatial order, L2 error {:.3e} → {:.3e}",
                    r.error_l2[i],
                    r.error_l2[i + 1]
                ),
                order,
                Criterion::at_least(bound),
                source,
            )
            .resolution(format!("{} → {}", resolution(ns[i]), resolution(ns[i + 1])))
            .cells(r.cells[i + 1])
            .wall_s(wall)
        })
        .collect())
}

fn taylor_green_time() -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for (diffusion, name, key) in [
        (
            Diffusion::CrankNicolson,
            "Crank–Nicolson",
            "taylor_green_2d.min_temporal_order_crank_nicolson",
        ),
        (
            Diffusion::Explicit,
            "explicit RK3",
            "taylor_green_2d.min_temporal_order_explicit",
        ),
    ] {
        let start = Instant::now();
        let r = taylor_green::temporal_convergence(32, 0.1, diffusion)?;
        let wall = start.elapsed().as_secs_f64();
        for (i, &order) in r.order.iter().enumerate() {
            rows.push(
                Row::new(
                    format!("temporal order, {name}, Δt {} → {}", r.dt[i], r.dt[i + 1]),
                    order,
                    Criterion::at_least(analytic(key)?),
                    "self-convergence against Δt/16 (Taylor & Green 1937 flow)",
                )
                .resolution("32²")
                .cells(1024)
                .wall_s(wall),
            );
        }
    }
    Ok(rows)
}

fn taylor_green_energy() -> Result<Vec<Row>> {
    let exact = (-4.0 * taylor_green::NU).exp();
    let mut errors = Vec::new();
    for n in [32, 64] {
        let mut f =
            taylor_green::vortex_2d(n, Diffusion::CrankNicolson, TimeStepControl::default())?;
        let e0 = kinetic_energy(f.velocity(), f.grid());
        f.advance_to(1.0)?;
        errors.push((kinetic_energy(f.velocity(), f.grid()) / e0 / exact - 1.0).abs());
    }
    Ok(vec![Row::new(
        format!(
            "order of the energy error at t = 1 ({:.2e} → {:.2e})",
            errors[0], errors[1]
        ),
        (errors[0] / errors[1]).log2(),
        Criterion::at_least(analytic("taylor_green_2d.min_spatial_order")?),
        "E(0) exp(−4νt), Taylor & Green (1937)",
    )
    .resolution("32² → 64²")
    .cells(4096)])
}

fn poiseuille() -> Result<Vec<Row>> {
    let tol = analytic("poiseuille.tolerance")?;
    let force = analytic("poiseuille.body_force")?;
    let mut rows = Vec::new();
    for diffusion in [Diffusion::Explicit, Diffusion::CrankNicolson] {
        for ny in [8, 16] {
            let r = channel::run(ny, channel::Drive::BodyForce(force), diffusion, 4.0)?;
            let name = format!("{diffusion:?}").to_lowercase();
            rows.push(
                Row::new(
                    format!("max |u − u_discrete| / u_max, {name}"),
                    r.error_vs_discrete,
                    Criterion::at_most(tol),
                    "exact discrete solution u = G y (H − y)/(2μ) + G h²/(8μ)",
                )
                .resolution(format!("ny = {ny}"))
                .cells(4 * ny),
            );
            let h_over_h = 1.0 / ny as f64;
            rows.push(
                Row::new(
                    format!("wall offset / u_max, {name}"),
                    r.error_vs_continuous,
                    Criterion::absolute(h_over_h * h_over_h, tol),
                    "(h/H)², the second-order offset of the linear no-slip ghost",
                )
                .resolution(format!("ny = {ny}"))
                .cells(4 * ny),
            );
        }
    }
    Ok(rows)
}

fn bulk_controller() -> Result<Vec<Row>> {
    let tol = analytic("bulk_controller.tolerance")?;
    let target = analytic("bulk_controller.bulk_velocity")?;
    let mut rows = Vec::new();
    for diffusion in [Diffusion::Explicit, Diffusion::CrankNicolson] {
        let r = channel::run(16, channel::Drive::BulkVelocity(target), diffusion, 4.0)?;
        // Discrete Poiseuille: G = 12 μ U_b / (H² + 2h²), H = 1, h = 1/16, μ = 1.
        let expected = 12.0 * target / (1.0 + 2.0 / 256.0);
        let name = format!("{diffusion:?}").to_lowercase();
        rows.push(
            Row::new(
                format!("driving force G, {name}"),
                r.driving_force,
                Criterion::relative(expected, tol),
                "discrete steady state G = 12μU/(H² + 2h²)",
            )
            .resolution("ny = 16")
            .cells(64),
        );
    }
    Ok(rows)
}

fn cavity_ghia() -> Result<Vec<Row>> {
    let start = Instant::now();
    let ghia = cavity::ghia_re100();
    let r = cavity::run(64, 100.0, Diffusion::CrankNicolson, |_, _, _| {})?;
    let wall = start.elapsed().as_secs_f64();
    let g = r
        .ghia
        .ok_or_else(|| super::Error::Reference("Ghia data for Re 100".into()))?;
    let source = "Ghia, Ghia & Shin (1982), Tables I–II";
    Ok(vec![
        Row::new(
            "max |u − u_Ghia| on the vertical centreline",
            g.max_abs_error_u,
            Criterion::at_most(ghia.tolerance),
            source,
        ),
        Row::new(
            "max |v − v_Ghia| on the horizontal centreline",
            g.max_abs_error_v,
            Criterion::at_most(ghia.tolerance),
            source,
        ),
        Row::new(
            "steady residual max|∂u/∂t| L/U²",
            r.residual,
            Criterion::at_most(cavity::STEADY_TOLERANCE),
            "steady-state criterion",
        ),
    ]
    .into_iter()
    .map(|row| row.resolution("64²").cells(4096).wall_s(wall))
    .collect())
}

fn incompressibility() -> Result<Vec<Row>> {
    let tol = analytic("divergence.tolerance")?;
    let mut worst: f64 = 0.0;
    let mut tg = taylor_green::vortex_3d(
        16,
        100.0,
        Diffusion::CrankNicolson,
        TimeStepControl::default(),
    )?;
    let mut cav = cavity::cavity(32, 100.0, Diffusion::Explicit)?;
    for _ in 0..5 {
        tg.step()?;
        cav.step()?;
        worst = worst
            .max(scaled_divergence(tg.velocity(), tg.grid()))
            .max(scaled_divergence(cav.velocity(), cav.grid()));
    }
    // Inflow (linear shear) at x = 0, convective outflow at x = L, free-slip y, a
    // disturbance inside.
    let mut flux: f64 = 0.0;
    let mut open: f64 = 0.0;
    for diffusion in [Diffusion::Explicit, Diffusion::CrankNicolson] {
        let grid = Grid::new([24, 12, 6], 0.1)?;
        let bcs = BoundaryConditions::periodic()
            .with(
                Axis::X,
                Side::Low,
                VelocityBc::Inflow(InflowProfile::linear_shear(1.0, 0.5, Axis::Y, 0.6)),
            )
            .with(Axis::X, Side::High, VelocityBc::ConvectiveOutflow)
            .with_both(Axis::Y, VelocityBc::FreeSlip);
        let params = FluidParams {
            viscosity: 0.01,
            diffusion,
            ..Default::default()
        };
        let mut fluid = Fluid::new(grid, bcs, params)?;
        fluid.set_velocity(|c, x| match c {
            Axis::X => 1.0 + 0.3 * (x[0] * 3.0).sin() * (x[1] * 5.0).cos(),
            Axis::Y => 0.2 * (x[2] * 4.0).sin(),
            Axis::Z => 0.1 * (x[1] * 2.0).cos(),
        });
        for _ in 0..30 {
            let info = fluid.step()?;
            open = open.max(scaled_divergence(fluid.velocity(), fluid.grid()));
            flux = flux.max(info.poisson_rhs_mean.abs());
        }
    }
    Ok(vec![
        Row::new(
            "max|∇·u| h / max|u|, periodic box (CN) and cavity (explicit)",
            worst,
            Criterion::at_most(tol),
            "exact projection: round-off",
        )
        .resolution("16³, 32²")
        .cells(4096),
        Row::new(
            "max|∇·u| h / max|u|, inflow/outflow box",
            open,
            Criterion::at_most(tol),
            "exact projection: round-off",
        )
        .resolution("24×12×6")
        .cells(1728),
        Row::new(
            "mean removed from the pressure RHS (net boundary flux)",
            flux,
            Criterion::at_most(tol),
            "outflow flux correction: zero net flux",
        )
        .resolution("24×12×6")
        .cells(1728),
    ])
}

fn taylor_green_3d() -> Result<Vec<Row>> {
    let control = TimeStepControl::adaptive(0.8);
    let mut fluid = taylor_green::vortex_3d(32, 1600.0, Diffusion::Explicit, control)?;
    let history = taylor_green::energy_history(&mut fluid, 400)?;
    let rises = history.windows(2).filter(|w| !(w[1].1 < w[0].1)).count();
    let t_end = history.last().map_or(0.0, |h| h.0);
    Ok(vec![
        Row::new(
            format!("steps where the kinetic energy rose (400 steps to t = {t_end:.1})"),
            rises as f64,
            Criterion::at_most(0.0),
            "energy-conserving advection, dissipative viscosity",
        )
        .resolution("32³, CFL 0.8")
        .cells(32768),
        Row::new(
            "final time (the run covers the breakdown, t > 10)",
            t_end,
            Criterion::at_least(10.0),
            "Brachet et al. (1983): breakdown by t ≈ 9",
        )
        .resolution("32³, CFL 0.8")
        .cells(32768),
    ])
}

fn pressure_backends() -> Result<Vec<Row>> {
    let run = |backend| -> Result<Fluid> {
        let grid = Grid::new([16, 16, 1], 1.0 / 16.0)?;
        let bcs = BoundaryConditions::periodic()
            .with_both(Axis::X, VelocityBc::no_slip())
            .with(Axis::Y, Side::Low, VelocityBc::FreeSlip)
            .with(
                Axis::Y,
                Side::High,
                VelocityBc::Wall {
                    velocity: [1.0, 0.0, 0.0],
                },
            );
        let params = FluidParams {
            viscosity: 0.01,
            poisson: backend,
            ..Default::default()
        };
        let mut f = Fluid::new(grid, bcs, params)?;
        for _ in 0..20 {
            f.step()?;
        }
        Ok(f)
    };
    let (a, b) = (run(PoissonBackend::Spectral)?, run(PoissonBackend::Direct)?);
    let mut worst: f64 = 0.0;
    for c in 0..2 {
        let scale = a.velocity()[c].max_abs().max(1e-300);
        let diff = a.velocity()[c].reduce_interior(
            0.0,
            |v, [i, j, k]| (v - b.velocity()[c].at(i as isize, j as isize, k as isize)).abs(),
            f64::max,
        );
        worst = worst.max(diff / scale);
    }
    Ok(vec![Row::new(
        "max rel. velocity difference after 20 steps",
        worst,
        Criterion::at_most(round_off()?),
        "the same flow with faer's direct pressure solve",
    )
    .resolution("16²")
    .cells(256)])
}
