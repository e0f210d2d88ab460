//! The validation suite: `validate`.

use super::{emit, CliResult};
use serde::Serialize;

// (The subcommand's help is the doc comment of `Command::Validate`.)
#[derive(clap::Args)]
pub struct ValidateArgs {
    #[arg(long, value_enum, default_value_t = ibmdem::validation::Tier::Quick)]
    pub tier: ibmdem::validation::Tier,
    /// Run only this case (any tier); `--list` shows them.
    #[arg(long)]
    pub only: Option<String>,
    /// Print the cases and exit.
    #[arg(long)]
    pub list: bool,
    /// Where results.json/csv/md go and where a rerun resumes from.
    #[arg(long, default_value = "out/validation")]
    pub out: std::path::PathBuf,
    /// Recompute the selected cases even if --out has them.
    #[arg(long)]
    pub rerun: bool,
    #[arg(long)]
    pub json: bool,
}

pub fn run(
    ValidateArgs {
        tier,
        only,
        list,
        out,
        rerun,
        json,
    }: ValidateArgs,
) -> CliResult {
    let out = out.as_path();
    use ibmdem::validation::{self, Progress};
    if list {
        #[derive(Serialize)]
        struct Listed {
            name: &'static str,
            tier: validation::Tier,
            description: &'static str,
        }
        let cases: Vec<Listed> = validation::cases()
            .iter()
            .map(|c| Listed {
                name: c.name,
                tier: c.tier,
                description: c.description,
            })
            .collect();
        return Ok(emit(json, &cases, |cases| {
            cases
                .iter()
                .map(|c| format!("{:28} {:6} {}", c.name, c.tier.name(), c.description))
                .collect::<Vec<_>>()
                .join("\n")
        })?);
    }
    let report = validation::run(tier, only.as_deref(), Some(out), rerun, |p| match p {
        Progress::Started { case, index, total } => {
            eprintln!(
                "[{}/{total}] {} ({})",
                index + 1,
                case.name,
                case.tier.name()
            )
        }
        Progress::Finished { case, rows, reused } => {
            let failed = rows.iter().filter(|r| !r.pass).count();
            eprintln!(
                "  {}: {} rows, {}{}",
                case.name,
                rows.len(),
                if failed == 0 {
                    "all pass".to_string()
                } else {
                    format!("{failed} FAILED")
                },
                if reused { " (from an earlier run)" } else { "" }
            );
        }
    })?;
    emit(json, &report, |r| {
        format!(
            "{}\n{} checks pass, {} fail ({} rows recorded without a check); files in {}",
            validation::markdown(&r.rows),
            r.passed,
            r.failed,
            r.rows.len() - r.passed - r.failed,
            out.display()
        )
    })?;
    if report.failed > 0 {
        return Err(format!("{} validation rows failed (see the table)", report.failed).into());
    }
    Ok(())
}
