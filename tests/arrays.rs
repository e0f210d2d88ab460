//! Periodic arrays and immersed bodies: hard cases (close pairs, periodic straddling,
//! overlaps and lattices refused), position files, translating bodies, thread-count
//! independence. Accuracy against Zick & Homsy is the `sc-stokes-*` validation cases.

use ibm::arrays::{periodic_array, Lattice};

/// Hard cases: two fixed spheres one cell apart (their marker stencils overlap) stay
/// stable with a divergence-free field and equal drag; a sphere straddling the periodic
/// boundary gives the same drag as a centred one; overlapping bodies are refused.
#[test]
fn close_pairs_periodic_straddling_and_overlap() {
    use ibm::body::{Body, Shape};
    use ibm::diagnostics::scaled_divergence;
    use ibm::immersed::{ForcingParams, ImmersedBoundaries};
    use ibm::{Axis, BoundaryConditions, Fluid, FluidParams, Grid, MeanFlowControl};
    let run = |centres: &[[f64; 3]]| {
        let grid = Grid::new([24, 16, 16], 1.0).unwrap();
        let params = FluidParams {
            advection: false,
            viscosity: 1.0,
            mean_flow: Some(MeanFlowControl {
                axis: Axis::X,
                bulk_velocity: 1.0,
            }),
            ..Default::default()
        };
        let mut f = Fluid::new(grid.clone(), BoundaryConditions::periodic(), params).unwrap();
        let bodies = centres
            .iter()
            .map(|&c| Body::fixed(Shape::Sphere { radius: 3.0 }, c))
            .collect();
        f.set_immersed(ImmersedBoundaries::new(&grid, bodies, ForcingParams::default()).unwrap())
            .unwrap();
        for _ in 0..300 {
            f.step().unwrap();
        }
        assert!(scaled_divergence(f.velocity(), f.grid()) <= 1e-12);
        f.immersed()
            .unwrap()
            .loads()
            .iter()
            .map(|l| l.force[0])
            .collect::<Vec<_>>()
    };
    // Side by side across the flow, surfaces 1 cell apart (centre distance 7 h).
    let pair = run(&[[12.0, 4.5, 8.0], [12.0, 11.5, 8.0]]);
    assert!(pair.iter().all(|f| f.is_finite() && *f > 0.0));
    assert!(
        (pair[0] / pair[1] - 1.0).abs() < 1e-3,
        "symmetric pair forces {pair:?}"
    );
    // One sphere centred vs the same sphere straddling the x boundary (shifted by half the box).
    let centred = run(&[[12.3, 8.2, 8.1]]);
    let straddling = run(&[[0.3, 8.2, 8.1]]);
    assert!(
        (centred[0] / straddling[0] - 1.0).abs() < 1e-9,
        "{centred:?} vs {straddling:?}"
    );
    // Overlapping fixed bodies (also through a periodic face), a body overlapping its own
    // periodic image and a body outside the domain are errors.
    let grid = Grid::new([24, 16, 16], 1.0).unwrap();
    let sphere = |c, r| Body::fixed(Shape::Sphere { radius: r }, c);
    let attach = |bodies: Vec<Body>| -> ibm::Result<()> {
        let mut f = Fluid::new(
            grid.clone(),
            BoundaryConditions::periodic(),
            FluidParams::default(),
        )?;
        f.set_immersed(ImmersedBoundaries::new(
            &grid,
            bodies,
            ForcingParams::default(),
        )?)
    };
    let e = attach(vec![
        sphere([5.0, 8.0, 8.0], 3.0),
        sphere([10.0, 8.0, 8.0], 3.0),
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("overlap"), "{e}");
    let e = attach(vec![
        sphere([1.0, 8.0, 8.0], 3.0),
        sphere([22.0, 8.0, 8.0], 3.0),
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("overlap"), "through the periodic x face: {e}");
    let e = attach(vec![sphere([12.0, 8.0, 8.0], 8.5)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("own periodic image"), "{e}");
    assert!(attach(vec![sphere([30.0, 8.0, 8.0], 3.0)]).is_err());
    // Lattices above close packing are refused with the limit.
    for (lattice, limit) in [
        (Lattice::SimpleCubic, "0.5236"),
        (Lattice::BodyCentredCubic, "0.6802"),
        (Lattice::FaceCentredCubic, "0.7405"),
    ] {
        let e = periodic_array(
            lattice,
            0.55_f64.max(limit.parse::<f64>().unwrap() + 0.01),
            0.0,
            8.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains(limit) && e.contains("close packing"), "{e}");
    }
}

/// Random arrays serve every solid fraction a fluidised bed has (φ 0.05–0.55): the
/// packing keeps the default minimum gap (two cells, at most half the largest the packing
/// allows — the values the docs quote), the report gives it in diameters and cells, and
/// the Monte Carlo moved every sphere a diameter on average; a φ the gap cannot reach is
/// refused naming the limit.
#[test]
fn random_arrays_serve_every_bed_fraction() {
    use ibm::arrays::default_min_gap;
    for (phi, gap) in [
        (0.1, 0.25),
        (0.2, 0.2005),
        (0.4, 0.0560),
        (0.5, 0.0161),
        (0.55, 0.0),
    ] {
        assert!((default_min_gap(phi, 8.0) - gap).abs() < 1e-4, "phi {phi}");
    }
    for phi in [0.05, 0.3, 0.55] {
        let random = Lattice::Random {
            particles: 10,
            seed: 2,
            min_gap: None,
            mixture: None,
        };
        let r = periodic_array(random, phi, 10.0, 4.0).unwrap();
        let packing = r.packing.as_ref().unwrap();
        assert!((r.phi - phi).abs() < 1e-12 && r.n_particles == 10);
        assert!(
            r.min_gap >= packing.requested_min_gap - 1e-9,
            "phi {phi}: {r:?}"
        );
        assert!((packing.requested_min_gap - default_min_gap(phi, 4.0)).abs() < 1e-15);
        assert!((r.min_gap_cells - r.min_gap * r.d_over_dx).abs() < 1e-12);
        assert!(
            packing.statistics.mean_squared_displacement > 1.0,
            "{packing:?}"
        );
        assert!(
            r.f_drag.is_finite() && r.f_drag > 1.0,
            "phi {phi}: {}",
            r.f_drag
        );
    }
    let random = |min_gap| Lattice::Random {
        particles: 10,
        seed: 2,
        min_gap,
        mixture: None,
    };
    let e = periodic_array(random(None), 0.56, 10.0, 4.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`phi`") && e.contains("0.5500"), "{e}");
    let e = periodic_array(random(Some(0.3)), 0.3, 10.0, 4.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`phi`") && e.contains("0.2503") && e.contains("--gap"),
        "{e}"
    );
    let e = periodic_array(random(Some(-0.1)), 0.3, 10.0, 4.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`gap`"), "{e}");
}

/// `--positions`: a packing written to CSV and read back gives the same array as the
/// generated one (equal spheres, and two sizes species by species), and a centre outside
/// the cube implied by φ is refused.
#[test]
fn positions_file_reproduces_the_generated_random_array() {
    use ibm::arrays::read_positions;
    let dir = std::env::temp_dir().join(format!("ibmdem-positions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("packing.csv");
    let (n, phi, seed) = (8, 0.2, 3);
    let gap = 0.1;
    dem::packing::hard_sphere_fluid(n, 0.5, phi, gap, seed)
        .unwrap()
        .0
        .write_csv(&path)
        .unwrap();
    let from_file = periodic_array(read_positions(&path).unwrap(), phi, 10.0, 6.0).unwrap();
    let random = Lattice::Random {
        particles: n,
        seed,
        min_gap: Some(gap),
        mixture: None,
    };
    let generated = periodic_array(random, phi, 10.0, 6.0).unwrap();
    assert_eq!(from_file.n_particles, n);
    assert!(
        (from_file.k_total / generated.k_total - 1.0).abs() < 1e-9,
        "{} vs {}",
        from_file.k_total,
        generated.k_total
    );
    // Two sizes: the file's species are the generated bidisperse array's.
    let mixture = ibm::arrays::BinaryMixture {
        size_ratio: 2.0,
        small_fraction: 0.5,
    };
    let radii = dem::packing::binary_radii(12, 0.5, 2.0, 0.5).unwrap();
    dem::packing::hard_sphere_mixture(&radii, phi, gap, seed)
        .unwrap()
        .0
        .write_csv(&path)
        .unwrap();
    let from_file = periodic_array(read_positions(&path).unwrap(), phi, 10.0, 8.0).unwrap();
    let random = Lattice::Random {
        particles: 12,
        seed,
        min_gap: Some(gap),
        mixture: Some(mixture),
    };
    let generated = periodic_array(random, phi, 10.0, 8.0).unwrap();
    assert!((from_file.k_total / generated.k_total - 1.0).abs() < 1e-9);
    let (a, b) = (
        from_file.force_per_species.unwrap(),
        generated.force_per_species.unwrap(),
    );
    assert_eq!(a.len(), 2);
    for (a, b) in a.iter().zip(&b) {
        assert_eq!(a.count, b.count);
        assert!((a.f_drag / b.f_drag - 1.0).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    std::fs::write(&path, "x,y,z,radius\n0.5,0.5,0.5,0.5\n9.0,0.5,0.5,0.5\n").unwrap();
    let e = periodic_array(read_positions(&path).unwrap(), phi, 10.0, 6.0)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("`positions`") && e.contains("inside the periodic cube"),
        "{e}"
    );
}

/// Translating bodies (markers moving over the grid, stencils rebuilt every stage):
/// Galilean invariance. A fixed SC sphere in a stream held at U (frame A) and the same
/// sphere translating at −U through fluid whose bulk is held at 0, started from A's
/// field minus U (frame B), feel the same drag: B averaged while the sphere crosses two
/// cells (sampling its sub-cell positions) within 1.5 % of A; the loads include the rate
/// of change of the fluid momentum inside the body, and that momentum is the body's.
#[test]
fn translating_sphere_is_galilean_invariant() {
    use ibm::body::{Body, Shape};
    use ibm::immersed::{ForcingParams, ImmersedBoundaries};
    use ibm::{
        Axis, BoundaryConditions, Fluid, FluidParams, Grid, MeanFlowControl, TimeStepControl,
    };
    let grid = Grid::new([16, 16, 16], 1.0).unwrap();
    let flow = |bulk: f64| FluidParams {
        viscosity: 0.8, // Re = U D / ν = 10
        mean_flow: Some(MeanFlowControl {
            axis: Axis::X,
            bulk_velocity: bulk,
        }),
        time_step: TimeStepControl::adaptive(0.5),
        ..Default::default()
    };
    let sphere = Body::fixed(Shape::Sphere { radius: 4.0 }, [8.13, 7.93, 8.05]);
    let mut a = Fluid::new(grid.clone(), BoundaryConditions::periodic(), flow(1.0)).unwrap();
    a.set_immersed(ImmersedBoundaries::new(&grid, vec![sphere], ForcingParams::default()).unwrap())
        .unwrap();
    a.set_velocity(|c, _| if c == Axis::X { 1.0 } else { 0.0 });
    for _ in 0..600 {
        a.step().unwrap();
    }
    let drag_a = a.immersed().unwrap().loads()[0].force[0];
    let mut b = Fluid::new(grid.clone(), BoundaryConditions::periodic(), flow(0.0)).unwrap();
    let moving = sphere.with_velocity([-1.0, 0.0, 0.0]);
    b.set_immersed(ImmersedBoundaries::new(&grid, vec![moving], ForcingParams::default()).unwrap())
        .unwrap();
    let mut shifted = a.velocity().clone();
    shifted[0].data_mut().iter_mut().for_each(|v| *v -= 1.0);
    b.set_velocity_fields(&shifted).unwrap();
    let (mut impulse, mut time) = (0.0, 0.0);
    while b.time() < 2.0 {
        let dt = b.step().unwrap().dt;
        if b.time() > 0.2 {
            impulse += b.immersed().unwrap().loads()[0].force[0] * dt;
            time += dt;
        }
    }
    let drag_b = impulse / time;
    let centre = b.immersed().unwrap().bodies()[0].centre;
    eprintln!(
        "fixed {drag_a:.5}, translating {drag_b:.5} ({:+.2} %), centre now {centre:?}",
        100.0 * (drag_b / drag_a - 1.0)
    );
    assert!(
        (centre[0] - (8.13 - b.time())).abs() < 1e-9,
        "the body moved with V"
    );
    assert!(
        (drag_b / drag_a - 1.0).abs() < 0.015,
        "{drag_b} vs {drag_a}"
    );
    // The fluid inside moves with the body: ∫_body u dV ≈ V · 4/3 πR³, the volume the
    // interior weights are rescaled to. Measured +2.0 % (session 6): the faces of the
    // smoothed interface, weighted by their volume fraction, include fluid just outside
    // the surface that the diffuse interface carries along; band 4 %.
    let inside = b.immersed().unwrap().internal_momentum().unwrap()[0].0[0];
    let expected = -(4.0 / 3.0 * std::f64::consts::PI * 64.0);
    eprintln!("internal momentum {inside:.3} vs {expected:.3}");
    assert!(
        (inside / expected - 1.0).abs() < 0.04,
        "{inside} vs {expected}"
    );
}

/// Results do not depend on the thread count: an SC array at Re 20 (advection, immersed
/// body, mean-flow controller) with explicit and Crank–Nicolson diffusion, and a sphere
/// in an open stream (inflow, convective outflow), each run 1 and 2 threads, give
/// bit-identical velocity fields and loads. Reductions combine per-plane (per-block)
/// partials in a fixed order.
#[test]
fn results_do_not_depend_on_thread_count() {
    use ibm::body::{Body, Shape};
    use ibm::immersed::{ForcingParams, ImmersedBoundaries};
    use ibm::{Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, MeanFlowControl};
    let array = |diffusion: Diffusion| -> Fluid {
        let grid = Grid::new([16, 16, 16], 1.0).unwrap();
        let params = FluidParams {
            viscosity: 0.4,
            diffusion,
            mean_flow: Some(MeanFlowControl {
                axis: Axis::X,
                bulk_velocity: 1.0,
            }),
            time_step: ibm::TimeStepControl::Adaptive {
                cfl: 0.5,
                fourier: 0.15,
                max_dt: 0.2,
            },
            ..Default::default()
        };
        let mut f = Fluid::new(grid.clone(), BoundaryConditions::periodic(), params).unwrap();
        let body = Body::fixed(Shape::Sphere { radius: 4.0 }, [8.13, 7.93, 8.05]);
        f.set_immersed(
            ImmersedBoundaries::new(&grid, vec![body], ForcingParams::default()).unwrap(),
        )
        .unwrap();
        f.set_velocity(|c, _| if c == Axis::X { 1.0 } else { 0.0 });
        f
    };
    let open_stream = || -> Fluid {
        let mut setup =
            ibm::isolated::IsolatedSetup::new(ibm::isolated::BodyKind::Sphere, 50.0, 4.0);
        setup.domain = [8.0, 5.0, 5.0];
        setup.upstream = 3.0;
        ibm::isolated::IsolatedBody::new(setup)
            .unwrap()
            .into_fluid()
    };
    type Build = Box<dyn Fn() -> Fluid + Sync>;
    let cases: Vec<(&str, Build)> = vec![
        (
            "SC array, explicit",
            Box::new(move || array(Diffusion::Explicit)),
        ),
        (
            "SC array, Crank-Nicolson",
            Box::new(move || array(Diffusion::CrankNicolson)),
        ),
        ("open-stream sphere", Box::new(open_stream)),
    ];
    for (name, build) in &cases {
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    let mut f = build();
                    for _ in 0..40 {
                        f.step().unwrap();
                    }
                    let loads = f.immersed().unwrap().loads()[0];
                    let data: Vec<f64> = f
                        .velocity()
                        .iter()
                        .flat_map(|c| c.data().to_vec())
                        .collect();
                    (data, loads, f.mean_pressure_gradient())
                })
        };
        let (one, two) = (run(1), run(2));
        assert!(
            one.0 == two.0,
            "{name}: velocity differs between 1 and 2 threads"
        );
        assert_eq!(one.1, two.1, "{name}: loads");
        assert_eq!(one.2, two.2, "{name}: mean pressure gradient");
    }
}

/// The two measures of an array's drag — the step-averaged immersed-body reaction and the
/// step-averaged mean pressure gradient — agree to round-off at steady state (each stage's
/// force alone differs by the O(Δt) marker slip its projection leaves).
#[test]
fn pressure_gradient_and_body_reaction_agree() {
    let r = periodic_array(Lattice::SimpleCubic, 0.125, 0.0, 8.0).unwrap();
    assert!(
        (r.k_pressure_gradient / r.k_total - 1.0).abs() < 1e-9,
        "K from dp/dx {} vs from the bodies {}",
        r.k_pressure_gradient,
        r.k_total
    );
}

/// Driving a body from outside: a bad index or a centre outside a bounded box is refused
/// and leaves the body as it was; a centre beyond a periodic face is wrapped into the box.
#[test]
fn body_kinematics_set_between_steps() {
    use ibm::body::{Body, Kinematics, Shape};
    use ibm::immersed::{ForcingParams, ImmersedBoundaries};
    use ibm::{Axis, BoundaryConditions, Fluid, FluidParams, Grid, VelocityBc};
    let grid = Grid::new([16, 16, 16], 1.0).unwrap();
    let bcs = BoundaryConditions::periodic().with_both(Axis::Z, VelocityBc::no_slip());
    let mut f = Fluid::new(grid.clone(), bcs, FluidParams::default()).unwrap();
    let start = [8.0, 8.0, 8.0];
    f.set_immersed(
        ImmersedBoundaries::new(
            &grid,
            vec![Body::fixed(Shape::Sphere { radius: 3.0 }, start)],
            ForcingParams::default(),
        )
        .unwrap(),
    )
    .unwrap();
    let at = |centre| Kinematics {
        centre,
        velocity: [0.1, 0.0, 0.0],
        angular_velocity: [0.0; 3],
    };
    let e = f.set_body_kinematics(1, at(start)).unwrap_err().to_string();
    assert!(e.contains("body index"), "{e}");
    // Crossing the bounded z faces is refused; the body keeps its state.
    let e = f
        .set_body_kinematics(0, at([8.0, 8.0, 1.0]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("body centre") && e.contains("cross"), "{e}");
    let body = f.immersed().unwrap().bodies()[0];
    assert_eq!(body.centre, start);
    assert_eq!(body.velocity, [0.0; 3]);
    // Beyond the periodic x face: wrapped (17.5 → 1.5), then it moves at V.
    f.set_body_kinematics(0, at([17.5, 8.0, 8.0])).unwrap();
    assert_eq!(f.immersed().unwrap().bodies()[0].centre, [1.5, 8.0, 8.0]);
    let dt = f.step().unwrap().dt;
    let x = f.immersed().unwrap().bodies()[0].centre[0];
    assert!((x - (1.5 + 0.1 * dt)).abs() < 1e-12, "{x}");
    assert!(f.immersed().unwrap().loads()[0]
        .force
        .iter()
        .all(|v| v.is_finite()));
}

/// Bidisperse random arrays: the species are the spheres asked for (counts from the volume
/// share, diameters about the Sauter mean), the bed-mean F is the volume-weighted species
/// mean Σ xᵢ Fᵢ/yᵢ² (the force balance: the IBM loads against the driving pressure
/// gradient), the large spheres carry the larger F, the gap is honoured in small
/// diameters — and a ratio, share or resolution out of range is refused naming it.
#[test]
fn bidisperse_arrays_report_the_drag_per_species() {
    use ibm::arrays::BinaryMixture;
    let bidisperse = |size_ratio, small_fraction| Lattice::Random {
        particles: 24,
        seed: 3,
        min_gap: None,
        mixture: Some(BinaryMixture {
            size_ratio,
            small_fraction,
        }),
    };
    let (phi, ratio, share) = (0.3, 2.0, 0.5);
    let r = periodic_array(bidisperse(ratio, share), phi, 10.0, 8.0).unwrap();
    assert_eq!(r.lattice, "bidisperse");
    assert!((r.phi - phi).abs() < 1e-12);
    let species = r.force_per_species.as_ref().unwrap();
    let radii = dem::packing::binary_radii(24, 0.5, ratio, share).unwrap();
    assert_eq!(species.len(), 2);
    assert_eq!(
        species[0].count,
        radii.iter().filter(|&&x| x == 0.5).count()
    );
    assert_eq!(species[0].count + species[1].count, 24);
    assert!((species[1].diameter_ratio / species[0].diameter_ratio - ratio).abs() < 1e-12);
    assert!((species[1].d_over_dx / species[0].d_over_dx - ratio).abs() < 1e-12);
    let shares: f64 = species.iter().map(|s| s.volume_fraction).sum();
    let sauter: f64 = species
        .iter()
        .map(|s| s.volume_fraction / s.diameter_ratio)
        .sum();
    assert!((shares - 1.0).abs() < 1e-12 && (sauter - 1.0).abs() < 1e-12);
    let bed: f64 = species
        .iter()
        .map(|s| s.volume_fraction * s.f_drag / s.diameter_ratio.powi(2))
        .sum();
    assert!(
        (bed / r.f_drag - 1.0).abs() < 1e-6,
        "bed mean {bed} vs {}",
        r.f_drag
    );
    assert!(species[1].f_drag > species[0].f_drag, "{species:?}");
    let packing = r.packing.as_ref().unwrap();
    assert!(r.min_gap >= packing.requested_min_gap - 1e-9, "{r:?}");
    assert!((r.min_gap_cells - r.min_gap * species[0].d_over_dx).abs() < 1e-9);
    for (lattice, d_over_dx, name) in [
        (bidisperse(3.5, share), 8.0, "`size_ratio`"),
        (bidisperse(1.0, share), 8.0, "`size_ratio`"),
        (bidisperse(ratio, 1.0), 8.0, "`small_fraction`"),
        (bidisperse(3.0, share), 5.0, "`d_over_dx`"),
    ] {
        let e = periodic_array(lattice, phi, 10.0, d_over_dx)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name), "{e}");
    }
}
