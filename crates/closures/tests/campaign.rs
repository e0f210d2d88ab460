//! Campaign pipelines on miniature cases: the drag curve (two Re values, coarse grid,
//! small domain) and the fixed-array sweep. Accuracy is asserted by the validation
//! cases (`ibmdem validate`); these tests check that a campaign computes exactly what the
//! solver computes, writes its files, and resumes without reusing a point whose settings
//! differ.

use closures::campaign::{drag_curve, Progress};

fn miniature(out: std::path::PathBuf, re: Vec<f64>) -> drag_curve::DragCurveParams {
    drag_curve::DragCurveParams {
        re,
        d_over_dx: 6.0,
        domain: [10.0, 6.0, 6.0],
        upstream: 3.0,
        max_time: 30.0,
        target_error: None,
        prandtl: None,
        stretching: None,
        out,
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let out = std::env::temp_dir().join(format!("ibmdem-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    out
}

fn count_skipped(params: &drag_curve::DragCurveParams) -> (usize, Vec<drag_curve::DragCurvePoint>) {
    let mut skipped = 0;
    let points = drag_curve::run(params, |p| {
        if let Progress::Finished { skipped: true, .. } = p {
            skipped += 1
        }
    })
    .unwrap();
    (skipped, points)
}

#[test]
fn miniature_drag_curve_campaign_writes_its_files_and_resumes() {
    let out = scratch("drag-curve");
    let params = miniature(out.clone(), vec![50.0, 20.0]);
    let points = drag_curve::run(&params, |_| {}).unwrap();
    assert_eq!(
        points.iter().map(|p| p.re).collect::<Vec<_>>(),
        [20.0, 50.0]
    );
    for file in ["results.csv", "results.json", "drag_curve.svg", "report.md"] {
        assert!(out.join(file).metadata().unwrap().len() > 100, "{file}");
    }
    // The first point (a cold start) is exactly a direct run of the same set-up, and
    // its correlation columns are the catalogue's values.
    let mut setup = ibm::isolated::IsolatedSetup::new(ibm::isolated::BodyKind::Sphere, 20.0, 6.0);
    setup.domain = params.domain;
    setup.upstream = params.upstream;
    setup.max_time = params.max_time;
    let direct = ibm::isolated::IsolatedBody::new(setup)
        .unwrap()
        .run(|_, _| {})
        .unwrap();
    assert_eq!(points[0].cd, direct.cd);
    assert_eq!(points[0].steps, direct.steps);
    let sn = closures::correlations::drag_model("schiller-naumann")
        .unwrap()
        .evaluate(20.0, 0.0)
        .unwrap()
        .cd
        .unwrap();
    assert_eq!(points[0].correlation("schiller-naumann"), Some(sn));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in ["re", "cd", "cl", "st", "d_over_dx", "wall_s"] {
        assert!(header.contains(&column), "column {column} in {header:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    for row in &rows {
        for (h, v) in header.iter().zip(row) {
            if *h == "st" {
                assert!(v.is_empty(), "steady points have no Strouhal number");
                continue;
            }
            let x: f64 = v.parse().unwrap_or_else(|_| panic!("{h} = {v:?}"));
            assert!(x.is_finite(), "{h} = {x}");
        }
    }
    let svg = std::fs::read_to_string(out.join("drag_curve.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("clift-grace-weber"));
    // A rerun finds both points and skips them.
    assert_eq!(count_skipped(&params).0, 2);

    // Interrupted after the first point, then resumed: the second point starts from the
    // first one's saved field and equals the uninterrupted campaign's bit for bit.
    let resumed = scratch("drag-curve-resumed");
    drag_curve::run(&miniature(resumed.clone(), vec![20.0]), |_| {}).unwrap();
    let (skipped, again) = count_skipped(&miniature(resumed.clone(), vec![20.0, 50.0]));
    assert_eq!(skipped, 1);
    assert_eq!(again[1].cd, points[1].cd);
    assert_eq!(again[1].steps, points[1].steps);
    assert_eq!(
        again[1].settings.unwrap().warm_start,
        Some(20.0),
        "started from the Re 20 field"
    );
    // A setting that changes the result (the longest time) is part of the key.
    let longer = drag_curve::DragCurveParams {
        max_time: 31.0,
        ..miniature(resumed.clone(), vec![20.0, 50.0])
    };
    assert_eq!(count_skipped(&longer).0, 0);
    // Without the saved field of Re 20, Re 20 is redone (Re 50 needs it to start from).
    // One field per point and setting: the longest time is in the file name.
    let fields: Vec<_> = std::fs::read_dir(resumed.join("fields"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with("_t_31.ckpt"))
        .collect();
    assert_eq!(fields.len(), 2, "{fields:?}");
    let re20 = fields
        .iter()
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("re_20_")
        })
        .unwrap();
    std::fs::remove_file(re20).unwrap();
    assert_eq!(count_skipped(&longer).0, 1);
}

/// The random-array fit recovers the coefficients of a known Tenneti-form law from
/// synthetic campaign runs (2 % multiplicative noise, 3 realisations per point): every
/// coefficient within 3 standard errors of the truth. Ordered arrays are not fitted.
#[test]
fn random_array_fit_recovers_a_known_law() {
    use closures::campaign::arrays::{fit_random_arrays, ArrayKind, ArrayRun};
    use closures::fit::{ParametricLaw, TennetiForm};
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    let truth = [5.81, 0.48, 0.95, 0.61];
    let noise = Normal::new(0.0, 0.02).unwrap();
    for seed in 0..3u64 {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut runs = Vec::new();
        for phi in [0.1, 0.2, 0.3, 0.4, 0.5] {
            for re in [0.0, 10.0, 20.0, 50.0, 100.0, 200.0] {
                for realisation in 1..=3 {
                    let f_total =
                        TennetiForm.value(re, phi, &truth) * (1.0 + noise.sample(&mut rng));
                    runs.push(ArrayRun {
                        kind: ArrayKind::Random,
                        phi,
                        re,
                        seed: Some(realisation),
                        requested_d_over_dx: 16.0,
                        particles: Some(30),
                        min_gap: Some(0.125),
                        min_gap_cells: Some(2.0),
                        mixture: None,
                        species: None,
                        packing_version: None,
                        d_over_dx: 16.0,
                        n_particles: 30,
                        f_drag: f_total * (1.0 - phi),
                        f_total,
                        marker_slip_max: 0.0,
                        steady: Some(true),
                        f_drag_ci95: Some(0.0),
                        prandtl: None,
                        nusselt: None,
                        nusselt_per_particle_sd: None,
                        steps: 0,
                        wall_s: 0.0,
                    });
                }
            }
        }
        let fit = fit_random_arrays(&runs).unwrap().coefficients;
        for ((name, v), (se, t)) in fit
            .names
            .iter()
            .zip(&fit.parameters)
            .zip(fit.standard_errors.iter().zip(truth))
        {
            assert!(
                (v - t).abs() < 3.0 * se,
                "seed {seed}: {name} = {v} ± {se}, truth {t}"
            );
        }
        runs[0].kind = ArrayKind::Sc;
        assert!(fit_random_arrays(&runs).is_err());
    }
}

/// A miniature ordered-array sweep: SC at φ = 0.125, Stokes and Re 10, D/h ≈ 6; the
/// Stokes point is compared with Zick & Homsy (measured +16.0 % at D/h 6.2, consistent
/// with +8.8 % at D/h 8 and the order 2.3 of the SC convergence study; band 20 %) and
/// no fit is attempted.
#[test]
fn miniature_sc_array_sweep_writes_its_files() {
    use closures::campaign::arrays::{run, ArrayKind, ArraysParams};
    let out = std::env::temp_dir().join(format!("ibmdem-arrays-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let params = ArraysParams {
        kind: ArrayKind::Sc,
        phi: vec![0.125],
        re: vec![0.0, 10.0],
        d_over_dx: 6.0,
        realisations: 1,
        particles: 30,
        min_gap: None,
        prandtl: None,
        mixture: None,
        out: out.clone(),
    };
    let r = run(&params, |_| {}).unwrap();
    assert_eq!(r.points.len(), 2);
    let stokes = &r.points[0];
    let k = stokes.reference_k.expect("Zick & Homsy at c = 0.125");
    eprintln!(
        "SC 0.125 D/h {:.2}: K {:.4} vs {k} ({:+.1} %)",
        stokes.d_over_dx,
        stokes.f_total,
        100.0 * (stokes.f_total / k - 1.0)
    );
    assert!(
        (stokes.f_total / k - 1.0).abs() < 0.2,
        "K = {}",
        stokes.f_total
    );
    assert!(r.points[1].f_drag > stokes.f_drag, "drag rises with Re");
    assert!(r.fit.is_none() && r.fit_note.is_some());
    for file in [
        "runs.json",
        "results.csv",
        "results.json",
        "arrays.svg",
        "report.md",
    ] {
        assert!(out.join(file).exists(), "{file}");
    }
    // A rerun matches the runs by the requested D/h (the actual one is 6.2) and skips them.
    let mut skipped = 0;
    run(&params, |p| {
        if let closures::campaign::Progress::Finished { skipped: true, .. } = p {
            skipped += 1
        }
    })
    .unwrap();
    assert_eq!(skipped, 2);
}

/// A miniature bidisperse sweep (φ 0.3, ratio 2, equal volume shares, 30 spheres, D/h 6,
/// Stokes, two packings): each point has both species, small first, with the
/// polydisperse laws, the bed mean is the volume-weighted species mean, `species.csv` and
/// the report's species table are written, no fit is attempted, and a rerun skips the
/// runs — while a different size ratio does not match them.
#[test]
fn miniature_bidisperse_sweep_compares_each_species() {
    use closures::campaign::arrays::{run, ArrayKind, ArraysParams};
    use ibm::arrays::BinaryMixture;
    let out = std::env::temp_dir().join(format!("ibmdem-bidisperse-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let params = ArraysParams {
        kind: ArrayKind::Bidisperse,
        phi: vec![0.3],
        re: vec![0.0],
        d_over_dx: 6.0,
        realisations: 2,
        particles: 30,
        min_gap: None,
        mixture: Some(BinaryMixture {
            size_ratio: 2.0,
            small_fraction: 0.5,
        }),
        prandtl: None,
        out: out.clone(),
    };
    let r = run(&params, |_| {}).unwrap();
    assert_eq!(r.points.len(), 1);
    let point = &r.points[0];
    assert_eq!(point.realisations, 2);
    let species = point.species.as_ref().unwrap();
    assert_eq!(species.len(), 2);
    assert!(species[0].diameter_ratio < 1.0 && species[1].diameter_ratio > 1.0);
    let bed: f64 = species
        .iter()
        .map(|s| s.volume_fraction * s.f_drag / s.diameter_ratio.powi(2))
        .sum();
    assert!(
        (bed / point.f_drag - 1.0).abs() < 1e-6,
        "{bed} vs {}",
        point.f_drag
    );
    for s in species {
        assert_eq!(s.laws.len(), 3);
        assert!(
            s.f_drag_sd > 0.0 && s.laws.iter().all(|(_, v)| *v > 0.0),
            "{s:?}"
        );
    }
    assert!(r.fit.is_none() && r.fit_note.as_ref().unwrap().contains("species"));
    assert!(std::fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("## Per species"));
    let csv = std::fs::read_to_string(out.join("species.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let mut skipped = 0;
    run(&params, |p| {
        if let closures::campaign::Progress::Finished { skipped: true, .. } = p {
            skipped += 1
        }
    })
    .unwrap();
    assert_eq!(skipped, 2);
    let other = ArraysParams {
        mixture: Some(BinaryMixture {
            size_ratio: 1.5,
            small_fraction: 0.5,
        }),
        realisations: 1,
        ..params
    };
    let mut rerun = 0;
    run(&other, |p| {
        if let closures::campaign::Progress::Finished { skipped: false, .. } = p {
            rerun += 1
        }
    })
    .unwrap();
    assert_eq!(rerun, 1);
}

/// `--target-error`: for C_d = C_d∞ (1 + 2 (D/h)^-2.3) the estimate from the pilot
/// resolutions recovers the error model exactly and picks the coarsest candidate below
/// the target; the bracket (order ± 0.3) contains the estimate.
#[test]
fn resolution_estimate_recovers_a_known_error_model() {
    use closures::campaign::drag_curve::estimate_resolution;
    let cd = |n: f64| 1.7 * (1.0 + 2.0 * n.powf(-2.3));
    let (n, estimate, range) = estimate_resolution([cd(6.0), cd(8.0)], 0.01);
    assert_eq!(
        n, 12.0,
        "2·10^-2.3 = 0.01002 misses 1 %, 2·12^-2.3 = 0.0065 meets it"
    );
    assert!(
        (estimate - 2.0 * 12f64.powf(-2.3)).abs() < 1e-12,
        "{estimate}"
    );
    assert!(range[0] <= estimate && estimate <= range[1], "{range:?}");
}

/// A miniature suspension sweep (two spheres at φ 0.1 and 0.2, D/h 6, Ga 10, 8 D/u_t):
/// every file is written, the comparison columns are filled, the laws' own settling
/// ratios fall with φ as Richardson–Zaki does, and a rerun skips both points while a
/// different Galileo number does not match them.
#[test]
fn miniature_suspension_sweep_writes_its_files() {
    use closures::campaign::suspension::{run, SuspensionParams};
    let out = std::env::temp_dir().join(format!("ibmdem-suspension-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let params = SuspensionParams {
        phi: vec![0.1, 0.2],
        galileo: 10.0,
        particles: 2,
        d_over_dx: 6.0,
        end_time: 8.0,
        averaging_start: 4.0,
        batches: 2,
        ..SuspensionParams::quick(out.clone())
    };
    let points = run(&params, |_| {}).unwrap();
    assert_eq!(points.len(), 2);
    for p in &points {
        eprintln!(
            "phi {}: V_s/u_t {:.4} ± {:.4}, R-Z {:.4}, F {:.3}, force ratio {:.4}, {} steps",
            p.run.phi,
            p.settling_ratio,
            p.settling_ratio_ci95,
            p.settling_ratio_richardson_zaki,
            p.run.drag_per_particle,
            p.run.force_ratio,
            p.run.steps
        );
        assert!(p.settling_ratio > 0.0 && p.settling_ratio < 1.0, "{p:?}");
        assert_eq!(p.laws.len(), 3);
        assert!(p
            .laws
            .iter()
            .all(|l| l.drag > 0.0 && l.settling_ratio < 1.0));
    }
    assert!(points[1].settling_ratio_richardson_zaki < points[0].settling_ratio_richardson_zaki);
    assert!(
        points[1].law("beetstra").unwrap().settling_ratio
            < points[0].law("beetstra").unwrap().settling_ratio
    );
    for file in [
        "runs.json",
        "results.csv",
        "results.json",
        "suspension.svg",
        "report.md",
        "series_phi0.1_ga10_ratio2_n2_dh6_seed1.csv",
        "series_phi0.2_ga10_ratio2_n2_dh6_seed1.csv",
    ] {
        assert!(out.join(file).exists(), "{file}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for column in [
        "phi",
        "settling_ratio",
        "drag_per_particle",
        "drag_beetstra",
        "settling_ratio_tenneti",
    ] {
        assert!(header.split(',').any(|c| c == column), "{column}: {header}");
    }
    let count = |params: &SuspensionParams, wanted: bool| {
        let mut n = 0;
        run(params, |p| {
            if let closures::campaign::Progress::Finished { skipped, .. } = p {
                n += (skipped == wanted) as usize
            }
        })
        .unwrap();
        n
    };
    assert_eq!(count(&params, true), 2);
    let other = SuspensionParams {
        galileo: 8.0,
        phi: vec![0.1],
        ..params
    };
    assert_eq!(count(&other, false), 1);
}

/// The particle–fluid–particle campaign at D/h 6 over two gaps: its files, a resolved
/// conductance within 3 % of the exact value in the box, the DEM models below the
/// resolved value (the lens omits the far field), a fitted lens that beats MFiX's, and a
/// rerun that reuses both runs.
#[test]
fn pfp_campaign_writes_its_files_fits_and_resumes() {
    use closures::campaign::pfp::{run, PfpParams};
    let dir = scratch("pfp");
    let params = PfpParams {
        gaps: vec![0.25, 0.5],
        d_over_dx: 6.0,
        ..PfpParams::quick(dir.clone())
    };
    let first = run(&params, |_| {}).unwrap();
    for name in [
        "runs.json",
        "results.csv",
        "results.json",
        "pfp.svg",
        "report.md",
    ] {
        assert!(dir.join(name).exists(), "{name} missing");
    }
    for p in &first.points {
        assert!(p.error.abs() < 0.03, "gap {}: error {}", p.run.gap, p.error);
        assert!(p.dem_mfix < p.resolved_unbounded);
    }
    let fit = first.fit.as_ref().unwrap();
    assert!(fit.rms_relative_error < fit.rms_relative_error_mfix);
    let mut skipped = 0;
    let again = run(&params, |p| {
        if let closures::campaign::Progress::Finished { skipped: true, .. } = p {
            skipped += 1;
        }
    })
    .unwrap();
    assert_eq!(skipped, 2);
    assert_eq!(
        again.points[0].run.conductance,
        first.points[0].run.conductance
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// With a Prandtl number the array campaign also gives Nu: the same as a direct
/// `periodic_array_heat` run, its laws beside it, a `nusselt.svg`, and a rerun at another
/// Pr that recomputes the run (Pr is part of the key).
#[test]
fn array_campaign_with_heat_matches_a_direct_run() {
    use closures::campaign::arrays::{run, ArrayKind, ArraysParams};
    let out = scratch("arrays-heat");
    let params = ArraysParams {
        kind: ArrayKind::Sc,
        phi: vec![0.125],
        re: vec![10.0],
        d_over_dx: 6.0,
        realisations: 1,
        particles: 30,
        min_gap: None,
        prandtl: Some(0.7),
        mixture: None,
        out: out.clone(),
    };
    let r = run(&params, |_| {}).unwrap();
    let direct = ibm::arrays::periodic_array_heat(
        ibm::arrays::Lattice::SimpleCubic,
        0.125,
        10.0,
        6.0,
        ibm::arrays::ViscousStepping::default(),
        Some(0.7),
    )
    .unwrap();
    assert_eq!(r.points[0].nusselt, Some(direct.heat.unwrap().nusselt));
    assert_eq!(r.points[0].nusselt_correlations.len(), 3);
    assert!(out.join("nusselt.svg").exists());
    assert!(std::fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("## Heat transfer"));
    let mut rerun = 0;
    let other = ArraysParams {
        prandtl: Some(2.0),
        ..params.clone()
    };
    let hotter = run(&other, |p| {
        if let Progress::Finished { skipped: false, .. } = p {
            rerun += 1
        }
    })
    .unwrap();
    assert_eq!(rerun, 1);
    assert!(hotter.points[0].nusselt.unwrap() > r.points[0].nusselt.unwrap());
    // Heat needs a flow.
    let stokes = ArraysParams {
        re: vec![0.0],
        ..params
    };
    assert!(run(&stokes, |_| {})
        .unwrap_err()
        .to_string()
        .contains("--pr"));
    std::fs::remove_dir_all(&out).ok();
}

/// The drag-curve campaign with a Prandtl number (`calibrate nusselt`): every point's Nu
/// equals a direct isolated-sphere run with heat, the heat files are written, and a rerun
/// at another Pr recomputes (the Pr is part of the resume key).
#[test]
fn nusselt_curve_matches_a_direct_run_and_keys_on_pr() {
    let out = scratch("nusselt-curve");
    let params = drag_curve::DragCurveParams {
        prandtl: Some(0.7),
        max_time: 12.0,
        ..miniature(out.clone(), vec![10.0])
    };
    let (_, points) = count_skipped(&params);
    let mut setup = ibm::isolated::IsolatedSetup::new(ibm::isolated::BodyKind::Sphere, 10.0, 6.0);
    setup.domain = params.domain;
    setup.upstream = params.upstream;
    setup.max_time = params.max_time;
    setup.prandtl = Some(0.7);
    let direct = ibm::isolated::IsolatedBody::new(setup)
        .unwrap()
        .run(|_, _| {})
        .unwrap();
    assert_eq!(points[0].nusselt, direct.nusselt);
    assert_eq!(
        points[0].nusselt_correlations.len(),
        drag_curve::NUSSELT_CORRELATIONS.len()
    );
    for name in ["nusselt.csv", "nusselt.svg"] {
        assert!(out.join(name).exists(), "{name} missing");
    }
    let (skipped, _) = count_skipped(&params);
    assert_eq!(skipped, 1);
    let other = drag_curve::DragCurveParams {
        prandtl: Some(2.0),
        ..params
    };
    let (skipped, hotter) = count_skipped(&other);
    assert_eq!(skipped, 0);
    assert!(hotter[0].nusselt > points[0].nusselt);
    std::fs::remove_dir_all(&out).ok();
}

/// `calibrate lift --mode spin` on three Re at D/h 6: every file written, each point
/// beside the three spin laws, the spin lift positive (Magnus) and falling with Re at
/// W = 0.5 (as every law does from Re 10 to 40), the Oesterlé-form fit with finite
/// standard errors; a rerun reuses every run.
#[test]
fn lift_campaign_writes_its_files_fits_and_resumes() {
    use closures::campaign::lift::{run_lift, LiftMode, LiftParams};
    let dir = scratch("lift");
    let params = LiftParams {
        re: vec![10.0, 20.0, 40.0],
        param: vec![0.5],
        d_over_dx: 6.0,
        ..LiftParams::quick(LiftMode::Spin, dir.clone())
    };
    let first = run_lift(&params, |_| {}).unwrap();
    for name in [
        "runs.json",
        "results.csv",
        "results.json",
        "lift.svg",
        "report.md",
    ] {
        assert!(dir.join(name).exists(), "{name} missing");
    }
    assert_eq!(first.points.len(), 3);
    for (p, q) in first.points.iter().zip(&first.points[1..]) {
        assert!(
            p.run.cl > q.run.cl && q.run.cl > 0.0,
            "{} then {}",
            p.run.cl,
            q.run.cl
        );
    }
    assert!(first.points.iter().all(|p| p.laws.len() == 3));
    let fit = first.fit.as_ref().expect(&first.fit_note);
    assert!(fit.standard_errors.iter().all(|s| s.is_finite()));
    let mut skipped = 0;
    let again = run_lift(&params, |p| {
        if let closures::campaign::Progress::Finished { skipped: true, .. } = p {
            skipped += 1;
        }
    })
    .unwrap();
    assert_eq!(skipped, 3);
    assert_eq!(again.points[0].run.cl, first.points[0].run.cl);
    std::fs::remove_dir_all(&dir).ok();
}

/// `calibrate torque` at D/h 4 (Re_ω up to 64): files written, T/T_Stokes above 1 and
/// rising with Re_ω, the Dennis–Singh–Ingham-form fit over the three points at Re_ω ≥ 32;
/// a duplicate Re_ω is refused naming the flag.
#[test]
fn torque_campaign_writes_its_files_and_fits() {
    use closures::campaign::lift::{run_torque, TorqueParams};
    let dir = scratch("torque");
    let params = TorqueParams {
        re_omega: vec![36.0, 50.0, 64.0],
        d_over_dx: 4.0,
        ..TorqueParams::quick(dir.clone())
    };
    let r = run_torque(&params, |_| {}).unwrap();
    for name in [
        "runs.json",
        "results.csv",
        "results.json",
        "torque.svg",
        "report.md",
    ] {
        assert!(dir.join(name).exists(), "{name} missing");
    }
    for (p, q) in r.points.iter().zip(&r.points[1..]) {
        assert!(
            1.0 < p.run.ratio && p.run.ratio < q.run.ratio,
            "{} then {}",
            p.run.ratio,
            q.run.ratio
        );
    }
    assert!(r.fit.is_some(), "{}", r.fit_note);
    let e = run_torque(
        &TorqueParams {
            re_omega: vec![36.0, 36.0],
            ..params
        },
        |_| {},
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("--re-omega"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
