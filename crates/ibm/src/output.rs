//! Files a run writes: checkpoints (exact restart), legacy-VTK snapshots for ParaView
//! (the flow, and the bodies as glyph points), and per-body time series (CSV: loads,
//! centre, velocity, angular velocity).
//!
//! Checkpoint format (version 1): one header line of `key=value` pairs, then the raw
//! little-endian f64 values of u, v, w and p including ghost layers, in storage order.
//! The header carries the grid, time, step count and mean-flow controller state, and the
//! state of every free body (`spin{b}=ωx,ωy,ωz`, `centre{b}=…`, `velocity{b}=…`, body
//! index b; files from before free translation carry only the spin; `inside{b}`, the
//! fluid momentum inside it that the next stage differences against; `released{b}=1` once
//! it follows its loads) and the stretched
//! contact duration (`contact_time`, once contacts have started) and the state of every
//! contact in progress (`contact{k}=body,partner,shear x,y,z,in_contact,age,impact_time,
//! impact_radius,impact_speed`, the partner `body{j}` or a face such as `z_low`; older
//! files without the impact speed read as gentle contacts), and for a flow that carries
//! heat `temperature=1` with the scaled formulation's decay rate (`decay_rate`), the heat
//! inside each body (`heat_inside`), every body's temperature (`body_temperatures`, a
//! lumped particle's current T_p) and the temperature field after p, which is everything a step depends on: the RK3 scheme's first stage has ζ = 0, so no
//! right-hand side of the previous step is needed, Δt follows from the velocity, and
//! prescribed bodies' kinematics come from the flow the checkpoint is loaded into.

use crate::error::{io, Error, Result};
use crate::field::Field;
use crate::fluid::Fluid;
use crate::grid::{Axis, Grid, Location};
use crate::immersed::contacts::{ContactRecord, Partner, WALL_NAMES};
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::path::Path;

const CHECKPOINT_VERSION: u32 = 1;

impl Fluid {
    /// Write everything needed to continue this run exactly.
    pub fn save_checkpoint(&self, path: &Path) -> Result<()> {
        let file = std::fs::File::create(path).map_err(|e| io(path, e))?;
        let mut w = BufWriter::new(file);
        let g = &self.grid;
        write!(
            w,
            "ibmdem-checkpoint version={CHECKPOINT_VERSION} n={},{},{} ghost={} h={:e} time={:e} steps={} driving_force={:e} bulk_before_correction={:e} driving_force_step_mean={:e}",
            g.n[0], g.n[1], g.n[2], g.ghost, g.h, self.time, self.steps,
            self.mean_flow.driving_force, self.mean_flow.bulk_before_correction,
            self.mean_flow.step_mean_driving_force
        )
        .map_err(|e| io(path, e))?;
        for (b, k) in self.free_bodies() {
            for (key, v) in [
                ("spin", k.angular_velocity),
                ("centre", k.centre),
                ("velocity", k.velocity),
            ] {
                write!(w, " {key}{b}={:e},{:e},{:e}", v[0], v[1], v[2]).map_err(|e| io(path, e))?;
            }
            let ib = self.immersed.as_ref().expect("free bodies are immersed");
            if ib.bodies()[b].motion.is_driven() {
                write!(w, " released{b}=1").map_err(|e| io(path, e))?;
            }
        }
        let inside = self
            .immersed
            .as_ref()
            .and_then(|ib| ib.stage_momentum.as_ref());
        for (b, _) in self.free_bodies() {
            if let Some((p, l)) = inside.map(|m| m[b]) {
                write!(
                    w,
                    " inside{b}={:e},{:e},{:e},{:e},{:e},{:e}",
                    p[0], p[1], p[2], l[0], l[1], l[2]
                )
                .map_err(|e| io(path, e))?;
            }
        }
        if let Some(t) = self
            .immersed
            .as_ref()
            .and_then(|ib| ib.stretched_contact_time())
        {
            write!(w, " contact_time={t:e}").map_err(|e| io(path, e))?;
        }
        // After the bodies' keys (readers of the header's start find those first).
        write!(w, " spacing={}", spacing_fingerprint(g)).map_err(|e| io(path, e))?;
        let history = self
            .immersed
            .as_ref()
            .map_or(Vec::new(), |ib| ib.contact_history());
        for (k, r) in history.iter().enumerate() {
            let partner = match r.partner {
                Partner::Body(b) => format!("body{b}"),
                Partner::Wall(name) => name.to_string(),
            };
            let s = &r.state;
            write!(
                w,
                " contact{k}={},{partner},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e}",
                r.body,
                s.shear[0],
                s.shear[1],
                s.shear[2],
                u8::from(s.in_contact),
                s.age,
                s.impact_time,
                s.impact_radius,
                s.impact_speed
            )
            .map_err(|e| io(path, e))?;
        }
        if let Some(t) = &self.temperature {
            write!(w, " temperature=1 decay_rate={:e}", t.decay_rate).map_err(|e| io(path, e))?;
            let ib = self.immersed.as_ref();
            for (key, values) in [
                ("heat_inside", ib.and_then(|ib| ib.temperature_inside())),
                (
                    "body_temperatures",
                    ib.and_then(|ib| ib.body_temperatures()),
                ),
            ] {
                if let Some(values) = values.filter(|v| !v.is_empty()) {
                    let list: Vec<String> = values.iter().map(|v| format!("{v:e}")).collect();
                    write!(w, " {key}={}", list.join(",")).map_err(|e| io(path, e))?;
                }
            }
        }
        writeln!(w).map_err(|e| io(path, e))?;
        let temperature = self.temperature.as_ref().map(|t| &t.field);
        for field in self
            .velocity
            .iter()
            .chain(std::iter::once(&self.pressure))
            .chain(temperature)
        {
            for v in field.data() {
                w.write_all(&v.to_le_bytes()).map_err(|e| io(path, e))?;
            }
        }
        w.flush().map_err(|e| io(path, e))
    }

    /// Continue from a checkpoint written by [`Fluid::save_checkpoint`] for the same grid.
    /// Parameters, boundary conditions and bodies come from this flow, not the file.
    pub fn load_checkpoint(&mut self, path: &Path) -> Result<()> {
        let c = read_checkpoint(path, &self.grid)?;
        match (&mut self.temperature, c.temperature) {
            (Some(t), Some((field, decay_rate))) => {
                t.field = field;
                t.decay_rate = decay_rate;
                // Ghosts from this flow's conditions, not the file's.
                t.fill_ghosts(&self.grid);
            }
            (None, None) => {}
            (mine, _) => {
                return Err(Error::Checkpoint {
                    path: path.display().to_string(),
                    reason: format!(
                        "the file {} a temperature field and this flow {}",
                        if mine.is_some() { "has no" } else { "holds" },
                        if mine.is_some() {
                            "carries heat"
                        } else {
                            "does not"
                        }
                    ),
                })
            }
        }
        let [u, v, w, p] = c.fields;
        self.velocity = [u, v, w];
        self.pressure = p;
        self.time = c.time;
        self.steps = c.steps;
        self.mean_flow.driving_force = c.driving_force;
        self.mean_flow.bulk_before_correction = c.bulk_before_correction;
        self.mean_flow.step_mean_driving_force = c.step_mean_driving_force;
        for (b, now) in self.free_bodies() {
            let vector = |key: &str| c.vectors.get(&format!("{key}{b}")).copied();
            let angular_velocity = vector("spin").ok_or_else(|| Error::Checkpoint {
                path: path.display().to_string(),
                reason: format!("body {b} is free but the header has no `spin{b}`"),
            })?;
            let k = crate::body::Kinematics {
                centre: vector("centre").unwrap_or(now.centre),
                velocity: vector("velocity").unwrap_or(now.velocity),
                angular_velocity,
            };
            let time = self.time;
            let ib = self.immersed.as_mut().expect("free bodies are immersed");
            ib.set_kinematics(b, k, time)?;
            if c.released.contains(&b) {
                ib.release(b);
            }
        }
        if let (Some(t), Some(ib)) = (c.contact_time, self.immersed.as_mut()) {
            ib.set_stretched_contact_time(t);
        }
        if let Some(ib) = self.immersed.as_mut() {
            ib.set_contact_history(c.contacts)?;
        } else if !c.contacts.is_empty() {
            return Err(Error::Checkpoint {
                path: path.display().to_string(),
                reason: "contacts in progress but this flow has no bodies".into(),
            });
        }
        self.velocity_replaced();
        if let Some(ib) = self.immersed.as_mut() {
            ib.restore_stage_momentum(&self.velocity, &c.inside);
            // After the bodies are placed (placing forgets the heat inside).
            ib.restore_internal_enthalpy(c.heat_inside)?;
            if let Some(t) = &c.body_temperatures {
                ib.set_body_temperatures(t)?;
            }
        }
        Ok(())
    }

    /// (body index, kinematics) of every free body.
    fn free_bodies(&self) -> Vec<(usize, crate::body::Kinematics)> {
        self.immersed.as_ref().map_or(Vec::new(), |ib| {
            ib.bodies()
                .iter()
                .enumerate()
                .filter(|(_, b)| b.motion.is_free())
                .map(|(i, b)| (i, b.kinematics()))
                .collect()
        })
    }
}

/// The velocity fields of a checkpoint written on `grid` (e.g. a converged run used as
/// the initial condition of another on the same grid).
pub fn read_checkpoint_velocity(path: &Path, grid: &Grid) -> Result<[Field; 3]> {
    let [u, v, w, _] = read_checkpoint(path, grid)?.fields;
    Ok([u, v, w])
}

/// Everything a checkpoint holds.
struct Checkpoint {
    time: f64,
    steps: u64,
    driving_force: f64,
    bulk_before_correction: f64,
    step_mean_driving_force: f64,
    /// Free bodies' vectors by key (`spin3`, `centre3`, `velocity3`).
    vectors: std::collections::HashMap<String, [f64; 3]>,
    /// Stretched contact duration (s), once contacts have started.
    contact_time: Option<f64>,
    /// Free bodies' internal fluid momentum and angular momentum per unit density at the
    /// last stage, by body index.
    inside: std::collections::HashMap<usize, ([f64; 3], [f64; 3])>,
    /// Free bodies already released (their release condition was met).
    released: std::collections::HashSet<usize>,
    /// Contacts in progress, in the order written.
    contacts: Vec<ContactRecord>,
    /// u, v, w, p with ghosts.
    fields: [Field; 4],
    /// The temperature with ghosts and the scaled formulation's decay rate (1/m), when
    /// the flow carried heat.
    temperature: Option<(Field, f64)>,
    /// ∫_body T dV per body at the checkpoint (K m³), when measured.
    heat_inside: Option<Vec<f64>>,
    /// Every body's surface temperature (K; lumped particles' current T_p).
    body_temperatures: Option<Vec<f64>>,
}

fn read_checkpoint(path: &Path, grid: &Grid) -> Result<Checkpoint> {
    let bad = |reason: String| Error::Checkpoint {
        path: path.display().to_string(),
        reason,
    };
    let file = std::fs::File::open(path).map_err(|e| io(path, e))?;
    let mut r = BufReader::new(file);
    let mut header = String::new();
    r.read_line(&mut header).map_err(|e| io(path, e))?;
    let mut words = header.split_whitespace();
    if words.next() != Some("ibmdem-checkpoint") {
        return Err(bad("not an ibmdem checkpoint (bad first word)".into()));
    }
    let pairs: std::collections::HashMap<&str, &str> =
        words.filter_map(|w| w.split_once('=')).collect();
    let get = |key: &str| {
        pairs
            .get(key)
            .copied()
            .ok_or_else(|| bad(format!("header lacks `{key}`")))
    };
    let number = |key: &str| -> Result<f64> {
        get(key)?
            .parse()
            .map_err(|_| bad(format!("`{key}` is not a number")))
    };
    if get("version")? != CHECKPOINT_VERSION.to_string() {
        return Err(bad(format!(
            "version {} (this build reads {CHECKPOINT_VERSION})",
            get("version")?
        )));
    }
    let g = grid;
    let expected = format!("{},{},{}", g.n[0], g.n[1], g.n[2]);
    if get("n")? != expected
        || get("ghost")? != g.ghost.to_string()
        || (number("h")? - g.h).abs() > 1e-12 * g.h
    {
        return Err(bad(format!(
            "grid n={} ghost={} h={} does not match this run's n={expected} ghost={} h={:e}",
            get("n")?,
            get("ghost")?,
            get("h")?,
            g.ghost,
            g.h
        )));
    }
    // Checkpoints from before stretched grids carry no `spacing`: they are uniform.
    let spacing = pairs.get("spacing").copied().unwrap_or("uniform");
    if spacing != spacing_fingerprint(g) {
        return Err(bad(format!(
            "grid spacing {spacing} does not match this run's {}",
            spacing_fingerprint(g)
        )));
    }
    let time = number("time")?;
    let steps = get("steps")?
        .parse()
        .map_err(|_| bad("`steps` is not an integer".into()))?;
    let driving_force = number("driving_force")?;
    let bulk_before_correction = number("bulk_before_correction")?;
    // Written since the step-averaged pressure gradient was added; older files lack it.
    let step_mean_driving_force = match pairs.contains_key("driving_force_step_mean") {
        true => number("driving_force_step_mean")?,
        false => driving_force,
    };
    let mut vectors = std::collections::HashMap::new();
    for (key, value) in &pairs {
        let body_key = ["spin", "centre", "velocity"]
            .iter()
            .find_map(|prefix| key.strip_prefix(prefix).map(|b| (prefix, b)));
        if let Some((prefix, b)) = body_key {
            b.parse::<usize>()
                .map_err(|_| bad(format!("`{key}` is not {prefix}<body index>")))?;
            let v: Vec<f64> = value
                .split(',')
                .map(str::parse)
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| bad(format!("`{key}` is not three numbers")))?;
            let vector: [f64; 3] = v
                .try_into()
                .map_err(|_| bad(format!("`{key}` is not three numbers")))?;
            vectors.insert(key.to_string(), vector);
        }
    }
    let mut inside = std::collections::HashMap::new();
    for (key, value) in &pairs {
        if let Some(b) = key.strip_prefix("inside") {
            let b: usize = b
                .parse()
                .map_err(|_| bad(format!("`{key}` is not inside<body index>")))?;
            let v: Vec<f64> = value
                .split(',')
                .map(str::parse)
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| bad(format!("`{key}` is not six numbers")))?;
            if v.len() != 6 {
                return Err(bad(format!("`{key}` is not six numbers")));
            }
            inside.insert(b, ([v[0], v[1], v[2]], [v[3], v[4], v[5]]));
        }
    }
    let released = pairs
        .keys()
        .filter_map(|k| k.strip_prefix("released")?.parse().ok())
        .collect();
    let contact_time = match pairs.contains_key("contact_time") {
        true => Some(number("contact_time")?),
        false => None,
    };
    let mut contacts = Vec::new();
    for k in 0.. {
        let key = format!("contact{k}");
        let Some(value) = pairs.get(key.as_str()) else {
            break;
        };
        let malformed = || {
            bad(format!(
                "`{key}` is not body,partner,shear x,y,z,in_contact,age,impact_time,impact_radius[,impact_speed]"
            ))
        };
        let words: Vec<&str> = value.split(',').collect();
        // Checkpoints before the impact speed was kept have nine words: a gentle contact.
        if !(9..=10).contains(&words.len()) {
            return Err(malformed());
        }
        let body: usize = words[0].parse().map_err(|_| malformed())?;
        let partner = match words[1].strip_prefix("body") {
            Some(b) => Partner::Body(b.parse().map_err(|_| malformed())?),
            None => Partner::Wall(
                WALL_NAMES
                    .into_iter()
                    .find(|&n| n == words[1])
                    .ok_or_else(malformed)?,
            ),
        };
        let v: Vec<f64> = words[2..]
            .iter()
            .map(|w| w.parse())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| malformed())?;
        contacts.push(ContactRecord {
            body,
            partner,
            state: dem::ContactState {
                shear: [v[0], v[1], v[2]],
                in_contact: v[3] != 0.0,
                age: v[4],
                impact_time: v[5],
                impact_radius: v[6],
                impact_speed: v.get(7).copied().unwrap_or(0.0),
            },
        });
    }
    let mut read_field = || -> Result<Field> {
        let mut field = Field::zeros(grid);
        let mut bytes = [0u8; 8];
        for v in field.data_mut() {
            r.read_exact(&mut bytes)
                .map_err(|e| bad(format!("truncated data ({e})")))?;
            *v = f64::from_le_bytes(bytes);
        }
        Ok(field)
    };
    let fields = [read_field()?, read_field()?, read_field()?, read_field()?];
    let list = |key: &str| {
        pairs
            .get(key)
            .map(|v| {
                v.split(',')
                    .map(str::parse)
                    .collect::<std::result::Result<Vec<f64>, _>>()
                    .map_err(|_| bad(format!("`{key}` is not a list of numbers")))
            })
            .transpose()
    };
    let heat_inside = list("heat_inside")?;
    let body_temperatures = list("body_temperatures")?;
    let temperature = match pairs.contains_key("temperature") {
        true => Some((read_field()?, number("decay_rate")?)),
        false => None,
    };
    Ok(Checkpoint {
        time,
        steps,
        driving_force,
        bulk_before_correction,
        step_mean_driving_force,
        vectors,
        contact_time,
        inside,
        released,
        contacts,
        fields,
        temperature,
        heat_inside,
        body_temperatures,
    })
}

/// `uniform`, or for a stretched grid the cell counts of each axis's core and the domain
/// lengths (enough to tell two stretched grids apart in practice).
fn spacing_fingerprint(g: &Grid) -> String {
    if g.is_uniform() {
        return "uniform".into();
    }
    let lengths = g.lengths();
    (0..3)
        .map(|a| {
            let core = g.uniform_core(a);
            format!("{}-{}:{:.12e}", core.start, core.end, lengths[a])
        })
        .collect::<Vec<_>>()
        .join(",")
}

/// Write a legacy-VTK (binary, big-endian) snapshot: cell-centred velocity (face values
/// averaged onto the centres) and pressure, on the lattice of cell centres (structured
/// points when uniform, a rectilinear grid with its coordinates when stretched).
pub fn write_vtk(fluid: &Fluid, path: &Path) -> Result<()> {
    let grid = fluid.grid();
    let file = std::fs::File::create(path).map_err(|e| io(path, e))?;
    let mut w = BufWriter::new(file);
    let [nx, ny, nz] = grid.n;
    let lower = grid.position(Location::Centre, 0, 0, 0);
    let mut out = || -> std::io::Result<()> {
        write!(
            w,
            "# vtk DataFile Version 3.0\nibmdem t={:e} step={}\nBINARY\n",
            fluid.time(),
            fluid.steps()
        )?;
        if grid.is_uniform() {
            write!(
                w,
                "DATASET STRUCTURED_POINTS\nDIMENSIONS {nx} {ny} {nz}\nORIGIN {:e} {:e} {:e}\nSPACING {:e} {:e} {:e}\n",
                lower[0], lower[1], lower[2], grid.h, grid.h, grid.h
            )?;
        } else {
            write!(w, "DATASET RECTILINEAR_GRID\nDIMENSIONS {nx} {ny} {nz}\n")?;
            for a in 0..3 {
                writeln!(w, "{}_COORDINATES {} double", ["X", "Y", "Z"][a], grid.n[a])?;
                for i in 0..grid.n[a] {
                    w.write_all(&grid.centre(a, i as isize).to_be_bytes())?;
                }
                writeln!(w)?;
            }
        }
        write!(w, "POINT_DATA {}\n", grid.cells())?;
        writeln!(w, "SCALARS pressure double 1\nLOOKUP_TABLE default")?;
        let p = fluid.pressure();
        for_cells(grid.n, |i, j, k| w.write_all(&p.at(i, j, k).to_be_bytes()))?;
        if let Some(t) = fluid.temperature() {
            writeln!(w, "\nSCALARS temperature double 1\nLOOKUP_TABLE default")?;
            for_cells(grid.n, |i, j, k| w.write_all(&t.at(i, j, k).to_be_bytes()))?;
        }
        writeln!(w, "\nVECTORS velocity double")?;
        let vel = fluid.velocity();
        let two_d = grid.is_two_dimensional();
        for_cells(grid.n, |i, j, k| {
            for c in Axis::ALL {
                let value = if two_d && c == Axis::Z {
                    0.0
                } else {
                    centre_value(&vel[c.index()], c, [i, j, k])
                };
                w.write_all(&value.to_be_bytes())?;
            }
            Ok(())
        })?;
        writeln!(w)?;
        w.flush()
    };
    out().map_err(|e| io(path, e))
}

/// The bodies as legacy-VTK polydata: one vertex per body centre with its radius,
/// velocity and angular velocity as point data (ParaView: Glyph filter, sphere glyph,
/// scale by `radius`, factor 2). Written next to the flow snapshots.
pub fn write_bodies_vtk(fluid: &Fluid, path: &Path) -> Result<()> {
    let bodies = fluid.immersed().map_or(&[][..], |ib| ib.bodies());
    let file = std::fs::File::create(path).map_err(|e| io(path, e))?;
    let mut w = BufWriter::new(file);
    let mut out = || -> std::io::Result<()> {
        let n = bodies.len();
        writeln!(
            w,
            "# vtk DataFile Version 3.0\nibmdem bodies t={:e} step={}\nASCII\nDATASET POLYDATA\nPOINTS {n} double",
            fluid.time(),
            fluid.steps()
        )?;
        for b in bodies {
            writeln!(w, "{:e} {:e} {:e}", b.centre[0], b.centre[1], b.centre[2])?;
        }
        writeln!(w, "VERTICES {n} {}", 2 * n)?;
        for i in 0..n {
            writeln!(w, "1 {i}")?;
        }
        writeln!(
            w,
            "POINT_DATA {n}\nSCALARS radius double 1\nLOOKUP_TABLE default"
        )?;
        for b in bodies {
            writeln!(w, "{:e}", b.shape.radius())?;
        }
        for (name, get) in [
            (
                "velocity",
                (|b: &crate::body::Body| b.velocity) as fn(&crate::body::Body) -> [f64; 3],
            ),
            ("angular_velocity", |b| b.angular_velocity),
        ] {
            writeln!(w, "VECTORS {name} double")?;
            for b in bodies {
                let v = get(b);
                writeln!(w, "{:e} {:e} {:e}", v[0], v[1], v[2])?;
            }
        }
        w.flush()
    };
    out().map_err(|e| io(path, e))
}

/// A time-series file, new or (`append`, after a restart) continued; whether it already
/// existed (then it has its header).
fn open_series(path: &Path, append: bool) -> Result<(BufWriter<std::fs::File>, bool)> {
    open_series_with(path, append, None)
}

/// [`open_series`]; when appending to a file with a first line, it must be `header` (a
/// file started by an older version with other columns is refused, not mixed).
fn open_series_with(
    path: &Path,
    append: bool,
    header: Option<&str>,
) -> Result<(BufWriter<std::fs::File>, bool)> {
    let exists = append && path.exists();
    if let (true, Some(header)) = (exists, header) {
        let file = std::fs::File::open(path).map_err(|e| io(path, e))?;
        let mut first = String::new();
        BufReader::new(file)
            .read_line(&mut first)
            .map_err(|e| io(path, e))?;
        if !first.is_empty() && first.trim_end() != header {
            return Err(io(
                path,
                format!(
                    "its columns `{}` are not this version's `{header}`: move it aside to restart",
                    first.trim_end()
                ),
            ));
        }
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(append)
        .write(true)
        .truncate(!append)
        .open(path)
        .map_err(|e| io(path, e))?;
    Ok((BufWriter::new(file), exists))
}

/// The collision log as CSV: body, partner (`body N` or the wall's face), start and end
/// (s; empty while in contact), impact normal velocity (m/s), largest overlap (m).
/// `append` (after a restart) adds the log's rows to an existing file; a contact in
/// progress at the restart then appears twice, its second row starting at the restart.
pub fn write_collisions(
    path: &Path,
    log: &crate::immersed::contacts::CollisionLog,
    append: bool,
) -> Result<()> {
    use crate::immersed::contacts::Partner;
    let (mut w, exists) = open_series(path, append)?;
    let mut out = || -> std::io::Result<()> {
        if !exists {
            writeln!(
                w,
                "body,partner,start,end,impact_normal_velocity,max_overlap"
            )?;
        }
        for c in &log.collisions {
            let partner = match c.partner {
                Partner::Body(b) => format!("body {b}"),
                Partner::Wall(name) => name.to_string(),
            };
            let end = c.end.map_or(String::new(), |t| format!("{t:e}"));
            writeln!(
                w,
                "{},{partner},{:e},{end},{:e},{:e}",
                c.body, c.start, c.impact_normal_velocity, c.max_overlap
            )?;
        }
        w.flush()
    };
    out().map_err(|e| io(path, e))
}

/// Average of the two faces of cell (i, j, k) normal to `axis`.
fn centre_value(field: &Field, axis: Axis, [i, j, k]: [isize; 3]) -> f64 {
    let mut lower = [i, j, k];
    lower[axis.index()] -= 1;
    0.5 * (field.at(i, j, k) + field.at(lower[0], lower[1], lower[2]))
}

fn for_cells(
    n: [usize; 3],
    mut f: impl FnMut(isize, isize, isize) -> std::io::Result<()>,
) -> std::io::Result<()> {
    for k in 0..n[2] as isize {
        for j in 0..n[1] as isize {
            for i in 0..n[0] as isize {
                f(i, j, k)?;
            }
        }
    }
    Ok(())
}

/// Per-body force and torque time series, one CSV row per body per record:
/// `step,time,body,fx,fy,fz,tx,ty,tz` (N, N m; step-averaged hydrodynamic loads), the
/// centre, velocity and angular velocity, and `cfx..ctz`, the step-averaged contact force
/// and torque (contacts, walls, lubrication; zero without contacts).
pub struct LoadsWriter {
    path: std::path::PathBuf,
    out: BufWriter<std::fs::File>,
}

impl LoadsWriter {
    /// Create the file (appending when `append`, e.g. after a restart) and write the header
    /// if it is new.
    pub fn create(path: &Path, append: bool) -> Result<Self> {
        const HEADER: &str =
            "step,time,body,fx,fy,fz,tx,ty,tz,x,y,z,vx,vy,vz,wx,wy,wz,cfx,cfy,cfz,ctx,cty,ctz";
        let (mut out, exists) = open_series_with(path, append, Some(HEADER))?;
        if !exists {
            writeln!(out, "{HEADER}").map_err(|e| io(path, e))?;
        }
        Ok(LoadsWriter {
            path: path.to_path_buf(),
            out,
        })
    }

    /// Append the current loads of every body.
    pub fn record(&mut self, fluid: &Fluid) -> Result<()> {
        let Some(ib) = fluid.immersed() else {
            return Ok(());
        };
        let contact = ib
            .contact_loads()
            .unwrap_or_else(|| vec![Default::default(); ib.bodies().len()]);
        for (b, ((l, body), c)) in ib.loads().iter().zip(ib.bodies()).zip(&contact).enumerate() {
            let mut row = format!("{},{:e},{b}", fluid.steps(), fluid.time());
            for v in [
                l.force,
                l.torque,
                body.centre,
                body.velocity,
                body.angular_velocity,
                c.force,
                c.torque,
            ] {
                for x in v {
                    row.push_str(&format!(",{x:e}"));
                }
            }
            writeln!(self.out, "{row}").map_err(|e| io(&self.path, e))?;
        }
        Ok(())
    }

    pub fn flush(&mut self) -> Result<()> {
        self.out.flush().map_err(|e| io(&self.path, e))
    }
}
