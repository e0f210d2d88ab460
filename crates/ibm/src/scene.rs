//! Scene files: the TOML description behind `ibmdem run SCENE.toml`. Everything the
//! canned cases set up in code can be written here: domain, face conditions, fluid, time
//! stepping, bodies (inline or from a CSV of positions), forcing, stopping criteria and
//! output cadence. Unknown keys and unknown values are errors naming the key and the
//! allowed values. SI units. Example (all tables but `domain` and `fluid` optional):
//!
//! ```toml
//! [domain]
//! cells = [96, 48, 48]        # n_x, n_y, n_z (n_z = 1: 2-D)
//! spacing = 0.125             # h (m), the same on every axis
//! origin = [0.0, 0.0, 0.0]
//!
//! [boundaries]                # per face; `x`, `y`, `z` set both faces of an axis
//! x_low = { type = "inflow", velocity = [1.0, 0.0, 0.0] }
//! x_high = { type = "outflow" }
//! y = { type = "free-slip" }  # periodic | wall (velocity = [...]) | free-slip | inflow | outflow
//! z = { type = "periodic" }
//!
//! [fluid]
//! density = 1.0               # kg/m³
//! viscosity = 0.01            # Pa s
//! advection = true
//! diffusion = "explicit"      # or "crank-nicolson"
//! body_force = [0.0, 0.0, 0.0]          # N/m³
//! gravity = [0.0, 0.0, 0.0]             # m/s², acts on free bodies (buoyant weight)
//! mean_flow = { axis = "x", bulk_velocity = 1.0 }   # needs a periodic axis
//!
//! [time]                      # adaptive step by default ...
//! cfl = 0.5
//! fourier = 0.15              # explicit diffusion only
//! # max_dt = 1e-3            # cap on the adaptive step (s)
//! # dt = 1e-3                # ... or a fixed Δt (s), alone
//!
//! [forcing]
//! kernel = "roma3"            # or "peskin4"
//! corrections = 2            # explicit diffusion; with diffusion = "crank-nicolson"
//! # corrections_crank_nicolson = 4   # instead (each of its two forcings per stage)
//! retraction = 0.3            # r_d / h
//! # marker_space_corrections = false  # every correction pass on the grid (default: in
//! #                          # marker space for bodies that stay put; equal to round-off)
//!
//! [[bodies]]
//! shape = "sphere"            # or "cylinder" (2-D)
//! radius = 0.5
//! centre = [4.0, 3.0, 3.0]
//! angular_velocity = [0.0, 0.0, 0.0]    # optional: rotation about the centre (rad/s)
//! # velocity = [0.5, 0.0, 0.0]          # optional: translation at constant velocity (m/s)
//! # motion = "free"                     # driven by the fluid, gravity, contacts
//! # density = 1000.0                    #   (default "prescribed"), its density (kg/m³);
//! # fixed_position = true               #   optionally its centre held (free rotation)
//! # fixed_rotation = true               #   or its spin held
//! # release_gap = 0.01                  #   at its initial velocity until 0.01 m from a
//! # release_time = 0.5                  #   bounded face, or until t = 0.5 s
//! # restitution = 0.5                   # its own contact properties (free bodies with
//! # friction = 0.1                      #   [contacts]; also young, poisson for "real")
//!
//! [contacts]                  # optional: free bodies collide with each other and walls
//! mode = "stretched"          # or "real" (Hertz–Mindlin with young, poisson)
//! contact_steps = 8           # stretched: contact duration in fluid steps
//! # young = 1e7               # real: Young's modulus (Pa) and Poisson ratio
//! # poisson = 0.3
//! restitution = 0.97          # dry
//! friction = 0.3
//! substeps = 20               # dem sub-steps per contact time
//! lubrication = true          # normal lubrication below the resolved gap
//! fluid_load_off_above_stokes = 5.0  # a collision above this impact St feels no
//!                             #   resolved fluid load for at most 2 contact durations (inf: never)
//!
//! # bodies_file = "positions.csv"       # x,y,z,radius rows (header line), spheres
//!
//! [heat]                      # optional: the flow carries a temperature (crate::temperature)
//! conductivity = 0.026        # k (W/(m K))
//! prandtl = 0.7               # κ = ν/Pr ... or diffusivity = 2.2e-5 (m²/s), one of the two
//! initial_temperature = 300.0 # K (default 0)
//! inflow_temperature = 300.0  # K on inflow faces (default: initial_temperature)
//! surface_temperature = 350.0 # K, bodies without their own `temperature` (and bodies_file)
//! x_high = { type = "outflow" }        # per face, as [boundaries] (default: following the
//! y = { type = "flux", flux = 0.0 }    #   flow: inflow temperature, adiabatic walls and sides,
//! z_low = { type = "fixed", temperature = 280.0 }  # outflow); flux in W/m² into the fluid
//! # and per body: temperature = 350.0 (isothermal), with heat_capacity = 4e6 (ρ_p c_p,
//! #   J/(m³ K)) a lumped particle starting at that temperature
//!
//! [initial]                   # optional
//! velocity = "couette"        # linear profile between two moving walls (default "rest")
//!
//! [stop]
//! end_time = 20.0             # s
//! max_steps = 100000
//!
//! [output]
//! directory = "out"
//! vtk_every = 0               # steps between VTK snapshots (0: none): flow_*.vtk, bodies_*.vtk
//! loads_every = 1             # steps between rows of loads.csv (0: none): loads and motion
//! checkpoint_every = 0        # steps between checkpoints (0: only at the end)
//! # with [contacts]: collisions.csv (body, partner, start, end, impact speed, overlap)
//! ```

use crate::bc::{BoundaryConditions, InflowProfile, VelocityBc};
use crate::body::{Body, ContactMaterial, Motion, Release, Shape};
use crate::error::{invalid, io, Error, Result};
use crate::fluid::{Diffusion, Fluid, FluidParams, TimeStepControl};
use crate::forcing::MeanFlowControl;
use crate::grid::{Axis, Grid, Side};
use crate::immersed::contacts::{ContactMode, ContactParams, DEFAULT_CONTACT_STEPS};
use crate::immersed::{kernel::Kernel, ForcingParams, ImmersedBoundaries};
use crate::output::{write_bodies_vtk, write_collisions, write_vtk, LoadsWriter};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub domain: DomainSpec,
    #[serde(default)]
    pub boundaries: BoundarySpec,
    pub fluid: FluidSpec,
    #[serde(default)]
    pub time: TimeSpec,
    #[serde(default)]
    pub forcing: ForcingSpec,
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    /// Soft-sphere contacts of free bodies (none without the table).
    pub contacts: Option<ContactsSpec>,
    /// Heat: a temperature field (none without the table).
    pub heat: Option<HeatSpec>,
    /// The initial velocity field (default: at rest, or the inflow or bulk velocity).
    #[serde(default)]
    pub initial: InitialSpec,
    /// CSV of sphere positions `x,y,z,radius` (header line), relative to the scene file.
    pub bodies_file: Option<PathBuf>,
    #[serde(default)]
    pub stop: StopSpec,
    #[serde(default)]
    pub output: OutputSpec,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    pub cells: [usize; 3],
    pub spacing: f64,
    #[serde(default)]
    pub origin: [f64; 3],
}

/// One face's condition.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FaceSpec {
    Periodic,
    Wall {
        #[serde(default)]
        velocity: [f64; 3],
    },
    FreeSlip,
    Inflow {
        velocity: [f64; 3],
    },
    Outflow,
}

/// One face's temperature condition.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum HeatFaceSpec {
    Fixed {
        temperature: f64,
    },
    /// Heat flux into the fluid (W/m²).
    Flux {
        flux: f64,
    },
    Outflow,
}

/// `[heat]`: thermal properties, the initial and inflow temperatures, per-face conditions
/// (default: following the flow's faces) and the default surface temperature of bodies.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatSpec {
    pub conductivity: f64,
    pub diffusivity: Option<f64>,
    pub prandtl: Option<f64>,
    #[serde(default)]
    pub initial_temperature: f64,
    pub inflow_temperature: Option<f64>,
    pub surface_temperature: Option<f64>,
    pub x: Option<HeatFaceSpec>,
    pub y: Option<HeatFaceSpec>,
    pub z: Option<HeatFaceSpec>,
    pub x_low: Option<HeatFaceSpec>,
    pub x_high: Option<HeatFaceSpec>,
    pub y_low: Option<HeatFaceSpec>,
    pub y_high: Option<HeatFaceSpec>,
    pub z_low: Option<HeatFaceSpec>,
    pub z_high: Option<HeatFaceSpec>,
}

impl HeatSpec {
    fn params(
        &self,
        bcs: &BoundaryConditions,
        kinematic_viscosity: f64,
    ) -> Result<crate::temperature::ThermalParams> {
        use crate::bc::{TemperatureBc, TemperatureConditions};
        let diffusivity = match (self.diffusivity, self.prandtl) {
            (Some(kappa), None) => kappa,
            (None, Some(pr)) => {
                if !(pr.is_finite() && pr > 0.0) {
                    return Err(invalid("heat.prandtl", pr, "Pr > 0, finite"));
                }
                kinematic_viscosity / pr
            }
            _ => {
                return Err(invalid(
                    "heat",
                    "diffusivity and prandtl",
                    "exactly one of `diffusivity` (m²/s) and `prandtl`",
                ))
            }
        };
        let inflow = self.inflow_temperature.unwrap_or(self.initial_temperature);
        let mut boundary = TemperatureConditions::following(bcs, inflow);
        let faces = [
            (Axis::X, &self.x, &self.x_low, &self.x_high),
            (Axis::Y, &self.y, &self.y_low, &self.y_high),
            (Axis::Z, &self.z, &self.z_low, &self.z_high),
        ];
        for (axis, side, spec) in face_entries("heat", faces)? {
            if let Some(spec) = spec {
                let bc = match *spec {
                    HeatFaceSpec::Fixed { temperature } => TemperatureBc::Fixed(temperature),
                    HeatFaceSpec::Flux { flux } => TemperatureBc::HeatFlux(flux),
                    HeatFaceSpec::Outflow => TemperatureBc::Outflow,
                };
                boundary = boundary.with(axis, side, bc);
            }
        }
        Ok(crate::temperature::ThermalParams {
            diffusivity,
            conductivity: self.conductivity,
            initial_temperature: self.initial_temperature,
            boundary,
            formulation: crate::temperature::HeatFormulation::Temperature,
        })
    }
}

/// A per-face table's faces: for every face its own entry (`x_low`) or its axis's (`x`),
/// both being an error naming `table`; None where neither is given.
#[allow(clippy::type_complexity)]
fn face_entries<'a, T>(
    table: &'static str,
    faces: [(Axis, &'a Option<T>, &'a Option<T>, &'a Option<T>); 3],
) -> Result<Vec<(Axis, Side, Option<&'a T>)>> {
    let mut out = Vec::with_capacity(6);
    for (axis, both, low, high) in faces {
        for (side, one) in [(Side::Low, low), (Side::High, high)] {
            if both.is_some() && one.is_some() {
                return Err(invalid(
                    table,
                    format!(
                        "both `{}` and `{}_{}`",
                        axis.name(),
                        axis.name(),
                        if side == Side::Low { "low" } else { "high" }
                    ),
                    "one entry per face",
                ));
            }
            out.push((axis, side, one.as_ref().or(both.as_ref())));
        }
    }
    Ok(out)
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    pub x: Option<FaceSpec>,
    pub y: Option<FaceSpec>,
    pub z: Option<FaceSpec>,
    pub x_low: Option<FaceSpec>,
    pub x_high: Option<FaceSpec>,
    pub y_low: Option<FaceSpec>,
    pub y_high: Option<FaceSpec>,
    pub z_low: Option<FaceSpec>,
    pub z_high: Option<FaceSpec>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum AxisName {
    X,
    Y,
    Z,
}

impl From<AxisName> for Axis {
    fn from(a: AxisName) -> Axis {
        match a {
            AxisName::X => Axis::X,
            AxisName::Y => Axis::Y,
            AxisName::Z => Axis::Z,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeanFlowSpec {
    pub axis: AxisName,
    pub bulk_velocity: f64,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DiffusionSpec {
    #[default]
    Explicit,
    CrankNicolson,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    pub density: f64,
    pub viscosity: f64,
    #[serde(default = "yes")]
    pub advection: bool,
    #[serde(default)]
    pub diffusion: DiffusionSpec,
    #[serde(default)]
    pub body_force: [f64; 3],
    /// m/s², on free bodies as their buoyant weight (see [`FluidParams::gravity`]).
    #[serde(default)]
    pub gravity: [f64; 3],
    pub mean_flow: Option<MeanFlowSpec>,
}

fn yes() -> bool {
    true
}

/// Time stepping: adaptive (`cfl`, default 0.5; `fourier`, default 0.15, explicit
/// diffusion only; `max_dt` (s), default none, a cap that Crank–Nicolson runs without a
/// velocity scale need) or a fixed `dt`; giving `dt` with `cfl`, `fourier` or `max_dt` is
/// an error, as is `fourier` with Crank–Nicolson diffusion (nothing would use it).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    pub cfl: Option<f64>,
    pub fourier: Option<f64>,
    pub max_dt: Option<f64>,
    pub dt: Option<f64>,
}

const DEFAULT_CFL: f64 = 0.5;
const DEFAULT_FOURIER: f64 = 0.15;

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum KernelSpec {
    #[default]
    Roma3,
    Peskin4,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcingSpec {
    #[serde(default)]
    pub kernel: KernelSpec,
    /// Correction passes with explicit diffusion (default 2), and with Crank–Nicolson
    /// (default 4, for each of its two forcings per stage); the one the diffusion scheme
    /// does not use is refused.
    pub corrections: Option<usize>,
    pub corrections_crank_nicolson: Option<usize>,
    #[serde(default = "default_retraction")]
    pub retraction: f64,
    /// Correction passes in marker space where no body's stencils move (default true;
    /// [`ForcingParams::marker_space_corrections`]).
    #[serde(default = "default_marker_space_corrections")]
    pub marker_space_corrections: bool,
}

fn default_marker_space_corrections() -> bool {
    ForcingParams::default().marker_space_corrections
}

fn default_retraction() -> f64 {
    ForcingParams::default().retraction
}

impl Default for ForcingSpec {
    fn default() -> Self {
        ForcingSpec {
            kernel: KernelSpec::default(),
            corrections: None,
            corrections_crank_nicolson: None,
            retraction: default_retraction(),
            marker_space_corrections: default_marker_space_corrections(),
        }
    }
}

impl BodySpec {
    /// `motion`, `density`, `fixed_position` and `fixed_rotation` of body `i` as a
    /// [`Motion`], refusing keys that would be ignored.
    fn motion(&self, i: usize) -> Result<Motion> {
        let value = |v: String| format!("{v} (body {i})");
        match (self.motion.unwrap_or(MotionSpec::Prescribed), self.density) {
            (MotionSpec::Prescribed, None) => {
                let given = [
                    (
                        "bodies.fixed_position",
                        self.fixed_position.map(|f| f.to_string()),
                    ),
                    (
                        "bodies.fixed_rotation",
                        self.fixed_rotation.map(|f| f.to_string()),
                    ),
                    (
                        "bodies.release_time",
                        self.release_time.map(|t| t.to_string()),
                    ),
                    (
                        "bodies.release_gap",
                        self.release_gap.map(|g| g.to_string()),
                    ),
                ];
                for (key, given) in given {
                    if let Some(f) = given {
                        return Err(invalid(
                            key,
                            value(f),
                            "only with motion = \"free\" (a prescribed body moves as given)",
                        ));
                    }
                }
                Ok(Motion::Prescribed)
            }
            (MotionSpec::Prescribed, Some(density)) => Err(invalid(
                "bodies.density",
                value(density.to_string()),
                "only with motion = \"free\" (a prescribed body's density plays no part)",
            )),
            (MotionSpec::Free, None) => Err(invalid(
                "bodies.density",
                value("missing".into()),
                "the density of a free body, kg/m³ (motion = \"free\")",
            )),
            (MotionSpec::Free, Some(density)) => Ok(Motion::Free {
                density,
                fixed_position: self.fixed_position.unwrap_or(false),
                fixed_rotation: self.fixed_rotation.unwrap_or(false),
                release: match (self.release_time, self.release_gap) {
                    (None, None) => Release::Immediately,
                    (Some(t), None) => Release::AtTime(t),
                    (None, Some(g)) => Release::AtWallGap(g),
                    (Some(t), Some(_)) => {
                        return Err(invalid(
                            "bodies.release_time",
                            value(t.to_string()),
                            "release_time or release_gap, not both",
                        ))
                    }
                },
            }),
        }
    }
}

/// `[initial]`: `velocity = "couette"` starts a walled box at the linear profile between
/// its two moving walls (the Couette flow a shear case would otherwise wait a viscous
/// time for); the walls must face each other across one axis.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    pub velocity: Option<InitialVelocity>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum InitialVelocity {
    Rest,
    Couette,
}

/// `[contacts]`: how free bodies collide with each other and the walls (see
/// [`crate::immersed::contacts`]). Every key has a default.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactsSpec {
    /// `stretched` (default: a linear contact lasting `contact_steps` fluid steps) or
    /// `real` (Hertz–Mindlin with `young` and `poisson`, resolved by sub-steps).
    pub mode: Option<ContactModeSpec>,
    /// Stretched contacts: duration in fluid steps (default 8).
    pub contact_steps: Option<f64>,
    /// Dry restitution coefficient (default 0.97).
    pub restitution: Option<f64>,
    /// Sliding friction coefficient (default 0.3).
    pub friction: Option<f64>,
    /// Real contacts: Young's modulus (Pa, default 1e7) and Poisson ratio (default 0.3).
    pub young: Option<f64>,
    pub poisson: Option<f64>,
    /// `dem` sub-steps per contact time (default and least 20).
    pub substeps: Option<usize>,
    /// Normal lubrication below the resolved gap (default true).
    pub lubrication: Option<bool>,
    /// Impact Stokes number above which a body in contact is advanced without its
    /// resolved fluid load (default 5, `inf` never; see [`ContactParams`]).
    pub fluid_load_off_above_stokes: Option<f64>,
    /// Heat conduction through solid contacts (real contacts, a `[heat]` table, lumped or
    /// isothermal bodies): `batchelor-obrien`, `sun-chen`, `zhou-yu-horio` or `liggghts`
    /// (default none; see [`ContactParams::conduction`]).
    pub conduction: Option<ConductionSpec>,
    /// The solids' thermal conductivity (W/(m K), default 1), with `conduction`.
    pub conductivity: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum ConductionSpec {
    BatchelorObrien,
    SunChen,
    ZhouYuHorio,
    Liggghts,
}

impl ConductionSpec {
    fn model(self) -> dem::ConductionModel {
        match self {
            ConductionSpec::BatchelorObrien => dem::ConductionModel::BatchelorOBrien,
            ConductionSpec::SunChen => dem::ConductionModel::SunChen,
            ConductionSpec::ZhouYuHorio => dem::ConductionModel::ZhouYuHorio,
            ConductionSpec::Liggghts => dem::ConductionModel::Liggghts,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ContactModeSpec {
    Stretched,
    Real,
}

impl ContactsSpec {
    /// The contact parameters, refusing keys the mode does not use.
    pub fn params(&self) -> Result<ContactParams> {
        let defaults = ContactParams::default();
        let mode = match (self.mode.unwrap_or(ContactModeSpec::Stretched), self.contact_steps) {
            (ContactModeSpec::Stretched, steps) => ContactMode::Stretched {
                contact_steps: steps.unwrap_or(DEFAULT_CONTACT_STEPS),
            },
            (ContactModeSpec::Real, None) => ContactMode::Real,
            (ContactModeSpec::Real, Some(steps)) => {
                return Err(invalid(
                    "contacts.contact_steps",
                    steps,
                    "only with mode = \"stretched\" (a real contact lasts as long as its material says)",
                ))
            }
        };
        for (key, given) in [
            ("contacts.young", self.young),
            ("contacts.poisson", self.poisson),
        ] {
            if let (ContactMode::Stretched { .. }, Some(v)) = (mode, given) {
                return Err(invalid(
                    key,
                    v,
                    "young and poisson only with mode = \"real\" (a stretched contact's stiffness follows from its duration)",
                ));
            }
        }
        if let (None, Some(k)) = (self.conduction, self.conductivity) {
            return Err(invalid(
                "contacts.conductivity",
                k,
                "only with contacts.conduction (the solids' conductivity is read by the conduction model alone)",
            ));
        }
        let m = defaults.material;
        let params = ContactParams {
            mode,
            material: dem::Material {
                restitution: self.restitution.unwrap_or(m.restitution),
                friction: self.friction.unwrap_or(m.friction),
                young: self.young.unwrap_or(m.young),
                poisson: self.poisson.unwrap_or(m.poisson),
                conductivity: self.conductivity.unwrap_or(m.conductivity),
                ..m
            },
            conduction: self.conduction.map(ConductionSpec::model),
            substeps_per_contact: self.substeps.unwrap_or(defaults.substeps_per_contact),
            lubrication: self.lubrication.unwrap_or(defaults.lubrication),
            fluid_load_off_above_stokes: self
                .fluid_load_off_above_stokes
                .unwrap_or(defaults.fluid_load_off_above_stokes),
            ..defaults
        };
        params.validate()?;
        Ok(params)
    }
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ShapeSpec {
    Sphere,
    Cylinder,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub shape: ShapeSpec,
    pub radius: f64,
    pub centre: [f64; 3],
    /// Rotation about the centre (rad/s).
    pub angular_velocity: Option<[f64; 3]>,
    /// Translation at constant velocity (m/s), with or without rotation.
    pub velocity: Option<[f64; 3]>,
    /// `prescribed` (default) or `free` (driven by the fluid, gravity and contacts: needs
    /// `density`, kg/m³; `velocity` and `angular_velocity` are then its initial values;
    /// `fixed_position = true` holds the centre, `fixed_rotation = true` the spin).
    pub motion: Option<MotionSpec>,
    pub density: Option<f64>,
    pub fixed_position: Option<bool>,
    pub fixed_rotation: Option<bool>,
    /// Free bodies: keep the initial velocity and spin until this time (s), or until the
    /// surface comes within this gap (m) of a bounded face of the box.
    pub release_time: Option<f64>,
    pub release_gap: Option<f64>,
    /// Free bodies with `[contacts]`: this body's own dry restitution, friction and (real
    /// contacts) Young's modulus (Pa) and Poisson ratio, instead of `[contacts]`'s.
    pub restitution: Option<f64>,
    pub friction: Option<f64>,
    pub young: Option<f64>,
    pub poisson: Option<f64>,
    /// With `[heat]`: the surface temperature (K) — isothermal — or with `heat_capacity`
    /// (ρ_p c_p, J/(m³ K)) a lumped particle's initial temperature.
    pub temperature: Option<f64>,
    pub heat_capacity: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MotionSpec {
    Prescribed,
    Free,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    pub end_time: Option<f64>,
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

fn default_max_steps() -> u64 {
    100_000
}

impl Default for StopSpec {
    fn default() -> Self {
        StopSpec {
            end_time: None,
            max_steps: default_max_steps(),
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    #[serde(default = "default_directory")]
    pub directory: PathBuf,
    #[serde(default)]
    pub vtk_every: u64,
    #[serde(default = "one")]
    pub loads_every: u64,
    #[serde(default)]
    pub checkpoint_every: u64,
}

fn default_directory() -> PathBuf {
    PathBuf::from("out")
}
fn one() -> u64 {
    1
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            directory: default_directory(),
            vtk_every: 0,
            loads_every: 1,
            checkpoint_every: 0,
        }
    }
}

/// What `Scene::run` did.
#[derive(Clone, Debug, Serialize)]
pub struct SceneReport {
    pub cells: [usize; 3],
    pub bodies: usize,
    pub steps: u64,
    pub time: f64,
    pub wall_s: f64,
    /// Step-averaged loads of every body at the end: [fx, fy, fz, tx, ty, tz].
    pub loads: Vec<[f64; 6]>,
    /// Where every body is and how it moves at the end.
    pub bodies_final: Vec<BodyFinal>,
    /// `real` or `stretched` when contacts are on.
    pub contacts: Option<&'static str>,
    pub checkpoint: PathBuf,
    pub vtk_files: usize,
    /// With `[heat]`: each body's heat to the fluid outside it over the last step (W) and
    /// its surface temperature (K; a lumped particle's current one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heat_flows: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body_temperatures: Option<Vec<f64>>,
}

/// A body's state at the end of a run (m, m/s, rad/s).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct BodyFinal {
    pub centre: [f64; 3],
    pub velocity: [f64; 3],
    pub angular_velocity: [f64; 3],
}

impl Scene {
    /// Parse a scene; `base` resolves relative paths (the scene file's directory).
    pub fn parse(text: &str, base: &Path) -> Result<Self> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| Error::Io {
            path: "scene".into(),
            message: e.to_string(),
        })?;
        if let Some(f) = &scene.bodies_file {
            if f.is_relative() {
                scene.bodies_file = Some(base.join(f));
            }
        }
        if scene.output.directory.is_relative() {
            scene.output.directory = base.join(&scene.output.directory);
        }
        scene.validate()?;
        Ok(scene)
    }

    /// Read and parse a scene file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| io(path, e))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, base).map_err(|e| match e {
            Error::Io { message, .. } => Error::Io {
                path: path.display().to_string(),
                message,
            },
            e => e,
        })
    }

    /// `[time]` as a step control, refusing keys that would be ignored.
    fn time_step_control(&self) -> Result<TimeStepControl> {
        let t = &self.time;
        if let (Some(dt), true) = (
            t.dt,
            t.cfl.is_some() || t.fourier.is_some() || t.max_dt.is_some(),
        ) {
            return Err(invalid(
                "time.dt",
                dt,
                "alone: a fixed dt replaces the adaptive step, whose `cfl`, `fourier` and `max_dt` would be ignored (give one or the other)",
            ));
        }
        if let Some(max_dt) = t.max_dt.filter(|m| !(m.is_finite() && *m > 0.0)) {
            return Err(invalid("time.max_dt", max_dt, "a finite cap > 0 s"));
        }
        if let (Some(fourier), DiffusionSpec::CrankNicolson) = (t.fourier, self.fluid.diffusion) {
            return Err(invalid(
                "time.fourier",
                fourier,
                "only with explicit diffusion (Crank-Nicolson has no viscous step limit; remove the key)",
            ));
        }
        Ok(match t.dt {
            Some(dt) => TimeStepControl::Fixed(dt),
            None => TimeStepControl::Adaptive {
                cfl: t.cfl.unwrap_or(DEFAULT_CFL),
                fourier: t.fourier.unwrap_or(DEFAULT_FOURIER),
                max_dt: t.max_dt.unwrap_or(f64::INFINITY),
            },
        })
    }

    /// Checks that need no flow, each naming its key: domain, face velocities, forcing,
    /// stopping criteria (the flow's own checks name the fluid, time and body parameters).
    fn validate(&self) -> Result<()> {
        let d = &self.domain;
        if let Some(&n) = d.cells.iter().find(|&&n| n == 0) {
            return Err(invalid("domain.cells", n, "at least 1 cell per axis"));
        }
        if !(d.spacing.is_finite() && d.spacing > 0.0) {
            return Err(invalid(
                "domain.spacing",
                d.spacing,
                "a finite cell size > 0 m",
            ));
        }
        if d.origin.iter().any(|x| !x.is_finite()) {
            return Err(invalid(
                "domain.origin",
                format!("{:?}", d.origin),
                "finite coordinates (m)",
            ));
        }
        let b = &self.boundaries;
        for (key, face) in [
            ("boundaries.x", &b.x),
            ("boundaries.y", &b.y),
            ("boundaries.z", &b.z),
            ("boundaries.x_low", &b.x_low),
            ("boundaries.x_high", &b.x_high),
            ("boundaries.y_low", &b.y_low),
            ("boundaries.y_high", &b.y_high),
            ("boundaries.z_low", &b.z_low),
            ("boundaries.z_high", &b.z_high),
        ] {
            if let Some(FaceSpec::Wall { velocity } | FaceSpec::Inflow { velocity }) = face {
                if velocity.iter().any(|v| !v.is_finite()) {
                    return Err(invalid(
                        key,
                        format!("velocity = {velocity:?}"),
                        "a finite velocity (m/s)",
                    ));
                }
            }
        }
        let f = &self.forcing;
        match (self.fluid.diffusion, f.corrections, f.corrections_crank_nicolson) {
            (DiffusionSpec::CrankNicolson, Some(c), _) => {
                return Err(invalid(
                    "forcing.corrections",
                    c,
                    "only with explicit diffusion: with Crank-Nicolson give forcing.corrections_crank_nicolson (the passes of each of its two forcings per stage)",
                ))
            }
            (DiffusionSpec::Explicit, _, Some(c)) => {
                return Err(invalid(
                    "forcing.corrections_crank_nicolson",
                    c,
                    "only with diffusion = \"crank-nicolson\" (explicit diffusion uses forcing.corrections)",
                ))
            }
            _ => {}
        }
        for (key, passes) in [
            ("forcing.corrections", f.corrections),
            (
                "forcing.corrections_crank_nicolson",
                f.corrections_crank_nicolson,
            ),
        ] {
            let Some(passes) = passes else { continue };
            if passes > 10 {
                return Err(invalid(
                    key,
                    passes,
                    "0 ..= 10 correction passes (Breugem 2012 uses 2)",
                ));
            }
        }
        if let Some(t) = self.stop.end_time {
            if !(t.is_finite() && t > 0.0) {
                return Err(invalid("stop.end_time", t, "a finite time > 0 s"));
            }
        }
        if self.stop.max_steps == 0 {
            return Err(invalid("stop.max_steps", 0u64, ">= 1 step"));
        }
        Ok(())
    }

    /// The one axis whose two faces are walls moving at different velocities, and their
    /// velocities, for `[initial] velocity = "couette"`.
    fn couette_walls(&self, bcs: &BoundaryConditions) -> Result<(Axis, [f64; 3], [f64; 3])> {
        let pairs: Vec<_> = Axis::ALL
            .into_iter()
            .filter_map(
                |axis| match (bcs.face(axis, Side::Low), bcs.face(axis, Side::High)) {
                    (VelocityBc::Wall { velocity: low }, VelocityBc::Wall { velocity: high })
                        if low != high =>
                    {
                        Some((axis, *low, *high))
                    }
                    _ => None,
                },
            )
            .collect();
        match pairs.as_slice() {
            [one] => Ok(*one),
            _ => Err(invalid(
                "initial.velocity",
                format!("couette with {} pairs of walls moving apart", pairs.len()),
                "exactly one axis whose two faces are walls with different velocities",
            )),
        }
    }

    fn boundary_conditions(&self) -> Result<BoundaryConditions> {
        let b = &self.boundaries;
        let mut bcs = BoundaryConditions::periodic();
        let faces = [
            (Axis::X, &b.x, &b.x_low, &b.x_high),
            (Axis::Y, &b.y, &b.y_low, &b.y_high),
            (Axis::Z, &b.z, &b.z_low, &b.z_high),
        ];
        for (axis, side, spec) in face_entries("boundaries", faces)? {
            let spec = spec.unwrap_or(&FaceSpec::Periodic);
            let bc = match spec {
                FaceSpec::Periodic => VelocityBc::Periodic,
                FaceSpec::Wall { velocity } => VelocityBc::Wall {
                    velocity: *velocity,
                },
                FaceSpec::FreeSlip => VelocityBc::FreeSlip,
                FaceSpec::Inflow { velocity } => {
                    VelocityBc::Inflow(InflowProfile::Uniform(*velocity))
                }
                FaceSpec::Outflow => VelocityBc::ConvectiveOutflow,
            };
            bcs = bcs.with(axis, side, bc);
        }
        Ok(bcs)
    }

    fn bodies(&self) -> Result<Vec<Body>> {
        let surface = self.heat.as_ref().and_then(|h| h.surface_temperature);
        let thermal = |b: usize, temperature: Option<f64>, capacity: Option<f64>| match (
            self.heat.is_some(),
            temperature.or(surface),
            capacity,
        ) {
            (false, None, None) => Ok(crate::body::Thermal::Unspecified),
            (false, _, _) => Err(invalid(
                "bodies (temperature)",
                format!("given for body {b}"),
                "only with a [heat] table",
            )),
            (true, Some(t), None) => Ok(crate::body::Thermal::Isothermal(t)),
            (true, Some(t), Some(c)) => Ok(crate::body::Thermal::Lumped {
                temperature: t,
                heat_capacity: c,
            }),
            (true, None, _) => Err(invalid(
                "bodies (temperature)",
                format!("missing for body {b}"),
                "a `temperature` per body, or [heat] surface_temperature for all",
            )),
        };
        let mut bodies = Vec::with_capacity(self.bodies.len());
        for (i, b) in self.bodies.iter().enumerate() {
            let shape = match b.shape {
                ShapeSpec::Sphere => Shape::Sphere { radius: b.radius },
                ShapeSpec::Cylinder => Shape::Cylinder { radius: b.radius },
            };
            bodies.push(
                Body::fixed(shape, b.centre)
                    .with_velocity(b.velocity.unwrap_or_default())
                    .with_angular_velocity(b.angular_velocity.unwrap_or_default())
                    .with_motion(b.motion(i)?)
                    .with_contact_material(ContactMaterial {
                        restitution: b.restitution,
                        friction: b.friction,
                        young: b.young,
                        poisson: b.poisson,
                    })
                    .with_thermal(thermal(i, b.temperature, b.heat_capacity)?),
            );
        }
        if let Some(path) = &self.bodies_file {
            let first = bodies.len();
            for (k, body) in read_positions(path)?.into_iter().enumerate() {
                bodies.push(body.with_thermal(thermal(first + k, None, None)?));
            }
        }
        Ok(bodies)
    }

    /// Build the flow (at rest, at the uniform inflow velocity, or at the controlled bulk
    /// velocity).
    pub fn build(&self) -> Result<Fluid> {
        let d = &self.domain;
        let forcing = ForcingParams {
            kernel: match self.forcing.kernel {
                KernelSpec::Roma3 => Kernel::Roma3,
                KernelSpec::Peskin4 => Kernel::Peskin4,
            },
            corrections: self
                .forcing
                .corrections
                .unwrap_or(ForcingParams::default().corrections),
            corrections_crank_nicolson: self
                .forcing
                .corrections_crank_nicolson
                .unwrap_or(ForcingParams::default().corrections_crank_nicolson),
            retraction: self.forcing.retraction,
            marker_space_corrections: self.forcing.marker_space_corrections,
        };
        let bodies = self.bodies()?;
        let mut grid = Grid::new(d.cells, d.spacing)?.with_origin(d.origin);
        if !bodies.is_empty() && grid.ghost < forcing.kernel.ghost_layers() {
            grid = grid.with_ghost_layers(forcing.kernel.ghost_layers())?;
        }
        let f = &self.fluid;
        let params = FluidParams {
            density: f.density,
            viscosity: f.viscosity,
            advection: f.advection,
            diffusion: match f.diffusion {
                DiffusionSpec::Explicit => Diffusion::Explicit,
                DiffusionSpec::CrankNicolson => Diffusion::CrankNicolson,
            },
            body_force: f.body_force,
            gravity: f.gravity,
            mean_flow: f.mean_flow.map(|m| MeanFlowControl {
                axis: m.axis.into(),
                bulk_velocity: m.bulk_velocity,
            }),
            time_step: self.time_step_control()?,
            ..Default::default()
        };
        let bcs = self.boundary_conditions()?;
        let inflow = Side::BOTH.iter().find_map(|&s| match bcs.face(Axis::X, s) {
            VelocityBc::Inflow(InflowProfile::Uniform(u)) => Some(*u),
            _ => None,
        });
        let nu = params.viscosity / params.density;
        let mut fluid = Fluid::new(grid.clone(), bcs.clone(), params)?;
        if let Some(heat) = &self.heat {
            fluid.enable_temperature(heat.params(&bcs, nu)?)?;
        }
        if !bodies.is_empty() {
            let mut immersed = ImmersedBoundaries::new(&grid, bodies, forcing)?;
            if let Some(contacts) = &self.contacts {
                immersed = immersed.with_contacts(contacts.params()?)?;
            }
            fluid.set_immersed(immersed)?;
        } else if self.contacts.is_some() {
            return Err(invalid(
                "contacts",
                "given",
                "only with [[bodies]] (there is nothing to collide)",
            ));
        }
        if let Some(u) = inflow {
            fluid.set_velocity(|a, _| u[a.index()]);
        }
        if let Some(m) = &self.fluid.mean_flow {
            let axis: Axis = m.axis.into();
            fluid.set_velocity(|a, _| if a == axis { m.bulk_velocity } else { 0.0 });
        }
        if self.initial.velocity == Some(InitialVelocity::Couette) {
            let (axis, low, high) = self.couette_walls(fluid.boundary_conditions())?;
            let (origin, length) = (grid.origin[axis.index()], grid.lengths()[axis.index()]);
            fluid.set_velocity(|c, x| {
                let s = (x[axis.index()] - origin) / length;
                low[c.index()] + s * (high[c.index()] - low[c.index()])
            });
        }
        Ok(fluid)
    }

    /// Run the scene, optionally continuing from a checkpoint, writing the outputs as
    /// it goes; `progress(step, time)` is called after every step.
    pub fn run(
        &self,
        restart: Option<&Path>,
        mut progress: impl FnMut(u64, f64),
    ) -> Result<SceneReport> {
        let start = Instant::now();
        let mut fluid = self.build()?;
        if let Some(path) = restart {
            fluid.load_checkpoint(path)?;
        }
        let out = &self.output;
        std::fs::create_dir_all(&out.directory).map_err(|e| io(&out.directory, e))?;
        let mut loads = (out.loads_every > 0)
            .then(|| LoadsWriter::create(&out.directory.join("loads.csv"), restart.is_some()))
            .transpose()?;
        let checkpoint = out.directory.join("checkpoint.bin");
        let mut vtk_files = 0;
        let every = |n: u64, step: u64| n > 0 && step % n == 0;
        let end_time = self.stop.end_time.unwrap_or(f64::INFINITY);
        while fluid.steps() < self.stop.max_steps && fluid.time() < end_time * (1.0 - 1e-12) {
            fluid.step()?;
            let step = fluid.steps();
            progress(step, fluid.time());
            if let Some(w) = loads.as_mut().filter(|_| every(out.loads_every, step)) {
                w.record(&fluid)?;
            }
            if every(out.vtk_every, step) {
                write_vtk(&fluid, &out.directory.join(format!("flow_{step:08}.vtk")))?;
                vtk_files += 1;
                if fluid.immersed().is_some() {
                    let path = out.directory.join(format!("bodies_{step:08}.vtk"));
                    write_bodies_vtk(&fluid, &path)?;
                }
            }
            if every(out.checkpoint_every, step) {
                fluid.save_checkpoint(&checkpoint)?;
            }
        }
        if let Some(w) = loads.as_mut() {
            w.flush()?;
        }
        if let Some(log) = fluid.immersed().and_then(|ib| ib.collisions()) {
            write_collisions(
                &out.directory.join("collisions.csv"),
                log,
                restart.is_some(),
            )?;
        }
        fluid.save_checkpoint(&checkpoint)?;
        let loads = fluid
            .immersed()
            .map(|ib| {
                ib.loads()
                    .iter()
                    .map(|l| {
                        [
                            l.force[0],
                            l.force[1],
                            l.force[2],
                            l.torque[0],
                            l.torque[1],
                            l.torque[2],
                        ]
                    })
                    .collect()
            })
            .unwrap_or_default();
        let bodies_final = fluid.immersed().map_or(Vec::new(), |ib| {
            ib.bodies()
                .iter()
                .map(|b| BodyFinal {
                    centre: b.centre,
                    velocity: b.velocity,
                    angular_velocity: b.angular_velocity,
                })
                .collect()
        });
        let contacts = fluid
            .immersed()
            .and_then(|ib| ib.contact_params())
            .map(|c| c.mode.name());
        Ok(SceneReport {
            cells: fluid.grid().n,
            bodies: fluid.immersed().map_or(0, |ib| ib.bodies().len()),
            steps: fluid.steps(),
            time: fluid.time(),
            wall_s: start.elapsed().as_secs_f64(),
            loads,
            bodies_final,
            contacts,
            checkpoint,
            vtk_files,
            heat_flows: fluid
                .immersed()
                .and_then(|ib| ib.heat_flows())
                .map(<[f64]>::to_vec),
            body_temperatures: fluid
                .immersed()
                .and_then(|ib| ib.body_temperatures())
                .map(<[f64]>::to_vec),
        })
    }
}

/// Fixed spheres from a positions CSV (`dem::packing::read_csv`).
fn read_positions(path: &Path) -> Result<Vec<Body>> {
    Ok(dem::packing::read_csv(path)?
        .into_iter()
        .map(|s| Body::fixed(Shape::Sphere { radius: s.radius }, s.centre))
        .collect())
}
