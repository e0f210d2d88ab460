//! An isolated sphere (3-D) or circular cylinder (2-D, nz = 1) in a uniform stream: the
//! set-up behind the single-particle drag curve.
//!
//! Units are scaled so that the diameter D = 1 m, the free-stream speed U = 1 m/s and
//! ρ = 1 kg/m³; then μ = 1/Re and times are in D/U. Uniform inflow at x = 0, convective
//! outflow at x = L_x, free-slip (default) or periodic lateral faces. The body's centre
//! sits `upstream` diameters behind the inflow, on the lateral mid-planes (about which
//! the grid is mirror-symmetric); a small cross-flow puff in the initial field breaks the
//! symmetry so that unstable wakes shed.
//!
//! Lift and torque set-ups (a sphere is the intended body; the cylinder takes them too):
//! - **shear** `A = G D / U` (Bagchi & Balachandar's s; Kurose & Komori's α = A/2): the
//!   oncoming stream is u = U + G (y − y_c), imposed at the inflow, as the initial field
//!   and by the y faces, which become no-slip walls moving at the local shear velocity
//!   (the undisturbed shear is an exact solution, so only the body's disturbance feels
//!   them); the z faces stay `lateral`. Where A L_y / 2 > 1 the stream reverses near a
//!   y wall: allowed (the inflow face is a Dirichlet face, the outflow convects at the
//!   face's mean speed), but the reversed layer is then part of the domain effect.
//! - **spin** `W = Ω D / (2U)` (the surface speed over U): the body rotates about +z at
//!   Ω in the uniform stream. The Magnus direction is Ω × (u_p − u_f), the body's
//!   velocity relative to the stream (the catalogue's Ω_rel × u_rel with Ω_rel = −Ω,
//!   u_rel = u_f − u_p): −y for W > 0 here, where the stream runs along +x past a body at
//!   rest — towards the side whose surface moves with the stream (there the flow is
//!   faster and the pressure lower).
//! - **free rotation** (with shear): the centre is held, the spin follows the torque
//!   (Newton–Euler, body density = fluid density), starting from the fluid's rotation
//!   −G/2 about z; a torque-free sphere in Stokes shear keeps −G/2 (Jeffery 1922).
//! Lift coefficients are signed: `cl_shear` along +y times sign(A) (towards the faster
//! side), `cl_spin` along the Magnus direction, −y times sign(W); the torque coefficient is T_z / (½ρU²·πR³) for the
//! sphere (per unit length, T_z/(½ρU²·D·R), for the cylinder).
//!
//! With a Prandtl number the flow carries heat: the body's surface is held at T_s = 1 K,
//! the inflow at T_in = 0, k = 1 W/(m K) and κ = ν/Pr; the lateral faces are adiabatic
//! (symmetry planes) or periodic and the outflow face is zero-gradient. The Nusselt number
//! is Nu = Q / (π D k (T_s − T_in)) (per unit length for the cylinder), T_ref the inflow
//! temperature.
//!
//! Steady-state criterion: after `min_time`, the run stops when C_d and every lift
//! component changed by less than `steady_tolerance · C_d` over the last D/U (and Nu by
//! less than `steady_tolerance · Nu`). A run that
//! reaches `max_time` without meeting it is unsteady: means, their 95 % confidence
//! intervals (batch means, one batch per lift period) and the Strouhal number come from
//! the second half of the record.

use crate::bc::{BoundaryConditions, InflowProfile, TemperatureConditions, VelocityBc};
use crate::body::{Body, Motion, Shape};
use crate::diagnostics;
use crate::error::{invalid, Result};
use crate::field::Field;
use crate::fluid::{Diffusion, Fluid, FluidParams, TimeStepControl};
use crate::grid::{Axis, Grid, Location, Side};
use crate::immersed::{self, ForcingParams, ImmersedBoundaries};
use crate::temperature::ThermalParams;
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

/// Temperatures of the heat problem (K): the body's surface and the inflow (T_ref).
const SURFACE_TEMPERATURE: f64 = 1.0;
const INFLOW_TEMPERATURE: f64 = 0.0;

/// Which body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyKind {
    Sphere,
    /// 2-D circular cylinder, per unit length.
    Cylinder,
}

/// Condition on the four lateral faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Lateral {
    FreeSlip,
    Periodic,
}

/// A stretched grid around an isolated body: a uniform core of cells of size D/d_over_dx
/// around the body and geometrically growing cells out to the domain's faces. Lengths in
/// diameters from the body centre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Stretching {
    /// Uniform core: [upstream, downstream, lateral half-width] (D from the centre).
    pub core: [f64; 3],
    /// Largest ratio of neighbouring cell widths (1 < growth ≤ 1.5).
    pub growth: f64,
}

impl Default for Stretching {
    /// A core from 1 D upstream to 2.5 D downstream (the recirculation of a steady
    /// sphere wake to Re 200) and ±1 D laterally, growth 1.1. At Re 100, D/h 8 in a
    /// 30 × 20 × 20 D box, C_d moves by 0.08 % between this core and [1.5, 3, 1.5] D.
    fn default() -> Self {
        Stretching {
            core: [1.0, 2.5, 1.0],
            growth: 1.1,
        }
    }
}

/// Everything that defines an isolated-body run. Lengths in diameters, times in D/U.
#[derive(Clone, Debug, Serialize)]
pub struct IsolatedSetup {
    pub body: BodyKind,
    /// Re = U D / ν (> 0).
    pub re: f64,
    /// Cells per diameter.
    pub d_over_dx: f64,
    /// Domain [L_x, L_y, L_z] (L_z ignored for the cylinder).
    pub domain: [f64; 3],
    /// Distance from the inflow face to the body centre.
    pub upstream: f64,
    pub lateral: Lateral,
    pub diffusion: Diffusion,
    /// CFL number of the adaptive step.
    pub cfl: f64,
    pub min_time: f64,
    pub max_time: f64,
    /// Relative change of the coefficients per D/U below which the flow is steady.
    pub steady_tolerance: f64,
    /// Streamwise offset of the body centre from the nominal position, in cells (the
    /// diffuse-interface error oscillates with the body's sub-cell position).
    pub subcell_offset: f64,
    /// Prandtl number ν/κ: the flow carries heat (None: no temperature field).
    #[serde(rename = "pr", skip_serializing_if = "Option::is_none")]
    pub prandtl: Option<f64>,
    /// Shear of the oncoming stream, A = G D / U (|A| <= 1; None: uniform stream).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shear: Option<f64>,
    /// Prescribed spin about +z, W = Ω D / (2U) (|W| <= 5; None: not spinning).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spin: Option<f64>,
    /// Centre held, rotation free (needs `shear`; excludes `spin`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub free_rotation: bool,
    /// A stretched grid (None: uniform cells of size D/d_over_dx everywhere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stretching: Option<Stretching>,
    /// Grid sequencing: first run the same set-up at this coarser D/h to a steady state
    /// (or `max_time`), then start this grid from its flow, interpolated (None: start
    /// from the oncoming stream). For steady wakes; the fine run still has to meet the
    /// steady criterion on its own grid, after `min_time` on it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coarse_d_over_dx: Option<f64>,
}

impl IsolatedSetup {
    /// Another domain [L_x, L_y, L_z] in diameters, the body kept in its upstream third:
    /// the upstream length becomes L_x/3 where that is shorter than the current one (the
    /// wake needs the downstream two thirds).
    pub fn set_domain(&mut self, domain: [f64; 3]) {
        self.domain = domain;
        self.upstream = self.upstream.min(domain[0] / 3.0);
    }

    /// The default domain: sphere 15 × 10 × 10 D (5 D upstream), cylinder 120 × 80 D
    /// (40 D upstream); see the README for the blockage study behind these sizes (with
    /// free-slip sides a 2-D cylinder at Re 20 still feels a 40 D width: 60 × 40 D gives
    /// a C_d 2 % above 120 × 80 D).
    pub fn new(body: BodyKind, re: f64, d_over_dx: f64) -> Self {
        let (domain, upstream, max_time) = match body {
            BodyKind::Sphere => ([15.0, 10.0, 10.0], 5.0, 150.0),
            BodyKind::Cylinder => ([120.0, 80.0, 0.0], 40.0, 300.0),
        };
        IsolatedSetup {
            body,
            re,
            d_over_dx,
            domain,
            upstream,
            lateral: Lateral::FreeSlip,
            diffusion: Diffusion::Explicit,
            cfl: 0.5,
            min_time: 10.0,
            max_time,
            steady_tolerance: 1e-4,
            subcell_offset: 0.137,
            prandtl: None,
            shear: None,
            spin: None,
            free_rotation: false,
            stretching: None,
            coarse_d_over_dx: None,
        }
    }

    /// The stretched default ([`Stretching::default`], CFL 0.8): the sphere in a 30 × 20 × 20 D box
    /// with 10 D upstream, where the domain changes C_d at Re 100 by 0.17 % against a
    /// 60 × 40 × 40 D box (15 × 10 × 10 D: 1.0 %; README), at a quarter of the uniform
    /// 15 × 10 × 10 D grid's cells; the cylinder in the uniform default's 120 × 80 D.
    pub fn stretched(body: BodyKind, re: f64, d_over_dx: f64) -> Self {
        let mut setup = IsolatedSetup::new(body, re, d_over_dx);
        if body == BodyKind::Sphere {
            setup.domain = [30.0, 20.0, 20.0];
            setup.upstream = 10.0;
        }
        setup.stretching = Some(Stretching::default());
        // The steady C_d's dependence on Δt is small (the IBM's O(Δt) slip): at Re 100,
        // D/h 8, CFL 0.5 → 0.8 moves it by +0.05 % and saves 37 % of the steps.
        setup.cfl = 0.8;
        setup
    }

    /// Frontal area over the cross-section of the domain (D²π/4 / (L_y L_z) or D / L_y).
    pub fn blockage(&self) -> f64 {
        match self.body {
            BodyKind::Sphere => PI / 4.0 / (self.domain[1] * self.domain[2]),
            BodyKind::Cylinder => 1.0 / self.domain[1],
        }
    }

    /// Every setting checked, naming the parameter and its range (`IsolatedBody::new`
    /// calls it; campaigns call it for every point before the first run).
    pub fn validate(&self) -> Result<()> {
        crate::resolution::check_d_over_dx(self.d_over_dx)?;
        crate::resolution::check_re("re", self.re, self.d_over_dx, "D", false)?;
        let lateral_axes = if self.body == BodyKind::Sphere { 2 } else { 1 };
        for a in 0..=lateral_axes {
            if !(self.domain[a] >= 3.0 && self.domain[a] <= 1000.0) {
                return Err(invalid(
                    "domain",
                    format!("{:?}", self.domain),
                    "every extent 3 ..= 1000 diameters",
                ));
            }
        }
        if !(self.upstream >= 1.5 && self.upstream <= self.domain[0] - 1.5) {
            return Err(invalid(
                "upstream",
                self.upstream,
                format!(
                    "1.5 <= upstream <= L_x - 1.5 = {} diameters",
                    self.domain[0] - 1.5
                ),
            ));
        }
        if !(self.cfl > 0.0 && self.cfl <= 1.0) {
            return Err(invalid("cfl", self.cfl, "0 < CFL <= 1"));
        }
        if !(self.min_time >= 0.0 && self.max_time > self.min_time && self.max_time <= 1e4) {
            return Err(invalid(
                "max_time",
                self.max_time,
                format!("min_time = {} < max_time <= 10000 D/U", self.min_time),
            ));
        }
        if !(0.0..1.0).contains(&self.subcell_offset) {
            return Err(invalid(
                "subcell_offset",
                self.subcell_offset,
                "0 <= offset < 1 cell",
            ));
        }
        if let Some(pr) = self.prandtl {
            if !(pr.is_finite() && (1e-3..=1e3).contains(&pr)) {
                return Err(invalid("pr", pr, "1e-3 <= Pr <= 1000"));
            }
            crate::resolution::check_re("pe", self.re * pr, self.d_over_dx, "D", false)?;
        }
        if let Some(a) = self.shear {
            if !(a.is_finite() && a.abs() <= 1.0) {
                return Err(invalid("shear", a, "|A| = |G D / U| <= 1"));
            }
        }
        if let Some(w) = self.spin {
            if !(w.is_finite() && w.abs() <= 5.0) {
                return Err(invalid("spin", w, "|W| = |Ω D / (2U)| <= 5"));
            }
        }
        if self.shear.is_some() && self.spin.is_some() {
            return Err(invalid(
                "spin",
                format!("{:?} with shear {:?}", self.spin, self.shear),
                "a spin in a uniform stream only (not combined with a shear)",
            ));
        }
        if self.free_rotation && (self.shear.unwrap_or(0.0) == 0.0 || self.spin.is_some()) {
            return Err(invalid(
                "free_rotation",
                format!("shear {:?}, spin {:?}", self.shear, self.spin),
                "a shear A ≠ 0 and no prescribed spin",
            ));
        }
        if let Some(st) = &self.stretching {
            let [up, down, half] = st.core;
            let lateral = if self.body == BodyKind::Sphere { 2 } else { 1 };
            let half_limit = (1..=lateral)
                .map(|a| 0.5 * self.domain[a])
                .fold(f64::INFINITY, f64::min);
            if !(up >= 1.0 && up <= self.upstream)
                || !(down >= 1.0 && down <= self.domain[0] - self.upstream)
                || !(half >= 1.0 && half <= half_limit)
            {
                return Err(invalid(
                    "core",
                    format!("{:?}", st.core),
                    format!(
                        "[upstream, downstream, half-width] of at least 1 D each, inside the \
                         domain: upstream <= {}, downstream <= {}, half-width <= {half_limit} D",
                        self.upstream,
                        self.domain[0] - self.upstream
                    ),
                ));
            }
            if !(st.growth > 1.0 && st.growth <= 1.5) {
                return Err(invalid("growth", st.growth, "1 < growth <= 1.5"));
            }
            if self.prandtl.is_some() {
                return Err(invalid(
                    "stretching",
                    "with heat",
                    "a uniform grid when the flow carries heat (--grid uniform)",
                ));
            }
            if self.lateral == Lateral::Periodic {
                return Err(invalid(
                    "stretching",
                    "with periodic lateral faces",
                    "free-slip sides (only bounded axes are stretched; --grid uniform for periodic)",
                ));
            }
        }
        if let Some(coarse) = self.coarse_d_over_dx {
            let lowest = crate::resolution::D_OVER_DX_RANGE.0;
            if !(coarse >= lowest && coarse < self.d_over_dx) {
                return Err(invalid(
                    "coarse_d_over_dx",
                    coarse,
                    format!(
                        "{lowest} <= D/h < the run's {} cells per diameter",
                        self.d_over_dx
                    ),
                ));
            }
            if self.prandtl.is_some() {
                return Err(invalid(
                    "coarse_d_over_dx",
                    coarse,
                    "none when the flow carries heat (the temperature is not carried over)",
                ));
            }
        }
        if !(self.steady_tolerance > 0.0 && self.steady_tolerance < 1.0) {
            return Err(invalid(
                "steady_tolerance",
                self.steady_tolerance,
                "0 < tolerance < 1 (a fraction of C_d per D/U)",
            ));
        }
        Ok(())
    }
}

/// Result of an isolated-body run (coefficients on ½ρU²·D²π/4, or ½ρU²·D per length).
#[derive(Clone, Debug, Serialize)]
pub struct IsolatedReport {
    /// The set-up (its fields appear at the top level of the JSON).
    #[serde(flatten)]
    pub setup: IsolatedSetup,
    pub blockage: f64,
    /// Drag coefficient (mean over the averaging window when unsteady).
    pub cd: f64,
    /// 95 % confidence half-width of `cd` (0 when steady).
    pub cd_ci95: f64,
    /// Magnitude of the (mean) lift coefficient vector.
    pub cl: f64,
    /// Lift coefficient components [C_y, C_z] (C_z = 0 for the cylinder).
    pub cl_components: [f64; 2],
    /// Half the peak-to-peak lift over the averaging window (0 when steady).
    pub cl_amplitude: f64,
    /// Torque on the body about its centre at the end of the run, in units of ρU²D³
    /// (per unit length for the cylinder: ρU²D²); zero for a fixed symmetric body up to
    /// discretisation error.
    pub torque: [f64; 3],
    /// With shear: the lift coefficient along +y times sign(A), positive towards the
    /// faster side (mean over the averaging window when unsteady).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cl_shear: Option<f64>,
    /// With spin: the lift coefficient along the Magnus direction Ω × (u_p − u_f), which
    /// is −y times sign(W) (positive when the lift is Rubinow–Keller's way).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cl_spin: Option<f64>,
    /// With shear or spin: T_z / (½ρU²·πR³) (sphere; T_z/(½ρU²·D·R) per length in 2-D),
    /// signed, at the end of the run (not a window mean; the steady test watches the
    /// force coefficients, not the torque).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_coefficient: Option<f64>,
    /// With free rotation: the body's spin about z (U/D) at the end, and ω_z over the
    /// fluid's rotation −G/2 (1 for a torque-free sphere in Stokes shear).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_z: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_ratio: Option<f64>,
    /// Strouhal number f D / U of the lift (None when steady).
    pub st: Option<f64>,
    /// Recirculation length behind the rear surface along the centreline (diameters).
    pub wake_length: f64,
    pub steady: bool,
    /// Relative change of C_d over the last D/U.
    pub residual: f64,
    /// Averaging window [t_0, t_1] (D/U) of the unsteady means.
    pub averaging_window: Option<[f64; 2]>,
    pub time: f64,
    pub steps: u64,
    pub cells: usize,
    pub grid: [usize; 3],
    /// Marker slip of the projected end-of-step velocity / U: max and RMS over the
    /// markers; and the largest slip left before the last forcing pass.
    pub marker_slip_max: f64,
    pub marker_slip_rms: f64,
    pub forcing_residual_max: f64,
    /// max|∇·u| h / max|u|.
    pub divergence: f64,
    pub dt: f64,
    pub wall_s: f64,
    /// Where the step time went (fractions of the total; this grid's steps).
    pub time_shares: TimeShares,
    /// With grid sequencing: the coarse run this one started from (its wall time is
    /// included in `wall_s`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coarse: Option<CoarseStage>,
    /// With heat: the Péclet number Re Pr, the Nusselt number (mean over the averaging
    /// window when unsteady), its 95 % half-width and the reference temperature's name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pe: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nusselt: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nusselt_ci95: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_ref_method: Option<&'static str>,
    /// With heat: the lowest and highest temperature of the fluid (cell centres outside
    /// the body) at the end. The exact field lies between T_in = 0 and T_s = 1; central
    /// advection at a cell Péclet number U h/κ above 2 over- and undershoots, and these
    /// say by how much.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature_range: Option<[f64; 2]>,
}

/// The coarse stage of a grid-sequenced run.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CoarseStage {
    pub d_over_dx: f64,
    pub cd: f64,
    pub steady: bool,
    pub time: f64,
    pub steps: u64,
    pub cells: usize,
    pub wall_s: f64,
}

/// Fractions of the step time per stage of the algorithm.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TimeShares {
    pub predictor: f64,
    pub boundaries: f64,
    pub helmholtz: f64,
    pub immersed: f64,
    pub poisson: f64,
    pub projection: f64,
}

impl TimeShares {
    pub fn of(t: &crate::fluid::Timings) -> Self {
        let total = t.total().as_secs_f64().max(1e-30);
        let f = |d: std::time::Duration| d.as_secs_f64() / total;
        TimeShares {
            predictor: f(t.predictor),
            boundaries: f(t.boundaries),
            helmholtz: f(t.helmholtz),
            immersed: f(t.immersed),
            poisson: f(t.poisson),
            projection: f(t.projection),
        }
    }
}

/// The isolated-body flow, ready to run (or to receive an initial field first).
pub struct IsolatedBody {
    setup: IsolatedSetup,
    fluid: Fluid,
    centre: [f64; 3],
}

/// How two spheres of a pair sit in the stream ([`IsolatedBody::pair`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PairArrangement {
    /// Line of centres across the stream (along y): the flow is mirror-symmetric about
    /// the plane between them.
    SideBySide,
    /// Line of centres along the stream: the second sits in the first's wake.
    Tandem,
}

impl IsolatedBody {
    /// One body at the nominal position, its surface held at T_s = 1 with heat.
    pub fn new(setup: IsolatedSetup) -> Result<Self> {
        let shape = match setup.body {
            BodyKind::Cylinder => Shape::Cylinder { radius: 0.5 },
            BodyKind::Sphere => Shape::Sphere { radius: 0.5 },
        };
        // Ω = 2 W U / D; a free spin starts at the fluid's rotation −G/2 (G = A U / D).
        let (spin, motion) = match (setup.spin, setup.shear, setup.free_rotation) {
            (Some(w), _, _) => (2.0 * w, Motion::Prescribed),
            (None, Some(a), true) => (-0.5 * a, Motion::free_rotation(1.0)),
            _ => (0.0, Motion::Prescribed),
        };
        Self::with_bodies(setup, |centre| {
            vec![Body::fixed(shape, centre)
                .with_angular_velocity([0.0, 0.0, spin])
                .with_motion(motion)
                .with_surface_temperature(SURFACE_TEMPERATURE)]
        })
    }

    /// Two isothermal spheres at T = ±½ (the inflow at 0, their mean) with surface gap
    /// `gap` (D), centred on the nominal position: the stream's version of the
    /// conduction pair ([`crate::conduction`]). Body 0 is the hot one, and upstream in
    /// tandem. Loads and C_d, Nu of the report are body 0's.
    pub fn pair(setup: IsolatedSetup, gap: f64, arrangement: PairArrangement) -> Result<Self> {
        if setup.body != BodyKind::Sphere || setup.prandtl.is_none() {
            return Err(invalid(
                "pair",
                format!("{:?} with Pr {:?}", setup.body, setup.prandtl),
                "spheres in a flow that carries heat",
            ));
        }
        if !(gap.is_finite() && gap > 0.0 && gap <= 10.0) {
            return Err(invalid("gap", gap, "0 < gap <= 10 diameters"));
        }
        let half = 0.5 * (1.0 + gap);
        let axis = match arrangement {
            PairArrangement::SideBySide => 1,
            PairArrangement::Tandem => 0,
        };
        let (lengths, upstream) = (setup.domain, setup.upstream);
        let fits = if axis == 0 {
            upstream - half >= 1.0 && lengths[0] - upstream - half >= 2.0
        } else {
            lengths[1] >= 2.0 * half + 3.0
        };
        if !fits {
            return Err(invalid(
                "gap",
                gap,
                format!("a pair that leaves 1 D of fluid upstream, 2 D downstream and 1 D to the sides ({arrangement:?} in a {lengths:?} D domain, {upstream} D upstream)"),
            ));
        }
        Self::with_bodies(setup, |centre| {
            [(-half, 0.5), (half, -0.5)]
                .map(|(offset, temperature)| {
                    let mut c = centre;
                    c[axis] += offset;
                    Body::fixed(Shape::Sphere { radius: 0.5 }, c)
                        .with_surface_temperature(temperature)
                })
                .to_vec()
        })
    }

    /// The flow of `setup` around the bodies `bodies(nominal centre)`.
    fn with_bodies(
        setup: IsolatedSetup,
        bodies: impl FnOnce([f64; 3]) -> Vec<Body>,
    ) -> Result<Self> {
        setup.validate()?;
        let two_d = setup.body == BodyKind::Cylinder;
        let h = 1.0 / setup.d_over_dx;
        let (grid, nominal_x) = isolated_grid(&setup)?;
        let lengths = grid.lengths();
        // On the lateral mid-planes (the grid is mirror-symmetric about them, so a steady
        // wake carries no spurious lift); off the x grid lines by a fraction of a cell.
        let centre = [
            nominal_x + setup.subcell_offset * h,
            0.5 * lengths[1],
            0.5 * if two_d { h } else { lengths[2] },
        ];
        // The oncoming stream u_x(y) = U + G (y − y_c), G = A U / D (A = 0: uniform).
        let shear = setup.shear.unwrap_or(0.0);
        let stream = move |y: f64| 1.0 + shear * (y - centre[1]);
        let lateral = match setup.lateral {
            Lateral::FreeSlip => VelocityBc::FreeSlip,
            Lateral::Periodic => VelocityBc::Periodic,
        };
        let mut bcs = BoundaryConditions::periodic()
            .with(
                Axis::X,
                Side::Low,
                VelocityBc::Inflow(match setup.shear {
                    None => InflowProfile::Uniform([1.0, 0.0, 0.0]),
                    Some(a) => InflowProfile::linear_shear(1.0, a, Axis::Y, centre[1]),
                }),
            )
            .with(Axis::X, Side::High, VelocityBc::ConvectiveOutflow);
        bcs = match setup.shear {
            None => bcs.with_both(Axis::Y, lateral.clone()),
            Some(_) => bcs
                .with(
                    Axis::Y,
                    Side::Low,
                    VelocityBc::Wall {
                        velocity: [stream(0.0), 0.0, 0.0],
                    },
                )
                .with(
                    Axis::Y,
                    Side::High,
                    VelocityBc::Wall {
                        velocity: [stream(lengths[1]), 0.0, 0.0],
                    },
                ),
        };
        if !two_d {
            bcs = bcs.with_both(Axis::Z, lateral);
        }
        let params = FluidParams {
            density: 1.0,
            viscosity: 1.0 / setup.re,
            advection: true,
            diffusion: setup.diffusion,
            time_step: TimeStepControl::adaptive(setup.cfl),
            ..Default::default()
        };
        let mut fluid = Fluid::new(grid.clone(), bcs.clone(), params)?;
        if let Some(pr) = setup.prandtl {
            fluid.enable_temperature(ThermalParams {
                diffusivity: 1.0 / (setup.re * pr),
                conductivity: 1.0,
                initial_temperature: INFLOW_TEMPERATURE,
                boundary: TemperatureConditions::following(&bcs, INFLOW_TEMPERATURE),
                formulation: crate::temperature::HeatFormulation::Temperature,
            })?;
        }
        fluid.set_immersed(ImmersedBoundaries::new(
            &grid,
            bodies(centre),
            ForcingParams::default(),
        )?)?;
        // The oncoming stream plus a small cross-flow puff one diameter behind the body: it breaks
        // the mirror symmetry so an unstable wake starts shedding within a few D/U instead
        // of waiting for round-off, and it is washed out of a stable one.
        fluid.set_velocity(|a, x| match a {
            Axis::X => stream(x[1]),
            Axis::Y => {
                let r2: f64 = (0..if two_d { 2 } else { 3 })
                    .map(|i| (x[i] - centre[i] - if i == 0 { 1.0 } else { 0.0 }).powi(2))
                    .sum();
                0.05 * (-r2 / 0.25).exp()
            }
            Axis::Z => 0.0,
        });
        Ok(IsolatedBody {
            setup,
            fluid,
            centre,
        })
    }

    pub fn setup(&self) -> &IsolatedSetup {
        &self.setup
    }

    /// Grid sequencing: run the set-up at `d_over_dx` cells per diameter, then take its
    /// velocity and pressure, trilinearly interpolated, as this run's initial state.
    fn start_from_coarse(
        &mut self,
        d_over_dx: f64,
        progress: &mut dyn FnMut(f64, f64),
    ) -> Result<CoarseStage> {
        let mut setup = self.setup.clone();
        setup.d_over_dx = d_over_dx;
        setup.coarse_d_over_dx = None;
        let mut coarse = IsolatedBody::new(setup)?;
        let report = coarse.run(progress)?;
        let (grid, velocity) = (coarse.fluid.grid(), coarse.fluid.velocity());
        self.fluid
            .set_velocity(|a, x| velocity[a.index()].sample(grid, Location::Face(a), x));
        let pressure = coarse.fluid.pressure();
        self.fluid
            .set_pressure(|x| pressure.sample(grid, Location::Centre, x));
        Ok(CoarseStage {
            d_over_dx,
            cd: report.cd,
            steady: report.steady,
            time: report.time,
            steps: report.steps,
            cells: report.cells,
            wall_s: report.wall_s,
        })
    }
    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }

    /// The flow, for a checkpoint or further steps after the run.
    pub fn into_fluid(self) -> Fluid {
        self.fluid
    }

    /// Start from a velocity field of another run on the same grid (a converged field at
    /// a neighbouring Re saves most of the transient).
    pub fn set_initial_velocity(&mut self, velocity: &[Field; 3]) -> Result<()> {
        self.fluid.set_velocity_fields(velocity)
    }

    /// Drag and lift coefficients from the step-averaged loads: [C_d, C_y, C_z].
    /// [C_d, C_y, C_z, Nu] (Nu 0 without heat).
    fn coefficients(&self) -> [f64; 4] {
        let ib = self.fluid.immersed().expect("set at construction");
        let load = ib.loads()[0];
        let h = self.fluid.grid().h;
        // ½ρU² times the frontal area (per unit length for the cylinder: force / h / D).
        let reference = match self.setup.body {
            BodyKind::Sphere => 0.5 * PI / 4.0,
            BodyKind::Cylinder => 0.5 * h,
        };
        let per_length = match self.setup.body {
            BodyKind::Sphere => 1.0,
            BodyKind::Cylinder => h,
        };
        let nusselt = ib.heat_flows().map_or(0.0, |q| {
            q[0] / (PI * per_length * (SURFACE_TEMPERATURE - INFLOW_TEMPERATURE))
        });
        [
            load.force[0] / reference,
            load.force[1] / reference,
            load.force[2] / reference,
            nusselt,
        ]
    }

    /// Torque in ρU²D³ (the run's units; per unit length in 2-D).
    fn torque_coefficient(&self) -> [f64; 3] {
        let load = self.fluid.immersed().expect("set at construction").loads()[0];
        let per_length = match self.setup.body {
            BodyKind::Sphere => 1.0,
            BodyKind::Cylinder => 1.0 / self.fluid.grid().h,
        };
        load.torque.map(|t| t * per_length)
    }

    /// Advance to a steady state or `max_time`, calling `progress(time, C_d)` after each
    /// step.
    pub fn run(&mut self, mut progress: impl FnMut(f64, f64)) -> Result<IsolatedReport> {
        let start = Instant::now();
        let coarse = match self.setup.coarse_d_over_dx {
            Some(d) if self.fluid.steps() == 0 => Some(self.start_from_coarse(d, &mut progress)?),
            _ => None,
        };
        // The steady test starts after min_time on this grid, sequenced or not: after the
        // interpolation the C_d first settles fast (the boundary layer thinning to this
        // grid) and then drifts slowly with the wake; a 2 D/U start stopped D/h 24 in that
        // drift, 0.14 % above the run from rest (README).
        let min_time = self.setup.min_time.max(1.0);
        self.fluid.reset_timings();
        let t0 = self.fluid.time();
        let mut record: Vec<(f64, [f64; 4])> = Vec::new();
        let mut steady = false;
        let mut residual = f64::INFINITY;
        let mut dt = 0.0;
        while self.fluid.time() - t0 < self.setup.max_time {
            dt = self.fluid.step()?.dt;
            let t = self.fluid.time() - t0;
            let c = self.coefficients();
            record.push((t, c));
            progress(t, c[0]);
            if t < min_time {
                continue;
            }
            // Coefficients one D/U ago.
            let back = record
                .partition_point(|(s, _)| *s <= t - 1.0)
                .saturating_sub(1);
            let old = record[back].1;
            let scale = c[0].abs().max(1e-12);
            residual = (c[0] - old[0]).abs() / scale;
            let change = (0..3).map(|i| (c[i] - old[i]).abs()).fold(0.0, f64::max) / scale;
            let heat_change = (c[3] - old[3]).abs() / c[3].abs().max(1e-12);
            if change < self.setup.steady_tolerance
                && (self.setup.prandtl.is_none() || heat_change < self.setup.steady_tolerance)
            {
                steady = true;
                break;
            }
        }
        let last = record.last().map(|r| r.1).unwrap_or([0.0; 4]);
        let (cd, cd_ci95, lift, cl_amplitude, st, window, nusselt) = if steady {
            (
                last[0],
                0.0,
                [last[1], last[2]],
                0.0,
                None,
                None,
                (last[3], 0.0),
            )
        } else {
            unsteady_statistics(&record)
        };
        let heat = self.setup.prandtl.is_some();
        let ib = self.fluid.immersed().expect("set at construction");
        let slip = self.fluid.marker_slip().expect("set at construction");
        let torque = self.torque_coefficient();
        // Lift along +y times the sign of the parameter; the Magnus direction is −y for W > 0.
        let along_y = |param: Option<f64>, positive: f64| {
            param.map(|p| positive * lift[0] * if p < 0.0 { -1.0 } else { 1.0 })
        };
        // ½ρU²·πR³ (sphere) or ½ρU²·D·R (per length) in the run's units ρU²D³.
        let torque_reference = match self.setup.body {
            BodyKind::Sphere => PI / 16.0,
            BodyKind::Cylinder => 0.25,
        };
        let omega_z = self
            .setup
            .free_rotation
            .then(|| ib.bodies()[0].angular_velocity[2]);
        Ok(IsolatedReport {
            setup: self.setup.clone(),
            blockage: self.setup.blockage(),
            cd,
            cd_ci95,
            cl: (lift[0] * lift[0] + lift[1] * lift[1]).sqrt(),
            cl_components: lift,
            cl_amplitude,
            torque,
            cl_shear: along_y(self.setup.shear, 1.0),
            cl_spin: along_y(self.setup.spin, -1.0),
            torque_coefficient: (self.setup.shear.is_some() || self.setup.spin.is_some())
                .then(|| torque[2] / torque_reference),
            omega_z,
            omega_ratio: omega_z.zip(self.setup.shear).map(|(w, a)| w / (-0.5 * a)),
            st,
            wake_length: self.wake_length(),
            steady,
            residual,
            averaging_window: window,
            time: self.fluid.time() - t0,
            steps: record.len() as u64,
            cells: self.fluid.grid().cells(),
            grid: self.fluid.grid().n,
            marker_slip_max: slip.max,
            marker_slip_rms: slip.rms,
            forcing_residual_max: ib.max_slip,
            divergence: diagnostics::scaled_divergence(self.fluid.velocity(), self.fluid.grid()),
            dt,
            wall_s: start.elapsed().as_secs_f64(),
            time_shares: TimeShares::of(&self.fluid.timings()),
            coarse,
            pe: self.setup.prandtl.map(|pr| pr * self.setup.re),
            nusselt: heat.then_some(nusselt.0),
            nusselt_ci95: heat.then_some(nusselt.1),
            t_ref_method: heat.then_some("inflow"),
            temperature_range: self.fluid.temperature().map(|t| {
                let grid = self.fluid.grid();
                let periodic = Axis::ALL.map(|a| self.fluid.boundary_conditions().is_periodic(a));
                t.reduce_interior(
                    [f64::INFINITY, f64::NEG_INFINITY],
                    |v, [i, j, k]| {
                        let x = grid.position(Location::Centre, i as isize, j as isize, k as isize);
                        let inside = ib.bodies().iter().any(|b| {
                            immersed::distance(grid, periodic, x, b.centre) < b.shape.radius()
                        });
                        if inside {
                            [f64::INFINITY, f64::NEG_INFINITY]
                        } else {
                            [v, v]
                        }
                    },
                    |a, b| [a[0].min(b[0]), a[1].max(b[1])],
                )
            }),
        })
    }

    /// Recirculation length (diameters): from the rear surface along the wake centreline
    /// to where u changes sign back to positive; 0 if u behind the body never reverses.
    /// u is interpolated with the forcing kernel every h/4.
    pub fn wake_length(&self) -> f64 {
        let grid = self.fluid.grid();
        let u = &self.fluid.velocity()[0];
        let kernel = self
            .fluid
            .immersed()
            .expect("set at construction")
            .params
            .kernel;
        let periodic = Axis::ALL.map(|a| self.fluid.boundary_conditions().is_periodic(a));
        let rear = self.centre[0] + 0.5;
        let step = 0.25 * grid.h;
        // The kernel needs the uniform spacing: the search ends with the uniform core.
        let end = grid.uniform_extent(0)[1] - 3.0 * grid.h;
        let sample = |x: f64| {
            immersed::interpolate(
                grid,
                kernel,
                u,
                Location::Face(Axis::X),
                [x, self.centre[1], self.centre[2]],
                periodic,
            )
        };
        // The kernel smears the body over ~1.5h: the reversed flow must start within 2h.
        let mut x = rear;
        let mut reversed = false;
        let mut previous = (x, 0.0);
        while x < end {
            let Some(v) = sample(x) else { break };
            if v < 0.0 {
                reversed = true;
            } else if reversed {
                // Linear interpolation of the zero crossing.
                let (x0, v0) = previous;
                let crossing = x0 + (x - x0) * v0 / (v0 - v);
                return crossing - rear;
            } else if x > rear + 2.0 * grid.h {
                return 0.0;
            }
            previous = (x, v);
            x += step;
        }
        if reversed {
            x - rear
        } else {
            0.0
        }
    }
}

/// The grid of an isolated-body run — uniform, or a uniform core around the body with
/// geometric stretching out to the faces, mirror-symmetric about the lateral mid-planes —
/// and the body centre's nominal x (on a face, before the sub-cell offset).
fn isolated_grid(setup: &IsolatedSetup) -> Result<(Grid, f64)> {
    let two_d = setup.body == BodyKind::Cylinder;
    let h = 1.0 / setup.d_over_dx;
    let cells = |l: f64| (l / h).round().max(1.0) as usize;
    let (grid, nominal_x) = match setup.stretching {
        None => {
            let n = [
                cells(setup.domain[0]),
                cells(setup.domain[1]),
                if two_d { 1 } else { cells(setup.domain[2]) },
            ];
            (Grid::new(n, h)?, setup.upstream)
        }
        Some(st) => {
            use crate::grid::AxisSpacing;
            // At least the radius, the widest kernel's reach (2 cells), the sub-cell offset
            // and a cell of margin on every side of the centre (coarse grids: D/h 4 needs
            // 1.25 D).
            let least = (0.5 / h).ceil() as usize + 4;
            let [up, down, half] = st.core.map(|c| cells(c).max(least));
            let (up_len, down_len) = (up as f64 * h, down as f64 * h);
            let x = AxisSpacing::stretched(
                h,
                up + down,
                setup.upstream - up_len,
                setup.domain[0] - setup.upstream - down_len,
                st.growth,
            )?;
            let lateral = |l: f64| {
                let side = 0.5 * l - half as f64 * h;
                AxisSpacing::stretched(h, 2 * half, side, side, st.growth)
            };
            let z = if two_d {
                AxisSpacing::uniform(1, h)
            } else {
                lateral(setup.domain[2])?
            };
            let grid = Grid::stretched(h, [x, lateral(setup.domain[1])?, z])?;
            // The core's first face plus its upstream cells.
            let nominal_x = grid.uniform_extent(0)[0] + up_len;
            (grid, nominal_x)
        }
    };
    Ok((grid.with_ghost_layers(2)?, nominal_x))
}

/// Means over the second half of an unsteady record: (C_d, its 95 % half-width, mean
/// lift [C_y, C_z], lift amplitude, Strouhal number, window, (Nu, its 95 % half-width)). The lift component with the larger
/// fluctuation sets the periods; when it has at least four, the means run over whole
/// periods (one batch per period), otherwise over the half record in eight blocks.
#[allow(clippy::type_complexity)]
fn unsteady_statistics(
    record: &[(f64, [f64; 4])],
) -> (
    f64,
    f64,
    [f64; 2],
    f64,
    Option<f64>,
    Option<[f64; 2]>,
    (f64, f64),
) {
    let t_end = record.last().map(|r| r.0).unwrap_or(0.0);
    let half = &record[record.partition_point(|r| r.0 < 0.5 * t_end)..];
    let series = |w: &[(f64, [f64; 4])], i: usize| -> (Vec<f64>, Vec<f64>) {
        (
            w.iter().map(|r| r.0).collect(),
            w.iter().map(|r| r.1[i]).collect(),
        )
    };
    let spread = |i: usize| {
        let (t, v) = series(half, i);
        let m = diagnostics::time_mean(&t, &v);
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>()
    };
    let component = if spread(1) >= spread(2) { 1 } else { 2 };
    let (times, lift) = series(half, component);
    let level = diagnostics::time_mean(&times, &lift);
    let centred: Vec<f64> = lift.iter().map(|v| v - level).collect();
    let crossings = diagnostics::upward_crossings(&times, &centred);
    let periodic = crossings.len() >= 5;
    let st = (crossings.len() >= 3)
        .then(|| (crossings.len() - 1) as f64 / (crossings[crossings.len() - 1] - crossings[0]));
    let edges = if periodic {
        crossings
    } else {
        let (a, b) = (times[0], t_end);
        (0..=8).map(|i| a + (b - a) * i as f64 / 8.0).collect()
    };
    let window = [edges[0], edges[edges.len() - 1]];
    let batch_mean = |i: usize| {
        let (t, v) = series(half, i);
        diagnostics::batch_mean_ci95(&t, &v, &edges)
    };
    let (cd, ci) = batch_mean(0);
    let mean_over_window = |i: usize| {
        let (t, v) = series(half, i);
        let lo = t.partition_point(|&s| s < window[0]);
        let hi = t.partition_point(|&s| s <= window[1]);
        diagnostics::time_mean(&t[lo..hi], &v[lo..hi])
    };
    let (lo, hi) = centred
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    (
        cd,
        ci,
        [mean_over_window(1), mean_over_window(2)],
        0.5 * (hi - lo),
        st,
        Some(window),
        batch_mean(3),
    )
}
