//! A body free to rotate (`Motion::Free`, centre held) driven by the fluid's torque.

use ibm::body::{Body, Motion, Shape};
use ibm::immersed::{ForcingParams, ImmersedBoundaries};
use ibm::{
    Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, Side, TimeStepControl,
    VelocityBc,
};

/// A neutrally buoyant sphere midway between the walls of a Stokes Couette flow, free to
/// rotate, spins at half the vorticity: ω_z = −G/2 for u = G (y − y_c) (Stokes flow
/// around a torque-free sphere in a linear shear; Jeffery 1922). The walls are 3 D from
/// the centre and the periodic images 6 D apart, which change the rate by O((a/H)³)
/// ≈ 0.1 %; the issue-12 acceptance is 2 %. The sphere starts at rest, so the spin is the
/// fluid's doing.
#[test]
fn a_free_sphere_in_couette_flow_spins_at_half_the_shear_rate() {
    let d_over_dx = 8.0;
    let n = (6.0 * d_over_dx) as usize;
    let h = 1.0 / d_over_dx;
    let (height, wall_speed) = (n as f64 * h, 0.05);
    let shear = 2.0 * wall_speed / height;
    let grid = Grid::new([n; 3], h).unwrap();
    let bcs = BoundaryConditions::periodic()
        .with(
            Axis::Y,
            Side::Low,
            VelocityBc::Wall {
                velocity: [-wall_speed, 0.0, 0.0],
            },
        )
        .with(
            Axis::Y,
            Side::High,
            VelocityBc::Wall {
                velocity: [wall_speed, 0.0, 0.0],
            },
        );
    // Crank–Nicolson at νΔt/h² = 2: the free spin is updated after every stage, so the
    // scheme's forcing order must hold for a moving target too.
    let params = FluidParams {
        density: 1.0,
        viscosity: 1.0,
        advection: false,
        diffusion: Diffusion::CrankNicolson,
        time_step: TimeStepControl::Adaptive {
            cfl: 0.5,
            fourier: 0.15,
            max_dt: 2.0 * h * h,
        },
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid.clone(), bcs, params).unwrap();
    let centre = [
        0.5 * height + 0.137 * h,
        0.5 * height,
        0.5 * height + 0.053 * h,
    ];
    let sphere = Body::fixed(Shape::Sphere { radius: 0.5 }, centre)
        .with_motion(Motion::Free { density: 1.0 });
    fluid
        .set_immersed(
            ImmersedBoundaries::new(&grid, vec![sphere], ForcingParams::default()).unwrap(),
        )
        .unwrap();
    fluid.set_velocity(|a, x| {
        if a == Axis::X {
            shear * (x[1] - centre[1])
        } else {
            0.0
        }
    });
    let spin = |f: &Fluid| f.immersed().unwrap().bodies()[0].angular_velocity;
    let mut previous = f64::INFINITY;
    for _ in 0..200 {
        for _ in 0..20 {
            fluid.step().unwrap();
        }
        let w = spin(&fluid)[2];
        if (w - previous).abs() < 1e-6 * w.abs() {
            break;
        }
        previous = w;
    }
    let w = spin(&fluid);
    let ratio = w[2] / (-0.5 * shear);
    eprintln!(
        "omega = {w:?}, omega_z / (-G/2) = {ratio:.4}, {} steps",
        fluid.steps()
    );
    assert!((ratio - 1.0).abs() < 0.02, "omega_z / (-G/2) = {ratio}");
    assert!(
        w[0].abs().max(w[1].abs()) < 1e-3 * w[2].abs(),
        "spin off the z axis: {w:?}"
    );
}

/// Free bodies hold their centre for now, and need a density.
#[test]
fn free_bodies_are_checked() {
    let grid = Grid::new([32; 3], 0.25).unwrap();
    let body = |motion, velocity| {
        Body::fixed(Shape::Sphere { radius: 1.0 }, [4.0; 3])
            .with_velocity(velocity)
            .with_motion(motion)
    };
    for (b, key) in [
        (body(Motion::Free { density: -1.0 }, [0.0; 3]), "density"),
        (
            body(Motion::Free { density: f64::NAN }, [0.0; 3]),
            "density",
        ),
        (
            body(Motion::Free { density: 1.0 }, [1.0, 0.0, 0.0]),
            "velocity",
        ),
    ] {
        let e = ImmersedBoundaries::new(&grid, vec![b], ForcingParams::default())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(key), "{e}");
    }
}
