//! What records give: each planner's runs as a batch, the reference's verdicts they carry,
//! and the Table 3 row.

use crate::format::Record;
use crate::merge::Records;
use ppide_sim::bench::{BatchRun, Summary, shown};
use ppide_spacetime::{Comparison, Yardstick, compare_with};
use std::collections::HashMap;

impl Record {
    /// The run as a batch run (its key is the scene's seed).
    pub fn batch_run(&self) -> BatchRun {
        BatchRun {
            seed: self.key,
            report: self.report.clone(),
        }
    }

    /// The space-time reference's verdict the line carries (`ppide bench --reference`).
    pub fn yardstick(&self) -> Option<Yardstick> {
        let avoidable = self.fields.get("avoidable")?.as_bool()?;
        let reference_time = self.fields.get("reference_time")?.as_f64();
        Some(Yardstick {
            reference_time,
            avoidable,
        })
    }
}

impl Records {
    /// One planner's runs, by seed.
    pub fn batch_runs(&self, planner: &str) -> Vec<BatchRun> {
        self.of(planner)
            .into_iter()
            .map(Record::batch_run)
            .collect()
    }

    /// Every planner's runs against the reference verdicts the lines carry, when they carry
    /// them.
    pub fn comparison(&self, planner: &str) -> Option<Comparison> {
        let verdicts: HashMap<u64, Yardstick> = self
            .of(planner)
            .into_iter()
            .filter_map(|r| Some((r.key, r.yardstick()?)))
            .collect();
        (!verdicts.is_empty())
            .then(|| compare_with(&self.batch_runs(planner), |s| verdicts.get(&s).copied()))
    }
}

/// A share as a percentage with one decimal.
pub fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

/// A figure that may not apply to a planner (the space-time reference has no predictor, no
/// safety mode, no sensing and no rounds of its own): "n/a" when absent.
pub fn or_na(x: Option<impl std::fmt::Display>) -> String {
    x.map_or_else(|| "n/a".to_string(), |x| x.to_string())
}

/// The header of Table 3's outcome rows.
pub const TABLE3_HEADER: &str = "| planner | predictor | safety | radius / m | margin / m | noise / m | reached | runs without collision | collisions | min clearance / m | unsafe rounds | mean R | mean R* | mean travel time / s | travel time / reference's, mean | collisions the reference avoided |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

/// A summary's deterministic columns (no compute times) as a Table 3 row, with the runs
/// measured against the space-time reference's on the same scenes (`n/a` without it).
pub fn table3_row(s: &Summary, vs: Option<&Comparison>) -> String {
    let o = &s.outcome;
    format!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        s.setup.planner,
        or_na(s.setup.predictor.as_deref()),
        or_na(s.setup.safety),
        s.setup.radius,
        s.setup.margin,
        or_na(s.setup.sensor_noise),
        pct(o.success_rate),
        pct(o.collision_free_rate),
        o.collisions,
        shown(o.min_clearance, 3),
        or_na(s.setup.plays_rounds().then_some(o.unsafe_rounds)),
        shown(o.mean_ratio, 4),
        shown(o.mean_optimum_ratio, 4),
        shown(o.mean_travel_time, 1),
        shown(vs.and_then(|c| c.mean_time_ratio), 4),
        vs.map_or("n/a".to_string(), |c| c.collisions_avoidable.to_string())
    )
}
