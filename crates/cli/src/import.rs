//! `ppide import eth-ucy FILE`: a pedestrian recording as a scenario (docs/pedestrians.md).

use crate::Failure;
use crate::evaluate::read_capped;
use clap::{Args, Subcommand};
use ppide_pedestrians::ImportOptions;
use std::path::PathBuf;

/// The formats `ppide import` reads.
#[derive(Subcommand)]
pub enum ImportCommand {
    /// An ETH/UCY recording (lines of frame, pedestrian id, x, y): every pedestrian a disc on
    /// its recorded track, present only while recorded, and a robot crossing the scene.
    #[command(name = "eth-ucy", allow_negative_numbers = true)]
    EthUcy(EthUcyArgs),
}

/// A `--start` or `--goal` that is not two finite numbers `x,y`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadPoint(String);

impl std::fmt::Display for BadPoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}` is not a point x,y", self.0)
    }
}

impl std::error::Error for BadPoint {}

/// Parses `x,y`.
fn point(s: &str) -> Result<[f64; 2], BadPoint> {
    let parts: Vec<&str> = s.split(',').collect();
    match parts.as_slice() {
        [x, y] => match (x.trim().parse::<f64>(), y.trim().parse::<f64>()) {
            (Ok(x), Ok(y)) if x.is_finite() && y.is_finite() => Ok([x, y]),
            _ => Err(BadPoint(s.to_string())),
        },
        _ => Err(BadPoint(s.to_string())),
    }
}

/// The options of `ppide import eth-ucy`.
#[derive(Args)]
pub struct EthUcyArgs {
    /// The recording.
    file: PathBuf,
    /// A pedestrian's radius, m.
    #[arg(long, default_value_t = 0.3)]
    radius: f64,
    /// The robot's radius, m.
    #[arg(long, default_value_t = 0.3)]
    robot_radius: f64,
    /// The robot's top speed, m/s.
    #[arg(long, default_value_t = 1.2)]
    speed: f64,
    /// The robot's start x,y (default: the middle of the left side, or the nearest free point
    /// along it at t = 0).
    #[arg(long, value_parser = point)]
    start: Option<[f64; 2]>,
    /// The goal x,y (default: the middle of the right side, likewise).
    #[arg(long, value_parser = point)]
    goal: Option<[f64; 2]>,
    /// The time window's start, s from the recording's first frame (it becomes t = 0).
    #[arg(long)]
    from: Option<f64>,
    /// The time window's end, s from the recording's first frame.
    #[arg(long)]
    to: Option<f64>,
}

/// `ppide import`: prints the recording as a scenario, one obstacle a line.
pub fn import(cmd: &ImportCommand) -> Result<(), Failure> {
    let ImportCommand::EthUcy(args) = cmd;
    let bytes = read_capped(&args.file)?;
    let rec = ppide_pedestrians::parse(&bytes)
        .map_err(|e| Failure::input(format!("{}: {e}", args.file.display())))?;
    let opts = ImportOptions {
        radius: args.radius,
        robot_radius: args.robot_radius,
        robot_speed: args.speed,
        start: args.start,
        goal: args.goal,
        from: args.from,
        to: args.to,
        ..ImportOptions::default()
    };
    let scenario = ppide_pedestrians::import(&rec, &opts)
        .map_err(|e| Failure::input(format!("{}: {e}", args.file.display())))?;
    // What we write must be what we read: refuse to print a scenario that does not validate.
    scenario
        .validate_dynamic()
        .map_err(|e| Failure::input(format!("{}: the scenario: {e}", args.file.display())))?;
    out!("{}", crate::plan::scenario_json(&scenario));
    Ok(())
}
