//! `ppide`: real-time path planning among moving obstacles, from the command line.
//!
//! This is the only crate that does IO: it reads scenario files, prints JSON and tables, and
//! maps every library error to one `error: ...` line and an exit code:
//!
//! | code | meaning |
//! |------|---------|
//! | 0 | success |
//! | 1 | no path exists (`error: no path`) |
//! | 2 | bad input: usage, unreadable file, malformed JSON, invalid scenario, trace or recording |
//! | 3 | an output file could not be written |

/// `println!` that fails with a [`Failure`] instead of panicking when stdout is closed (a pipe
/// into `head`) or full: use it in functions returning `Result<_, Failure>`.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::emit(&format!($($arg)*))?
    };
}

mod dynamic;
mod evaluate;
mod import;
mod plan;
mod predict;
mod summarize;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Path planning for a mobile robot among linear and polygonal obstacles (the PPIDE paper),
/// with the exact optimum beside it.
#[derive(Parser)]
#[command(name = "ppide", version, about, long_about = None, allow_negative_numbers = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// With no command: where to write the default scenario's pictures (default: here).
    #[arg(long, default_value = ".")]
    out: std::path::PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// Print a random scenario as JSON (the same arguments always give the same bytes).
    #[command(allow_negative_numbers = true)]
    Gen(plan::GenArgs),
    /// Plan a path through a scenario file and print one JSON object.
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
    Bench(dynamic::BenchArgs),
    /// Merge the records of `ppide bench` (shards in any order) and summarise them as `bench`
    /// does, or as Table 3 rows (`--markdown`).
    Summarize(summarize::SummarizeArgs),
    /// Draw a saved trace (from `simulate --trace`) as an HTML replay and/or an SVG strip.
    #[command(allow_negative_numbers = true)]
    Replay(dynamic::ReplayArgs),
}

/// An error for the user: one line, and the exit code it maps to.
pub struct Failure {
    /// Exit code (see the table in the crate docs).
    pub code: u8,
    /// The line after `error: `.
    pub message: String,
}

impl Failure {
    /// Bad input (exit code 2).
    pub fn input(message: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
}

/// Writes one line to stdout. A closed pipe ends the program quietly with exit code 0, as
/// Unix tools do when their reader has seen enough; any other write error is exit code 3.
pub fn emit(line: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "{line}").map_err(|e| Failure {
        code: if e.kind() == std::io::ErrorKind::BrokenPipe {
            0
        } else {
            3
        },
        message: format!("stdout: {e}"),
    })
}

/// Writes one line to stderr; if stderr itself is closed there is no one left to tell.
fn warn(line: &str) {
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

/// Parses the arguments; a usage error is printed as one escaped `error:` line (plus clap's
/// conventional hint) and exits with code 2; `--help` and `--version` print and exit 0.
fn parse_args() -> Result<Cli, ExitCode> {
    Cli::try_parse().map_err(|e| {
        use clap::error::ErrorKind;
        if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        let text = e.render().to_string();
        // clap's message, then a blank line and its usage hint.
        let (message, hint) = match text.find("\n\n") {
            Some(k) => (&text[..k], text[k..].trim()),
            None => (text.as_str(), ""),
        };
        let message = message
            .trim()
            .strip_prefix("error: ")
            .unwrap_or(message.trim());
        warn(&format!("error: {}", one_line(message)));
        if !hint.is_empty() {
            warn(&one_line(hint.lines().last().unwrap_or("")));
        }
        ExitCode::from(2)
    })
}

fn main() -> ExitCode {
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
        Some(Command::Bench(args)) => dynamic::bench(&args),
        Some(Command::Replay(args)) => dynamic::replay(&args),
        Some(Command::Summarize(args)) => summarize::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A closed stdout pipe: the reader has what it wanted.
        Err(f) if f.code == 0 => ExitCode::SUCCESS,
        Err(f) => {
            warn(&format!("error: {}", one_line(&f.message)));
            ExitCode::from(f.code)
        }
    }
}
