//! A body free to rotate (`Motion::Free`, centre held) driven by the fluid's torque: its
//! inputs here; the spin in Couette flow is the validation case `free-rotation-couette`.

use ibm::body::{Body, Motion, Shape};
use ibm::immersed::{ForcingParams, ImmersedBoundaries};
use ibm::Grid;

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
