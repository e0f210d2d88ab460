//! Soft-sphere contacts of free bodies, with each other (across periodic faces too) and
//! with the no-slip faces of the box, through the `dem` crate's contact laws and
//! integrator — one implementation of the contact mechanics, not a copy.
//!
//! Each RK3 stage holds the hydrodynamic load (plus the buoyant weight) of every free
//! body constant and advances the bodies through `dem` sub-steps over the stage (Kempe &
//! Fröhlich 2012; Costa et al. 2015), so the fluid's Δt never shrinks for a collision:
//!
//! - [`ContactMode::Real`]: the material's own law and stiffness; the sub-step is the
//!   contact time scale over `substeps_per_contact` (the linear contact's duration, or
//!   the Rayleigh time for Hertz–Mindlin, which is shorter than the contact);
//! - [`ContactMode::Stretched`]: a linear spring–dashpot whose contact lasts
//!   `contact_steps` fluid steps (Costa et al. 2015, default N = 8), with stiffness and
//!   damping from the dry restitution e: k_n = m*(π² + ln² e)/T_n², η_n = −2 m* ln e/T_n,
//!   T_n = N Δt (Δt the fluid step of the first stage, so a run with a fixed Δt keeps one
//!   contact law), m* = m₁m₂/(m₁ + m₂) for a pair, m against a wall. A body resting on a
//!   wall compresses this spring by its buoyant weight over k_n, g' T_n²/π² (g' = |g|(1 −
//!   ρ_f/ρ_p)): with a viscous Δt (Crank–Nicolson at low Re) that can reach a cell, so
//!   T_n is also capped at π √(0.1 h/g'), which keeps the resting overlap below a tenth
//!   of a cell (`STATIC_OVERLAP_LIMIT`).
//!
//! The bodies keep their own mass and moment of inertia (a disc's for 2-D cylinders, whose
//! contacts are those of spheres of the same radius in the plane). Only free bodies
//! collide; a free body touching a prescribed one is not handled.

use super::BodyLoads;
use crate::bc::{BoundaryConditions, VelocityBc};
use crate::body::{Body, Motion};
use crate::error::{invalid, Result};
use crate::grid::{Axis, Grid, Side};
use dem::{ContactModel, DemParams, DemSystem, Hooke, HookeStiffness, Material, Wall};

/// How contacts are integrated inside a fluid stage (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactMode {
    /// The material's own law and stiffness, resolved by sub-steps.
    Real,
    /// A linear spring–dashpot contact lasting `contact_steps` fluid steps.
    Stretched { contact_steps: f64 },
}

impl ContactMode {
    /// The name used in outputs: `real` or `stretched`.
    pub fn name(&self) -> &'static str {
        match self {
            ContactMode::Real => "real",
            ContactMode::Stretched { .. } => "stretched",
        }
    }
}

/// Contact parameters (SI units).
#[derive(Clone, Copy, Debug)]
pub struct ContactParams {
    pub mode: ContactMode,
    /// The law of [`ContactMode::Real`] (Hertz–Mindlin by default); a stretched contact is
    /// always linear.
    pub model: ContactModel,
    /// Material of the bodies and walls: restitution (dry), friction, and for real
    /// contacts the elastic constants. Its density is replaced by each body's.
    pub material: Material,
    /// `dem` sub-steps per contact time scale (at least 20).
    pub substeps_per_contact: usize,
}

/// Default contact duration of a stretched contact, in fluid steps (Costa et al. 2015).
pub const DEFAULT_CONTACT_STEPS: f64 = 8.0;
/// Largest overlap (in cells) of a body resting on a wall under its buoyant weight with a
/// stretched contact: the cap on the contact duration.
pub const STATIC_OVERLAP_LIMIT: f64 = 0.1;
/// Least sub-steps per contact time scale.
pub const MIN_SUBSTEPS_PER_CONTACT: usize = 20;

impl Default for ContactParams {
    /// Stretched over 8 fluid steps, dry restitution 0.97 (steel or glass on glass, as
    /// Costa et al. 2015 and Biegert et al. 2017), friction 0.3, 20 sub-steps per contact.
    fn default() -> Self {
        ContactParams {
            mode: ContactMode::Stretched {
                contact_steps: DEFAULT_CONTACT_STEPS,
            },
            model: ContactModel::default(),
            material: Material {
                restitution: 0.97,
                ..Material::default()
            },
            substeps_per_contact: MIN_SUBSTEPS_PER_CONTACT,
        }
    }
}

impl ContactParams {
    pub fn validate(&self) -> Result<()> {
        self.material.validate()?;
        if let ContactMode::Stretched { contact_steps } = self.mode {
            if !(contact_steps.is_finite() && contact_steps >= 1.0) {
                return Err(invalid(
                    "contacts.contact_steps",
                    contact_steps,
                    ">= 1 fluid step per stretched contact (Costa et al. use 8)",
                ));
            }
        }
        if self.substeps_per_contact < MIN_SUBSTEPS_PER_CONTACT {
            return Err(invalid(
                "contacts.substeps",
                self.substeps_per_contact,
                format!(">= {MIN_SUBSTEPS_PER_CONTACT} sub-steps per contact time"),
            ));
        }
        Ok(())
    }
}

/// The `dem` system the free bodies collide in, and how bodies map onto its particles.
pub(crate) struct Contacts {
    params: ContactParams,
    /// Grid origin (m): `dem` positions are relative to it.
    origin: [f64; 3],
    periodic: dem::neighbour::Periodicity,
    walls: Vec<Wall>,
    /// Grid spacing (m), also the thickness of a 2-D body, for its mass.
    h: f64,
    /// Built at the first stage, when the fluid's Δt (for a stretched contact) is known.
    system: Option<DemSystem>,
    /// Duration of a stretched contact (s): N Δt of the first stage, or from a checkpoint.
    contact_time: Option<f64>,
    /// Per body, its `dem` particle (free bodies only).
    particle_of: Vec<Option<usize>>,
}

impl Contacts {
    /// Contacts for bodies in `grid`: the walls are the no-slip faces of `bcs` (moving
    /// ones with their velocity), the periodic axes those of `bcs`.
    pub(crate) fn new(
        params: ContactParams,
        grid: &Grid,
        bcs: &BoundaryConditions,
        bodies: &[Body],
    ) -> Result<Self> {
        params.validate()?;
        let lengths = grid.lengths();
        let mut walls = Vec::new();
        let mut periodic = [None; 3];
        for axis in Axis::ALL.into_iter().filter(|a| grid.n[a.index()] > 1) {
            let a = axis.index();
            if bcs.is_periodic(axis) {
                periodic[a] = Some(lengths[a]);
                continue;
            }
            for (side, at, inward) in [(Side::Low, 0.0, 1.0), (Side::High, lengths[a], -1.0)] {
                if let VelocityBc::Wall { velocity } = *bcs.face(axis, side) {
                    let (mut point, mut normal) = ([0.0; 3], [0.0; 3]);
                    point[a] = at;
                    normal[a] = inward;
                    walls.push(Wall {
                        point,
                        normal,
                        velocity,
                        material: 0,
                        temperature: 300.0,
                    });
                }
            }
        }
        let mut next = 0;
        let particle_of = bodies
            .iter()
            .map(|b| {
                b.motion.is_free().then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect();
        Ok(Contacts {
            params,
            origin: grid.origin,
            periodic,
            walls,
            h: grid.h,
            system: None,
            contact_time: None,
            particle_of,
        })
    }

    pub(crate) fn params(&self) -> &ContactParams {
        &self.params
    }

    /// Duration of a stretched contact (s), once fixed by the first stage.
    pub(crate) fn stretched_contact_time(&self) -> Option<f64> {
        self.contact_time
    }

    /// Fix the duration of a stretched contact (s) before the first stage (a restart).
    pub(crate) fn set_stretched_contact_time(&mut self, duration: f64) {
        self.contact_time = Some(duration);
        self.system = None;
    }

    /// How far (m) a body in contact may overlap a wall before the run stops: half a cell,
    /// where its markers (retracted 0.3 h inside the surface) still lie inside the box.
    pub(crate) fn wall_overlap_allowed(&self, h: f64) -> f64 {
        0.5 * h
    }

    /// The `dem` system for `bodies`, the wall material first, then one material per free
    /// body (its density), with each body's own mass and moment of inertia.
    fn build(&mut self, bodies: &[Body], dt: f64, buoyant_gravity: f64) -> Result<DemSystem> {
        let contact = match self.params.mode {
            ContactMode::Real => self.params.model,
            ContactMode::Stretched { contact_steps } => {
                let resting =
                    std::f64::consts::PI * (STATIC_OVERLAP_LIMIT * self.h / buoyant_gravity).sqrt();
                let duration = *self
                    .contact_time
                    .get_or_insert((contact_steps * dt).min(resting));
                ContactModel::Hooke(Hooke {
                    stiffness: HookeStiffness::ContactTime(duration),
                })
            }
        };
        let mut materials = vec![self.params.material];
        for body in bodies {
            if let Motion::Free { density, .. } = body.motion {
                materials.push(Material {
                    density,
                    ..self.params.material
                });
            }
        }
        let mut system = DemSystem::new(
            materials,
            DemParams {
                contact,
                periodic: self.periodic,
                ..DemParams::default()
            },
        )?;
        for wall in &self.walls {
            system.add_wall(*wall)?;
        }
        for (b, body) in bodies.iter().enumerate() {
            let (Some(i), Motion::Free { density, .. }) = (self.particle_of[b], body.motion) else {
                continue;
            };
            let index = system.add_particle(
                self.relative(body.centre),
                body.velocity,
                body.shape.radius(),
                i + 1,
            )?;
            let p = &mut system.particles;
            p.mass[index] = density * body.volume(self.h);
            p.inertia[index] = body.moment_of_inertia(density, self.h);
        }
        system.initialise()?;
        Ok(system)
    }

    fn relative(&self, x: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|a| x[a] - self.origin[a])
    }

    /// Advance the free bodies over a stage of `stage_dt` (s) of a fluid step `dt` under
    /// the loads `held`, with contacts; held degrees of freedom are restored afterwards.
    /// `gravity` (m/s²) and the fluid's `density` (kg/m³) bound a stretched contact's
    /// duration (see the module documentation).
    pub(crate) fn advance(
        &mut self,
        bodies: &mut [Body],
        held: &[BodyLoads],
        stage_dt: f64,
        dt: f64,
        gravity: [f64; 3],
        density: f64,
    ) -> Result<()> {
        if self.system.is_none() {
            let g = gravity.iter().map(|g| g * g).sum::<f64>().sqrt();
            let buoyant_gravity = bodies
                .iter()
                .filter_map(|b| match b.motion {
                    Motion::Free { density: rho_p, .. } => Some(g * (1.0 - density / rho_p).abs()),
                    Motion::Prescribed => None,
                })
                .fold(0.0, f64::max);
            self.system = Some(self.build(bodies, dt, buoyant_gravity)?);
        }
        let system = self.system.as_mut().expect("built above");
        for (b, body) in bodies.iter().enumerate() {
            if let Some(i) = self.particle_of[b] {
                let p = &mut system.particles;
                p.position[i] = [0, 1, 2].map(|a| body.centre[a] - self.origin[a]);
                p.velocity[i] = body.velocity;
                p.angular_velocity[i] = body.angular_velocity;
                system.set_held_loads(i, held[b].force, held[b].torque);
            }
        }
        let per_scale = self.params.substeps_per_contact as f64;
        let substeps = (stage_dt * per_scale / system.contact_time_scale()).ceil() as usize;
        system.advance(stage_dt, substeps.max(1))?;
        for (b, body) in bodies.iter_mut().enumerate() {
            let (
                Some(i),
                Motion::Free {
                    fixed_position,
                    fixed_rotation,
                    ..
                },
            ) = (self.particle_of[b], body.motion)
            else {
                continue;
            };
            let p = &system.particles;
            if !fixed_position {
                body.centre = [0, 1, 2].map(|a| p.position[i][a] + self.origin[a]);
                body.velocity = p.velocity[i];
            }
            if !fixed_rotation {
                body.angular_velocity = p.angular_velocity[i];
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretched_contacts_need_a_step_and_enough_substeps() {
        let bad = ContactParams {
            mode: ContactMode::Stretched { contact_steps: 0.5 },
            ..ContactParams::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("contact_steps"));
        let bad = ContactParams {
            substeps_per_contact: 5,
            ..ContactParams::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("substeps"));
        assert!(ContactParams::default().validate().is_ok());
    }
}
