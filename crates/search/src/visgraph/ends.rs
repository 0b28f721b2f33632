//! Culling the legs of one query's start and goal: before each round, every obstacle with a
//! node in the round's ellipse casts its shadow as seen from the start and from the goal into a
//! *depth buffer* per end, and a leg from the start (or to the goal) whose direction falls in
//! bins that all lie in shadows nearer than the leg's far end is blocked without the exact test.
//!
//! A bin records the nearest distance beyond which every direction in it is certainly blocked:
//! the farthest vertex of an obstacle whose shadow (the open cone between its extreme vertices,
//! narrower than π, shrunk by the angular margin; see [`super::edges`] for why a leg in it is
//! blocked) holds the whole bin. Only bins wholly inside a shadow are written, and a direction
//! is widened by the margin before its bins are read, so a leg is culled only when it is
//! blocked for certain; the rest go to the exact test as before.

use super::Graph;
use super::edges::{DISTANCE_SLACK, cone, slack};
use ppide_geometry::{DVec2, World, dis};
use std::f64::consts::{PI, TAU};

/// Direction bins per end: about 6 mrad each, narrow beside the shadows of obstacles a few
/// metres wide seen from tens of metres.
const BINS: usize = 1024;
/// Obstacles with more vertices cast no shadow: the cone costs one `atan2` per vertex, and a
/// large obstacle's shadow only culls legs to nodes beyond all of it, which are few.
const MAX_CAST_VERTICES: usize = 64;

/// The depth buffers of one query's two ends.
pub(super) struct EndShadows {
    ends: [DVec2; 2],
    depth: [Vec<f64>; 2],
    /// Per obstacle, whether it has cast its shadows.
    cast: Vec<bool>,
    magnitude: f64,
}

impl EndShadows {
    pub(super) fn new(world: &World, graph: &Graph, start: DVec2, goal: DVec2) -> EndShadows {
        EndShadows {
            ends: [start, goal],
            depth: [vec![f64::INFINITY; BINS], vec![f64::INFINITY; BINS]],
            cast: vec![false; world.obstacles().len()],
            magnitude: graph.magnitude,
        }
    }

    /// Casts the shadows of every obstacle with a node in a cell that the ellipse of paths
    /// within `bound` reaches (and that has not cast them yet).
    pub(super) fn extend(&mut self, world: &World, graph: &Graph, bound: f64) {
        let [start, goal] = self.ends;
        let mut fresh: Vec<u32> = Vec::new();
        graph.cells.within(start, goal, bound, |cell| {
            for &id in cell {
                let i = graph.nodes[id as usize].obstacle;
                if !std::mem::replace(&mut self.cast[i as usize], true) {
                    fresh.push(i);
                }
            }
        });
        for i in fresh {
            let vs = world.obstacles()[i as usize].vertices();
            if vs.len() <= MAX_CAST_VERTICES {
                for end in 0..2 {
                    self.cast_one(end, vs);
                }
            }
        }
    }

    fn cast_one(&mut self, end: usize, vs: &[DVec2]) {
        let at = self.ends[end];
        let Some((from, width)) = cone(at, vs, self.magnitude) else {
            return;
        };
        let far = vs.iter().map(|&x| dis(at, x)).fold(0.0, f64::max) * (1.0 + DISTANCE_SLACK);
        let bin = TAU / BINS as f64;
        let first = ((from + PI) / bin).ceil() as usize;
        let last = ((from + width + PI) / bin).floor() as usize;
        for b in first..last {
            let d = &mut self.depth[end][b % BINS];
            *d = d.min(far);
        }
    }

    /// Whether the leg between end `end` (0: start, 1: goal) and `x` is certainly blocked.
    pub(super) fn blocked(&self, end: usize, x: DVec2) -> bool {
        let d = x - self.ends[end];
        let l = d.length();
        if l == 0.0 {
            return false;
        }
        let (theta, m) = (d.y.atan2(d.x), slack(self.magnitude, l));
        let bin = TAU / BINS as f64;
        // Shifted by a whole turn so that both ends of the range are positive.
        let lo = ((theta - m + PI + TAU) / bin).floor() as usize;
        let hi = ((theta + m + PI + TAU) / bin).floor() as usize;
        let near = l * (1.0 - DISTANCE_SLACK);
        (lo..=hi).all(|b| self.depth[end][b % BINS] < near)
    }
}
