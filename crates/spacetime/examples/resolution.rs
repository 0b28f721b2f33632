//! How far above the continuous optimum the reference's travel time is, at two lattice
//! spacings and both move sets (docs/reference.md):
//!
//! ```sh
//! cargo run --release -p ppide-spacetime --example resolution
//! ```
//!
//! 1. Table 3's start and goal pairs (seeds 1..500) with no obstacles: the optimum is |pq| / v0.
//! 2. A static wall across the straight line: the optimum goes round its end at the clearance.
//! 3. A wall rising out of the way: the optimum crosses under its rising end.
//! 4. Table 3's scenes (seeds 1..100, 10 and 50 obstacles): the travel time at each setting
//!    against the finest (0.125 m, 16 moves, shortened), whose optimum is unknown.

use ppide_scene::{DynamicProblem, Scenario};
use ppide_sim::bench::{SETUP, scene};
use ppide_spacetime::{CLEARANCE_SLACK, Moves, ReferenceSettings, plan};
use rayon::prelude::*;

const SETTINGS: [(f64, Moves); 4] = [
    (0.25, Moves::Sixteen),
    (0.125, Moves::Sixteen),
    (0.25, Moves::Eight),
    (0.125, Moves::Eight),
];

fn settings(cell: f64, moves: Moves) -> ReferenceSettings {
    ReferenceSettings {
        margin: 0.0,
        cell: Some(cell),
        moves,
    }
}

fn problem(json: &str) -> DynamicProblem {
    Scenario::from_json(json)
        .and_then(|s| s.validate_dynamic())
        .expect("a valid scenario")
}

/// The arrival of the lattice trajectory and of the shortened one.
fn arrival(p: &DynamicProblem, cell: f64, moves: Moves) -> (f64, f64) {
    plan(p, &settings(cell, moves)).map_or((f64::NAN, f64::NAN), |x| (x.lattice_arrival, x.arrival))
}

fn row(cell: f64, moves: Moves, (lattice, short): (f64, f64), optimum: f64) {
    println!(
        "   cell {cell} m, {moves:?}: lattice {lattice:.4} s ({:.4} x), shortened {short:.4} s \
         ({:.4} x)",
        lattice / optimum,
        short / optimum
    );
}

fn free_space() {
    println!("1. Table 3's start/goal pairs (seeds 1..500), no obstacles: time / (|pq| / v0)");
    let scenes: Vec<DynamicProblem> = (1..=500)
        .map(|s| {
            let mut p = scene(s, 10, 50, SETUP).expect("a batch scene");
            p.obstacles.clear();
            p
        })
        .collect();
    for (cell, moves) in SETTINGS {
        let ratios: Vec<(f64, f64)> = scenes
            .par_iter()
            .map(|p| {
                let (lattice, short) = arrival(p, cell, moves);
                let optimum = p.start.distance(p.goal) / p.speed;
                (lattice / optimum, short / optimum)
            })
            .collect();
        let n = ratios.len() as f64;
        let mean = |f: fn(&(f64, f64)) -> f64| ratios.iter().map(f).sum::<f64>() / n;
        let max = |f: fn(&(f64, f64)) -> f64| ratios.iter().map(f).fold(0.0, f64::max);
        println!(
            "   cell {cell} m, {moves:?}: lattice mean {:.4} x, max {:.4} x; shortened mean \
             {:.4} x, max {:.4} x",
            mean(|r| r.0),
            max(|r| r.0),
            mean(|r| r.1),
            max(|r| r.1)
        );
    }
}

fn static_wall() {
    // From (5, 50) to (95, 50) round the end (50, 70) of a wall from (50, 30).
    let p = problem(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{"kind": "segment", "vertices": [[50, 30], [50, 70]]}]}"#,
    );
    // Two tangents to the circle of the clearance about the end, and the arc between them.
    let c = p.radius + CLEARANCE_SLACK;
    let d = 45f64.hypot(20.0);
    // The straight legs turn by pi - 2 atan(45 / 20) at the end, the tangents by 2 asin(c / d)
    // more.
    let turn = std::f64::consts::PI - 2.0 * (45f64 / 20.0).atan() + 2.0 * (c / d).asin();
    let optimum = (2.0 * (d * d - c * c).sqrt() + c * turn) / p.speed;
    println!("2. A static wall, continuous optimum {optimum:.4} s (clearance {c} m)");
    for (cell, moves) in SETTINGS {
        row(cell, moves, arrival(&p, cell, moves), optimum);
    }
}

fn rising_wall() {
    // A wall along x = 50 from y = 30 up beyond the workspace, rising at 1 m/s: the robot
    // must cross x = 50 under its end, at y <= 30 + t. Crossing at full speed with no waiting
    // right at the end, (50, 50 - u) at t = |S C| / v0, gives the lower bound.
    let p = problem(
        r#"{"workspace": {"min": [0, 0], "max": [100, 100]}, "start": [5, 50], "goal": [95, 50],
            "obstacles": [{"kind": "segment", "vertices": [[50, 30], [50, 130]],
                           "motion": {"type": "linear", "velocity": [0, 1]}}]}"#,
    );
    // 9 (20 - u)^2 = 45^2 + u^2, the smaller root.
    let u = (360.0 - (360f64 * 360.0 - 32.0 * 1575.0).sqrt()) / 16.0;
    let bound = 2.0 * 45f64.hypot(u) / p.speed;
    println!("3. A rising wall, continuous optimum at least {bound:.4} s (clearance 0)");
    for (cell, moves) in SETTINGS {
        row(cell, moves, arrival(&p, cell, moves), bound);
    }
}

fn batch_scenes() {
    println!("4. Table 3's scenes (seeds 1..100): time / the time at 0.125 m, Sixteen, shortened");
    for (n, v) in [(10, 50), (50, 250)] {
        let scenes: Vec<DynamicProblem> = (1..=100)
            .map(|s| scene(s, n, v, SETUP).expect("a batch scene"))
            .collect();
        let times = |cell: f64, moves: Moves| -> Vec<(f64, f64)> {
            scenes.par_iter().map(|p| arrival(p, cell, moves)).collect()
        };
        let finest: Vec<f64> = times(0.125, Moves::Sixteen).iter().map(|t| t.1).collect();
        for (cell, moves) in SETTINGS {
            let t = times(cell, moves);
            let ratio = |f: fn(&(f64, f64)) -> f64| -> (f64, f64) {
                let r: Vec<f64> = t.iter().zip(&finest).map(|(x, b)| f(x) / b).collect();
                let mean = r.iter().sum::<f64>() / r.len() as f64;
                (mean, r.iter().copied().fold(0.0, f64::max))
            };
            let (lattice, short) = (ratio(|x| x.0), ratio(|x| x.1));
            println!(
                "   {n} obstacles, cell {cell} m, {moves:?}: lattice mean {:.4} x (max {:.4}), \
                 shortened mean {:.4} x (max {:.4})",
                lattice.0, lattice.1, short.0, short.1
            );
        }
    }
}

fn main() {
    free_space();
    static_wall();
    rising_wall();
    batch_scenes();
}
