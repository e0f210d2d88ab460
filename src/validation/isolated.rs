//! Isolated bodies in a uniform stream (inflow, convective outflow, free-slip sides): the
//! 2-D cylinder against Dennis & Chang (1970) and Williamson (1996), the sphere against
//! Fornberg (1988), the domain studies behind the default boxes, and the main job's
//! drag curve. References and tolerances: `validation/isolated_bodies.toml`.

use super::{Case, Criterion, Result, Row, Tier};
use closures::reference::{fornberg_cd, text, value, values, File};
use ibm::isolated::{BodyKind, IsolatedBody, IsolatedReport, IsolatedSetup};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "cylinder-steady",
            tier: Tier::Quick,
            description: "2-D cylinder at Re 20 and 40, D/h 8, 60 × 40 D: C_d against Dennis & Chang, symmetric steady wake",
            run: cylinder_steady,
        },
        Case {
            name: "cylinder-shedding",
            tier: Tier::Quick,
            description: "2-D cylinder at Re 100, D/h 8: Strouhal number against Williamson as the blockage falls from 8.3 % to 4.2 %",
            run: cylinder_shedding,
        },
        Case {
            name: "sphere-convergence",
            tier: Tier::Quick,
            description: "sphere at Re 100, D/h 6, 8, 10 in a compact 12 × 6 × 6 D box: observed order and Richardson limit against Fornberg",
            run: sphere_convergence,
        },
        Case {
            name: "sphere-stretched",
            tier: Tier::Quick,
            description: "sphere at Re 100, D/h 6, 12 × 6 × 6 D: the stretched grid (uniform core 1, 2.5, 1 D, growth 1.1) against the uniform grid of the same box",
            run: sphere_stretched,
        },
        Case {
            name: "stretched-targets",
            tier: Tier::Full,
            description: "issue-16 targets: the stretched sphere's domain at D/h 8 (15, 30, 60 D long), Re 100 at D/h 16 (sequenced from D/h 8) against Fornberg, the cylinder at Re 40 stretched vs uniform (D/h 8, 120 × 80 D) and at D/h 20",
            run: stretched_targets,
        },
        Case {
            name: "sphere-d16",
            tier: Tier::Full,
            description: "sphere at Re 100 (D/h 8, 12, 16) and Re 200 (D/h 16) in the default 15 × 10 × 10 D box against Fornberg (issue-4 acceptance)",
            run: sphere_d16,
        },
        Case {
            name: "domain-studies",
            tier: Tier::Full,
            description: "the default domains: sphere 15 × 10 × 10 vs 22 × 15 × 15 D, cylinder 120 × 80 vs 200 × 120 D and 60 × 40 vs 120 × 80 D",
            run: domain_studies,
        },
        Case {
            name: "cylinder-default-domain",
            tier: Tier::Full,
            description: "2-D cylinder at Re 20 and 40, D/h 8, in the default 120 × 80 D domain against Dennis & Chang",
            run: cylinder_default_domain,
        },
        Case {
            name: "cylinder-resolution",
            tier: Tier::Full,
            description: "2-D cylinder at Re 20, D/h 8 and 16, 60 × 40 D: C_d and the recirculation length converge",
            run: cylinder_resolution,
        },
        Case {
            name: "drag-curve-quick",
            tier: Tier::Full,
            description: "the main job (calibrate drag-curve --quick): C_d at Re 20, 100, 200 against Clift–Grace–Weber and Fornberg",
            run: drag_curve_quick,
        },
    ]
}

fn table(key: &str) -> Result<f64> {
    Ok(value(File::IsolatedBodies, key)?)
}

fn run(
    body: BodyKind,
    re: f64,
    d_over_dx: f64,
    domain: [f64; 3],
    upstream: f64,
) -> Result<IsolatedReport> {
    let mut setup = IsolatedSetup::new(body, re, d_over_dx);
    setup.domain = domain;
    setup.upstream = upstream;
    Ok(IsolatedBody::new(setup)?.run(|_, _| {})?)
}

fn box_name(r: &IsolatedReport) -> String {
    let d = r.setup.domain;
    match r.setup.body {
        BodyKind::Sphere => format!(
            "D/h {}, {} × {} × {} D",
            r.setup.d_over_dx, d[0], d[1], d[2]
        ),
        BodyKind::Cylinder => format!("D/h {}, {} × {} D", r.setup.d_over_dx, d[0], d[1]),
    }
}

fn row(
    quantity: impl Into<String>,
    value: f64,
    criterion: Criterion,
    source: &str,
    r: &IsolatedReport,
) -> Row {
    Row::new(quantity, value, criterion, source)
        .resolution(box_name(r))
        .cells(r.cells)
        .wall_s(r.wall_s)
}

fn dennis_chang(i: usize) -> Result<(f64, f64, f64)> {
    Ok((
        values(File::IsolatedBodies, "cylinder.re")?[i],
        values(File::IsolatedBodies, "cylinder.cd")?[i],
        values(File::IsolatedBodies, "cylinder.wake_length")?[i],
    ))
}

const DENNIS_CHANG: &str = "Dennis & Chang (1970)";
const FORNBERG: &str = "Fornberg (1988) (check)";

fn cylinder_steady() -> Result<Vec<Row>> {
    let tolerance = table("cylinder.tolerance_cd")?;
    let mut rows = Vec::new();
    for i in 0..2 {
        let (re, cd, wake) = dennis_chang(i)?;
        let r = run(BodyKind::Cylinder, re, 8.0, [60.0, 40.0, 0.0], 20.0)?;
        rows.push(row(
            format!("C_d, Re {re}"),
            r.cd,
            Criterion::relative(cd, tolerance),
            DENNIS_CHANG,
            &r,
        ));
        rows.push(row(
            format!("steady (1) or not (0), Re {re}"),
            if r.steady { 1.0 } else { 0.0 },
            Criterion::at_least(1.0),
            "a steady wake below Re ≈ 47",
            &r,
        ));
        rows.push(row(
            format!("|C_l| / C_d, Re {re}"),
            r.cl / r.cd,
            Criterion::at_most(1e-3),
            "a symmetric wake",
            &r,
        ));
        rows.push(row(
            format!("recirculation length / D, Re {re}"),
            r.wake_length,
            Criterion::recorded(Some(wake)),
            "Dennis & Chang (1970) L/a (check); converges slowly with D/h (full tier)",
            &r,
        ));
    }
    Ok(rows)
}

fn cylinder_shedding() -> Result<Vec<Row>> {
    let re = table("cylinder_shedding.re")?;
    let st_ref = table("cylinder_shedding.st")?;
    let source = "Williamson (1996)";
    let mut rows = Vec::new();
    let mut previous = None;
    for (domain, upstream) in [([24.0, 12.0, 0.0], 6.0), ([48.0, 24.0, 0.0], 12.0)] {
        let mut setup = IsolatedSetup::new(BodyKind::Cylinder, re, 8.0);
        setup.domain = domain;
        setup.upstream = upstream;
        setup.max_time = 150.0;
        let r = IsolatedBody::new(setup)?.run(|_, _| {})?;
        let st = r.st.unwrap_or(f64::NAN);
        let error = (st / st_ref - 1.0).abs();
        let blockage = format!("blockage {:.1} %", 100.0 * r.blockage);
        match previous {
            None => rows.push(row(
                format!("St, {blockage}"),
                st,
                Criterion::recorded(Some(st_ref)),
                source,
                &r,
            )),
            Some(coarse) => {
                rows.push(row(
                    format!("|St/St_W − 1|, {blockage} (St = {st:.4}; must fall below the smaller box's)"),
                    error,
                    Criterion::at_most(coarse),
                    source,
                    &r,
                ));
                rows.push(row(
                    format!("St, {blockage}"),
                    st,
                    Criterion::relative(st_ref, table("cylinder_shedding.tolerance_st")?),
                    source,
                    &r,
                ));
                rows.push(row(
                    "|mean C_l| / lift amplitude",
                    r.cl / r.cl_amplitude,
                    Criterion::at_most(0.05),
                    "a symmetric mean wake",
                    &r,
                ));
                rows.push(row(
                    "95 % half-width of mean C_d / C_d",
                    r.cd_ci95 / r.cd,
                    Criterion::at_most(0.01),
                    "batch means over whole lift periods",
                    &r,
                ));
            }
        }
        previous = Some(error);
    }
    Ok(rows)
}

fn sphere_convergence() -> Result<Vec<Row>> {
    let re = 100.0;
    let cd_ref =
        fornberg_cd(re).ok_or_else(|| super::Error::Reference("Fornberg C_d at Re 100".into()))?;
    let d = [6.0, 8.0, 10.0];
    let runs = [
        run(BodyKind::Sphere, re, d[0], [12.0, 6.0, 6.0], 4.0)?,
        run(BodyKind::Sphere, re, d[1], [12.0, 6.0, 6.0], 4.0)?,
        run(BodyKind::Sphere, re, d[2], [12.0, 6.0, 6.0], 4.0)?,
    ];
    let mut rows: Vec<Row> = runs
        .iter()
        .map(|r| {
            row(
                format!("C_d, Re 100 (steady: {})", r.steady),
                r.cd,
                Criterion::recorded(Some(cd_ref)),
                FORNBERG,
                r,
            )
        })
        .collect();
    // The compact box's own effect on C_d (domain studies) applied to the reference.
    let compact = cd_ref * (1.0 + table("sphere.compact_domain_effect")?);
    rows.extend(
        super::Study {
            quantity: "C_d, Re 100",
            d_over_dx: d,
            values: [runs[0].cd, runs[1].cd, runs[2].cd],
            reference: compact,
            min_order: table("sphere.min_order")?,
            tolerance: table("sphere.tolerance_compact_limit")?,
            source: "Fornberg (1988) (check) × 1.026, the compact box's domain effect",
            resolution: "D/h 6–10, 12 × 6 × 6 D".into(),
            cells: runs[2].cells,
            wall_s: runs.iter().map(|r| r.wall_s).sum(),
        }
        .rows(),
    );
    Ok(rows)
}

/// The stretched default set-up ([`IsolatedSetup::stretched`]) in `domain` with
/// `upstream` diameters and optional grid sequencing.
fn run_stretched(
    body: BodyKind,
    re: f64,
    d_over_dx: f64,
    domain: Option<([f64; 3], f64)>,
    coarse: Option<f64>,
    cfl: Option<f64>,
) -> Result<IsolatedReport> {
    let mut setup = IsolatedSetup::stretched(body, re, d_over_dx);
    setup.cfl = cfl.unwrap_or(setup.cfl);
    if let Some((domain, upstream)) = domain {
        setup.domain = domain;
        setup.upstream = upstream;
    }
    setup.coarse_d_over_dx = coarse;
    Ok(IsolatedBody::new(setup)?.run(|_, _| {})?)
}

fn sphere_stretched() -> Result<Vec<Row>> {
    let tolerance = table("stretched.tolerance_grid")?;
    let (domain, upstream) = ([12.0, 6.0, 6.0], 4.0);
    let uniform = run(BodyKind::Sphere, 100.0, 6.0, domain, upstream)?;
    // At the uniform set-up's CFL, so that only the cells differ.
    let cfl = Some(IsolatedSetup::new(BodyKind::Sphere, 100.0, 6.0).cfl);
    let stretched = run_stretched(
        BodyKind::Sphere,
        100.0,
        6.0,
        Some((domain, upstream)),
        None,
        cfl,
    )?;
    Ok(vec![
        row(
            format!(
                "C_d, Re 100, stretched ({} cells; uniform {} cells: C_d {:.5})",
                stretched.cells, uniform.cells, uniform.cd
            ),
            stretched.cd,
            Criterion::relative(uniform.cd, tolerance),
            "the uniform grid of the same box and core resolution",
            &stretched,
        ),
        row(
            "marker slip max / U, stretched",
            stretched.marker_slip_max,
            Criterion::recorded(Some(uniform.marker_slip_max)),
            "the uniform grid's (the body sees the same core cells; no physical bound)",
            &stretched,
        ),
    ])
}

fn stretched_targets() -> Result<Vec<Row>> {
    let domain_tolerance = table("stretched.tolerance_domain")?;
    let mut rows = Vec::new();
    // The sphere's domain at D/h 8: 15 × 10 × 10, 30 × 20 × 20 (the default), 60 × 40 × 40 D.
    let boxes = [
        ([15.0, 10.0, 10.0], 5.0),
        ([30.0, 20.0, 20.0], 10.0),
        ([60.0, 40.0, 40.0], 20.0),
    ];
    let runs = boxes
        .iter()
        .map(|&b| run_stretched(BodyKind::Sphere, 100.0, 8.0, Some(b), None, None))
        .collect::<Result<Vec<_>>>()?;
    let largest = runs[2].cd;
    for (i, r) in runs.iter().enumerate().take(2) {
        let criterion = if i == 1 {
            Criterion::relative(largest, domain_tolerance)
        } else {
            Criterion::recorded(Some(largest))
        };
        rows.push(row(
            format!("C_d, Re 100, against the 60 × 40 × 40 D box (C_d {largest:.5})"),
            r.cd,
            criterion,
            "the same stretched run in a 60 × 40 × 40 D box",
            r,
        ));
    }
    let cd100 =
        fornberg_cd(100.0).ok_or_else(|| super::Error::Reference("Fornberg Re 100".into()))?;
    let fine = run_stretched(BodyKind::Sphere, 100.0, 16.0, None, Some(8.0), None)?;
    rows.push(row(
        format!(
            "C_d, Re 100, D/h 16 stretched, sequenced from D/h 8 ({:.0} s in all)",
            fine.wall_s
        ),
        fine.cd,
        Criterion::relative(cd100, table("stretched.tolerance_d16")?),
        FORNBERG,
        &fine,
    ));
    // The cylinder: stretched against uniform in the default 120 × 80 D box, then D/h 20.
    let (re, cd, _) = dennis_chang(1)?;
    let uniform = run(BodyKind::Cylinder, re, 8.0, [120.0, 80.0, 0.0], 40.0)?;
    let cfl = Some(IsolatedSetup::new(BodyKind::Cylinder, re, 8.0).cfl);
    let stretched = run_stretched(BodyKind::Cylinder, re, 8.0, None, None, cfl)?;
    rows.push(row(
        format!(
            "C_d, Re 40, D/h 8 stretched (uniform 120 × 80 D: {:.5})",
            uniform.cd
        ),
        stretched.cd,
        Criterion::relative(uniform.cd, table("stretched.tolerance_cylinder")?),
        "the uniform 120 × 80 D grid at the same D/h",
        &stretched,
    ));
    let fine = run_stretched(BodyKind::Cylinder, re, 20.0, None, None, None)?;
    rows.push(row(
        format!("C_d, Re 40, D/h 20 stretched ({:.0} s)", fine.wall_s),
        fine.cd,
        Criterion::recorded(Some(cd)),
        DENNIS_CHANG,
        &fine,
    ));
    Ok(rows)
}

fn sphere_d16() -> Result<Vec<Row>> {
    let tolerance = table("sphere.tolerance_d16")?;
    let domain = [15.0, 10.0, 10.0];
    let mut rows = Vec::new();
    let cd100 =
        fornberg_cd(100.0).ok_or_else(|| super::Error::Reference("Fornberg Re 100".into()))?;
    let d = [8.0, 12.0, 16.0];
    let mut runs = Vec::new();
    for &n in &d {
        runs.push(run(BodyKind::Sphere, 100.0, n, domain, 5.0)?);
    }
    for (i, r) in runs.iter().enumerate() {
        let criterion = if i == 2 {
            Criterion::relative(cd100, tolerance)
        } else {
            Criterion::recorded(Some(cd100))
        };
        rows.push(row(
            format!(
                "C_d, Re 100 (wake {:.3} D, {} steps)",
                r.wake_length, r.steps
            ),
            r.cd,
            criterion,
            FORNBERG,
            r,
        ));
    }
    rows.extend(
        super::Study {
            quantity: "C_d, Re 100",
            d_over_dx: d,
            values: [runs[0].cd, runs[1].cd, runs[2].cd],
            reference: cd100,
            min_order: table("sphere.min_order")?,
            tolerance,
            source: FORNBERG,
            resolution: "D/h 8–16, 15 × 10 × 10 D".into(),
            cells: runs[2].cells,
            wall_s: runs.iter().map(|r| r.wall_s).sum(),
        }
        .rows(),
    );
    let cd200 =
        fornberg_cd(200.0).ok_or_else(|| super::Error::Reference("Fornberg Re 200".into()))?;
    let r = run(BodyKind::Sphere, 200.0, 16.0, domain, 5.0)?;
    rows.push(row(
        format!("C_d, Re 200 (wake {:.3} D)", r.wake_length),
        r.cd,
        Criterion::relative(cd200, tolerance),
        FORNBERG,
        &r,
    ));
    Ok(rows)
}

fn domain_studies() -> Result<Vec<Row>> {
    let tolerance = table("domain.tolerance")?;
    let mut rows = Vec::new();
    let pairs: [(BodyKind, f64, [f64; 3], f64, [f64; 3], f64, bool); 3] = [
        (
            BodyKind::Sphere,
            100.0,
            [15.0, 10.0, 10.0],
            5.0,
            [22.0, 15.0, 15.0],
            7.5,
            true,
        ),
        (
            BodyKind::Cylinder,
            20.0,
            [120.0, 80.0, 0.0],
            40.0,
            [200.0, 120.0, 0.0],
            60.0,
            true,
        ),
        (
            BodyKind::Cylinder,
            20.0,
            [60.0, 40.0, 0.0],
            20.0,
            [120.0, 80.0, 0.0],
            40.0,
            false,
        ),
    ];
    for (body, re, small, up_small, large, up_large, checked) in pairs {
        let a = run(body, re, 8.0, small, up_small)?;
        let b = run(body, re, 8.0, large, up_large)?;
        let criterion = if checked {
            Criterion::relative(b.cd, tolerance)
        } else {
            Criterion::recorded(Some(b.cd))
        };
        rows.push(
            Row::new(
                format!("C_d in {} vs the larger {}", box_name(&a), box_name(&b)),
                a.cd,
                criterion,
                "the same run in the larger domain",
            )
            .resolution(box_name(&a))
            .cells(b.cells)
            .wall_s(a.wall_s + b.wall_s),
        );
    }
    Ok(rows)
}

fn cylinder_default_domain() -> Result<Vec<Row>> {
    let tolerance = table("cylinder.tolerance_default_domain")?;
    let mut rows = Vec::new();
    for i in 0..2 {
        let (re, cd, wake) = dennis_chang(i)?;
        let r = run(BodyKind::Cylinder, re, 8.0, [120.0, 80.0, 0.0], 40.0)?;
        rows.push(row(
            format!("C_d, Re {re}"),
            r.cd,
            Criterion::relative(cd, tolerance),
            DENNIS_CHANG,
            &r,
        ));
        rows.push(row(
            format!("recirculation length / D, Re {re}"),
            r.wake_length,
            Criterion::recorded(Some(wake)),
            "Dennis & Chang (1970) (check)",
            &r,
        ));
    }
    Ok(rows)
}

fn cylinder_resolution() -> Result<Vec<Row>> {
    let (re, cd, wake) = dennis_chang(0)?;
    let coarse = run(BodyKind::Cylinder, re, 8.0, [60.0, 40.0, 0.0], 20.0)?;
    let fine = run(BodyKind::Cylinder, re, 16.0, [60.0, 40.0, 0.0], 20.0)?;
    let e = |v: f64, r: f64| (v / r - 1.0).abs();
    Ok(vec![
        row(
            "C_d, Re 20",
            coarse.cd,
            Criterion::recorded(Some(cd)),
            DENNIS_CHANG,
            &coarse,
        ),
        row(
            format!(
                "|C_d/C_d,DC − 1|, Re 20 (C_d = {:.4}; must fall below D/h 8's)",
                fine.cd
            ),
            e(fine.cd, cd),
            Criterion::at_most(e(coarse.cd, cd)),
            DENNIS_CHANG,
            &fine,
        ),
        row(
            "recirculation length / D, Re 20",
            coarse.wake_length,
            Criterion::recorded(Some(wake)),
            "Dennis & Chang (1970) (check)",
            &coarse,
        ),
        row(
            format!(
                "|L/L_DC − 1|, Re 20 (L = {:.3} D; must fall below D/h 8's)",
                fine.wake_length
            ),
            e(fine.wake_length, wake),
            Criterion::at_most(e(coarse.wake_length, wake)),
            "Dennis & Chang (1970) (check)",
            &fine,
        ),
    ])
}

fn drag_curve_quick() -> Result<Vec<Row>> {
    use closures::campaign::drag_curve::{self, DragCurveParams};
    let out =
        std::env::temp_dir().join(format!("ibmdem-validate-drag-curve-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    // The main job's grid: stretched (the CLI default).
    let params = DragCurveParams::quick(out.clone()).stretched();
    let result = drag_curve::run(&params, |_| {});
    let _ = std::fs::remove_dir_all(&out);
    let source = text(File::IsolatedBodies, "sphere.quick_campaign_source")?;
    // The main job's figures, reproduced; their accuracy is what the sphere cases check.
    Ok(result?
        .iter()
        .map(|p| {
            let (reference, name) = match p.reference {
                Some(f) => (f, FORNBERG),
                None => (
                    p.correlation("clift-grace-weber").unwrap_or(f64::NAN),
                    "Clift, Grace & Weber (1978)",
                ),
            };
            Row::new(
                format!("C_d, Re {} (main job)", p.re),
                p.cd,
                Criterion::recorded(Some(reference)),
                format!("{name}; {source}"),
            )
            .resolution(format!(
                "D/h {}, {} × {} × {} D stretched",
                p.d_over_dx, p.domain[0], p.domain[1], p.domain[2]
            ))
            .cells(p.cells)
            .wall_s(p.wall_s)
        })
        .collect())
}
