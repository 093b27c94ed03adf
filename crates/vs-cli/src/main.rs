//! The `vs` command: sliding-mode design, analysis, simulation and Monte Carlo campaigns
//! from TOML or JSON files. `vs --help` lists the subcommands; every subcommand prints a
//! table, or one JSON document with `--json`. Exit codes: 0 on success, 2 for bad input
//! (the message names the file, the key and the value), 1 when a computation fails.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use vs_cli::CliError;
use vs_cli::campaign::{Shard, merge, run_shard, write_shard};
use vs_cli::commands::{self, Report};
use vs_cli::description::{Rows, SurfaceDescription, load, parse_pole_list};
use vs_cli::error::Location;
use vs_cli::resume::run_shard_resumable;

#[derive(Debug, Parser)]
#[command(
    name = "vs",
    version,
    about = "Sliding-mode control design, simulation and campaigns"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    limits: LimitArgs,
}

/// The input limits (`docs/errors.md`, "Input limits"); each refusal names its flag.
#[derive(Debug, Args)]
struct LimitArgs {
    /// Largest input file read, in bytes (checked on the file's size before reading).
    #[arg(long, global = true, default_value_t = vs_cli::description::MAX_FILE_BYTES)]
    max_input_bytes: u64,
    /// Most entries of one matrix in an input file.
    #[arg(long, global = true, default_value_t = vs_cli::description::MAX_MATRIX_ENTRIES)]
    max_matrix_entries: usize,
    /// Most grid steps (horizon / step) of one run.
    #[arg(long, global = true, default_value_t = vs_cli::description::simulation::MAX_STEPS)]
    max_steps: f64,
    /// Most values of a recorded trace (rows × columns).
    #[arg(long, global = true, default_value_t = vs_cli::description::simulation::MAX_TRACE_VALUES)]
    max_trace_values: f64,
    /// Most runs of one campaign.
    #[arg(long, global = true, default_value_t = vs_cli::description::campaign::MAX_RUNS)]
    max_runs: usize,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Pole placement by state feedback: the gain K of u = −K x.
    Place(PlaceArgs),
    /// Switching-surface design: the switching matrix C and its sliding eigenvalues.
    Surface(SurfaceArgs),
    /// Sliding analysis of a given C: sliding eigenvalues, C B, matched/unmatched split.
    Analyse(AnalyseArgs),
    /// Describing functions of a nonlinear element at given amplitudes.
    Df(DfArgs),
    /// Simulates a loop file and prints its metrics.
    Simulate(SimulateArgs),
    /// Runs a campaign file (or its shard), or merges shard files (`vs campaign merge`).
    Campaign(CampaignArgs),
}

#[derive(Debug, Args)]
struct Output {
    /// Print one JSON document instead of a table.
    #[arg(long, global = true)]
    json: bool,
}

#[derive(Debug, Args)]
struct PlaceArgs {
    /// The plant file (TOML or JSON: a, b and optionally c, d as arrays of rows).
    #[arg(long)]
    plant: PathBuf,
    /// The poles, comma-separated: -1,-2,-3+4j,-3-4j (both members of a complex pair).
    #[arg(long, allow_hyphen_values = true)]
    poles: String,
    /// auto, robust, ackermann or hessenberg.
    #[arg(long, default_value = "auto")]
    method: String,
    /// Also save the placement to this JSON file: the pair, the gain, the requested poles and
    /// the tolerance, which the library loads back and checks again (feature `serde`).
    #[arg(long)]
    save: Option<PathBuf>,
    #[command(flatten)]
    output: Output,
}

#[derive(Debug, Args)]
struct SurfaceArgs {
    /// The plant file.
    #[arg(long)]
    plant: PathBuf,
    /// poles, quadratic, matrix or eigenstructure (or give --surface FILE).
    #[arg(long, required_unless_present = "surface")]
    method: Option<String>,
    /// The sliding poles (method poles or eigenstructure), as for `vs place`.
    #[arg(long, allow_hyphen_values = true)]
    poles: Option<String>,
    /// A file holding `q` (method quadratic) or `c` (method matrix) as arrays of rows.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// A surface file (`method = …` and its parameters) instead of the flags.
    #[arg(long, conflicts_with_all = ["method", "poles", "weights"])]
    surface: Option<PathBuf>,
    /// Also save the switching matrix (with its plant) to this JSON file, loadable by the
    /// library (feature `serde`), which checks it again.
    #[arg(long)]
    save: Option<PathBuf>,
    #[command(flatten)]
    output: Output,
}

#[derive(Debug, Args)]
struct AnalyseArgs {
    /// The plant file.
    #[arg(long)]
    plant: PathBuf,
    /// A file holding `c` (m×n) and optionally `disturbance` (n×k directions).
    #[arg(long)]
    switching: PathBuf,
    #[command(flatten)]
    output: Output,
}

#[derive(Debug, Args)]
struct DfArgs {
    /// An element file (`kind = "saturation" | "dead_zone" | "backlash"` and its parameters).
    #[arg(long)]
    element: PathBuf,
    /// The amplitudes, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    amplitudes: String,
    #[command(flatten)]
    output: Output,
}

#[derive(Debug, Args)]
struct SimulateArgs {
    /// The loop file.
    file: PathBuf,
    /// Write the trace here: Parquet for a `.parquet` name, CSV otherwise.
    #[arg(long)]
    trace: Option<PathBuf>,
    #[command(flatten)]
    output: Output,
}

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
struct CampaignArgs {
    #[command(subcommand)]
    merge: Option<CampaignCommand>,
    /// The campaign file.
    #[arg(required = true)]
    file: Option<PathBuf>,
    /// Run only shard i of N (0 ≤ i < N): the contiguous runs ⌊iR/N⌋..⌊(i+1)R/N⌋. When
    /// absent: from SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT,
    /// or from JOB_COMPLETION_INDEX and --shard-count (or VS_SHARD_COUNT); else the whole
    /// campaign.
    #[arg(long)]
    shard: Option<String>,
    /// The number of shards when the index comes from JOB_COMPLETION_INDEX.
    #[arg(long, env = "VS_SHARD_COUNT")]
    shard_count: Option<usize>,
    /// Write the runs to this Parquet file (required for a shard).
    #[arg(long, short)]
    output_file: Option<PathBuf>,
    /// Worker threads (rayon's default when absent).
    #[arg(long)]
    threads: Option<usize>,
    /// Runs per chunk committed to the work folder `OUTPUT.work/` (with --output-file): a
    /// killed campaign started again with the same arguments resumes after the last chunk
    /// committed. The results do not depend on it.
    #[arg(long, default_value_t = vs_cli::resume::DEFAULT_CHUNK_RUNS)]
    chunk_runs: usize,
    #[command(flatten)]
    output: Output,
}

#[derive(Debug, Subcommand)]
enum CampaignCommand {
    /// Merges shard files into the summary of the whole campaign.
    Merge(MergeArgs),
}

#[derive(Debug, Args)]
struct MergeArgs {
    /// The shard files, in any order.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Also write the merged runs to this Parquet file.
    #[arg(long, short)]
    output_file: Option<PathBuf>,
    #[command(flatten)]
    output: Output,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(error) = set_limits(&cli.limits) {
        let _ = writeln!(std::io::stderr(), "error: {error}");
        return ExitCode::from(2);
    }
    match run(cli.command) {
        Ok((report, json)) => {
            let text = if json {
                format!("{}\n", report.json)
            } else {
                report.table
            };
            let mut stdout = std::io::stdout().lock();
            match stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
            {
                Ok(()) => ExitCode::SUCCESS,
                // A closed pipe (`vs … | head`) is not worth a message.
                Err(_) => ExitCode::from(1),
            }
        }
        Err(error) => {
            let _ = writeln!(std::io::stderr(), "error: {error}");
            ExitCode::from(u8::try_from(error.exit_code()).unwrap_or(1))
        }
    }
}

fn set_limits(args: &LimitArgs) -> Result<(), CliError> {
    for (flag, value) in [
        ("--max-steps", args.max_steps),
        ("--max-trace-values", args.max_trace_values),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(CliError::invalid(
                &Location::argument(flag),
                value,
                "a finite, positive number",
            ));
        }
    }
    vs_cli::limits::set_limits(vs_cli::limits::Limits {
        max_input_bytes: args.max_input_bytes,
        max_matrix_entries: args.max_matrix_entries,
        max_steps: args.max_steps,
        max_trace_values: args.max_trace_values,
        max_runs: args.max_runs,
        ..Default::default()
    });
    Ok(())
}

fn run(command: Command) -> Result<(Report, bool), CliError> {
    match command {
        Command::Place(args) => {
            let poles = parse_pole_list("--poles", &args.poles)?;
            let method = commands::placement_method(&args.method)?;
            Ok((
                commands::place(&args.plant, &poles, method, args.save.as_deref())?,
                args.output.json,
            ))
        }
        Command::Surface(args) => {
            let (description, at) = surface_description(&args)?;
            Ok((
                commands::surface(&args.plant, &description, &at, args.save.as_deref())?,
                args.output.json,
            ))
        }
        Command::Analyse(args) => Ok((
            commands::analyse(&args.plant, &args.switching)?,
            args.output.json,
        )),
        Command::Df(args) => {
            let amplitudes = parse_numbers("--amplitudes", &args.amplitudes)?;
            Ok((
                commands::describing_functions(&args.element, &amplitudes)?,
                args.output.json,
            ))
        }
        Command::Simulate(args) => Ok((
            commands::simulate(&args.file, args.trace.as_ref())?,
            args.output.json,
        )),
        Command::Campaign(args) => campaign(args),
    }
}

/// The surface description from `--surface FILE` or from the flags.
fn surface_description(args: &SurfaceArgs) -> Result<(SurfaceDescription, Location), CliError> {
    if let Some(file) = &args.surface {
        return Ok((load(file)?, Location::new(file, "")));
    }
    let at = Location::argument("--method");
    let method = args.method.as_deref().unwrap_or("");
    let poles = || -> Result<Vec<vs_cli::description::PoleEntry>, CliError> {
        let text = args.poles.as_deref().ok_or_else(|| {
            CliError::invalid(
                &Location::argument("--poles"),
                "nothing",
                format!("method {method} needs --poles"),
            )
        })?;
        Ok(parse_pole_list("--poles", text)?
            .iter()
            .map(|p| {
                vs_cli::description::PoleEntry::Text(vs_cli::description::poles::format_pole(*p))
            })
            .collect())
    };
    let weights = |key: &str| -> Result<Rows, CliError> {
        let file = args.weights.as_ref().ok_or_else(|| {
            CliError::invalid(
                &Location::argument("--weights"),
                "nothing",
                format!("method {method} needs --weights FILE holding `{key}`"),
            )
        })?;
        let table: std::collections::BTreeMap<String, Rows> = load(file)?;
        table.get(key).cloned().ok_or_else(|| {
            CliError::invalid(
                &Location::new(file, key),
                "nothing",
                format!("the file needs the key `{key}`"),
            )
        })
    };
    let description = match method {
        "poles" => SurfaceDescription::Poles { poles: poles()? },
        "quadratic" => SurfaceDescription::Quadratic { q: weights("q")? },
        "matrix" => SurfaceDescription::Matrix { c: weights("c")? },
        "eigenstructure" => SurfaceDescription::Eigenstructure {
            poles: poles()?,
            directions: None,
        },
        other => {
            return Err(CliError::invalid(
                &at,
                other,
                "one of poles, quadratic, matrix, eigenstructure",
            ));
        }
    };
    Ok((description, Location::new(vs_cli::error::COMMAND_LINE, "")))
}

fn parse_numbers(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    let at = Location::argument(flag);
    text.split(',')
        .enumerate()
        .map(|(i, part)| {
            part.trim()
                .parse::<f64>()
                .map_err(|_| CliError::invalid(&at.index(i), part, "not a number"))
        })
        .collect()
}

/// The shard of this process: `--shard`, else the job-array variables, else the whole
/// campaign.
fn shard_of(args: &CampaignArgs) -> Result<Shard, CliError> {
    let bad = |name: &str, value: &str, message: String| {
        CliError::invalid(&Location::new("<environment>", name), value, message)
    };
    if let Some(text) = &args.shard {
        return Shard::parse(text)
            .map_err(|m| CliError::invalid(&Location::argument("--shard"), text, m));
    }
    let var = |name: &str| std::env::var(name).ok().filter(|v| !v.trim().is_empty());
    let number = |name: &str, value: &str| -> Result<usize, CliError> {
        value
            .trim()
            .parse::<usize>()
            .map_err(|_| bad(name, value, "not a whole number".to_owned()))
    };
    if let Some(id) = var("SLURM_ARRAY_TASK_ID") {
        let id_value = number("SLURM_ARRAY_TASK_ID", &id)?;
        let min = match var("SLURM_ARRAY_TASK_MIN") {
            Some(v) => number("SLURM_ARRAY_TASK_MIN", &v)?,
            None => 0,
        };
        let count_text = var("SLURM_ARRAY_TASK_COUNT").ok_or_else(|| {
            bad(
                "SLURM_ARRAY_TASK_COUNT",
                "nothing",
                "needed with SLURM_ARRAY_TASK_ID".to_owned(),
            )
        })?;
        let count = number("SLURM_ARRAY_TASK_COUNT", &count_text)?;
        let index = id_value.checked_sub(min).ok_or_else(|| {
            bad(
                "SLURM_ARRAY_TASK_ID",
                &id,
                format!("below SLURM_ARRAY_TASK_MIN = {min}"),
            )
        })?;
        return Shard::new(index, count).ok_or_else(|| {
            bad("SLURM_ARRAY_TASK_ID", &id, format!("index {index} is not below the count {count} (an array with a step is not supported: use --shard)"))
        });
    }
    if let Some(index_text) = var("JOB_COMPLETION_INDEX") {
        let index = number("JOB_COMPLETION_INDEX", &index_text)?;
        let count = args.shard_count.ok_or_else(|| {
            CliError::invalid(&Location::argument("--shard-count"), "nothing", "JOB_COMPLETION_INDEX is set: give the number of shards with --shard-count or VS_SHARD_COUNT")
        })?;
        return Shard::new(index, count).ok_or_else(|| {
            bad(
                "JOB_COMPLETION_INDEX",
                &index_text,
                format!("not below the shard count {count}"),
            )
        });
    }
    Ok(Shard::WHOLE)
}

fn campaign(args: CampaignArgs) -> Result<(Report, bool), CliError> {
    if let Some(CampaignCommand::Merge(merge_args)) = args.merge {
        let merged = merge(&merge_args.files)?;
        if let Some(out) = &merge_args.output_file {
            write_shard(out, &merged)?;
        }
        return Ok((
            commands::campaign_report(&merged)?,
            merge_args.output.json || args.output.json,
        ));
    }
    let Some(file) = &args.file else {
        return Err(CliError::invalid(
            &Location::argument("FILE"),
            "nothing",
            "a campaign file",
        ));
    };
    let shard = shard_of(&args)?;
    if shard.count > 1 && args.output_file.is_none() {
        return Err(CliError::invalid(
            &Location::argument("--output-file"),
            "nothing",
            format!(
                "shard {shard} writes its runs to a Parquet file: give --output-file FILE.parquet"
            ),
        ));
    }
    if args.threads == Some(0) {
        return Err(CliError::invalid(
            &Location::argument("--threads"),
            0,
            "at least 1",
        ));
    }
    let campaign = commands::read_campaign(file)?;
    let result = match &args.output_file {
        Some(out) => run_shard_resumable(
            &campaign,
            shard,
            args.threads,
            out,
            args.chunk_runs,
            &mut |line| {
                let _ = writeln!(std::io::stderr(), "note: {line}");
            },
        )?,
        None => run_shard(
            &campaign,
            shard,
            args.threads,
            std::io::stderr().is_terminal(),
        )?,
    };
    Ok((commands::campaign_report(&result)?, args.output.json))
}
