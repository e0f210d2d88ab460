//! Every numeric option of every subcommand, given zero, a negative number, NaN,
//! infinity and a huge value: the binary either accepts the value (where it is physically
//! valid, listed per option below, and then finishes quickly) or exits with an error that
//! names the option — never a panic, a hang or silent garbage. Negative numbers must reach
//! the range check (`--re -1`), not be taken for an unknown flag.

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const VALUES: [&str; 5] = ["0", "-1", "nan", "inf", "1e300"];

/// A cheap valid invocation and, per option, the values of [`VALUES`] that are valid.
struct Case {
    base: Vec<String>,
    options: Vec<(&'static str, Vec<&'static str>)>,
}

fn case(base: &[&str], options: &[(&'static str, &[&'static str])]) -> Case {
    Case {
        base: base.iter().map(|s| s.to_string()).collect(),
        options: options.iter().map(|(o, ok)| (*o, ok.to_vec())).collect(),
    }
}

fn scratch(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("ibmdem-cli-inputs-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir.display().to_string()
}

/// A valid pair impact (the check-contract case).
const COLLIDE: [&str; 20] = [
    "dem",
    "collide",
    "--model",
    "hertz",
    "--radius",
    "0.002",
    "--density",
    "2000",
    "--young",
    "5e7",
    "--poisson",
    "0.25",
    "--restitution",
    "0.7",
    "--friction",
    "0.2",
    "--speed",
    "1.0",
    "--angle",
    "30",
];

fn cases() -> Vec<Case> {
    let collide = COLLIDE;
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut v: Vec<&'static str> = collide.to_vec();
        v.extend_from_slice(extra);
        v
    };
    let drag_out = scratch("drag-curve");
    let lift_out = scratch("lift");
    let torque_out = scratch("torque");
    let arrays_out = scratch("arrays");
    let suspension_out = scratch("suspension");
    let random_out = scratch("arrays-random");
    let isolated_options: &[(&'static str, &[&'static str])] = &[
        ("--re", &[]),
        ("--d-over-dx", &[]),
        ("--upstream", &[]),
        ("--max-time", &[]),
        ("--steady-tolerance", &[]),
        ("--shear", &["0", "-1"]),
        ("--spin", &["0", "-1"]),
        ("--cfl", &[]),
        ("--growth", &[]),
        // 0 turns grid sequencing off.
        ("--coarse-d-over-dx", &["0"]),
    ];
    vec![
        case(&["taylor-green", "--n", "8"], &[("--n", &[])]),
        case(
            &["cavity", "--re", "10", "--n", "8"],
            &[("--re", &[]), ("--n", &[])],
        ),
        case(
            &["bench-step", "--n", "8", "--steps", "1"],
            &[("--n", &[]), ("--steps", &[])],
        ),
        case(
            &["bench-poisson", "--n", "8", "--solves", "1"],
            &[("--n", &[]), ("--solves", &[])],
        ),
        case(
            &[
                "bench-ibm",
                "--lattice",
                "sc",
                "--phi",
                "0.125",
                "--d-over-dx",
                "8",
                "--steps",
                "1",
            ],
            &[
                ("--phi", &[]),
                ("--d-over-dx", &[]),
                ("--re", &["0"]),
                ("--steps", &[]),
                // An ordered lattice has one unit cell: any count is refused.
                ("--particles", &[]),
            ],
        ),
        case(
            &[
                "array",
                "--lattice",
                "sc",
                "--phi",
                "0.1",
                "--re",
                "0",
                "--d-over-dx",
                "4",
            ],
            &[("--phi", &[]), ("--re", &["0"]), ("--d-over-dx", &[])],
        ),
        case(
            &[
                "array",
                "--lattice",
                "random",
                "--phi",
                "0.1",
                "--re",
                "0",
                "--d-over-dx",
                "4",
                "--particles",
                "4",
            ],
            &[("--particles", &[]), ("--seed", &["0"]), ("--gap", &["0"])],
        ),
        case(
            &[
                "array",
                "--lattice",
                "bidisperse",
                "--phi",
                "0.1",
                "--re",
                "0",
                "--d-over-dx",
                "8",
                "--particles",
                "4",
                "--size-ratio",
                "2",
                "--small-fraction",
                "0.5",
            ],
            &[("--size-ratio", &[]), ("--small-fraction", &[])],
        ),
        case(
            &[
                "settling",
                "--diameter",
                "0.015",
                "--density",
                "1120",
                "--fluid-density",
                "965",
                "--viscosity",
                "0.212",
                "--box",
                "0.06,0.06,0.09",
                "--gap",
                "0.045",
                "--d-over-dx",
                "6",
                "--end-time",
                "0.3",
            ],
            &[
                ("--diameter", &[]),
                ("--density", &[]),
                ("--fluid-density", &[]),
                ("--viscosity", &[]),
                ("--gap", &["0"]),
                ("--d-over-dx", &[]),
                ("--end-time", &[]),
                // 0: explicit diffusion; Crank–Nicolson is stable at any Fourier number.
                ("--fourier", &["0", "1e300"]),
                ("--restitution-dry", &[]),
            ],
        ),
        case(
            &[
                "bounce",
                "--diameter",
                "0.004",
                "--density",
                "7800",
                "--fluid-density",
                "953",
                "--viscosity",
                "0.02",
                "--speed",
                "0.577",
                "--d-over-dx",
                "4",
            ],
            &[
                ("--diameter", &[]),
                ("--density", &[]),
                ("--fluid-density", &[]),
                ("--viscosity", &[]),
                ("--speed", &[]),
                ("--d-over-dx", &[]),
                ("--restitution-dry", &[]),
            ],
        ),
        case(
            &["collide-heat", "--d-over-dx", "6"],
            &[
                ("--diameter", &[]),
                ("--speed", &[]),
                ("--t1", &[]),
                ("--t2", &[]),
                ("--fluid-conductivity", &[]),
                ("--fluid-density", &[]),
                ("--viscosity", &[]),
                ("--fluid-heat-capacity", &[]),
                ("--d-over-dx", &[]),
                ("--cfl", &[]),
            ],
        ),
        case(
            &["rotate", "--re-omega", "0.1", "--d-over-dx", "4"],
            &[("--re-omega", &[]), ("--d-over-dx", &[]), ("--box", &[])],
        ),
        case(
            &[
                "sphere",
                "--re",
                "10",
                "--d-over-dx",
                "4",
                "--max-time",
                "1",
            ],
            isolated_options,
        ),
        case(
            &[
                "cylinder",
                "--re",
                "10",
                "--d-over-dx",
                "4",
                "--max-time",
                "1",
            ],
            isolated_options,
        ),
        case(
            &[
                "calibrate",
                "drag-curve",
                "--re",
                "20",
                "--d-over-dx",
                "4",
                "--out",
                &drag_out,
            ],
            &[("--re", &[]), ("--d-over-dx", &[]), ("--target-error", &[])],
        ),
        case(
            &[
                "calibrate",
                "lift",
                "--mode",
                "spin",
                "--re",
                "20",
                "--param",
                "0.5",
                "--d-over-dx",
                "4",
                "--out",
                &lift_out,
            ],
            &[("--re", &[]), ("--param", &[]), ("--d-over-dx", &[])],
        ),
        case(
            &[
                "calibrate",
                "torque",
                "--re-omega",
                "20",
                "--d-over-dx",
                "4",
                "--out",
                &torque_out,
            ],
            &[("--re-omega", &[]), ("--d-over-dx", &[]), ("--box", &[])],
        ),
        case(
            &[
                "calibrate",
                "suspension",
                "--phi",
                "0.2",
                "--particles",
                "2",
                "--d-over-dx",
                "6",
                "--galileo",
                "10",
                "--end-time",
                "2",
                "--averaging-start",
                "1",
                "--batches",
                "2",
                "--out",
                &suspension_out,
            ],
            &[
                ("--phi", &[]),
                ("--galileo", &[]),
                ("--density-ratio", &[]),
                ("--particles", &[]),
                ("--d-over-dx", &[]),
                ("--end-time", &[]),
                ("--averaging-start", &["0"]),
                ("--batches", &[]),
                ("--seed", &["0"]),
            ],
        ),
        case(
            &[
                "calibrate",
                "arrays",
                "--lattice",
                "sc",
                "--phi",
                "0.1",
                "--re",
                "0",
                "--d-over-dx",
                "4",
                "--out",
                &arrays_out,
            ],
            &[("--phi", &[]), ("--re", &["0"]), ("--d-over-dx", &[])],
        ),
        case(
            &[
                "calibrate",
                "arrays",
                "--lattice",
                "random",
                "--phi",
                "0.1",
                "--re",
                "0",
                "--d-over-dx",
                "4",
                "--realisations",
                "1",
                "--out",
                &random_out,
            ],
            &[
                ("--realisations", &[]),
                ("--particles", &[]),
                ("--gap", &["0"]),
            ],
        ),
        case(
            &[
                "closure", "drag", "--model", "beetstra", "--re", "10", "--phi", "0.2",
            ],
            // Correlations evaluate any finite input (flagged when out of range).
            &[("--re", &["0", "1e300"]), ("--phi", &["0"])],
        ),
        case(
            &[
                "closure", "nusselt", "--model", "gunn", "--re", "10", "--pr", "0.7", "--phi",
                "0.3",
            ],
            &[
                ("--re", &["0", "1e300"]),
                ("--pr", &["1e300"]),
                ("--phi", &["0"]),
            ],
        ),
        case(
            &[
                "closure",
                "lift",
                "--model",
                "saffman-mei",
                "--re",
                "1",
                "--re-shear",
                "0.5",
            ],
            &[("--re", &["0", "1e300"]), ("--re-shear", &["0", "1e300"])],
        ),
        case(
            &[
                "closure",
                "torque",
                "--model",
                "rotating-sphere",
                "--re-omega",
                "1",
            ],
            &[("--re-omega", &["0", "1e300"])],
        ),
        case(
            &collide,
            &[
                ("--radius", &[]),
                ("--density", &[]),
                ("--young", &[]),
                ("--poisson", &["0"]),
                ("--restitution", &[]),
                ("--friction", &["0", "1e300"]),
                ("--speed", &[]),
                ("--angle", &["0"]),
                ("--dt", &[]),
            ],
        ),
        case(
            &with(&["--wall"]),
            &[("--wall-young", &[]), ("--wall-poisson", &["0"])],
        ),
        case(
            &with(&["--conduction", "sun-chen"]),
            &[
                ("--conductivity", &[]),
                ("--heat-capacity", &["1e300"]),
                ("--t1", &["1e300"]),
                ("--t2", &["1e300"]),
            ],
        ),
        case(
            &[
                "dem",
                "settle",
                "--nx",
                "2",
                "--nz",
                "2",
                "--spacing",
                "0.0021",
                "--steps",
                "5",
            ],
            &[
                ("--nx", &[]),
                ("--nz", &[]),
                ("--spacing", &[]),
                ("--steps", &[]),
            ],
        ),
    ]
}

/// Run the binary with a time limit: (exit code, stderr); None if it was killed.
fn run(args: &[String], limit: Duration) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ibmdem"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("waitable") {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .expect("piped")
                .read_to_string(&mut err)
                .ok();
            return (status.code(), err);
        }
        if start.elapsed() > limit {
            child.kill().ok();
            child.wait().ok();
            return (None, format!("killed after {limit:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// `base` with `option` set to `value` (replaced when present, else appended).
fn with_value(base: &[String], option: &str, value: &str) -> Vec<String> {
    let mut args = base.to_vec();
    match args.iter().position(|a| a == option) {
        Some(i) => args[i + 1] = value.to_string(),
        None => {
            args.push(option.to_string());
            args.push(value.to_string());
        }
    }
    // `--domain`-style list options take the bad value as their first entry.
    args
}

#[test]
fn every_numeric_option_is_checked_and_named() {
    let mut failures = Vec::new();
    for case in cases() {
        for (option, valid) in &case.options {
            for value in VALUES {
                let args = with_value(&case.base, option, value);
                let (code, stderr) = run(&args, Duration::from_secs(120));
                let shown = format!("ibmdem {}", args.join(" "));
                let accepted = valid.contains(&value);
                // Named: `--option` (clap), or `option` in backticks / a prose alias for it
                // (library errors name the parameter in snake case).
                let kebab = option.trim_start_matches("--");
                let snake = kebab.replace('-', "_");
                let named = stderr.contains(option)
                    || stderr.contains(&format!("`{snake}`"))
                    || stderr.contains(&format!("`{snake}"));
                match code {
                    Some(0) if accepted => {}
                    Some(1 | 2) if !accepted && named && !stderr.contains("panicked") => {}
                    _ => failures.push(format!(
                        "{shown}: exit {code:?} (expected {}): {}",
                        if accepted {
                            "success"
                        } else {
                            "an error naming the option"
                        },
                        stderr.lines().next().unwrap_or("")
                    )),
                }
            }
        }
    }
    // Lists: a bad first extent of `--domain`.
    for body in ["sphere", "cylinder"] {
        for value in VALUES {
            let domain = if body == "sphere" {
                format!("{value},10,10")
            } else {
                format!("{value},40")
            };
            let args: Vec<String> = [body, "--re", "10", "--d-over-dx", "4", "--domain", &domain]
                .iter()
                .map(|s| s.to_string())
                .collect();
            let (code, stderr) = run(&args, Duration::from_secs(120));
            if !(matches!(code, Some(1 | 2)) && stderr.contains("domain")) {
                failures.push(format!("{body} --domain {domain}: exit {code:?}: {stderr}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A closed stdout (`ibmdem closure list | head -1`) ends the program quietly with
/// success, not a broken-pipe panic.
#[test]
fn a_closed_pipe_is_not_a_panic() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ibmdem"))
        .args(["closure", "list"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Options that would be parsed and silently ignored are refused with a message naming
/// the option that would be ignored.
#[test]
fn ignored_options_are_refused() {
    let bad: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["closure", "lift", "--model", "saffman", "--re", "1"],
            "--re-shear",
        ),
        (
            vec![
                "closure",
                "lift",
                "--model",
                "saffman",
                "--re",
                "1",
                "--re-shear",
                "1",
                "--re-spin",
                "1",
            ],
            "--re-spin",
        ),
        (
            vec!["array", "--lattice", "sc", "--phi", "0.1", "--seed", "3"],
            "--seed",
        ),
        (
            vec!["array", "--lattice", "bcc", "--phi", "0.1", "--gap", "0.1"],
            "--gap",
        ),
        (
            vec![
                "array",
                "--lattice",
                "sc",
                "--phi",
                "0.1",
                "--size-ratio",
                "2",
            ],
            "--size-ratio",
        ),
        (
            vec![
                "array",
                "--lattice",
                "bidisperse",
                "--phi",
                "0.1",
                "--size-ratio",
                "2",
            ],
            "--small-fraction",
        ),
        (
            vec![
                "array",
                "--lattice",
                "fcc",
                "--phi",
                "0.1",
                "--particles",
                "8",
            ],
            "--particles",
        ),
        (
            vec![
                "array",
                "--lattice",
                "sc",
                "--phi",
                "0.1",
                "--positions",
                "x.csv",
            ],
            "--positions",
        ),
        (
            vec![
                "calibrate",
                "arrays",
                "--lattice",
                "sc",
                "--phi",
                "0.1",
                "--re",
                "0",
                "--realisations",
                "2",
                "--out",
                "/tmp/never-written",
            ],
            "--realisations",
        ),
        (
            COLLIDE.iter().copied().chain(["--t1", "350"]).collect(),
            "--conduction",
        ),
    ];
    for (args, named) in bad {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let (code, stderr) = run(&args, Duration::from_secs(30));
        assert!(
            matches!(code, Some(1 | 2)) && stderr.contains(named),
            "ibmdem {}: exit {code:?}, expected a message naming {named}: {stderr}",
            args.join(" ")
        );
    }
    assert!(!PathBuf::from("/tmp/never-written").exists());
}
