//! The incompressible Navier–Stokes solver: low-storage RK3 fractional step on the MAC
//! grid (Rai & Moin 1991; as in CaNS, Costa 2018).
//!
//! One stage k (γ, ζ, α from [`RK3`], stage step 2α_kΔt):
//!
//! 1. predictor: `u* = uⁿ + Δt(γ H(uⁿ) + ζ H(uⁿ⁻¹)) + 2αΔt (f − ∇p)/ρ [+ 2αΔt ν∇²uⁿ]`,
//!    H = −∇·(uu) (+ ν∇²u with explicit diffusion);
//! 2. boundary values: convective outflow advanced and flux-corrected, ghosts filled;
//! 3. Crank–Nicolson only: `(1 − αΔtν∇²) δu = u* − uⁿ`, `u* = uⁿ + δu`;
//! 3b. immersed bodies: multi-direct forcing of u* at the markers;
//! 4. pressure correction: `∇²φ = ρ ∇·u* / (2αΔt)`;
//! 5. projection: `u = u* − (2αΔt/ρ) ∇φ`;
//! 6. pressure: `p += φ` (`− αΔtν∇²φ` with Crank–Nicolson, Brown, Cortez & Minion 2001);
//! 7. mean-flow control, ghosts.
//!
//! A flow that carries heat ([`Fluid::enable_temperature`]) advances the temperature in
//! the same stages: its predictor from uⁿ and Tⁿ beside the velocity's (1), its ghosts (2),
//! its Crank–Nicolson solve (3), the bodies' thermal forcing beside theirs (3b), and the
//! stage's T* accepted at its end ([`crate::temperature`]). A frozen velocity
//! ([`Fluid::set_velocity_frozen`]) skips 1–7 for the velocity: conduction through a fluid
//! at rest, or heat transfer in a converged steady flow, at the cost of the temperature.

use crate::bc::{face_points, BoundaryConditions, VelocityBc};
use crate::diagnostics;
use crate::error::{invalid, Error, Result};
use crate::field::Field;
use crate::forcing::{MeanFlowControl, MeanFlowState};
use crate::grid::{Axis, AxisMetric, Grid, Location, Side};
use crate::immersed::{FluidProperties, ImmersedBoundaries, Stage};
use crate::ops::{self, ExplicitTerms, PredictorConstants, PredictorWeights};
use crate::poisson::{self, Operator, PoissonBackend, PoissonSolver, Problem, SpectralSolver};
use crate::temperature::{HeatFormulation, Temperature, ThermalParams};
use rayon::prelude::*;

/// One stage of the low-storage RK3 scheme.
#[derive(Clone, Copy, Debug)]
pub struct RkStage {
    pub gamma: f64,
    pub zeta: f64,
    /// γ + ζ = 2α.
    pub alpha: f64,
}

/// (γ, ζ, α) of Wray's / Rai & Moin's low-storage RK3.
pub const RK3: [RkStage; 3] = [
    RkStage {
        gamma: 8.0 / 15.0,
        zeta: 0.0,
        alpha: 4.0 / 15.0,
    },
    RkStage {
        gamma: 5.0 / 12.0,
        zeta: -17.0 / 60.0,
        alpha: 1.0 / 15.0,
    },
    RkStage {
        gamma: 3.0 / 4.0,
        zeta: -5.0 / 12.0,
        alpha: 1.0 / 6.0,
    },
];

impl RkStage {
    /// The predictor's weights of this stage for a step `dt` (s): γΔt, ζΔt, 2αΔt, and the
    /// explicit half of Crank–Nicolson's Laplacian (2αΔt) unless diffusion is explicit.
    fn predictor_weights(&self, dt: f64, explicit_diffusion: bool) -> PredictorWeights {
        let stage_dt = 2.0 * self.alpha * dt;
        PredictorWeights {
            gamma_dt: self.gamma * dt,
            zeta_dt: self.zeta * dt,
            stage_dt,
            laplacian_dt: if explicit_diffusion { 0.0 } else { stage_dt },
        }
    }
}

/// Imaginary-axis stability bound of RK3 (central advection): CFL = Δt Σ|u_i|/h ≤ √3.
pub const CFL_LIMIT: f64 = 1.732_050_807_568_877_2;
/// Negative-real-axis stability bound of RK3 (|z| ≤ 2.5127); with the 7-point
/// Laplacian the Fourier number ν Δt / h² must stay below 2.5127 / (4 d).
pub const RK3_REAL_AXIS_LIMIT: f64 = 2.5127;

/// How viscous diffusion is advanced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Diffusion {
    /// Inside the RK3 right-hand side: limited by the Fourier number.
    #[default]
    Explicit,
    /// Crank–Nicolson per stage via spectral Helmholtz solves: no viscous limit.
    CrankNicolson,
}

/// How Δt is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepControl {
    /// Δt = min(cfl / (Σ|u_i|/h), fourier h²/ν [explicit diffusion only], max_dt).
    Adaptive { cfl: f64, fourier: f64, max_dt: f64 },
    /// A fixed Δt (s), refused if it violates a stability limit.
    Fixed(f64),
}

impl TimeStepControl {
    /// Adaptive at the given CFL number, Fourier number 0.15 (explicit diffusion), no cap.
    pub fn adaptive(cfl: f64) -> Self {
        TimeStepControl::Adaptive {
            cfl,
            fourier: 0.15,
            max_dt: f64::INFINITY,
        }
    }
}

impl Default for TimeStepControl {
    fn default() -> Self {
        TimeStepControl::Adaptive {
            cfl: 0.8,
            fourier: 0.15,
            max_dt: f64::INFINITY,
        }
    }
}

/// Physical and numerical parameters of a flow. SI units.
#[derive(Clone, Debug)]
pub struct FluidParams {
    /// ρ (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
    /// Advection on (Navier–Stokes) or off (unsteady Stokes).
    pub advection: bool,
    pub diffusion: Diffusion,
    pub time_step: TimeStepControl,
    /// Uniform body force per unit volume (N/m³).
    pub body_force: [f64; 3],
    /// Gravity (m/s²), acting on free bodies as their buoyant weight (m − ρV_p) g; the
    /// fluid's own weight is in the pressure (p − ρ g·x). Along periodic axes the fluid
    /// also carries the bodies' net weight as a uniform force (see `weight_balance`).
    pub gravity: [f64; 3],
    /// Hold the bulk velocity along a periodic axis (reports the mean pressure gradient).
    pub mean_flow: Option<MeanFlowControl>,
    pub poisson: PoissonBackend,
}

impl Default for FluidParams {
    fn default() -> Self {
        FluidParams {
            density: 1.0,
            viscosity: 1e-2,
            advection: true,
            diffusion: Diffusion::Explicit,
            time_step: TimeStepControl::default(),
            body_force: [0.0; 3],
            gravity: [0.0; 3],
            mean_flow: None,
            poisson: PoissonBackend::Spectral,
        }
    }
}

impl FluidParams {
    /// Kinematic viscosity ν = μ/ρ (m²/s).
    pub fn kinematic_viscosity(&self) -> f64 {
        self.viscosity / self.density
    }

    fn validate(&self, grid: &Grid) -> Result<()> {
        if !(self.density.is_finite() && self.density > 0.0) {
            return Err(invalid("density", self.density, "ρ > 0 kg/m³, finite"));
        }
        if !(self.viscosity.is_finite() && self.viscosity > 0.0) {
            return Err(invalid("viscosity", self.viscosity, "μ > 0 Pa·s, finite"));
        }
        if self.body_force.iter().any(|f| !f.is_finite()) {
            return Err(invalid(
                "body_force",
                format!("{:?}", self.body_force),
                "finite N/m³",
            ));
        }
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(invalid(
                "gravity",
                format!("{:?}", self.gravity),
                "finite m/s²",
            ));
        }
        if grid.is_two_dimensional() && self.gravity[2] != 0.0 {
            return Err(invalid(
                "gravity",
                format!("{:?}", self.gravity),
                "g_z = 0 on a 2-D grid (nz = 1)",
            ));
        }
        let fourier_limit = fourier_limit(grid);
        match self.time_step {
            TimeStepControl::Adaptive {
                cfl,
                fourier,
                max_dt,
            } => {
                if !(cfl > 0.0 && cfl <= CFL_LIMIT) {
                    return Err(invalid(
                        "cfl",
                        cfl,
                        format!("0 < CFL ≤ √3 = {CFL_LIMIT:.4} (RK3 stability)"),
                    ));
                }
                if self.diffusion == Diffusion::Explicit
                    && !(fourier > 0.0 && fourier <= fourier_limit)
                {
                    return Err(invalid(
                        "fourier",
                        fourier,
                        format!("0 < νΔt/h² ≤ {fourier_limit:.4} for explicit diffusion in {} dimensions", grid.active_dimensions()),
                    ));
                }
                if !(max_dt > 0.0) {
                    return Err(invalid("max_dt", max_dt, "> 0 s (may be infinite)"));
                }
            }
            TimeStepControl::Fixed(dt) => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(invalid("dt", dt, "a finite Δt > 0 s"));
                }
            }
        }
        Ok(())
    }
}

/// Refuse a grid whose fields would not fit in this machine's memory (Linux: MemTotal of
/// /proc/meminfo; elsewhere only an address-space bound), instead of aborting on an
/// allocation deep in the set-up. The estimate counts the fields a step holds: velocity,
/// predicted velocity and the previous right-hand side (3 each), pressure, pressure
/// correction, the dense right-hand side and about two fields of transform scratch, plus
/// six for Crank–Nicolson.
fn check_memory(grid: &Grid, params: &FluidParams) -> Result<()> {
    let padded: f64 = grid
        .n
        .iter()
        .map(|&n| n as f64 + 2.0 * grid.ghost as f64)
        .product();
    let fields = match params.diffusion {
        Diffusion::Explicit => 14.0,
        Diffusion::CrankNicolson => 20.0,
    };
    let bytes = padded * fields * 8.0;
    let available = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map_or(2f64.powi(48), |kib| kib * 1024.0);
    if !(bytes <= available) {
        return Err(invalid(
            "cells",
            format!(
                "{} x {} x {} = {:.3e}",
                grid.n[0],
                grid.n[1],
                grid.n[2],
                grid.n.iter().map(|&n| n as f64).product::<f64>()
            ),
            format!(
                "a grid whose fields fit in memory: about {:.1} GiB needed, {:.1} GiB in this machine (fewer cells per diameter or a smaller domain)",
                bytes / 2f64.powi(30),
                available / 2f64.powi(30)
            ),
        ));
    }
    Ok(())
}

/// Largest stable explicit Fourier number νΔt/h² on this grid.
pub fn fourier_limit(grid: &Grid) -> f64 {
    RK3_REAL_AXIS_LIMIT / (4.0 * grid.active_dimensions() as f64)
}

/// What one time step did.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepInfo {
    pub step: u64,
    /// Time after the step (s).
    pub time: f64,
    pub dt: f64,
    /// Δt Σ|u_i|/h at the start of the step.
    pub cfl: f64,
    /// Largest diffusivity times Δt/h²: max(ν, κ)Δt/h² (κ alone with a frozen velocity).
    pub fourier: f64,
    /// Largest |mean| removed from a pressure right-hand side (round-off when fluxes balance).
    pub poisson_rhs_mean: f64,
    /// Mean pressure gradient along the controlled axis (Pa/m), when controlled.
    pub mean_pressure_gradient: Option<f64>,
}

/// Wall time spent in each part of the step, accumulated since construction (or the
/// last [`Fluid::reset_timings`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    pub predictor: std::time::Duration,
    pub boundaries: std::time::Duration,
    pub helmholtz: std::time::Duration,
    pub immersed: std::time::Duration,
    pub poisson: std::time::Duration,
    pub projection: std::time::Duration,
    pub steps: u64,
}

impl Timings {
    pub fn total(&self) -> std::time::Duration {
        self.predictor
            + self.boundaries
            + self.helmholtz
            + self.immersed
            + self.poisson
            + self.projection
    }
}

/// Per-stage work arrays, allocated once.
struct Work {
    velocity_star: [Field; 3],
    rhs_old: [Field; 3],
    phi: Field,
    poisson_rhs: Vec<f64>,
    helmholtz: Option<[(SpectralSolver, Vec<f64>); 3]>,
}

/// An incompressible flow on a staggered grid.
pub struct Fluid {
    pub(crate) grid: Grid,
    /// The grid's inverse spacings, as the kernels read them.
    metrics: [AxisMetric; 3],
    bcs: BoundaryConditions,
    params: FluidParams,
    pub(crate) velocity: [Field; 3],
    pub(crate) pressure: Field,
    work: Work,
    pressure_solver: Box<dyn PoissonSolver>,
    pub(crate) mean_flow: MeanFlowState,
    /// Net outward volume flux through the inflow faces (m³/s, negative for inflow).
    inflow_flux: f64,
    /// Faces with a convective outflow (fixed at construction).
    outflow_faces: Vec<(Axis, Side)>,
    boundary_speed: f64,
    components: usize,
    pub(crate) time: f64,
    pub(crate) steps: u64,
    timings: Timings,
    pub(crate) immersed: Option<ImmersedBoundaries>,
    /// Temperature (None unless the flow carries heat).
    pub(crate) temperature: Option<Temperature>,
    /// The velocity is held as it is; only the temperature advances.
    velocity_frozen: bool,
}

impl Fluid {
    /// A flow at rest.
    pub fn new(grid: Grid, bcs: BoundaryConditions, params: FluidParams) -> Result<Self> {
        params.validate(&grid)?;
        check_memory(&grid, &params)?;
        bcs.validate(&grid)?;
        if let Some(a) = Axis::ALL
            .into_iter()
            .find(|&a| bcs.is_periodic(a) && !grid.is_uniform_along(a.index()))
        {
            // Ghost cells mirror the widths; a periodic axis would need them wrapped.
            return Err(Error::BoundaryCondition {
                axis: a,
                side: Side::Low,
                reason: "a periodic axis must be uniform (stretch only bounded axes)".into(),
            });
        }
        if let Some(mf) = &params.mean_flow {
            mf.validate(bcs.is_periodic(mf.axis))?;
            if !grid.is_uniform() {
                // The controller holds the plain mean of the face values.
                return Err(invalid(
                    "mean_flow",
                    "with a stretched grid",
                    "a uniform grid (the bulk controller averages faces of one size)",
                ));
            }
        }
        let lines = Axis::ALL.map(|a| bcs.pressure_line(a));
        let problem = Problem::on_grid(&grid, lines)?;
        let pressure_solver = poisson::build_solver(params.poisson, problem, Operator::POISSON)?;
        let helmholtz = match params.diffusion {
            Diffusion::Explicit => None,
            Diffusion::CrankNicolson => {
                let mut solvers = Vec::new();
                for c in Axis::ALL {
                    let lines = Axis::ALL.map(|a| bcs.velocity_line(c, a));
                    let problem = Problem::on_grid(&grid, lines)?;
                    let len = problem.len();
                    solvers.push((
                        SpectralSolver::new(problem, Operator::helmholtz(1.0))?,
                        vec![0.0; len],
                    ));
                }
                Some(
                    solvers
                        .try_into()
                        .map_err(|_| ())
                        .expect("three components"),
                )
            }
        };
        let zeros = || [0, 1, 2].map(|_| Field::zeros(&grid));
        let work = Work {
            velocity_star: zeros(),
            rhs_old: zeros(),
            phi: Field::zeros(&grid),
            poisson_rhs: vec![0.0; grid.cells()],
            helmholtz,
        };
        let inflow_flux = inflow_flux(&grid, &bcs);
        let outflow_faces = bcs.outflow_faces().collect();
        let boundary_speed = bcs.boundary_speed(&grid);
        let components = if grid.is_two_dimensional() { 2 } else { 3 };
        let mut fluid = Fluid {
            velocity: zeros(),
            pressure: Field::zeros(&grid),
            metrics: [0, 1, 2].map(|a| grid.metric(a)),
            grid,
            bcs,
            params,
            work,
            pressure_solver,
            mean_flow: MeanFlowState::default(),
            inflow_flux,
            outflow_faces,
            boundary_speed,
            components,
            time: 0.0,
            steps: 0,
            timings: Timings::default(),
            immersed: None,
            temperature: None,
            velocity_frozen: false,
        };
        fluid.fill_ghosts();
        Ok(fluid)
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    pub fn params(&self) -> &FluidParams {
        &self.params
    }
    pub fn boundary_conditions(&self) -> &BoundaryConditions {
        &self.bcs
    }
    /// Velocity components (m/s); component c lives on the faces normal to axis c.
    pub fn velocity(&self) -> &[Field; 3] {
        &self.velocity
    }
    /// Pressure (Pa) at cell centres, defined up to a constant where no face fixes it.
    pub fn pressure(&self) -> &Field {
        &self.pressure
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn steps(&self) -> u64 {
        self.steps
    }
    /// Add immersed bodies (direct forcing inside every stage, before the projection).
    /// Their kernel stencils wrap on periodic axes and must stay clear of every other
    /// boundary (see `ImmersedBoundaries::attach`).
    pub fn set_immersed(&mut self, mut immersed: ImmersedBoundaries) -> Result<()> {
        if self.params.diffusion == Diffusion::CrankNicolson {
            immersed.check_free_rotation_resolution(self.grid.h)?;
        }
        if let Some(t) = &self.temperature {
            immersed.enable_heat(t.params.formulation, &t.params.boundary)?;
        }
        immersed.attach(&self.grid, &self.bcs)?;
        self.immersed = Some(immersed);
        Ok(())
    }
    pub fn immersed(&self) -> Option<&ImmersedBoundaries> {
        self.immersed.as_ref()
    }

    /// Run the forcing's correction passes in marker space where no body's stencils move
    /// (`on`, the default) or on the grid ([`crate::ForcingParams::marker_space_corrections`];
    /// the forcing is the same to round-off). Without immersed bodies, nothing to switch.
    pub fn set_marker_space_corrections(&mut self, on: bool) {
        if let Some(ib) = &mut self.immersed {
            ib.set_marker_space_corrections(on);
        }
    }

    /// Slip of the current velocity at the markers of the immersed bodies (m/s; None
    /// without bodies). After a step this is the slip of the projected end-of-step
    /// velocity, which undoes part of the forcing: O(Δt) for direct forcing in a
    /// fractional step. Measured on demand (one interpolation at every marker).
    pub fn marker_slip(&self) -> Option<crate::immersed::Slip> {
        self.immersed
            .as_ref()
            .map(|ib| ib.slip(&self.velocity, self.components))
    }

    /// Carry heat: a temperature field at the cell centres, advanced in the flow's stages
    /// with its diffusion scheme ([`crate::temperature`]); every immersed body, present or
    /// added later, must then have a thermal condition ([`crate::body::Thermal`]).
    pub fn enable_temperature(&mut self, params: ThermalParams) -> Result<()> {
        if !self.grid.is_uniform() {
            // The heat balances (flow moments, enthalpy renormalisation) sum h³ per cell.
            return Err(invalid(
                "grid",
                "stretched",
                "a uniform grid when the flow carries heat (stretched grids: momentum only)",
            ));
        }
        params.boundary.validate(&self.bcs)?;
        if let HeatFormulation::ScaledPeriodic { axis } = params.formulation {
            if let Some(a) = Axis::ALL.into_iter().find(|&a| !self.bcs.is_periodic(a)) {
                return Err(invalid(
                    "heat formulation",
                    format!(
                        "scaled periodic temperature with a bounded {} axis",
                        a.name()
                    ),
                    "a fully periodic box",
                ));
            }
            if self.params.mean_flow.is_none_or(|m| m.axis != axis) {
                return Err(invalid(
                    "heat formulation",
                    format!("scaled periodic temperature along {}", axis.name()),
                    "a mean flow held along the same axis (MeanFlowControl)",
                ));
            }
        }
        let crank_nicolson = self.params.diffusion == Diffusion::CrankNicolson;
        let (formulation, boundary) = (params.formulation, params.boundary.clone());
        let temperature = Temperature::new(&self.grid, params, crank_nicolson)?;
        if let Some(ib) = &mut self.immersed {
            ib.enable_heat(formulation, &boundary)?;
        }
        self.temperature = Some(temperature);
        Ok(())
    }

    /// Temperature (K) at cell centres, if the flow carries heat.
    pub fn temperature(&self) -> Option<&Field> {
        self.temperature.as_ref().map(|t| &t.field)
    }

    pub fn thermal_params(&self) -> Option<&ThermalParams> {
        self.temperature.as_ref().map(|t| &t.params)
    }

    /// The fluid's enthalpy over the box relative to T = 0, ρc_p ∫ T dV (J), bodies'
    /// interiors included; None without heat.
    pub fn enthalpy(&self) -> Option<f64> {
        self.temperature.as_ref().map(|t| t.enthalpy(&self.grid))
    }

    /// A scaled periodic temperature's (mixing-cup θ, fluid-phase volume mean of θ, decay
    /// rate λ in 1/m); None for any other flow. The fluid phase is the cells whose centre
    /// lies outside every body.
    pub fn scaled_temperature_statistics(&self) -> Option<(f64, f64, f64)> {
        let t = self.temperature.as_ref()?;
        let HeatFormulation::ScaledPeriodic { axis } = t.params.formulation else {
            return None;
        };
        let bodies = self.immersed.as_ref().map_or(&[][..], |ib| ib.bodies());
        let (grid, periodic) = (&self.grid, Axis::ALL.map(|a| self.bcs.is_periodic(a)));
        let [sum, count] = t.field.reduce_interior(
            [0.0; 2],
            |v, [i, j, k]| {
                let x = grid.position(Location::Centre, i as isize, j as isize, k as isize);
                let inside = bodies.iter().any(|b| {
                    crate::immersed::distance(grid, periodic, x, b.centre) < b.shape.radius()
                });
                if inside {
                    [0.0; 2]
                } else {
                    [v, 1.0]
                }
            },
            |a, b| [a[0] + b[0], a[1] + b[1]],
        );
        Some((
            t.mixing_cup(&self.velocity, axis),
            sum / count,
            t.decay_rate,
        ))
    }

    /// Set the temperature (K) from a function of the cell-centre position, then apply
    /// its boundary conditions; refused without heat.
    pub fn set_temperature(&mut self, f: impl Fn([f64; 3]) -> f64 + Sync) -> Result<()> {
        let grid = &self.grid;
        let t = self.temperature.as_mut().ok_or_else(|| {
            invalid(
                "temperature",
                "set on a flow without heat",
                "a flow with Fluid::enable_temperature",
            )
        })?;
        t.field
            .set_interior(|i, j, k| f(grid.position(Location::Centre, i, j, k)));
        t.fill_ghosts(grid);
        if let Some(ib) = &mut self.immersed {
            ib.forget_internal_enthalpy();
        }
        Ok(())
    }

    /// Hold the velocity as it is and advance only the temperature (`true`), or solve the
    /// flow again (`false`). Refused without heat: nothing would advance.
    pub fn set_velocity_frozen(&mut self, frozen: bool) -> Result<()> {
        if frozen && self.temperature.is_none() {
            return Err(invalid(
                "frozen velocity",
                "requested for a flow without heat",
                "a flow with Fluid::enable_temperature (only the temperature advances)",
            ));
        }
        if let Some(b) = self.immersed.as_ref().and_then(|ib| {
            ib.bodies()
                .iter()
                .position(crate::body::Body::follows_prescribed_path)
        }) {
            if frozen {
                return Err(invalid(
                    "frozen velocity",
                    format!("requested with body {b} on a prescribed path"),
                    "bodies at rest, spinning or free (a frozen flow does not move them)",
                ));
            }
        }
        self.velocity_frozen = frozen;
        Ok(())
    }

    /// Drive body `index` from outside between steps (e.g. an external DEM): from now it
    /// sits at `kinematics.centre` and moves at `kinematics.velocity`, spinning at
    /// `kinematics.angular_velocity`; during the next step its centre advances at that
    /// velocity, and the step's loads ([`ImmersedBoundaries::loads`]) are those on the
    /// body so moved. Refused (the body unchanged) if the centre is outside the domain,
    /// the body crosses a bounded face or a value is not finite.
    pub fn set_body_kinematics(
        &mut self,
        index: usize,
        kinematics: crate::body::Kinematics,
    ) -> Result<()> {
        let time = self.time;
        let ib = self.immersed.as_mut().ok_or_else(|| {
            invalid(
                "body index",
                index,
                "a flow with immersed bodies (Fluid::set_immersed)",
            )
        })?;
        ib.set_kinematics(index, kinematics, time)
    }

    /// Where the wall time went.
    pub fn timings(&self) -> Timings {
        self.timings
    }
    pub fn reset_timings(&mut self) {
        self.timings = Timings::default();
    }

    /// The mean pressure gradient along the controlled axis (Pa/m), if any: averaged over
    /// the last step with the stage weights 2α_k (see `MeanFlowState`).
    pub fn mean_pressure_gradient(&self) -> Option<f64> {
        self.params
            .mean_flow
            .map(|_| -self.mean_flow.step_mean_driving_force)
    }

    /// Set the velocity from a function of (component, position in m), then apply the
    /// boundary conditions.
    pub fn set_velocity(&mut self, f: impl Fn(Axis, [f64; 3]) -> f64 + Sync) {
        for c in Axis::ALL {
            let grid = &self.grid;
            self.velocity[c.index()]
                .set_interior(|i, j, k| f(c, grid.position(Location::Face(c), i, j, k)));
        }
        if self.components == 2 {
            self.velocity[2].fill(0.0);
        }
        self.fill_ghosts();
        self.velocity_replaced();
    }

    /// After the velocity is set from outside, the momentum inside the bodies is remeasured.
    pub(crate) fn velocity_replaced(&mut self) {
        if let Some(ib) = &mut self.immersed {
            ib.forget_internal_momentum();
        }
    }

    /// Copy the velocity from fields on the same grid (e.g. a converged run used as an
    /// initial condition), then apply the boundary conditions. Fields of another shape
    /// (cells or ghost layers) are refused.
    pub fn set_velocity_fields(&mut self, velocity: &[Field; 3]) -> Result<()> {
        if let Some(f) = velocity
            .iter()
            .find(|f| f.n() != self.grid.n || f.ghost() != self.grid.ghost)
        {
            return Err(invalid(
                "velocity fields",
                format!("{:?} cells, {} ghost layers", f.n(), f.ghost()),
                format!(
                    "this flow's {:?} cells, {} ghost layers",
                    self.grid.n, self.grid.ghost
                ),
            ));
        }
        for c in 0..3 {
            self.velocity[c]
                .data_mut()
                .copy_from_slice(velocity[c].data());
        }
        self.fill_ghosts();
        self.velocity_replaced();
        Ok(())
    }

    /// Set the pressure (Pa) from a function of the cell-centre position.
    pub fn set_pressure(&mut self, f: impl Fn([f64; 3]) -> f64 + Sync) {
        let grid = &self.grid;
        self.pressure
            .set_interior(|i, j, k| f(grid.position(Location::Centre, i, j, k)));
        self.bcs.fill_scalar_ghosts(&self.grid, &mut self.pressure);
    }

    /// Advance one full RK3 step. An error (a non-finite field, an unstable fixed Δt, a
    /// translating body reaching a bounded face) can leave the flow part-way through the
    /// step: do not step it further; restart from a checkpoint instead.
    pub fn step(&mut self) -> Result<StepInfo> {
        let (dt, cfl) = self.choose_time_step()?;
        if let Some(ib) = &mut self.immersed {
            if !self.velocity_frozen {
                ib.begin_step(&self.velocity);
            }
            if let Some(t) = &self.temperature {
                ib.begin_thermal_step(&t.field);
            }
        }
        let mut rhs_mean: f64 = 0.0;
        let mut stage_end = self.time;
        self.mean_flow.accumulating = 0.0;
        for rk in &RK3 {
            stage_end += 2.0 * rk.alpha * dt;
            rhs_mean = rhs_mean.max(self.substep(rk, dt, stage_end)?.abs());
        }
        self.time += dt;
        self.steps += 1;
        self.timings.steps += 1;
        self.mean_flow.step_mean_driving_force = self.mean_flow.accumulating;
        if let Some(ib) = &mut self.immersed {
            // A frozen velocity keeps the loads of the last step that solved it.
            if !self.velocity_frozen {
                ib.finish_step(&self.velocity, dt, self.params.density);
            }
            if let Some(t) = &mut self.temperature {
                ib.finish_thermal_step(&t.field, dt, t.params.heat_capacity());
                let heat = ib.heat_flows().map_or(0.0, |q| q.iter().sum());
                let factor = t.renormalise(&self.velocity, &self.grid, heat);
                if factor != 1.0 {
                    t.fill_ghosts(&self.grid);
                    ib.rescale_internal_enthalpy(factor);
                }
            }
        }
        Ok(StepInfo {
            step: self.steps,
            time: self.time,
            dt,
            cfl,
            fourier: self.diffusivity() * dt / (self.grid.h * self.grid.h),
            poisson_rhs_mean: rhs_mean,
            mean_pressure_gradient: self.mean_pressure_gradient(),
        })
    }

    /// Advance until `time` (s), shortening the last step to land on it.
    pub fn advance_to(&mut self, time: f64) -> Result<StepInfo> {
        let mut info = StepInfo::default();
        let saved = self.params.time_step;
        while self.time < time * (1.0 - 1e-14) {
            let (dt, _) = self.choose_time_step()?;
            if self.time + dt > time {
                self.params.time_step = TimeStepControl::Fixed(time - self.time);
            }
            let r = self.step();
            self.params.time_step = saved;
            info = r?;
        }
        Ok(info)
    }

    /// One RK3 stage ending at time `stage_end` (s); returns the mean removed from the
    /// pressure right-hand side.
    fn substep(&mut self, rk: &RkStage, dt: f64, stage_end: f64) -> Result<f64> {
        if self.velocity_frozen {
            self.temperature_substep(rk, dt)?;
            return Ok(0.0);
        }
        let stage_dt = 2.0 * rk.alpha * dt;
        let mut clock = Clock::start();
        self.predict_velocity(rk, dt);
        self.predict_temperature(rk, dt);
        clock.lap(&mut self.timings.predictor);
        self.advance_outflow(stage_dt);
        clock.lap(&mut self.timings.boundaries);
        // The forcing gives ghost values no weight (its stencils wrap on periodic axes and
        // weigh only unknowns on bounded ones), so the ghosts of u* are filled once, after it.
        if let Some(ib) = &mut self.immersed {
            // Moving markers sit where the body is when u* is reached, at the stage's end.
            ib.move_to(stage_end)?;
            self.force_immersed_bodies(stage_dt, 2.0 * rk.alpha)?;
            self.force_temperature(stage_dt, 2.0 * rk.alpha);
            clock.lap(&mut self.timings.immersed);
        }
        self.fill_star_ghosts();
        clock.lap(&mut self.timings.boundaries);
        if self.params.diffusion == Diffusion::CrankNicolson {
            // The forcing of the explicit predictor is in the Helmholtz right-hand side, so
            // the implicit diffusion sees the bodies (forcing after the solve instead leaves
            // a Δt-dependent state: T/T_Stokes 0.86 for a rotating sphere at νΔt/h² = 1.5);
            // a second forcing then removes the slip the solve leaves at the markers
            // (Kempe & Fröhlich 2012 force the explicit estimate the same way).
            self.solve_viscous_implicitly(rk.alpha * dt)?;
            self.solve_temperature_implicitly(rk.alpha * dt)?;
            clock.lap(&mut self.timings.helmholtz);
            if self.immersed.is_some() {
                self.force_immersed_bodies(stage_dt, 2.0 * rk.alpha)?;
                self.force_temperature(stage_dt, 2.0 * rk.alpha);
                clock.lap(&mut self.timings.immersed);
            }
            self.fill_star_ghosts();
            clock.lap(&mut self.timings.boundaries);
        }
        let rhs_mean = self.solve_pressure_correction(stage_dt)?;
        clock.lap(&mut self.timings.poisson);
        self.project_velocity(stage_dt);
        self.update_pressure(rk.alpha * dt);
        self.hold_mean_flow(stage_dt, dt);
        clock.lap(&mut self.timings.projection);
        if let Some(ib) = &mut self.immersed {
            ib.advance_free_bodies(
                &self.velocity,
                &Stage {
                    length: stage_dt,
                    dt,
                    end: stage_end,
                },
                &FluidProperties {
                    density: self.params.density,
                    viscosity: self.params.viscosity,
                    gravity: self.params.gravity,
                },
            )?;
        }
        self.fill_ghosts();
        if let Some(t) = &mut self.temperature {
            t.accept_stage(&self.grid);
        }
        clock.lap(&mut self.timings.boundaries);
        Ok(rhs_mean)
    }

    /// A stage of the temperature alone, in the frozen velocity (the stage's steps 1, 2,
    /// 3 and 3b for T).
    fn temperature_substep(&mut self, rk: &RkStage, dt: f64) -> Result<()> {
        let stage_dt = 2.0 * rk.alpha * dt;
        let mut clock = Clock::start();
        self.predict_temperature(rk, dt);
        clock.lap(&mut self.timings.predictor);
        self.force_temperature(stage_dt, 2.0 * rk.alpha);
        clock.lap(&mut self.timings.immersed);
        if self.params.diffusion == Diffusion::CrankNicolson {
            self.solve_temperature_implicitly(rk.alpha * dt)?;
            clock.lap(&mut self.timings.helmholtz);
            self.force_temperature(stage_dt, 2.0 * rk.alpha);
            clock.lap(&mut self.timings.immersed);
        }
        if let Some(t) = &mut self.temperature {
            t.accept_stage(&self.grid);
        }
        clock.lap(&mut self.timings.boundaries);
        Ok(())
    }

    /// The temperature predictor from uⁿ and Tⁿ, and its ghosts.
    fn predict_temperature(&mut self, rk: &RkStage, dt: f64) {
        let Some(t) = &mut self.temperature else {
            return;
        };
        let explicit = self.params.diffusion == Diffusion::Explicit;
        let kappa = t.params.diffusivity;
        let decay = t.decay();
        let (now, rhs_old, star) = t.predictor_scratch();
        ops::predict_scalar(
            &self.velocity,
            now,
            rhs_old,
            star,
            kappa,
            &self.metrics,
            self.components,
            rk.predictor_weights(dt, explicit),
            ExplicitTerms {
                advection: self.params.advection,
                diffusion: explicit,
            },
            decay,
        );
        t.fill_star_ghosts(&self.grid);
    }

    fn solve_temperature_implicitly(&mut self, alpha_dt: f64) -> Result<()> {
        if let Some(t) = &mut self.temperature {
            t.solve_implicitly(alpha_dt)?;
            t.fill_star_ghosts(&self.grid);
        }
        Ok(())
    }

    fn force_temperature(&mut self, stage_dt: f64, weight: f64) {
        let (Some(ib), Some(t)) = (&mut self.immersed, &mut self.temperature) else {
            return;
        };
        let corrections = match self.params.diffusion {
            Diffusion::Explicit => ib.params.corrections,
            Diffusion::CrankNicolson => ib.params.corrections_crank_nicolson,
        };
        ib.force_temperature_stage(
            &mut t.star,
            stage_dt,
            weight,
            t.params.heat_capacity(),
            corrections,
        );
        if ib.near_boundary() {
            t.fill_star_ghosts(&self.grid);
        }
    }

    /// The largest diffusivity the explicit diffusion limit must respect (m²/s): ν, and κ
    /// when the flow carries heat (only κ when the velocity is frozen).
    fn diffusivity(&self) -> f64 {
        let kappa = self
            .temperature
            .as_ref()
            .map_or(0.0, |t| t.params.diffusivity);
        if self.velocity_frozen {
            kappa
        } else {
            self.params.kinematic_viscosity().max(kappa)
        }
    }

    fn predict_velocity(&mut self, rk: &RkStage, dt: f64) {
        let explicit = self.params.diffusion == Diffusion::Explicit;
        let mut body_force = self.params.body_force;
        if let Some(ib) = &self.immersed {
            let balance = ib.weight_balance(
                self.params.gravity,
                self.params.density,
                self.grid.lengths().iter().product(),
                self.grid.h,
                Axis::ALL.map(|a| self.bcs.is_periodic(a) && self.grid.n[a.index()] > 1),
            );
            for a in 0..3 {
                body_force[a] += balance[a];
            }
        }
        if let Some(mf) = &self.params.mean_flow {
            body_force[mf.axis.index()] += self.mean_flow.driving_force;
        }
        ops::predict(
            &self.velocity,
            &self.pressure,
            &mut self.work.rhs_old,
            &mut self.work.velocity_star,
            PredictorConstants {
                nu: self.params.kinematic_viscosity(),
                rho: self.params.density,
                body_force,
                metrics: &self.metrics,
                components: self.components,
            },
            rk.predictor_weights(dt, explicit),
            ExplicitTerms {
                advection: self.params.advection,
                diffusion: explicit,
            },
        );
    }

    /// Convective outflow `∂u_n/∂t + U_c ∂u_n/∂n = 0` (U_c the mean outflow speed of the
    /// face), then a uniform correction of the outflow faces so that the net boundary
    /// flux vanishes: the all-Neumann pressure problem is then solvable exactly.
    fn advance_outflow(&mut self, stage_dt: f64) {
        if self.outflow_faces.is_empty() {
            return;
        }
        let mut net_flux = self.inflow_flux;
        let mut area = 0.0;
        for &(axis, side) in &self.outflow_faces {
            let c = axis.index();
            let (now, star) = (&self.velocity[c], &mut self.work.velocity_star[c]);
            let (boundary, inner, sign) = outflow_indices(&self.grid, axis, side);
            let points = face_indices(&self.grid, axis);
            // The face's area-weighted mean outflow speed.
            let (flux, face_area) = points.clone().fold((0.0, 0.0), |(q, s), idx| {
                let b = at(idx, c, boundary);
                let area = self.grid.face_area(c, b);
                (q + sign * now.at(b[0], b[1], b[2]) * area, s + area)
            });
            let mean_out = flux / face_area;
            let speed = mean_out.max(0.0);
            // The boundary face and its inner neighbour bound the last cell.
            let spacing = self.grid.cell_width(c, boundary.max(inner));
            for idx in points {
                let b = at(idx, c, boundary);
                let i = at(idx, c, inner);
                let ub = now.at(b[0], b[1], b[2]);
                let ui = now.at(i[0], i[1], i[2]);
                let new = ub - stage_dt * speed * (ub - ui) / spacing;
                star.set(b[0], b[1], b[2], new);
                let face = self.grid.face_area(c, b);
                net_flux += sign * new * face;
                area += face;
            }
        }
        let correction = -net_flux / area;
        for &(axis, side) in &self.outflow_faces {
            let c = axis.index();
            let star = &mut self.work.velocity_star[c];
            let (boundary, _, sign) = outflow_indices(&self.grid, axis, side);
            for idx in face_indices(&self.grid, axis) {
                let b = at(idx, c, boundary);
                let o = star.idx(b[0], b[1], b[2]);
                star.data_mut()[o] += sign * correction;
            }
        }
    }

    /// Crank–Nicolson: `(1 − aν... ) δu = u* − uⁿ` with `a = αΔtν`, per component.
    fn solve_viscous_implicitly(&mut self, alpha_dt: f64) -> Result<()> {
        let a = alpha_dt * self.params.kinematic_viscosity();
        let solvers = self
            .work
            .helmholtz
            .as_mut()
            .expect("allocated for Crank–Nicolson");
        for (c, (solver, rhs)) in solvers.iter_mut().enumerate().take(self.components) {
            let shape = solver.problem().shape;
            let star = &mut self.work.velocity_star[c];
            let now = &self.velocity[c];
            gather_difference(star, now, shape, rhs);
            // Known boundary increments of the normal component (outflow) enter the RHS.
            if !self.bcs.is_periodic(Axis::ALL[c]) {
                // The boundary face's weight in the first and last rows of the face
                // line's operator (`poisson/line.rs`): 1/(w g) of the adjacent cell and gap.
                let n = self.grid.n[c] as isize;
                let weight = |cell: isize, gap: isize| {
                    a / (self.grid.cell_width(c, cell) * self.grid.centre_gap(c, gap))
                };
                let coefs = [weight(0, 0), weight(n - 1, n - 2)];
                add_boundary_increment(star, now, c, shape, coefs, rhs);
            }
            solver.set_operator(Operator::helmholtz(a))?;
            solver.solve(rhs)?;
            scatter_sum(now, rhs, shape, star);
        }
        Ok(())
    }

    fn force_immersed_bodies(&mut self, stage_dt: f64, weight: f64) -> Result<()> {
        let ib = self.immersed.as_mut().expect("checked by the caller");
        let corrections = match self.params.diffusion {
            Diffusion::Explicit => ib.params.corrections,
            Diffusion::CrankNicolson => ib.params.corrections_crank_nicolson,
        };
        ib.force_stage(
            &mut self.work.velocity_star,
            self.components,
            stage_dt,
            weight,
            self.params.density,
            corrections,
        )
    }

    fn solve_pressure_correction(&mut self, stage_dt: f64) -> Result<f64> {
        let rho = self.params.density;
        ops::divergence(
            &self.work.velocity_star,
            &self.metrics,
            rho / stage_dt,
            &mut self.work.poisson_rhs,
        );
        let info = self.pressure_solver.solve(&mut self.work.poisson_rhs)?;
        self.work.phi.copy_interior_from(&self.work.poisson_rhs);
        self.bcs.fill_scalar_ghosts(&self.grid, &mut self.work.phi);
        Ok(info.rhs_mean * stage_dt / rho)
    }

    fn project_velocity(&mut self, stage_dt: f64) {
        ops::project(
            &self.work.velocity_star,
            &self.work.phi,
            &self.metrics,
            stage_dt / self.params.density,
            &mut self.velocity,
            self.components,
        );
    }

    fn update_pressure(&mut self, alpha_dt: f64) {
        let coef = match self.params.diffusion {
            Diffusion::Explicit => 0.0,
            Diffusion::CrankNicolson => alpha_dt * self.params.kinematic_viscosity(),
        };
        ops::update_pressure(&mut self.pressure, &self.work.phi, &self.metrics, coef);
    }

    fn hold_mean_flow(&mut self, stage_dt: f64, dt: f64) {
        if let Some(mf) = self.params.mean_flow {
            mf.apply(
                &mut self.mean_flow,
                &mut self.velocity[mf.axis.index()],
                self.params.density,
                stage_dt,
                stage_dt / dt,
            );
        }
    }

    fn fill_star_ghosts(&mut self) {
        for c in Axis::ALL.into_iter().take(self.components) {
            self.bcs
                .fill_velocity_ghosts(&self.grid, c, &mut self.work.velocity_star[c.index()]);
        }
    }

    fn fill_ghosts(&mut self) {
        for c in Axis::ALL.into_iter().take(self.components) {
            self.bcs
                .fill_velocity_ghosts(&self.grid, c, &mut self.velocity[c.index()]);
        }
        self.bcs.fill_scalar_ghosts(&self.grid, &mut self.pressure);
    }

    /// Δt for the next step and its CFL number; stops on NaN/Inf or an unstable fixed Δt.
    fn choose_time_step(&self) -> Result<(f64, f64)> {
        self.check_finite()?;
        let h = self.grid.h;
        let nu = self.diffusivity();
        let fluid_rate = if self.params.advection {
            diagnostics::convective_rate(&self.velocity, &self.grid).max(self.boundary_speed / h)
        } else {
            0.0
        };
        // A body's surface must not cross more than the CFL number of cells per step
        // either (its markers move, or the forcing imposes its surface velocity): its
        // largest surface speed |V| + |ω|R enters as Σ|u_i| ≤ √d |u|.
        let body_rate = self.immersed.as_ref().map_or(0.0, |ib| {
            ib.bodies()
                .iter()
                .map(|b| b.max_surface_speed())
                .fold(0.0, f64::max)
                * (self.components as f64).sqrt()
                / h
        });
        let rate = fluid_rate.max(body_rate);
        let coupling_limit = self.immersed.as_ref().map_or(f64::INFINITY, |ib| {
            ib.free_body_time_limit(self.params.density, self.params.viscosity)
        });
        let explicit = self.params.diffusion == Diffusion::Explicit;
        let fourier_max = fourier_limit(&self.grid);
        // Crank–Nicolson temperature with thermal forcing has its own bound.
        let forced = self
            .immersed
            .as_ref()
            .is_some_and(|ib| !ib.bodies().is_empty());
        let thermal_limit = match &self.temperature {
            Some(t) if !explicit && forced => {
                crate::temperature::CRANK_NICOLSON_FOURIER_LIMIT * h * h / t.params.diffusivity
            }
            _ => f64::INFINITY,
        };
        let dt = match self.params.time_step {
            TimeStepControl::Adaptive {
                cfl,
                fourier,
                max_dt,
            } => {
                let mut dt = max_dt.min(coupling_limit).min(thermal_limit);
                if rate > 0.0 {
                    dt = dt.min(cfl / rate);
                }
                if explicit {
                    dt = dt.min(fourier * h * h / nu);
                }
                if !dt.is_finite() {
                    return Err(invalid(
                        "max_dt",
                        max_dt,
                        "a finite cap: with Crank–Nicolson diffusion and no velocity scale nothing else limits Δt",
                    ));
                }
                dt
            }
            TimeStepControl::Fixed(dt) => {
                if dt > thermal_limit {
                    return Err(Error::UnstableTimeStep {
                        step: self.steps,
                        dt,
                        limit: thermal_limit,
                        limit_name: "Crank–Nicolson temperature with thermal forcing",
                        detail: format!(
                            "κΔt/h² = {:.3} > {}",
                            dt / (h * h)
                                * self
                                    .temperature
                                    .as_ref()
                                    .map_or(0.0, |t| t.params.diffusivity),
                            crate::temperature::CRANK_NICOLSON_FOURIER_LIMIT
                        ),
                    });
                }
                if dt > coupling_limit {
                    return Err(Error::UnstableTimeStep {
                        step: self.steps,
                        dt,
                        limit: coupling_limit,
                        limit_name: "free-body response (explicit fluid–body coupling)",
                        detail: format!(
                            "Δt > {} of the shortest free body's response time (ρ_p + ρ_f/2) D²/(18μ)",
                            crate::immersed::RESPONSE_TIME_FRACTION
                        ),
                    });
                }
                if dt * rate > CFL_LIMIT {
                    return Err(Error::UnstableTimeStep {
                        step: self.steps,
                        dt,
                        limit: CFL_LIMIT / rate,
                        limit_name: "convective (CFL ≤ √3)",
                        detail: format!("CFL = {:.3}", dt * rate),
                    });
                }
                if explicit && nu * dt / (h * h) > fourier_max {
                    return Err(Error::UnstableTimeStep {
                        step: self.steps,
                        dt,
                        limit: fourier_max * h * h / nu,
                        limit_name: "viscous or thermal (explicit diffusion)",
                        detail: format!(
                            "max(ν, κ)Δt/h² = {:.3} > {fourier_max:.3}; use Crank–Nicolson or a smaller Δt",
                            nu * dt / (h * h)
                        ),
                    });
                }
                dt
            }
        };
        Ok((dt, dt * rate))
    }

    fn check_finite(&self) -> Result<()> {
        let fields = [
            (&self.velocity[0], "u", Location::Face(Axis::X)),
            (&self.velocity[1], "v", Location::Face(Axis::Y)),
            (&self.velocity[2], "w", Location::Face(Axis::Z)),
            (&self.pressure, "p", Location::Centre),
        ];
        let temperature = self
            .temperature
            .as_ref()
            .map(|t| (&t.field, "T", Location::Centre));
        for (field, name, location) in fields.into_iter().chain(temperature) {
            if let Some((index, value)) = field.first_non_finite() {
                let i = index.map(|v| v as isize);
                return Err(Error::NonFinite {
                    field: name,
                    step: self.steps,
                    index,
                    position: self.grid.position(location, i[0], i[1], i[2]),
                    value,
                });
            }
        }
        Ok(())
    }
}

/// Boundary-face index, the first interior index and the outward sign of the normal
/// component on face `(axis, side)`.
fn outflow_indices(grid: &Grid, axis: Axis, side: Side) -> (isize, isize, f64) {
    let n = grid.n[axis.index()] as isize;
    match side {
        Side::Low => (-1, 0, -1.0),
        Side::High => (n - 1, n - 2, 1.0),
    }
}

/// Interior indices of the other two axes on a face normal to `axis`.
fn face_indices(grid: &Grid, axis: Axis) -> impl Iterator<Item = [isize; 3]> + Clone {
    let a = axis.index();
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let (nb, nc) = (grid.n[b] as isize, grid.n[c] as isize);
    (0..nc).flat_map(move |q| {
        (0..nb).map(move |p| {
            let mut idx = [0isize; 3];
            idx[b] = p;
            idx[c] = q;
            idx
        })
    })
}

fn at(mut idx: [isize; 3], axis: usize, value: isize) -> [isize; 3] {
    idx[axis] = value;
    idx
}

/// Net outward flux (m³/s) through the inflow faces, from the prescribed profiles at the
/// same face points the ghost update uses.
fn inflow_flux(grid: &Grid, bcs: &BoundaryConditions) -> f64 {
    let mut flux = 0.0;
    for axis in Axis::ALL {
        for side in Side::BOTH {
            if let VelocityBc::Inflow(profile) = bcs.face(axis, side) {
                let sign = if side == Side::Low { -1.0 } else { 1.0 };
                let (boundary, _, _) = outflow_indices(grid, axis, side);
                flux += face_points(grid, axis, side)
                    .zip(face_indices(grid, axis))
                    .map(|(x, idx)| {
                        let area = grid.face_area(axis.index(), at(idx, axis.index(), boundary));
                        sign * profile.velocity(x)[axis.index()] * area
                    })
                    .sum::<f64>();
            }
        }
    }
    flux
}

/// `dense = star − now` over the block `[0, shape)`.
pub(crate) fn gather_difference(star: &Field, now: &Field, shape: [usize; 3], dense: &mut [f64]) {
    let (sd, nd) = (star.data(), now.data());
    dense
        .par_chunks_mut(shape[0] * shape[1])
        .enumerate()
        .for_each(|(k, plane)| {
            for j in 0..shape[1] {
                let row = star.idx(0, j as isize, k as isize);
                for i in 0..shape[0] {
                    plane[i + shape[0] * j] = sd[row + i] - nd[row + i];
                }
            }
        });
}

/// `star = now + dense` over the block `[0, shape)`.
pub(crate) fn scatter_sum(now: &Field, dense: &[f64], shape: [usize; 3], star: &mut Field) {
    let g = star.ghost();
    let sy = star.stride()[1];
    let nd = now.data();
    let sz = now.stride()[2];
    star.interior_planes_mut()
        .take(shape[2])
        .for_each(|(k, plane)| {
            for j in 0..shape[1] {
                let po = g + (j + g) * sy;
                let o = (k + g) * sz + po;
                for i in 0..shape[0] {
                    plane[po + i] = nd[o + i] + dense[i + shape[0] * (j + shape[1] * k)];
                }
            }
        });
}

/// For the face-located component `c` on a bounded axis: the known boundary increments
/// `u*_b − uⁿ_b` at both boundary faces enter the right-hand side of the adjacent unknown
/// with the weight `coefs` (low, high side) the Helmholtz operator gives the boundary face.
fn add_boundary_increment(
    star: &Field,
    now: &Field,
    c: usize,
    shape: [usize; 3],
    coefs: [f64; 2],
    rhs: &mut [f64],
) {
    let n = star.n()[c] as isize;
    let (b, d) = ((c + 1) % 3, (c + 2) % 3);
    for q in 0..shape[d] {
        for p in 0..shape[b] {
            let mut idx = [0isize; 3];
            idx[b] = p as isize;
            idx[d] = q as isize;
            for (coef, (boundary, unknown)) in coefs
                .into_iter()
                .zip([(-1isize, 0usize), (n - 1, shape[c] - 1)])
            {
                let bi = at(idx, c, boundary);
                let delta = star.at(bi[0], bi[1], bi[2]) - now.at(bi[0], bi[1], bi[2]);
                if delta != 0.0 {
                    let mut ui = idx.map(|v| v as usize);
                    ui[c] = unknown;
                    rhs[ui[0] + shape[0] * (ui[1] + shape[1] * ui[2])] += coef * delta;
                }
            }
        }
    }
}

/// Accumulates elapsed wall time into [`Timings`] fields.
struct Clock(std::time::Instant);

impl Clock {
    fn start() -> Self {
        Clock(std::time::Instant::now())
    }
    fn lap(&mut self, into: &mut std::time::Duration) {
        let now = std::time::Instant::now();
        *into += now - self.0;
        self.0 = now;
    }
}
