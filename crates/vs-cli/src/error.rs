//! The error type of the command line and of the description files: every refusal names the
//! file, the key path inside it (`plant.a[2]`, `parameters[0].path`) and the offending value,
//! and says whether it is bad input (exit code 2) or a computation that failed on valid
//! input (exit code 1).

use std::path::{Path, PathBuf};

use vs_control::ControlError;
use vs_design::DesignError;
use vs_plant::PlantError;
use vs_sim::SimError;

/// Where a value came from: a file (or a command-line argument) and a key path in it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file, or `<command line>` for an argument.
    pub file: PathBuf,
    /// The key path inside the file, e.g. `plant.a[2]`; empty for the whole document.
    pub key: String,
}

impl Location {
    /// The key `key` of `file`.
    pub fn new(file: impl Into<PathBuf>, key: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            key: key.into(),
        }
    }

    /// The command-line argument `flag` (e.g. `--poles`).
    pub fn argument(flag: &str) -> Self {
        Self::new(COMMAND_LINE, flag)
    }

    /// The key `child` below this one (`plant` + `a[2]` = `plant.a[2]`; an index child
    /// `[2]` is appended without a dot).
    pub fn child(&self, child: &str) -> Self {
        let key = if self.key.is_empty() {
            child.to_owned()
        } else if child.starts_with('[') {
            format!("{}{child}", self.key)
        } else {
            format!("{}.{child}", self.key)
        };
        Self {
            file: self.file.clone(),
            key,
        }
    }

    /// The entry `index` of the array at this key.
    pub fn index(&self, index: usize) -> Self {
        self.child(&format!("[{index}]"))
    }
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.file.display())
        } else {
            write!(f, "{}: key `{}`", self.file.display(), self.key)
        }
    }
}

/// The name a command-line argument is reported under in place of a file.
pub const COMMAND_LINE: &str = "<command line>";

/// Everything the `vs` command can refuse or fail with.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{}: {action}: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// `"cannot read"` or `"cannot write"`.
        action: &'static str,
        /// The operating system's message.
        message: String,
    },
    /// A file is not valid TOML or JSON, or does not have the expected keys and types.
    #[error("{at}: {message}")]
    Syntax {
        /// The file and the key path where the parser stopped.
        at: Location,
        /// The parser's message.
        message: String,
    },
    /// A value is refused: out of range, of the wrong size, or refused by the library's
    /// validation (whose message is given).
    #[error("{at}: invalid value {value}: {message}")]
    Invalid {
        /// The file and key path.
        at: Location,
        /// The value, as written (or as it was read).
        value: String,
        /// What is wrong with it.
        message: String,
        /// The library's error when the library refused the value (its message is
        /// `message`); `None` for the command's own checks.
        source: Option<Box<LibraryError>>,
    },
    /// A valid request this build of the command cannot serve (a design method the library
    /// does not have, a loop size the simulator was not compiled for).
    #[error("{at}: {value} is not available in this build: {message}")]
    Unsupported {
        /// The file and key path.
        at: Location,
        /// The value asking for it.
        value: String,
        /// What is available instead.
        message: String,
    },
    /// A shard file (or a chunk file of an interrupted campaign) refused by the merge or the
    /// resume: corrupt, of another campaign or seed, overlapping or conflicting with another.
    #[error("{}: {message}", file.display())]
    Shard {
        /// The file refused.
        file: PathBuf,
        /// What is wrong with it.
        fault: ShardFault,
        /// The details (the other file involved, the runs, the checksums).
        message: String,
    },
    /// Shard files that together miss runs of the campaign.
    #[error(
        "the shard files given miss runs {} of the campaign's {runs}",
        format_ranges(missing)
    )]
    MissingRuns {
        /// The campaign's run count.
        runs: usize,
        /// The missing run ranges, in order.
        missing: Vec<std::ops::Range<usize>>,
    },
    /// A computation on valid input failed (a placement that missed its tolerance, a state
    /// that turned non-finite).
    #[error("{what} failed: {message}")]
    Computation {
        /// What was being computed.
        what: &'static str,
        /// The library's message.
        message: String,
        /// The library's error (its message is `message`).
        source: Option<Box<LibraryError>>,
    },
}

/// A library error kept inside a [`CliError`], so that callers (the Python package) can tell
/// which layer refused and which refusal it was.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LibraryError {
    /// vs-design's error.
    #[error(transparent)]
    Design(#[from] DesignError),
    /// vs-plant's error.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// vs-control's error.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// vs-sim's error.
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl LibraryError {
    /// The innermost library error: a lower layer's error carried by a higher one
    /// (`SimError::Control(ControlError::Design(…))` is a design error).
    #[must_use]
    pub fn innermost(self) -> Self {
        match self {
            LibraryError::Plant(PlantError::Design(e))
            | LibraryError::Control(ControlError::Design(e))
            | LibraryError::Sim(SimError::Design(e)) => LibraryError::Design(e),
            LibraryError::Control(ControlError::Plant(e))
            | LibraryError::Sim(SimError::Plant(e)) => LibraryError::Plant(e).innermost(),
            LibraryError::Sim(SimError::Control(e)) => LibraryError::Control(e).innermost(),
            other => other,
        }
    }
}

impl CliError {
    /// The process exit code: 2 for bad input (including a file that cannot be read),
    /// 1 for a computation that failed.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Computation { .. } => 1,
            CliError::Io { action, .. } if *action == WRITE => 1,
            _ => 2,
        }
    }

    /// An [`CliError::Invalid`] at `at`.
    pub fn invalid(
        at: &Location,
        value: impl std::fmt::Display,
        message: impl Into<String>,
    ) -> Self {
        CliError::Invalid {
            at: at.clone(),
            value: value.to_string(),
            message: message.into(),
            source: None,
        }
    }

    /// A read failure of `file`.
    pub fn read(file: &Path, error: &std::io::Error) -> Self {
        CliError::Io {
            file: file.to_owned(),
            action: READ,
            message: error.to_string(),
        }
    }

    /// A write failure of `file`.
    pub fn write(file: &Path, error: impl std::fmt::Display) -> Self {
        CliError::Io {
            file: file.to_owned(),
            action: WRITE,
            message: error.to_string(),
        }
    }
}

/// What is wrong with a shard file or a chunk file ([`CliError::Shard`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ShardFault {
    /// Not a readable Parquet shard file, truncated, or its content does not match its
    /// checksum.
    Corrupt,
    /// Written for another campaign description (another fingerprint).
    OtherCampaign,
    /// Written for the same description with another seed.
    OtherSeed,
    /// Holds some runs that another file also holds, with another range.
    Overlap,
    /// Holds the same runs as another file, with other data.
    ConflictingDuplicate,
    /// A valid chunk file of another campaign or shard in the work folder of a resumed run.
    ForeignWork,
}

/// `0..8, 16..24` (each range as `start..end`, end excluded).
pub fn format_ranges(ranges: &[std::ops::Range<usize>]) -> String {
    ranges
        .iter()
        .map(|r| format!("{}..{}", r.start, r.end))
        .collect::<Vec<_>>()
        .join(", ")
}

const READ: &str = "cannot read";
const WRITE: &str = "cannot write";

/// Whether a design error is about the request (shape, finiteness, pole list, options)
/// rather than about what the numerics could achieve on it.
pub fn design_error_is_input(error: &DesignError) -> bool {
    matches!(
        error,
        DesignError::DimensionMismatch { .. }
            | DesignError::NotSquare { .. }
            | DesignError::Empty { .. }
            | DesignError::RaggedRows { .. }
            | DesignError::NonFinite { .. }
            | DesignError::NonFinitePole { .. }
            | DesignError::InvalidOption { .. }
            | DesignError::PoleCountMismatch { .. }
            | DesignError::MissingConjugate { .. }
            | DesignError::PoleMultiplicity { .. }
            | DesignError::NonzeroFeedthrough { .. }
            | DesignError::NotSymmetric { .. }
            | DesignError::NotPositiveSemidefinite { .. }
            | DesignError::NotPositiveDefinite { .. }
    )
}

/// Whether a control error is about the request rather than the numerics.
pub fn control_error_is_input(error: &ControlError) -> bool {
    match error {
        ControlError::Design(e) => design_error_is_input(e),
        ControlError::Plant(_) => true,
        ControlError::InvalidParameter { .. }
        | ControlError::InvalidBound { .. }
        | ControlError::InvertedBounds { .. }
        | ControlError::ChannelCountMismatch { .. }
        | ControlError::SingularSurfaceInput { .. }
        | ControlError::UnmatchedDisturbance { .. }
        | ControlError::GainLimitTooLow { .. }
        | ControlError::SuperTwistingGainsTooLow { .. }
        | ControlError::PlantMismatch { .. } => true,
        _ => false,
    }
}

/// Whether a simulator error is about the request rather than the run.
pub fn sim_error_is_input(error: &SimError) -> bool {
    match error {
        SimError::Design(e) => design_error_is_input(e),
        SimError::Control(e) => control_error_is_input(e),
        SimError::Plant(_) => true,
        SimError::InvalidParameter { .. }
        | SimError::UnstableStep { .. }
        | SimError::PeriodNotMultiple { .. }
        | SimError::StepMismatch { .. }
        | SimError::InvalidBounds { .. }
        | SimError::DuplicateParameter { .. }
        | SimError::InvalidCount { .. } => true,
        _ => false,
    }
}

/// A library error met while computing `what` from the input at `at`: bad input when the
/// library says the request is malformed, a computation failure otherwise.
pub trait AtLocation<T> {
    /// Attaches the location (for input errors) or the computation's name.
    fn at(
        self,
        at: &Location,
        value: &dyn std::fmt::Display,
        what: &'static str,
    ) -> Result<T, CliError>;
}

macro_rules! at_location {
    ($error:ty, $is_input:path) => {
        impl<T> AtLocation<T> for Result<T, $error> {
            fn at(
                self,
                at: &Location,
                value: &dyn std::fmt::Display,
                what: &'static str,
            ) -> Result<T, CliError> {
                self.map_err(|e| {
                    let message = e.to_string();
                    if $is_input(&e) {
                        CliError::Invalid {
                            at: at.clone(),
                            value: value.to_string(),
                            message,
                            source: Some(Box::new(e.into())),
                        }
                    } else {
                        CliError::Computation {
                            what,
                            message,
                            source: Some(Box::new(e.into())),
                        }
                    }
                })
            }
        }
    };
}

fn plant_error_is_input(_: &PlantError) -> bool {
    true
}

at_location!(DesignError, design_error_is_input);
at_location!(ControlError, control_error_is_input);
at_location!(SimError, sim_error_is_input);
at_location!(PlantError, plant_error_is_input);
