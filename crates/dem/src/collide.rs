//! A single impact: two equal spheres approaching with relative speed V at angle θ from
//! the line of centres, or one sphere hitting a wall at speed V at θ from the wall
//! normal; no gravity, no initial rotation. Measures what `ibmdem dem collide` reports.

use crate::contact::ContactModel;
use crate::error::Result;
use crate::heat::ConductionModel;
use crate::material::Material;
use crate::system::{point_velocity, DemParams, DemSystem};
use crate::wall::Wall;
use serde::Serialize;

#[derive(Clone, Copy, Debug)]
pub struct Impact {
    pub radius: f64,
    pub material: Material,
    /// Wall material (the sphere's when None); a wall impact when `wall` is true.
    pub wall: bool,
    pub wall_material: Option<Material>,
    pub contact: ContactModel,
    /// Relative (pair) or impact (wall) speed (m/s).
    pub speed: f64,
    /// Angle from the line of centres / the wall normal (degrees).
    pub angle_deg: f64,
    pub conduction: Option<ConductionModel>,
    /// Temperatures of sphere 1 and sphere 2 (or the wall) (K).
    pub temperatures: (f64, f64),
    /// Δt (s); None: the contact time over 2000.
    pub time_step: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ImpactResult {
    /// Duration of positive overlap (s), the crossings interpolated within a step.
    pub contact_time: f64,
    pub max_overlap: f64,
    /// −(normal relative velocity after)/(before) along the line of centres at separation.
    pub restitution_normal: f64,
    /// Tangential velocity of the contact point after/before (rotation included).
    pub tangential_ratio: f64,
    pub velocity_after: Vec<[f64; 3]>,
    pub spin_after: Vec<[f64; 3]>,
    /// Heat from sphere 1 to sphere 2 (or the wall) (J).
    pub heat_transferred: f64,
    pub time_step: f64,
    pub steps: u64,
}

/// Relative normal and tangential contact-point velocity of the pair (or sphere–wall).
fn contact_velocity(sys: &DemSystem, wall: bool) -> (f64, [f64; 3]) {
    let p = &sys.particles;
    let (n, vr) = if wall {
        // Contact point at −R n on the floor's normal n = +z.
        (
            [0.0, 0.0, 1.0],
            point_velocity(
                p.velocity[0],
                p.angular_velocity[0],
                [0.0, 0.0, -p.radius[0]],
            ),
        )
    } else {
        let d = [0, 1, 2].map(|k| p.position[0][k] - p.position[1][k]);
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let n = d.map(|v| v / l);
        let a = point_velocity(
            p.velocity[0],
            p.angular_velocity[0],
            n.map(|v| -p.radius[0] * v),
        );
        let b = point_velocity(
            p.velocity[1],
            p.angular_velocity[1],
            n.map(|v| p.radius[1] * v),
        );
        (n, [a[0] - b[0], a[1] - b[1], a[2] - b[2]])
    };
    let vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
    let vt = [vr[0] - vn * n[0], vr[1] - vn * n[1], vr[2] - vn * n[2]];
    (vn, vt)
}

fn overlap(sys: &DemSystem, wall: bool) -> f64 {
    let p = &sys.particles;
    if wall {
        p.radius[0] - p.position[0][2]
    } else {
        let d: f64 = (0..3)
            .map(|k| (p.position[0][k] - p.position[1][k]).powi(2))
            .sum::<f64>()
            .sqrt();
        p.radius[0] + p.radius[1] - d
    }
}

pub fn run(imp: &Impact) -> Result<ImpactResult> {
    let mut materials = vec![imp.material];
    let wall_material = if imp.wall {
        materials.push(imp.wall_material.unwrap_or(imp.material));
        1
    } else {
        0
    };
    // Δt: resolve the elastic Hertz contact time 2000-fold unless given.
    let pair = crate::material::PairMaterial::new(&materials[0], &materials[wall_material]);
    let mass = imp.material.density * 4.0 / 3.0 * std::f64::consts::PI * imp.radius.powi(3);
    let (r_star, m_star) = if imp.wall {
        (imp.radius, mass)
    } else {
        (imp.radius / 2.0, mass / 2.0)
    };
    let theta = imp.angle_deg.to_radians();
    let vn0 = imp.speed * theta.cos();
    let tc_guess = crate::hertz::contact_time(pair.e_star, r_star, m_star, vn0.max(1e-9));
    let dt = imp.time_step.unwrap_or(tc_guess / 2000.0);
    let params = DemParams {
        contact: imp.contact,
        time_step: Some(dt),
        conduction: imp.conduction,
        ..Default::default()
    };
    let mut sys = DemSystem::new(materials, params)?;
    let r = imp.radius;
    if imp.wall {
        sys.add_particle(
            [0.0, 0.0, r],
            [imp.speed * theta.sin(), 0.0, -imp.speed * theta.cos()],
            r,
            0,
        )?;
        sys.add_wall(Wall {
            temperature: imp.temperatures.1,
            ..Wall::floor(0.0, wall_material)
        })?;
    } else {
        let v = 0.5 * imp.speed;
        sys.add_particle(
            [-r, 0.0, 0.0],
            [v * theta.cos(), v * theta.sin(), 0.0],
            r,
            0,
        )?;
        sys.add_particle(
            [r, 0.0, 0.0],
            [-v * theta.cos(), -v * theta.sin(), 0.0],
            r,
            0,
        )?;
        sys.particles.temperature[1] = imp.temperatures.1;
    }
    sys.particles.temperature[0] = imp.temperatures.0;
    sys.initialise()?;
    let heat_content = |s: &DemSystem| {
        s.particles.mass[0] * imp.material.heat_capacity * s.particles.temperature[0]
    };
    let q0 = heat_content(&sys);
    let (vn_before, vt_before) = contact_velocity(&sys, imp.wall);
    let mut max_overlap: f64 = 0.0;
    let mut previous = overlap(&sys, imp.wall);
    let mut start = None;
    let mut end = None;
    let limit = (50.0 * tc_guess / dt) as u64 + 10_000;
    while sys.steps() < limit {
        sys.step()?;
        let o = overlap(&sys, imp.wall);
        max_overlap = max_overlap.max(o);
        if start.is_none() && o > 0.0 {
            // Crossing between the previous and this step (linear interpolation).
            start = Some(sys.time() - dt * o / (o - previous.min(0.0)).max(f64::MIN_POSITIVE));
        }
        if start.is_some() && o <= 0.0 {
            end = Some(sys.time() - dt * (-o) / (previous - o).max(f64::MIN_POSITIVE));
            break;
        }
        previous = o;
    }
    let (vn_after, vt_after) = contact_velocity(&sys, imp.wall);
    let n = sys.particles.len();
    Ok(ImpactResult {
        contact_time: end.unwrap_or(f64::NAN) - start.unwrap_or(0.0),
        max_overlap,
        restitution_normal: -vn_after / vn_before,
        tangential_ratio: {
            let b2 = vt_before.iter().map(|v| v * v).sum::<f64>();
            if b2 > 0.0 {
                vt_after
                    .iter()
                    .zip(&vt_before)
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    / b2
            } else {
                0.0
            }
        },
        velocity_after: sys.particles.velocity[..n].to_vec(),
        spin_after: sys.particles.angular_velocity[..n].to_vec(),
        heat_transferred: q0 - heat_content(&sys),
        time_step: dt,
        steps: sys.steps(),
    })
}
