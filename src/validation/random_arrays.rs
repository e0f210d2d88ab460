//! Random fixed arrays: Stokes flow against van der Hoef et al.'s limit, finite Re
//! against the dense-suspension laws (Beetstra, Tenneti, Tang), the cost of an answer
//! against its error, and bidisperse arrays against the polydisperse factors. Reference:
//! `validation/random_arrays.toml`.

use super::immersed::{cells, grid};
use super::{Case, Criterion, Result, Row, Tier};
use closures::campaign::arrays::mean_and_sd;
use closures::correlations::drag_model;
use closures::reference::{value, values, File};
use ibm::arrays::{periodic_array, Lattice, PeriodicArrayReport};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "random-array-stokes-convergence",
            tier: Tier::Quick,
            description: "random arrays, φ 0.5, four 30-sphere packings, Stokes, at D/h ≈ 8, 12, 16: observed order and Richardson limit of the packing-mean drag-only F against Beetstra's Stokes limit",
            run: random_stokes_convergence,
        },
        Case {
            name: "bidisperse-stokes",
            tier: Tier::Quick,
            description: "bidisperse random arrays, φ 0.4, size ratio 2, three 60-sphere packings, Stokes, D/h 8: each species' F over the bed mean against Beetstra's polydisperse factor (total-force reading) and the other laws",
            run: bidisperse_stokes,
        },
        Case {
            name: "random-array-re20",
            tier: Tier::Full,
            description: "random arrays φ 0.2, Re 20, 30 spheres, 3 realisations at D/h 8 and 16 against the mean of Beetstra, Tenneti and Tang",
            run: random_array,
        },
        Case {
            name: "random-array-stokes",
            tier: Tier::Full,
            description: "random arrays, Stokes, φ 0.1–0.4: mean of six 30-sphere packings at D/h 8, corrected by one packing's D/h 8, 12, 16 study, against Beetstra's Stokes limit",
            run: random_stokes,
        },
        Case {
            name: "random-array-finite-re",
            tier: Tier::Full,
            description: "random arrays, φ 0.2 and 0.4, Re 10, 50, 100: mean of four 30-sphere packings at D/h 8, corrected by one packing's D/h 8, 12, 16 study, against the spread of Beetstra, Tenneti and Tang",
            run: random_finite_re,
        },
        Case {
            name: "random-array-speed-vs-error",
            tier: Tier::Full,
            description: "random array φ 0.4, Re 50: error and cost at D/h 8, 12, 16, 24, and the packing scatter of 30-, 60- and 100-sphere boxes (the README's speed-against-error table)",
            run: random_speed_vs_error,
        },
    ]
}

const BEETSTRA_STOKES: &str =
    "van der Hoef, Beetstra & Kuipers (2005) / Beetstra et al. (2007), Re → 0";

/// Several packings at three resolutions each (the gap fixed, so every grid sees the
/// same geometry): the packing-mean F per grid, recorded against Beetstra's Stokes limit,
/// then the three-grid study of the mean. A 30-sphere box is about 4 d wide, and at φ 0.5
/// one packing's F differs from the next by ±15 % (the same on every grid, so it is the
/// geometry, not the discretisation): the limit is checked within the law's own 10 % plus
/// two standard errors of the packing mean.
fn random_stokes_convergence() -> Result<Vec<Row>> {
    let key = |k: &str| format!("stokes_convergence.{k}");
    let phi = value(File::RandomArrays, &key("phi"))?;
    let particles = value(File::RandomArrays, &key("particles"))? as usize;
    let min_gap = Some(value(File::RandomArrays, &key("min_gap"))?);
    let seeds = values(File::RandomArrays, &key("seeds"))?;
    let grids = values(File::RandomArrays, &key("d_over_dx"))?;
    if grids.len() != 3 || seeds.len() < 2 {
        return Err(super::Error::Reference(format!(
            "{}: stokes_convergence needs three d_over_dx and at least two seeds",
            File::RandomArrays.name()
        )));
    }
    let reference = drag_model("beetstra")?.evaluate(0.0, phi)?.f_drag;
    // runs[g][s]: grid g, packing s.
    let mut runs = Vec::with_capacity(grids.len());
    for &d in &grids {
        let per_seed = seeds
            .iter()
            .map(|&seed| {
                let lattice = Lattice::Random {
                    particles,
                    seed: seed as u64,
                    min_gap,
                    mixture: None,
                };
                periodic_array(lattice, phi, 0.0, d)
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        runs.push(per_seed);
    }
    let samples = seeds.len() as f64;
    let means: Vec<f64> = runs.iter().map(|g| mean_and_sd(&drag(g)).0).collect();
    let wall = |g: &[PeriodicArrayReport]| g.iter().map(|r| r.wall_s).sum::<f64>();
    let mut rows: Vec<Row> = runs
        .iter()
        .zip(&means)
        .map(|(g, &m)| {
            let gap_cells = g
                .iter()
                .map(|r| r.min_gap_cells)
                .fold(f64::INFINITY, f64::min);
            Row::new(
                format!(
                    "drag-only F, φ {phi}, mean of {} packings (error recorded)",
                    seeds.len()
                ),
                m,
                Criterion::recorded(Some(reference)),
                BEETSTRA_STOKES,
            )
            .resolution(format!("{}, gap ≥ {gap_cells:.2} cells", grid(&g[0])))
            .cells(cells(&g[0]))
            .wall_s(wall(g))
        })
        .collect();
    let finest = &runs[2];
    let spread = mean_and_sd(&drag(finest)).1;
    let standard_error = spread / samples.sqrt();
    let n = [
        runs[0][0].d_over_dx,
        runs[1][0].d_over_dx,
        runs[2][0].d_over_dx,
    ];
    let quantity = format!(
        "packing-mean drag-only F, φ {phi} (packing SD {:.1} % at the finest grid)",
        100.0 * spread / means[2]
    );
    rows.extend(
        super::Study {
            quantity: &quantity,
            d_over_dx: n,
            values: [means[0], means[1], means[2]],
            reference,
            min_order: value(File::RandomArrays, &key("min_order"))?,
            tolerance: value(File::RandomArrays, &key("tolerance_limit"))?
                + 2.0 * standard_error / reference,
            source: BEETSTRA_STOKES,
            resolution: format!("D/h {:.1}–{:.1}, {} packings", n[0], n[2], seeds.len()),
            cells: cells(&finest[0]),
            wall_s: runs.iter().map(|g| wall(g)).sum(),
        }
        .rows(),
    );
    Ok(rows)
}

/// Species over bed mean, so that the bed's grid error (+40 % at D/h 8) cancels: the
/// resolved Fᵢ/F_bed against each law's Fᵢ over its own bed mean Σ xⱼFⱼ/yⱼ²; the
/// total-force reading of Beetstra's factor is checked, the others recorded.
fn bidisperse_stokes() -> Result<Vec<Row>> {
    let key = |k: &str| format!("bidisperse.{k}");
    let phi = value(File::RandomArrays, &key("phi"))?;
    let mixture = ibm::arrays::BinaryMixture {
        size_ratio: value(File::RandomArrays, &key("size_ratio"))?,
        small_fraction: value(File::RandomArrays, &key("small_fraction"))?,
    };
    let particles = value(File::RandomArrays, &key("particles"))? as usize;
    let d_over_dx = value(File::RandomArrays, &key("d_over_dx"))?;
    let tolerance = value(File::RandomArrays, &key("tolerance"))?;
    let runs = values(File::RandomArrays, &key("seeds"))?
        .iter()
        .map(|&seed| {
            let lattice = Lattice::Random {
                particles,
                seed: seed as u64,
                min_gap: None,
                mixture: Some(mixture),
            };
            periodic_array(lattice, phi, 0.0, d_over_dx)
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let species = |r: &PeriodicArrayReport| r.force_per_species.clone().unwrap_or_default();
    let first = species(&runs[0]);
    let samples = runs.len() as f64;
    let bed = runs.iter().map(|r| r.f_drag).sum::<f64>() / samples;
    let laws = closures::correlations::polydisperse::for_species(phi, 0.0, &first)?;
    let wall: f64 = runs.iter().map(|r| r.wall_s).sum();
    let mut rows = Vec::new();
    for (i, s) in first.iter().enumerate() {
        let mean = runs.iter().map(|r| species(r)[i].f_drag).sum::<f64>() / samples;
        let name = if i == 0 { "small" } else { "large" };
        for law in &laws {
            let law_bed: f64 = first
                .iter()
                .zip(&law.f_drag)
                .map(|(s, f)| s.volume_fraction * f / s.diameter_ratio.powi(2))
                .sum();
            let reference = law.f_drag[i] / law_bed;
            let criterion = if law.law == "beetstra-total" {
                Criterion::relative(reference, tolerance)
            } else {
                Criterion::recorded(Some(reference))
            };
            rows.push(
                Row::new(
                    format!(
                        "F_i/F_bed, {name} spheres (y = {:.3}), φ {phi}, against {}",
                        s.diameter_ratio, law.law
                    ),
                    mean / bed,
                    criterion,
                    "van der Hoef et al. (2005), Beetstra et al. (2007), Yin & Sundaresan (2009); closures::correlations::polydisperse",
                )
                .resolution(format!("{}, {} packings", grid(&runs[0]), runs.len()))
                .cells(cells(&runs[0]))
                .wall_s(wall),
            );
        }
    }
    Ok(rows)
}

fn random_array() -> Result<Vec<Row>> {
    let (phi, re) = (
        value(File::RandomArrays, "re20.phi")?,
        value(File::RandomArrays, "re20.re")?,
    );
    let mut band = 0.0;
    for law in FINITE_RE_LAWS {
        band += drag_model(law)?.evaluate(re, phi)?.f_drag / FINITE_RE_LAWS.len() as f64;
    }
    let tolerance = value(File::RandomArrays, "re20.tolerance")?;
    let particles = value(File::RandomArrays, "re20.particles")? as usize;
    let seeds = values(File::RandomArrays, "re20.seeds")?;
    let mut rows = Vec::new();
    let mut coarse = true;
    for d in [8.0, 16.0] {
        let mut f = Vec::new();
        let (mut wall, mut cells_max) = (0.0, 0);
        let mut actual = d;
        for &seed in &seeds {
            let r = periodic_array(
                Lattice::Random {
                    particles,
                    seed: seed as u64,
                    min_gap: None,
                    mixture: None,
                },
                phi,
                re,
                d,
            )?;
            f.push(r.f_drag);
            wall += r.wall_s;
            cells_max = cells_max.max(cells(&r));
            actual = r.d_over_dx;
        }
        let (mean, sd) = mean_and_sd(&f);
        let quantity = format!(
            "drag-only F, mean of {} realisations ({}; s.d. {:.2})",
            f.len(),
            f.iter()
                .map(|v| format!("{v:.2}"))
                .collect::<Vec<_>>()
                .join(", "),
            sd
        );
        // D/h 16 must land in the band; D/h 8 is recorded with its (larger) error.
        let criterion = if coarse {
            Criterion::recorded(Some(band))
        } else {
            Criterion::relative(band, tolerance)
        };
        coarse = false;
        rows.push(
            Row::new(
                quantity,
                mean,
                criterion,
                "mean of Beetstra (2007), Tenneti (2011), Tang (2015)",
            )
            .resolution(format!("D/h {actual:.1}"))
            .cells(cells_max)
            .wall_s(wall),
        );
    }
    Ok(rows)
}

/// A random array's packing-mean drag-only F at one (φ, Re) with the grid error taken
/// out: the mean over several packings on the coarse grid times the first packing's
/// Richardson limit over its coarse-grid F. Resolving every packing on three grids would
/// cost the finest grid's price per packing; the grid error is the discretisation's, the
/// scatter the packings', so one study serves the mean.
struct CorrectedMean {
    phi: f64,
    re: f64,
    /// Each packing's F on the coarse grid.
    coarse: Vec<PeriodicArrayReport>,
    /// The first packing on the three grids (its coarse run is `coarse[0]`).
    study: [PeriodicArrayReport; 3],
    /// Observed order and Richardson limit of the study (None: not monotone, and the
    /// finest grid stands in for the limit).
    extrapolation: Option<(f64, f64)>,
}

impl CorrectedMean {
    fn run(
        phi: f64,
        re: f64,
        particles: usize,
        seeds: &[f64],
        min_gap: f64,
        grids: [f64; 3],
    ) -> Result<Self> {
        let array = |seed: f64, d: f64| {
            let lattice = Lattice::Random {
                particles,
                seed: seed as u64,
                min_gap: Some(min_gap),
                mixture: None,
            };
            periodic_array(lattice, phi, re, d)
        };
        let coarse = seeds
            .iter()
            .map(|&s| array(s, grids[0]))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let study = [
            coarse[0].clone(),
            array(seeds[0], grids[1])?,
            array(seeds[0], grids[2])?,
        ];
        let extrapolation = super::richardson(
            study.each_ref().map(|r| r.d_over_dx),
            study.each_ref().map(|r| r.f_drag),
        );
        Ok(Self {
            phi,
            re,
            coarse,
            study,
            extrapolation,
        })
    }

    /// The first packing's F in the grid limit over its coarse-grid F.
    fn grid_factor(&self) -> f64 {
        let limit = self
            .extrapolation
            .map_or(self.study[2].f_drag, |(_, limit)| limit);
        limit / self.study[0].f_drag
    }

    fn coarse_mean(&self) -> f64 {
        mean_and_sd(&drag(&self.coarse)).0
    }

    /// Standard error of the coarse-grid mean (sample s.d. over √n).
    fn coarse_standard_error(&self) -> f64 {
        mean_and_sd(&drag(&self.coarse)).1 / (self.coarse.len() as f64).sqrt()
    }

    fn corrected(&self) -> f64 {
        self.coarse_mean() * self.grid_factor()
    }

    fn corrected_standard_error(&self) -> f64 {
        self.coarse_standard_error() * self.grid_factor()
    }

    fn wall_s(&self) -> f64 {
        self.coarse
            .iter()
            .chain(&self.study[1..])
            .map(|r| r.wall_s)
            .sum()
    }

    fn unsteady_runs(&self) -> usize {
        self.coarse
            .iter()
            .chain(&self.study[1..])
            .filter(|r| !r.steady)
            .count()
    }

    /// Three rows: the coarse mean and the grid factor (recorded), and the corrected
    /// mean against `criterion`.
    fn rows(&self, reference: Option<f64>, criterion: Criterion, source: &str) -> Vec<Row> {
        let (phi, re) = (self.phi, self.re);
        let point = if re > 0.0 {
            format!("φ {phi}, Re {re}")
        } else {
            format!("φ {phi}, Stokes")
        };
        let unsteady = match self.unsteady_runs() {
            0 => String::new(),
            k => format!("; {k} runs unsteady, time means"),
        };
        let values = |runs: &[PeriodicArrayReport]| {
            runs.iter()
                .map(|r| format!("{:.3}", r.f_drag))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let study = match self.extrapolation {
            Some((order, limit)) => format!("order {order:.2}, limit {limit:.3}"),
            None => "not monotone: finest grid used".into(),
        };
        let coarse_grid = grid(&self.coarse[0]);
        vec![
            Row::new(
                format!(
                    "drag-only F, {point}, mean of {} packings ({}; error recorded)",
                    self.coarse.len(),
                    values(&self.coarse)
                ),
                self.coarse_mean(),
                Criterion::recorded(reference),
                source,
            )
            .resolution(coarse_grid.clone())
            .cells(cells(&self.coarse[0]))
            .wall_s(self.coarse.iter().map(|r| r.wall_s).sum()),
            Row::new(
                format!(
                    "grid factor F_limit/F_coarse of packing 1, {point} ({}: {study})",
                    values(&self.study)
                ),
                self.grid_factor(),
                Criterion::recorded(None),
                "Richardson extrapolation (observed order)",
            )
            .resolution(format!(
                "D/h {:.1}–{:.1}",
                self.study[0].d_over_dx, self.study[2].d_over_dx
            ))
            .cells(cells(&self.study[2]))
            .wall_s(self.study[1..].iter().map(|r| r.wall_s).sum()),
            Row::new(
                format!(
                    "grid-corrected packing-mean drag-only F, {point} (s.e. {:.3}{unsteady})",
                    self.corrected_standard_error()
                ),
                self.corrected(),
                criterion,
                source,
            )
            .resolution(format!(
                "{coarse_grid}, {} packings, corrected",
                self.coarse.len()
            ))
            .cells(cells(&self.study[2]))
            .wall_s(self.wall_s()),
        ]
    }
}

/// The laws' spread at (φ, Re) widened by `accuracy` of its centre and two standard
/// errors: a value inside agrees with at least one law within that law's own accuracy.
fn within_laws(phi: f64, re: f64, accuracy: f64, standard_error: f64) -> Result<Criterion> {
    let f = FINITE_RE_LAWS
        .iter()
        .map(|law| Ok(drag_model(law)?.evaluate(re, phi)?.f_drag))
        .collect::<Result<Vec<f64>>>()?;
    let (lo, hi) = f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let centre = 0.5 * (lo + hi);
    Ok(Criterion::absolute(
        centre,
        0.5 * (hi - lo) + accuracy * centre + 2.0 * standard_error,
    ))
}

/// The finite-Re laws a random array is checked against.
const FINITE_RE_LAWS: [&str; 3] = ["beetstra", "tenneti", "tang"];
const LAWS_SOURCE: &str = "spread of Beetstra (2007), Tenneti (2011), Tang (2015)";

/// Packings and grids of a corrected-mean study, from one section of the data file.
struct Design {
    particles: usize,
    seeds: Vec<f64>,
    min_gap: f64,
    grids: [f64; 3],
}

impl Design {
    fn read(section: &str) -> Result<Self> {
        let key = |k: &str| format!("{section}.{k}");
        let grids = values(File::RandomArrays, &key("d_over_dx"))?;
        let seeds = values(File::RandomArrays, &key("seeds"))?;
        if seeds.len() < 2 {
            return Err(super::Error::Reference(format!(
                "{}: {section}.seeds needs at least two packings (for the standard error)",
                File::RandomArrays.name()
            )));
        }
        Ok(Design {
            particles: value(File::RandomArrays, &key("particles"))? as usize,
            seeds,
            min_gap: value(File::RandomArrays, &key("min_gap"))?,
            grids: grids.as_slice().try_into().map_err(|_| {
                super::Error::Reference(format!(
                    "{}: {section}.d_over_dx needs three grids",
                    File::RandomArrays.name()
                ))
            })?,
        })
    }

    fn run(&self, phi: f64, re: f64) -> Result<CorrectedMean> {
        CorrectedMean::run(
            phi,
            re,
            self.particles,
            &self.seeds,
            self.min_gap,
            self.grids,
        )
    }
}

fn random_stokes() -> Result<Vec<Row>> {
    let key = |k: &str| format!("stokes.{k}");
    let design = Design::read("stokes")?;
    let tolerance = value(File::RandomArrays, &key("tolerance"))?;
    let mut rows = Vec::new();
    for phi in values(File::RandomArrays, &key("phi"))? {
        let point = design.run(phi, 0.0)?;
        let reference = drag_model("beetstra")?.evaluate(0.0, phi)?.f_drag;
        let criterion = Criterion::relative(
            reference,
            tolerance + 2.0 * point.corrected_standard_error() / reference,
        );
        rows.extend(point.rows(Some(reference), criterion, BEETSTRA_STOKES));
    }
    Ok(rows)
}

fn random_finite_re() -> Result<Vec<Row>> {
    let key = |k: &str| format!("finite_re.{k}");
    let design = Design::read("finite_re")?;
    let accuracy = value(File::RandomArrays, &key("law_accuracy"))?;
    let mut rows = Vec::new();
    for phi in values(File::RandomArrays, &key("phi"))? {
        for re in values(File::RandomArrays, &key("re"))? {
            let point = design.run(phi, re)?;
            let criterion = within_laws(phi, re, accuracy, point.corrected_standard_error())?;
            let centre = match criterion {
                Criterion::Absolute { reference, .. } => Some(reference),
                _ => None,
            };
            rows.extend(point.rows(centre, criterion, LAWS_SOURCE));
        }
    }
    Ok(rows)
}

/// One packing on four grids (the error of each against the Richardson limit of the
/// finest three, with its cost), and the packing scatter at three box sizes on the
/// coarsest grid.
fn random_speed_vs_error() -> Result<Vec<Row>> {
    let key = |k: &str| format!("speed_vs_error.{k}");
    let phi = value(File::RandomArrays, &key("phi"))?;
    let re = value(File::RandomArrays, &key("re"))?;
    let min_gap = Some(value(File::RandomArrays, &key("min_gap"))?);
    let grids = values(File::RandomArrays, &key("d_over_dx"))?;
    let counts = values(File::RandomArrays, &key("particles"))?;
    let seeds = values(File::RandomArrays, &key("seeds"))?;
    if grids.len() != 4 || counts.is_empty() || seeds.len() < 2 {
        return Err(super::Error::Reference(format!(
            "{}: speed_vs_error needs four grids, a particle count and two seeds",
            File::RandomArrays.name()
        )));
    }
    let array = |particles: usize, seed: f64, d: f64| {
        let lattice = Lattice::Random {
            particles,
            seed: seed as u64,
            min_gap,
            mixture: None,
        };
        periodic_array(lattice, phi, re, d)
    };
    let particles = counts[0] as usize;
    let runs = grids
        .iter()
        .map(|&d| array(particles, seeds[0], d))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let fine = [&runs[1], &runs[2], &runs[3]];
    let extrapolation = super::richardson(fine.map(|r| r.d_over_dx), fine.map(|r| r.f_drag));
    let (order, limit) = extrapolation.unwrap_or((f64::NAN, f64::NAN));
    let mut rows: Vec<Row> = runs
        .iter()
        .map(|r| {
            Row::new(
                format!(
                    "drag-only F of packing 1, φ {phi}, Re {re}, {particles} spheres, against the Richardson limit (error recorded; cost in wall time)",
                ),
                r.f_drag,
                Criterion::recorded(Some(limit)),
                "Richardson limit of the three finest grids",
            )
            .resolution(grid(r))
            .cells(cells(r))
            .wall_s(r.wall_s)
        })
        .collect();
    let wall: f64 = runs.iter().map(|r| r.wall_s).sum();
    let study = format!("D/h {:.1}–{:.1}", fine[0].d_over_dx, fine[2].d_over_dx);
    rows.push(
        Row::new(
            format!("observed order, drag-only F of packing 1, φ {phi}, Re {re}"),
            order,
            Criterion::at_least(value(File::RandomArrays, &key("min_order"))?),
            "second-order diffuse interface",
        )
        .resolution(study.clone())
        .cells(cells(fine[2]))
        .wall_s(wall),
    );
    // One packing's limit against the laws: its scatter is the packing s.d. of the
    // 30-sphere box below.
    let mut scatter_rows = Vec::new();
    let mut packing_sd = f64::NAN;
    for &count in &counts {
        let count = count as usize;
        let per_seed = seeds
            .iter()
            .map(|&s| {
                if count == particles && s == seeds[0] {
                    Ok(runs[0].clone())
                } else {
                    array(count, s, grids[0])
                }
            })
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let (mean, sd) = mean_and_sd(&drag(&per_seed));
        if count == particles {
            packing_sd = sd;
        }
        scatter_rows.push(
            Row::new(
                format!(
                    "packing s.d. of drag-only F over mean, φ {phi}, Re {re}, {count} spheres, {} packings (recorded)",
                    per_seed.len()
                ),
                sd / mean,
                Criterion::recorded(None),
                "realisation scatter",
            )
            .resolution(grid(&per_seed[0]))
            .cells(cells(&per_seed[0]))
            .wall_s(per_seed.iter().map(|r| r.wall_s).sum()),
        );
    }
    let accuracy = value(File::RandomArrays, &key("law_accuracy"))?;
    rows.push(
        Row::new(
            format!(
                "Richardson limit of packing 1's drag-only F, φ {phi}, Re {re} (one packing: the band widened by two packing s.d.)"
            ),
            limit,
            within_laws(phi, re, accuracy, packing_sd * limit / runs[0].f_drag)?,
            LAWS_SOURCE,
        )
        .resolution(study)
        .cells(cells(fine[2]))
        .wall_s(wall),
    );
    rows.extend(scatter_rows);
    Ok(rows)
}

/// Each run's drag-only F.
fn drag(runs: &[PeriodicArrayReport]) -> Vec<f64> {
    runs.iter().map(|r| r.f_drag).collect()
}
