//! Calibration campaigns: `calibrate drag-curve`, `calibrate nusselt`, `calibrate arrays`,
//! `calibrate suspension`, `calibrate pfp`, `calibrate lift`, `calibrate torque`.

use super::bodies::{binary_mixture, GridArg, MixtureArgs};
use super::{emit, CliResult};
use clap::{Subcommand, ValueEnum};

#[derive(Subcommand)]
pub enum CalibrateCommand {
    /// Isolated-sphere C_d over Re vs Stokes, Schiller–Naumann, Clift–Grace–Weber,
    /// Haider–Levenspiel and Fornberg: results.csv/json, drag_curve.svg, report.md in --out.
    DragCurve {
        /// Reynolds numbers (default 10,20,50,100,200,300; --quick: 20,100,200).
        #[arg(long, value_delimiter = ',')]
        re: Option<Vec<f64>>,
        /// Cells per diameter (default 16; --quick: 10).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Coarse grid (D/h 10), three Re: minutes on two cores.
        #[arg(long)]
        quick: bool,
        /// Domain LX,LY,LZ in diameters (default 30,20,20 stretched; uniform 15,10,10,
        /// --quick 12,8,8).
        #[arg(long, value_delimiter = ',')]
        domain: Option<Vec<f64>>,
        /// Cells: `stretched` (the default: the `sphere` command's stretched grid, a uniform
        /// core around the sphere) or `uniform` (D/h everywhere, the pre-stretching campaign).
        #[arg(long, value_enum, default_value_t = GridArg::Stretched)]
        grid: GridArg,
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
        /// Prandtl number (every Re > 0): each run also gives the array's Nu against the
        /// mixing-cup temperature, compared with Gunn, Tavassoli (2015) and Sun et al.
        /// (2015) and, for random arrays, fitted with the Gunn form.
        #[arg(long)]
        pr: Option<f64>,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Isolated-sphere Nu over Re at one Prandtl number (the drag curve's runs with heat):
    /// Nu against Ranz–Marshall and Whitaker, and C_d as in drag-curve; results.csv/json,
    /// nusselt.csv, nusselt.svg, drag_curve.svg, report.md in --out.
    Nusselt {
        /// Reynolds numbers (default 10,20,50,100,200; --quick: 20,100,200).
        #[arg(long, value_delimiter = ',')]
        re: Option<Vec<f64>>,
        /// Prandtl number.
        #[arg(long)]
        pr: f64,
        /// Cells per diameter (default 16; --quick: 10).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Coarse grid, compact 12 x 8 x 8 D domain, three Re: under 10 minutes on two cores.
        #[arg(long)]
        quick: bool,
        /// Domain LX,LY,LZ in diameters (default 15,10,10; --quick 12,8,8).
        #[arg(long, value_delimiter = ',')]
        domain: Option<Vec<f64>>,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Lift on a fixed sphere in a linear shear (--mode shear, parameter A = G D/U) or on a
    /// spinning sphere in a uniform stream (--mode spin, W = Ω D/(2U)) over Re × parameter,
    /// beside the catalogue laws, with a Mei-type (shear) or Oesterlé-type (spin) fit:
    /// runs.json, results.csv/json, lift.svg, report.md in --out.
    Lift {
        #[arg(long, value_enum)]
        mode: LiftModeArg,
        /// Reynolds numbers (default shear 1,10,20,50,100,200, spin 10,20,50,100; --quick
        /// 10,50,100).
        #[arg(long, value_delimiter = ',')]
        re: Option<Vec<f64>>,
        /// A (shear) or W (spin) values (default shear 0.05,0.1,0.2, spin 0.1,0.25,0.5,1;
        /// --quick shear 0.1,0.2, spin 0.25,0.5).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        param: Option<Vec<f64>>,
        /// Cells per diameter (default 12; --quick: 8).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Domain LX,LY,LZ in diameters (default 12,8,8; --quick 10,6,6).
        #[arg(long, value_delimiter = ',')]
        domain: Option<Vec<f64>>,
        /// D/h 8 in 10 x 6 x 6 D, three Re and two parameters: about two minutes on two cores.
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Torque on a sphere rotating in still fluid over Re_ω = Ω D²/ν, against Stokes,
    /// Dennis–Singh–Ingham and Loth, with a Dennis–Singh–Ingham-form fit (Re_ω >= 32):
    /// runs.json, results.csv/json, torque.svg, report.md in --out.
    Torque {
        /// Re_ω values (default 1,10,32,100,300,1000; --quick 1,10,32,100,250).
        #[arg(long, value_delimiter = ',')]
        re_omega: Option<Vec<f64>>,
        /// Cells per diameter (default 16; --quick: 8).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Periodic box side in diameters (default 6).
        #[arg(long = "box")]
        box_diameters: Option<f64>,
        /// D/h 8: minutes on two cores.
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Conductance between two isothermal spheres through a fluid at rest over the surface
    /// gap, against the exact series and the DEM's particle–fluid–particle lens model
    /// (MFiX 1.2 R, Kratos 1.4 R) with a fit of the lens radius: results.csv/json,
    /// pfp.svg, report.md in --out.
    Pfp {
        /// Surface gaps in diameters (default 1/32, 1/16, 1/8, 1/4, 1/2, 1).
        #[arg(long, value_delimiter = ',')]
        gaps: Option<Vec<f64>>,
        /// Cells per diameter (default 16; --quick: 8).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Crank–Nicolson κΔt/h² (default 2, at most 4).
        #[arg(long)]
        fourier: Option<f64>,
        /// D/h 8: under a minute on two cores.
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Sedimenting suspensions of free spheres in a triply periodic box over phi: V_s/u_t
    /// against Richardson–Zaki, the resolved drag at the measured slip against the
    /// fixed-bed laws (Di Felice, Beetstra, Tenneti); results.csv/json, suspension.svg,
    /// series_phi*.csv, report.md in --out. Times in terminal-velocity units D/u_t.
    Suspension {
        /// Solid fractions (default 0.05,0.1,0.2,0.3; --quick: 0.1,0.2).
        #[arg(long, value_delimiter = ',')]
        phi: Option<Vec<f64>>,
        /// Galileo number sqrt((rho_p/rho_f - 1) g D^3)/nu (default 20: Re_t ≈ 12).
        #[arg(long, default_value_t = 20.0)]
        galileo: f64,
        /// rho_p/rho_f > 1 (default 2).
        #[arg(long, default_value_t = 2.0)]
        density_ratio: f64,
        /// Spheres in the box (default 30; --quick: 20).
        #[arg(long)]
        particles: Option<usize>,
        /// Cells per diameter (default 12; --quick: 8).
        #[arg(long)]
        d_over_dx: Option<f64>,
        /// Simulated time in D/u_t (default 120; --quick: 40).
        #[arg(long)]
        end_time: Option<f64>,
        /// Start of the averaging window in D/u_t (default 20; --quick: 10).
        #[arg(long)]
        averaging_start: Option<f64>,
        /// Batches of the averaging window for the 95 % intervals (default 8; --quick: 5).
        #[arg(long)]
        batches: Option<usize>,
        /// Seed of the initial random packing.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Two solid fractions, 20 spheres at D/h 8, 40 D/u_t: minutes on two cores.
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        out: std::path::PathBuf,
        #[arg(long)]
        json: bool,
    },
}

/// Fitted coefficients (± standard errors), the fit's note and where the files are.
fn fit_summary(
    fit: Option<&closures::fit::Coefficients>,
    note: &str,
    out: &std::path::Path,
) -> String {
    let mut s = String::new();
    if let Some(f) = fit {
        for ((n, v), se) in f.names.iter().zip(&f.parameters).zip(&f.standard_errors) {
            s += &format!("fit {n} = {v:.4} ± {se:.4}\n");
        }
    }
    s + &format!("{note}\nfiles in {}", out.display())
}

#[derive(Clone, Copy, ValueEnum)]
pub enum LiftModeArg {
    Shear,
    Spin,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum CampaignLattice {
    Sc,
    Fcc,
    Random,
    /// Random packings of two sphere sizes (--size-ratio, --small-fraction).
    Bidisperse,
}

/// A bar over a running point's simulated time, with a line per finished point.
fn time_bar(
    time_unit: &'static str,
    value: &'static str,
) -> (
    indicatif::ProgressBar,
    impl FnMut(closures::campaign::Progress),
) {
    use closures::campaign::Progress;
    use indicatif::{ProgressBar, ProgressStyle};
    let bar = ProgressBar::new(1000).with_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:30}] t = {msg} ({elapsed} elapsed, ETA {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    let handle = bar.clone();
    let report = move |p| match p {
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
            value: v,
        } => {
            bar.set_position((1000.0 * time / max_time).min(1000.0) as u64);
            bar.set_message(if v.is_finite() {
                format!("{time:.1} {time_unit}, {value} {v:.4}")
            } else {
                format!("{time:.2} {time_unit}")
            });
        }
        Progress::Finished {
            label,
            skipped,
            wall_s,
        } => bar.println(format!(
            "{label}: {} in {wall_s:.1} s",
            if skipped { "already done" } else { "finished" }
        )),
    };
    (handle, report)
}

/// `--domain LX,LY,LZ` of the isolated-sphere campaigns (the upstream length kept within
/// a third of LX).
fn set_domain(
    params: &mut closures::campaign::drag_curve::DragCurveParams,
    domain: Option<Vec<f64>>,
) -> CliResult {
    if let Some(d) = domain {
        if d.len() != 3 {
            return Err(format!("--domain {d:?}: give LX,LY,LZ in diameters").into());
        }
        params.domain = [d[0], d[1], d[2]];
        params.upstream = params.upstream.min(d[0] / 3.0);
    }
    Ok(())
}

pub fn run(command: CalibrateCommand) -> CliResult {
    use closures::campaign::{arrays, drag_curve, lift, pfp, suspension, Progress};
    use indicatif::{ProgressBar, ProgressStyle};
    match command {
        CalibrateCommand::Lift {
            mode,
            re,
            param,
            d_over_dx,
            domain,
            quick,
            out,
            json,
        } => {
            let mode = match mode {
                LiftModeArg::Shear => lift::LiftMode::Shear,
                LiftModeArg::Spin => lift::LiftMode::Spin,
            };
            let mut params = if quick {
                lift::LiftParams::quick(mode, out)
            } else {
                lift::LiftParams::full(mode, out)
            };
            params.re = re.unwrap_or(params.re);
            params.param = param.unwrap_or(params.param);
            params.d_over_dx = d_over_dx.unwrap_or(params.d_over_dx);
            if let Some(d) = domain {
                params.domain = <[f64; 3]>::try_from(d.as_slice())
                    .map_err(|_| format!("--domain {d:?}: give LX,LY,LZ in diameters"))?;
            }
            let (bar, report) = time_bar("D/U", "C_d");
            let results = lift::run_lift(&params, report)?;
            bar.finish_and_clear();
            emit(json, &results, |r| {
                let mut s = format!(
                    "{:>6} {:>6} {:>9} {:>9} {:>9}  laws\n",
                    "Re", "param", "C_d", "C_L", "C_T"
                );
                for p in &r.points {
                    s += &format!(
                        "{:>6} {:>6} {:>9.4} {:>9.4} {:>9.4} ",
                        p.run.re, p.run.param, p.run.cd, p.run.cl, p.run.torque_coefficient
                    );
                    for (law, v) in &p.laws {
                        s += &format!(" {law} {v:.4}");
                    }
                    s += "\n";
                }
                s + &fit_summary(r.fit.as_ref(), &r.fit_note, &params.out)
            })?;
        }
        CalibrateCommand::Torque {
            re_omega,
            d_over_dx,
            box_diameters,
            quick,
            out,
            json,
        } => {
            let mut params = if quick {
                lift::TorqueParams::quick(out)
            } else {
                lift::TorqueParams::full(out)
            };
            params.re_omega = re_omega.unwrap_or(params.re_omega);
            params.d_over_dx = d_over_dx.unwrap_or(params.d_over_dx);
            params.box_diameters = box_diameters.unwrap_or(params.box_diameters);
            let bar = ProgressBar::new_spinner();
            let results = lift::run_torque(&params, |p| {
                if let Progress::Started { label, .. } = p {
                    bar.set_message(label)
                }
            })?;
            bar.finish_and_clear();
            emit(json, &results, |r| {
                let mut s = format!("{:>8} {:>9}  laws\n", "Re_ω", "T/T_St");
                for p in &r.points {
                    s += &format!("{:>8} {:>9.4} ", p.run.re_omega, p.run.ratio);
                    for (law, v) in &p.laws {
                        s += &format!(" {law} {v:.4}");
                    }
                    s += "\n";
                }
                s + &fit_summary(r.fit.as_ref(), &r.fit_note, &params.out)
            })?;
        }
        CalibrateCommand::Nusselt {
            re,
            pr,
            d_over_dx,
            quick,
            domain,
            out,
            json,
        } => {
            let mut params = if quick {
                drag_curve::DragCurveParams::quick(out)
            } else {
                drag_curve::DragCurveParams {
                    re: vec![10.0, 20.0, 50.0, 100.0, 200.0],
                    ..drag_curve::DragCurveParams::full(out)
                }
            };
            params.prandtl = Some(pr);
            params.re = re.unwrap_or(params.re);
            params.d_over_dx = d_over_dx.unwrap_or(params.d_over_dx);
            set_domain(&mut params, domain)?;
            let (bar, report) = time_bar("D/U", "C_d");
            let points = drag_curve::run(&params, report)?;
            bar.finish_and_clear();
            emit(json, &points, |points| {
                let mut s = format!(
                    "{:>6} {:>8} {:>8} {:>8} {:>8} {:>6} {:>8}\n",
                    "Re", "Nu", "RM", "Whitaker", "C_d", "D/h", "wall s"
                );
                for p in points {
                    let law = |name: &str| {
                        p.nusselt_correlations
                            .iter()
                            .find(|(n, _)| n == name)
                            .map_or(f64::NAN, |(_, v)| *v)
                    };
                    s += &format!(
                        "{:>6} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>6} {:>8.1}\n",
                        p.re,
                        p.nusselt.unwrap_or(f64::NAN),
                        law("ranz-marshall"),
                        law("whitaker"),
                        p.cd,
                        p.d_over_dx,
                        p.wall_s
                    );
                }
                s + &format!("files in {}", params.out.display())
            })?;
        }
        CalibrateCommand::Pfp {
            gaps,
            d_over_dx,
            fourier,
            quick,
            out,
            json,
        } => {
            let mut params = if quick {
                pfp::PfpParams::quick(out)
            } else {
                pfp::PfpParams::full(out)
            };
            params.gaps = gaps.unwrap_or(params.gaps);
            params.d_over_dx = d_over_dx.unwrap_or(params.d_over_dx);
            params.fourier = fourier.unwrap_or(params.fourier);
            let (bar, report) = time_bar("D²/κ", "");
            let results = pfp::run(&params, report)?;
            bar.finish_and_clear();
            emit(json, &results, |r| {
                let mut s = format!(
                    "{:>8} {:>8} {:>10} {:>10} {:>8} {:>10} {:>9} {:>9} {:>9}\n",
                    "gap",
                    "gap/h",
                    "resolved",
                    "exact box",
                    "error",
                    "unbounded",
                    "π+MFiX",
                    "π+Kratos",
                    "π+fitted"
                );
                for p in &r.points {
                    s += &format!(
                        "{:>8} {:>8.2} {:>10.4} {:>10.4} {:>7.2}% {:>10.4} {:>9.4} {:>9.4} {:>9.4}\n",
                        p.run.gap, p.gap_cells, p.run.conductance, p.exact_in_box, 100.0 * p.error,
                        p.resolved_unbounded, p.dem_mfix, p.dem_kratos, p.dem_fitted
                    );
                }
                if let Some(f) = &r.fit {
                    s += &format!(
                        "fitted lens {:.4} ± {:.4} R (RMS error {:.1} %; MFiX {:.1} %, Kratos {:.1} %){}\n",
                        f.lens.radius_factor, f.radius_factor_standard_error, 100.0 * f.rms_relative_error,
                        100.0 * f.rms_relative_error_mfix, 100.0 * f.rms_relative_error_kratos,
                        if f.at_bound { ", at the end of the searched interval" } else { "" }
                    );
                }
                s + &format!("files in {}", params.out.display())
            })?;
        }
        CalibrateCommand::Suspension {
            phi,
            galileo,
            density_ratio,
            particles,
            d_over_dx,
            end_time,
            averaging_start,
            batches,
            seed,
            quick,
            out,
            json,
        } => {
            let mut params = if quick {
                suspension::SuspensionParams::quick(out)
            } else {
                suspension::SuspensionParams::full(out)
            };
            params.galileo = galileo;
            params.density_ratio = density_ratio;
            params.seed = seed;
            params.phi = phi.unwrap_or(params.phi);
            params.particles = particles.unwrap_or(params.particles);
            params.d_over_dx = d_over_dx.unwrap_or(params.d_over_dx);
            params.end_time = end_time.unwrap_or(params.end_time);
            params.averaging_start = averaging_start.unwrap_or(params.averaging_start);
            params.batches = batches.unwrap_or(params.batches);
            let (bar, report) = time_bar("D/u_t", "V_s/u_t");
            let points = suspension::run(&params, report)?;
            bar.finish_and_clear();
            emit(json, &points, |points| {
                let mut s = format!(
                    "{:>6} {:>8} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
                    "phi", "V_s/u_t", "+-", "R-Z", "F", "Beetstra", "Tenneti", "wall s"
                );
                for p in points {
                    let law = |l| p.law(l).map_or(f64::NAN, |c| c.drag);
                    s += &format!(
                        "{:>6} {:>8.4} {:>7.4} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>8.1}\n",
                        p.run.phi,
                        p.settling_ratio,
                        p.settling_ratio_ci95,
                        p.settling_ratio_richardson_zaki,
                        p.run.drag_per_particle,
                        law("beetstra"),
                        law("tenneti"),
                        p.run.wall_s
                    );
                }
                s + &format!("files in {}", params.out.display())
            })?;
        }
        CalibrateCommand::Arrays {
            lattice,
            phi,
            re,
            d_over_dx,
            realisations,
            particles,
            gap,
            sizes,
            pr,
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
                prandtl: pr,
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
                        "{:>6} {:>6} {:>10.4} {:>8.4} {:>10.4}",
                        p.phi, p.re, p.f_drag, p.f_drag_sd, p.f_total
                    );
                    if let Some(nu) = p.nusselt {
                        s += &format!("   Nu {nu:.4} ± {:.4}", p.nusselt_sd.unwrap_or(0.0));
                        for (law, v) in &p.nusselt_correlations {
                            s += &format!(", {law} {v:.3}");
                        }
                    }
                    s += "\n";
                }
                if let Some(f) = &r.nusselt_fit {
                    s += &format!(
                        "Gunn-form fit: a = {:.4} ± {:.4}, b = {:.4} ± {:.4}, c = {:.4} ± {:.4} (RMS error {:.2} %)\n",
                        f.parameters[0], f.standard_errors[0], f.parameters[1], f.standard_errors[1],
                        f.parameters[2], f.standard_errors[2], 100.0 * f.rms_relative_error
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
            grid,
            target_error,
            out,
            json,
        } => {
            let mut params = if quick {
                drag_curve::DragCurveParams::quick(out)
            } else {
                drag_curve::DragCurveParams::full(out)
            };
            if grid == GridArg::Stretched {
                params = params.stretched();
            }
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
            set_domain(&mut params, domain)?;
            let (bar, report) = time_bar("D/U", "C_d");
            let points = drag_curve::run(&params, report)?;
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
