//! Periodic fixed arrays (SC, BCC, FCC, 2-D square, random), the rotating sphere and a
//! sphere free to rotate in Couette flow.
//! Flow along x is held at the superficial velocity U_s (mean of u over all cells, fluid
//! and particle) by the mean-pressure-gradient controller. Zick & Homsy's K is the total
//! force per sphere over 6πμaU_s; at steady state the total force balances the driving
//! force over the cell, F_total = G V_cell / N (reference README §4).
//!
//! The solid fraction is honoured exactly: the cell is rounded to whole cells and the
//! diameter adjusted; the D/h actually used is reported.
//!
//! Heat ([`periodic_array_heat`], Re > 0): once the flow's loads have converged, the
//! velocity is frozen and the scaled temperature θ = (T − T_s)/(T_m(x) − T_s) of
//! Tenneti et al. (2013) and Sun, Tenneti & Subramaniam (2015) is advanced to its
//! self-similar steady state (`temperature::HeatFormulation::ScaledPeriodic`): the
//! particles at θ = 0, the mixing-cup θ held at 1, so the particles' heat flows give
//! Nu = Q / (π D k (T_m − T_s)) directly, T_ref the local mixing-cup (bulk) temperature.
//! Freezing is exact for a steady flow (the temperature is passive and its equation
//! linear); for an unsteady one it uses the last velocity snapshot (the report says which).

use crate::body::{Body, Shape};
use crate::error::{invalid, Result};
use crate::immersed::{BodyLoads, ForcingParams, ImmersedBoundaries};
use crate::resolution::{check_d_over_dx, check_re, D_OVER_DX_RANGE};
use crate::{
    Axis, BoundaryConditions, Diffusion, Fluid, FluidParams, Grid, MeanFlowControl, TimeStepControl,
};
use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

/// Read spheres from a positions CSV `x,y,z,radius` (`dem::packing::read_csv`) as a
/// [`Lattice::Positions`].
pub fn read_positions(path: &std::path::Path) -> Result<Lattice> {
    Ok(Lattice::Positions {
        spheres: std::sync::Arc::new(dem::packing::read_csv(path)?),
    })
}

/// Lattices of a periodic array.
#[derive(Clone, Debug, PartialEq)]
pub enum Lattice {
    SimpleCubic,
    BodyCentredCubic,
    FaceCentredCubic,
    /// 2-D square array of cylinders (nz = 1).
    Square,
    /// Random periodic packing: an equilibrium hard-sphere fluid
    /// (`dem::packing::hard_sphere_mixture`) of `particles` spheres, equal or a binary
    /// `mixture`, every surface gap at least `min_gap` diameters (of the small spheres in a
    /// mixture; [`default_min_gap`] when `None`).
    Random {
        particles: usize,
        seed: u64,
        min_gap: Option<f64>,
        mixture: Option<BinaryMixture>,
    },
    /// Spheres at given centres with given radii (any length unit); the periodic cube is
    /// the one in which they fill the requested φ, and every centre must lie in it (e.g. a
    /// `dem::packing` CSV written at that φ). Unequal radii are species, as in a
    /// bidisperse array, with the Sauter mean as the length scale.
    Positions {
        spheres: std::sync::Arc<Vec<dem::packing::SphereRecord>>,
    },
}

/// Two sphere sizes of a bidisperse random array. Its length scale is the Sauter mean
/// diameter ⟨d⟩ = Σdᵢ³/Σdᵢ² = 1/Σ(xᵢ/dᵢ) (xᵢ the species' share of the solid volume), as in
/// van der Hoef et al. (2005) and Beetstra et al. (2007): D/h, Re = ρ⟨d⟩U_s/μ and the
/// bed-mean F are based on it, each species' F on its own diameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct BinaryMixture {
    /// Large over small diameter, 1 < R ≤ 3 (`dem::packing::MAX_SIZE_RATIO`).
    pub size_ratio: f64,
    /// The small spheres' share of the solid volume, 0 < X < 1 (whole spheres make the
    /// share used a little different: the report gives it).
    pub small_fraction: f64,
}

/// The radii of a random array's spheres in small-sphere diameters (0.5 each when equal).
fn random_radii(particles: usize, mixture: Option<BinaryMixture>) -> Result<Vec<f64>> {
    Ok(match mixture {
        None => vec![0.5; particles],
        Some(m) => dem::packing::binary_radii(particles, 0.5, m.size_ratio, m.small_fraction)?,
    })
}

/// The minimum gap (diameters of the small spheres) a random array at `phi` and
/// `d_over_dx` is packed with: the one given, else [`default_min_gap`] at the small
/// spheres' D/h; `None` for an ordered lattice or a file.
pub fn resolved_min_gap(lattice: &Lattice, phi: f64, d_over_dx: f64) -> Result<Option<f64>> {
    let Lattice::Random {
        particles,
        min_gap,
        mixture,
        ..
    } = lattice
    else {
        return Ok(None);
    };
    Ok(Some(match min_gap {
        Some(gap) => *gap,
        None => default_min_gap(phi, small_d_over_dx(*particles, *mixture, d_over_dx)?),
    }))
}

/// Cells across the smallest sphere of a random array whose Sauter mean has `d_over_dx`.
fn small_d_over_dx(
    particles: usize,
    mixture: Option<BinaryMixture>,
    d_over_dx: f64,
) -> Result<f64> {
    let diameters: Vec<f64> = random_radii(particles, mixture)?
        .iter()
        .map(|r| 2.0 * r)
        .collect();
    Ok(d_over_dx / sauter_mean(&diameters))
}

/// The Sauter mean Σdᵢ³/Σdᵢ² of these diameters.
fn sauter_mean(diameters: &[f64]) -> f64 {
    diameters.iter().map(|d| d.powi(3)).sum::<f64>() / diameters.iter().map(|d| d * d).sum::<f64>()
}

/// Most spheres a random or file array may hold.
pub const MAX_PARTICLES: usize = 10_000;

/// The minimum surface gap of a random array when none is given, in diameters: two cells
/// at `d_over_dx` — the two spheres' forcing kernels (Roma, three cells wide, about
/// markers 0.3 h inside the surface) then barely overlap — but at most half the largest
/// gap the packing allows at φ (`dem::packing::largest_gap`), so dense beds keep the
/// near-contacts they have: 0.25 d at D/h 8 for φ ≤ 0.1, 0.20 d at φ 0.2, 0.056 d at
/// φ 0.4, 0.016 d at φ 0.5, 0 at φ 0.55.
pub fn default_min_gap(phi: f64, d_over_dx: f64) -> f64 {
    (2.0 / d_over_dx).min(0.5 * dem::packing::largest_gap(phi).max(0.0))
}

/// How a random array's packing was made (the `packing` field of the report).
#[derive(Clone, Debug, Serialize)]
pub struct PackingInfo {
    pub algorithm: &'static str,
    /// The minimum surface gap asked of the packing (diameters, of the small spheres in a
    /// mixture).
    pub requested_min_gap: f64,
    pub seed: u64,
    #[serde(flatten)]
    pub statistics: dem::packing::FluidStatistics,
}

impl Lattice {
    /// The solid fraction at which neighbouring spheres touch (close packing of the
    /// lattice): SC π/6, BCC π√3/8, FCC π/(3√2), square (2-D) π/4; random and file
    /// arrays are limited by their packing.
    pub fn close_packing(&self) -> Option<f64> {
        match self {
            Lattice::SimpleCubic => Some(PI / 6.0),
            Lattice::BodyCentredCubic => Some(PI * 3f64.sqrt() / 8.0),
            Lattice::FaceCentredCubic => Some(PI / (3.0 * 2f64.sqrt())),
            Lattice::Square => Some(PI / 4.0),
            Lattice::Random { .. } | Lattice::Positions { .. } => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Lattice::SimpleCubic => "sc",
            Lattice::BodyCentredCubic => "bcc",
            Lattice::FaceCentredCubic => "fcc",
            Lattice::Square => "square",
            Lattice::Random { mixture: None, .. } => "random",
            Lattice::Random {
                mixture: Some(_), ..
            } => "bidisperse",
            Lattice::Positions { .. } => "positions",
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct PeriodicArrayReport {
    pub lattice: String,
    /// Actual solid fraction and D/h (of the Sauter mean diameter in a bidisperse bed).
    pub phi: f64,
    pub re: f64,
    pub d_over_dx: f64,
    pub n_particles: usize,
    pub cells: [usize; 3],
    /// 3-D: total force / (6πμ a U_s) (Zick & Homsy's K); 2-D: total force per unit
    /// length / (μ U_s) (Sangani & Acrivos). A bidisperse bed: the force per solid volume
    /// ΣFᵢ/ΣVᵢ over 18μU_s/⟨d⟩², which is K for equal spheres.
    pub k_total: f64,
    /// 3-D: drag-only force / (3πμ d U_s) = (1 − φ) K; 2-D: drag-only force per length / (μ U_s).
    /// A bidisperse bed: (1 − φ) K with K as above, the bed-mean F = Σ xᵢ Fᵢ/yᵢ² that the
    /// monodisperse laws predict at ⟨d⟩ (van der Hoef et al. 2005).
    pub f_drag: f64,
    /// `k_total` from the step-averaged mean pressure gradient, G V_cell / N in the same
    /// scale: the driving force balances the IBM reaction at every step (the bulk velocity
    /// is held), so it equals `k_total` to round-off when steady and to O(Δt) for the time
    /// means of an unsteady run (a check of the force balance, not a second measure).
    pub k_pressure_gradient: f64,
    /// Smallest surface gap between two spheres (periodic images included), in
    /// diameters (of the smallest sphere) and in cells.
    pub min_gap: f64,
    pub min_gap_cells: f64,
    /// Random arrays: how the packing was made.
    pub packing: Option<PackingInfo>,
    /// Arrays of unequal spheres (bidisperse, or a positions file): each size, smallest
    /// first (`null` for equal spheres, whose only species is the bed).
    pub force_per_species: Option<Vec<SpeciesForce>>,
    /// Mean of u over all cells (the controlled superficial velocity) (m/s).
    pub u_superficial: f64,
    /// Mean of u over the faces outside every body (m/s).
    pub u_fluid_mean: f64,
    /// dp/dx (Pa/m).
    pub mean_pressure_gradient: f64,
    /// Means over the particles (N, N m; per unit length in 2-D).
    pub force_per_particle: [f64; 3],
    pub torque_per_particle: [f64; 3],
    /// Component of the mean force normal to the mean slip (x).
    pub lift_per_particle: [f64; 3],
    /// Marker slip of the projected end-of-step velocity, max and RMS over the markers,
    /// relative to U_s (direct forcing in a fractional step leaves an O(Δt) slip).
    pub marker_slip_max: f64,
    pub marker_slip_rms: f64,
    /// Largest slip left before the last forcing pass (the forcing iteration's residual) / U_s.
    pub forcing_residual_max: f64,
    /// max|∇·u| h / max|u| at the end.
    pub divergence: f64,
    /// Last time step (s).
    pub dt: f64,
    pub viscous_stepping: ViscousStepping,
    /// Relative change of K over the last 100 steps (the steady-state residual).
    pub residual: f64,
    /// Whether K settled (residual below 1e-5, 1e-7 in Stokes flow, at two checks in a
    /// row). A flow at Re > 0 that has not settled after 100 d/U_s is unsteady: the loads,
    /// K and the pressure gradient are then time means over the second half of the run,
    /// `averaging_window` (the velocity means, slips, divergence and residual stay the last
    /// step's). `false` without a window: the run reached the step limit before it settled
    /// or could average (Stokes flow, or Re > 0 before 100 d/U_s), and reports its last step.
    pub steady: bool,
    /// 95 % half-width of the time-mean K from batch means over the averaging window
    /// (eight equal batches; 0 when steady).
    pub k_total_ci95: f64,
    /// Start and end of the averaging window, in d/U_s from the start (`null` when the
    /// loads are the last step's).
    pub averaging_window: Option<[f64; 2]>,
    /// Simulated time, in d/U_s.
    pub time: f64,
    pub steps: u64,
    pub wall_s: f64,
    /// With a Prandtl number: the heat phase (its fields at the top level of the JSON).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub heat: Option<ArrayHeat>,
}

/// One species of a bidisperse array: its spheres' mean load and drag-only F.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct SpeciesForce {
    pub count: usize,
    /// Diameter over the Sauter mean, yᵢ = dᵢ/⟨d⟩, and in cells.
    pub diameter_ratio: f64,
    pub d_over_dx: f64,
    /// Share of the solid volume, xᵢ (whole spheres: near the requested small fraction).
    pub volume_fraction: f64,
    /// Mean total force per sphere (N; x along the flow).
    pub force: [f64; 3],
    /// Drag-only force, total minus Vᵢ times the driving pressure gradient, over
    /// 3πμ dᵢ U_s (van der Hoef et al. 2005, Beetstra et al. 2007).
    pub f_drag: f64,
}

/// Smallest surface gap over the smallest diameter between spheres (or 2-D cylinders) of
/// diameters `diameters` at `sites` in the periodic unit box, a sphere's own images
/// included.
fn min_surface_gap(sites: &[[f64; 3]], diameters: &[f64], two_d: bool) -> f64 {
    let flat = |c: &[f64; 3]| if two_d { [c[0], c[1], 0.0] } else { *c };
    let packing = dem::packing::Packing {
        box_length: 1.0,
        radii: diameters.iter().map(|d| 0.5 * d).collect(),
        centres: sites.iter().map(flat).collect(),
    };
    let largest = diameters.iter().copied().fold(0.0, f64::max);
    let smallest = diameters.iter().copied().fold(f64::INFINITY, f64::min);
    packing.min_gap().min(1.0 - largest) / smallest
}

/// Unit-cell sites (fractions of the cell) of the cubic lattices.
fn cubic_sites(lattice: Lattice) -> Vec<[f64; 3]> {
    match lattice {
        Lattice::SimpleCubic | Lattice::Square => vec![[0.0; 3]],
        Lattice::BodyCentredCubic => vec![[0.0; 3], [0.5; 3]],
        Lattice::FaceCentredCubic => {
            vec![[0.0; 3], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]]
        }
        Lattice::Random { .. } | Lattice::Positions { .. } => {
            unreachable!("random and file arrays carry their own sites")
        }
    }
}

/// The checks [`periodic_array`] makes before it builds anything: φ below the lattice's
/// close packing, D/h and Re resolved (`crate::resolution`), 1 ..=
/// [`MAX_PARTICLES`] spheres. Campaigns call it for every point before the first runs.
pub fn check_array_inputs(lattice: &Lattice, phi: f64, re: f64, d_over_dx: f64) -> Result<()> {
    let limit = lattice.close_packing().unwrap_or(0.6);
    if !(phi > 0.0 && phi < limit) {
        return Err(invalid(
            "phi",
            phi,
            match lattice.close_packing() {
                Some(c) => format!(
                    "0 < phi < {c:.4}, the close packing of the {} lattice (its spheres touch there)",
                    lattice.name()
                ),
                None => "0 < phi < 0.6".into(),
            },
        ));
    }
    check_d_over_dx(d_over_dx)?;
    check_re("re", re, d_over_dx, "D", true)?;
    match lattice {
        Lattice::Random {
            particles,
            min_gap,
            mixture,
            ..
        } => {
            if !(2..=MAX_PARTICLES).contains(particles) {
                return Err(invalid(
                    "particles",
                    particles,
                    format!("2 ..= {MAX_PARTICLES} spheres"),
                ));
            }
            if let Some(gap) = *min_gap {
                if !(0.0..=0.5).contains(&gap) {
                    return Err(invalid("gap", gap, "0 <= gap <= 0.5 diameters"));
                }
            }
            let diameters: Vec<f64> = random_radii(*particles, *mixture)?
                .iter()
                .map(|r| 2.0 * r)
                .collect();
            check_small_spheres(&diameters, re, d_over_dx)?;
            let gap = resolved_min_gap(lattice, phi, d_over_dx)?.unwrap_or_default();
            // The effective fraction of the spheres grown by the gap, Σ(dᵢ + g)³/Σdᵢ³ φ,
            // exactly as `dem::packing::hard_sphere_mixture` refuses it.
            let grown = diameters.iter().map(|d| (d + gap).powi(3)).sum::<f64>()
                / diameters.iter().map(|d| d.powi(3)).sum::<f64>();
            let limit = dem::packing::MAX_EFFECTIVE_FRACTION / grown;
            if phi > limit {
                return Err(invalid(
                    "phi",
                    phi,
                    format!(
                        "0 < phi <= {limit:.4} for a {} array with a minimum gap of {gap:.4} d: phi (1 + gap/d)^3 <= {} (a disordered hard-sphere packing crystallises or jams beyond it; a smaller --gap allows more, up to 0.55 with none)",
                        lattice.name(),
                        dem::packing::MAX_EFFECTIVE_FRACTION
                    ),
                ));
            }
        }
        Lattice::Positions { spheres } => {
            if spheres.is_empty()
                || spheres.len() > MAX_PARTICLES
                || spheres.iter().any(|s| !(s.radius > 0.0))
            {
                return Err(invalid(
                    "positions",
                    format!("{} spheres", spheres.len()),
                    format!("1 ..= {MAX_PARTICLES} spheres of radius > 0"),
                ));
            }
            let diameters: Vec<f64> = spheres.iter().map(|s| 2.0 * s.radius).collect();
            check_small_spheres(&diameters, re, d_over_dx)?;
        }
        _ => {}
    }
    Ok(())
}

/// Spheres of unequal `diameters` (any unit) at `d_over_dx` cells per Sauter mean: the
/// smallest must get the least resolution (`D_OVER_DX_RANGE`) and resolve its own
/// Re d/⟨d⟩ (`crate::resolution::max_resolved_re`); the errors name `d_over_dx` and `re`.
fn check_small_spheres(diameters: &[f64], re: f64, d_over_dx: f64) -> Result<()> {
    let smallest = diameters.iter().copied().fold(f64::INFINITY, f64::min);
    let mean = sauter_mean(diameters) / smallest;
    let small_d_over_dx = d_over_dx / mean;
    if small_d_over_dx < D_OVER_DX_RANGE.0 {
        return Err(invalid(
            "d_over_dx",
            d_over_dx,
            format!(
                "D/h >= {:.2} cells per Sauter mean diameter here, so that the small spheres get {} cells (they get {small_d_over_dx:.2})",
                D_OVER_DX_RANGE.0 * mean,
                D_OVER_DX_RANGE.0
            ),
        ));
    }
    let re_max = crate::resolution::max_resolved_re(small_d_over_dx) * mean;
    if re > re_max {
        return Err(invalid(
            "re",
            re,
            format!(
                "0 <= Re <= {re_max:.1} here: the small spheres' Re d_s/<d> must stay within 4 (d_s/h)^2, the resolution limit at their {small_d_over_dx:.2} cells"
            ),
        ));
    }
    Ok(())
}

/// Diameters within 1e-9 of an earlier one take its value, so that spheres meant to be
/// equal (a positions file written with rounding) form one species.
fn snap_sizes(diameters: &mut [f64]) {
    let mut sizes: Vec<f64> = Vec::new();
    for d in diameters.iter_mut() {
        match sizes.iter().find(|&&s| (s - *d).abs() <= 1e-9 * s) {
            Some(&s) => *d = s,
            None => sizes.push(*d),
        }
    }
}

/// How an array or the rotating sphere advances viscous diffusion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "scheme")]
pub enum ViscousStepping {
    /// Explicit, Δt at the Fourier limit (and the CFL limit at Re > 0).
    #[default]
    Explicit,
    /// Crank–Nicolson at Δt = `fourier` h²/ν (capped by the CFL limit at Re > 0): far fewer
    /// steps where viscosity sets Δt (Stokes flow, fine grids).
    CrankNicolson { fourier: f64 },
}

impl ViscousStepping {
    /// A Fourier number that is positive and finite (Crank–Nicolson is stable at any).
    pub(crate) fn check(self) -> Result<()> {
        match self {
            ViscousStepping::CrankNicolson { fourier }
                if !(fourier > 0.0 && fourier.is_finite()) =>
            {
                Err(invalid(
                    "fourier",
                    fourier,
                    "0 < νΔt/h² < ∞ for Crank–Nicolson diffusion",
                ))
            }
            _ => Ok(()),
        }
    }

    /// The diffusion scheme and time-step control at CFL `cfl` for kinematic viscosity
    /// `nu` (m²/s) on spacing `h` (m).
    pub(crate) fn scheme(self, cfl: f64, nu: f64, h: f64) -> (Diffusion, TimeStepControl) {
        match self {
            ViscousStepping::Explicit => (Diffusion::Explicit, TimeStepControl::adaptive(cfl)),
            ViscousStepping::CrankNicolson { fourier } => (
                Diffusion::CrankNicolson,
                TimeStepControl::Adaptive {
                    cfl,
                    fourier,
                    max_dt: fourier * h * h / nu,
                },
            ),
        }
    }
}

/// A periodic fixed array at solid fraction `phi` and Re = ρ d U_s/μ (0: Stokes flow,
/// advection off), about `d_over_dx` cells per diameter.
pub fn periodic_array(
    lattice: Lattice,
    phi: f64,
    re: f64,
    d_over_dx: f64,
) -> Result<PeriodicArrayReport> {
    periodic_array_with(lattice, phi, re, d_over_dx, ViscousStepping::default())
}

/// [`periodic_array`] with a choice of viscous time stepping.
pub fn periodic_array_with(
    lattice: Lattice,
    phi: f64,
    re: f64,
    d_over_dx: f64,
    stepping: ViscousStepping,
) -> Result<PeriodicArrayReport> {
    periodic_array_heat(lattice, phi, re, d_over_dx, stepping, None)
}

/// A periodic array set up and not yet run: the fluid at the mean flow U_s = 1 m/s with
/// its fixed bodies, and what a report needs to scale the loads.
pub struct ArrayFlow {
    pub fluid: Fluid,
    /// Length scale d (m): the sphere diameter, the Sauter mean of a mixture.
    pub diameter: f64,
    /// Each body's diameter (m), in the order of the fluid's bodies.
    pub diameters: Vec<f64>,
    /// Dynamic viscosity μ (Pa s; ρ = 1 kg/m³).
    pub viscosity: f64,
    /// The force per particle (per cell length in 2-D) that K = 1 stands for (N).
    pub unit_force: f64,
    /// Smallest surface gap over the smallest diameter.
    pub min_gap: f64,
    /// How a random packing was made (None for the lattices and given positions).
    pub packing: Option<PackingInfo>,
}

/// The array of [`periodic_array_heat`] built but not advanced (benchmarks time its steps).
pub fn array_flow(
    lattice: &Lattice,
    phi: f64,
    re: f64,
    d_over_dx: f64,
    stepping: ViscousStepping,
) -> Result<ArrayFlow> {
    check_array_inputs(lattice, phi, re, d_over_dx)?;
    stepping.check()?;
    let two_d = *lattice == Lattice::Square;
    // Unit positions in a box of side 1 (fractions) and the diameters in box units.
    let mut packing = None;
    let (sites, diameters_box): (Vec<[f64; 3]>, Vec<f64>) = match lattice {
        Lattice::Random {
            particles,
            seed,
            mixture,
            ..
        } => {
            let radii = random_radii(*particles, *mixture)?;
            let gap = resolved_min_gap(lattice, phi, d_over_dx)?.unwrap_or_default();
            let (p, statistics) = dem::packing::hard_sphere_mixture(&radii, phi, gap, *seed)?;
            packing = Some(PackingInfo {
                algorithm: "hard-sphere Monte Carlo: sequential addition, compression, equilibration (dem::packing::hard_sphere_mixture)",
                requested_min_gap: gap,
                seed: *seed,
                statistics,
            });
            (
                p.centres
                    .iter()
                    .map(|c| c.map(|v| v / p.box_length))
                    .collect(),
                p.radii.iter().map(|r| 2.0 * r / p.box_length).collect(),
            )
        }
        Lattice::Positions { spheres } => {
            let volume: f64 = spheres
                .iter()
                .map(|s| 4.0 / 3.0 * PI * s.radius.powi(3))
                .sum();
            let box_length = (volume / phi).cbrt();
            if let Some(s) = spheres
                .iter()
                .find(|s| s.centre.iter().any(|&v| !(0.0..box_length).contains(&v)))
            {
                return Err(invalid(
                    "positions",
                    format!("centre {:?}", s.centre),
                    format!(
                        "inside the periodic cube [0, {box_length:.6}) in which these {} spheres fill phi = {phi}",
                        spheres.len()
                    ),
                ));
            }
            (
                spheres
                    .iter()
                    .map(|s| s.centre.map(|v| v / box_length))
                    .collect(),
                spheres
                    .iter()
                    .map(|s| 2.0 * s.radius / box_length)
                    .collect(),
            )
        }
        Lattice::Square => (cubic_sites(lattice.clone()), vec![(4.0 * phi / PI).sqrt()]),
        _ => {
            let sites = cubic_sites(lattice.clone());
            let d = (6.0 * phi / (PI * sites.len() as f64)).cbrt();
            (sites.clone(), vec![d; sites.len()])
        }
    };
    let mut diameters_box = diameters_box;
    snap_sizes(&mut diameters_box);
    let min_gap = min_surface_gap(&sites, &diameters_box, two_d);
    // The length scale: the diameter of equal spheres, the Sauter mean of a mixture.
    let d_box = sauter_mean(&diameters_box);
    let n_side = (d_over_dx / d_box).round() as usize;
    let h = 1.0;
    let length = n_side as f64 * h;
    let diameter = d_box * length;
    let diameters: Vec<f64> = diameters_box.iter().map(|d| d * length).collect();
    let cells = if two_d {
        [n_side, n_side, 1]
    } else {
        [n_side; 3]
    };
    let (rho, u_s) = (1.0, 1.0);
    let mu = if re > 0.0 {
        rho * u_s * diameter / re
    } else {
        1.0
    };
    let grid = Grid::new(cells, h)?;
    let (diffusion, time_step) = stepping.scheme(0.5, mu / rho, h);
    let params = FluidParams {
        density: rho,
        viscosity: mu,
        advection: re > 0.0,
        diffusion,
        time_step,
        mean_flow: Some(MeanFlowControl {
            axis: Axis::X,
            bulk_velocity: u_s,
        }),
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid.clone(), BoundaryConditions::periodic(), params)?;
    // A sub-cell offset keeps the bodies off the grid's symmetry planes.
    let shift = [0.137 * h, -0.071 * h, if two_d { 0.0 } else { 0.053 * h }];
    // Lattice sites start at the cell centre (a packing's positions are used as they are).
    let origin = if matches!(lattice, Lattice::Random { .. } | Lattice::Positions { .. }) {
        0.0
    } else {
        0.5 * length
    };
    let bodies: Vec<Body> = sites
        .iter()
        .zip(&diameters)
        .map(|(s, &d)| {
            let mut c = [0.0; 3];
            for a in 0..3 {
                c[a] = (s[a] * length + origin + shift[a]).rem_euclid(length);
            }
            if two_d {
                c[2] = 0.5 * h;
            }
            let shape = if two_d {
                Shape::Cylinder { radius: 0.5 * d }
            } else {
                Shape::Sphere { radius: 0.5 * d }
            };
            // θ = 0 on the surfaces (used only with heat).
            Body::fixed(shape, c).with_surface_temperature(0.0)
        })
        .collect();
    let n = bodies.len();
    fluid.set_immersed(ImmersedBoundaries::new(
        &grid,
        bodies,
        ForcingParams::default(),
    )?)?;
    fluid.set_velocity(|a, _| if a == Axis::X { u_s } else { 0.0 });
    // The force per particle (per cell length in 2-D) that K = 1 stands for: 3πμdU_s for
    // equal spheres; for a mixture the same per solid volume, 18μU_s/⟨d⟩² times the mean
    // sphere volume.
    let mean_volume_ratio =
        diameters.iter().map(|d| d.powi(3)).sum::<f64>() / (n as f64 * diameter.powi(3));
    let unit_force = if two_d {
        mu * u_s * h
    } else {
        3.0 * PI * mu * diameter * u_s * mean_volume_ratio
    };
    Ok(ArrayFlow {
        fluid,
        diameter,
        diameters,
        viscosity: mu,
        unit_force,
        min_gap,
        packing,
    })
}

/// [`periodic_array_with`], and with a Prandtl number the array's Nusselt number
/// (module documentation; Re > 0).
pub fn periodic_array_heat(
    lattice: Lattice,
    phi: f64,
    re: f64,
    d_over_dx: f64,
    stepping: ViscousStepping,
    prandtl: Option<f64>,
) -> Result<PeriodicArrayReport> {
    let start = Instant::now();
    check_array_inputs(&lattice, phi, re, d_over_dx)?;
    stepping.check()?;
    if let Some(pr) = prandtl {
        if !(re > 0.0) {
            return Err(invalid(
                "re",
                re,
                "> 0 with a Prandtl number: the scaled temperature is defined by the flow's mixing cup",
            ));
        }
        if !(pr.is_finite() && (1e-3..=1e3).contains(&pr)) {
            return Err(invalid("pr", pr, "1e-3 <= Pr <= 1000"));
        }
        check_re("pe", re * pr, d_over_dx, "d", false)?;
    }
    let two_d = lattice == Lattice::Square;
    let ArrayFlow {
        mut fluid,
        diameter,
        diameters,
        viscosity: mu,
        unit_force,
        min_gap,
        packing,
    } = array_flow(&lattice, phi, re, d_over_dx, stepping)?;
    let grid = fluid.grid().clone();
    let (h, u_s, cells, n) = (grid.h, 1.0, grid.n, diameters.len());
    let smallest = diameters.iter().copied().fold(f64::INFINITY, f64::min);
    let k_of = |loads: &[BodyLoads]| {
        loads.iter().map(|l| l.force[0]).sum::<f64>() / (n as f64 * unit_force)
    };
    let convergence = Convergence {
        steady_tolerance: if re > 0.0 { 1e-5 } else { 1e-7 },
        settle_time: (re > 0.0).then_some(SETTLE_FLOW_TIMES * diameter / u_s),
        ci95_target: UNSTEADY_CI95,
        max_steps: MAX_STEPS,
    };
    let settled = run_to_converged_loads(&mut fluid, convergence, k_of)?;
    // The flow's own time and steps, before the heat phase adds its own.
    let (flow_time, flow_steps) = (fluid.time(), fluid.steps());
    let heat = prandtl
        .map(|pr| {
            // Nu = Q / (π D k ΔT) on a sphere; per unit length on a disc of the 2-D grid's
            // thickness h: Q / (π h k ΔT).
            let perimeter_length = if two_d { PI * h } else { PI * diameter };
            converge_heat(&mut fluid, pr, diameter, perimeter_length, settled.steady)
        })
        .transpose()?;
    let ib = fluid.immersed().unwrap();
    let slip = fluid.marker_slip().expect("an array has bodies");
    let mean = |f: &dyn Fn(&BodyLoads) -> [f64; 3]| {
        let mut m = [0.0; 3];
        for l in &settled.loads {
            let v = f(l);
            for a in 0..3 {
                m[a] += v[a] / n as f64;
            }
        }
        m
    };
    let per_length = if two_d { 1.0 / h } else { 1.0 };
    let force = mean(&|l| l.force).map(|v| v * per_length);
    let torque = mean(&|l| l.torque).map(|v| v * per_length);
    let k_total = k_of(&settled.loads);
    // Fluid-phase mean: x-faces outside every body.
    let (mut sum, mut count) = (0.0, 0usize);
    let u = &fluid.velocity()[0];
    for k in 0..cells[2] as isize {
        for j in 0..cells[1] as isize {
            for i in 0..cells[0] as isize {
                let x = grid.position(crate::Location::Face(Axis::X), i, j, k);
                let inside = ib.bodies().iter().any(|b| {
                    crate::immersed::distance(&grid, [true; 3], x, b.centre) < b.shape.radius()
                });
                if !inside {
                    sum += u.at(i, j, k);
                    count += 1;
                }
            }
        }
    }
    let cell_volume: f64 = grid.lengths().iter().product();
    let driving_gradient = -settled.mean_pressure_gradient;
    let k_pressure_gradient = driving_gradient * cell_volume / n as f64 / unit_force;
    let force_per_species = diameters.iter().any(|&d| d != diameters[0]).then(|| {
        species_forces(
            &settled.loads,
            &diameters,
            diameter,
            driving_gradient,
            mu * u_s,
            h,
        )
    });
    let solid_volume: f64 = diameters
        .iter()
        .map(|d| {
            if two_d {
                PI * d * d / 4.0 * h
            } else {
                PI * d.powi(3) / 6.0
            }
        })
        .sum();
    Ok(PeriodicArrayReport {
        lattice: lattice.name().into(),
        phi: solid_volume / cell_volume,
        re,
        d_over_dx: diameter / h,
        n_particles: n,
        cells,
        min_gap,
        min_gap_cells: min_gap * smallest / h,
        packing,
        force_per_species,
        k_total,
        f_drag: (1.0 - phi) * k_total,
        k_pressure_gradient,
        u_superficial: u.sum() / grid.cells() as f64,
        u_fluid_mean: sum / count as f64,
        mean_pressure_gradient: settled.mean_pressure_gradient,
        force_per_particle: force,
        torque_per_particle: torque,
        lift_per_particle: [0.0, force[1], force[2]],
        marker_slip_max: slip.max / u_s,
        marker_slip_rms: slip.rms / u_s,
        forcing_residual_max: ib.max_slip / u_s,
        divergence: crate::diagnostics::scaled_divergence(fluid.velocity(), fluid.grid()),
        dt: settled.dt,
        viscous_stepping: stepping,
        residual: settled.residual,
        steady: settled.steady,
        k_total_ci95: settled.k_ci95,
        averaging_window: settled.window.map(|w| w.map(|t| t * u_s / diameter)),
        time: flow_time * u_s / diameter,
        steps: flow_steps,
        wall_s: start.elapsed().as_secs_f64(),
        heat,
    })
}

/// What the heat phase of an array measured (module documentation).
#[derive(Clone, Debug, Serialize)]
pub struct ArrayHeat {
    /// Prandtl number ν/κ.
    pub pr: f64,
    /// Mean over the particles of Q / (π D k (T_m − T_s)), T_m the local mixing-cup
    /// temperature.
    pub nusselt: f64,
    /// Standard deviation of the particles' Nusselt numbers.
    pub nusselt_per_particle_sd: f64,
    /// Each particle's Nu.
    pub nusselt_per_particle: Vec<f64>,
    /// The mixing-cup value of the scaled temperature at the end: 1 up to the last step's
    /// change (the normalisation is applied after every step).
    pub bulk_temperature: f64,
    /// Fluid-phase volume mean of θ (the bulk is velocity-weighted; θ is lower in the
    /// slow regions near the particles).
    pub mean_temperature: f64,
    /// Decay rate of T_m − T_s along the flow, λ D: over one diameter the bulk excess
    /// falls by the factor e^{−λD}.
    pub bulk_decay_rate: f64,
    /// "steady" (the converged flow, frozen) or "snapshot" (an unsteady flow's last
    /// velocity, frozen).
    pub heat_velocity: &'static str,
    pub heat_steps: u64,
    pub heat_residual: f64,
    pub heat_steady: bool,
}

/// Steps of the heat phase between convergence checks, and its limit.
const HEAT_MAX_STEPS: u64 = 50_000;

/// Freeze the converged flow and advance the scaled temperature until the array's Nu
/// changes by less than 1e-5 over [`CHECK_INTERVAL`] steps at two checks in a row;
/// `perimeter_length` is π D (3-D) or π h (a 2-D disc of the grid's thickness).
fn converge_heat(
    fluid: &mut Fluid,
    pr: f64,
    diameter: f64,
    perimeter_length: f64,
    flow_steady: bool,
) -> Result<ArrayHeat> {
    use crate::temperature::{HeatFormulation, ThermalParams};
    let kappa = fluid.params().kinematic_viscosity() / pr;
    fluid.enable_temperature(ThermalParams {
        diffusivity: kappa,
        conductivity: 1.0,
        initial_temperature: 1.0,
        boundary: crate::bc::TemperatureConditions::following(fluid.boundary_conditions(), 1.0),
        formulation: HeatFormulation::ScaledPeriodic { axis: Axis::X },
    })?;
    fluid.set_velocity_frozen(true)?;
    // Q_i / (perimeter_length k (θ_m − θ_s)) with θ_m = 1, θ_s = 0 and k = 1; the particles cool the
    // fluid (θ > 0 = θ_s), so −Q.
    let nusselt_of = |f: &Fluid| -> Vec<f64> {
        f.immersed()
            .and_then(|ib| ib.heat_flows())
            .unwrap()
            .iter()
            .map(|q| -q / perimeter_length)
            .collect()
    };
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let first = fluid.steps();
    let (mut previous, mut previous_residual, mut residual) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut steady = false;
    while fluid.steps() - first < HEAT_MAX_STEPS {
        for _ in 0..CHECK_INTERVAL {
            fluid.step()?;
        }
        let nu = mean(&nusselt_of(fluid));
        residual = ((nu - previous) / nu).abs();
        previous = nu;
        if residual.max(previous_residual) < 1e-5 {
            steady = true;
            break;
        }
        previous_residual = residual;
    }
    let per_particle = nusselt_of(fluid);
    let nu = mean(&per_particle);
    let sd = (per_particle.iter().map(|v| (v - nu).powi(2)).sum::<f64>()
        / (per_particle.len().max(2) - 1) as f64)
        .sqrt();
    let (bulk, volume_mean, decay) = fluid.scaled_temperature_statistics().unwrap();
    Ok(ArrayHeat {
        pr,
        nusselt: nu,
        nusselt_per_particle_sd: if per_particle.len() > 1 { sd } else { 0.0 },
        nusselt_per_particle: per_particle.clone(),
        bulk_temperature: bulk,
        mean_temperature: volume_mean,
        bulk_decay_rate: decay * diameter,
        heat_velocity: if flow_steady { "steady" } else { "snapshot" },
        heat_steps: fluid.steps() - first,
        heat_residual: residual,
        heat_steady: steady,
    })
}

/// Flow times d/U_s an array at Re > 0 gets to reach a steady state before it counts as
/// unsteady and is averaged (the steady random arrays of the campaigns settle in 5–70).
const SETTLE_FLOW_TIMES: f64 = 100.0;
/// Relative 95 % half-width of the time-mean K that ends an unsteady run (well below the
/// 4–6 % scatter between packings that a random-array point averages over).
const UNSTEADY_CI95: f64 = 0.01;
/// Steps after which an array stops whether or not its loads have converged.
pub const MAX_STEPS: u64 = 100_000;
/// Steps between convergence checks.
const CHECK_INTERVAL: u64 = 100;

/// When an array's loads count as converged.
#[derive(Clone, Copy, Debug)]
struct Convergence {
    /// Relative change of K over [`CHECK_INTERVAL`] steps below which (at two checks in a
    /// row) the flow is steady.
    steady_tolerance: f64,
    /// Time (s) after which a flow that is not steady is averaged instead; `None`: wait for
    /// a steady state (Stokes flow has one).
    settle_time: Option<f64>,
    /// Relative 95 % half-width of the time-mean K that ends an unsteady run.
    ci95_target: f64,
    max_steps: u64,
}

/// The loads an array reports: the last step's when steady, time means over the second
/// half of the run when not.
struct ConvergedLoads {
    loads: Vec<BodyLoads>,
    /// Step-averaged dp/dx (Pa/m), time-averaged like the loads.
    mean_pressure_gradient: f64,
    steady: bool,
    k_ci95: f64,
    /// Averaging window (s from the start of the run).
    window: Option<[f64; 2]>,
    residual: f64,
    dt: f64,
}

/// Loads integrated over one interval of [`CHECK_INTERVAL`] steps, so that the averaging
/// window can start at any interval without a per-step record of every body.
struct IntervalIntegral {
    start: f64,
    loads: Vec<BodyLoads>,
    pressure_gradient: f64,
}

/// Step `fluid` until K (`k_of` the loads) is steady or, past the settle time, until its
/// time mean over the second half of the run is known to `ci95_target` (batch means in
/// eight equal batches, `diagnostics::batch_mean_ci95`, as the isolated bodies do), or
/// until `max_steps`.
fn run_to_converged_loads(
    fluid: &mut Fluid,
    convergence: Convergence,
    k_of: impl Fn(&[BodyLoads]) -> f64,
) -> Result<ConvergedLoads> {
    let t0 = fluid.time();
    let (mut times, mut k_samples) = (Vec::new(), Vec::new());
    let mut intervals: Vec<IntervalIntegral> = Vec::new();
    let (mut previous, mut previous_residual) = (f64::INFINITY, f64::INFINITY);
    let mut dt = 0.0;
    loop {
        let mut interval = IntervalIntegral {
            start: fluid.time() - t0,
            loads: vec![BodyLoads::default(); fluid.immersed().unwrap().loads().len()],
            pressure_gradient: 0.0,
        };
        for _ in 0..CHECK_INTERVAL {
            dt = fluid.step()?.dt;
            let loads = fluid.immersed().unwrap().loads();
            for (sum, l) in interval.loads.iter_mut().zip(loads) {
                for a in 0..3 {
                    sum.force[a] += l.force[a] * dt;
                    sum.torque[a] += l.torque[a] * dt;
                }
            }
            interval.pressure_gradient += fluid.mean_pressure_gradient().unwrap() * dt;
            times.push(fluid.time() - t0);
            k_samples.push(k_of(loads));
        }
        intervals.push(interval);
        let k = *k_samples.last().unwrap();
        let residual = ((k - previous) / k).abs();
        previous = k;
        let instantaneous = |steady| ConvergedLoads {
            loads: fluid.immersed().unwrap().loads().to_vec(),
            mean_pressure_gradient: fluid.mean_pressure_gradient().unwrap(),
            steady,
            k_ci95: 0.0,
            window: None,
            residual,
            dt,
        };
        // Two checks in a row: one small change can be an oscillation sampled twice at
        // the same phase.
        if residual.max(previous_residual) < convergence.steady_tolerance {
            return Ok(instantaneous(true));
        }
        previous_residual = residual;
        let elapsed = fluid.time() - t0;
        let out_of_steps = fluid.steps() >= convergence.max_steps;
        if !convergence.settle_time.is_some_and(|t| elapsed >= t) {
            if out_of_steps {
                return Ok(instantaneous(false));
            }
            continue;
        }
        // The second half of the run, from the first interval that starts in it.
        let first = intervals.partition_point(|i| i.start < 0.5 * elapsed);
        let window = [intervals[first].start, elapsed];
        let lo = times.partition_point(|&t| t <= window[0]);
        let edges: Vec<f64> = (0..=8)
            .map(|b| window[0] + (window[1] - window[0]) * b as f64 / 8.0)
            .collect();
        let (k_mean, ci95) =
            crate::diagnostics::batch_mean_ci95(&times[lo..], &k_samples[lo..], &edges);
        if ci95 <= convergence.ci95_target * k_mean.abs() || out_of_steps {
            let span = window[1] - window[0];
            let mut loads = vec![BodyLoads::default(); intervals[first].loads.len()];
            let mut pressure_gradient = 0.0;
            for interval in &intervals[first..] {
                for (mean, l) in loads.iter_mut().zip(&interval.loads) {
                    for a in 0..3 {
                        mean.force[a] += l.force[a] / span;
                        mean.torque[a] += l.torque[a] / span;
                    }
                }
                pressure_gradient += interval.pressure_gradient / span;
            }
            return Ok(ConvergedLoads {
                loads,
                mean_pressure_gradient: pressure_gradient,
                steady: false,
                k_ci95: ci95,
                window: Some(window),
                residual,
                dt,
            });
        }
    }
}

/// Each species' (equal diameters') mean load and drag-only F, smallest first: F_i =
/// (F_x,i − Vᵢ G)/(3πμ dᵢ U_s) with G the driving pressure gradient (van der Hoef et al.
/// 2005, eq. 4); `viscous_scale` = μ U_s.
fn species_forces(
    loads: &[BodyLoads],
    diameters: &[f64],
    sauter_mean: f64,
    driving_gradient: f64,
    viscous_scale: f64,
    h: f64,
) -> Vec<SpeciesForce> {
    let mut sizes: Vec<f64> = diameters.to_vec();
    sizes.sort_by(f64::total_cmp);
    sizes.dedup();
    let total_volume: f64 = diameters.iter().map(|d| d.powi(3)).sum();
    sizes
        .iter()
        .map(|&d| {
            let members: Vec<&crate::immersed::BodyLoads> = loads
                .iter()
                .zip(diameters)
                .filter(|(_, &di)| di == d)
                .map(|(l, _)| l)
                .collect();
            let count = members.len();
            let mut force = [0.0; 3];
            for l in &members {
                for a in 0..3 {
                    force[a] += l.force[a] / count as f64;
                }
            }
            let volume = PI * d.powi(3) / 6.0;
            SpeciesForce {
                count,
                diameter_ratio: d / sauter_mean,
                d_over_dx: d / h,
                volume_fraction: count as f64 * d.powi(3) / total_volume,
                force,
                f_drag: (force[0] - volume * driving_gradient) / (3.0 * PI * viscous_scale * d),
            }
        })
        .collect()
}

#[derive(Clone, Debug, Serialize)]
pub struct RotateReport {
    pub re_omega: f64,
    pub d_over_dx: f64,
    /// Box side in diameters.
    pub box_diameters: f64,
    /// Hydrodynamic torque on the sphere about the rotation axis (N m).
    pub torque: f64,
    /// 8πμa³Ω.
    pub torque_stokes: f64,
    /// |torque| / torque_stokes.
    pub ratio: f64,
    /// Whether the torque settled (1e-6 relative over 100 steps) before 100,000 steps.
    pub converged: bool,
    pub cells: usize,
    pub viscous_stepping: ViscousStepping,
    /// Last time step (s) and its Fourier number νΔt/h².
    pub dt: f64,
    pub fourier: f64,
    pub steps: u64,
    pub wall_s: f64,
}

/// Box side (diameters) of [`rotating_sphere`].
pub const ROTATING_SPHERE_BOX: f64 = 6.0;

/// A sphere rotating about z at Ω in a periodic box of 6 diameters, Re_ω = Ω d²/ν
/// (advection on for Re_ω > 0). The periodic images change the Stokes torque by
/// O((a/L)³) ≈ 0.1 %; at finite Re_ω the swirl and the secondary flow fill the box, and
/// [`rotating_sphere_with`] takes other box sizes to show by how much.
pub fn rotating_sphere(re_omega: f64, d_over_dx: f64) -> Result<RotateReport> {
    rotating_sphere_with(
        re_omega,
        d_over_dx,
        ROTATING_SPHERE_BOX,
        ViscousStepping::default(),
    )
}

/// The settings of [`rotating_sphere_with`] checked (campaigns check every point before
/// the first run): D/h, Re_ω within the grid's reach, a box of 3 ..= 30 diameters.
pub fn check_rotating_sphere(re_omega: f64, d_over_dx: f64, box_diameters: f64) -> Result<()> {
    check_d_over_dx(d_over_dx)?;
    check_re("re_omega", re_omega, d_over_dx, "D", false)?;
    if !(3.0..=30.0).contains(&box_diameters) {
        return Err(crate::error::invalid(
            "box",
            box_diameters,
            "3 ..= 30 diameters",
        ));
    }
    Ok(())
}

/// [`rotating_sphere`] in a box of `box_diameters` (3 ..= 30) with a choice of viscous
/// time stepping.
pub fn rotating_sphere_with(
    re_omega: f64,
    d_over_dx: f64,
    box_diameters: f64,
    stepping: ViscousStepping,
) -> Result<RotateReport> {
    let start = Instant::now();
    check_rotating_sphere(re_omega, d_over_dx, box_diameters)?;
    stepping.check()?;
    let n = (box_diameters * d_over_dx).round() as usize;
    let h = 1.0;
    let diameter = d_over_dx * h;
    let (rho, mu) = (1.0, 1.0);
    let omega = re_omega * mu / (rho * diameter * diameter);
    let grid = Grid::new([n; 3], h)?;
    let (diffusion, time_step) = stepping.scheme(0.5, mu / rho, h);
    let params = FluidParams {
        density: rho,
        viscosity: mu,
        advection: true,
        diffusion,
        time_step,
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid.clone(), BoundaryConditions::periodic(), params)?;
    let c = 0.5 * n as f64 * h + 0.137 * h;
    let body = Body::fixed(
        Shape::Sphere {
            radius: 0.5 * diameter,
        },
        [c, c, c],
    )
    .with_angular_velocity([0.0, 0.0, omega]);
    fluid.set_immersed(ImmersedBoundaries::new(
        &grid,
        vec![body],
        ForcingParams::default(),
    )?)?;
    let stokes = 8.0 * PI * mu * (0.5 * diameter).powi(3) * omega;
    let mut previous = f64::INFINITY;
    let mut last = crate::StepInfo::default();
    let mut converged = false;
    while !converged && fluid.steps() < 100_000 {
        for _ in 0..100 {
            last = fluid.step()?;
        }
        let t = fluid.immersed().unwrap().loads()[0].torque[2];
        converged = (t - previous).abs() < 1e-6 * t.abs();
        previous = t;
    }
    let torque = fluid.immersed().unwrap().loads()[0].torque[2];
    Ok(RotateReport {
        re_omega,
        d_over_dx,
        box_diameters,
        torque,
        torque_stokes: stokes,
        ratio: torque.abs() / stokes,
        converged,
        cells: grid.cells(),
        viscous_stepping: stepping,
        dt: last.dt,
        fourier: last.fourier,
        steps: fluid.steps(),
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// A sphere free to rotate (centre held) midway between the walls of a Couette flow.
#[derive(Clone, Debug, Serialize)]
pub struct FreeRotationReport {
    pub d_over_dx: f64,
    /// Wall gap and periodic period in diameters.
    pub box_diameters: f64,
    /// Body density over fluid density.
    pub density_ratio: f64,
    /// Shear Reynolds number Re_s = G a²/ν on the radius (0: Stokes flow, advection off).
    pub shear_reynolds: f64,
    /// Shear rate G = du/dy (1/s) and the sphere's final angular velocity (rad/s).
    pub shear_rate: f64,
    pub angular_velocity: [f64; 3],
    /// ω_z / (−G/2): 1 for a torque-free sphere in Stokes flow.
    pub omega_ratio: f64,
    /// Whether ω_z settled before the step limit.
    pub converged: bool,
    pub viscous_stepping: ViscousStepping,
    pub cells: usize,
    pub steps: u64,
    pub wall_s: f64,
}

/// A sphere of diameter 1 and density ratio `density_ratio`, free to rotate about its
/// held centre, in Couette flow u = G (y − y_c) between walls 6 D apart (periodic in x
/// and z, period 6 D), from rest in the linear profile until ω_z changes by less than
/// 1e-6 relative over 20 steps. A torque-free sphere in a linear Stokes shear
/// (`shear_reynolds` 0) spins at half the vorticity, ω_z = −G/2 (Jeffery 1922); walls and
/// images 3 D away change that by O((a/H)³) ≈ 0.1 %. At a shear Reynolds number
/// Re_s = G a²/ν > 0 (advection on; at most 10, where the steady flow is still laminar)
/// fluid inertia slows the spin: ω/G = −1/2 + 0.0540 Re_s^{3/2} to leading order
/// (Meibohm et al. 2016, Phys. Rev. Fluids 1:084203). Crank–Nicolson is refused there:
/// at Fourier 2 with advection it diverged (Re_s 0.3 and 1, D/h 6, after ~830 steps), a
/// fault not yet understood.
pub fn free_sphere_in_couette(
    d_over_dx: f64,
    density_ratio: f64,
    shear_reynolds: f64,
    stepping: ViscousStepping,
) -> Result<FreeRotationReport> {
    use crate::body::Motion;
    use crate::{Side, VelocityBc};
    let start = Instant::now();
    check_d_over_dx(d_over_dx)?;
    if !(0.0..=10.0).contains(&shear_reynolds) {
        return Err(invalid(
            "shear_reynolds",
            shear_reynolds,
            "0 ..= 10 (G a²/ν on the radius; 0 is Stokes flow)",
        ));
    }
    if shear_reynolds > 0.0 && stepping != ViscousStepping::Explicit {
        return Err(invalid(
            "viscous_stepping",
            format!("{stepping:?} at shear_reynolds {shear_reynolds}"),
            "explicit diffusion with advection (Crank–Nicolson diverged there)",
        ));
    }
    stepping.check()?;
    let box_diameters = 6.0;
    let n = (box_diameters * d_over_dx).round() as usize;
    let h = 1.0 / d_over_dx;
    let (height, wall_speed) = (n as f64 * h, 0.05);
    let shear_rate = 2.0 * wall_speed / height;
    let radius = 0.5;
    let nu = if shear_reynolds > 0.0 {
        shear_rate * radius * radius / shear_reynolds
    } else {
        1.0
    };
    let grid = Grid::new([n; 3], h)?;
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
    let (diffusion, time_step) = stepping.scheme(0.5, nu, h);
    let params = FluidParams {
        density: 1.0,
        viscosity: nu,
        advection: shear_reynolds > 0.0,
        diffusion,
        time_step,
        ..Default::default()
    };
    let mut fluid = Fluid::new(grid.clone(), bcs, params)?;
    // Off the grid's symmetry planes in x and z; midway between the walls in y.
    let centre = [
        0.5 * height + 0.137 * h,
        0.5 * height,
        0.5 * height + 0.053 * h,
    ];
    let sphere = Body::fixed(Shape::Sphere { radius }, centre)
        .with_motion(Motion::free_rotation(density_ratio));
    fluid.set_immersed(ImmersedBoundaries::new(
        &grid,
        vec![sphere],
        ForcingParams::default(),
    )?)?;
    fluid.set_velocity(|a, x| {
        if a == Axis::X {
            shear_rate * (x[1] - centre[1])
        } else {
            0.0
        }
    });
    let spin = |f: &Fluid| f.immersed().expect("set above").bodies()[0].angular_velocity;
    let mut previous = f64::INFINITY;
    let mut converged = false;
    while !converged && fluid.steps() < MAX_STEPS {
        for _ in 0..20 {
            fluid.step()?;
        }
        let w = spin(&fluid)[2];
        converged = (w - previous).abs() < 1e-6 * w.abs();
        previous = w;
    }
    let angular_velocity = spin(&fluid);
    Ok(FreeRotationReport {
        d_over_dx,
        box_diameters,
        density_ratio,
        shear_reynolds,
        shear_rate,
        angular_velocity,
        omega_ratio: angular_velocity[2] / (-0.5 * shear_rate),
        converged,
        viscous_stepping: stepping,
        cells: grid.cells(),
        steps: fluid.steps(),
        wall_s: start.elapsed().as_secs_f64(),
    })
}
