//! `ppide`: real-time path planning among moving obstacles, from the command line.
//!
//! This is the only crate that does IO: it reads scenario files, prints JSON and tables, and
//! maps every library error to one `error: ...` line and an exit code:
//!
//! | code | meaning |
//! |------|---------|
//! | 0 | success |
//! | 1 | no path exists (`error: no path`) |
//! | 2 | bad input: usage, unreadable file, malformed JSON, invalid scenario or trace |
//! | 3 | an output file could not be written |

mod dynamic;
mod plan;
mod predict;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Path planning for a mobile robot among linear and polygonal obstacles (the PPIDE paper),
/// with the exact optimum beside it.
#[derive(Parser)]
#[command(name = "ppide", version, about, long_about = None)]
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
    Gen(plan::GenArgs),
    /// Plan a path through a scenario file and print one JSON object.
    Plan(plan::PlanArgs),
    /// Predict the next values of a series with one of the motion predictors.
    Predict(predict::PredictArgs),
    /// Run PPIDE (or A*) round by round through a scenario with moving obstacles.
    Simulate(dynamic::SimulateArgs),
    /// Run many random dynamic scenarios and summarise them (the paper's Table 3).
    Bench(dynamic::BenchArgs),
    /// Draw a saved trace (from `simulate --trace`) as an HTML replay and/or an SVG strip.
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => plan::compare_default(&cli.out),
        Some(Command::Gen(args)) => plan::generate_cmd(&args),
        Some(Command::Plan(args)) => plan::plan(&args),
        Some(Command::Predict(args)) => predict::predict(&args),
        Some(Command::Simulate(args)) => dynamic::simulate(&args),
        Some(Command::Bench(args)) => dynamic::bench(&args),
        Some(Command::Replay(args)) => dynamic::replay(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
