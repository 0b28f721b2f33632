//! The setup of a `ppide bench` batch: every option that decides a run's outcome, as the
//! header of its records holds it and as the command line that reproduces it.

use ppide_trace::Safety;
use serde::{Deserialize, Serialize};

/// A `ppide bench` batch: its scenes (seeds `seed .. seed + sims` of `ppide gen --dynamic`),
/// its planners and the loop's settings. Everything that decides a run's outcome is here;
/// `--shard`, `--out` and `--jsonl` only say which runs to make and where they go.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BenchSetup {
    /// Obstacles per scene.
    pub obstacles: usize,
    /// Vertices per scene.
    pub vertices: usize,
    /// The first seed.
    pub seed: u64,
    /// Runs per planner.
    pub sims: u64,
    /// The planners, in the order their lines are written (`ppide`, `astar`, `spacetime`).
    pub planners: Vec<String>,
    /// Whether every line carries the space-time reference's verdict (`--reference`).
    pub reference: bool,
    /// The predictor's name (`oracle` for the true future).
    pub predictor: String,
    /// The safety mode.
    pub safety: Safety,
    /// The margin, m (`None`: the mode's default).
    pub margin: Option<f64>,
    /// The sensing noise, m.
    pub sensor_noise: f64,
    /// The sensing noise's seed (the same in every run).
    pub noise_seed: u64,
    /// The horizon, rounds.
    pub horizon: usize,
    /// The receding mode's lookahead, s (records made before the mode existed have the
    /// default, which no other mode reads).
    #[serde(default = "default_lookahead")]
    pub lookahead: f64,
    /// The receding mode's miscoverage α (as `lookahead`).
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    /// Whether PPIDE smooths its path.
    pub smooth: bool,
    /// A*'s cell, m (`None`: the default).
    pub cell: Option<f64>,
    /// The space-time reference's lattice spacing, m (`None`: the default).
    pub reference_cell: Option<f64>,
    /// The space-time reference's moves: 8 or 16.
    pub reference_moves: u8,
    /// The fastest an obstacle moves, m/s.
    pub max_obstacle_speed: f64,
    /// The robot's radius, m.
    pub radius: f64,
    /// The obstacle speed bound declared over the generator's (`--obstacle-speed-bound`),
    /// m/s; absent: the generator's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_speed_bound: Option<f64>,
    /// The guarded mode's contingency rounds (`--contingency-rounds`); absent: the default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contingency_rounds: Option<usize>,
}

fn default_lookahead() -> f64 {
    ppide_planner::DEFAULT_LOOKAHEAD
}

fn default_alpha() -> f64 {
    ppide_planner::DEFAULT_ALPHA
}

impl BenchSetup {
    /// `ppide bench`'s defaults with these counts and runs, but timed safety (the mode the
    /// committed records of Table 3 were made in): PPIDE and A*, BP prediction, seeds from 1.
    pub fn new(obstacles: usize, vertices: usize, sims: u64) -> BenchSetup {
        BenchSetup {
            obstacles,
            vertices,
            seed: 1,
            sims,
            planners: vec!["ppide".to_string(), "astar".to_string()],
            reference: false,
            predictor: "bp".to_string(),
            safety: Safety::Timed,
            margin: None,
            sensor_noise: 0.0,
            noise_seed: 1,
            horizon: ppide_planner::DEFAULT_HORIZON,
            lookahead: ppide_planner::DEFAULT_LOOKAHEAD,
            alpha: ppide_planner::DEFAULT_ALPHA,
            smooth: false,
            cell: None,
            reference_cell: None,
            reference_moves: 16,
            max_obstacle_speed: ppide_sim::bench::SETUP.max_obstacle_speed,
            radius: 0.0,
            obstacle_speed_bound: None,
            contingency_rounds: None,
        }
    }

    /// The `ppide bench` arguments that make this batch, every option spelled out (so that a
    /// changed default cannot change what they run). Numbers are written shortest-exact, so
    /// they parse back to the same bits.
    pub fn args(&self) -> Vec<String> {
        let mut a: Vec<String> = [
            ("--sims", self.sims.to_string()),
            ("--obstacles", self.obstacles.to_string()),
            ("--vertices", self.vertices.to_string()),
            ("--seed", self.seed.to_string()),
            ("--planner", self.planners.join(",")),
            ("--predictor", self.predictor.clone()),
            ("--safety", self.safety.to_string()),
            ("--sensor-noise", self.sensor_noise.to_string()),
            ("--noise-seed", self.noise_seed.to_string()),
            ("--horizon", self.horizon.to_string()),
            ("--lookahead", self.lookahead.to_string()),
            ("--alpha", self.alpha.to_string()),
            ("--reference-moves", self.reference_moves.to_string()),
            ("--max-obstacle-speed", self.max_obstacle_speed.to_string()),
            ("--radius", self.radius.to_string()),
        ]
        .into_iter()
        .flat_map(|(flag, value)| [flag.to_string(), value])
        .collect();
        let optional = [
            ("--margin", self.margin),
            ("--cell", self.cell),
            ("--reference-cell", self.reference_cell),
            ("--obstacle-speed-bound", self.obstacle_speed_bound),
        ];
        for (flag, value) in optional {
            if let Some(v) = value {
                a.extend([flag.to_string(), v.to_string()]);
            }
        }
        if let Some(n) = self.contingency_rounds {
            a.extend(["--contingency-rounds".to_string(), n.to_string()]);
        }
        if self.smooth {
            a.push("--smooth".to_string());
        }
        if self.reference {
            a.push("--reference".to_string());
        }
        a
    }

    /// A file name for the batch's records (without extension): the counts, planners,
    /// predictor and safety, every other setting that differs from `ppide bench`'s default,
    /// and the seeds. Different setups get different names.
    pub fn name(&self) -> String {
        let d = BenchSetup::new(self.obstacles, self.vertices, self.sims);
        let mut n = format!(
            "{}x{}-{}-{}-{}",
            self.obstacles,
            self.vertices,
            self.planners.join("+"),
            self.predictor,
            self.safety
        );
        let mut part = |differs: bool, text: String| {
            if differs {
                n.push('-');
                n.push_str(&text);
            }
        };
        part(self.radius != d.radius, format!("radius{}", self.radius));
        let m = self.margin.map(|m| format!("margin{m}"));
        part(m.is_some(), m.unwrap_or_default());
        part(
            self.sensor_noise != 0.0,
            format!("noise{}", self.sensor_noise),
        );
        part(
            self.noise_seed != 1,
            format!("noiseseed{}", self.noise_seed),
        );
        part(
            self.horizon != d.horizon,
            format!("horizon{}", self.horizon),
        );
        part(
            self.lookahead != d.lookahead,
            format!("lookahead{}", self.lookahead),
        );
        part(self.alpha != d.alpha, format!("alpha{}", self.alpha));
        part(self.smooth, "smooth".to_string());
        let c = self.cell.map(|c| format!("cell{c}"));
        part(c.is_some(), c.unwrap_or_default());
        let rc = self.reference_cell.map(|c| format!("refcell{c}"));
        part(rc.is_some(), rc.unwrap_or_default());
        part(
            self.reference_moves != 16,
            format!("refmoves{}", self.reference_moves),
        );
        part(
            self.max_obstacle_speed != d.max_obstacle_speed,
            format!("speed{}", self.max_obstacle_speed),
        );
        let b = self.obstacle_speed_bound.map(|b| format!("bound{b}"));
        part(b.is_some(), b.unwrap_or_default());
        let c = self.contingency_rounds.map(|c| format!("contingency{c}"));
        part(c.is_some(), c.unwrap_or_default());
        part(self.reference, "reference".to_string());
        part(
            true,
            format!("seeds{}-{}", self.seed, self.seed + self.sims.max(1) - 1),
        );
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn args_spell_out_every_option_and_names_differ() {
        let mut s = BenchSetup::new(10, 50, 500);
        s.predictor = "ar".to_string();
        s.margin = Some(0.1);
        let a = s.args().join(" ");
        assert!(a.starts_with("--sims 500 --obstacles 10 --vertices 50 --seed 1 --planner ppide,astar --predictor ar --safety timed"), "{a}");
        assert!(a.contains("--margin 0.1") && !a.contains("--cell"), "{a}");
        assert_eq!(s.name(), "10x50-ppide+astar-ar-timed-margin0.1-seeds1-500");
        let mut t = s.clone();
        t.max_obstacle_speed = 0.75;
        assert_ne!(t.name(), s.name());
        assert!(t.args().join(" ").contains("--max-obstacle-speed 0.75"));
    }
}
