//! Free and colliding particles: a sphere settling onto the floor of a closed box against
//! ten Cate et al. (2002). Reference: `validation/free_particles.toml`.

use super::{Case, Criterion, Result, Row, Tier};
use closures::reference::{value, values, File};
use ibm::particles::{settling, SettlingCase, SettlingReport};

pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "ten-cate-quick",
            tier: Tier::Quick,
            description: "sphere settling in a closed box, ten Cate E2, D/h 6 and 8 (Crank–Nicolson νΔt/h² = 1, stretched contacts): u_max error falls, Richardson value against the experiment",
            run: ten_cate_quick,
        },
        Case {
            name: "ten-cate",
            tier: Tier::Full,
            description: "ten Cate E1 and E2 at D/h 16: u_max against the experiment (issue 12: within 3 %); E2 at D/h 8, 12, 16 for speed against error",
            run: ten_cate_full,
        },
    ]
}

const TEN_CATE: &str = "ten Cate et al. (2002), Phys. Fluids 14:4012, Table 2";

/// ten Cate's case `case` (`e1`, `e2`) at D/h `d`, until `end_time` (s; None: default).
fn ten_cate(case: &str, d: f64, end_time: Option<f64>) -> Result<(SettlingReport, f64)> {
    let key = |k: &str| format!("ten_cate.{k}");
    let sub = |k: &str| format!("ten_cate.{case}.{k}");
    let size = values(File::FreeParticles, &key("box"))?;
    let setup = SettlingCase {
        diameter: value(File::FreeParticles, &key("diameter"))?,
        density: value(File::FreeParticles, &key("density"))?,
        box_size: [size[0], size[1], size[2]],
        gap: value(File::FreeParticles, &key("gap"))?,
        end_time,
        ..SettlingCase::ten_cate(
            value(File::FreeParticles, &sub("fluid_density"))?,
            value(File::FreeParticles, &sub("viscosity"))?,
            d,
        )
    };
    let r = settling(&setup, |_, _| {})?;
    Ok((r, value(File::FreeParticles, &sub("u_max"))?))
}

/// A row of run `r` with `value` (u_max unless an error is checked).
fn row(label: String, r: &SettlingReport, value: f64, criterion: Criterion) -> Row {
    Row::new(label, value, criterion, TEN_CATE)
        .resolution(format!(
            "D/h {}, {} steps, {} contacts",
            r.d_over_dx, r.steps, r.contacts
        ))
        .cells(r.cells.iter().product())
        .wall_s(r.wall_s)
}

fn ten_cate_quick() -> Result<Vec<Row>> {
    let grids = values(File::FreeParticles, "ten_cate_quick.d_over_dx")?;
    let end_time = value(File::FreeParticles, "ten_cate_quick.end_time")?;
    let tolerance = value(File::FreeParticles, "ten_cate.tolerance")?;
    let (coarse, reference) = ten_cate("e2", grids[0], Some(end_time))?;
    let (fine, _) = ten_cate("e2", grids[1], Some(end_time))?;
    let error = |r: &SettlingReport| (r.u_max / reference - 1.0).abs();
    // Second-order Richardson value from the pair.
    let ratio = (grids[1] / grids[0]).powi(2);
    let limit = fine.u_max + (fine.u_max - coarse.u_max) / (ratio - 1.0);
    Ok(vec![
        row(
            format!("u_max (m/s), E2, D/h {} (recorded)", grids[0]),
            &coarse,
            coarse.u_max,
            Criterion::recorded(Some(reference)),
        ),
        row(
            format!(
                "relative u_max error against the experiment, E2, D/h {} (at most D/h {}'s {:.4})",
                grids[1],
                grids[0],
                error(&coarse)
            ),
            &fine,
            error(&fine),
            Criterion::at_most(error(&coarse)),
        ),
        Row::new(
            format!(
                "u_max Richardson value (p = 2) from D/h {} and {} (m/s)",
                grids[0], grids[1]
            ),
            limit,
            Criterion::relative(reference, tolerance),
            TEN_CATE,
        )
        .resolution(format!("D/h {} and {}", grids[0], grids[1])),
    ])
}

fn ten_cate_full() -> Result<Vec<Row>> {
    let tolerance = value(File::FreeParticles, "ten_cate.tolerance")?;
    let mut rows = Vec::new();
    for case in ["e1", "e2"] {
        let (r, reference) = ten_cate(case, 16.0, None)?;
        rows.push(row(
            format!("u_max (m/s), {}, D/h 16", case.to_uppercase()),
            &r,
            r.u_max,
            Criterion::relative(reference, tolerance),
        ));
    }
    for d in [8.0, 12.0] {
        let (r, reference) = ten_cate("e2", d, None)?;
        rows.push(row(
            format!("u_max (m/s), E2, D/h {d} (speed against error)"),
            &r,
            r.u_max,
            Criterion::recorded(Some(reference)),
        ));
    }
    Ok(rows)
}
