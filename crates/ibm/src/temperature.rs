//! Temperature: a passive scalar at cell centres, advanced inside the flow's RK3 stages.
//!
//! `∂T/∂t + ∇·(uT) = κ∇²T` (the velocity solenoidal, no viscous heating, constant
//! properties), with the velocity's discretisation: the stage's predictor
//! `T* = Tⁿ + Δt(γ H(uⁿ, Tⁿ) + ζ Hⁿ⁻¹) [+ 2αΔt κ∇²Tⁿ]`, H = −∇·(uT) (+ κ∇²T with explicit
//! diffusion), then with Crank–Nicolson `(1 − αΔtκ∇²) δT = T* − Tⁿ` (a spectral Helmholtz
//! solve, homogeneous conditions on the increment as the face values are constant in
//! time), and the immersed bodies' thermal forcing at the same markers as the velocity's
//! (`immersed::thermal`). Boundary conditions are data
//! ([`crate::bc::TemperatureConditions`]). Allocated only when a flow carries heat
//! ([`crate::Fluid::enable_temperature`]).
//!
//! Units: T in K (any offset), κ in m²/s, k in W/(m K); the volumetric heat capacity is
//! ρc_p = k/κ (J/(m³ K)), so heat flows come out in W.
//!
//! Periodic arrays ([`HeatFormulation::ScaledPeriodic`]): a fluid heated or cooled by
//! the particles as it flows through a periodic box never reaches a steady temperature,
//! but its scaled temperature θ = (T − T_s)/(T_m(x) − T_s) does, T_m the mixing-cup
//! (velocity-weighted) bulk temperature (Tenneti, Sun, Garg & Subramaniam 2013,
//! Int. J. Heat Mass Transfer 58:471; Sun, Tenneti & Subramaniam 2015, ibid. 86:898).
//! With T − T_s = C e^{−λx} θ and θ periodic, the heat equation becomes
//! ∂θ/∂t + ∇·(uθ) = κ∇²θ + λ u_x θ − 2κλ ∂θ/∂x + κλ²θ, the particles held at θ = 0.
//! After every step the decay rate λ (1/m) is set by the steady balance of the box,
//! κλ² ∫θ + λ ∫u_xθ = −ΣQ/(ρc_p) (the sources supply what the particles take), and θ is
//! rescaled so that its mixing-cup value is 1; the iteration converges to the self-similar
//! profile, whose particle heat flows give Nu against T_m − T_s directly.

use crate::bc::TemperatureConditions;
use crate::error::{invalid, Result};
use crate::field::Field;
use crate::grid::{Axis, Grid};
use crate::poisson::{Operator, PoissonSolver, Problem, SpectralSolver};

/// Largest κΔt/h² of a Crank–Nicolson temperature step with thermal forcing. The forcing
/// of the explicit predictor (whose high modes Crank–Nicolson amplifies by 1 − 2aλ before
/// the solve damps them) diverges above a threshold: measured between 8 (stable) and 10
/// (divergent) for two spheres at D/h 6 (`pair-heat --fourier`); half of it is allowed.
/// Low-Prandtl flows (κ ≫ ν) pay for it with a shorter step than the CFL number allows.
pub const CRANK_NICOLSON_FOURIER_LIMIT: f64 = 4.0;

/// What the cell-centred scalar stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum HeatFormulation {
    /// The temperature itself.
    #[default]
    Temperature,
    /// A periodic array's scaled temperature θ = (T − T_s)/(T_m(x) − T_s) along the mean
    /// flow's axis (module documentation): every face periodic, every body isothermal at
    /// θ = 0, the mixing-cup θ held at 1.
    ScaledPeriodic { axis: Axis },
}

/// Thermal properties and conditions of a flow that carries heat. SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermalParams {
    /// Thermal diffusivity κ = k/(ρ c_p) (m²/s); κ = ν/Pr.
    pub diffusivity: f64,
    /// Thermal conductivity k of the fluid (W/(m K)).
    pub conductivity: f64,
    /// Temperature of the fluid at the start (K).
    pub initial_temperature: f64,
    pub boundary: TemperatureConditions,
    pub formulation: HeatFormulation,
}

impl ThermalParams {
    /// Volumetric heat capacity ρc_p = k/κ (J/(m³ K)).
    pub fn heat_capacity(&self) -> f64 {
        self.conductivity / self.diffusivity
    }

    fn validate(&self) -> Result<()> {
        if !(self.diffusivity.is_finite() && self.diffusivity > 0.0) {
            return Err(invalid(
                "thermal diffusivity",
                self.diffusivity,
                "κ > 0 m²/s, finite (κ = ν/Pr)",
            ));
        }
        if !(self.conductivity.is_finite() && self.conductivity > 0.0) {
            return Err(invalid(
                "thermal conductivity",
                self.conductivity,
                "k > 0 W/(m K), finite",
            ));
        }
        if !self.initial_temperature.is_finite() {
            return Err(invalid(
                "initial temperature",
                self.initial_temperature,
                "finite (K)",
            ));
        }
        Ok(())
    }
}

/// The temperature field and its per-stage work arrays (allocated once).
pub(crate) struct Temperature {
    pub(crate) params: ThermalParams,
    pub(crate) field: Field,
    pub(crate) star: Field,
    rhs_old: Field,
    /// Crank–Nicolson: the Helmholtz solver of the increment and its dense right-hand side.
    helmholtz: Option<(SpectralSolver, Vec<f64>)>,
    /// Scaled periodic formulation: the bulk temperature's decay rate λ along the axis (1/m).
    pub(crate) decay_rate: f64,
}

impl Temperature {
    pub(crate) fn new(grid: &Grid, params: ThermalParams, crank_nicolson: bool) -> Result<Self> {
        params.validate()?;
        let helmholtz = if crank_nicolson {
            let lines = Axis::ALL.map(|a| params.boundary.line(a));
            let problem = Problem::on_grid(&grid, lines)?;
            let len = problem.len();
            Some((
                SpectralSolver::new(problem, Operator::helmholtz(1.0))?,
                vec![0.0; len],
            ))
        } else {
            None
        };
        let mut field = Field::zeros(grid);
        field.fill(params.initial_temperature);
        let mut t = Temperature {
            star: field.clone(),
            rhs_old: Field::zeros(grid),
            field,
            params,
            helmholtz,
            decay_rate: 0.0,
        };
        t.fill_ghosts(grid);
        Ok(t)
    }

    pub(crate) fn fill_ghosts(&mut self, grid: &Grid) {
        self.params
            .boundary
            .fill_ghosts(grid, &mut self.field, self.params.conductivity);
    }

    pub(crate) fn fill_star_ghosts(&mut self, grid: &Grid) {
        self.params
            .boundary
            .fill_ghosts(grid, &mut self.star, self.params.conductivity);
    }

    /// Crank–Nicolson: `(1 − αΔtκ∇²) δT = T* − Tⁿ`, then `T* = Tⁿ + δT`.
    pub(crate) fn solve_implicitly(&mut self, alpha_dt: f64) -> Result<()> {
        let a = alpha_dt * self.params.diffusivity;
        let (solver, rhs) = self
            .helmholtz
            .as_mut()
            .expect("allocated for Crank–Nicolson");
        let shape = solver.problem().shape;
        crate::fluid::gather_difference(&self.star, &self.field, shape, rhs);
        solver.set_operator(Operator::helmholtz(a))?;
        solver.solve(rhs)?;
        crate::fluid::scatter_sum(&self.field, rhs, shape, &mut self.star);
        Ok(())
    }

    /// Close the stage: T = T*, ghosts.
    pub(crate) fn accept_stage(&mut self, grid: &Grid) {
        std::mem::swap(&mut self.field, &mut self.star);
        self.fill_ghosts(grid);
    }

    pub(crate) fn predictor_scratch(&mut self) -> (&Field, &mut Field, &mut Field) {
        (&self.field, &mut self.rhs_old, &mut self.star)
    }

    /// The decay term of the scaled formulation for the predictor: (axis, λ).
    pub(crate) fn decay(&self) -> Option<(usize, f64)> {
        match self.params.formulation {
            HeatFormulation::Temperature => None,
            HeatFormulation::ScaledPeriodic { axis } => Some((axis.index(), self.decay_rate)),
        }
    }

    /// Scaled formulation, after a step whose bodies gave the fluid `heat` (W in all):
    /// the decay rate from the box's balance, then θ rescaled to a mixing-cup value of 1.
    /// Returns the factor θ was multiplied by.
    pub(crate) fn renormalise(&mut self, velocity: &[Field; 3], grid: &Grid, heat: f64) -> f64 {
        let HeatFormulation::ScaledPeriodic { axis } = self.params.formulation else {
            return 1.0;
        };
        let [flux, total, flow] = self.moments(velocity, axis).map(|v| v * grid.h.powi(3));
        let kappa = self.params.diffusivity;
        let sink = -heat / self.params.heat_capacity();
        // κ I_θ λ² + I_u λ − sink = 0, the positive root (sink > 0 for cold particles).
        let disc = flux * flux + 4.0 * kappa * total * sink;
        if total > 0.0 && disc >= 0.0 {
            self.decay_rate = (-flux + disc.sqrt()) / (2.0 * kappa * total);
        }
        let bulk = flux / flow;
        let factor = if bulk.is_finite() && bulk != 0.0 {
            1.0 / bulk
        } else {
            1.0
        };
        self.field.data_mut().iter_mut().for_each(|v| *v *= factor);
        factor
    }

    /// Mixing-cup (velocity-weighted) mean along `axis`, ∫u_a T / ∫u_a.
    pub(crate) fn mixing_cup(&self, velocity: &[Field; 3], axis: Axis) -> f64 {
        let [flux, _, flow] = self.moments(velocity, axis);
        flux / flow
    }

    /// (Σ u_a T, Σ T, Σ u_a) over the cells, u_a at a centre the mean of its two faces.
    fn moments(&self, velocity: &[Field; 3], axis: Axis) -> [f64; 3] {
        let u = &velocity[axis.index()];
        let s = u.stride()[axis.index()];
        let (ud, td) = (u.data(), self.field.data());
        self.field.reduce_interior(
            [0.0; 3],
            |_, [i, j, k]| {
                let o = self.field.idx(i as isize, j as isize, k as isize);
                let uc = 0.5 * (ud[o] + ud[o - s]);
                [uc * td[o], td[o], uc]
            },
            |x, y| [x[0] + y[0], x[1] + y[1], x[2] + y[2]],
        )
    }

    /// The fluid's enthalpy over the whole box relative to T = 0, ρc_p Σ T h³ (J); in 2-D
    /// per cell thickness h.
    pub(crate) fn enthalpy(&self, grid: &Grid) -> f64 {
        self.params.heat_capacity() * self.field.sum() * grid.h.powi(3)
    }
}
