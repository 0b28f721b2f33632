//! Culling the legs of one query's start and goal: before each round, the obstacles near each
//! end with a node in the round's ellipse cast their shadows as seen from that end into a
//! *depth buffer* per end, and a leg from the start (or to the goal) whose direction falls in
//! bins that all lie in shadows nearer than the leg's far end is blocked without the exact test.
//!
//! A bin records the nearest distance beyond which every direction in it is certainly blocked:
//! the farthest vertex of an obstacle whose shadow (the open cone between its extreme
//! vertices, narrower than a half turn, shrunk by the angular margin; see [`super::edges`] for
//! why a leg in it is blocked) holds the whole bin. Only bins wholly inside a shadow are written, and a direction
//! is widened by the margin before its bins are read, so a leg is culled only when it is
//! blocked for certain; the rest go to the exact test as before.

use super::Graph;
use super::edges::{DISTANCE_SLACK, HALF, TURN, cone, direction, slack};
use ppide_geometry::{DVec2, World, dis};

/// Direction bins per end: about 25 mrad each (in pseudo-angle, see [`super::edges::TURN`]),
/// narrow beside the shadows of obstacles a few metres wide seen from tens of metres.
const BINS: usize = 256;
/// Obstacles with more vertices cast no shadow: the cone costs a division per vertex, and a
/// large obstacle's shadow only culls legs to nodes beyond all of it, which are few.
const MAX_CAST_VERTICES: usize = 64;
/// How near an end (in node-grid cells) an obstacle's node must be for it to cast a shadow:
/// the nearest obstacles cast the widest shadows, and each costs a division per vertex.
const CAST_CELLS: f64 = 3.0;

/// A depth buffer of directions around one point: per direction bin, the distance beyond which
/// every leg from the point in that bin is certainly blocked (infinite: not known).
pub(super) struct Depth {
    bins: Vec<f64>,
    magnitude: f64,
}

impl Depth {
    /// `bins` bins, for a world whose coordinates are at most `magnitude`.
    pub(super) fn new(bins: usize, magnitude: f64) -> Depth {
        Depth {
            bins: vec![f64::INFINITY; bins],
            magnitude,
        }
    }

    /// Records the shadow, seen from `at`, of the obstacle with vertices `vs`.
    pub(super) fn cast(&mut self, at: DVec2, vs: &[DVec2]) {
        let Some((from, width)) = cone(at, vs, self.magnitude) else {
            return;
        };
        let far = vs.iter().map(|&x| dis(at, x)).fold(0.0, f64::max) * (1.0 + DISTANCE_SLACK);
        let n = self.bins.len();
        let bin = TURN / n as f64;
        let first = ((from + HALF) / bin).ceil() as usize;
        let last = ((from + width + HALF) / bin).floor() as usize;
        for b in first..last {
            let d = &mut self.bins[b % n];
            *d = d.min(far);
        }
    }

    /// Whether the leg from `at` to `x` is certainly blocked.
    pub(super) fn blocked(&self, at: DVec2, x: DVec2) -> bool {
        let d = x - at;
        let l = d.length();
        if l == 0.0 {
            return false;
        }
        let (theta, m) = (direction(d), slack(self.magnitude, l));
        let n = self.bins.len();
        let bin = TURN / n as f64;
        // Shifted by a whole turn so that both ends of the range are positive.
        let lo = ((theta - m + HALF + TURN) / bin).floor() as usize;
        let hi = ((theta + m + HALF + TURN) / bin).floor() as usize;
        let near = l * (1.0 - DISTANCE_SLACK);
        (lo..=hi).all(|b| self.bins[b % n] < near)
    }
}

/// The depth buffers of one query's two ends.
pub(super) struct EndShadows {
    ends: [DVec2; 2],
    depth: [Depth; 2],
    /// Per end and obstacle, whether it has cast its shadow.
    cast: [Vec<bool>; 2],
}

impl EndShadows {
    pub(super) fn new(world: &World, graph: &Graph, start: DVec2, goal: DVec2) -> EndShadows {
        let m = graph.magnitude;
        let n = world.obstacles().len();
        EndShadows {
            ends: [start, goal],
            depth: [Depth::new(BINS, m), Depth::new(BINS, m)],
            cast: [vec![false; n], vec![false; n]],
        }
    }

    /// Casts, from each end, the shadows of the obstacles with a node within [`CAST_CELLS`]
    /// cells of it in a cell that the ellipse of paths within `bound` reaches (and that have
    /// not cast them yet): the nearest obstacles cast the widest shadows.
    pub(super) fn extend(&mut self, world: &World, graph: &Graph, bound: f64) {
        let [start, goal] = self.ends;
        let reach = CAST_CELLS * graph.cells.cell_side();
        let mut fresh: Vec<(usize, u32)> = Vec::new();
        graph.cells.within(start, goal, bound, |cell| {
            for &id in cell {
                let node = &graph.nodes[id as usize];
                for end in 0..2 {
                    let i = node.obstacle as usize;
                    if self.ends[end].distance(node.pos) <= reach
                        && !std::mem::replace(&mut self.cast[end][i], true)
                    {
                        fresh.push((end, node.obstacle));
                    }
                }
            }
        });
        for (end, i) in fresh {
            let vs = world.obstacles()[i as usize].vertices();
            if vs.len() <= MAX_CAST_VERTICES {
                self.depth[end].cast(self.ends[end], vs);
            }
        }
    }

    /// Whether the leg between end `end` (0: start, 1: goal) and `x` is certainly blocked.
    pub(super) fn blocked(&self, end: usize, x: DVec2) -> bool {
        self.depth[end].blocked(self.ends[end], x)
    }
}
