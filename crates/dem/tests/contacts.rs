//! DEM validation against closed forms (reference README §8).

use dem::collide::{run, Impact};
use dem::contact::{ContactModel, HertzMindlin, Hooke, HookeStiffness};
use dem::heat::{self, ConductionModel};
use dem::hertz;
use dem::material::{Material, PairMaterial};

fn glass(e: f64) -> Material {
    Material {
        density: 2000.0,
        young: 5e7,
        poisson: 0.25,
        restitution: e,
        friction: 0.2,
        conductivity: 2.0,
        heat_capacity: 700.0,
        ..Material::default()
    }
}

fn impact(e: f64, speed: f64, wall: bool) -> Impact {
    Impact {
        radius: 2e-3,
        material: glass(e),
        wall,
        wall_material: None,
        contact: ContactModel::HertzMindlin(HertzMindlin::default()),
        speed,
        angle_deg: 0.0,
        conduction: None,
        temperatures: (350.0, 300.0),
        time_step: None,
    }
}

/// Elastic Hertz: contact time and maximum overlap within 1e-3 of the closed forms at
/// Δt ≤ t_c/1000; kinetic energy conserved.
#[test]
fn elastic_hertz_matches_closed_forms() {
    for wall in [false, true] {
        for speed in [0.1, 1.0, 5.0] {
            let imp = impact(1.0, speed, wall);
            let m = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * 8e-9;
            let (r_star, m_star) = if wall { (2e-3, m) } else { (1e-3, m / 2.0) };
            let pair = PairMaterial::new(&imp.material, &imp.material);
            let tc = hertz::contact_time(pair.e_star, r_star, m_star, speed);
            let dmax = hertz::max_overlap(pair.e_star, r_star, m_star, speed);
            let r = run(&Impact {
                time_step: Some(tc / 1000.0),
                ..imp
            })
            .unwrap();
            assert!(
                (r.contact_time / tc - 1.0).abs() < 1e-3,
                "wall {wall} v {speed}: t_c {} vs {tc}",
                r.contact_time
            );
            assert!(
                (r.max_overlap / dmax - 1.0).abs() < 1e-3,
                "wall {wall} v {speed}: δ {} vs {dmax}",
                r.max_overlap
            );
            assert!(
                (r.restitution_normal - 1.0).abs() < 1e-4,
                "elastic e = {}",
                r.restitution_normal
            );
        }
    }
}

/// Restitution returned equals the input for e ∈ {0.1, 0.5, 0.9, 1.0} at several speeds.
#[test]
fn hertz_restitution_is_the_input_at_every_speed() {
    for e in [0.1, 0.5, 0.9, 1.0] {
        for speed in [0.05, 0.5, 3.0] {
            for wall in [false, true] {
                let r = run(&impact(e, speed, wall)).unwrap();
                assert!(
                    (r.restitution_normal - e).abs() < 1e-3,
                    "e = {e}, v = {speed}, wall {wall}: {}",
                    r.restitution_normal
                );
            }
        }
    }
    // Clipping the attraction changes e (documented option): it rises above the input.
    let r = run(&Impact {
        contact: ContactModel::HertzMindlin(HertzMindlin {
            clip_attraction: true,
        }),
        ..impact(0.5, 1.0, false)
    })
    .unwrap();
    assert!(
        r.restitution_normal > 0.5 + 1e-3,
        "clipped e = {}",
        r.restitution_normal
    );
}

/// Linear spring–dashpot from (e, t_c): analytic contact time and restitution.
#[test]
fn linear_spring_dashpot_matches_theory() {
    for e in [0.3, 0.8, 1.0] {
        let tc = 1e-4;
        let imp = Impact {
            contact: ContactModel::Hooke(Hooke {
                stiffness: HookeStiffness::ContactTime(tc),
            }),
            time_step: Some(tc / 2000.0),
            ..impact(e, 1.0, false)
        };
        let r = run(&imp).unwrap();
        assert!(
            (r.contact_time / tc - 1.0).abs() < 1e-3,
            "t_c {}",
            r.contact_time
        );
        assert!(
            (r.restitution_normal - e).abs() < 1e-3,
            "e {}",
            r.restitution_normal
        );
    }
    // Characteristic-velocity stiffness: the maximum overlap at that speed equals Hertz's.
    let v = 2.0;
    let imp = Impact {
        contact: ContactModel::Hooke(Hooke {
            stiffness: HookeStiffness::CharacteristicVelocity(v),
        }),
        ..impact(1.0, v, false)
    };
    let r = run(&imp).unwrap();
    let pair = PairMaterial::new(&imp.material, &imp.material);
    let m = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * 8e-9;
    let dmax = hertz::max_overlap(pair.e_star, 1e-3, m / 2.0, v);
    assert!(
        (r.max_overlap / dmax - 1.0).abs() < 1e-3,
        "{} vs {dmax}",
        r.max_overlap
    );
}

/// Oblique wall impact: gross sliding reproduces rigid-body theory (tangential velocity
/// ratio 1 − 3.5μ(1+e) v_n/v_t and spin 5μ(1+e)v_n/(2R)) within 1 %; the sticking regime
/// shows the tangential-compliance reversal (negative tangential ratio).
#[test]
fn oblique_impact_sliding_and_sticking() {
    let (mu, e, speed, r) = (0.2, 0.7, 1.0, 2e-3);
    // Well inside gross sliding (v_t/v_n ≥ 2 × 3.5μ(1+e)): nearer the threshold the
    // elastic unloading of the tangential spring at the end of contact, absent from the
    // rigid-body theory, is a growing fraction of the small final tangential velocity
    // (1.6 % at 65°).
    for angle in [70.0f64, 78.0, 85.0] {
        let (vn, vt) = (
            speed * angle.to_radians().cos(),
            speed * angle.to_radians().sin(),
        );
        assert!(vt / vn > 3.5 * mu * (1.0 + e));
        let res = run(&Impact {
            angle_deg: angle,
            ..impact(e, speed, true)
        })
        .unwrap();
        let ratio = 1.0 - 3.5 * mu * (1.0 + e) * vn / vt;
        assert!(
            (res.tangential_ratio / ratio - 1.0).abs() < 1e-2,
            "{angle}°: ratio {} vs {ratio}",
            res.tangential_ratio
        );
        let spin = 2.5 * mu * (1.0 + e) * vn / r;
        let w = res.spin_after[0][1].abs();
        assert!(
            (w / spin - 1.0).abs() < 1e-2,
            "{angle}°: spin {w} vs {spin}"
        );
    }
    // A sliding pair: the line of centres turns during a soft contact, so the rigid-body
    // ratio is only approximate there; momentum is conserved exactly.
    let res = run(&Impact {
        angle_deg: 70.0,
        ..impact(e, speed, false)
    })
    .unwrap();
    for k in 0..3 {
        assert!((res.velocity_after[0][k] + res.velocity_after[1][k]).abs() < 1e-12);
    }
    // Below the sliding threshold (here 50°) the contact sticks over part of the impact
    // and the tangential compliance reverses the contact-point velocity (Maw, Barber &
    // Fawcett 1976): measured ratio +0.29 at 5°, −0.21 at 32°, back towards 0 at 45°.
    let res = run(&Impact {
        angle_deg: 32.0,
        ..impact(e, speed, true)
    })
    .unwrap();
    assert!(
        res.tangential_ratio < -0.1,
        "partial-slip ratio {}",
        res.tangential_ratio
    );
    let res = run(&Impact {
        angle_deg: 5.0,
        ..impact(e, speed, true)
    })
    .unwrap();
    assert!(
        res.tangential_ratio > 0.2,
        "near-normal ratio {}",
        res.tangential_ratio
    );
}

/// Static contact between two particles: the temperature difference decays as the exact
/// exponential exp(−H t (1/C₁ + 1/C₂)) with H = 4 k_eff a.
#[test]
fn static_conduction_matches_exponential() {
    use dem::system::{DemParams, DemSystem};
    let mat = glass(0.5);
    let params = DemParams {
        conduction: Some(ConductionModel::BatchelorOBrien),
        time_step: Some(1e-6),
        ..Default::default()
    };
    let mut sys = DemSystem::new(vec![mat], params).unwrap();
    let (r, overlap) = (2e-3, 2e-6);
    sys.add_particle([-r + overlap / 2.0, 0.0, 0.0], [0.0; 3], r, 0)
        .unwrap();
    sys.add_particle([r - overlap / 2.0, 0.0, 0.0], [0.0; 3], r, 0)
        .unwrap();
    sys.particles.temperature = vec![350.0, 300.0];
    sys.initialise().unwrap();
    // Hold the pair still (the elastic push would separate it): reset the velocities.
    let steps = 2000;
    for _ in 0..steps {
        sys.step().unwrap();
        sys.particles.velocity = vec![[0.0; 3]; 2];
        sys.particles.position = vec![
            [-r + overlap / 2.0, 0.0, 0.0],
            [r - overlap / 2.0, 0.0, 0.0],
        ];
    }
    let m = sys.particles.mass[0];
    let c = m * mat.heat_capacity;
    let a = (r / 2.0 * overlap).sqrt();
    let h = heat::batchelor_obrien(mat.conductivity, mat.conductivity, a);
    let t = sys.time();
    let expected = 50.0 * (-h * t * 2.0 / c).exp();
    let got = sys.particles.temperature[0] - sys.particles.temperature[1];
    assert!(
        (got / expected - 1.0).abs() < 1e-6,
        "ΔT {got} vs {expected}"
    );
}

/// One elastic collision under Sun & Chen conduction transfers the Sun & Chen amount.
#[test]
fn collision_transfers_the_sun_chen_heat() {
    for (model, c_prime) in [
        (ConductionModel::SunChen, None),
        (ConductionModel::ZhouYuHorio, Some(())),
    ] {
        let imp = Impact {
            conduction: Some(model),
            ..impact(1.0, 1.0, false)
        };
        let r = run(&imp).unwrap();
        let pair = PairMaterial::new(&imp.material, &imp.material);
        let m = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * 8e-9;
        let tc = hertz::contact_time(pair.e_star, 1e-3, m / 2.0, 1.0);
        let a = hertz::max_contact_radius(pair.e_star, 1e-3, m / 2.0, 1.0);
        let cp = match model {
            ConductionModel::ZhouYuHorio => {
                heat::zhou_yu_horio_c_prime(&imp.material, &imp.material, tc, a)
            }
            _ => heat::SUN_CHEN_C_PRIME,
        };
        let expected = heat::impact_heat_per_kelvin(cp, a, tc, &imp.material, &imp.material) * 50.0;
        // ΔT falls slightly during the contact; the transferred heat stays within 1e-3.
        assert!(
            (r.heat_transferred / expected - 1.0).abs() < 1e-3,
            "{model:?}: {} vs {expected}",
            r.heat_transferred
        );
    }
}

#[test]
fn bad_input_is_refused() {
    use dem::system::{DemParams, DemSystem};
    let bad = Material {
        young: -1.0,
        ..glass(0.5)
    };
    assert!(DemSystem::new(vec![bad], DemParams::default()).is_err());
    assert!(DemSystem::new(
        vec![Material {
            restitution: 0.0,
            ..glass(0.5)
        }],
        DemParams::default()
    )
    .is_err());
    // A time step too large for the stiffest contact, with the limit named.
    let mut sys = DemSystem::new(
        vec![dem::settle::material()],
        DemParams {
            time_step: Some(5e-5),
            ..Default::default()
        },
    )
    .unwrap();
    sys.add_particle([0.0; 3], [0.0; 3], 1e-3, 0).unwrap();
    let e = sys.initialise().unwrap_err().to_string();
    assert!(e.contains("Rayleigh"), "{e}");
    // The settling benchmark's Δt = 1e-5 s (≈ 12 % of its Rayleigh time) is accepted.
    let rayleigh = dem::settle::material().rayleigh_time(1e-3);
    assert!((0.11..0.13).contains(&(1e-5 / rayleigh)));
    let mut sys = DemSystem::new(
        vec![dem::settle::material()],
        DemParams {
            time_step: Some(1e-5),
            ..Default::default()
        },
    )
    .unwrap();
    sys.add_particle([0.0; 3], [0.0; 3], 1e-3, 0).unwrap();
    sys.initialise().unwrap();
}
