//! Campaigns of a loop over sampled parameters, whole or in shards, their shard files and
//! the merge of shard files.
//!
//! **Sharding.** Run `i` of a campaign is seeded by `vs_sim::monte_carlo::run_rng(seed, i)`
//! alone, so any set of run indices can be run anywhere and gives the same parameters and
//! results as in the whole campaign. Shard `i/N` (0-based `i < N`) holds the contiguous
//! runs `⌊i R/N⌋ .. ⌊(i+1) R/N⌋` of the R runs: shards differ in size by at most one run,
//! each shard file holds one range, and the shard files in index order are the campaign in
//! run order. (Contiguous rather than strided: a shard's file is a slice of the campaign's
//! table, and a missing shard is a missing range that the merge can name.)
//!
//! **Summary.** [`summarize`] computes each metric's [`Summary`] from the runs sorted by run
//! index, sequentially (`Summary::from_values`), the same function on the same values in
//! the same order for a whole campaign and for merged shards, so both are bit-identical.
//!
//! **Shard files** are Parquet: one row per run with the columns `run` (INT64), each
//! parameter (DOUBLE), each metric of [`METRIC_NAMES`] (optional DOUBLE; null when
//! undefined or when the run failed) and `error` (optional UTF-8 string: the failed run's
//! message). The file's key-value metadata is its manifest: the format version
//! (`vs.format`, 2), the campaign's description as canonical JSON (`vs.campaign`) and its
//! [`fingerprint`] (`vs.fingerprint`), the seed (`vs.seed`), the campaign's run count
//! (`vs.runs`), the shard (`vs.shard`, `i/N`), the runs held (`vs.range`, `start..end`),
//! the content checksum (`vs.checksum`: SHA-256 over the other manifest fields and, per
//! run, the index, the parameters' and metrics' bits, the presence flags and the error
//! text, each length-prefixed) and last the file checksum (`vs.file-checksum`:
//! `sha256:` and the SHA-256 of the file's bytes with these 64 digits written as `0`).
//! The bytes are a deterministic function of the content, so the same runs give the same
//! file. [`write_shard`] writes atomically ([`crate::atomic`]); [`read_shard`] checks the
//! file checksum before decoding, then the manifest and the content checksum; [`merge`]
//! refuses corrupt files, files of another description or seed, overlapping files and
//! conflicting duplicates, counts exact duplicates once and names every missing range.

use std::fs::File;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::Field;
use parquet::schema::types::Type;
use serde::Serialize;
use vs_sim::monte_carlo::{CampaignOptions, Progress, Summary, run_campaign, run_rng};

use sha2::{Digest, Sha256};

use crate::atomic::write_atomic;
use crate::description::campaign::Campaign;
use crate::error::{CliError, Location, ShardFault, format_ranges};
use crate::simulate::{METRIC_NAMES, run_with_metrics};

/// Shard `index` of `count` (`0 ≤ index < count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Shard {
    /// The shard's 0-based index.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole campaign as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `i/N`.
    ///
    /// # Errors
    /// A message when the text is not `i/N` with `0 ≤ i < N`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}` is not a shard: write i/N, e.g. 0/4"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("`{text}`: the shard index `{i}` is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("`{text}`: the shard count `{n}` is not a whole number"))?;
        Self::new(index, count).ok_or_else(|| format!("`{text}`: need 0 ≤ i < N"))
    }

    /// `index/count` when `index < count`.
    pub fn new(index: usize, count: usize) -> Option<Self> {
        (index < count).then_some(Self { index, count })
    }

    /// The shard's runs among `runs`: `⌊i R/N⌋ .. ⌊(i+1) R/N⌋`.
    pub fn runs(&self, runs: usize) -> Range<usize> {
        let bound = |k: usize| (k as u128 * runs as u128 / self.count as u128) as usize;
        bound(self.index)..bound(self.index + 1)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// One run's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// The run index in the whole campaign.
    pub run: usize,
    /// The sampled parameters, in the campaign's order.
    pub parameters: Vec<f64>,
    /// The metrics of [`METRIC_NAMES`]; all `None` for a failed run.
    pub metrics: Vec<Option<f64>>,
    /// The failed run's message.
    pub error: Option<String>,
}

/// The runs of one shard (or of the whole campaign, or of a chunk of a shard), in run
/// order.
#[derive(Debug, Clone)]
pub struct ShardResult {
    /// The campaign's description as JSON (identifies the campaign in shard files).
    pub campaign_json: String,
    /// The parameters' names.
    pub parameter_names: Vec<String>,
    /// The total number of runs of the campaign.
    pub runs: usize,
    /// The campaign's seed.
    pub seed: u64,
    /// The shard.
    pub shard: Shard,
    /// The run indices held: `records[k].run = range.start + k`.
    pub range: Range<usize>,
    /// Its runs.
    pub records: Vec<RunRecord>,
}

impl ShardResult {
    /// The campaign's fingerprint: SHA-256 of its description as parsed, re-serialised to
    /// JSON (see [`fingerprint`]).
    pub fn fingerprint(&self) -> String {
        fingerprint(&self.campaign_json)
    }

    /// The checksum of the content: SHA-256 over the manifest's other fields and every
    /// value of every run, in a fixed byte layout (see the module documentation).
    pub fn checksum(&self) -> String {
        content_checksum(self)
    }
}

/// The fingerprint of a campaign description given as its canonical JSON (the description
/// as parsed, serialised back by serde in its declared field order with shortest
/// round-trip floats): hex SHA-256. It identifies the description, not the file: key order,
/// spacing, comments, number spelling (`1.0`, `1e0`) and TOML versus JSON do not change it.
pub fn fingerprint(campaign_json: &str) -> String {
    hex(&Sha256::digest(campaign_json.as_bytes()))
}

fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    let mut text = String::with_capacity(2 * bytes.len());
    for b in bytes {
        let _ = write!(text, "{b:02x}");
    }
    text
}

fn content_checksum(shard: &ShardResult) -> String {
    let mut h = Sha256::new();
    let mut text = |bytes: &[u8]| {
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    };
    text(b"vs campaign shard");
    text(FORMAT_VERSION.as_bytes());
    text(shard.campaign_json.as_bytes());
    text(shard.seed.to_string().as_bytes());
    text(shard.runs.to_string().as_bytes());
    text(shard.shard.to_string().as_bytes());
    text(format_ranges(std::slice::from_ref(&shard.range)).as_bytes());
    for name in &shard.parameter_names {
        text(name.as_bytes());
    }
    for r in &shard.records {
        h.update((r.run as u64).to_le_bytes());
        h.update((r.parameters.len() as u64).to_le_bytes());
        for x in &r.parameters {
            h.update(x.to_bits().to_le_bytes());
        }
        h.update((r.metrics.len() as u64).to_le_bytes());
        for m in &r.metrics {
            match m {
                Some(x) => {
                    h.update([1u8]);
                    h.update(x.to_bits().to_le_bytes());
                }
                None => h.update([0u8]),
            }
        }
        match &r.error {
            Some(e) => {
                h.update([1u8]);
                h.update((e.len() as u64).to_le_bytes());
                h.update(e.as_bytes());
            }
            None => h.update([0u8]),
        }
    }
    hex(&h.finalize())
}

/// Runs the shard `shard` of `campaign` on `threads` worker threads (rayon's default when
/// `None`), with a progress bar on a terminal when `progress`.
///
/// # Errors
/// [`CliError::Invalid`] for a shard with no runs or `threads = 0`.
pub fn run_shard(
    campaign: &Campaign,
    shard: Shard,
    threads: Option<usize>,
    progress: bool,
) -> Result<ShardResult, CliError> {
    let runs = campaign.description.runs;
    let range = shard.runs(runs);
    let seed = campaign.description.seed;
    if range.is_empty() {
        return Err(CliError::invalid(
            &Location::argument("--shard"),
            shard,
            format!("this shard has no runs: the campaign has {runs}; use fewer shards"),
        ));
    }
    let records = run_range(campaign, range.clone(), threads, progress)?;
    Ok(ShardResult {
        campaign_json: campaign_json(campaign)?,
        parameter_names: campaign.names.clone(),
        runs,
        seed,
        shard,
        range,
        records,
    })
}

/// Runs the runs `range` of `campaign` (each from the generator of its index in the whole
/// campaign, so the records do not depend on how the runs are grouped or on `threads`).
///
/// # Errors
/// [`CliError::Invalid`] for `threads = 0` or an empty range.
pub fn run_range(
    campaign: &Campaign,
    range: Range<usize>,
    threads: Option<usize>,
    progress: bool,
) -> Result<Vec<RunRecord>, CliError> {
    let seed = campaign.description.seed;
    let start = range.start;
    let options = CampaignOptions {
        threads,
        progress: if progress {
            Progress::Auto
        } else {
            Progress::Never
        },
        ..CampaignOptions::new(range.len(), seed)
    };
    let loop_at = Location::new(&campaign.file, "loop");
    let result = run_campaign(
        &options,
        // Draw from the generator of the run's index in the whole campaign.
        |_, j| campaign.sample(&mut run_rng(seed, start + j)),
        |_, parameters: &Vec<f64>| {
            let description = campaign.loop_with(parameters)?;
            let lp = description.build(&loop_at)?;
            let (_, metrics) = run_with_metrics(&lp, &loop_at)?;
            Ok::<_, CliError>(metrics.values().to_vec())
        },
    )
    .map_err(|e| {
        CliError::invalid(
            &Location::argument("--threads"),
            format!("{threads:?}"),
            e.to_string(),
        )
    })?;
    let (parameters, outcomes) = result.into_parts();
    Ok(parameters
        .into_iter()
        .zip(outcomes)
        .enumerate()
        .map(|(j, (parameters, outcome))| match outcome {
            Ok(metrics) => RunRecord {
                run: start + j,
                parameters,
                metrics,
                error: None,
            },
            Err(e) => RunRecord {
                run: start + j,
                parameters,
                metrics: vec![None; METRIC_NAMES.len()],
                error: Some(e.to_string()),
            },
        })
        .collect())
}

/// The description of `campaign` as canonical JSON (what [`fingerprint`] hashes).
///
/// # Errors
/// [`CliError::Invalid`] when the description cannot be serialised.
pub fn campaign_json(campaign: &Campaign) -> Result<String, CliError> {
    serde_json::to_string(&campaign.description).map_err(|e| {
        CliError::invalid(
            &Location::new(&campaign.file, ""),
            "the campaign",
            e.to_string(),
        )
    })
}

/// The summary of every metric over a campaign's runs.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignSummary {
    /// The number of runs summarised.
    pub runs: usize,
    /// The runs that failed.
    pub failed: usize,
    /// Each metric's name and summary, in the order of [`METRIC_NAMES`].
    pub metrics: Vec<(String, Summary)>,
}

/// Summarises records sorted by run index (see the module documentation).
///
/// # Errors
/// [`CliError::Computation`] when a metric value is not finite.
pub fn summarize(records: &[RunRecord]) -> Result<CampaignSummary, CliError> {
    let failed = records.iter().filter(|r| r.error.is_some()).count();
    let mut metrics = Vec::with_capacity(METRIC_NAMES.len());
    for (k, name) in METRIC_NAMES.iter().enumerate() {
        let values: Vec<Option<f64>> = records
            .iter()
            .map(|r| r.metrics.get(k).copied().flatten())
            .collect();
        let mut summary =
            Summary::from_values(&values, failed).map_err(|e| CliError::Computation {
                what: "the summary",
                message: e.to_string(),
                source: Some(Box::new(e.into())),
            })?;
        // Failed runs have no value: they are counted in `failed`, not in `missing`.
        summary.missing = summary.missing.saturating_sub(failed);
        metrics.push(((*name).to_owned(), summary));
    }
    Ok(CampaignSummary {
        runs: records.len(),
        failed,
        metrics,
    })
}

const FORMAT_VERSION: &str = "2";
const KEY_FORMAT: &str = "vs.format";
const KEY_CAMPAIGN: &str = "vs.campaign";
const KEY_FINGERPRINT: &str = "vs.fingerprint";
const KEY_SEED: &str = "vs.seed";
const KEY_RUNS: &str = "vs.runs";
const KEY_SHARD: &str = "vs.shard";
const KEY_RANGE: &str = "vs.range";
const KEY_CHECKSUM: &str = "vs.checksum";
const KEY_FILE_CHECKSUM: &str = "vs.file-checksum";
/// The file checksum's value: this prefix and 64 hex digits.
const FILE_CHECKSUM_PREFIX: &[u8] = b"sha256:";
const FILE_CHECKSUM_DIGITS: usize = 64;

/// Writes a shard's runs to a Parquet file, atomically (see the module documentation for its
/// layout and [`crate::atomic`]).
///
/// # Errors
/// [`CliError::Io`] when the file cannot be written.
pub fn write_shard(path: &Path, shard: &ShardResult) -> Result<(), CliError> {
    let bytes = encode_shard(shard).map_err(|e| CliError::write(path, e))?;
    write_atomic(path, &bytes)
}

/// The bytes of the shard file of `shard`: a deterministic function of its content.
fn encode_shard(shard: &ShardResult) -> Result<Vec<u8>, String> {
    let fail = |e: parquet::errors::ParquetError| e.to_string();
    let mut fields = vec![column(
        "run",
        PhysicalType::INT64,
        Repetition::REQUIRED,
        None,
    )?];
    for name in &shard.parameter_names {
        fields.push(column(
            name,
            PhysicalType::DOUBLE,
            Repetition::REQUIRED,
            None,
        )?);
    }
    for name in METRIC_NAMES {
        fields.push(column(
            name,
            PhysicalType::DOUBLE,
            Repetition::OPTIONAL,
            None,
        )?);
    }
    fields.push(column(
        "error",
        PhysicalType::BYTE_ARRAY,
        Repetition::OPTIONAL,
        Some(LogicalType::String),
    )?);
    let schema = Type::group_type_builder("campaign")
        .with_fields(fields.into_iter().map(Arc::new).collect())
        .build()
        .map_err(fail)?;
    let metadata = vec![
        KeyValue::new(KEY_FORMAT.to_owned(), FORMAT_VERSION.to_owned()),
        KeyValue::new(KEY_CAMPAIGN.to_owned(), shard.campaign_json.clone()),
        KeyValue::new(KEY_FINGERPRINT.to_owned(), shard.fingerprint()),
        KeyValue::new(KEY_SEED.to_owned(), shard.seed.to_string()),
        KeyValue::new(KEY_RUNS.to_owned(), shard.runs.to_string()),
        KeyValue::new(KEY_SHARD.to_owned(), shard.shard.to_string()),
        KeyValue::new(
            KEY_RANGE.to_owned(),
            format_ranges(std::slice::from_ref(&shard.range)),
        ),
        KeyValue::new(KEY_CHECKSUM.to_owned(), shard.checksum()),
        // Last: a placeholder, replaced by the SHA-256 of the file's bytes with the
        // placeholder in place (see `file_checksum_at`).
        KeyValue::new(
            KEY_FILE_CHECKSUM.to_owned(),
            format!(
                "{}{}",
                String::from_utf8_lossy(FILE_CHECKSUM_PREFIX),
                "0".repeat(FILE_CHECKSUM_DIGITS)
            ),
        ),
    ];
    let properties = WriterProperties::builder()
        .set_key_value_metadata(Some(metadata))
        .build();
    let mut bytes = Vec::new();
    let mut writer = SerializedFileWriter::new(&mut bytes, Arc::new(schema), Arc::new(properties))
        .map_err(fail)?;
    let mut group = writer.next_row_group().map_err(fail)?;
    let records = &shard.records;
    let mut index = 0usize;
    while let Some(mut col) = group.next_column().map_err(fail)? {
        let n_parameters = shard.parameter_names.len();
        if index == 0 {
            let runs: Vec<i64> = records.iter().map(|r| r.run as i64).collect();
            col.typed::<Int64Type>()
                .write_batch(&runs, None, None)
                .map_err(fail)?;
        } else if index <= n_parameters {
            let values: Vec<f64> = records
                .iter()
                .map(|r| r.parameters.get(index - 1).copied().unwrap_or(f64::NAN))
                .collect();
            col.typed::<DoubleType>()
                .write_batch(&values, None, None)
                .map_err(fail)?;
        } else if index <= n_parameters + METRIC_NAMES.len() {
            let k = index - 1 - n_parameters;
            let present: Vec<Option<f64>> = records
                .iter()
                .map(|r| r.metrics.get(k).copied().flatten())
                .collect();
            let values: Vec<f64> = present.iter().flatten().copied().collect();
            let levels: Vec<i16> = present.iter().map(|v| i16::from(v.is_some())).collect();
            col.typed::<DoubleType>()
                .write_batch(&values, Some(&levels), None)
                .map_err(fail)?;
        } else {
            let values: Vec<ByteArray> = records
                .iter()
                .filter_map(|r| {
                    r.error
                        .as_deref()
                        .map(|e| ByteArray::from(e.as_bytes().to_vec()))
                })
                .collect();
            let levels: Vec<i16> = records
                .iter()
                .map(|r| i16::from(r.error.is_some()))
                .collect();
            col.typed::<ByteArrayType>()
                .write_batch(&values, Some(&levels), None)
                .map_err(fail)?;
        }
        col.close().map_err(fail)?;
        index += 1;
    }
    group.close().map_err(fail)?;
    writer.close().map_err(fail)?;
    let at =
        file_checksum_at(&bytes).ok_or("the file checksum's placeholder is not in the file")?;
    let digest = hex(&Sha256::digest(&bytes));
    bytes
        .get_mut(at.clone())
        .ok_or("the file checksum's placeholder is not in the file")?
        .copy_from_slice(digest.as_bytes());
    Ok(bytes)
}

/// Where the 64 hex digits of the file checksum are in a shard file's bytes: after the last
/// occurrence of its key (the last key-value pair of the footer; the campaign's strings
/// come before it) and the value's prefix, found within the few bytes of Thrift framing
/// between the two. Found without decoding the file, so a corrupt file is refused before
/// the Parquet decoder reads any of it.
fn file_checksum_at(bytes: &[u8]) -> Option<Range<usize>> {
    let key = KEY_FILE_CHECKSUM.as_bytes();
    let key_at = bytes.windows(key.len()).rposition(|w| w == key)?;
    let after = key_at + key.len();
    let window = bytes.get(after..after.saturating_add(16).min(bytes.len()))?;
    let prefix_at = window
        .windows(FILE_CHECKSUM_PREFIX.len())
        .position(|w| w == FILE_CHECKSUM_PREFIX)?;
    let start = after + prefix_at + FILE_CHECKSUM_PREFIX.len();
    let range = start..start.checked_add(FILE_CHECKSUM_DIGITS)?;
    (range.end <= bytes.len()).then_some(range)
}

/// Checks the file checksum of a shard file's bytes.
fn verify_file_checksum(bytes: &[u8]) -> Result<(), String> {
    let at = file_checksum_at(bytes).ok_or_else(|| {
        format!(
            "not a Parquet shard file of this format (or truncated): no {KEY_FILE_CHECKSUM} found"
        )
    })?;
    let stated = bytes.get(at.clone()).unwrap_or_default().to_vec();
    let mut zeroed = bytes.to_vec();
    if let Some(digits) = zeroed.get_mut(at) {
        digits.fill(b'0');
    }
    let digest = hex(&Sha256::digest(&zeroed));
    if digest.as_bytes() == stated.as_slice() {
        Ok(())
    } else {
        Err(format!(
            "corrupt or truncated: the bytes' SHA-256 is {digest}, {KEY_FILE_CHECKSUM} says {}",
            String::from_utf8_lossy(&stated)
        ))
    }
}

fn column(
    name: &str,
    physical: PhysicalType,
    repetition: Repetition,
    logical: Option<LogicalType>,
) -> Result<Type, String> {
    Type::primitive_type_builder(name, physical)
        .with_repetition(repetition)
        .with_logical_type(logical)
        .build()
        .map_err(|e| e.to_string())
}

/// A [`CliError::Shard`] naming `path`.
fn shard_error(path: &Path, fault: ShardFault, message: impl Into<String>) -> CliError {
    CliError::Shard {
        file: path.to_owned(),
        fault,
        message: message.into(),
    }
}

/// Reads and verifies a shard file written by [`write_shard`]: the SHA-256 of its bytes
/// (before anything is decoded, so no byte of the file can change unnoticed), then its
/// manifest and the checksum of its decoded content.
///
/// # Errors
/// [`CliError::Io`] when the file cannot be read; [`CliError::Shard`] with
/// [`ShardFault::Corrupt`] when it is not a Parquet file, is truncated, lacks a manifest key,
/// or its content does not match its checksum or its encoding.
pub fn read_shard(path: &Path) -> Result<ShardResult, CliError> {
    let bytes = std::fs::read(path).map_err(|e| CliError::read(path, &e))?;
    verify_file_checksum(&bytes).map_err(|m| shard_error(path, ShardFault::Corrupt, m))?;
    let file = File::open(path).map_err(|e| CliError::read(path, &e))?;
    // The bytes are those written (the file checksum); should the Parquet decoder still
    // panic on them, that is a corrupt file, not a crash of the command.
    let decoded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| decode_shard(file)))
        .unwrap_or_else(|_| Err("the Parquet decoder failed on it".to_owned()))
        .map_err(|m| shard_error(path, ShardFault::Corrupt, m))?;
    let stored = decoded.1;
    let shard = decoded.0;
    let checksum = shard.checksum();
    if checksum != stored {
        return Err(shard_error(
            path,
            ShardFault::Corrupt,
            format!(
                "corrupt: the content's checksum is {checksum}, the manifest's {KEY_CHECKSUM} says {stored}"
            ),
        ));
    }
    Ok(shard)
}

/// Decodes a shard file: its content and the checksum its manifest states.
fn decode_shard(file: File) -> Result<(ShardResult, String), String> {
    let reader = SerializedFileReader::new(file)
        .map_err(|e| format!("not a Parquet file (or truncated): {e}"))?;
    let meta = reader.metadata().file_metadata();
    let lookup = |key: &str| -> Result<String, String> {
        meta.key_value_metadata()
            .and_then(|kvs| kvs.iter().find(|kv| kv.key == key))
            .and_then(|kv| kv.value.clone())
            .ok_or_else(|| format!("not a campaign shard file of this format: no key {key}"))
    };
    let format = lookup(KEY_FORMAT)?;
    if format != FORMAT_VERSION {
        return Err(format!(
            "{KEY_FORMAT} = {format}: a shard file format this build does not read (it reads {FORMAT_VERSION})"
        ));
    }
    let campaign_json = lookup(KEY_CAMPAIGN)?;
    let description: crate::description::CampaignDescription = serde_json::from_str(&campaign_json)
        .map_err(|e| format!("{KEY_CAMPAIGN} is not a campaign description: {e}"))?;
    let stated_fingerprint = lookup(KEY_FINGERPRINT)?;
    if stated_fingerprint != fingerprint(&campaign_json) {
        return Err(format!(
            "corrupt: {KEY_FINGERPRINT} is not the fingerprint of its {KEY_CAMPAIGN}"
        ));
    }
    let number = |key: &str| -> Result<u64, String> {
        let text = lookup(key)?;
        text.parse::<u64>()
            .map_err(|_| format!("corrupt: {key} = {text} is not a whole number"))
    };
    let seed = number(KEY_SEED)?;
    let runs = usize::try_from(number(KEY_RUNS)?).map_err(|_| format!("corrupt: {KEY_RUNS}"))?;
    if seed != description.seed || runs != description.runs {
        return Err(format!(
            "corrupt: {KEY_SEED} and {KEY_RUNS} disagree with the description's"
        ));
    }
    let shard_text = lookup(KEY_SHARD)?;
    let shard = Shard::parse(&shard_text).map_err(|m| format!("corrupt: {KEY_SHARD}: {m}"))?;
    let range_text = lookup(KEY_RANGE)?;
    let range = range_text
        .split_once("..")
        .and_then(|(a, b)| Some(a.parse::<usize>().ok()?..b.parse::<usize>().ok()?))
        .filter(|r| r.start < r.end && r.end <= runs)
        .ok_or_else(|| format!("corrupt: {KEY_RANGE} = {range_text} is not a range of runs"))?;
    let checksum = lookup(KEY_CHECKSUM)?;
    let parameter_names: Vec<String> = description
        .parameters
        .iter()
        .map(|p| p.name.clone().unwrap_or_else(|| p.path.clone()))
        .collect();
    let n_rows = usize::try_from(meta.num_rows()).unwrap_or(usize::MAX);
    if n_rows != range.len() {
        return Err(format!(
            "corrupt: {n_rows} rows for the {} runs {range_text}",
            range.len()
        ));
    }
    let mut records = Vec::with_capacity(range.len());
    let rows = reader
        .get_row_iter(None)
        .map_err(|e| format!("the rows cannot be read: {e}"))?;
    let n_parameters = parameter_names.len();
    for (r, row) in rows.enumerate() {
        let row = row.map_err(|e| format!("row {r} cannot be read: {e}"))?;
        let mut record = RunRecord {
            run: 0,
            parameters: Vec::with_capacity(n_parameters),
            metrics: Vec::with_capacity(METRIC_NAMES.len()),
            error: None,
        };
        let mut seen = 0usize;
        for (name, field) in row.get_column_iter() {
            match (seen, field) {
                (0, Field::Long(run)) if name == "run" => {
                    record.run = usize::try_from(*run)
                        .map_err(|_| format!("row {r}: run index {run} is negative"))?;
                }
                (k, Field::Double(x)) if (1..=n_parameters).contains(&k) => {
                    record.parameters.push(*x)
                }
                (k, Field::Double(x))
                    if k > n_parameters && k <= n_parameters + METRIC_NAMES.len() =>
                {
                    record.metrics.push(Some(*x));
                }
                (k, Field::Null) if k > n_parameters && k <= n_parameters + METRIC_NAMES.len() => {
                    record.metrics.push(None);
                }
                (k, Field::Str(e)) if k == n_parameters + METRIC_NAMES.len() + 1 => {
                    record.error = Some(e.clone());
                }
                (k, Field::Null) if k == n_parameters + METRIC_NAMES.len() + 1 => {}
                (_, other) => {
                    return Err(format!(
                        "row {r}, column {name}: {other} is not what a shard file has there"
                    ));
                }
            }
            seen += 1;
        }
        if seen != 2 + n_parameters + METRIC_NAMES.len() {
            return Err(format!("row {r} has {seen} columns"));
        }
        if record.run != range.start + r {
            return Err(format!(
                "corrupt: row {r} holds run {}, not run {} of {range_text}",
                record.run,
                range.start + r
            ));
        }
        records.push(record);
    }
    if records.len() != range.len() {
        return Err(format!(
            "corrupt: {} rows for the {} runs {range_text}",
            records.len(),
            range.len()
        ));
    }
    Ok((
        ShardResult {
            campaign_json,
            parameter_names,
            runs,
            seed,
            shard,
            range,
            records,
        },
        checksum,
    ))
}

/// Merges shard files into the whole campaign's runs, sorted by run index.
///
/// Every file is verified ([`read_shard`]) and must be of the campaign (fingerprint) and
/// seed of the first. Files are then ordered by their runs: a file holding exactly the runs
/// of another with the same checksum is a duplicate (a retried shard) and counts once; the
/// same runs with another checksum, or runs shared with a file holding another range, are
/// refused; runs held by no file are refused, naming every missing range.
///
/// # Errors
/// As [`read_shard`]; [`CliError::Shard`] ([`ShardFault::OtherCampaign`],
/// [`ShardFault::OtherSeed`], [`ShardFault::ConflictingDuplicate`],
/// [`ShardFault::Overlap`]) naming the file; [`CliError::MissingRuns`].
pub fn merge(paths: &[PathBuf]) -> Result<ShardResult, CliError> {
    let Some(first_path) = paths.first() else {
        return Err(CliError::invalid(
            &Location::argument("FILES"),
            "nothing",
            "at least one shard file",
        ));
    };
    let mut files: Vec<(&PathBuf, ShardResult, String)> = Vec::with_capacity(paths.len());
    for path in paths {
        let shard = read_shard(path)?;
        if let Some((_, first, _)) = files.first() {
            if shard.seed != first.seed {
                return Err(shard_error(
                    path,
                    ShardFault::OtherSeed,
                    format!(
                        "a shard of another seed: {} here, {} in {}",
                        shard.seed,
                        first.seed,
                        first_path.display()
                    ),
                ));
            }
            if shard.campaign_json != first.campaign_json {
                return Err(shard_error(
                    path,
                    ShardFault::OtherCampaign,
                    format!(
                        "a shard of another campaign description: fingerprint {} here, {} in {}",
                        shard.fingerprint(),
                        first.fingerprint(),
                        first_path.display()
                    ),
                ));
            }
        }
        let checksum = shard.checksum();
        files.push((path, shard, checksum));
    }
    files.sort_by_key(|(_, s, _)| (s.range.start, s.range.end));
    let mut kept: Vec<(&PathBuf, ShardResult, String)> = Vec::with_capacity(files.len());
    for (path, shard, checksum) in files {
        if let Some((last_path, last, last_checksum)) = kept.last() {
            if shard.range == last.range {
                if checksum == *last_checksum {
                    // A retried shard: the same runs, the same data, counted once.
                    continue;
                }
                return Err(shard_error(
                    path,
                    ShardFault::ConflictingDuplicate,
                    format!(
                        "holds the runs {} as {} does, with other data (checksum {checksum} against {last_checksum})",
                        format_ranges(std::slice::from_ref(&shard.range)),
                        last_path.display()
                    ),
                ));
            }
            if shard.range.start < last.range.end {
                let shared = shard.range.start..last.range.end.min(shard.range.end);
                return Err(shard_error(
                    path,
                    ShardFault::Overlap,
                    format!(
                        "its runs {} overlap the runs {} of {} (runs {} in both)",
                        format_ranges(std::slice::from_ref(&shard.range)),
                        format_ranges(std::slice::from_ref(&last.range)),
                        last_path.display(),
                        format_ranges(&[shared])
                    ),
                ));
            }
        }
        kept.push((path, shard, checksum));
    }
    let Some((_, first, _)) = kept.first() else {
        return Err(CliError::invalid(
            &Location::argument("FILES"),
            "nothing",
            "at least one shard file",
        ));
    };
    let runs = first.runs;
    let mut missing = Vec::new();
    let mut next = 0usize;
    for (_, shard, _) in &kept {
        if shard.range.start > next {
            missing.push(next..shard.range.start);
        }
        next = shard.range.end;
    }
    if next < runs {
        missing.push(next..runs);
    }
    if !missing.is_empty() {
        return Err(CliError::MissingRuns { runs, missing });
    }
    let campaign_json = first.campaign_json.clone();
    let parameter_names = first.parameter_names.clone();
    let seed = first.seed;
    let records = kept.into_iter().flat_map(|(_, s, _)| s.records).collect();
    Ok(ShardResult {
        campaign_json,
        parameter_names,
        runs,
        seed,
        shard: Shard::WHOLE,
        range: 0..runs,
        records,
    })
}

/// Writes named columns of doubles (a simulation trace) to a Parquet file, one REQUIRED
/// DOUBLE column each, in one row group.
///
/// # Errors
/// [`CliError::Io`] when the file cannot be written.
pub fn write_columns(path: &Path, names: &[String], columns: &[Vec<f64>]) -> Result<(), CliError> {
    let fail = |e: parquet::errors::ParquetError| CliError::write(path, e);
    let fields = names
        .iter()
        .map(|name| column(name, PhysicalType::DOUBLE, Repetition::REQUIRED, None).map(Arc::new))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::write(path, e))?;
    let schema = Type::group_type_builder("trace")
        .with_fields(fields)
        .build()
        .map_err(fail)?;
    let file = File::create(path).map_err(|e| CliError::write(path, e))?;
    let mut writer =
        SerializedFileWriter::new(file, Arc::new(schema), Default::default()).map_err(fail)?;
    let mut group = writer.next_row_group().map_err(fail)?;
    let mut values = columns.iter();
    while let Some(mut col) = group.next_column().map_err(fail)? {
        let data = values.next().map(Vec::as_slice).unwrap_or(&[]);
        col.typed::<DoubleType>()
            .write_batch(data, None, None)
            .map_err(fail)?;
        col.close().map_err(fail)?;
    }
    group.close().map_err(fail)?;
    writer.close().map_err(fail)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs_contiguously() {
        for runs in [1usize, 7, 10, 1001] {
            for count in 1..=9 {
                let mut next = 0;
                for index in 0..count {
                    let range = Shard::new(index, count).unwrap().runs(runs);
                    assert_eq!(range.start, next);
                    assert!(range.len() <= runs / count + 1 && range.len() >= runs / count);
                    next = range.end;
                }
                assert_eq!(next, runs);
            }
        }
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("a/3").is_err());
        assert!(Shard::parse("1-3").is_err());
        assert_eq!(Shard::parse("2/5").unwrap(), Shard { index: 2, count: 5 });
    }
}
