//! The single-sphere drag curve: isolated-sphere runs over Re compared with the Stokes,
//! Schiller–Naumann, Clift–Grace–Weber and Haider–Levenspiel correlations, and with
//! Fornberg's (1988) resolved values where they exist (`validation/isolated_bodies.toml`,
//! read through [`crate::reference`]).
//!
//! Points run in increasing Re; each starts from the previous point's converged field
//! (same grid), which shortens the transient. Output files in `out`:
//! `results.csv` (re, cd, cl, st, d_over_dx, wall_s, …), `results.json`,
//! `drag_curve.svg`, `report.md`, and `fields/re_<Re>_dh_<D/h>_domain_<L>.ckpt` (each point's converged
//! flow, a checkpoint: the next point starts from it, also when the campaign resumes).
//!
//! Resume: a point is reused only if Re, the resolution (or target error), the domain,
//! the upstream length, the longest time and the warm start it would get (the preceding
//! Re of the list) all match, and — unless `--target-error` — its field file exists; a
//! resumed campaign then gives the same points, bit for bit, as an uninterrupted one.
//!
//! With a Prandtl number (`calibrate nusselt`) every point also carries heat: the sphere
//! held at T_s, the inflow at T_in, Nu = Q/(π D k (T_s − T_in)) compared with Ranz &
//! Marshall (1952) and Whitaker (1972); the Pr is part of the resume key, and the files
//! gain `nusselt.svg` and a heat table in `report.md`.

use super::Progress;
use crate::correlations::drag_model;
use crate::error::{Error, Result};
use crate::report::{law_curve, log_log_plot, significant, write_json, Series, Table};
use ibm::isolated::{BodyKind, IsolatedBody, IsolatedReport, IsolatedSetup, Stretching};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The Nusselt laws a point with heat is compared with: the two a CFD-DEM uses and two
/// fits to resolved simulations.
pub const NUSSELT_CORRELATIONS: [&str; 4] = [
    "ranz-marshall",
    "whitaker",
    "feng-michaelides",
    "richter-nikrityuk",
];

/// The correlations every point is compared with.
pub const CORRELATIONS: [&str; 4] = [
    "stokes",
    "schiller-naumann",
    "clift-grace-weber",
    "haider-levenspiel",
];

#[derive(Clone, Debug)]
pub struct DragCurveParams {
    /// Reynolds numbers U d / ν.
    pub re: Vec<f64>,
    /// Cells per diameter.
    pub d_over_dx: f64,
    /// Domain [L_x, L_y, L_z] and the inflow-to-centre distance, in diameters.
    pub domain: [f64; 3],
    pub upstream: f64,
    /// Longest simulated time per point (D/U) before it is declared unsteady.
    pub max_time: f64,
    /// Choose each point's D/h as the coarsest whose estimated discretisation error of
    /// C_d is below this fraction (see [`estimate_resolution`]); `d_over_dx` is then unused.
    pub target_error: Option<f64>,
    /// Prandtl number: the points also compute Nu (`calibrate nusselt`).
    pub prandtl: Option<f64>,
    /// The stretched grid of [`IsolatedSetup::stretched`] (with its CFL 0.8) and this
    /// core; None: uniform cells.
    pub stretching: Option<Stretching>,
    pub out: PathBuf,
}

/// Observed order of the diffuse-interface error and its spread, from the SC-array
/// convergence study (README: 2.3 for c = 0.064 and 0.216, 2.4 and 2.7 for c = 0.125).
pub const OBSERVED_ORDER: (f64, f64) = (2.3, 0.3);

/// Streamwise sub-cell positions of the body (cells) averaged in each pilot C_d; the
/// first is the campaign's usual position.
pub const PILOT_OFFSETS: [f64; 2] = [0.137, 0.637];

/// Pilot resolutions of `--target-error` and the resolutions it may choose.
pub const PILOT_D_OVER_DX: [f64; 2] = [6.0, 8.0];
pub const CANDIDATE_D_OVER_DX: [f64; 8] = [8.0, 10.0, 12.0, 16.0, 20.0, 24.0, 28.0, 32.0];

/// The coarsest candidate D/h whose estimated relative C_d error is below `target`,
/// from C_d at the two pilot resolutions (each averaged over [`PILOT_OFFSETS`]) and the observed order p: Richardson's
/// C_d∞ = C_d(8) + (C_d(8) − C_d(6)) / ((8/6)^p − 1), then e(n) = |C_d(8)/C_d∞ − 1| (8/n)^p.
/// Returns (D/h, estimate at p, [estimate at p + δp, estimate at p − δp]) — the bracket
/// is the estimate's uncertainty from the order's spread; the finest candidate if none
/// meets the target.
pub fn estimate_resolution(cd_pilots: [f64; 2], target: f64) -> (f64, f64, [f64; 2]) {
    let [n1, n2] = PILOT_D_OVER_DX;
    let error_at = |n: f64, p: f64| {
        let limit = cd_pilots[1] + (cd_pilots[1] - cd_pilots[0]) / ((n2 / n1).powf(p) - 1.0);
        (cd_pilots[1] / limit - 1.0).abs() * (n2 / n).powf(p)
    };
    let (p, dp) = OBSERVED_ORDER;
    let n = CANDIDATE_D_OVER_DX
        .into_iter()
        .find(|&n| error_at(n, p) < target)
        .unwrap_or(CANDIDATE_D_OVER_DX[CANDIDATE_D_OVER_DX.len() - 1]);
    (
        n,
        error_at(n, p),
        [error_at(n, p + dp), error_at(n, p - dp)],
    )
}

impl DragCurveParams {
    /// The full campaign: Re 10–300 at D/h = 16 in the default 15 × 10 × 10 D domain.
    pub fn full(out: PathBuf) -> Self {
        let s = IsolatedSetup::new(BodyKind::Sphere, 100.0, 16.0);
        DragCurveParams {
            re: vec![10.0, 20.0, 50.0, 100.0, 200.0, 300.0],
            d_over_dx: 16.0,
            domain: s.domain,
            upstream: s.upstream,
            max_time: s.max_time,
            target_error: None,
            prandtl: None,
            stretching: None,
            out,
        }
    }

    /// The same campaign on the stretched grid ([`IsolatedSetup::stretched`]: a uniform
    /// core around the sphere, 30 × 20 × 20 D with 10 D upstream, where the domain's own
    /// effect on C_d is 0.17 % at Re 100; README). Not with heat.
    pub fn stretched(self) -> Self {
        let s = IsolatedSetup::stretched(BodyKind::Sphere, 100.0, self.d_over_dx);
        DragCurveParams {
            domain: s.domain,
            upstream: s.upstream,
            stretching: s.stretching,
            ..self
        }
    }

    /// `--quick`: Re 20, 100, 200 at D/h = 10 in a 12 × 8 × 8 D domain (blockage 1.2 %):
    /// about 4.5 minutes on two cores. Measured: +5.0 % against Clift–Grace–Weber at
    /// Re 20, +3.3 % against Fornberg at Re 100, +1.6 % at Re 200 (D/h = 8 takes 1.8
    /// minutes and gives +6.3 %, +4.1 %, +2.3 %). The CLI's `--quick` is this
    /// `.stretched()`: 30 × 20 × 20 D, 62 s, +2.3 %, +1.4 %, −0.01 % (session 13).
    pub fn quick(out: PathBuf) -> Self {
        DragCurveParams {
            re: vec![20.0, 100.0, 200.0],
            d_over_dx: 10.0,
            domain: [12.0, 8.0, 8.0],
            upstream: 4.0,
            max_time: 60.0,
            target_error: None,
            prandtl: None,
            stretching: None,
            out,
        }
    }

    /// The Re whose field point `index` of the sorted list `res` starts from: the
    /// preceding one (none for the first, and none with `--target-error`).
    fn warm_start(&self, res: &[f64], index: usize) -> Option<f64> {
        (index > 0 && self.target_error.is_none()).then(|| res[index - 1])
    }

    fn settings(&self, warm_start: Option<f64>) -> PointSettings {
        PointSettings {
            upstream: self.upstream,
            max_time: self.max_time,
            warm_start: warm_start.filter(|_| self.target_error.is_none()),
            prandtl: self.prandtl,
            stretching: self.stretching,
        }
    }

    fn setup(&self, re: f64, d_over_dx: f64) -> IsolatedSetup {
        let mut s = match self.stretching {
            Some(stretching) => IsolatedSetup {
                stretching: Some(stretching),
                ..IsolatedSetup::stretched(BodyKind::Sphere, re, d_over_dx)
            },
            None => IsolatedSetup::new(BodyKind::Sphere, re, d_over_dx),
        };
        s.domain = self.domain;
        s.upstream = self.upstream;
        s.max_time = self.max_time;
        s.prandtl = self.prandtl;
        s
    }
}

/// One resolved point and its comparison.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DragCurvePoint {
    pub re: f64,
    pub cd: f64,
    pub cd_ci95: f64,
    pub cl: f64,
    pub st: Option<f64>,
    pub wake_length: f64,
    pub steady: bool,
    pub d_over_dx: f64,
    pub domain: [f64; 3],
    pub blockage: f64,
    pub steps: u64,
    pub cells: usize,
    pub wall_s: f64,
    pub marker_slip_max: f64,
    /// C_d of each correlation in [`CORRELATIONS`] at this Re.
    pub correlations: Vec<(String, f64)>,
    /// Fornberg's C_d where tabulated.
    pub reference: Option<f64>,
    /// `--target-error` runs: the target, C_d at the pilot resolutions, and the estimated
    /// relative discretisation error at the chosen D/h with its bracket.
    #[serde(default)]
    pub target_error: Option<f64>,
    #[serde(default)]
    pub pilot_cd: Option<[f64; 2]>,
    #[serde(default)]
    pub estimated_error: Option<f64>,
    #[serde(default)]
    pub estimated_error_range: Option<[f64; 2]>,
    /// The settings behind the point beyond Re, D/h and domain (part of the resume key;
    /// points written before they were recorded lack them and are rerun).
    #[serde(default)]
    pub settings: Option<PointSettings>,
    /// With heat: Nu against the inflow temperature (mean over the averaging window when
    /// unsteady), its 95 % half-width, and each law of [`NUSSELT_CORRELATIONS`].
    #[serde(default)]
    pub nusselt: Option<f64>,
    #[serde(default)]
    pub nusselt_ci95: Option<f64>,
    #[serde(default)]
    pub nusselt_correlations: Vec<(String, f64)>,
}

/// Settings that change a point's C_d besides Re, D/h (or target error) and the domain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointSettings {
    /// Inflow-to-centre distance (diameters).
    pub upstream: f64,
    /// Longest simulated time (D/U).
    pub max_time: f64,
    /// The Re whose converged field (same grid) the run started from; None: from rest.
    pub warm_start: Option<f64>,
    /// The Prandtl number of a point with heat (None: no heat; points written before
    /// heat existed read as None).
    #[serde(default)]
    pub prandtl: Option<f64>,
    /// The stretched grid's core and growth (None: uniform; points written before
    /// stretched grids existed read as None).
    #[serde(default)]
    pub stretching: Option<Stretching>,
}

impl DragCurvePoint {
    fn from_report(r: &IsolatedReport) -> Result<Self> {
        let correlations = CORRELATIONS
            .iter()
            .map(|name| {
                let v = drag_model(name)?.evaluate(r.setup.re, 0.0)?;
                Ok((
                    name.to_string(),
                    v.cd.expect("single-particle laws define C_d"),
                ))
            })
            .collect::<Result<_>>()?;
        let nusselt_correlations = match r.setup.prandtl {
            Some(pr) => NUSSELT_CORRELATIONS
                .iter()
                .map(|name| {
                    Ok((
                        name.to_string(),
                        crate::correlations::nusselt_model(name)?
                            .evaluate(r.setup.re, pr, 0.0)?
                            .nu,
                    ))
                })
                .collect::<Result<_>>()?,
            None => Vec::new(),
        };
        Ok(DragCurvePoint {
            re: r.setup.re,
            cd: r.cd,
            cd_ci95: r.cd_ci95,
            cl: r.cl,
            st: r.st,
            wake_length: r.wake_length,
            steady: r.steady,
            d_over_dx: r.setup.d_over_dx,
            domain: r.setup.domain,
            blockage: r.blockage,
            steps: r.steps,
            cells: r.cells,
            wall_s: r.wall_s,
            marker_slip_max: r.marker_slip_max,
            correlations,
            reference: crate::reference::fornberg_cd(r.setup.re),
            target_error: None,
            pilot_cd: None,
            estimated_error: None,
            estimated_error_range: None,
            settings: None,
            nusselt: r.nusselt,
            nusselt_ci95: r.nusselt_ci95,
            nusselt_correlations,
        })
    }

    /// C_d of a named correlation.
    pub fn correlation(&self, name: &str) -> Option<f64> {
        self.correlations
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    }

    /// Whether this point is the campaign's point at `re`: the same Re, resolution (or
    /// target error), domain and [`PointSettings`] — including the warm start the
    /// campaign gives it (the preceding Re of the list, none for the first and with
    /// `--target-error`).
    fn same_case(&self, params: &DragCurveParams, re: f64, warm_start: Option<f64>) -> bool {
        let resolution = match params.target_error {
            Some(_) => self.target_error == params.target_error,
            None => self.target_error.is_none() && self.d_over_dx == params.d_over_dx,
        };
        self.re == re
            && self.domain == params.domain
            && resolution
            && self.settings == Some(params.settings(warm_start))
    }
}

/// Where the converged flow of the point at `re` is kept (a checkpoint on the point's
/// grid, one per Re, D/h, domain, upstream length and longest time): the next point
/// starts from it, in this run or a resumed one.
fn field_path(out: &Path, params: &DragCurveParams, re: f64) -> PathBuf {
    let [lx, ly, lz] = params.domain;
    let heat = params
        .prandtl
        .map_or(String::new(), |pr| format!("_pr_{pr}"));
    let grid = params.stretching.map_or(String::new(), |s| {
        let [up, down, half] = s.core;
        format!("_stretched_{up}_{down}_{half}_{}", s.growth)
    });
    out.join("fields").join(format!(
        "re_{re}_dh_{}_domain_{lx}x{ly}x{lz}_up_{}_t_{}{heat}{grid}.ckpt",
        params.d_over_dx, params.upstream, params.max_time
    ))
}

/// Run (or complete) the campaign; returns every point, in increasing Re.
pub fn run(
    params: &DragCurveParams,
    mut progress: impl FnMut(Progress),
) -> Result<Vec<DragCurvePoint>> {
    if params.re.is_empty() {
        return Err(Error::Report(
            "give one or more Reynolds numbers (--re)".into(),
        ));
    }
    if let Some(e) = params.target_error {
        if !(e > 0.0 && e < 1.0) {
            return Err(Error::InvalidInput {
                name: "target_error",
                value: e,
                allowed: "a relative error 0 < E < 1",
            });
        }
    }
    // Every point's set-up is checked before the first run: its D/h, or with a target
    // error the pilots and the finest candidate (the pilots at D/h 6 resolve Re ≤ 144).
    let resolutions: Vec<f64> = match params.target_error {
        Some(_) => PILOT_D_OVER_DX
            .iter()
            .chain(CANDIDATE_D_OVER_DX.last())
            .copied()
            .collect(),
        None => vec![params.d_over_dx],
    };
    for &re in &params.re {
        for &n in &resolutions {
            params.setup(re, n).validate()?;
        }
    }
    std::fs::create_dir_all(params.out.join("fields"))?;
    let mut res = params.re.clone();
    res.sort_by(f64::total_cmp);
    res.dedup();
    let mut points = read_results(&params.out.join("results.json"))?;
    // The converged field of the preceding point (its Re and velocity), if it is at hand.
    let mut previous: Option<(f64, [ibm::Field; 3])> = None;
    for (index, &re) in res.iter().enumerate() {
        let label = format!("Re {re}");
        progress(Progress::Started {
            index,
            total: res.len(),
            label: label.clone(),
        });
        let warm_start = params.warm_start(&res, index);
        // Done: a matching record, and (when the next point starts from it) its field.
        let done = points.iter().find(|p| {
            p.same_case(params, re, warm_start)
                && (params.target_error.is_some() || field_path(&params.out, params, re).exists())
        });
        if let Some(p) = done {
            progress(Progress::Finished {
                label,
                skipped: true,
                wall_s: p.wall_s,
            });
            previous = None;
            continue;
        }
        if let (Some(from), None) = (warm_start, &previous) {
            // Resuming: the preceding point is done, so its field is on disk.
            let grid = IsolatedBody::new(params.setup(re, params.d_over_dx))?
                .fluid()
                .grid()
                .clone();
            let field = ibm::output::read_checkpoint_velocity(
                &field_path(&params.out, params, from),
                &grid,
            )?;
            previous = Some((from, field));
        }
        let max_time = params.max_time;
        let mut solve = |d_over_dx: f64,
                         offset: f64,
                         initial: Option<&[ibm::Field; 3]>|
         -> Result<(IsolatedReport, [ibm::Field; 3], ibm::Fluid)> {
            let mut setup = params.setup(re, d_over_dx);
            setup.subcell_offset = offset;
            if initial.is_some() {
                // A converged neighbouring field needs less settling time than a cold start.
                setup.min_time = setup.min_time.min(4.0);
            }
            let failed = |source| Error::Run {
                label: format!("Re {re}, D/h {d_over_dx}"),
                source,
            };
            let mut run = IsolatedBody::new(setup).map_err(failed)?;
            if let Some(v) = initial {
                run.set_initial_velocity(v).map_err(failed)?;
            }
            let report = run
                .run(|time, value| {
                    progress(Progress::Step {
                        time,
                        max_time,
                        value,
                    })
                })
                .map_err(failed)?;
            let velocity = run.fluid().velocity().clone();
            Ok((report, velocity, run.into_fluid()))
        };
        let point = match params.target_error {
            None => {
                let from = previous.as_ref().map(|(from, _)| *from);
                let (report, field, fluid) = solve(
                    params.d_over_dx,
                    PILOT_OFFSETS[0],
                    previous.as_ref().map(|(_, f)| f),
                )?;
                fluid.save_checkpoint(&field_path(&params.out, params, re))?;
                previous = Some((re, field));
                let mut point = DragCurvePoint::from_report(&report)?;
                point.settings = Some(params.settings(from));
                point
            }
            Some(target) => {
                // Each pilot C_d is the mean over sub-cell body positions, so that the
                // estimate does not ride on the oscillation of the error with position.
                let mut pilots = [0.0; 2];
                let mut pilot_time = 0.0;
                for (k, &n) in PILOT_D_OVER_DX.iter().enumerate() {
                    for &offset in &PILOT_OFFSETS {
                        let (r, _, _) = solve(n, offset, None)?;
                        pilots[k] += r.cd / PILOT_OFFSETS.len() as f64;
                        pilot_time += r.wall_s;
                    }
                }
                let (n, estimate, range) = estimate_resolution(pilots, target);
                // The coarsest candidate at least as fine that also resolves this Re.
                let n = CANDIDATE_D_OVER_DX
                    .into_iter()
                    .find(|&c| c >= n && params.setup(re, c).validate().is_ok())
                    .unwrap_or(n);
                let mut point = DragCurvePoint::from_report(&solve(n, PILOT_OFFSETS[0], None)?.0)?;
                point.settings = Some(params.settings(None));
                point.wall_s += pilot_time;
                point.target_error = Some(target);
                point.pilot_cd = Some(pilots);
                point.estimated_error = Some(estimate);
                point.estimated_error_range = Some(range);
                point
            }
        };
        progress(Progress::Finished {
            label,
            skipped: false,
            wall_s: point.wall_s,
        });
        // One record per (Re, domain, resolution or target): a rerun with other settings
        // replaces it.
        points.retain(|p| {
            let same_resolution = match params.target_error {
                Some(_) => p.target_error == params.target_error,
                None => p.target_error.is_none() && p.d_over_dx == params.d_over_dx,
            };
            !(p.re == re && p.domain == params.domain && same_resolution)
        });
        points.push(point);
        points.sort_by(|a, b| a.re.total_cmp(&b.re));
        write_outputs(&params.out, &points)?;
    }
    write_outputs(&params.out, &points)?;
    Ok(points
        .into_iter()
        .filter(|p| {
            res.iter()
                .enumerate()
                .any(|(i, &r)| p.same_case(params, r, params.warm_start(&res, i)))
        })
        .collect())
}

fn read_results(path: &Path) -> Result<Vec<DragCurvePoint>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = std::fs::read_to_string(path)?;
    serde_json::from_str(&text).map_err(|e| {
        Error::Report(format!(
            "{}: {e} (delete it to start afresh)",
            path.display()
        ))
    })
}

/// Write results.csv, results.json, drag_curve.svg and report.md.
pub fn write_outputs(out: &Path, points: &[DragCurvePoint]) -> Result<()> {
    write_json(&out.join("results.json"), &points)?;
    let mut columns = vec![
        "re",
        "cd",
        "cd_ci95",
        "cl",
        "st",
        "wake_length",
        "steady",
        "d_over_dx",
        "blockage",
        "steps",
        "cells",
        "wall_s",
    ];
    columns.extend(CORRELATIONS);
    let mut csv = Table::new(&columns);
    for p in points {
        let mut row = vec![
            Some(p.re),
            Some(p.cd),
            Some(p.cd_ci95),
            Some(p.cl),
            p.st,
            Some(p.wake_length),
            Some(if p.steady { 1.0 } else { 0.0 }),
            Some(p.d_over_dx),
            Some(p.blockage),
            Some(p.steps as f64),
            Some(p.cells as f64),
            Some(p.wall_s),
        ];
        row.extend(CORRELATIONS.iter().map(|c| p.correlation(c)));
        csv.push(row)?;
    }
    std::fs::write(out.join("results.csv"), csv.to_csv())?;
    plot(&out.join("drag_curve.svg"), points)?;
    let mut text = report(points);
    if points.iter().any(|p| p.nusselt.is_some()) {
        write_heat(out, points, &mut text)?;
    }
    std::fs::write(out.join("report.md"), text)?;
    Ok(())
}

/// The heat part of the outputs: `nusselt.csv`, `nusselt.svg` and the report's table.
fn write_heat(out: &Path, points: &[DragCurvePoint], report: &mut String) -> Result<()> {
    let heated: Vec<&DragCurvePoint> = points.iter().filter(|p| p.nusselt.is_some()).collect();
    let mut columns = vec!["re", "pr", "nusselt", "nusselt_ci95", "d_over_dx", "wall_s"];
    columns.extend(NUSSELT_CORRELATIONS);
    let mut csv = Table::new(&columns);
    let law = |p: &DragCurvePoint, name: &str| {
        p.nusselt_correlations
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
    };
    let pr_of = |p: &DragCurvePoint| p.settings.and_then(|s| s.prandtl);
    for p in &heated {
        let mut row = vec![
            Some(p.re),
            pr_of(p),
            p.nusselt,
            p.nusselt_ci95,
            Some(p.d_over_dx),
            Some(p.wall_s),
        ];
        row.extend(NUSSELT_CORRELATIONS.iter().map(|n| law(p, n)));
        csv.push(row)?;
    }
    std::fs::write(out.join("nusselt.csv"), csv.to_csv())?;
    let pr = heated.iter().find_map(|p| pr_of(p)).unwrap_or(0.7);
    let resolved: Vec<(f64, f64)> = heated
        .iter()
        .filter_map(|p| p.nusselt.map(|nu| (p.re, nu)))
        .collect();
    let mut series = Vec::new();
    for name in NUSSELT_CORRELATIONS {
        let model = crate::correlations::nusselt_model(name)?;
        series.push(law_curve(name.into(), &resolved, |re| {
            Ok(model.evaluate(re, pr, 0.0)?.nu)
        })?);
    }
    series.push(Series {
        label: format!("ibmdem, Pr {pr}"),
        points: resolved,
        markers: true,
    });
    log_log_plot(
        &out.join("nusselt.svg"),
        "Isolated sphere: Nusselt number",
        "Re = U d / nu",
        "Nu",
        &series,
    )?;
    let pct = |a: f64, b: f64| format!("{:+.1} %", 100.0 * (a / b - 1.0));
    *report += &format!(
        "\n## Heat transfer\n\nNu = Q/(π D k (T_s − T_in)), the sphere held at T_s, uniform inflow at T_in, adiabatic free-slip sides, zero-gradient outflow.\n\n| Re | Pr | Nu | 95 % CI | {} | D/h | wall time (s) |\n|---|---|---|---|{}---|---|\n",
        NUSSELT_CORRELATIONS.join(" | "),
        "---|".repeat(NUSSELT_CORRELATIONS.len())
    );
    for p in &heated {
        let nu = p.nusselt.unwrap_or(f64::NAN);
        let corr = |name: &str| {
            law(p, name).map_or("–".into(), |c| {
                format!("{} ({})", significant(c, 4), pct(nu, c))
            })
        };
        let laws: Vec<String> = NUSSELT_CORRELATIONS.iter().map(|n| corr(n)).collect();
        *report += &format!(
            "| {} | {} | {} | {} | {} | {} | {:.1} |\n",
            p.re,
            pr_of(p).map_or("–".into(), |v| v.to_string()),
            significant(nu, 4),
            if p.steady {
                "steady".into()
            } else {
                format!("± {}", significant(p.nusselt_ci95.unwrap_or(0.0), 2))
            },
            laws.join(" | "),
            p.d_over_dx,
            p.wall_s
        );
    }
    Ok(())
}

fn plot(path: &Path, points: &[DragCurvePoint]) -> Result<()> {
    let lo = points
        .iter()
        .map(|p| p.re)
        .fold(f64::INFINITY, f64::min)
        .min(5.0);
    let hi = points.iter().map(|p| p.re).fold(0.0, f64::max).max(300.0);
    let grid: Vec<f64> = (0..=60)
        .map(|i| lo * (hi / lo).powf(i as f64 / 60.0))
        .collect();
    let mut series = Vec::new();
    for name in CORRELATIONS {
        let model = drag_model(name)?;
        let curve = grid
            .iter()
            .filter(|&&re| name != "stokes" || re <= 20.0)
            .map(|&re| Ok((re, model.evaluate(re, 0.0)?.cd.unwrap_or(f64::NAN))))
            .collect::<Result<Vec<_>>>()?;
        series.push(Series {
            label: name.into(),
            points: curve,
            markers: false,
        });
    }
    let fornberg = crate::reference::values(crate::reference::File::IsolatedBodies, "sphere.re")?
        .into_iter()
        .zip(crate::reference::values(
            crate::reference::File::IsolatedBodies,
            "sphere.cd",
        )?)
        .collect();
    series.push(Series {
        label: "Fornberg (1988)".into(),
        points: fornberg,
        markers: true,
    });
    let d = points.first().map_or(0.0, |p| p.d_over_dx);
    series.push(Series {
        label: format!("ibmdem, D/h = {d}"),
        points: points.iter().map(|p| (p.re, p.cd)).collect(),
        markers: true,
    });
    log_log_plot(
        path,
        "Isolated sphere: drag coefficient",
        "Re = U d / nu",
        "C_d",
        &series,
    )
}

fn report(points: &[DragCurvePoint]) -> String {
    let pct = |a: f64, b: f64| format!("{:+.1} %", 100.0 * (a / b - 1.0));
    let mut s = String::from("# Single-sphere drag curve\n\n");
    if let Some(p) = points.first() {
        s += &format!(
            "Resolved with ibmdem (direct-forcing IBM, Roma 3-point kernel, 2 corrections, retraction 0.3h): D/h = {}, domain {} × {} × {} D (uniform inflow, convective outflow, free-slip sides), blockage {:.2} %. C_d on ½ρU²πd²/4.\n\n",
            p.d_over_dx, p.domain[0], p.domain[1], p.domain[2], 100.0 * p.blockage
        );
    }
    s += "| Re | C_d resolved | 95 % CI | C_l | St | wake L/d | Fornberg | Stokes | Schiller–Naumann | Clift–Grace–Weber | Haider–Levenspiel |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for p in points {
        let corr = |name: &str| {
            p.correlation(name).map_or("–".into(), |c| {
                format!("{} ({})", significant(c, 4), pct(p.cd, c))
            })
        };
        s += &format!(
            "| {} | {} | {} | {} | {} | {:.3} | {} | {} | {} | {} | {} |\n",
            p.re,
            significant(p.cd, 4),
            if p.steady {
                "steady".into()
            } else {
                format!("± {}", significant(p.cd_ci95, 2))
            },
            significant(p.cl, 2),
            p.st.map_or("–".into(), |v| significant(v, 3)),
            p.wake_length,
            p.reference.map_or("–".into(), |c| format!(
                "{} ({})",
                significant(c, 5),
                pct(p.cd, c)
            )),
            corr("stokes"),
            corr("schiller-naumann"),
            corr("clift-grace-weber"),
            corr("haider-levenspiel"),
        );
    }
    s += "\nPercentages: resolved C_d relative to each value. Schiller–Naumann is itself about 5 % low near Re 20.\n\n## Speed against error\n\n| Re | D/h | cells | steps | wall time (s) | error vs Fornberg | error vs Clift–Grace–Weber | estimated discretisation error [bracket] |\n|---|---|---|---|---|---|---|---|\n";
    for p in points {
        s += &format!(
            "| {} | {} | {} | {} | {:.1} | {} | {} | {} |\n",
            p.re,
            p.d_over_dx,
            p.cells,
            p.steps,
            p.wall_s,
            p.reference.map_or("–".into(), |c| pct(p.cd, c)),
            p.correlation("clift-grace-weber")
                .map_or("–".into(), |c| pct(p.cd, c)),
            match (p.estimated_error, p.estimated_error_range) {
                (Some(e), Some([lo, hi])) => format!(
                    "{:.2} % [{:.2}, {:.2}] (pilots D/h 6, 8)",
                    100.0 * e,
                    100.0 * lo,
                    100.0 * hi
                ),
                _ => "–".into(),
            },
        );
    }
    s
}
