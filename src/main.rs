//! `ibmdem`: command-line entry point. Every subcommand prints a human summary, or one
//! JSON object on stdout with `--json`; progress goes to stderr.

use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use ibm::Diffusion;
use ibmdem::cases;
use serde::Serialize;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "ibmdem",
    version,
    about = "Particle-resolved flow solver for calibrating CFD-DEM closures"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Options shared by `sphere` and `cylinder`. Lengths in diameters, times in D/U.
#[derive(clap::Args)]
struct IsolatedArgs {
    /// Re = U d / ν.
    #[arg(long)]
    re: f64,
    /// Cells per diameter.
    #[arg(long, default_value_t = 16.0)]
    d_over_dx: f64,
    /// Domain extents in diameters, LX,LY[,LZ] (default sphere 15,10,10; cylinder 120,80).
    #[arg(long, value_delimiter = ',')]
    domain: Option<Vec<f64>>,
    /// Inflow face to body centre, in diameters (default sphere 5, cylinder 40).
    #[arg(long)]
    upstream: Option<f64>,
    #[arg(long, value_enum, default_value_t = LateralArg::FreeSlip)]
    lateral: LateralArg,
    #[arg(long, value_enum, default_value_t = DiffusionArg::Explicit)]
    diffusion: DiffusionArg,
    /// Longest simulated time (D/U) before the run is declared unsteady.
    #[arg(long)]
    max_time: Option<f64>,
    /// Steady when C_d and the lift change by less than this fraction of C_d per D/U.
    #[arg(long, default_value_t = 1e-4)]
    steady_tolerance: f64,
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum CalibrateCommand {
    /// Isolated-sphere C_d over Re vs Stokes, Schiller–Naumann, Clift–Grace–Weber,
    /// Haider–Levenspiel and Fornberg: results.csv/json, drag_curve.svg, report.md in --out.
    DragCurve {
        /// Reynolds numbers (default 10,20,50,100,200,300; --quick: 20,100,200).
        #[arg(long, value_delimiter = ',')]
        re: Option<Vec<f64>>,
        /// Cells per diameter (default 16; --quick: 10).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Coarse grid, compact 12 x 8 x 8 D domain, three Re: minutes on two cores.
        #[arg(long)]
        quick: bool,
        /// Domain LX,LY,LZ in diameters (default 15,10,10; --quick 12,8,8).
        #[arg(long, value_delimiter = ',')]
        domain: Option<Vec<f64>>,
        /// Per point, the coarsest D/h (8 ... 32) whose estimated C_d error is below E,
        /// from pilot runs at D/h 6 and 8 and the order measured for arrays (replaces --d-over-dx).
        #[arg(long)]
        target_error: Option<f64>,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Periodic fixed-array sweep over phi and Re: drag in both conventions, compared with
    /// the dense laws (random) or Zick & Homsy (SC, Stokes); Tenneti-form fit for random.
    Arrays {
        #[arg(long, value_enum)]
        lattice: CampaignLattice,
        #[arg(long, value_delimiter = ',', required = true)]
        phi: Vec<f64>,
        #[arg(long, value_delimiter = ',', required = true)]
        re: Vec<f64>,
        #[arg(long, default_value_t = 16.0)]
        d_over_dx: f64,
        /// Random arrays: packings per point (default 3).
        #[arg(long)]
        realisations: Option<usize>,
        /// Random arrays: spheres per packing (>= 30, default 30).
        #[arg(long)]
        particles: Option<usize>,
        /// Random arrays: minimum surface gap in diameters (default per φ as for `array`).
        #[arg(long)]
        gap: Option<f64>,
        #[command(flatten)]
        sizes: MixtureArgs,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum CampaignLattice {
    Sc,
    Fcc,
    Random,
    /// Random packings of two sphere sizes (--size-ratio, --small-fraction).
    Bidisperse,
}

#[derive(Clone, Copy, ValueEnum)]
enum LateralArg {
    FreeSlip,
    Periodic,
}

impl IsolatedArgs {
    fn setup(&self, body: ibm::isolated::BodyKind) -> Result<ibm::isolated::IsolatedSetup, String> {
        use ibm::isolated::{BodyKind, IsolatedSetup, Lateral};
        let mut s = IsolatedSetup::new(body, self.re, self.d_over_dx);
        if let Some(d) = &self.domain {
            let wanted = if body == BodyKind::Sphere { 3 } else { 2 };
            if d.len() != wanted {
                return Err(format!(
                    "--domain {d:?}: give {wanted} extents in diameters (LX,LY{})",
                    if wanted == 3 { ",LZ" } else { "" }
                ));
            }
            s.domain[..wanted].copy_from_slice(d);
            s.upstream = s.upstream.min(d[0] / 3.0);
        }
        if let Some(u) = self.upstream {
            s.upstream = u;
        }
        if let Some(t) = self.max_time {
            s.max_time = t;
            s.min_time = s.min_time.min(0.5 * t);
        }
        s.steady_tolerance = self.steady_tolerance;
        s.lateral = match self.lateral {
            LateralArg::FreeSlip => Lateral::FreeSlip,
            LateralArg::Periodic => Lateral::Periodic,
        };
        s.diffusion = match self.diffusion {
            DiffusionArg::Explicit => Diffusion::Explicit,
            DiffusionArg::CrankNicolson => Diffusion::CrankNicolson,
        };
        Ok(s)
    }
}

/// Run an isolated body, reporting progress every 5 D/U on stderr.
fn run_isolated(
    args: &IsolatedArgs,
    body: ibm::isolated::BodyKind,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut run = ibm::isolated::IsolatedBody::new(args.setup(body)?)?;
    let mut next = 5.0;
    let r = run.run(|t, cd| {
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
        )
    })?;
    Ok(())
}

#[derive(Subcommand)]
enum Command {
    /// 2-D Taylor–Green vortex: L2 velocity error at t = 1 and the observed spatial order.
    TaylorGreen {
        /// Grid sizes, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "16,32,64")]
        n: Vec<usize>,
        #[arg(long)]
        json: bool,
    },
    /// Lid-driven cavity to steady state; compares with Ghia et al. (1982) at Re = 100.
    Cavity {
        #[arg(long, default_value_t = 100.0)]
        re: f64,
        #[arg(long, default_value_t = 64)]
        n: usize,
        /// How diffusion is advanced.
        #[arg(long, value_enum, default_value_t = DiffusionArg::CrankNicolson)]
        diffusion: DiffusionArg,
        #[arg(long)]
        json: bool,
    },
    /// Time full RK3 steps of an n³ periodic Taylor–Green box.
    BenchStep {
        #[arg(long, default_value_t = 64)]
        n: usize,
        #[arg(long, default_value_t = 10)]
        steps: usize,
        /// Crank–Nicolson diffusion (three Helmholtz solves per stage).
        #[arg(long)]
        implicit: bool,
        #[arg(long)]
        json: bool,
    },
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
        #[arg(long)]
        json: bool,
    },
    /// A sphere rotating in a periodic box (6 diameters): torque vs 8πμa³Ω.
    Rotate {
        /// Re_ω = |Ω| d²/ν.
        #[arg(long)]
        re_omega: f64,
        #[arg(long, default_value_t = 16.0)]
        d_over_dx: f64,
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
    /// Calibration campaigns: resolved runs compared with (and fitted to) correlations.
    Calibrate {
        #[command(subcommand)]
        command: CalibrateCommand,
    },
    /// Literature closure laws: list, evaluate drag, Nusselt, lift and torque.
    Closure {
        #[command(subcommand)]
        command: ClosureCommand,
    },
    /// Discrete elements: a single impact, or the settling benchmark.
    Dem {
        #[command(subcommand)]
        command: DemCommand,
    },
    /// The validation suite: every case of a tier, a table of value, reference (with its
    /// source), error, criterion, resolution, cells, wall time and pass/fail. The quick
    /// tier is what `cargo test` runs; the full tier reproduces every accuracy figure of
    /// the README (hours) and resumes from --out.
    Validate {
        #[arg(long, value_enum, default_value_t = ibmdem::validation::Tier::Quick)]
        tier: ibmdem::validation::Tier,
        /// Run only this case (any tier); `--list` shows them.
        #[arg(long)]
        only: Option<String>,
        /// Print the cases and exit.
        #[arg(long)]
        list: bool,
        /// Where results.json/csv/md go and where a rerun resumes from.
        #[arg(long, default_value = "out/validation")]
        out: std::path::PathBuf,
        /// Recompute the selected cases even if --out has them.
        #[arg(long)]
        rerun: bool,
        #[arg(long)]
        json: bool,
    },
    /// Time the spectral pressure solver on an n³ grid.
    BenchPoisson {
        #[arg(long, default_value_t = 64)]
        n: usize,
        #[arg(long, value_enum, default_value_t = PoissonBc::Periodic)]
        bc: PoissonBc,
        #[arg(long, default_value_t = 20)]
        solves: usize,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum ClosureCommand {
    /// Every model with its kind, citation, validity range and convention.
    List {
        #[arg(long)]
        json: bool,
    },
    /// Drag: Re = ρ d U_s/μ (superficial slip; the plain Re for a single particle).
    /// Output f_drag = drag-only force/(3πμ d U_s), f_total = f_drag/ε, cd where defined.
    Drag {
        /// stokes, oseen, schiller-naumann, clift-grace-weber, clift-gauvin, haider-levenspiel,
        /// morsi-alexander, beetstra, tenneti, tang, hill-koch-ladd, wen-yu, gidaspow,
        /// gidaspow-blend, ergun, di-felice, rong, syamlal-obrien
        #[arg(long)]
        model: String,
        #[arg(long)]
        re: f64,
        /// Solid fraction φ (0 for single-particle laws).
        #[arg(long, default_value_t = 0.0)]
        phi: f64,
        #[arg(long)]
        json: bool,
    },
    /// Fluid–particle heat transfer Nu = h d/k_f (Re on the superficial slip for beds).
    Nusselt {
        /// ranz-marshall, whitaker, gunn, wakao-kaguei, tavassoli
        #[arg(long)]
        model: String,
        #[arg(long)]
        re: f64,
        /// Prandtl number of the fluid.
        #[arg(long)]
        pr: f64,
        #[arg(long, default_value_t = 0.0)]
        phi: f64,
        #[arg(long)]
        json: bool,
    },
    /// Lift on a sphere, slip perpendicular to shear/spin. Output f_lift = F_L/(3πμ d|u_rel|)
    /// and c_l = F_L/(½ρu²πd²/4).
    Lift {
        /// saffman, saffman-mei (need --re-shear); rubinow-keller, oesterle-bui-dinh, loth-spin (need --re-spin)
        #[arg(long)]
        model: String,
        /// Particle Reynolds number ρ d |u_rel|/μ.
        #[arg(long)]
        re: f64,
        /// Shear Reynolds number G d²/ν (G the shear rate or |fluid vorticity|): shear laws.
        #[arg(long)]
        re_shear: Option<f64>,
        /// Spin Reynolds number |ω_f/2 − Ω_p| d²/ν: spin laws.
        #[arg(long)]
        re_spin: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// Torque on a sphere rotating at |Ω_rel| relative to the fluid. Output
    /// t_ratio = T/(8πμa³|Ω_rel|) and c_r = T/(½ρa⁵Ω²).
    Torque {
        /// stokes-rotation, rotating-sphere, shear-stokes
        #[arg(long)]
        model: String,
        /// Rotation Reynolds number |Ω_rel| d²/ν.
        #[arg(long)]
        re_omega: f64,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum DemCommand {
    /// Two equal spheres approaching with relative speed V at DEG from the line of centres
    /// (or one sphere hitting a wall with --wall), no gravity, no initial rotation. SI units.
    Collide {
        #[arg(long, value_enum)]
        model: ContactArg,
        /// Sphere radius (m).
        #[arg(long)]
        radius: f64,
        /// Density (kg/m³).
        #[arg(long)]
        density: f64,
        /// Young's modulus (Pa).
        #[arg(long)]
        young: f64,
        #[arg(long)]
        poisson: f64,
        /// Normal coefficient of restitution.
        #[arg(long)]
        restitution: f64,
        /// Sliding friction coefficient.
        #[arg(long)]
        friction: f64,
        /// Impact speed (m/s): relative speed of the pair, or the speed towards the wall.
        #[arg(long)]
        speed: f64,
        /// Angle from the line of centres (the wall normal), degrees.
        #[arg(long, default_value_t = 0.0)]
        angle: f64,
        /// One sphere against a plane wall (of the sphere's material unless given).
        #[arg(long)]
        wall: bool,
        #[arg(long, requires = "wall")]
        wall_young: Option<f64>,
        #[arg(long, requires = "wall")]
        wall_poisson: Option<f64>,
        /// Thermal conductivity (W/(m K); default 1), with --conduction.
        #[arg(long, requires = "conduction")]
        conductivity: Option<f64>,
        /// Specific heat (J/(kg K); default 840), with --conduction.
        #[arg(long, requires = "conduction")]
        heat_capacity: Option<f64>,
        /// Temperature of sphere 1 (K; default 300), with --conduction.
        #[arg(long, requires = "conduction")]
        t1: Option<f64>,
        /// Temperature of sphere 2, or of the isothermal wall (K; default 300), with --conduction.
        #[arg(long, requires = "conduction")]
        t2: Option<f64>,
        #[arg(long, value_enum)]
        conduction: Option<ConductionArg>,
        /// Time step (s); default: the elastic Hertz contact time / 2000.
        #[arg(long)]
        dt: Option<f64>,
        #[arg(long)]
        json: bool,
    },
    /// The settling benchmark: NX × NX × NZ spheres (d = 2 mm) falling onto a floor.
    Settle {
        #[arg(long)]
        nx: usize,
        #[arg(long)]
        nz: usize,
        /// Lattice spacing A (m).
        #[arg(long)]
        spacing: f64,
        #[arg(long)]
        steps: u64,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum LatticeArg {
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

#[derive(Clone, Copy, ValueEnum)]
enum ContactArg {
    /// Hertz–Mindlin with restitution-exact damping.
    Hertz,
    /// Linear spring–dashpot; stiffness from the characteristic velocity (= --speed).
    Hooke,
}

#[derive(Clone, Copy, ValueEnum)]
enum ConductionArg {
    BatchelorObrien,
    SunChen,
    ZhouYuHorio,
    Liggghts,
}

#[derive(Clone, Copy, ValueEnum)]
enum DiffusionArg {
    Explicit,
    CrankNicolson,
}

#[derive(Clone, Copy, ValueEnum)]
enum PoissonBc {
    /// Periodic in x, y and z.
    Periodic,
    /// Periodic in x and y, walls (Neumann) in z.
    Walls,
}

/// A value in a human summary: six significant digits, in scientific notation when huge
/// or tiny.
fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:.6e}")
    } else {
        format!("{v:.6}")
    }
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
struct MixtureArgs {
    /// Bidisperse arrays: large over small diameter, 1 < R <= 3 (--d-over-dx and --re then
    /// refer to the Sauter mean diameter).
    #[arg(long)]
    size_ratio: Option<f64>,
    /// Bidisperse arrays: the small spheres' share of the solid volume, 0 < X < 1.
    #[arg(long)]
    small_fraction: Option<f64>,
}

/// Both sizes for a bidisperse lattice, neither for any other.
fn binary_mixture(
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

/// Print a report (JSON or the human summary) on stdout. A closed pipe (`| head`) is not
/// an error of the run: `main` exits quietly on it.
fn emit<T: Serialize>(
    json: bool,
    report: &T,
    human: impl FnOnce(&T) -> String,
) -> std::io::Result<()> {
    use std::io::Write;
    let text = if json {
        serde_json::to_string(report).map_err(std::io::Error::other)?
    } else {
        human(report)
    };
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")?;
    out.flush()
}

fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::TaylorGreen { n, json } => {
            let r = cases::taylor_green::spatial_convergence(&n)?;
            emit(json, &r, |r| {
                let mut s = format!(
                    "2-D Taylor–Green, ν = {}, t = {}, CFL {}\n   n   L2 error    order\n",
                    r.nu, r.final_time, r.cfl
                );
                for (i, (n, e)) in r.n.iter().zip(&r.error_l2).enumerate() {
                    let o = if i > 0 {
                        format!("{:.3}", r.order[i - 1])
                    } else {
                        "-".into()
                    };
                    s += &format!("{n:4}   {e:.3e}   {o}\n");
                }
                s
            })?;
        }
        Command::Cavity {
            re,
            n,
            diffusion,
            json,
        } => {
            let diffusion = match diffusion {
                DiffusionArg::Explicit => Diffusion::Explicit,
                DiffusionArg::CrankNicolson => Diffusion::CrankNicolson,
            };
            let r = cases::cavity::run(n, re, diffusion, |step, t, res| {
                eprintln!("cavity: step {step:6}  t = {t:8.3}  residual {res:.3e}");
            })?;
            emit(json, &r, |r| {
                let mut s = format!(
                    "lid-driven cavity Re = {}, {}², {} steps to t = {:.2} ({}), residual {:.2e}, {:.2} s\n",
                    r.re, r.n, r.steps, r.time, if r.converged { "steady" } else { "NOT converged" }, r.residual, r.wall_s
                );
                if let Some(g) = &r.ghia {
                    s += &format!(
                        "vs Ghia et al. (1982): max |Δu| = {:.4}, max |Δv| = {:.4} (tolerance {}): {}\n",
                        g.max_abs_error_u, g.max_abs_error_v, g.tolerance, if g.within_tolerance { "PASS" } else { "FAIL" }
                    );
                }
                s
            })?;
        }
        Command::BenchStep {
            n,
            steps,
            implicit,
            json,
        } => {
            let r = cases::bench::step(n, steps, implicit)?;
            emit(json, &r, |r| {
                format!(
                    "{}³ RK3 step ({}), {} threads: {:.1} ns/cell-step; shares: poisson {:.0} %, helmholtz {:.0} %, predictor {:.0} %, projection {:.0} %, boundaries {:.0} %",
                    r.n, if r.implicit { "Crank–Nicolson" } else { "explicit" }, r.threads, r.ns_per_cell_step,
                    100.0 * r.poisson_share, 100.0 * r.helmholtz_share, 100.0 * r.predictor_share, 100.0 * r.projection_share, 100.0 * r.boundaries_share
                )
            })?;
        }
        Command::Closure { command } => run_closure(command)?,
        Command::Validate {
            tier,
            only,
            list,
            out,
            rerun,
            json,
        } => return run_validate(tier, only, list, &out, rerun, json),
        Command::Calibrate { command } => run_calibrate(command)?,
        Command::Run {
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
        Command::Sphere(args) => run_isolated(&args, ibm::isolated::BodyKind::Sphere)?,
        Command::Cylinder(args) => run_isolated(&args, ibm::isolated::BodyKind::Cylinder)?,
        Command::Dem { command } => run_dem(command)?,
        Command::Array {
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
            let report = ibm::arrays::periodic_array_with(
                lattice,
                phi,
                re,
                d_over_dx,
                viscous_stepping(fourier),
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
        Command::Rotate {
            re_omega,
            d_over_dx,
            fourier,
            json,
        } => {
            let r =
                ibm::arrays::rotating_sphere_with(re_omega, d_over_dx, viscous_stepping(fourier))?;
            emit(json, &r, |r| {
                format!("rotating sphere Re_omega = {}, D/h = {}: T/T_Stokes = {:.4} ({} steps, {:.1} s)", r.re_omega, r.d_over_dx, r.ratio, r.steps, r.wall_s)
            })?;
        }
        Command::BenchPoisson {
            n,
            bc,
            solves,
            json,
        } => {
            let r = cases::bench::poisson(n, matches!(bc, PoissonBc::Walls), solves)?;
            emit(json, &r, |r| {
                format!(
                    "{}³ {} Poisson, {} threads: median {:.2} ms, best {:.2} ms",
                    r.n, r.bc, r.threads, r.ms_per_solve, r.ms_best
                )
            })?;
        }
    }
    Ok(())
}

fn run_calibrate(command: CalibrateCommand) -> Result<(), Box<dyn std::error::Error>> {
    use closures::campaign::{arrays, drag_curve, Progress};
    use indicatif::{ProgressBar, ProgressStyle};
    match command {
        CalibrateCommand::Arrays {
            lattice,
            phi,
            re,
            d_over_dx,
            realisations,
            particles,
            gap,
            sizes,
            out,
            json,
        } => {
            let kind = match lattice {
                CampaignLattice::Sc => arrays::ArrayKind::Sc,
                CampaignLattice::Fcc => arrays::ArrayKind::Fcc,
                CampaignLattice::Random => arrays::ArrayKind::Random,
                CampaignLattice::Bidisperse => arrays::ArrayKind::Bidisperse,
            };
            if !kind.is_random() && (realisations.is_some() || particles.is_some() || gap.is_some())
            {
                return Err("--realisations, --particles and --gap apply to --lattice random and bidisperse only (an ordered lattice has one realisation of one sphere per site)".into());
            }
            let mixture = binary_mixture(kind == arrays::ArrayKind::Bidisperse, sizes)?;
            let params = arrays::ArraysParams {
                kind,
                phi,
                re,
                d_over_dx,
                realisations: realisations.unwrap_or(3),
                particles: particles.unwrap_or(if mixture.is_some() { 60 } else { 30 }),
                min_gap: gap,
                mixture,
                out,
            };
            let bar = ProgressBar::new_spinner().with_style(
                ProgressStyle::with_template("{spinner} {prefix} ({elapsed} elapsed)")
                    .expect("valid template"),
            );
            bar.enable_steady_tick(std::time::Duration::from_millis(200));
            let results = arrays::run(&params, |p| match p {
                Progress::Started {
                    index,
                    total,
                    label,
                } => bar.set_prefix(format!("[{}/{}] {label}", index + 1, total)),
                Progress::Step { .. } => {}
                Progress::Finished {
                    label,
                    skipped,
                    wall_s,
                } => bar.println(format!(
                    "{label}: {} in {wall_s:.1} s",
                    if skipped { "already done" } else { "finished" }
                )),
            })?;
            bar.finish_and_clear();
            emit(json, &results, |r| {
                let mut s = format!(
                    "{:>6} {:>6} {:>10} {:>8} {:>10}\n",
                    "phi", "Re", "F_drag", "s.d.", "F_total"
                );
                for p in &r.points {
                    s += &format!(
                        "{:>6} {:>6} {:>10.4} {:>8.4} {:>10.4}\n",
                        p.phi, p.re, p.f_drag, p.f_drag_sd, p.f_total
                    );
                }
                s + &format!("files in {}", params.out.display())
            })?;
        }
        CalibrateCommand::DragCurve {
            re,
            d_over_dx,
            quick,
            domain,
            target_error,
            out,
            json,
        } => {
            let mut params = if quick {
                drag_curve::DragCurveParams::quick(out)
            } else {
                drag_curve::DragCurveParams::full(out)
            };
            if let Some(re) = re {
                params.re = re;
            }
            if let Some(d) = d_over_dx {
                params.d_over_dx = d;
            }
            if let Some(e) = target_error {
                if !(e > 0.0 && e < 1.0) {
                    return Err(format!("--target-error {e}: a relative error in (0, 1)").into());
                }
                params.target_error = Some(e);
            }
            if let Some(d) = domain {
                if d.len() != 3 {
                    return Err(format!("--domain {d:?}: give LX,LY,LZ in diameters").into());
                }
                params.domain = [d[0], d[1], d[2]];
                params.upstream = params.upstream.min(d[0] / 3.0);
            }
            let bar = ProgressBar::new(1000).with_style(
                ProgressStyle::with_template(
                    "{prefix} [{bar:30}] t = {msg} ({elapsed} elapsed, ETA {eta})",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            let points = drag_curve::run(&params, |p| match p {
                Progress::Started {
                    index,
                    total,
                    label,
                } => {
                    bar.reset();
                    bar.set_prefix(format!("[{}/{}] {label}", index + 1, total));
                }
                Progress::Step {
                    time,
                    max_time,
                    value,
                } => {
                    bar.set_position((1000.0 * time / max_time).min(1000.0) as u64);
                    bar.set_message(format!("{time:.1} D/U, C_d {value:.4}"));
                }
                Progress::Finished {
                    label,
                    skipped,
                    wall_s,
                } => {
                    bar.println(format!(
                        "{label}: {} in {wall_s:.1} s",
                        if skipped { "already done" } else { "finished" }
                    ));
                }
            })?;
            bar.finish_and_clear();
            emit(json, &points, |points| {
                let mut s = format!(
                    "{:>6} {:>8} {:>8} {:>8} {:>8} {:>6} {:>8}\n",
                    "Re", "C_d", "CGW", "SN", "Fornberg", "D/h", "wall s"
                );
                for p in points {
                    s += &format!(
                        "{:>6} {:>8.4} {:>8.4} {:>8.4} {:>8} {:>6} {:>8.1}\n",
                        p.re,
                        p.cd,
                        p.correlation("clift-grace-weber").unwrap_or(f64::NAN),
                        p.correlation("schiller-naumann").unwrap_or(f64::NAN),
                        p.reference.map_or("-".into(), |c| format!("{c:.4}")),
                        p.d_over_dx,
                        p.wall_s
                    );
                }
                s + &format!("files in {}", params.out.display())
            })?;
        }
    }
    Ok(())
}

fn run_validate(
    tier: ibmdem::validation::Tier,
    only: Option<String>,
    list: bool,
    out: &std::path::Path,
    rerun: bool,
    json: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    use ibmdem::validation::{self, Progress};
    if list {
        #[derive(Serialize)]
        struct Listed {
            name: &'static str,
            tier: validation::Tier,
            description: &'static str,
        }
        let cases: Vec<Listed> = validation::cases()
            .iter()
            .map(|c| Listed {
                name: c.name,
                tier: c.tier,
                description: c.description,
            })
            .collect();
        return Ok(emit(json, &cases, |cases| {
            cases
                .iter()
                .map(|c| format!("{:28} {:6} {}", c.name, c.tier.name(), c.description))
                .collect::<Vec<_>>()
                .join("\n")
        })?);
    }
    let report = validation::run(tier, only.as_deref(), Some(out), rerun, |p| match p {
        Progress::Started { case, index, total } => {
            eprintln!(
                "[{}/{total}] {} ({})",
                index + 1,
                case.name,
                case.tier.name()
            )
        }
        Progress::Finished { case, rows, reused } => {
            let failed = rows.iter().filter(|r| !r.pass).count();
            eprintln!(
                "  {}: {} rows, {}{}",
                case.name,
                rows.len(),
                if failed == 0 {
                    "all pass".to_string()
                } else {
                    format!("{failed} FAILED")
                },
                if reused { " (from an earlier run)" } else { "" }
            );
        }
    })?;
    emit(json, &report, |r| {
        format!(
            "{}\n{} checks pass, {} fail ({} rows recorded without a check); files in {}",
            validation::markdown(&r.rows),
            r.passed,
            r.failed,
            r.rows.len() - r.passed - r.failed,
            out.display()
        )
    })?;
    if report.failed > 0 {
        return Err(format!("{} validation rows failed (see the table)", report.failed).into());
    }
    Ok(())
}

fn run_closure(command: ClosureCommand) -> Result<(), Box<dyn std::error::Error>> {
    use closures::correlations as c;
    let flag = |in_range: bool| {
        if in_range {
            ""
        } else {
            "  (OUTSIDE the validity range)"
        }
    };
    match command {
        ClosureCommand::List { json } => {
            #[derive(Serialize)]
            struct List {
                models: Vec<c::ModelInfo>,
            }
            emit(
                json,
                &List {
                    models: c::catalogue(),
                },
                |l| {
                    l.models
                        .iter()
                        .map(|m| format!("{:20} {:22} {}\n", m.name, m.kind.name(), m.citation))
                        .collect()
                },
            )?;
        }
        ClosureCommand::Drag {
            model,
            re,
            phi,
            json,
        } => {
            let v = c::drag_model(&model)?.evaluate(re, phi)?;
            emit(json, &v, |v| {
                format!(
                    "{} at Re_s = {}, phi = {}: f_drag = {}, f_total = {}{}{}",
                    v.model,
                    dem::error::show_number(v.re),
                    v.phi,
                    num(v.f_drag),
                    num(v.f_total),
                    v.cd.map(|cd| format!(", C_d = {}", num(cd)))
                        .unwrap_or_default(),
                    flag(v.in_range)
                )
            })?;
        }
        ClosureCommand::Nusselt {
            model,
            re,
            pr,
            phi,
            json,
        } => {
            let v = c::nusselt_model(&model)?.evaluate(re, pr, phi)?;
            emit(json, &v, |v| {
                format!(
                    "{} at Re = {}, Pr = {}, phi = {}: Nu = {}{}",
                    v.model,
                    dem::error::show_number(v.re),
                    dem::error::show_number(v.pr),
                    v.phi,
                    num(v.nu),
                    flag(v.in_range)
                )
            })?;
        }
        ClosureCommand::Lift {
            model,
            re,
            re_shear,
            re_spin,
            json,
        } => {
            let law = c::lift_model(&model)?;
            let (needed, other, given, ignored) = match law.driver() {
                c::lift::LiftDriver::Shear => ("--re-shear", "--re-spin", re_shear, re_spin),
                c::lift::LiftDriver::Spin => ("--re-spin", "--re-shear", re_spin, re_shear),
            };
            if given.is_none() {
                return Err(
                    format!("--model {model} needs {needed} (it would silently be 0)").into(),
                );
            }
            if ignored.is_some() {
                return Err(
                    format!("--model {model} does not use {other}; give {needed} only").into(),
                );
            }
            let v = law.evaluate(c::lift::LiftInputs {
                re,
                re_shear: re_shear.unwrap_or(0.0),
                re_spin: re_spin.unwrap_or(0.0),
            })?;
            emit(json, &v, |v| {
                format!(
                    "{} at Re = {}, Re_G = {}, Re_Omega = {}: f_lift = {}{}",
                    v.model,
                    dem::error::show_number(v.re),
                    dem::error::show_number(v.re_shear),
                    dem::error::show_number(v.re_spin),
                    num(v.f_lift),
                    flag(v.in_range)
                )
            })?;
        }
        ClosureCommand::Torque {
            model,
            re_omega,
            json,
        } => {
            let v = c::torque_model(&model)?.evaluate(re_omega)?;
            emit(json, &v, |v| {
                format!(
                    "{} at Re_omega = {}: T/T_Stokes = {}{}",
                    v.model,
                    dem::error::show_number(v.re_omega),
                    num(v.t_ratio),
                    flag(v.in_range)
                )
            })?;
        }
    }
    Ok(())
}

fn run_dem(command: DemCommand) -> Result<(), Box<dyn std::error::Error>> {
    match command {
        DemCommand::Collide {
            model,
            radius,
            density,
            young,
            poisson,
            restitution,
            friction,
            speed,
            angle,
            wall,
            wall_young,
            wall_poisson,
            conductivity,
            heat_capacity,
            t1,
            t2,
            conduction,
            dt,
            json,
        } => {
            let defaults = dem::Material::default();
            let material = dem::Material {
                density,
                young,
                poisson,
                restitution,
                friction,
                conductivity: conductivity.unwrap_or(defaults.conductivity),
                heat_capacity: heat_capacity.unwrap_or(defaults.heat_capacity),
                ..defaults
            };
            let wall_material =
                (wall_young.is_some() || wall_poisson.is_some()).then(|| dem::Material {
                    young: wall_young.unwrap_or(young),
                    poisson: wall_poisson.unwrap_or(poisson),
                    ..material
                });
            let contact = match model {
                ContactArg::Hertz => dem::ContactModel::HertzMindlin(dem::HertzMindlin::default()),
                ContactArg::Hooke => dem::ContactModel::Hooke(dem::Hooke {
                    stiffness: dem::HookeStiffness::CharacteristicVelocity(speed),
                }),
            };
            let conduction = conduction.map(|c| match c {
                ConductionArg::BatchelorObrien => dem::ConductionModel::BatchelorOBrien,
                ConductionArg::SunChen => dem::ConductionModel::SunChen,
                ConductionArg::ZhouYuHorio => dem::ConductionModel::ZhouYuHorio,
                ConductionArg::Liggghts => dem::ConductionModel::Liggghts,
            });
            let r = dem::collide::run(&dem::collide::Impact {
                radius,
                material,
                wall,
                wall_material,
                contact,
                speed,
                angle_deg: angle,
                conduction,
                temperatures: (t1.unwrap_or(300.0), t2.unwrap_or(300.0)),
                time_step: dt,
            })?;
            emit(json, &r, |r| {
                format!(
                    "contact time {:.4e} s, max overlap {:.4e} m, e_n = {:.5}, tangential ratio {:.5}, heat {:.4e} J ({} steps of {:.2e} s)",
                    r.contact_time, r.max_overlap, r.restitution_normal, r.tangential_ratio, r.heat_transferred, r.steps, r.time_step
                )
            })?;
        }
        DemCommand::Settle {
            nx,
            nz,
            spacing,
            steps,
            json,
        } => {
            let r = dem::settle::run(nx, nz, spacing, steps)?;
            emit(json, &r, |r| {
                format!(
                    "{} particles, {} steps, {} threads: {:.2} s, {:.3e} particle-steps/s, {:.2} contacts/particle",
                    r.particles, r.steps, r.threads, r.wall_s, r.particle_steps_per_s, r.contacts_per_particle
                )
            })?;
        }
    }
    Ok(())
}

/// The parser, with negative numbers accepted as values everywhere (`--re -1` must reach
/// the physics check, which names the parameter and its range, instead of being taken
/// for an unknown flag).
fn command() -> clap::Command {
    fn allow_negative_numbers(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_value_delimiter().is_some() {
                // A list such as `--domain -1,10,10` is not one number.
                a.allow_hyphen_values(true)
            } else if a.get_action().takes_values() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
        .mut_subcommands(allow_negative_numbers)
    }
    allow_negative_numbers(Cli::command())
}

fn main() -> ExitCode {
    let cli = Cli::from_arg_matches(&command().get_matches()).unwrap_or_else(|e| e.exit());
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e)
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `--fourier F`: Crank–Nicolson at νΔt/h² = F; none: explicit diffusion.
fn viscous_stepping(fourier: Option<f64>) -> ibm::arrays::ViscousStepping {
    fourier.map_or(ibm::arrays::ViscousStepping::Explicit, |fourier| {
        ibm::arrays::ViscousStepping::CrankNicolson { fourier }
    })
}
