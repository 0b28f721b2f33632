//! `cargo xtask static-stats`: the paper's search against the exact optimum on random static
//! scenes (docs/algorithm-1.md): mean R, the worst R / R*, how often the paper's algorithm
//! needed repairs or fell back.

use ppide_scene::{GenParams, generate};
use ppide_search::{PaperSearch, Planner, Visgraph};

/// One planner's figures over a batch of scenes.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Tally {
    /// Scenes it planned.
    pub planned: usize,
    /// The sum of R = length / |pq| over them.
    pub r_sum: f64,
    /// The largest R / R* over the scenes with an optimum (`None`: none had one).
    pub worst: Option<f64>,
    /// Scenes it planned where the optimum found no path, so no R / R* (never so far: the
    /// paper's search falls back on the optimum, so it fails where the optimum does).
    pub without_optimum: usize,
    /// Plans with a repair.
    pub repaired: usize,
    /// Plans that fell back on the optimum.
    pub fallbacks: usize,
}

impl Tally {
    /// Adds one plan: its length, the straight distance |pq|, the optimum's length if the
    /// optimum found a path, whether it was repaired and whether it fell back.
    pub fn add(
        &mut self,
        length: f64,
        straight: f64,
        optimum: Option<f64>,
        repaired: bool,
        fallback: bool,
    ) {
        self.planned += 1;
        self.r_sum += length / straight;
        match optimum {
            Some(best) => {
                let ratio = length / best;
                self.worst = Some(self.worst.map_or(ratio, |w| w.max(ratio)));
            }
            None => self.without_optimum += 1,
        }
        self.repaired += usize::from(repaired);
        self.fallbacks += usize::from(fallback);
    }

    /// The row's cells after the scene and planner: mean R, worst R / R*, runs repaired,
    /// fallbacks; "n/a" where nothing was measured.
    pub fn cells(&self) -> [String; 4] {
        let mean = if self.planned == 0 {
            "n/a".to_string()
        } else {
            format!("{:.4}", self.r_sum / self.planned as f64)
        };
        let worst = match (self.worst, self.without_optimum) {
            (None, _) => "n/a".to_string(),
            (Some(w), 0) => format!("{w:.4}"),
            (Some(w), k) => format!("{w:.4} (and {k} without an optimum)"),
        };
        [
            mean,
            worst,
            format!("{}/{}", self.repaired, self.planned),
            format!("{}/{}", self.fallbacks, self.planned),
        ]
    }
}

/// The table over `sims` scenes of each size from `seed`, as markdown.
pub fn table(sims: u64, seed: u64) -> String {
    let mut out = String::from(
        "| scene | planner | mean R | worst R / R* | runs repaired | fallbacks |\n|---|---|---|---|---|---|\n",
    );
    for (n, v) in [(10, 50), (50, 250)] {
        let problems: Vec<_> = (seed..seed + sims)
            .map(|s| {
                generate(&GenParams::new(n, v, s))
                    .expect("generator parameters are valid")
                    .validate()
                    .expect("generated scenes validate")
            })
            .collect();
        // No optimum where the exact planner finds no path: such a scene has no R*.
        let best: Vec<Option<f64>> = problems
            .iter()
            .map(|p| {
                Visgraph
                    .plan(&p.world, p.start, p.goal)
                    .ok()
                    .map(|pl| pl.length())
            })
            .collect();
        let planners: [Box<dyn Planner>; 3] = [
            Box::new(PaperSearch { smooth: false }),
            Box::new(PaperSearch { smooth: true }),
            Box::new(Visgraph),
        ];
        for planner in &planners {
            let mut t = Tally::default();
            for (p, &b) in problems.iter().zip(&best) {
                if let Ok(plan) = planner.plan(&p.world, p.start, p.goal) {
                    let straight = p.start.distance(p.goal);
                    t.add(plan.length(), straight, b, plan.repairs > 0, plan.fallback);
                }
            }
            let [mean, worst, repaired, fallbacks] = t.cells();
            out.push_str(&format!(
                "| {n} obstacles / {v} vertices | {} | {mean} | {worst} | {repaired} | {fallbacks} |\n",
                planner.name()
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_without_an_optimum_is_counted_not_dropped_and_nothing_is_not_zero() {
        let mut t = Tally::default();
        assert_eq!(t.cells(), ["n/a", "n/a", "0/0", "0/0"].map(String::from));
        t.add(12.0, 10.0, Some(11.0), true, false);
        t.add(15.0, 10.0, None, false, true);
        // Before, the missing optimum was NaN, which f64::max dropped without a word.
        assert_eq!(
            t.cells(),
            ["1.3500", "1.0909 (and 1 without an optimum)", "1/2", "1/2"].map(String::from)
        );
        let mut only = Tally::default();
        only.add(15.0, 10.0, None, false, false);
        assert_eq!(only.cells()[1], "n/a");
    }
}
