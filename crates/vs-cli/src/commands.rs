//! The computations behind each subcommand, returning a [`Report`]: a human table and one
//! JSON document of the same numbers.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use num_complex::Complex64;
use serde_json::{Value, json};
use vs_design::dense::inverse;
use vs_design::placement::{PlacementMethod, PlacementOptions, place_poles};
use vs_plant::describing_function::{BacklashSine, FourierOptions, describing_function};
use vs_sim::monte_carlo::Summary;
use vs_sim::trace::Trace;

use crate::campaign::{CampaignSummary, ShardResult, summarize};
use crate::description::elements::ElementDescription;
use crate::description::poles::format_pole;
use crate::description::surface::AnalysisDescription;
use crate::description::{
    CampaignDescription, LoopDescription, PlantDescription, SurfaceDescription, load, matrix,
    require_shape,
};
use crate::error::{AtLocation, CliError, Location};
use crate::simulate::{METRIC_NAMES, run_with_metrics};

/// What a subcommand prints: a table for people, a JSON document for programs.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The human table.
    pub table: String,
    /// The JSON document.
    pub json: Value,
}

/// Reads and validates a plant file.
///
/// # Errors
/// As [`load`] and [`PlantDescription::build`].
pub fn read_plant(path: &Path) -> Result<vs_design::StateSpace, CliError> {
    let plant: PlantDescription = load(path)?;
    plant.build(&Location::new(path, ""))
}

fn matrix_json(m: faer::MatRef<'_, f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

fn poles_json(poles: &[Complex64]) -> Value {
    Value::Array(poles.iter().map(|p| json!([p.re, p.im])).collect())
}

fn matrix_table(out: &mut String, name: &str, m: faer::MatRef<'_, f64>) {
    let _ = writeln!(out, "{name} ({}×{}):", m.nrows(), m.ncols());
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols())
            .map(|j| format!("{:>14.6e}", m[(i, j)]))
            .collect();
        let _ = writeln!(out, "  {}", row.join(" "));
    }
}

fn poles_table(out: &mut String, name: &str, poles: &[Complex64]) {
    let list: Vec<String> = poles.iter().map(|p| format_pole(*p)).collect();
    let shown = if list.is_empty() {
        "none".to_owned()
    } else {
        list.join(", ")
    };
    let _ = writeln!(out, "{name}: {shown}");
}

/// The placement method named on the command line.
///
/// # Errors
/// [`CliError::Invalid`] at `--method` for an unknown name.
pub fn placement_method(name: &str) -> Result<PlacementMethod, CliError> {
    match name {
        "auto" => Ok(PlacementMethod::Auto),
        "robust" => Ok(PlacementMethod::Robust),
        "ackermann" => Ok(PlacementMethod::Ackermann),
        "hessenberg" | "controller-hessenberg" => Ok(PlacementMethod::ControllerHessenberg),
        other => Err(CliError::invalid(
            &Location::argument("--method"),
            other,
            "one of auto, robust, ackermann, hessenberg",
        )),
    }
}

/// `vs place`: the gain of `u = −K x` placing `poles`; with `save`, the placement is also
/// written there as JSON (the library's serde form, loaded back with its checks).
///
/// # Errors
/// Input errors (exit 2) for the plant file and a pole request the library refuses as
/// malformed; [`CliError::Computation`] when the placement fails; [`CliError::Io`] when
/// `save` cannot be written.
pub fn place(
    plant: &Path,
    poles: &[Complex64],
    method: PlacementMethod,
    save: Option<&Path>,
) -> Result<Report, CliError> {
    let sys = read_plant(plant)?;
    let options = PlacementOptions {
        method,
        ..Default::default()
    };
    let list: Vec<String> = poles.iter().map(|p| format_pole(*p)).collect();
    let placement = place_poles(sys.a(), sys.b(), poles, &options).at(
        &Location::argument("--poles"),
        &list.join(","),
        "the pole placement",
    )?;
    let json = json!({
        "gain": matrix_json(placement.gain()),
        "achieved_poles": poles_json(placement.achieved()),
        "accuracy": placement.accuracy(),
        "uncontrollable_modes": poles_json(placement.uncontrollable_modes()),
    });
    if let Some(file) = save {
        save_design(file, &placement)?;
    }
    let mut table = String::new();
    matrix_table(&mut table, "gain K of u = −K x", placement.gain());
    poles_table(&mut table, "achieved poles", placement.achieved());
    let _ = writeln!(table, "accuracy: {:.3e}", placement.accuracy());
    poles_table(
        &mut table,
        "uncontrollable modes",
        placement.uncontrollable_modes(),
    );
    let _ = writeln!(table, "method: {:?}", placement.method());
    Ok(Report { table, json })
}

/// `vs surface`: the switching matrix designed on a plant; with `save`, it is also written
/// there as JSON (the library's serde form, with its plant).
///
/// # Errors
/// As [`SurfaceDescription::build`]; [`CliError::Io`] when `save` cannot be written.
pub fn surface(
    plant: &Path,
    surface: &SurfaceDescription,
    at: &Location,
    save: Option<&Path>,
) -> Result<Report, CliError> {
    let sys = read_plant(plant)?;
    let designed = surface.build(at, &sys)?;
    if let Some(file) = save {
        save_design(file, &designed)?;
    }
    let json = json!({
        "method": surface.method(),
        "c": matrix_json(designed.c()),
        "sliding_eigenvalues": poles_json(designed.sliding_eigenvalues()),
        "cb": matrix_json(designed.cb()),
    });
    let mut table = String::new();
    let _ = writeln!(table, "method: {}", surface.method());
    matrix_table(&mut table, "switching matrix C", designed.c());
    poles_table(
        &mut table,
        "sliding eigenvalues",
        designed.sliding_eigenvalues(),
    );
    matrix_table(&mut table, "C B", designed.cb());
    Ok(Report { table, json })
}

/// Writes a design in the library's serde form (pretty JSON), atomically.
fn save_design(file: &Path, design: &impl serde::Serialize) -> Result<(), CliError> {
    let mut text = serde_json::to_string_pretty(design).map_err(|e| CliError::write(file, e))?;
    text.push('\n');
    crate::atomic::write_atomic(file, text.as_bytes())
}

/// Relative residual above which a disturbance direction counts as unmatched (as the
/// toolkit's gain design uses).
pub use vs_control::sliding_mode::gain::MATCHING_TOLERANCE;

/// `vs analyse`: the sliding motion of a given C, C B, and the matched/unmatched split of
/// disturbance directions E: `E = B B⁺ E + (I − B B⁺) E`, `B⁺ = (Bᵀ B)⁻¹ Bᵀ`.
///
/// # Errors
/// Input errors for the files (C not m×n, C B singular, E without n rows);
/// [`CliError::Computation`] when Bᵀ B is singular (dependent inputs).
pub fn analyse(plant: &Path, switching: &Path) -> Result<Report, CliError> {
    let sys = read_plant(plant)?;
    let (n, m) = (sys.n_states(), sys.n_inputs());
    let description: AnalysisDescription = load(switching)?;
    let root = Location::new(switching, "");
    let c_at = root.child("c");
    let c = matrix(&c_at, &description.c)?;
    require_shape(&c_at, &c, m, n, "one row per input, one column per state")?;
    let checked = vs_control::sliding_mode::SwitchingMatrix::new(&sys, c.as_ref()).at(
        &c_at,
        &"C",
        "the sliding analysis",
    )?;
    let mut table = String::new();
    matrix_table(&mut table, "C", checked.c());
    poles_table(
        &mut table,
        "sliding eigenvalues",
        checked.sliding_eigenvalues(),
    );
    matrix_table(&mut table, "C B", checked.cb());
    let _ = writeln!(
        table,
        "reciprocal condition of C B: {:.3e}",
        checked.cb_rcond()
    );
    let mut split = Vec::new();
    if let Some(rows) = &description.disturbance {
        let e_at = root.child("disturbance");
        let e = matrix(&e_at, rows)?;
        require_shape(
            &e_at,
            &e,
            n,
            e.ncols(),
            "one row per state, one column per direction",
        )?;
        let b = sys.b();
        let btb = b.transpose() * b;
        let pinv =
            inverse("Bᵀ B", btb.as_ref(), 1e-12).at(&e_at, &"E", "the matched/unmatched split")?
                * b.transpose();
        let matched = b * (&pinv * &e);
        let _ = writeln!(
            table,
            "disturbance directions (matched when the residual ≤ {MATCHING_TOLERANCE:e}):"
        );
        for k in 0..e.ncols() {
            let column: Vec<f64> = (0..n).map(|i| e[(i, k)]).collect();
            let matched_part: Vec<f64> = (0..n).map(|i| matched[(i, k)]).collect();
            let unmatched_part: Vec<f64> = (0..n).map(|i| e[(i, k)] - matched[(i, k)]).collect();
            let norm = column.iter().map(|v| v * v).sum::<f64>().sqrt();
            let residual_norm = unmatched_part.iter().map(|v| v * v).sum::<f64>().sqrt();
            let relative = if norm > 0.0 {
                residual_norm / norm
            } else {
                0.0
            };
            let is_matched = relative <= MATCHING_TOLERANCE;
            let _ = writeln!(
                table,
                "  column {k}: relative unmatched residual {relative:.3e} ({})",
                if is_matched { "matched" } else { "unmatched" }
            );
            split.push(json!({
                "direction": column,
                "matched_part": matched_part,
                "unmatched_part": unmatched_part,
                "relative_unmatched_residual": relative,
                "matched": is_matched,
            }));
        }
    }
    let json = json!({
        "c": matrix_json(checked.c()),
        "sliding_eigenvalues": poles_json(checked.sliding_eigenvalues()),
        "cb": matrix_json(checked.cb()),
        "cb_rcond": checked.cb_rcond(),
        "disturbances": split,
    });
    Ok(Report { table, json })
}

/// Most amplitudes `vs df` evaluates at once.
pub const MAX_AMPLITUDES: usize = 10_000;

/// `vs df`: the describing function of an element file at each amplitude, from the Fourier
/// integral of its simulated response (4096 samples per period), and for backlash also the
/// closed form.
///
/// # Errors
/// Input errors for the element file and a non-positive amplitude.
pub fn describing_functions(element: &Path, amplitudes: &[f64]) -> Result<Report, CliError> {
    let description: ElementDescription = load(element)?;
    let root = Location::new(element, "");
    let mut built = description.build(&root)?;
    let amp_at = Location::argument("--amplitudes");
    if amplitudes.len() > MAX_AMPLITUDES {
        return Err(CliError::invalid(
            &amp_at,
            amplitudes.len(),
            format!("at most {MAX_AMPLITUDES} amplitudes"),
        ));
    }
    let mut table = String::new();
    let _ = writeln!(table, "element: {}", description.kind());
    let _ = writeln!(
        table,
        "{:>14} {:>14} {:>14} {:>14} {:>14}",
        "amplitude", "Re N", "Im N", "|N|", "arg N (rad)"
    );
    let mut values = Vec::with_capacity(amplitudes.len());
    for (i, &amplitude) in amplitudes.iter().enumerate() {
        let n = describing_function(&mut built, amplitude, FourierOptions::default()).at(
            &amp_at.index(i),
            &amplitude,
            "the describing function",
        )?;
        let closed = match description {
            ElementDescription::Backlash {
                half_width, slope, ..
            } => Some(
                BacklashSine {
                    half_width,
                    slope,
                    amplitude,
                }
                .describing_function()
                .at(&amp_at.index(i), &amplitude, "the describing function")?,
            ),
            _ => None,
        };
        let _ = writeln!(
            table,
            "{amplitude:>14.6e} {:>14.6e} {:>14.6e} {:>14.6e} {:>14.6e}",
            n.re,
            n.im,
            n.norm(),
            n.arg()
        );
        values.push(json!({
            "amplitude": amplitude,
            "fourier": [n.re, n.im],
            "closed_form": closed.map(|c| json!([c.re, c.im])),
        }));
    }
    Ok(Report {
        table,
        json: json!({ "element": description.kind(), "values": values }),
    })
}

/// `vs simulate`: runs a loop file and reports its metrics; the trace goes to `trace` when
/// given (CSV, or Parquet for a `.parquet` name).
///
/// # Errors
/// As [`LoopDescription::build`] and [`crate::simulate::run`]; [`CliError::Io`] when the
/// trace cannot be written.
pub fn simulate(path: &Path, trace: Option<&PathBuf>) -> Result<Report, CliError> {
    let description: LoopDescription = load(path)?;
    let at = Location::new(path, "");
    let lp = description.build(&at)?;
    let (recorded, metrics) = run_with_metrics(&lp, &at)?;
    if let Some(out) = trace {
        write_trace(out, &recorded)?;
    }
    let values = metrics.values();
    let mut table = String::new();
    let _ = writeln!(table, "{:<28} {:>14}", "metric", "value");
    let mut object = serde_json::Map::new();
    for (name, value) in METRIC_NAMES.iter().zip(values) {
        let _ = writeln!(table, "{name:<28} {:>14}", shown(value));
        object.insert((*name).to_owned(), json!(value));
    }
    let channels: Vec<Value> = metrics
        .channels
        .iter()
        .map(|c| {
            json!({
                "reaching_time": c.reaching_time,
                "sliding_band": c.sliding_band,
                "switching_frequency": c.switching_frequency,
                "control_peak_to_peak": c.control_peak_to_peak,
                "control_high_frequency_rms": c.control_high_frequency_rms,
            })
        })
        .collect();
    let _ = writeln!(table, "recorded samples: {}", recorded.len());
    Ok(Report {
        table,
        json: json!({
            "metrics": Value::Object(object),
            "channels": channels,
            "samples": recorded.len(),
        }),
    })
}

fn shown(value: Option<f64>) -> String {
    value.map_or_else(|| "—".to_owned(), |v| format!("{v:.6e}"))
}

/// Writes a trace as CSV, or as Parquet (one required DOUBLE column per trace column) when
/// the name ends in `.parquet`.
///
/// # Errors
/// [`CliError::Io`] naming the file.
pub fn write_trace(path: &Path, trace: &Trace) -> Result<(), CliError> {
    let parquet = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"));
    if parquet {
        crate::campaign::write_columns(path, trace.names(), trace.columns())
    } else {
        let file = std::fs::File::create(path).map_err(|e| CliError::write(path, e))?;
        let mut out = std::io::BufWriter::new(file);
        trace
            .write_csv(&mut out)
            .map_err(|e| CliError::write(path, e))?;
        std::io::Write::flush(&mut out).map_err(|e| CliError::write(path, e))
    }
}

/// Reads and validates a campaign file.
///
/// # Errors
/// As [`load`] and [`CampaignDescription::build`].
pub fn read_campaign(path: &Path) -> Result<crate::description::campaign::Campaign, CliError> {
    let description: CampaignDescription = load(path)?;
    description.build(path)
}

/// The report of a campaign's (or a shard's) runs.
///
/// # Errors
/// As [`summarize`].
pub fn campaign_report(result: &ShardResult) -> Result<Report, CliError> {
    let summary = summarize(&result.records)?;
    Ok(summary_report(&summary, result))
}

fn summary_report(summary: &CampaignSummary, result: &ShardResult) -> Report {
    let whole = result.shard.count == 1;
    let mut table = String::new();
    if whole {
        let _ = writeln!(
            table,
            "campaign of {} runs, {} failed",
            summary.runs, summary.failed
        );
    } else {
        let _ = writeln!(
            table,
            "shard {} of a campaign of {} runs: {} runs, {} failed",
            result.shard, result.runs, summary.runs, summary.failed
        );
    }
    let _ = writeln!(
        table,
        "{:<28} {:>6} {:>7} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13}",
        "metric", "count", "missing", "mean", "std dev", "min", "p05", "median", "p95", "max"
    );
    let mut metrics = serde_json::Map::new();
    for (name, s) in &summary.metrics {
        let st = s.statistics;
        let f = |v: Option<f64>| shown(v);
        let _ = writeln!(
            table,
            "{name:<28} {:>6} {:>7} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13}",
            s.count,
            s.missing,
            f(st.map(|x| x.mean)),
            f(st.and_then(|x| x.std_dev)),
            f(st.map(|x| x.min)),
            f(st.map(|x| x.p05)),
            f(st.map(|x| x.median)),
            f(st.map(|x| x.p95)),
            f(st.map(|x| x.max)),
        );
        metrics.insert(name.clone(), summary_json(s));
    }
    Report {
        table,
        json: json!({
            "runs": summary.runs,
            "failed": summary.failed,
            "campaign_runs": result.runs,
            "shard": if whole { Value::Null } else { json!(result.shard.to_string()) },
            "metrics": Value::Object(metrics),
        }),
    }
}

fn summary_json(s: &Summary) -> Value {
    let st = s.statistics;
    json!({
        "count": s.count,
        "missing": s.missing,
        "failed": s.failed,
        "mean": st.map(|x| x.mean),
        "std_dev": st.and_then(|x| x.std_dev),
        "min": st.map(|x| x.min),
        "max": st.map(|x| x.max),
        "median": st.map(|x| x.median),
        "p05": st.map(|x| x.p05),
        "p95": st.map(|x| x.p95),
    })
}
