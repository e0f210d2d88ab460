//! Rigid bodies with prescribed kinematics.

/// Body shape. A `Cylinder` is a 2-D disc (axis z) for nz = 1 scenes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Sphere { radius: f64 },
    Cylinder { radius: f64 },
}

impl Shape {
    pub fn radius(&self) -> f64 {
        match *self {
            Shape::Sphere { radius } | Shape::Cylinder { radius } => radius,
        }
    }
}

/// Prescribed kinematics. Fixed and rotating bodies keep their markers fixed on the grid
/// (stencils cached once); a translating body moves them, and its stencils are rebuilt
/// every stage. Free bodies come with the coupled DEM.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    Fixed,
    /// Rotation about the centre at angular velocity ω (rad/s).
    Rotating {
        angular_velocity: [f64; 3],
    },
    /// Translation at constant velocity V (m/s): centre(t) = centre(0) + V t, wrapped on
    /// periodic axes.
    Translating {
        velocity: [f64; 3],
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub shape: Shape,
    /// Centre (m).
    pub centre: [f64; 3],
    pub motion: Motion,
}

impl Body {
    /// Rigid-body velocity at point x (m/s): ω × (x − c).
    pub fn velocity_at(&self, x: [f64; 3]) -> [f64; 3] {
        match self.motion {
            Motion::Fixed => [0.0; 3],
            Motion::Translating { velocity } => velocity,
            Motion::Rotating {
                angular_velocity: w,
            } => {
                let r = [
                    x[0] - self.centre[0],
                    x[1] - self.centre[1],
                    x[2] - self.centre[2],
                ];
                [
                    w[1] * r[2] - w[2] * r[1],
                    w[2] * r[0] - w[0] * r[2],
                    w[0] * r[1] - w[1] * r[0],
                ]
            }
        }
    }
}
