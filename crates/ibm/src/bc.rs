//! Boundary conditions per domain face, as data, and the ghost-cell updates they imply.
//!
//! On the staggered grid a velocity component is *normal* to the faces of its own axis
//! (its boundary value sits exactly on the boundary face) and *tangential* to the other
//! two (its first interior value is half a cell inside, and the boundary condition is
//! imposed through a ghost value half a cell outside):
//!
//! | condition | normal component | tangential component (ghost) |
//! |---|---|---|
//! | `Periodic` | wrap | wrap |
//! | `Wall { velocity }` | 0 on the face | `2 U_wall − u_0` (linear, Dirichlet at the face) |
//! | `FreeSlip` | 0 on the face | `u_0` (zero gradient) |
//! | `Inflow(profile)` | profile on the face | `2 U_in − u_0` |
//! | `ConvectiveOutflow` | advanced by `∂u/∂t + U_c ∂u/∂n = 0`, flux-corrected | `u_0` (zero gradient) |
//!
//! Ghosts beyond the boundary face of a normal component are the odd reflection about the
//! boundary value. Pressure (and the pressure correction) is homogeneous Neumann on every
//! non-periodic face: the boundary-normal velocity is never corrected by the projection.

use crate::error::{Error, Result};
use crate::field::Field;
use crate::grid::{Axis, Grid, Location, Side};
use crate::poisson::{End, LineBc, LineLocation};
use std::fmt;
use std::sync::Arc;

/// Prescribed inflow velocity (m/s) on a face.
#[derive(Clone)]
pub enum InflowProfile {
    /// The same velocity vector everywhere on the face.
    Uniform([f64; 3]),
    /// Velocity as a function of the position (m) on the face, e.g. a linear shear
    /// `U + G y` (see [`InflowProfile::linear_shear`]).
    Function(Arc<dyn Fn([f64; 3]) -> [f64; 3] + Send + Sync>),
}

impl InflowProfile {
    /// Streamwise velocity `u_x = speed + gradient · (x_axis − offset)` along `axis`.
    pub fn linear_shear(speed: f64, gradient: f64, axis: Axis, offset: f64) -> Self {
        InflowProfile::Function(Arc::new(move |x: [f64; 3]| {
            [speed + gradient * (x[axis.index()] - offset), 0.0, 0.0]
        }))
    }

    pub fn velocity(&self, x: [f64; 3]) -> [f64; 3] {
        match self {
            InflowProfile::Uniform(u) => *u,
            InflowProfile::Function(f) => f(x),
        }
    }
}

impl fmt::Debug for InflowProfile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InflowProfile::Uniform(u) => write!(f, "Uniform({u:?})"),
            InflowProfile::Function(_) => write!(f, "Function(..)"),
        }
    }
}

/// Velocity boundary condition on one face of the domain.
#[derive(Clone, Debug)]
pub enum VelocityBc {
    Periodic,
    /// No-slip wall, optionally moving tangentially with `velocity` (m/s); the
    /// component normal to the wall must be zero.
    Wall {
        velocity: [f64; 3],
    },
    FreeSlip,
    Inflow(InflowProfile),
    ConvectiveOutflow,
}

impl VelocityBc {
    /// A stationary no-slip wall.
    pub fn no_slip() -> Self {
        VelocityBc::Wall { velocity: [0.0; 3] }
    }
    fn name(&self) -> &'static str {
        match self {
            VelocityBc::Periodic => "periodic",
            VelocityBc::Wall { .. } => "wall",
            VelocityBc::FreeSlip => "free-slip",
            VelocityBc::Inflow(_) => "inflow",
            VelocityBc::ConvectiveOutflow => "convective outflow",
        }
    }
}

/// How the ghost of a tangential component (or a cell-centred scalar) is set.
enum Tangential<'a> {
    Dirichlet(&'a (dyn Fn([f64; 3]) -> f64 + Sync)),
    Neumann,
    /// This inward normal gradient (units of the field per m): layer m's ghost is the
    /// mirror value plus (2m − 1) h times it.
    Gradient(f64),
}

/// How the boundary value of a normal component is set.
enum Normal<'a> {
    Value(&'a (dyn Fn([f64; 3]) -> f64 + Sync)),
    /// Part of the solution (convective outflow): left as it is.
    Keep,
}

/// The six face conditions of a box, `faces[axis][side]`.
#[derive(Clone, Debug)]
pub struct BoundaryConditions {
    faces: [[VelocityBc; 2]; 3],
}

impl Default for BoundaryConditions {
    /// Fully periodic.
    fn default() -> Self {
        BoundaryConditions {
            faces: std::array::from_fn(|_| [VelocityBc::Periodic, VelocityBc::Periodic]),
        }
    }
}

impl BoundaryConditions {
    /// Fully periodic box.
    pub fn periodic() -> Self {
        Self::default()
    }

    /// Set the condition on one face.
    pub fn with(mut self, axis: Axis, side: Side, bc: VelocityBc) -> Self {
        self.faces[axis.index()][side as usize] = bc;
        self
    }

    /// Set both faces of an axis.
    pub fn with_both(self, axis: Axis, bc: VelocityBc) -> Self {
        self.with(axis, Side::Low, bc.clone())
            .with(axis, Side::High, bc)
    }

    pub fn face(&self, axis: Axis, side: Side) -> &VelocityBc {
        &self.faces[axis.index()][side as usize]
    }

    pub fn is_periodic(&self, axis: Axis) -> bool {
        matches!(self.face(axis, Side::Low), VelocityBc::Periodic)
    }

    /// Faces with a convective outflow.
    pub fn outflow_faces(&self) -> impl Iterator<Item = (Axis, Side)> + '_ {
        Axis::ALL.into_iter().flat_map(move |a| {
            Side::BOTH
                .into_iter()
                .filter(move |&s| matches!(self.face(a, s), VelocityBc::ConvectiveOutflow))
                .map(move |s| (a, s))
        })
    }

    /// Check consistency with the grid.
    pub fn validate(&self, grid: &Grid) -> Result<()> {
        let err = |axis, side, reason: String| Error::BoundaryCondition { axis, side, reason };
        let mut any_inflow = false;
        for axis in Axis::ALL {
            let lo = self.face(axis, Side::Low);
            let hi = self.face(axis, Side::High);
            let n = grid.n[axis.index()];
            match (lo, hi) {
                (VelocityBc::Periodic, VelocityBc::Periodic) => continue,
                (VelocityBc::Periodic, other) | (other, VelocityBc::Periodic) => {
                    let side = if matches!(lo, VelocityBc::Periodic) {
                        Side::High
                    } else {
                        Side::Low
                    };
                    return Err(err(
                        axis,
                        side,
                        format!(
                            "`{}` faces a periodic face; an axis is periodic on both sides or on neither \
                             (an inflow or wall cannot sit on a periodic axis)",
                            other.name()
                        ),
                    ));
                }
                _ => {}
            }
            if axis == Axis::Z && n == 1 {
                return Err(err(
                    axis,
                    Side::Low,
                    "a 2-D scene (nz = 1) must be periodic in z".into(),
                ));
            }
            if n < grid.ghost.max(2) {
                return Err(err(
                    axis,
                    Side::Low,
                    format!(
                        "a non-periodic axis needs at least max(2, ghost layers = {}) cells, got {n}",
                        grid.ghost
                    ),
                ));
            }
            for side in Side::BOTH {
                match self.face(axis, side) {
                    VelocityBc::Wall { velocity } if velocity[axis.index()] != 0.0 => {
                        return Err(err(
                            axis,
                            side,
                            format!(
                                "a wall's velocity must be tangential: its {}-component is {} m/s, allowed 0 \
                                 (use an inflow to push fluid through a face)",
                                axis.name(),
                                velocity[axis.index()]
                            ),
                        ))
                    }
                    VelocityBc::Wall { velocity } if velocity.iter().any(|v| !v.is_finite()) => {
                        return Err(err(axis, side, "wall velocity must be finite".into()))
                    }
                    VelocityBc::Inflow(_) => any_inflow = true,
                    _ => {}
                }
            }
        }
        if any_inflow && self.outflow_faces().next().is_none() {
            let (axis, side) = Axis::ALL
                .into_iter()
                .flat_map(|a| Side::BOTH.map(|s| (a, s)))
                .find(|&(a, s)| matches!(self.face(a, s), VelocityBc::Inflow(_)))
                .unwrap();
            return Err(err(
                axis,
                side,
                "an inflow needs a convective outflow on some other face to carry its flux out"
                    .into(),
            ));
        }
        Ok(())
    }

    /// Boundary condition of the pressure (correction) along `axis`, cell-centred.
    pub fn pressure_line(&self, axis: Axis) -> LineBc {
        if self.is_periodic(axis) {
            LineBc::periodic(LineLocation::Cell)
        } else {
            LineBc::new(LineLocation::Cell, End::Neumann, End::Neumann)
        }
    }

    /// Boundary condition of velocity component `component` along `axis` for the
    /// implicit (Helmholtz) solve of its increment.
    pub fn velocity_line(&self, component: Axis, axis: Axis) -> LineBc {
        if self.is_periodic(axis) {
            let loc = if component == axis {
                LineLocation::Face
            } else {
                LineLocation::Cell
            };
            return LineBc::periodic(loc);
        }
        if component == axis {
            // The boundary values are known at the faces: unknowns are the interior faces.
            return LineBc::new(LineLocation::Face, End::Dirichlet, End::Dirichlet);
        }
        let end = |side| match self.face(axis, side) {
            VelocityBc::Wall { .. } | VelocityBc::Inflow(_) => End::Dirichlet,
            _ => End::Neumann,
        };
        LineBc::new(LineLocation::Cell, end(Side::Low), end(Side::High))
    }

    /// Largest speed (m/s) the boundaries impose (moving walls, inflow), sampled at the
    /// boundary faces: a velocity scale for the time step before the flow has one.
    pub fn boundary_speed(&self, grid: &Grid) -> f64 {
        let mut speed: f64 = 0.0;
        for axis in Axis::ALL {
            for side in Side::BOTH {
                match self.face(axis, side) {
                    VelocityBc::Wall { velocity } => {
                        speed = speed.max(velocity.iter().map(|v| v.abs()).sum())
                    }
                    VelocityBc::Inflow(profile) => {
                        for x in face_points(grid, axis, side) {
                            speed = speed.max(profile.velocity(x).iter().map(|v| v.abs()).sum());
                        }
                    }
                    _ => {}
                }
            }
        }
        speed
    }

    /// Update ghost values (and boundary values of the normal component) of velocity
    /// component `component`.
    pub fn fill_velocity_ghosts(&self, grid: &Grid, component: Axis, field: &mut Field) {
        let location = Location::Face(component);
        for axis in Axis::ALL {
            if self.is_periodic(axis) {
                fill_periodic(field, axis);
                continue;
            }
            for side in Side::BOTH {
                let c = component.index();
                let bc = self.face(axis, side);
                let zero = |_: [f64; 3]| 0.0;
                let wall_value;
                let inflow_normal;
                let inflow_tangential;
                if axis == component {
                    let rule = match bc {
                        VelocityBc::Wall { .. } | VelocityBc::FreeSlip => Normal::Value(&zero),
                        VelocityBc::Inflow(p) => {
                            inflow_normal = move |x: [f64; 3]| p.velocity(x)[c];
                            Normal::Value(&inflow_normal)
                        }
                        VelocityBc::ConvectiveOutflow => Normal::Keep,
                        VelocityBc::Periodic => unreachable!("validated"),
                    };
                    fill_normal(grid, field, location, axis, side, &rule);
                } else {
                    let rule = match bc {
                        VelocityBc::Wall { velocity } => {
                            let v = velocity[c];
                            wall_value = move |_: [f64; 3]| v;
                            Tangential::Dirichlet(&wall_value)
                        }
                        VelocityBc::Inflow(p) => {
                            inflow_tangential = move |x: [f64; 3]| p.velocity(x)[c];
                            Tangential::Dirichlet(&inflow_tangential)
                        }
                        VelocityBc::FreeSlip | VelocityBc::ConvectiveOutflow => Tangential::Neumann,
                        VelocityBc::Periodic => unreachable!("validated"),
                    };
                    fill_tangential(grid, field, location, axis, side, &rule);
                }
            }
        }
    }

    /// Update ghosts of a cell-centred scalar with homogeneous Neumann on every
    /// non-periodic face (pressure, pressure correction).
    pub fn fill_scalar_ghosts(&self, grid: &Grid, field: &mut Field) {
        for axis in Axis::ALL {
            if self.is_periodic(axis) {
                fill_periodic(field, axis);
            } else {
                for side in Side::BOTH {
                    fill_tangential(
                        grid,
                        field,
                        Location::Centre,
                        axis,
                        side,
                        &Tangential::Neumann,
                    );
                }
            }
        }
    }
}

/// Temperature condition on one face. Temperature lives at cell centres, so every
/// condition acts through the ghost half a cell outside the face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TemperatureBc {
    Periodic,
    /// The face held at this temperature (K): an isothermal wall, or the inflow
    /// temperature on an inflow face. Ghost `2 T_face − T_0`.
    Fixed(f64),
    /// This heat flux into the fluid through the face (W/m²); 0 is adiabatic.
    /// Ghost `T_0 + q h / k`.
    HeatFlux(f64),
    /// The condition of a convective-outflow face: zero normal gradient (ghost `T_0`), so
    /// the central advective flux through the face is `u_b T_0` — heat leaves with the
    /// flow, upwind — and conduction through the face is neglected, as it is for the
    /// velocity's convective outflow.
    Outflow,
}

impl TemperatureBc {
    fn name(&self) -> &'static str {
        match self {
            TemperatureBc::Periodic => "periodic",
            TemperatureBc::Fixed(_) => "fixed temperature",
            TemperatureBc::HeatFlux(_) => "heat flux",
            TemperatureBc::Outflow => "outflow",
        }
    }
}

/// The six temperature conditions of a box, `faces[axis][side]`.
#[derive(Clone, Debug, PartialEq)]
pub struct TemperatureConditions {
    faces: [[TemperatureBc; 2]; 3],
}

impl TemperatureConditions {
    /// The conditions a flow's faces imply: periodic where it is periodic, the inflow
    /// temperature `inflow_temperature` (K) on inflow faces, outflow on convective
    /// outflows, adiabatic walls and free-slip faces (so a free-slip side is a symmetry
    /// plane of the temperature as of the velocity).
    pub fn following(velocity: &BoundaryConditions, inflow_temperature: f64) -> Self {
        let faces = std::array::from_fn(|a| {
            [Side::Low, Side::High].map(|s| match velocity.face(Axis::ALL[a], s) {
                VelocityBc::Periodic => TemperatureBc::Periodic,
                VelocityBc::Inflow(_) => TemperatureBc::Fixed(inflow_temperature),
                VelocityBc::ConvectiveOutflow => TemperatureBc::Outflow,
                VelocityBc::Wall { .. } | VelocityBc::FreeSlip => TemperatureBc::HeatFlux(0.0),
            })
        });
        TemperatureConditions { faces }
    }

    /// Set the condition on one face.
    pub fn with(mut self, axis: Axis, side: Side, bc: TemperatureBc) -> Self {
        self.faces[axis.index()][side as usize] = bc;
        self
    }

    /// Every bounded face held at `temperature` (K).
    pub fn fixed_on_bounded_faces(mut self, temperature: f64) -> Self {
        for bc in self.faces.iter_mut().flatten() {
            if *bc != TemperatureBc::Periodic {
                *bc = TemperatureBc::Fixed(temperature);
            }
        }
        self
    }

    pub fn face(&self, axis: Axis, side: Side) -> TemperatureBc {
        self.faces[axis.index()][side as usize]
    }

    /// Consistency with the flow's conditions: periodic exactly where the flow is, a fixed
    /// temperature on every inflow face, outflow only on convective outflows, finite values.
    pub fn validate(&self, velocity: &BoundaryConditions) -> Result<()> {
        let err = |axis, side, reason: String| Error::BoundaryCondition { axis, side, reason };
        for axis in Axis::ALL {
            for side in Side::BOTH {
                let (t, v) = (self.face(axis, side), velocity.face(axis, side));
                let allowed = match (t, v) {
                    (TemperatureBc::Periodic, VelocityBc::Periodic) => true,
                    (_, VelocityBc::Periodic) | (TemperatureBc::Periodic, _) => false,
                    (TemperatureBc::Fixed(_), _) => true,
                    (_, VelocityBc::Inflow(_)) => false,
                    (TemperatureBc::Outflow, VelocityBc::ConvectiveOutflow) => true,
                    (TemperatureBc::Outflow, _) => false,
                    // Its ghost would add u_b q h/(2k) of advected heat to the flux.
                    (TemperatureBc::HeatFlux(_), VelocityBc::ConvectiveOutflow) => false,
                    (TemperatureBc::HeatFlux(_), _) => true,
                };
                if !allowed {
                    return Err(err(
                        axis,
                        side,
                        format!(
                            "temperature condition `{}` on a `{}` face; allowed: periodic with periodic, \
                             a fixed temperature on an inflow, outflow or fixed on a convective outflow, \
                             fixed or heat flux elsewhere",
                            t.name(),
                            v.name()
                        ),
                    ));
                }
                if let TemperatureBc::Fixed(x) | TemperatureBc::HeatFlux(x) = t {
                    if !x.is_finite() {
                        return Err(err(
                            axis,
                            side,
                            format!("{} = {x}: must be finite (K or W/m²)", t.name()),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Condition of a temperature increment along `axis` (Crank–Nicolson solve).
    pub fn line(&self, axis: Axis) -> LineBc {
        let end = |side| match self.face(axis, side) {
            TemperatureBc::Periodic => End::Periodic,
            TemperatureBc::Fixed(_) => End::Dirichlet,
            TemperatureBc::HeatFlux(_) | TemperatureBc::Outflow => End::Neumann,
        };
        LineBc::new(LineLocation::Cell, end(Side::Low), end(Side::High))
    }

    /// Whether no heat crosses any face: every face periodic or adiabatic.
    pub fn is_adiabatic(&self) -> bool {
        self.faces.iter().flatten().all(|bc| match bc {
            TemperatureBc::Periodic => true,
            TemperatureBc::HeatFlux(q) => *q == 0.0,
            TemperatureBc::Fixed(_) | TemperatureBc::Outflow => false,
        })
    }

    /// Update the ghosts of a temperature field; `conductivity` k (W/(m K)) turns a heat
    /// flux into a gradient.
    pub fn fill_ghosts(&self, grid: &Grid, field: &mut Field, conductivity: f64) {
        for axis in Axis::ALL {
            for side in Side::BOTH {
                let value;
                let rule = match self.face(axis, side) {
                    TemperatureBc::Periodic => {
                        if side == Side::Low {
                            fill_periodic(field, axis);
                        }
                        continue;
                    }
                    TemperatureBc::Fixed(t) => {
                        value = move |_: [f64; 3]| t;
                        Tangential::Dirichlet(&value)
                    }
                    TemperatureBc::HeatFlux(q) => Tangential::Gradient(q / conductivity),
                    TemperatureBc::Outflow => Tangential::Neumann,
                };
                fill_tangential(grid, field, Location::Centre, axis, side, &rule);
            }
        }
    }
}

/// Positions of the face centres of the boundary face `(axis, side)`.
pub fn face_points(grid: &Grid, axis: Axis, side: Side) -> impl Iterator<Item = [f64; 3]> + '_ {
    let a = axis.index();
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let coord = match side {
        Side::Low => grid.face(a, -1),
        Side::High => grid.face(a, grid.n[a] as isize - 1),
    };
    (0..grid.n[c]).flat_map(move |q| {
        (0..grid.n[b]).map(move |p| {
            let mut x = [0.0; 3];
            x[a] = coord;
            x[b] = grid.centre(b, p as isize);
            x[c] = grid.centre(c, q as isize);
            x
        })
    })
}

/// Slabs with fewer values than this are filled on the calling thread: a rayon round
/// trip costs more than the copy (in 2-D every slab is small).
const PARALLEL_FILL_MIN_LEN: usize = 1 << 14;

/// Visit every element of the slab at index `dst` along `axis` (over the full ghosted
/// extent of the other two axes) together with the element at index `src` on the same
/// line: `f(slice, dst offset, src offset, index of the dst element)`. Slabs normal to x
/// and y lie inside each k-plane, so planes are processed in parallel with offsets
/// relative to the plane; slabs normal to z are plane copies, done serially on the whole
/// array.
fn for_slab_pair(
    field: &mut Field,
    axis: Axis,
    dst: isize,
    src: isize,
    f: impl Fn(&mut [f64], usize, usize, [isize; 3]) + Sync,
) {
    use rayon::prelude::*;
    let a = axis.index();
    let g = field.ghost() as isize;
    let n = field.n().map(|v| v as isize);
    let s = field.stride().map(|v| v as isize);
    let field_len = field.data().len();
    let lines = |plane: &mut [f64], k: isize| {
        let inner = if a == 0 { 1 } else { 0 };
        for p in -g..n[inner] + g {
            let mut idx = [0isize; 3];
            idx[inner] = p;
            idx[2] = k;
            let base = (idx[0] + g) * s[0] + (idx[1] + g) * s[1];
            idx[a] = dst;
            f(
                plane,
                (base + dst * s[a]) as usize,
                (base + src * s[a]) as usize,
                idx,
            );
        }
    };
    if a < 2 {
        let plane_len = s[2] as usize;
        // Small fields: a rayon round trip costs more than the copy.
        let slab_len = field_len / (n[a] + 2 * g) as usize;
        if slab_len > PARALLEL_FILL_MIN_LEN {
            field
                .data_mut()
                .par_chunks_mut(plane_len)
                .enumerate()
                .for_each(|(kk, plane)| lines(plane, kk as isize - g));
        } else {
            field
                .data_mut()
                .chunks_mut(plane_len)
                .enumerate()
                .for_each(|(kk, plane)| lines(plane, kk as isize - g));
        }
    } else {
        let data = field.data_mut();
        for j in -g..n[1] + g {
            for i in -g..n[0] + g {
                let base = (i + g) * s[0] + (j + g) * s[1];
                f(
                    data,
                    (base + (dst + g) * s[2]) as usize,
                    (base + (src + g) * s[2]) as usize,
                    [i, j, dst],
                );
            }
        }
    }
}

fn fill_periodic(field: &mut Field, axis: Axis) {
    let n = field.n()[axis.index()] as isize;
    let g = field.ghost() as isize;
    if axis == Axis::Z {
        // Slabs normal to z are whole contiguous planes: copy them as blocks.
        let plane = field.stride()[2];
        let data = field.data_mut();
        for m in 1..=g {
            for (dst, src) in [
                (-m, (n - m).rem_euclid(n)),
                (n - 1 + m, (m - 1).rem_euclid(n)),
            ] {
                let (dst, src) = ((dst + g) as usize * plane, (src + g) as usize * plane);
                data.copy_within(src..src + plane, dst);
            }
        }
        return;
    }
    for m in 1..=g {
        for_slab_pair(field, axis, -m, (n - m).rem_euclid(n), |d, o, src, _| {
            d[o] = d[src]
        });
        for_slab_pair(
            field,
            axis,
            n - 1 + m,
            (m - 1).rem_euclid(n),
            |d, o, src, _| d[o] = d[src],
        );
    }
}

fn fill_tangential(
    grid: &Grid,
    field: &mut Field,
    location: Location,
    axis: Axis,
    side: Side,
    rule: &Tangential,
) {
    let n = field.n()[axis.index()] as isize;
    let g = field.ghost() as isize;
    let a = axis.index();
    let face = match side {
        Side::Low => grid.face(a, -1),
        Side::High => grid.face(a, n - 1),
    };
    for m in 1..=g {
        let (ghost, mirror) = match side {
            Side::Low => (-m, m - 1),
            Side::High => (n - 1 + m, n - m),
        };
        match rule {
            Tangential::Neumann => {
                for_slab_pair(field, axis, ghost, mirror, |d, o, src, _| d[o] = d[src])
            }
            Tangential::Gradient(g) => {
                // Ghost and mirror sit symmetrically about the face.
                let jump = 2.0 * (grid.centre(a, mirror) - face).abs() * g;
                for_slab_pair(field, axis, ghost, mirror, |d, o, src, _| {
                    d[o] = d[src] + jump
                })
            }
            Tangential::Dirichlet(value) => {
                for_slab_pair(field, axis, ghost, mirror, |d, o, src, idx| {
                    let mut x = grid.position(location, idx[0], idx[1], idx[2]);
                    x[a] = face;
                    d[o] = 2.0 * value(x) - d[src];
                })
            }
        }
    }
}

fn fill_normal(
    grid: &Grid,
    field: &mut Field,
    location: Location,
    axis: Axis,
    side: Side,
    rule: &Normal,
) {
    let n = field.n()[axis.index()] as isize;
    let g = field.ghost() as isize;
    let boundary = if side == Side::Low { -1 } else { n - 1 };
    if let Normal::Value(value) = rule {
        for_slab_pair(field, axis, boundary, boundary, |d, o, _, idx| {
            d[o] = value(grid.position(location, idx[0], idx[1], idx[2]))
        });
    }
    let layers = if side == Side::Low { g - 1 } else { g };
    for m in 1..=layers {
        let (ghost, mirror) = match side {
            Side::Low => (-1 - m, -1 + m),
            Side::High => (n - 1 + m, n - 1 - m),
        };
        // Odd reflection about the boundary value: ghost = 2 u_b − mirror.
        let offset = (ghost - boundary) * field.stride()[axis.index()] as isize;
        for_slab_pair(field, axis, ghost, mirror, |d, o, src, _| {
            let ub = d[(o as isize - offset) as usize];
            d[o] = 2.0 * ub - d[src];
        });
    }
}
