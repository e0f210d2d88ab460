//! Scene files: exact restart from a checkpoint, field output, and bad input named.

use ibm::scene::Scene;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ibmdem-scene-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A sphere in a small open stream (inflow, convective outflow, free-slip sides).
fn scene_text(max_steps: u64, directory: &Path, vtk_every: u64) -> String {
    format!(
        r#"
[domain]
cells = [32, 16, 16]
spacing = 0.25
[boundaries]
x_low = {{ type = "inflow", velocity = [1.0, 0.0, 0.0] }}
x_high = {{ type = "outflow" }}
y = {{ type = "free-slip" }}
z = {{ type = "free-slip" }}
[fluid]
density = 1.0
viscosity = 0.02
[[bodies]]
shape = "sphere"
radius = 0.75
centre = [2.6, 2.0, 2.05]
[stop]
max_steps = {max_steps}
[output]
directory = "{}"
vtk_every = {vtk_every}
loads_every = 1
"#,
        directory.display()
    )
}

/// 20 steps in one go equal 10 steps, a checkpoint, and 10 more from it — bit for bit,
/// fields and loads; the loads time series is continued, not restarted.
#[test]
fn restart_from_a_checkpoint_reproduces_a_continuous_run() {
    let base = scratch("restart");
    let (a, b) = (base.join("continuous"), base.join("split"));
    let continuous = Scene::parse(&scene_text(20, &a, 0), &base)
        .unwrap()
        .run(None, |_, _| {})
        .unwrap();
    let first = Scene::parse(&scene_text(10, &b, 0), &base)
        .unwrap()
        .run(None, |_, _| {})
        .unwrap();
    assert_eq!(first.steps, 10);
    let second = Scene::parse(&scene_text(20, &b, 0), &base)
        .unwrap()
        .run(Some(&first.checkpoint), |_, _| {})
        .unwrap();
    assert_eq!(second.steps, 20);
    assert_eq!(second.time.to_bits(), continuous.time.to_bits());
    assert_eq!(second.loads, continuous.loads);
    let fields = |p: &Path| std::fs::read(p).unwrap();
    assert!(
        fields(&second.checkpoint) == fields(&continuous.checkpoint),
        "checkpoints differ"
    );
    let rows = |d: &Path| std::fs::read_to_string(d.join("loads.csv")).unwrap();
    assert_eq!(
        rows(&a),
        rows(&b),
        "the split run's loads.csv continues the series"
    );
    assert_eq!(rows(&a).lines().count(), 21);
}

/// VTK snapshots are written at the requested cadence with the declared sizes.
#[test]
fn vtk_snapshots_are_complete() {
    let base = scratch("vtk");
    let r = Scene::parse(&scene_text(4, &base, 2), &base)
        .unwrap()
        .run(None, |_, _| {})
        .unwrap();
    assert_eq!(r.vtk_files, 2);
    let bytes = std::fs::read(base.join("flow_00000004.vtk")).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("DIMENSIONS 32 16 16") && text.contains("VECTORS velocity double"));
    let cells = 32 * 16 * 16;
    // Header + 1 scalar and 3 vector doubles per cell + separators.
    assert!(
        bytes.len() > 4 * 8 * cells && bytes.len() < 4 * 8 * cells + 400,
        "{}",
        bytes.len()
    );
}

/// Unknown keys, unknown values and out-of-range parameters are named.
#[test]
fn bad_scenes_name_the_key_and_the_allowed_values() {
    let base = scratch("bad");
    let good = scene_text(1, &base, 0);
    let typo = good.replace("viscosity = 0.02", "viscousity = 0.02");
    let e = Scene::parse(&typo, &base).err().unwrap().to_string();
    assert!(
        e.contains("viscousity") && e.contains("expected one of"),
        "{e}"
    );
    let value = good.replace("\"outflow\"", "\"exit\"");
    let e = Scene::parse(&value, &base).err().unwrap().to_string();
    assert!(e.contains("exit") && e.contains("free-slip"), "{e}");
    let negative = good.replace("viscosity = 0.02", "viscosity = -0.02");
    let e = Scene::parse(&negative, &base)
        .unwrap()
        .build()
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("viscosity") && e.contains("> 0"), "{e}");
    let outside = good.replace("centre = [2.6, 2.0, 2.05]", "centre = [9.0, 2.0, 2.05]");
    let e = Scene::parse(&outside, &base)
        .unwrap()
        .build()
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("body centre"), "{e}");
}

/// The shipped example scene parses and builds.
#[test]
fn example_scene_builds() {
    let text = include_str!("../examples/scenes/sphere_re100.toml");
    let fluid = Scene::parse(text, Path::new("examples/scenes"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(fluid.grid().n, [96, 48, 48]);
    assert_eq!(fluid.immersed().unwrap().bodies().len(), 1);
}
