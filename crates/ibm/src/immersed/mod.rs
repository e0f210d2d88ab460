//! Direct-forcing immersed boundaries (Uhlmann 2005; Breugem 2012): regularised delta
//! kernels, Lagrangian markers, and the interpolation and spreading operators between the
//! staggered grid and the markers.
//!
//! [`ImmersedBoundaries`] applies multi-direct forcing to the predicted velocity inside
//! each RK3 stage (before the projection; with Crank–Nicolson diffusion once before and
//! once after the Helmholtz solve): one forcing pass plus `corrections` passes
//! (`corrections_crank_nicolson` with Crank–Nicolson),
//! each interpolating the current u*, setting F_l = (U_body − U_l)/(2αΔt) at every
//! marker, spreading it and adding it to u*. Where no body's stencils move, the passes
//! after the first run in marker space through the coupling A = I S instead, and their
//! summed forces are spread once (`coupling`; the same forcing to round-off). The force the fluid exerts on a body is the
//! reaction −ρ Σ_l F_l ΔV_l (summed over the passes), averaged over the step with the
//! stage weights 2α_k, plus the rate of change of the fluid momentum inside the body
//! (measured over each step from level-set volume fractions).
//!
//! Bodies with zero translational velocity keep their markers on the grid, so their
//! stencils (per axis the node indices and 1-D weights of the centre and face locations,
//! shared by every field) are computed once;
//! translating bodies rebuild theirs every stage, and so does a body whose kinematics a
//! caller replaces between steps ([`crate::Fluid::set_body_kinematics`]), and a free body
//! after every stage it moved. Interpolation runs in parallel over markers.
//!
//! Submodules: `kernel` (the delta kernels), `markers` (marker sets), `stencil` (kernel
//! stencils, interpolation and spreading), `coupling` (the marker coupling), `motion` (Newton–Euler of free bodies),
//! `contacts` (their collisions through `dem`, the collision log).

pub mod contacts;
mod coupling;
pub mod kernel;
pub mod markers;
mod motion;
mod stencil;
mod thermal;

pub use motion::{
    free_body_step_limit, MIN_D_OVER_DX_FREE_ROTATION_CRANK_NICOLSON, RESPONSE_TIME_FRACTION,
};
pub(crate) use motion::{FluidProperties, Stage};
pub use stencil::{interpolate, spread};
use stencil::{marker_stencil, Stencils};

use crate::body::{Body, Kinematics, Motion, Release, Shape};
use crate::error::{invalid, Result};
use crate::field::Field;
use crate::grid::{Axis, Grid, Location};
use kernel::Kernel;
use markers::MarkerSet;

/// Forcing parameters.
#[derive(Clone, Copy, Debug)]
pub struct ForcingParams {
    pub kernel: Kernel,
    /// Correction passes after the first forcing pass, explicit diffusion (Breugem 2012: 2).
    pub corrections: usize,
    /// The same with Crank–Nicolson diffusion, which forces twice per stage (the explicit
    /// predictor, then the Helmholtz solution) at a Δt ten times the explicit one, so the
    /// first pass starts from a larger slip: with 2 corrections the steady torque on a
    /// rotating sphere and the drag of an SC array fall by up to 2.5 % at νΔt/h² = 2, with
    /// 4 they stay within 0.5 % of their explicit-diffusion values at νΔt/h² = 0.5–2
    /// (0.3 % at 1 and 2; the README's Crank–Nicolson study).
    pub corrections_crank_nicolson: usize,
    /// Marker retraction r_d / h (default 0.3).
    pub retraction: f64,
    /// Run the correction passes in marker space where no body's stencils move
    /// ([`coupling`]; default on): the same forcing to round-off, with one interpolation
    /// and one spreading per forcing instead of 1 + `corrections` of each. Off, every pass
    /// interpolates from and spreads into the grid.
    pub marker_space_corrections: bool,
}

impl Default for ForcingParams {
    fn default() -> Self {
        ForcingParams {
            kernel: Kernel::Roma3,
            corrections: 2,
            corrections_crank_nicolson: 4,
            retraction: markers::DEFAULT_RETRACTION,
            marker_space_corrections: true,
        }
    }
}

/// Hydrodynamic loads on a body (fluid on body), averaged over the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyLoads {
    /// Force (N).
    pub force: [f64; 3],
    /// Torque about the centre (N m).
    pub torque: [f64; 3],
}

/// Marker slip |U_body − I u| of a velocity field over every marker and component (m/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slip {
    pub max: f64,
    pub rms: f64,
}

/// Bodies, their markers and the forcing state.
pub struct ImmersedBoundaries {
    pub params: ForcingParams,
    bodies: Vec<Body>,
    markers: Vec<MarkerSet>,
    /// Loads accumulated over the current step (weighted by 2α_k).
    accumulating: Vec<BodyLoads>,
    loads: Vec<BodyLoads>,
    /// Marker forces of the current pass, per body (allocated once).
    scratch: Vec<Vec<[f64; 3]>>,
    /// The velocity interpolated at each marker in the current pass, per body (m/s).
    interpolated: Vec<Vec<[f64; 3]>>,
    /// The marker coupling of bodies whose stencils stay put (None: not built since the
    /// last stencil rebuild, or some body's stencils move every stage).
    coupling: Option<coupling::MarkerCoupling>,
    /// Per body: every marker's stencils for the three velocity components and the
    /// cell-centred temperature (`stencil::MarkerStencil`).
    stencils: Vec<Stencils>,
    /// Per body, per marker: whether it forces. A marker beyond a bounded face (inside the
    /// wall a body overlaps in a collision) keeps zero weights and no force.
    active: Vec<Vec<bool>>,
    /// Largest |U_body − U| at the markers before the last forcing pass of the last
    /// stage (m/s): what the correction passes leave of the forcing problem.
    pub max_slip: f64,
    /// Whether some stencil node lies within the ghost width of a domain face, so that
    /// the temperature's ghost values derived from the forced field must be refreshed
    /// after its forcing (the velocity's ghosts are filled after the forcing anyway).
    near_boundary: bool,
    /// h³ (m³).
    cell_volume: f64,
    /// The grid and periodic axes the stencils were built for (set by `attach`).
    layout: Option<(Grid, [bool; 3])>,
    /// Per body, the centre it was placed at and when (s): a translating body moves
    /// from there at its velocity.
    anchors: Vec<([f64; 3], f64)>,
    /// Per body, per component: the faces inside the body as (offset, volume-fraction ×
    /// cell volume, position relative to the centre), for the internal momentum.
    interior: Vec<Interior>,
    /// Fluid momentum and angular momentum per unit density inside each body at the start
    /// of the current step (None until measured, and after the velocity is replaced).
    internal_momentum: Option<Vec<([f64; 3], [f64; 3])>>,
    /// The buffer the next measurement is written into.
    momentum_scratch: Vec<([f64; 3], [f64; 3])>,
    /// Free bodies: the forcing's reaction over the current stage (N, N m, summed over
    /// the passes), and the fluid's momentum and angular momentum per unit density inside
    /// each body at the end of the last stage (m⁴/s, m⁵/s; None until measured).
    stage_loads: Vec<BodyLoads>,
    /// The load each free body is advanced with over the current stage (scratch).
    held: Vec<BodyLoads>,
    pub(crate) stage_momentum: Option<Vec<([f64; 3], [f64; 3])>>,
    /// Soft-sphere contacts between free bodies and with the walls (None: no contacts),
    /// from `contact_params` when attached.
    contact_params: Option<contacts::ContactParams>,
    contacts: Option<contacts::Contacts>,
    /// Thermal forcing of the bodies' surfaces (None unless the flow carries heat).
    thermal: Option<thermal::ThermalForcing>,
}

impl ImmersedBoundaries {
    pub fn new(grid: &Grid, bodies: Vec<Body>, params: ForcingParams) -> Result<Self> {
        if grid.ghost < params.kernel.ghost_layers() {
            return Err(invalid(
                "ghost_layers",
                grid.ghost,
                format!(
                    ">= {} for {:?}",
                    params.kernel.ghost_layers(),
                    params.kernel
                ),
            ));
        }
        if !(0.0..1.0).contains(&params.retraction) {
            return Err(invalid("retraction", params.retraction, "0 <= r_d/h < 1"));
        }
        let lengths = grid.lengths();
        let mut markers = Vec::new();
        // A release at or before the start is no release.
        let mut bodies = bodies;
        for body in &mut bodies {
            if let Motion::Free {
                release: Release::AtTime(t),
                ..
            } = body.motion
            {
                if t <= 0.0 {
                    body.motion = body.motion.released(Release::Immediately);
                }
            }
        }
        for (b, body) in bodies.iter().enumerate() {
            check_kinematics(grid, b, &body.kinematics())?;
            check_motion(b, body)?;
            let r = body.shape.radius();
            if !(r > grid.h && r.is_finite()) {
                return Err(invalid(
                    "body radius",
                    r,
                    format!("> one cell (h = {} m), finite; body {b}", grid.h),
                ));
            }
            for a in (0..3).filter(|&a| grid.n[a] > 1) {
                if 2.0 * r > lengths[a] {
                    return Err(invalid(
                        "body radius",
                        format!("{r} m (body {b})"),
                        format!(
                            "<= half the domain's {} extent, {:.4e} m: the body must fit between \
                             bounded faces and not overlap its own periodic image",
                            ["x", "y", "z"][a],
                            0.5 * lengths[a]
                        ),
                    ));
                }
            }
            markers.push(match body.shape {
                Shape::Sphere { radius } => markers::sphere(radius, grid.h, params.retraction),
                Shape::Cylinder { radius } => {
                    if !grid.is_two_dimensional() {
                        return Err(invalid("body shape", "cylinder", "a 2-D grid (nz = 1)"));
                    }
                    markers::circle(radius, grid.h, params.retraction)
                }
            });
        }
        let n = bodies.len();
        let scratch: Vec<Vec<[f64; 3]>> = markers
            .iter()
            .map(|m| vec![[0.0; 3]; m.offsets.len()])
            .collect();
        let anchors = bodies.iter().map(|b| (b.centre, 0.0)).collect();
        Ok(ImmersedBoundaries {
            params,
            bodies,
            markers,
            accumulating: vec![BodyLoads::default(); n],
            loads: vec![BodyLoads::default(); n],
            interpolated: scratch.clone(),
            scratch,
            coupling: None,
            stencils: Vec::new(),
            active: Vec::new(),
            max_slip: 0.0,
            near_boundary: false,
            cell_volume: grid.h.powi(3),
            layout: None,
            anchors,
            interior: Vec::new(),
            internal_momentum: None,
            momentum_scratch: Vec::with_capacity(n),
            stage_loads: vec![BodyLoads::default(); n],
            held: vec![BodyLoads::default(); n],
            stage_momentum: None,
            contact_params: None,
            contacts: None,
            thermal: None,
        })
    }

    /// The same bodies with soft-sphere contacts between free bodies and with the
    /// no-slip faces ([`contacts`]).
    pub fn with_contacts(mut self, params: contacts::ContactParams) -> Result<Self> {
        params.validate()?;
        self.contact_params = Some(params);
        Ok(self)
    }

    /// The contact parameters, if contacts are on.
    pub fn contact_params(&self) -> Option<&contacts::ContactParams> {
        self.contacts
            .as_ref()
            .map(|c| c.params())
            .or(self.contact_params.as_ref())
    }

    /// The collisions so far (None without contacts).
    pub fn collisions(&self) -> Option<&contacts::CollisionLog> {
        self.contacts.as_ref().map(|c| c.log())
    }

    /// Per body, the heat (J) solid contacts have conducted into it since the run (or its
    /// restart) began ([`contacts::ContactParams::conduction`]); None before contacts
    /// are attached.
    pub fn contact_heat(&self) -> Option<&[f64]> {
        self.contacts.as_ref().map(|c| c.conducted_heat())
    }

    /// Duration of a stretched contact (s), once contacts have started.
    pub fn stretched_contact_time(&self) -> Option<f64> {
        self.contacts
            .as_ref()
            .and_then(|c| c.stretched_contact_time())
    }

    pub(crate) fn set_stretched_contact_time(&mut self, duration: f64) {
        if let Some(c) = &mut self.contacts {
            c.set_stretched_contact_time(duration);
        }
    }

    /// The contacts in progress (and tangential histories left), for a checkpoint.
    pub(crate) fn contact_history(&self) -> Vec<contacts::ContactRecord> {
        self.contacts.as_ref().map_or(Vec::new(), |c| c.history())
    }

    /// Restore contact histories from a checkpoint (after its contact duration).
    pub(crate) fn set_contact_history(
        &mut self,
        history: Vec<contacts::ContactRecord>,
    ) -> Result<()> {
        match &mut self.contacts {
            Some(c) => c.set_history(history),
            None if history.is_empty() => Ok(()),
            None => Err(invalid(
                "checkpoint contact",
                format!("{} contacts in progress", history.len()),
                "a run with contacts ([contacts] or ImmersedBoundaries::with_contacts)",
            )),
        }
    }

    /// How far a body may overlap a bounded face (m): only in soft contact.
    fn contact_slack(&self, grid: &Grid) -> f64 {
        self.contacts
            .as_ref()
            .map_or(0.0, |c| c.wall_overlap_allowed(grid.h))
    }

    /// Build the cached stencils for `grid` with the given periodic axes (called by
    /// `Fluid::set_immersed`). On a periodic axis the stencils wrap; on any other axis the
    /// kernel is renormalised over the field's unknowns (see `stencil`). A body crossing
    /// a bounded face is refused.
    pub(crate) fn attach(
        &mut self,
        grid: &Grid,
        bcs: &crate::bc::BoundaryConditions,
    ) -> Result<()> {
        // Stencil node indices are stored as u16 (fewer bytes for the forcing passes).
        if grid
            .n
            .iter()
            .any(|&n| n + 2 * grid.ghost > u16::MAX as usize)
        {
            return Err(invalid(
                "grid",
                format!("{:?} cells with {} ghost layers", grid.n, grid.ghost),
                "at most 65535 stored values per axis with immersed bodies",
            ));
        }
        let periodic = Axis::ALL.map(|a| bcs.is_periodic(a));
        self.check_overlaps(grid, periodic)?;
        let bounded = (0..3).any(|a| !periodic[a] && grid.n[a] > 1);
        if let Some(b) = self.bodies.iter().position(|b| {
            matches!(
                b.motion,
                Motion::Free {
                    release: Release::AtWallGap(_),
                    ..
                }
            )
        }) {
            if !bounded {
                return Err(invalid(
                    "body release_gap",
                    format!("given for body {b} in a box without bounded faces"),
                    "a box with a bounded face to approach (or release_time)",
                ));
            }
        }
        self.contacts = match self.contact_params {
            Some(params) => Some(contacts::Contacts::new(params, grid, bcs, &self.bodies)?),
            None => {
                if let Some(b) = self
                    .bodies
                    .iter()
                    .position(|b| !b.contact_material.is_shared())
                {
                    return Err(invalid(
                        "bodies (contact material)",
                        format!("given for body {b}"),
                        "only with contacts on ([contacts] in a scene)",
                    ));
                }
                None
            }
        };
        let n = self.bodies.len();
        self.stencils = (0..n).map(|_| Default::default()).collect();
        self.active = vec![Vec::new(); n];
        self.interior = (0..n).map(|_| Default::default()).collect();
        self.near_boundary = false;
        for b in 0..n {
            fits_bounded_faces(grid, periodic, b, &self.bodies[b], 0.0)?;
        }
        self.rebuild_geometry(grid, periodic, |_, _| true)?;
        self.layout = Some((grid.clone(), periodic));
        Ok(())
    }

    /// No two bodies may overlap when they are attached (minimum image on periodic axes).
    /// Kinematics set later by a caller are not checked: soft-sphere contacts of an
    /// external DEM overlap by design.
    fn check_overlaps(&self, grid: &Grid, periodic: [bool; 3]) -> Result<()> {
        let bodies = &self.bodies;
        for i in 0..bodies.len() {
            for j in i + 1..bodies.len() {
                let d = distance(grid, periodic, bodies[i].centre, bodies[j].centre);
                let d2 = d * d;
                let touch = bodies[i].shape.radius() + bodies[j].shape.radius();
                if d < touch {
                    return Err(invalid(
                        "bodies",
                        format!("{i} and {j} at centre distance {:.4e} m", d2.sqrt()),
                        format!("no overlap: distance >= R_i + R_j = {touch:.4e} m"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Rebuild the stencils and interior faces of the bodies `select` picks at their
    /// current centres, in place (the buffers keep their capacity) and in parallel over
    /// the bodies, each writing only its own; whether any node of theirs reaches a
    /// boundary layer is added to `near_boundary`.
    fn rebuild_geometry(
        &mut self,
        grid: &Grid,
        periodic: [bool; 3],
        select: impl Fn(usize, &Body) -> bool + Sync,
    ) -> Result<()> {
        use rayon::prelude::*;
        if self
            .bodies
            .iter()
            .enumerate()
            .any(|(b, body)| select(b, body))
        {
            self.coupling = None;
        }
        let kernel = self.params.kernel;
        let heat = self.thermal.is_some();
        let (bodies, markers) = (&self.bodies, &self.markers);
        let near = self
            .stencils
            .par_iter_mut()
            .zip(self.active.par_iter_mut())
            .zip(self.interior.par_iter_mut())
            .enumerate()
            .filter(|(b, _)| select(*b, &bodies[*b]))
            .map(|(b, ((stencils, active), interior))| {
                fits_uniform_core(grid, kernel, b, &bodies[b])?;
                let near = fill_stencils(
                    grid,
                    periodic,
                    kernel,
                    b,
                    &bodies[b],
                    &markers[b],
                    stencils,
                    active,
                )?;
                interior_faces(grid, periodic, &bodies[b], heat, interior);
                Ok(near)
            })
            .collect::<Result<Vec<bool>>>()?;
        self.near_boundary |= near.into_iter().any(|n| n);
        Ok(())
    }

    /// Move bodies on a prescribed path to their position at `time` (s) — anchor +
    /// V (t − t₀), wrapped on periodic axes — and rebuild their stencils. Other bodies
    /// keep theirs (free bodies move in `advance_free_bodies`).
    pub(crate) fn move_to(&mut self, time: f64) -> Result<()> {
        if !self.bodies.iter().any(Body::follows_prescribed_path) {
            return Ok(());
        }
        let Some((grid, periodic)) = self.layout.take() else {
            return Ok(());
        };
        let result = self.move_translating(&grid, periodic, time);
        self.layout = Some((grid, periodic));
        result
    }

    fn move_translating(&mut self, grid: &Grid, periodic: [bool; 3], time: f64) -> Result<()> {
        let lengths = grid.lengths();
        for b in 0..self.bodies.len() {
            if self.bodies[b].follows_prescribed_path() {
                let (anchor, since) = self.anchors[b];
                for a in 0..3 {
                    let mut x = anchor[a] + self.bodies[b].velocity[a] * (time - since);
                    if periodic[a] && grid.n[a] > 1 {
                        x = grid.origin[a] + (x - grid.origin[a]).rem_euclid(lengths[a]);
                    }
                    self.bodies[b].centre[a] = x;
                }
                fits_bounded_faces(grid, periodic, b, &self.bodies[b], 0.0)?;
            }
        }
        // A moving body may reach the boundary layers at any stage: refresh ghosts from
        // then on.
        self.rebuild_geometry(grid, periodic, |_, body| body.follows_prescribed_path())?;
        Ok(())
    }

    /// Replace body `b`'s kinematics at time `time` (s), between steps: it sits at
    /// `k.centre` (wrapped into the box on periodic axes) now and moves from there at
    /// `k.velocity`. Refused, with the body unchanged, if a value is not finite, the
    /// centre lies outside the box on a bounded axis or the body would cross a bounded
    /// face. The fluid momentum inside every body is remeasured at the next step; the
    /// stencils of a body at rest are rebuilt now, those of a translating body at every
    /// stage anyway.
    pub(crate) fn set_kinematics(&mut self, b: usize, k: Kinematics, time: f64) -> Result<()> {
        if b >= self.bodies.len() {
            return Err(invalid(
                "body index",
                b,
                format!(
                    "0 ..= {} (the bodies attached)",
                    self.bodies.len().saturating_sub(1)
                ),
            ));
        }
        let Some((grid, periodic)) = self.layout.take() else {
            return Err(invalid(
                "immersed boundaries",
                "not attached",
                "attached to a flow (Fluid::set_immersed) before kinematics are set",
            ));
        };
        let result = self.place(&grid, periodic, b, k, time);
        self.layout = Some((grid, periodic));
        result
    }

    fn place(
        &mut self,
        grid: &Grid,
        periodic: [bool; 3],
        b: usize,
        k: Kinematics,
        time: f64,
    ) -> Result<()> {
        let mut centre = k.centre;
        for a in (0..3).filter(|&a| periodic[a] && grid.n[a] > 1) {
            if centre[a].is_finite() {
                centre[a] =
                    grid.origin[a] + (centre[a] - grid.origin[a]).rem_euclid(grid.lengths()[a]);
            }
        }
        let k = Kinematics { centre, ..k };
        check_kinematics(grid, b, &k)?;
        let placed = Body {
            centre,
            velocity: k.velocity,
            angular_velocity: k.angular_velocity,
            ..self.bodies[b]
        };
        check_motion(b, &placed)?;
        fits_bounded_faces(grid, periodic, b, &placed, self.contact_slack(grid))?;
        let previous = std::mem::replace(&mut self.bodies[b], placed);
        let this = |i: usize, _: &Body| i == b;
        if placed.follows_prescribed_path() {
            let heat = self.thermal.is_some();
            interior_faces(grid, periodic, &self.bodies[b], heat, &mut self.interior[b]);
        } else if placed.centre != previous.centre {
            // (A body at rest left where it is keeps its stencils and marker coupling: a
            // caller may set its spin every step.)
            if let Err(e) = self.rebuild_geometry(grid, periodic, this) {
                self.bodies[b] = previous;
                self.rebuild_geometry(grid, periodic, this)?;
                return Err(e);
            }
        }
        self.anchors[b] = (centre, time);
        // Its interior moved: the momenta (and heat) inside are remeasured before they are
        // differenced.
        self.internal_momentum = None;
        self.stage_momentum = None;
        self.forget_internal_enthalpy();
        Ok(())
    }

    /// Whether forcing changes values that ghost layers are derived from (see `attach`).
    pub(crate) fn near_boundary(&self) -> bool {
        self.near_boundary
    }

    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    pub fn markers(&self) -> &[MarkerSet] {
        &self.markers
    }
    /// Loads on each body, averaged over the last completed step.
    pub fn loads(&self) -> &[BodyLoads] {
        &self.loads
    }

    /// Contact loads (N, N m; contacts, walls and lubrication) on each body, averaged over
    /// the last step; `None` without contacts.
    pub fn contact_loads(&self) -> Option<Vec<BodyLoads>> {
        self.contacts.as_ref().map(|c| c.contact_loads())
    }

    /// Multi-direct forcing of the predicted velocity `star` over one stage of length
    /// `stage_dt`, one pass plus `corrections`; `weight` = 2α_k for the step average;
    /// `density` ρ (kg/m³). Each pass interpolates every marker from the same field, sets
    /// the marker forces and spreads them. Where no body's stencils move (and
    /// [`ForcingParams::marker_space_corrections`] is on), the passes after the first
    /// interpolate through the marker coupling instead, and the forces summed over the
    /// passes are spread once ([`coupling`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn force_stage(
        &mut self,
        star: &mut [Field; 3],
        components: usize,
        stage_dt: f64,
        weight: f64,
        density: f64,
        corrections: usize,
    ) -> Result<()> {
        self.prepare_coupling(corrections);
        if let Some(coupling) = &mut self.coupling {
            coupling.clear_total();
        }
        let mut slip = 0.0;
        for pass in 0..=corrections {
            if pass == 0 || self.coupling.is_none() {
                self.interpolate_markers(star, components);
            }
            // The slip before the last pass: what the corrections leave.
            slip = self.marker_forces(components, stage_dt, weight, density);
            match &mut self.coupling {
                Some(coupling) => {
                    coupling.add_to_total(&self.scratch);
                    if pass < corrections {
                        coupling.apply(&self.scratch, stage_dt, &mut self.interpolated);
                    }
                }
                None => self.spread_forces(star, components, stage_dt, &self.scratch),
            }
        }
        if let Some(coupling) = &self.coupling {
            self.spread_forces(star, components, stage_dt, &coupling.total);
        }
        self.max_slip = slip;
        Ok(())
    }

    pub(crate) fn set_marker_space_corrections(&mut self, on: bool) {
        self.params.marker_space_corrections = on;
        if !on {
            self.coupling = None;
        }
    }

    /// Stored marker couplings (pairs of markers whose stencils share a node, counted
    /// both ways; 28 bytes each), if the correction passes run in marker space.
    pub fn marker_couplings(&self) -> Option<usize> {
        self.coupling.as_ref().map(|c| c.entries())
    }

    /// Build the marker coupling if it is wanted, there are passes to correct, no body's
    /// stencils move and it is not built (it is dropped whenever a stencil is rebuilt);
    /// none where some body's stencils move every stage (one such body sends every
    /// body's passes to the grid).
    fn prepare_coupling(&mut self, corrections: usize) {
        if !self.params.marker_space_corrections || self.bodies.iter().any(stencils_move) {
            self.coupling = None;
        } else if self.coupling.is_none() && corrections > 0 {
            let (grid, periodic) = self.layout.as_ref().expect("attached before forcing");
            self.coupling = Some(coupling::MarkerCoupling::build(
                grid,
                *periodic,
                &self.bodies,
                &self.markers,
                &self.stencils,
                self.cell_volume,
            ));
        }
    }

    /// Interpolate the velocity components of `star` at every marker into `interpolated`,
    /// in parallel over bodies and, within a body, over markers (one rayon job, not one
    /// per body: dense arrays have many small bodies).
    fn interpolate_markers(&mut self, star: &[Field; 3], components: usize) {
        use rayon::prelude::*;
        let fields = [star[0].data(), star[1].data(), star[2].data()];
        self.interpolated
            .par_iter_mut()
            .zip(self.stencils.par_iter())
            .for_each(|(velocity, stencils)| {
                velocity
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(64)
                    .for_each(|(m, u)| {
                        for c in 0..components {
                            u[c] = stencils.interpolate(c, fields[c], m);
                        }
                    });
            });
    }

    /// The marker forces F = (U_body − I u*)/Δt from `interpolated` into `scratch`
    /// (m/s²; zero at inactive markers), in parallel; their reaction on each body,
    /// −ρ Σ F ΔV and its moment about the centre, added to the step's loads (weighted by
    /// `weight` = 2α_k) and, for free bodies, to the stage's (summed in marker order).
    /// Returns the largest slip |U_body − I u*| (m/s).
    fn marker_forces(
        &mut self,
        components: usize,
        stage_dt: f64,
        weight: f64,
        density: f64,
    ) -> f64 {
        use rayon::prelude::*;
        self.bodies
            .par_iter()
            .zip(self.markers.par_iter())
            .zip(self.active.par_iter())
            .zip(self.interpolated.par_iter())
            .zip(self.scratch.par_iter_mut())
            .zip(self.accumulating.par_iter_mut())
            .zip(self.stage_loads.par_iter_mut())
            .map(
                |((((((body, set), active), velocity), forces), step), stage)| {
                    let slip = forces
                        .par_iter_mut()
                        .enumerate()
                        .with_min_len(64)
                        .map(|(m, f)| {
                            if !active[m] {
                                *f = [0.0; 3];
                                return 0.0;
                            }
                            let o = set.offsets[m];
                            let target = body.velocity_at([0, 1, 2].map(|a| body.centre[a] + o[a]));
                            let mut s: f64 = 0.0;
                            for c in 0..components {
                                let slip = target[c] - velocity[m][c];
                                f[c] = slip / stage_dt;
                                s = s.max(slip.abs());
                            }
                            s
                        })
                        .reduce(|| 0.0, f64::max);
                    let free = body.motion.is_free();
                    for (o, f) in set.offsets.iter().zip(forces.iter()) {
                        let fb = f.map(|v| -density * v * set.volume);
                        let t = [
                            o[1] * fb[2] - o[2] * fb[1],
                            o[2] * fb[0] - o[0] * fb[2],
                            o[0] * fb[1] - o[1] * fb[0],
                        ];
                        for a in 0..3 {
                            step.force[a] += weight * fb[a];
                            step.torque[a] += weight * t[a];
                        }
                        if free {
                            for a in 0..3 {
                                stage.force[a] += fb[a];
                                stage.torque[a] += t[a];
                            }
                        }
                    }
                    slip
                },
            )
            .reduce(|| 0.0, f64::max)
    }

    /// Spread marker forces `forces` (per body and marker, m/s²) over `stage_dt` into
    /// `star`. The components are independent fields, so they are spread in parallel (each
    /// a serial scatter over the markers of every body).
    fn spread_forces(
        &self,
        star: &mut [Field; 3],
        components: usize,
        stage_dt: f64,
        forces: &[Vec<[f64; 3]>],
    ) {
        use rayon::prelude::*;
        let cell = self.cell_volume;
        let (markers, stencils) = (&self.markers, &self.stencils);
        star.par_iter_mut()
            .take(components)
            .enumerate()
            .for_each(|(c, field)| {
                let data = field.data_mut();
                for (b, set) in markers.iter().enumerate() {
                    let scale = stage_dt * set.volume / cell;
                    for (m, f) in forces[b].iter().enumerate() {
                        stencils[b].spread(c, data, m, f[c] * scale);
                    }
                }
            });
    }

    /// Slip of `velocity` at the markers (parallel over bodies and markers, with fixed
    /// reduction trees, so the RMS does not depend on the thread count; nothing allocated).
    pub fn slip(&self, velocity: &[Field; 3], components: usize) -> Slip {
        let fields = [velocity[0].data(), velocity[1].data(), velocity[2].data()];
        let combine = |a: (f64, f64), b: (f64, f64)| (a.0.max(b.0), a.1 + b.1);
        // (max, Σ d²) over the markers of body b.
        let body_slip = |b: usize| {
            let (body, set, stencils) = (&self.bodies[b], &self.markers[b], &self.stencils[b]);
            let active = &self.active[b];
            let marker = |m: usize| {
                if !active[m] {
                    return (0.0, 0.0);
                }
                let o = set.offsets[m];
                let target = body.velocity_at([
                    body.centre[0] + o[0],
                    body.centre[1] + o[1],
                    body.centre[2] + o[2],
                ]);
                let (mut max, mut sum) = (0.0f64, 0.0);
                for c in 0..components {
                    let d = (target[c] - stencils.interpolate(c, fields[c], m)).abs();
                    max = max.max(d);
                    sum += d * d;
                }
                (max, sum)
            };
            crate::field::ordered_reduce(0..set.offsets.len(), 64, (0.0, 0.0), &marker, &combine)
        };
        let (max, sum) =
            crate::field::ordered_reduce(0..self.bodies.len(), 1, (0.0, 0.0), &body_slip, &combine);
        let count: usize = self
            .active
            .iter()
            .map(|a| a.iter().filter(|&&on| on).count() * components)
            .sum();
        Slip {
            max,
            rms: (sum / count.max(1) as f64).sqrt(),
        }
    }

    /// Fluid momentum and angular momentum (about the centre) per unit density inside each
    /// body: Σ α u h³ and Σ α r × u h³ over the faces inside it (α the face's volume
    /// fraction from the level set).
    fn measure_internal_momentum(
        &self,
        velocity: &[Field; 3],
        out: &mut Vec<([f64; 3], [f64; 3])>,
    ) {
        out.clear();
        out.extend(
            self.interior
                .iter()
                .map(|faces| momentum_inside(faces, velocity)),
        );
    }

    /// Fluid momentum and angular momentum per unit density inside each body, ∫ u dV and
    /// ∫ r × u dV (m⁴/s, m⁵/s), as of the end of the last step.
    pub fn internal_momentum(&self) -> Option<&[([f64; 3], [f64; 3])]> {
        self.internal_momentum.as_deref()
    }

    /// Measure the internal momentum at the start of a step if it is not known.
    pub(crate) fn begin_step(&mut self, velocity: &[Field; 3]) {
        if let Some(contacts) = &mut self.contacts {
            contacts.begin_step();
        }
        if self.internal_momentum.is_none() {
            let mut now = std::mem::take(&mut self.momentum_scratch);
            self.measure_internal_momentum(velocity, &mut now);
            self.internal_momentum = Some(now);
        }
        if self.stage_momentum.is_none() && self.has_free_bodies() {
            self.stage_momentum = Some(
                self.interior
                    .iter()
                    .map(|faces| momentum_inside(faces, velocity))
                    .collect(),
            );
        }
    }

    /// The velocity was replaced (initial condition, checkpoint): remeasure next step.
    pub(crate) fn forget_internal_momentum(&mut self) {
        self.internal_momentum = None;
        self.stage_momentum = None;
    }

    /// Close a step of length `dt`: add the rate of change of the fluid momentum inside
    /// each body, ρ d/dt ∫_body u dV (and its moment), to the step-averaged IBM reaction —
    /// the load on the body is F = −ρ Σ F_l ΔV_l + ρ d/dt ∫_body u dV (Uhlmann 2005,
    /// Breugem 2012), the second term evaluated over the step; publish the loads.
    pub(crate) fn finish_step(&mut self, velocity: &[Field; 3], dt: f64, density: f64) {
        let mut now = std::mem::take(&mut self.momentum_scratch);
        self.measure_internal_momentum(velocity, &mut now);
        if let Some(before) = &self.internal_momentum {
            for (acc, ((p0, l0), (p1, l1))) in
                self.accumulating.iter_mut().zip(before.iter().zip(&now))
            {
                for a in 0..3 {
                    acc.force[a] += density * (p1[a] - p0[a]) / dt;
                    acc.torque[a] += density * (l1[a] - l0[a]) / dt;
                }
            }
        }
        // The buffers swap roles: no allocation per step.
        if let Some(before) = self.internal_momentum.replace(now) {
            self.momentum_scratch = before;
        }
        std::mem::swap(&mut self.loads, &mut self.accumulating);
        self.accumulating.fill(BodyLoads::default());
    }
}

/// Whether a body's markers move over a stage (prescribed translation, or free and not
/// held in place), so that its stencils are rebuilt every stage.
fn stencils_move(body: &Body) -> bool {
    body.follows_prescribed_path()
        || matches!(
            body.motion,
            Motion::Free {
                fixed_position: false,
                ..
            }
        )
}

/// Distance (m) between two points, the minimum image on periodic axes; flat (2-D) axes
/// do not count.
pub fn distance(grid: &Grid, periodic: [bool; 3], x: [f64; 3], y: [f64; 3]) -> f64 {
    let lengths = grid.lengths();
    let mut d2 = 0.0;
    for a in (0..3).filter(|&a| grid.n[a] > 1) {
        let mut d = (x[a] - y[a]).abs();
        if periodic[a] {
            d = d.min(lengths[a] - d);
        }
        d2 += d * d;
    }
    d2.sqrt()
}

/// Body `b`'s stencils at its current centre (every velocity component and the
/// cell-centred temperature); which of its markers force (`active`); whether any node
/// reaches a boundary layer.
#[allow(clippy::too_many_arguments)]
fn fill_stencils(
    grid: &Grid,
    periodic: [bool; 3],
    kernel: Kernel,
    b: usize,
    body: &Body,
    markers: &MarkerSet,
    stencils: &mut Stencils,
    active: &mut Vec<bool>,
) -> Result<bool> {
    let mut near = false;
    let lengths = grid.lengths();
    let at = |o: &[f64; 3]| [0, 1, 2].map(|a| body.centre[a] + o[a]);
    // Beyond a bounded face: inside the wall the body overlaps in a collision (the
    // contact slack of `fits_bounded_faces` bounds how far).
    active.clear();
    active.extend(markers.offsets.iter().map(|o| {
        let x = at(o);
        !(0..3).any(|a| {
            !periodic[a]
                && grid.n[a] > 1
                && (x[a] < grid.origin[a] || x[a] > grid.origin[a] + lengths[a])
        })
    }));
    stencils.reset(grid, kernel);
    for (o, &on) in markers.offsets.iter().zip(active.iter()) {
        if !on {
            stencils.markers.push(Default::default());
            continue;
        }
        match marker_stencil(grid, kernel, at(o), periodic) {
            Some((marker, reaches)) => {
                stencils.markers.push(marker);
                near |= reaches;
            }
            None => {
                return Err(invalid(
                    "body centre",
                    format!("{:?} (body {b})", body.centre),
                    "markers inside the domain",
                ))
            }
        }
    }
    Ok(near)
}

/// The faces (and, with heat, cells) inside a body, for the fluid momentum (and
/// enthalpy) it holds (see `interior_faces`).
#[derive(Clone, Debug, Default)]
struct Interior {
    /// Per component: (offset, volume-fraction weight, position relative to the centre).
    faces: [Vec<(usize, f64, [f64; 3])>; 3],
    /// The same for the cell centres (empty unless the flow carries heat).
    cells: Vec<(usize, f64, [f64; 3])>,
    /// Per axis, the exact moment of inertia of the body's volume over the one the
    /// weights give (1 where the discrete one vanishes, the in-plane axes of a disc).
    angular_scale: [f64; 3],
}

/// Fluid momentum and angular momentum per unit density inside a body.
fn momentum_inside(interior: &Interior, velocity: &[Field; 3]) -> ([f64; 3], [f64; 3]) {
    let (mut p, mut l) = ([0.0; 3], [0.0; 3]);
    for (c, list) in interior.faces.iter().enumerate() {
        let data = velocity[c].data();
        for &(o, w, r) in list {
            let mut m = [0.0; 3];
            m[c] = w * data[o];
            p[c] += m[c];
            l[0] += r[1] * m[2] - r[2] * m[1];
            l[1] += r[2] * m[0] - r[0] * m[2];
            l[2] += r[0] * m[1] - r[1] * m[0];
        }
    }
    for a in 0..3 {
        l[a] *= interior.angular_scale[a];
    }
    (p, l)
}

/// A free body's density, and no velocity along a held degree of freedom.
fn check_motion(b: usize, body: &Body) -> Result<()> {
    if let Motion::Free {
        density,
        fixed_position,
        fixed_rotation,
        release,
    } = body.motion
    {
        if !(density.is_finite() && density > 0.0) {
            return Err(invalid(
                "body density",
                format!("{density} (body {b})"),
                "a finite ρ_p > 0 kg/m³ for a free body",
            ));
        }
        if fixed_position && body.translates() {
            return Err(invalid(
                "body velocity",
                format!("{:?} (free body {b} with fixed_position)", body.velocity),
                "[0, 0, 0]: its centre is held",
            ));
        }
        if fixed_rotation && body.angular_velocity != [0.0; 3] {
            return Err(invalid(
                "body angular_velocity",
                format!(
                    "{:?} (free body {b} with fixed_rotation)",
                    body.angular_velocity
                ),
                "[0, 0, 0]: its rotation is held",
            ));
        }
        match release {
            Release::AtTime(t) if !(t.is_finite() && t >= 0.0) => {
                return Err(invalid(
                    "body release_time",
                    format!("{t} (body {b})"),
                    "a finite time >= 0 s",
                ))
            }
            Release::AtWallGap(g) if !(g.is_finite() && g >= 0.0) => {
                return Err(invalid(
                    "body release_gap",
                    format!("{g} (body {b})"),
                    "a finite gap >= 0 m",
                ))
            }
            _ => {}
        }
    }
    Ok(())
}

/// Finite kinematics and a centre inside the domain, for body `b`.
fn check_kinematics(grid: &Grid, b: usize, k: &Kinematics) -> Result<()> {
    let lengths = grid.lengths();
    for (name, v, unit) in [
        ("body velocity", k.velocity, "m/s"),
        ("body angular_velocity", k.angular_velocity, "rad/s"),
    ] {
        if v.iter().any(|x| !x.is_finite()) {
            return Err(invalid(
                name,
                format!("{v:?} (body {b})"),
                format!("finite {unit}"),
            ));
        }
    }
    for a in 0..3 {
        let x = k.centre[a] - grid.origin[a];
        if !(0.0..lengths[a]).contains(&x) {
            return Err(invalid(
                "body centre",
                format!("{:?} (body {b})", k.centre),
                format!(
                    "inside the domain: {:.4e} <= {} < {:.4e} m",
                    grid.origin[a],
                    ["x", "y", "z"][a],
                    grid.origin[a] + lengths[a]
                ),
            ));
        }
    }
    Ok(())
}

/// Faces of each velocity component (and with `heat` the cell centres) inside `body`, with the volume fraction of their
/// control volume from the level set φ = |x − c| − R (α = clamp(½ − φ/h, 0, 1)), times h³,
/// and their position relative to the centre (minimum image on periodic axes). The
/// weights of each component are rescaled to sum to the body's exact volume: the raw sum
/// jitters as a body moves over the grid, which in ρ_f d/dt ∫u dV shook a free body every
/// step (test `a_sphere_is_carried_by_a_stream_stably...`); rescaled, a uniform velocity inside gives
/// the same momentum wherever the body sits. Likewise the angular momentum is scaled by
/// the exact moment of inertia of the body's volume over the weights' one per axis, so a
/// rigid rotation inside gives exactly I_f ω: the weights overestimate I_f (the smeared
/// shell sits at larger radii), by 10 % or more at D/h 4, and Breugem's term ρ_f ΔL then
/// outweighs a body of density ratio 1.16, which spun up without bound.
fn interior_faces(grid: &Grid, periodic: [bool; 3], body: &Body, heat: bool, out: &mut Interior) {
    let (h, r) = (grid.h, body.shape.radius());
    // α = clamp(1/2 − (d − r)/h) is 0 from d = r + h/2 and 1 up to d = r − h/2.
    let outer2 = (r + 0.5 * h).powi(2);
    // (None inside a body thinner than a cell: α < 1 everywhere.)
    let inner2 = if r > 0.5 * h {
        (r - 0.5 * h).powi(2)
    } else {
        -1.0
    };
    let active = [0, 1, 2].map(|a| grid.n[a] > 1);
    let Interior { faces, cells, .. } = out;
    let [fx, fy, fz] = faces;
    let mut lists = vec![
        (Location::Face(Axis::X), fx),
        (Location::Face(Axis::Y), fy),
        (Location::Face(Axis::Z), fz),
    ];
    cells.clear();
    if heat {
        lists.push((Location::Centre, cells));
    }
    for (location, faces) in lists {
        faces.clear();
        // Index ranges covering the body plus a cell, unwrapped.
        let range = |a: usize| -> std::ops::RangeInclusive<isize> {
            if grid.n[a] == 1 {
                return 0..=0;
            }
            let offset = if location == Location::Face(Axis::ALL[a]) {
                1.0
            } else {
                0.5
            };
            let lo = (grid.cell_coordinate(a, body.centre[a] - r - h) - offset).floor() as isize;
            let hi = (grid.cell_coordinate(a, body.centre[a] + r + h) - offset).ceil() as isize;
            lo..=hi
        };
        for k in range(2) {
            for j in range(1) {
                for i in range(0) {
                    let x = grid.position(location, i, j, k);
                    let mut rel = [0.0; 3];
                    for a in (0..3).filter(|&a| active[a]) {
                        rel[a] = x[a] - body.centre[a];
                    }
                    // Most of the box around the body is outside or fully inside it: the
                    // square root only for the shell.
                    let d2 = rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2];
                    let alpha = if d2 >= outer2 {
                        continue;
                    } else if d2 <= inner2 {
                        1.0
                    } else {
                        (0.5 - (d2.sqrt() - r) / h).clamp(0.0, 1.0)
                    };
                    if alpha == 0.0 {
                        continue;
                    }
                    let mut index = [i, j, k];
                    let mut valid = true;
                    for a in 0..3 {
                        if periodic[a] {
                            index[a] = index[a].rem_euclid(grid.n[a] as isize);
                        } else if !(0..grid.n[a] as isize).contains(&index[a]) {
                            valid = false;
                        }
                    }
                    if valid {
                        faces.push((crate::field::offset_on(grid, index), alpha * h.powi(3), rel));
                    }
                }
            }
        }
        let sum: f64 = faces.iter().map(|f| f.1).sum();
        if sum > 0.0 {
            let scale = body.volume(h) / sum;
            faces.iter_mut().for_each(|f| f.1 *= scale);
        }
    }
    // About axis a, component c ≠ a contributes Σ w r_b² (b the third axis).
    let exact = body.moment_of_inertia(1.0, h);
    for a in 0..3 {
        let mut discrete = 0.0;
        for c in (0..3).filter(|&c| c != a) {
            let b = 3 - a - c;
            discrete += out.faces[c]
                .iter()
                .map(|f| f.1 * f.2[b] * f.2[b])
                .sum::<f64>();
        }
        out.angular_scale[a] = if discrete > 0.0 {
            exact / discrete
        } else {
            1.0
        };
    }
}

/// On a stretched axis a body, its markers' kernel stencils and the cells of its interior
/// must lie inside the uniform core (the kernels and the volume fractions assume the
/// spacing h).
fn fits_uniform_core(grid: &Grid, kernel: Kernel, b: usize, body: &Body) -> Result<()> {
    for a in (0..3).filter(|&a| !grid.is_uniform_along(a)) {
        let reach = body.shape.radius() + (0.5 * kernel.width() as f64 + 1.0) * grid.h;
        let [lo, hi] = grid.uniform_extent(a);
        let x = body.centre[a];
        if x - reach < lo || x + reach > hi {
            return Err(invalid(
                "body centre",
                format!("{:?} (body {b})", body.centre),
                format!(
                    "{:.4e} <= {} <= {:.4e} m: the body and its kernel stencils ({reach:.4e} m \
                     from the centre) must stay inside the uniform core of the stretched {} axis",
                    lo + reach,
                    ["x", "y", "z"][a],
                    hi - reach,
                    ["x", "y", "z"][a]
                ),
            ));
        }
    }
    Ok(())
}

/// A body may come close to a bounded face (the kernel is renormalised there) but not
/// cross it.
/// `slack` (m): how far a body in soft contact may overlap a face.
fn fits_bounded_faces(
    grid: &Grid,
    periodic: [bool; 3],
    b: usize,
    body: &Body,
    slack: f64,
) -> Result<()> {
    let lengths = grid.lengths();
    let r = body.shape.radius() - slack;
    for a in (0..3).filter(|&a| !periodic[a] && grid.n[a] > 1) {
        let (lo, hi) = (grid.origin[a] + r, grid.origin[a] + lengths[a] - r);
        if !(lo..=hi).contains(&body.centre[a]) {
            return Err(invalid(
                "body centre",
                format!("{:?} (body {b})", body.centre),
                format!(
                    "{lo:.4e} <= {} <= {hi:.4e} m: the body may not cross the bounded {} faces",
                    ["x", "y", "z"][a],
                    ["x", "y", "z"][a]
                ),
            ));
        }
    }
    Ok(())
}
