//! The `ppide` command line as a library: every command's options (clap), the JSON values it
//! prints, and the one-line errors and exit codes. The binary (`src/main.rs`) is
//! [`main`]; the Python package (`python/`) calls the same functions, so that `ppide.plan`
//! returns what `ppide plan` prints, and raises what it says.
//!
//! This is the only crate that does IO (the library functions that build values do none; the
//! commands read files, print and write). Exit codes:
//!
//! | code | meaning |
//! |------|---------|
//! | 0 | success |
//! | 1 | no path exists (`error: no path`; with `plan --queries`, some query had no path) |
//! | 2 | bad input: usage, unreadable file, malformed JSON, invalid scenario, trace or recording |
//! | 3 | an output file could not be written |
//!
//! ```
//! use ppide_cli::plan::{DEFAULT_SCENARIO, PlanArgs, plan_lines};
//!
//! // The options as `ppide plan` takes them, and the JSON lines it would print.
//! let args: PlanArgs = ppide_cli::parse_options(&["-", "--planner", "paper,visgraph"]).unwrap();
//! let lines = plan_lines(DEFAULT_SCENARIO, &args).unwrap();
//! let json = |k: usize| serde_json::from_str::<serde_json::Value>(&lines[k].line).unwrap();
//! assert_eq!(json(1)["planner"], "visgraph");
//! assert!(json(1)["length"].as_f64() <= json(0)["length"].as_f64());
//!
//! let bad = ppide_cli::parse_options::<PlanArgs>(&["-", "--planner", "visgrap"]).err().unwrap();
//! assert_eq!((bad.kind, bad.code()), (ppide_cli::FailureKind::Input, 2));
//! assert!(bad.message.starts_with("invalid value 'visgrap' for '--planner <PLANNER>'"));
//! ```

/// README.md's Rust code, compiled and run as a doctest (`cargo test -p ppide-cli --doc`).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;

/// `println!` that fails with a [`Failure`] instead of panicking when stdout is closed (a pipe
/// into `head`) or full: use it in functions returning `Result<_, Failure>`.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::emit(&format!($($arg)*))?
    };
}

pub mod bench;
pub mod dynamic;
pub mod evaluate;
pub mod import;
pub mod plan;
pub mod predict;
pub mod summarize;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::process::ExitCode;

/// Path planning for a mobile robot among linear and polygonal obstacles (the PPIDE paper),
/// with the exact optimum beside it.
#[derive(Parser)]
#[command(name = "ppide", version, long_about = None, allow_negative_numbers = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// With no command: where to write the default scenario's pictures (default: here).
    #[arg(long, default_value = ".")]
    out: std::path::PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// Print a random scenario as JSON, one obstacle a line (the same arguments always give the
    /// same bytes).
    #[command(allow_negative_numbers = true)]
    Gen(plan::GenArgs),
    /// Plan a path through a scenario file and print one JSON object per planner.
    #[command(allow_negative_numbers = true)]
    Plan(plan::PlanArgs),
    /// Predict the next values of a series with one of the motion predictors.
    #[command(allow_negative_numbers = true)]
    Predict(predict::PredictArgs),
    /// Score a motion predictor on recorded pedestrians (ADE/FDE, 8 frames observed, 12 predicted).
    #[command(allow_negative_numbers = true)]
    Evaluate(evaluate::EvaluateArgs),
    /// Write a recording as a scenario (every pedestrian a moving obstacle).
    #[command(subcommand)]
    Import(import::ImportCommand),
    /// Run PPIDE (or A*) round by round through a scenario with moving obstacles.
    #[command(allow_negative_numbers = true)]
    Simulate(dynamic::SimulateArgs),
    /// Run many random dynamic scenarios and summarise them (the paper's Table 3).
    #[command(allow_negative_numbers = true)]
    Bench(bench::BenchArgs),
    /// Draw a saved trace (from `simulate --trace`) as an HTML replay and/or an SVG strip.
    #[command(allow_negative_numbers = true)]
    Replay(dynamic::ReplayArgs),
    /// Merge the records of `ppide bench` (shards in any order) and summarise them as `bench`
    /// does, or as Table 3 rows (`--markdown`).
    Summarize(summarize::SummarizeArgs),
}

/// What went wrong, as the exit code tells it (the table in the crate docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureKind {
    /// No path exists (exit code 1).
    NoPath,
    /// Bad input: usage, an unreadable file, malformed JSON, an invalid scenario, trace or
    /// recording (exit code 2).
    Input,
    /// An output file, or stdout, could not be written (exit code 3).
    Output,
    /// Stdout's reader closed the pipe: the program ends quietly, with success (exit code 0),
    /// as Unix tools do when their reader has seen enough.
    ClosedPipe,
}

impl FailureKind {
    /// The exit code.
    pub fn code(self) -> u8 {
        match self {
            FailureKind::ClosedPipe => 0,
            FailureKind::NoPath => 1,
            FailureKind::Input => 2,
            FailureKind::Output => 3,
        }
    }
}

/// An error for the user: what kind, and the one line that says it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// What went wrong, and so the exit code.
    pub kind: FailureKind,
    /// The line after `error: `.
    pub message: String,
}

impl Failure {
    /// Bad input (exit code 2).
    pub fn input(message: impl Into<String>) -> Failure {
        Failure {
            kind: FailureKind::Input,
            message: message.into(),
        }
    }

    /// No path exists (exit code 1).
    pub fn no_path(message: impl Into<String>) -> Failure {
        Failure {
            kind: FailureKind::NoPath,
            message: message.into(),
        }
    }

    /// An output could not be written (exit code 3).
    pub fn output(message: impl Into<String>) -> Failure {
        Failure {
            kind: FailureKind::Output,
            message: message.into(),
        }
    }

    /// The exit code.
    pub fn code(&self) -> u8 {
        self.kind.code()
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&one_line(&self.message))
    }
}

impl std::error::Error for Failure {}

/// Parses one command's options (without the command's name) as the command line does, for
/// callers that are not the command line (the Python package): a usage error is a
/// [`Failure`] with clap's message on one line.
pub fn parse_options<T: clap::Args + clap::FromArgMatches>(args: &[&str]) -> Result<T, Failure> {
    let command = T::augment_args(clap::Command::new("ppide").no_binary_name(true))
        .allow_negative_numbers(true);
    command
        .try_get_matches_from(args)
        .and_then(|m| T::from_arg_matches(&m))
        .map_err(|e| Failure::input(clap_one_line(&e)))
}

/// clap's error message without its usage and help hints, on one line.
fn clap_one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let kept: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let joined = kept.join(" ");
    joined
        .strip_prefix("error: ")
        .unwrap_or(&joined)
        .to_string()
}

/// Writes one line to stdout. A closed pipe ends the program quietly with exit code 0, as
/// Unix tools do when their reader has seen enough; any other write error is exit code 3.
pub fn emit(line: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{line}").map_err(|e| Failure {
        kind: if e.kind() == std::io::ErrorKind::BrokenPipe {
            FailureKind::ClosedPipe
        } else {
            FailureKind::Output
        },
        message: format!("stdout: {e}"),
    })
}

/// Writes one line to stderr; if stderr itself is closed there is no one left to tell.
pub fn warn(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// The most characters of an error message printed; inputs are echoed in messages (an unknown
/// key, a file name), and a 50 MB key must not make a 50 MB line.
const MAX_ERROR_CHARS: usize = 400;

/// One line for the terminal: control characters (newlines among them) escaped, and long
/// messages cut with a note of how much was left out.
pub fn one_line(message: &str) -> String {
    let mut out = String::new();
    for (shown, c) in message.chars().enumerate() {
        if shown >= MAX_ERROR_CHARS {
            let rest = message.chars().count() - shown;
            out.push_str(&format!("... ({rest} more characters)"));
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Parses the command line. `--help` and `--version` print to stdout and exit 0; a usage error
/// is printed as clap lays it out (the message, its tip, the usage hint) on stderr, exit code
/// 2. What the user typed is shown escaped and cut ([`one_line`]): the error is rendered from
/// the arguments so escaped, and any control character left is escaped line by line.
fn parse_args() -> Result<Cli, ExitCode> {
    use clap::error::ErrorKind;
    let args: Vec<OsString> = std::env::args_os().collect();
    Cli::try_parse_from(&args).map_err(|e| {
        if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        let escaped: Vec<String> = args
            .iter()
            .map(|a| one_line(&a.to_string_lossy()))
            .collect();
        let shown = match Cli::try_parse_from(&escaped) {
            Err(again) if again.kind() == e.kind() => again,
            _ => e,
        };
        for line in shown.render().to_string().trim_end().lines() {
            warn(&one_line(line));
        }
        ExitCode::from(2)
    })
}

/// The `ppide` program: parses the command line, runs the command, prints any failure as one
/// `error: ...` line and returns its exit code.
pub fn main() -> ExitCode {
    let cli = match parse_args() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let result = match cli.command {
        None => plan::compare_default(&cli.out),
        Some(Command::Gen(args)) => plan::generate_cmd(&args),
        Some(Command::Plan(args)) => plan::plan(&args),
        Some(Command::Predict(args)) => predict::predict(&args),
        Some(Command::Evaluate(args)) => evaluate::evaluate(&args),
        Some(Command::Import(cmd)) => import::import(&cmd),
        Some(Command::Simulate(args)) => dynamic::simulate(&args),
        Some(Command::Bench(args)) => bench::bench(&args),
        Some(Command::Replay(args)) => dynamic::replay(&args),
        Some(Command::Summarize(args)) => summarize::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A closed stdout pipe: the reader has what it wanted.
        Err(f) if f.kind == FailureKind::ClosedPipe => ExitCode::SUCCESS,
        Err(f) => {
            warn(&format!("error: {f}"));
            ExitCode::from(f.code())
        }
    }
}
