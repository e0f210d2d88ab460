//! Navier–Stokes core verification (issue 2). Each test asserts a number against a
//! reference with a stated tolerance; references are in `validation/` or in the case
//! module documentation (`src/cases/*`).

use ibm::diagnostics::{kinetic_energy, scaled_divergence};
use ibm::{
    Axis, BoundaryConditions, Diffusion, Error, Fluid, FluidParams, Grid, InflowProfile,
    PoissonBackend, Side, TimeStepControl, VelocityBc,
};
use ibmdem::cases::{cavity, channel, taylor_green};

/// `validation/analytic_flows.toml`: the references and tolerances of these tests.
fn reference(table: &str, key: &str) -> f64 {
    let doc: toml::Table = include_str!("../validation/analytic_flows.toml")
        .parse()
        .expect("valid TOML");
    doc[table][key]
        .as_float()
        .unwrap_or_else(|| panic!("{table}.{key} is a number"))
}

#[test]
fn taylor_green_2d_spatial_order_at_least_1_9() {
    let r = taylor_green::spatial_convergence(&[32, 64]).unwrap();
    assert_eq!(r.nu, reference("taylor_green_2d", "nu"));
    assert!(
        r.order[0] >= reference("taylor_green_2d", "min_spatial_order"),
        "observed order {:?}, errors {:?}",
        r.order,
        r.error_l2
    );
}

#[test]
fn taylor_green_2d_temporal_order_crank_nicolson_at_least_2() {
    // Self-convergence on a 32² grid, Δt = 0.1, 0.05, 0.025 against Δt/16 (CFL ≈ 1 at Δt = 0.1).
    let r = taylor_green::temporal_convergence(32, 0.1, Diffusion::CrankNicolson).unwrap();
    // Measured 2.02 and 2.07.
    for o in &r.order {
        assert!(
            *o >= reference("taylor_green_2d", "min_temporal_order_crank_nicolson"),
            "temporal orders {:?}, errors {:?}",
            r.order,
            r.error_l2
        );
    }
    // Explicit diffusion keeps RK3's third order.
    let r = taylor_green::temporal_convergence(32, 0.1, Diffusion::Explicit).unwrap();
    assert!(
        r.order.iter().all(|&o| o >= 2.9),
        "explicit orders {:?}",
        r.order
    );
}

#[test]
fn poiseuille_steady_profile_is_the_discrete_exact_solution() {
    let tol = reference("poiseuille", "tolerance");
    for diffusion in [Diffusion::Explicit, Diffusion::CrankNicolson] {
        let coarse = channel::run(8, channel::Drive::BodyForce(8.0), diffusion, 4.0).unwrap();
        let fine = channel::run(16, channel::Drive::BodyForce(8.0), diffusion, 4.0).unwrap();
        for r in [&coarse, &fine] {
            assert!(
                r.error_vs_discrete < tol,
                "{diffusion:?} ny = {}: {:e}",
                r.ny,
                r.error_vs_discrete
            );
        }
        // The wall offset G h²/(8μ) relative to u_max = G H²/(8μ) is (h/H)²: second order.
        assert!((coarse.error_vs_continuous - 1.0 / 64.0).abs() < tol);
        assert!((fine.error_vs_continuous - 1.0 / 256.0).abs() < tol);
    }
}

#[test]
fn bulk_velocity_controller_holds_target_and_reports_the_pressure_gradient() {
    let tol = reference("bulk_controller", "tolerance");
    let target = reference("bulk_controller", "bulk_velocity");
    for diffusion in [Diffusion::Explicit, Diffusion::CrankNicolson] {
        let r = channel::run(16, channel::Drive::BulkVelocity(target), diffusion, 4.0).unwrap();
        assert!(
            (r.bulk_velocity - target).abs() < 1e-12,
            "bulk {}",
            r.bulk_velocity
        );
        // Discrete Poiseuille: G = 12 μ U_b / (H² + 2h²), H = 1, h = 1/16, μ = 1.
        let expected = 12.0 * target / (1.0 + 2.0 / 256.0);
        assert!(
            (r.driving_force - expected).abs() < tol * expected,
            "G = {} vs {expected}",
            r.driving_force
        );
        assert!(r.error_vs_discrete < tol);
    }
}

#[test]
fn lid_driven_cavity_re100_matches_ghia_within_0_02() {
    let ghia = cavity::ghia_re100();
    let r = cavity::run(64, 100.0, Diffusion::CrankNicolson, |_, _, _| {}).unwrap();
    assert!(r.converged, "residual {}", r.residual);
    let g = r.ghia.unwrap();
    assert!(
        g.max_abs_error_u <= ghia.tolerance,
        "u: {}",
        g.max_abs_error_u
    );
    assert!(
        g.max_abs_error_v <= ghia.tolerance,
        "v: {}",
        g.max_abs_error_v
    );
    // Profiles are in ascending coordinates.
    assert!(r.u_centerline.y.windows(2).all(|w| w[0] < w[1]));
    assert!(r.v_centerline.x.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn taylor_green_3d_energy_decays_monotonically_at_cfl_0_8() {
    let control = TimeStepControl::Adaptive {
        cfl: 0.8,
        fourier: 0.15,
        max_dt: f64::INFINITY,
    };
    let mut fluid = taylor_green::vortex_3d(32, 1600.0, Diffusion::Explicit, control).unwrap();
    let history = taylor_green::energy_history(&mut fluid, 400).unwrap();
    for w in history.windows(2) {
        assert!(
            w[1].1 < w[0].1,
            "kinetic energy rose at t = {}: {} -> {}",
            w[1].0,
            w[0].1,
            w[1].1
        );
    }
    let (t_end, e_end) = *history.last().unwrap();
    assert!(
        t_end > 10.0,
        "the run covers the vortex breakdown (t = {t_end})"
    );
    assert!(e_end.is_finite() && e_end > 0.0);
    assert!(
        scaled_divergence(fluid.velocity(), fluid.grid()) <= reference("divergence", "tolerance")
    );
}

#[test]
fn divergence_after_projection_is_round_off() {
    // Periodic box, wall-bounded cavity and Crank–Nicolson channel.
    let mut tg = taylor_green::vortex_3d(
        16,
        100.0,
        Diffusion::CrankNicolson,
        TimeStepControl::default(),
    )
    .unwrap();
    let mut cav = cavity::cavity(32, 100.0, Diffusion::Explicit).unwrap();
    for _ in 0..5 {
        tg.step().unwrap();
        cav.step().unwrap();
        let tol = reference("divergence", "tolerance");
        assert!(scaled_divergence(tg.velocity(), tg.grid()) <= tol);
        assert!(scaled_divergence(cav.velocity(), cav.grid()) <= tol);
    }
}

/// Inflow (linear shear U + G y) at x = 0, convective outflow at x = L, free-slip in y,
/// periodic z, with a disturbance inside: the outflow flux correction keeps the discrete
/// divergence at round-off and the pressure right-hand side compatible.
#[test]
fn inflow_outflow_divergence_stays_at_round_off() {
    for diffusion in [Diffusion::Explicit, Diffusion::CrankNicolson] {
        let grid = Grid::new([24, 12, 6], 0.1).unwrap();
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
        let mut fluid = Fluid::new(grid, bcs, params).unwrap();
        fluid.set_velocity(|c, x| match c {
            Axis::X => 1.0 + 0.3 * (x[0] * 3.0).sin() * (x[1] * 5.0).cos(),
            Axis::Y => 0.2 * (x[2] * 4.0).sin(),
            Axis::Z => 0.1 * (x[1] * 2.0).cos(),
        });
        for _ in 0..30 {
            let info = fluid.step().unwrap();
            let div = scaled_divergence(fluid.velocity(), fluid.grid());
            assert!(
                div <= reference("divergence", "tolerance"),
                "{diffusion:?} step {}: scaled divergence {div:e}",
                info.step
            );
            assert!(
                info.poisson_rhs_mean.abs() < 1e-12,
                "net boundary flux left: {:e}",
                info.poisson_rhs_mean
            );
        }
    }
}

/// The faer direct pressure solver and the spectral one give the same flow.
#[test]
fn direct_and_spectral_pressure_backends_agree() {
    let run = |backend| {
        let grid = Grid::new([16, 16, 1], 1.0 / 16.0).unwrap();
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
        let mut f = Fluid::new(grid, bcs, params).unwrap();
        for _ in 0..20 {
            f.step().unwrap();
        }
        f
    };
    let (a, b) = (run(PoissonBackend::Spectral), run(PoissonBackend::Direct));
    for c in 0..2 {
        let scale = a.velocity()[c].max_abs().max(1e-300);
        let diff = a.velocity()[c].reduce_interior(
            0.0,
            |v, [i, j, k]| (v - b.velocity()[c].at(i as isize, j as isize, k as isize)).abs(),
            f64::max,
        );
        assert!(diff / scale < 1e-10, "component {c}: {:e}", diff / scale);
    }
}

#[test]
fn kinetic_energy_of_2d_taylor_green_decays_at_the_viscous_rate() {
    // E(t) = E(0) exp(−4νt) (reference README §1); discretely to O(h²).
    let mut f =
        taylor_green::vortex_2d(64, Diffusion::CrankNicolson, TimeStepControl::default()).unwrap();
    let e0 = kinetic_energy(f.velocity(), f.grid());
    f.advance_to(1.0).unwrap();
    let ratio = kinetic_energy(f.velocity(), f.grid()) / e0;
    let exact = (-4.0 * taylor_green::NU).exp();
    assert!(
        (ratio / exact - 1.0).abs() < reference("taylor_green_2d", "energy_decay_tolerance"),
        "E(1)/E(0) = {ratio}, exact {exact}"
    );
}

// ---- bad input: typed errors with clear messages -------------------------------------

fn expect_err(r: ibm::Result<Fluid>) -> Error {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn bad_input_is_a_typed_error_naming_the_parameter() {
    let grid = Grid::new([8, 8, 8], 0.1).unwrap();
    for mu in [0.0, -1e-3, f64::NAN] {
        let e = expect_err(Fluid::new(
            grid.clone(),
            BoundaryConditions::periodic(),
            FluidParams {
                viscosity: mu,
                ..Default::default()
            },
        ));
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    name: "viscosity",
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string().contains("viscosity") && e.to_string().contains("> 0"),
            "{e}"
        );
    }
    let e = Grid::from_lengths([1.0, 1.0, 2.0], [8, 8, 8]).unwrap_err();
    assert!(matches!(e, Error::UnequalSpacing { .. }), "{e}");
    assert!(e.to_string().contains("spacing"));

    // An inflow on a periodic axis.
    let bcs = BoundaryConditions::periodic().with(
        Axis::X,
        Side::Low,
        VelocityBc::Inflow(InflowProfile::Uniform([1.0, 0.0, 0.0])),
    );
    let e = expect_err(Fluid::new(grid.clone(), bcs, FluidParams::default()));
    assert!(
        matches!(e, Error::BoundaryCondition { axis: Axis::X, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("periodic"), "{e}");

    // A CFL above √3 requested.
    let params = FluidParams {
        time_step: TimeStepControl::Adaptive {
            cfl: 2.0,
            fourier: 0.1,
            max_dt: 1.0,
        },
        ..Default::default()
    };
    let e = expect_err(Fluid::new(
        grid.clone(),
        BoundaryConditions::periodic(),
        params,
    ));
    assert!(
        matches!(e, Error::InvalidParameter { name: "cfl", .. }),
        "{e}"
    );

    // A fixed Δt that violates the convective limit is refused at the first step.
    let mut f = Fluid::new(
        grid.clone(),
        BoundaryConditions::periodic(),
        FluidParams {
            time_step: TimeStepControl::Fixed(0.5),
            ..Default::default()
        },
    )
    .unwrap();
    f.set_velocity(|c, _| if c == Axis::X { 1.0 } else { 0.0 });
    let e = f.step().unwrap_err();
    assert!(matches!(e, Error::UnstableTimeStep { step: 0, .. }), "{e}");
    assert!(e.to_string().contains("CFL"), "{e}");

    // And one that violates the explicit viscous limit.
    let mut f = Fluid::new(
        grid.clone(),
        BoundaryConditions::periodic(),
        FluidParams {
            viscosity: 1.0,
            time_step: TimeStepControl::Fixed(0.01),
            ..Default::default()
        },
    )
    .unwrap();
    let e = f.step().unwrap_err();
    assert!(
        matches!(e, Error::UnstableTimeStep { .. }) && e.to_string().contains("viscous"),
        "{e}"
    );

    // A wall that pushes fluid through itself.
    let bcs = BoundaryConditions::periodic().with_both(
        Axis::Y,
        VelocityBc::Wall {
            velocity: [0.0, 1.0, 0.0],
        },
    );
    assert!(matches!(
        expect_err(Fluid::new(grid.clone(), bcs, FluidParams::default())),
        Error::BoundaryCondition { axis: Axis::Y, .. }
    ));

    // An inflow with nowhere for the fluid to go.
    let bcs = BoundaryConditions::periodic()
        .with(
            Axis::X,
            Side::Low,
            VelocityBc::Inflow(InflowProfile::Uniform([1.0, 0.0, 0.0])),
        )
        .with(Axis::X, Side::High, VelocityBc::no_slip());
    assert!(
        expect_err(Fluid::new(grid.clone(), bcs, FluidParams::default()))
            .to_string()
            .contains("outflow")
    );

    // A mean-flow controller on a bounded axis.
    let bcs = BoundaryConditions::periodic().with_both(Axis::X, VelocityBc::no_slip());
    let params = FluidParams {
        mean_flow: Some(ibm::MeanFlowControl {
            axis: Axis::X,
            bulk_velocity: 1.0,
        }),
        ..Default::default()
    };
    assert!(matches!(
        expect_err(Fluid::new(grid.clone(), bcs, params)),
        Error::BoundaryCondition { .. }
    ));
}

#[test]
fn non_finite_values_stop_the_run_naming_field_step_and_location() {
    let grid = Grid::new([8, 8, 8], 0.1).unwrap();
    let mut f = Fluid::new(grid, BoundaryConditions::periodic(), FluidParams::default()).unwrap();
    f.set_velocity(|c, x| {
        if c == Axis::Y
            && (x[0] - 0.35).abs() < 1e-9
            && (x[1] - 0.5).abs() < 1e-9
            && (x[2] - 0.25).abs() < 1e-9
        {
            f64::NAN
        } else {
            0.0
        }
    });
    match f.step().unwrap_err() {
        Error::NonFinite {
            field, step, index, ..
        } => {
            assert_eq!(field, "v");
            assert_eq!(step, 0);
            assert_eq!(index, [3, 4, 2]);
        }
        e => panic!("unexpected {e}"),
    }
}
