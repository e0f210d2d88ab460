//! Bodies in a flow: fixed arrays (`array`), the rotating sphere (`rotate`), isolated
//! bodies in a stream (`sphere`, `cylinder`) and scene files (`run`).

use super::DiffusionArg;
use super::{emit, CliResult};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;

#[derive(Subcommand)]
pub enum BodyCommand {
    /// Fixed periodic array driven at the superficial velocity U_s (Re = ρ d U_s/μ; 0 = Stokes).
    Array {
        #[arg(long, value_enum, required_unless_present = "positions")]
        lattice: Option<LatticeArg>,
        /// Solid fraction (honoured exactly; the diameter is adjusted to whole cells).
        #[arg(long)]
        phi: f64,
        #[arg(long, default_value_t = 0.0)]
        re: f64,
        /// Cells per diameter (target).
        #[arg(long, default_value_t = 16.0)]
        d_over_dx: f64,
        /// Random arrays: packing seed (default 1).
        #[arg(long)]
        seed: Option<u64>,
        /// Random arrays: number of particles (default 30).
        #[arg(long)]
        particles: Option<usize>,
        /// Random arrays: minimum surface gap between spheres, in diameters (of the small
        /// spheres in a bidisperse bed; default: two cells at their D/h, at most half the
        /// largest gap the packing allows at --phi).
        #[arg(long)]
        gap: Option<f64>,
        #[command(flatten)]
        sizes: MixtureArgs,
        /// Sphere centres from a CSV `x,y,z,radius` (header line; e.g. a dem packing),
        /// instead of --lattice; the periodic cube is the one the spheres fill at --phi.
        #[arg(long, conflicts_with_all = ["lattice", "seed", "particles", "gap", "size_ratio", "small_fraction"])]
        positions: Option<std::path::PathBuf>,
        /// Crank–Nicolson diffusion at this Fourier number νΔt/h² (default: explicit
        /// diffusion at its stability limit); far fewer steps where viscosity sets Δt.
        #[arg(long)]
        fourier: Option<f64>,
        /// Prandtl number (Re > 0): after the flow converges, the scaled temperature of
        /// Tenneti/Sun et al. in the frozen flow gives Nu = Q/(π D k (T_m − T_s)), T_m the
        /// mixing-cup bulk temperature.
        #[arg(long)]
        pr: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// A sphere rotating in a periodic box (6 diameters): torque vs 8πμa³Ω, and at finite
    /// Re_ω against Dennis–Singh–Ingham and Loth (`catalogue_ratio`).
    Rotate {
        /// Re_ω = |Ω| d²/ν (on the diameter).
        #[arg(long)]
        re_omega: f64,
        #[arg(long, default_value_t = 16.0)]
        d_over_dx: f64,
        /// Side of the periodic box in diameters (3 ..= 30).
        #[arg(long = "box", default_value_t = ibm::arrays::ROTATING_SPHERE_BOX)]
        box_diameters: f64,
        /// Crank–Nicolson diffusion at this Fourier number νΔt/h² (default: explicit
        /// diffusion at its stability limit); far fewer steps where viscosity sets Δt.
        #[arg(long)]
        fourier: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// An isolated sphere in a uniform stream (inflow, convective outflow, free-slip sides):
    /// C_d, lift, wake length, Strouhal number.
    Sphere(IsolatedArgs),
    /// A 2-D circular cylinder in a uniform stream, per unit length (`--domain LX,LY`).
    Cylinder(IsolatedArgs),
    /// Run a scene file (TOML; schema in the `ibm::scene` docs): loads.csv, VTK snapshots
    /// and checkpoints in its output directory.
    Run {
        scene: std::path::PathBuf,
        /// Continue from this checkpoint (written by an earlier run of the same scene).
        #[arg(long)]
        restart: Option<std::path::PathBuf>,
        #[arg(long)]
        json: bool,
    },
}

/// Options shared by `sphere` and `cylinder`. Lengths in diameters, times in D/U.
#[derive(clap::Args)]
pub struct IsolatedArgs {
    /// Re = U d / ν.
    #[arg(long)]
    re: f64,
    /// Cells per diameter.
    #[arg(long, default_value_t = 16.0)]
    d_over_dx: f64,
    /// Domain extents in diameters, LX,LY[,LZ] (default sphere 30,20,20 stretched or
    /// 15,10,10 uniform; cylinder 120,80).
    #[arg(long, value_delimiter = ',')]
    domain: Option<Vec<f64>>,
    /// Inflow face to body centre, in diameters (default sphere 10 stretched or 5 uniform,
    /// at most a third of LX; cylinder 40).
    #[arg(long)]
    upstream: Option<f64>,
    #[arg(long, value_enum, default_value_t = LateralArg::FreeSlip)]
    lateral: LateralArg,
    #[arg(long, value_enum, default_value_t = DiffusionArg::Explicit)]
    diffusion: DiffusionArg,
    /// Longest simulated time (D/U) before the run is declared unsteady.
    #[arg(long)]
    max_time: Option<f64>,
    /// CFL number of the adaptive time step (default 0.8 stretched, 0.5 uniform).
    #[arg(long)]
    cfl: Option<f64>,
    /// Steady when C_d and the lift change by less than this fraction of C_d per D/U.
    #[arg(long, default_value_t = 1e-4)]
    steady_tolerance: f64,
    /// Prandtl number: the body's surface is held at T_s, the inflow at T_in, and the run
    /// reports Nu = Q/(π D k (T_s − T_in)). With --re 0: pure conduction in a cube of side
    /// --domain LX (default 6 D) held at T_in, Nu against the exact value in that box.
    #[arg(long)]
    pr: Option<f64>,
    /// Linear shear of the oncoming stream, A = G D / U (|A| <= 1; Kurose & Komori's α is
    /// A/2): u = U + G (y − y_c), the y faces walls moving with it. Adds `cl_shear` (lift
    /// along +y times sign A, towards the faster side) and `torque_coefficient`.
    #[arg(long, allow_hyphen_values = true)]
    shear: Option<f64>,
    /// Spin about +z, W = Ω D / (2U) (|W| <= 5), in the uniform stream. Adds `cl_spin`
    /// (lift along the Magnus direction Ω × (u_p − u_f), −y for W > 0) and
    /// `torque_coefficient` (T_z / (½ρU²πR³)).
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["free_rotation", "shear"])]
    spin: Option<f64>,
    /// With --shear: the centre held, the spin free (torque-free); adds `omega_z` (U/D)
    /// and `omega_ratio` = ω_z / (−G/2).
    #[arg(long, requires = "shear")]
    free_rotation: bool,
    /// Cells: `stretched` (a uniform core of D/h cells around the body, geometric growth
    /// out to the faces; the default for a plain stream) or `uniform` (D/h everywhere; the
    /// default with --pr, which needs it, with --lateral periodic, --shear or --spin).
    #[arg(long, value_enum)]
    grid: Option<GridArg>,
    /// With --grid stretched: the uniform core, UP,DOWN,HALF diameters upstream of,
    /// downstream of and to each side of the centre (default 1,2.5,1).
    #[arg(long, value_delimiter = ',')]
    core: Option<Vec<f64>>,
    /// With --grid stretched: the largest ratio of neighbouring cell widths (default 1.1).
    #[arg(long)]
    growth: Option<f64>,
    /// Grid sequencing: first run at this coarser D/h to steady, then start the
    /// --d-over-dx run from its flow (not with --pr); 0 turns it off. Default: D/h / 2 on
    /// a stretched grid with D/h >= 12 for a plain stream whose wake is steady (sphere
    /// Re <= 200, below the first bifurcation at 210, Johnson & Patel 1999; cylinder
    /// Re <= 45, below shedding at 47, Williamson 1996), otherwise off.
    #[arg(long)]
    coarse_d_over_dx: Option<f64>,
    #[arg(long)]
    json: bool,
}

/// The isolated-body grid.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum GridArg {
    Uniform,
    Stretched,
}

#[derive(Clone, Copy, ValueEnum)]
enum LateralArg {
    FreeSlip,
    Periodic,
}

impl IsolatedArgs {
    fn setup(&self, body: ibm::isolated::BodyKind) -> Result<ibm::isolated::IsolatedSetup, String> {
        use ibm::isolated::{BodyKind, IsolatedSetup, Lateral};
        // Heat needs the uniform grid; the lift and torque set-ups keep the one their
        // README numbers were measured on.
        let plain = self.pr.is_none()
            && self.shear.is_none()
            && self.spin.is_none()
            && matches!(self.lateral, LateralArg::FreeSlip);
        let grid = self.grid.unwrap_or(if plain {
            GridArg::Stretched
        } else {
            GridArg::Uniform
        });
        let mut s = match grid {
            GridArg::Stretched => IsolatedSetup::stretched(body, self.re, self.d_over_dx),
            GridArg::Uniform => IsolatedSetup::new(body, self.re, self.d_over_dx),
        };
        if let Some(d) = &self.domain {
            let wanted = if body == BodyKind::Sphere { 3 } else { 2 };
            if d.len() != wanted {
                return Err(format!(
                    "--domain {d:?}: give {wanted} extents in diameters (LX,LY{})",
                    if wanted == 3 { ",LZ" } else { "" }
                ));
            }
            let mut domain = s.domain;
            domain[..wanted].copy_from_slice(d);
            s.set_domain(domain);
        }
        if let Some(u) = self.upstream {
            s.upstream = u;
        }
        if let Some(t) = self.max_time {
            s.max_time = t;
            s.min_time = s.min_time.min(0.5 * t);
        }
        s.steady_tolerance = self.steady_tolerance;
        if let Some(cfl) = self.cfl {
            s.cfl = cfl;
        }
        s.lateral = match self.lateral {
            LateralArg::FreeSlip => Lateral::FreeSlip,
            LateralArg::Periodic => Lateral::Periodic,
        };
        s.diffusion = self.diffusion.scheme();
        s.prandtl = self.pr;
        s.shear = self.shear;
        s.spin = self.spin;
        s.free_rotation = self.free_rotation;
        if grid == GridArg::Stretched {
            let mut st = s.stretching.unwrap_or_default();
            if let Some(core) = &self.core {
                st.core = core.as_slice().try_into().map_err(|_| {
                    format!("--core {core:?}: give UP,DOWN,HALF in diameters (three numbers)")
                })?;
            }
            if let Some(g) = self.growth {
                st.growth = g;
            }
            s.stretching = Some(st);
        } else if self.core.is_some() || self.growth.is_some() {
            return Err("--core and --growth shape a stretched grid: add --grid stretched".into());
        }
        s.coarse_d_over_dx = match self.coarse_d_over_dx {
            Some(d) if d == 0.0 => None,
            Some(d) => Some(d),
            None => automatic_sequencing(&s),
        };
        Ok(s)
    }
}

/// The default coarse stage (see `--coarse-d-over-dx`): half the resolution, when the
/// run is stretched, fine, a plain stream, steady by the wake's first instability, and the
/// coarse set-up valid (its resolution rules).
fn automatic_sequencing(s: &ibm::isolated::IsolatedSetup) -> Option<f64> {
    use ibm::isolated::BodyKind;
    let steady_limit = match s.body {
        BodyKind::Sphere => 200.0,
        BodyKind::Cylinder => 45.0,
    };
    let plain = s.shear.is_none() && s.spin.is_none() && !s.free_rotation && s.prandtl.is_none();
    if s.stretching.is_none() || s.d_over_dx < 12.0 || !plain || s.re > steady_limit {
        return None;
    }
    let mut coarse = s.clone();
    coarse.d_over_dx = 0.5 * s.d_over_dx;
    coarse.validate().ok().map(|_| coarse.d_over_dx)
}

/// Run an isolated body, reporting progress every 5 D/U on stderr.
fn run_isolated(
    args: &IsolatedArgs,
    body: ibm::isolated::BodyKind,
) -> Result<(), Box<dyn std::error::Error>> {
    if let (0.0, Some(pr)) = (args.re, args.pr) {
        if body != ibm::isolated::BodyKind::Sphere {
            return Err("--re 0 --pr: pure conduction is implemented for the sphere only".into());
        }
        let box_size = args.domain.as_ref().map_or(6.0, |d| d[0]);
        return super::heat::conduction_sphere(args.d_over_dx, box_size, pr, args.json);
    }
    let mut run = ibm::isolated::IsolatedBody::new(args.setup(body)?)?;
    let (mut next, mut last) = (5.0, 0.0);
    let r = run.run(|t, cd| {
        // Time restarts with the fine stage of a grid-sequenced run.
        if t < last {
            eprintln!("fine grid (D/h {}):", args.d_over_dx);
            next = 5.0;
        }
        last = t;
        if t >= next {
            eprintln!("t = {t:.1} D/U, C_d = {cd:.5}");
            next += 5.0;
        }
    })?;
    emit(args.json, &r, |r| {
        format!(
            "{:?} Re = {}, D/h = {}, domain {:?} D (blockage {:.2} %): C_d = {:.4} ± {:.4}, C_l = {:.4}, St = {}, wake {:.3} D, {} ({} steps, t = {:.1} D/U, {} cells, {:.1} s)",
            r.setup.body, r.setup.re, r.setup.d_over_dx, r.setup.domain, 100.0 * r.blockage, r.cd, r.cd_ci95, r.cl,
            r.st.map_or("-".into(), |s| format!("{s:.4}")), r.wake_length,
            if r.steady { "steady" } else { "unsteady" }, r.steps, r.time, r.cells, r.wall_s
        ) + &[("C_L,shear", r.cl_shear), ("C_L,spin", r.cl_spin), ("C_T", r.torque_coefficient), ("ω_z/(−G/2)", r.omega_ratio)]
            .iter()
            .filter_map(|(name, v)| v.map(|v| format!("; {name} = {v:.5}")))
            .collect::<String>()
            + &r.nusselt.map_or(String::new(), |nu| {
            format!("; Pr = {}, Pe = {:.1}: Nu = {nu:.4} ± {:.4} (T_ref inflow)", r.setup.prandtl.unwrap_or(0.0), r.pe.unwrap_or(0.0), r.nusselt_ci95.unwrap_or(0.0))
        })
    })?;
    Ok(())
}

/// `ibmdem rotate --json`: the run and T/T_Stokes of every catalogue torque law for a
/// sphere rotating in still fluid (by name).
#[derive(Serialize)]
struct RotateOutput {
    #[serde(flatten)]
    report: ibm::arrays::RotateReport,
    catalogue_ratio: std::collections::BTreeMap<&'static str, f64>,
}

/// T/T_Stokes of the still-fluid torque laws (not the shear one) at Re_ω.
pub fn torque_laws(
    re_omega: f64,
) -> Result<std::collections::BTreeMap<&'static str, f64>, closures::Error> {
    closures::campaign::lift::TORQUE_LAWS
        .into_iter()
        .map(|law| {
            let m = law.model();
            Ok((m.info.name, m.evaluate(re_omega)?.t_ratio))
        })
        .collect()
}

#[derive(Clone, Copy, ValueEnum)]
pub enum LatticeArg {
    Sc,
    Bcc,
    Fcc,
    /// 2-D square array of cylinders.
    Square,
    /// Random periodic packing (dem).
    Random,
    /// Random periodic packing of two sphere sizes (--size-ratio, --small-fraction).
    Bidisperse,
}

/// `ibmdem array --json`: the report, and for unequal spheres each polydisperse law's
/// drag-only F per species (`closures::correlations::polydisperse`; `null` otherwise).
#[derive(Serialize)]
struct ArrayOutput {
    #[serde(flatten)]
    report: ibm::arrays::PeriodicArrayReport,
    polydisperse_laws: Option<Vec<closures::correlations::polydisperse::SpeciesPrediction>>,
}

/// The two sizes of `--lattice bidisperse` (`array` and `calibrate arrays`).
#[derive(Args, Clone, Copy)]
pub struct MixtureArgs {
    /// Bidisperse arrays: large over small diameter, 1 < R <= 3 (--d-over-dx and --re then
    /// refer to the Sauter mean diameter).
    #[arg(long)]
    size_ratio: Option<f64>,
    /// Bidisperse arrays: the small spheres' share of the solid volume, 0 < X < 1.
    #[arg(long)]
    small_fraction: Option<f64>,
}

/// Both sizes for a bidisperse lattice, neither for any other.
pub fn binary_mixture(
    bidisperse: bool,
    MixtureArgs {
        size_ratio,
        small_fraction,
    }: MixtureArgs,
) -> Result<Option<ibm::arrays::BinaryMixture>, String> {
    match (bidisperse, size_ratio, small_fraction) {
        (true, Some(size_ratio), Some(small_fraction)) => Ok(Some(ibm::arrays::BinaryMixture {
            size_ratio,
            small_fraction,
        })),
        (true, _, _) => Err("--lattice bidisperse needs --size-ratio R (1 < R <= 3) and --small-fraction X (0 < X < 1)".into()),
        (false, None, None) => Ok(None),
        (false, _, _) => Err("--size-ratio and --small-fraction apply to --lattice bidisperse only".into()),
    }
}

pub fn run(command: BodyCommand) -> CliResult {
    match command {
        BodyCommand::Array {
            lattice,
            phi,
            re,
            d_over_dx,
            seed,
            particles,
            gap,
            sizes,
            positions,
            fourier,
            pr,
            json,
        } => {
            use ibm::arrays::Lattice;
            let bidisperse = matches!(lattice, Some(LatticeArg::Bidisperse));
            let mixture = binary_mixture(bidisperse, sizes)?;
            let lattice = match (positions, lattice) {
                (Some(path), _) => ibm::arrays::read_positions(&path)?,
                (None, Some(LatticeArg::Random | LatticeArg::Bidisperse)) => Lattice::Random {
                    particles: particles.unwrap_or(if bidisperse { 60 } else { 30 }),
                    seed: seed.unwrap_or(1),
                    min_gap: gap,
                    mixture,
                },
                (None, Some(ordered)) => {
                    if seed.is_some() || particles.is_some() || gap.is_some() {
                        return Err("--seed, --particles and --gap apply to --lattice random and bidisperse only (an ordered lattice has one unit cell)".into());
                    }
                    match ordered {
                        LatticeArg::Sc => Lattice::SimpleCubic,
                        LatticeArg::Bcc => Lattice::BodyCentredCubic,
                        LatticeArg::Fcc => Lattice::FaceCentredCubic,
                        LatticeArg::Square => Lattice::Square,
                        LatticeArg::Random | LatticeArg::Bidisperse => {
                            unreachable!("matched above")
                        }
                    }
                }
                (None, None) => unreachable!("clap requires --lattice or --positions"),
            };
            let report = ibm::arrays::periodic_array_heat(
                lattice,
                phi,
                re,
                d_over_dx,
                viscous_stepping(fourier),
                pr,
            )?;
            let polydisperse_laws = report
                .force_per_species
                .as_deref()
                .map(|species| {
                    closures::correlations::polydisperse::for_species(
                        report.phi, report.re, species,
                    )
                })
                .transpose()?;
            let out = ArrayOutput {
                report,
                polydisperse_laws,
            };
            emit(json, &out, |o| {
                let r = &o.report;
                let mut text = format!(
                    "{} array, phi = {:.4}, Re = {}, D/h = {:.2}, {} particles (min gap {:.3} d = {:.2} cells): K = {:.4}, F_drag = {:.4}, dp/dx = {:.4e}, slip {:.2e}, {} steps, {:.1} s",
                    r.lattice, r.phi, r.re, r.d_over_dx, r.n_particles, r.min_gap, r.min_gap_cells, r.k_total, r.f_drag, r.mean_pressure_gradient, r.marker_slip_max, r.steps, r.wall_s
                );
                if let (false, Some([start, end])) = (r.steady, r.averaging_window) {
                    text += &format!(
                        "\n  unsteady: time means over t = {start:.1}..{end:.1} d/U_s, K 95 % interval ± {:.3}",
                        r.k_total_ci95
                    );
                }
                if let Some(heat) = &r.heat {
                    text += &format!(
                        "\n  heat, Pr = {}: Nu = {:.4} (particles' sd {:.4}) against the mixing-cup temperature, bulk decay λD = {:.4}, {} steps ({} flow frozen)",
                        heat.pr, heat.nusselt, heat.nusselt_per_particle_sd, heat.bulk_decay_rate, heat.heat_steps, heat.heat_velocity
                    );
                }
                for (i, s) in r.force_per_species.iter().flatten().enumerate() {
                    text += &format!(
                        "\n  species d/<d> = {:.3} ({} spheres, {:.3} of the solids, D/h {:.2}): F = {:.4}",
                        s.diameter_ratio, s.count, s.volume_fraction, s.d_over_dx, s.f_drag
                    );
                    for law in o.polydisperse_laws.iter().flatten() {
                        text += &format!(", {} {:.4}", law.law, law.f_drag[i]);
                    }
                }
                text
            })?;
        }
        BodyCommand::Rotate {
            re_omega,
            d_over_dx,
            box_diameters,
            fourier,
            json,
        } => {
            let r = ibm::arrays::rotating_sphere_with(
                re_omega,
                d_over_dx,
                box_diameters,
                viscous_stepping(fourier),
            )?;
            let out = RotateOutput {
                catalogue_ratio: torque_laws(re_omega)?,
                report: r,
            };
            emit(json, &out, |o| {
                let r = &o.report;
                format!(
                    "rotating sphere Re_omega = {}, D/h = {}, box {} D: T/T_Stokes = {:.4}{} ({} steps, {:.1} s); ",
                    r.re_omega, r.d_over_dx, r.box_diameters, r.ratio,
                    if r.converged { "" } else { " (not converged)" }, r.steps, r.wall_s
                ) + &o
                    .catalogue_ratio
                    .iter()
                    .map(|(name, t)| format!("{name} {t:.4}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })?;
        }
        BodyCommand::Sphere(args) => run_isolated(&args, ibm::isolated::BodyKind::Sphere)?,
        BodyCommand::Cylinder(args) => run_isolated(&args, ibm::isolated::BodyKind::Cylinder)?,
        BodyCommand::Run {
            scene,
            restart,
            json,
        } => {
            let scene = ibm::scene::Scene::read(&scene)?;
            let mut next = 0;
            let r = scene.run(restart.as_deref(), |step, time| {
                if step >= next {
                    eprintln!("step {step}, t = {time:.4e} s");
                    next = step + 100;
                }
            })?;
            emit(json, &r, |r| {
                format!(
                    "{} steps to t = {:.4e} s, {:?} cells, {} bodies, {} VTK files, checkpoint {} ({:.1} s)",
                    r.steps, r.time, r.cells, r.bodies, r.vtk_files, r.checkpoint.display(), r.wall_s
                )
            })?;
        }
    }
    Ok(())
}

/// `--fourier F`: Crank–Nicolson at νΔt/h² = F; none: explicit diffusion.
fn viscous_stepping(fourier: Option<f64>) -> ibm::arrays::ViscousStepping {
    fourier.map_or(ibm::arrays::ViscousStepping::Explicit, |fourier| {
        ibm::arrays::ViscousStepping::CrankNicolson { fourier }
    })
}
