//! Safe intervals: the times at which a vertex is clear of every true obstacle by a radius
//! `r` (the clearance the robot needs plus half the longest edge, or for the start, where the
//! robot only waits before its join to the lattice is checked continuously, the clearance
//! alone), computed lazily, the first time the search reaches a vertex. The goal needs none:
//! arriving ends the run.
//!
//! The distance from a fixed point to an obstacle changes no faster than the obstacle's
//! fastest point moves (`MovingObstacle::max_vertex_speed`, spin included). So one distance
//! `d >= r` at time t proves the point clear until t + (d - r) / vmax, and one `d < r` proves
//! nothing for (r - d) / vmax: the stepping below jumps by those amounts, never by less than
//! the time the obstacle needs to move [`QUANTUM`]. What it calls blocked is a superset of the
//! truly blocked times (by at most that quantum at each end, and when the obstacle passes
//! within a quantum of `r`); what it calls safe is safe. Static obstacles take one step.
//!
//! To keep the per-vertex work small, the lattice is cut into blocks of [`BLOCK`] × [`BLOCK`]
//! points: for each block and obstacle, the same stepping at the block's centre with the
//! block's half-diagonal added to `r` finds the windows in which the obstacle may come near any
//! point of the block. A vertex then steps only inside its block's windows.

use crate::lattice::{Lattice, Vertex};
use ppide_geometry::{DVec2, Obstacle};
use ppide_motion::MovingObstacle;
use ppide_motion::clearance::{Check, check};

/// The smallest spatial step of the stepping, m: a blocked interval may be that much (in
/// obstacle motion) longer at each end than the truth.
pub const QUANTUM: f64 = 0.01;

/// The same for the block windows, which only filter: coarser is cheaper and still sound.
const BLOCK_QUANTUM: f64 = 0.1;

/// The most distance queries one point makes for one obstacle window; past it the rest of the
/// window counts as blocked (sound, and unreachable on validated scenarios but for obstacles
/// hundreds of times faster than Table 3's).
pub const MAX_STEPS: u64 = 100_000;

/// Lattice points per block side.
pub const BLOCK: usize = 8;

/// A time interval [from, to], s.
pub(crate) type Span = (f64, f64);

/// An obstacle's shape at t = 0 (its body frame) with what a distance query needs.
struct Body {
    /// Edges as (start, direction, 1 / |direction|²).
    edges: Vec<(DVec2, DVec2, f64)>,
    polygon: bool,
    origin: DVec2,
    /// The fastest any point of the obstacle moves within the horizon, m/s.
    vmax: f64,
}

impl Body {
    fn new(o: &MovingObstacle, horizon: f64) -> Body {
        let base = o.base();
        Body {
            edges: base
                .edges()
                .map(|(a, b)| {
                    let d = b - a;
                    (a, d, 1.0 / d.length_squared())
                })
                .collect(),
            polygon: matches!(base, Obstacle::Planar(_)),
            origin: o.origin(),
            vmax: o.max_vertex_speed(0.0, horizon),
        }
    }

    /// The signed distance from `u` to the obstacle at time t: negative inside a polygon.
    fn distance(&self, o: &MovingObstacle, u: DVec2, t: f64) -> f64 {
        let pose = o.pose(t);
        let mut p = u - pose.position;
        if pose.heading != 0.0 {
            let (s, c) = (-pose.heading).sin_cos();
            p = DVec2::new(c * p.x - s * p.y, s * p.x + c * p.y);
        }
        self.shape_distance(p + self.origin)
    }

    /// The signed distance from a body-frame point to the base shape. The inside test is a
    /// float crossing count: it can only err where the distance is about 0, blocked anyway.
    fn shape_distance(&self, p: DVec2) -> f64 {
        let mut best = f64::INFINITY;
        let mut inside = false;
        for &(a, d, inv) in &self.edges {
            let w = p - a;
            let s = (w.dot(d) * inv).clamp(0.0, 1.0);
            best = best.min((w - d * s).length_squared());
            let b = a + d;
            if self.polygon && (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * d.x / d.y {
                inside = !inside;
            }
        }
        if inside { -best.sqrt() } else { best.sqrt() }
    }
}

/// Appends `span` to `out`, merged with the last span when it starts within it (`out` may
/// hold other obstacles' spans, in any order: they are sorted later).
fn push_merged(out: &mut Vec<Span>, span: Span) {
    match out.last_mut() {
        Some(last) if last.0 <= span.0 && span.0 <= last.1 => last.1 = last.1.max(span.1),
        _ => out.push(span),
    }
}

/// Appends to `out` (in order, merged) the times in [t0, t1] at which the point `u` may be
/// closer than `r` to the obstacle. Returns the distance queries made.
fn blocked(
    body: &Body,
    o: &MovingObstacle,
    u: DVec2,
    r: f64,
    span: Span,
    quantum: f64,
    out: &mut Vec<Span>,
) -> u64 {
    // An obstacle that exists only part of the time (a recorded pedestrian) blocks nothing
    // outside it.
    let Some((t0, t1)) = o.present_during(span.0, span.1) else {
        return 0;
    };
    if t0 > t1 {
        return 0;
    }
    if body.vmax <= 0.0 {
        if body.distance(o, u, t0) < r {
            push_merged(out, (t0, t1));
        }
        return 1;
    }
    if !body.vmax.is_finite() {
        push_merged(out, (t0, t1));
        return 0;
    }
    let tau = quantum / body.vmax;
    let (mut t, mut steps) = (t0, 0);
    while t <= t1 {
        if steps >= MAX_STEPS {
            push_merged(out, (t, t1));
            break;
        }
        let d = body.distance(o, u, t);
        steps += 1;
        if d >= r + quantum {
            // Clear until the obstacle could have closed the gap.
            t += (d - r) / body.vmax;
            continue;
        }
        let step = ((r - d) / body.vmax).max(tau);
        push_merged(out, (t, (t + step).min(t1)));
        t += step;
    }
    steps
}

/// Whether the robot moving straight from `a` at `t0` to `b` at `t1` stays at least `need`
/// from every obstacle: the continuous check the judge uses, made conservative (a sub-stepped
/// distance loses a sub-step's motion), so that the judge can only agree.
pub(crate) fn clear(
    obstacles: &[MovingObstacle],
    need: f64,
    (a, b): (DVec2, DVec2),
    (t0, t1): Span,
) -> bool {
    let c = Check {
        need,
        cap: need,
        step: ppide_planner::SUBSTEP_MOVE,
        conservative: true,
    };
    obstacles
        .iter()
        .all(|o| check(o, a, b, t0, t1, &c).first_below.is_none())
}

/// A block's window: obstacle `obstacle` may come near a point of the block during `span`.
#[derive(Debug, Clone, Copy)]
struct Window {
    obstacle: u32,
    span: Span,
}

/// The lazily computed safe intervals of every vertex, and the search states they define: one
/// state per (vertex, safe interval), numbered in the order the intervals were computed.
pub(crate) struct Field<'a> {
    obstacles: &'a [MovingObstacle],
    bodies: Vec<Body>,
    lattice: &'a Lattice,
    /// The clearance the robot needs, m.
    need: f64,
    /// The clearance a lattice vertex must have, m.
    r: f64,
    horizon: f64,
    speed: f64,
    /// How much earlier than its straight-line time from the start a vertex may matter, m.
    early: f64,
    blocks: Vec<Option<Vec<Window>>>,
    blocks_x: usize,
    /// Per vertex: the index of its first interval in `intervals`, and how many (u32::MAX:
    /// not computed yet).
    slot: Vec<(u32, u32)>,
    intervals: Vec<Span>,
    /// The vertex of each interval (of each state).
    owner: Vec<Vertex>,
    scratch: Vec<Span>,
    /// Distance queries made so far.
    pub queries: u64,
}

impl<'a> Field<'a> {
    /// The field for a robot that needs clearance `need`, with lattice vertices that need `r`,
    /// up to `horizon` seconds.
    pub fn new(
        obstacles: &'a [MovingObstacle],
        lattice: &'a Lattice,
        (need, r): (f64, f64),
        horizon: f64,
        speed: f64,
    ) -> Field<'a> {
        let (nx, ny) = lattice.dims();
        let blocks_x = nx.div_ceil(BLOCK);
        Field {
            obstacles,
            bodies: obstacles.iter().map(|o| Body::new(o, horizon)).collect(),
            lattice,
            need,
            r,
            horizon,
            speed,
            early: lattice.longest_edge(),
            blocks: vec![None; blocks_x * ny.div_ceil(BLOCK)],
            blocks_x,
            slot: vec![(0, u32::MAX); lattice.vertices()],
            intervals: Vec::new(),
            owner: Vec::new(),
            scratch: Vec::new(),
            queries: 0,
        }
    }

    /// The earliest time the robot can matter at a point `x` (seconds after the start), less
    /// one longest edge: before it, whether the point is safe is irrelevant.
    fn earliest(&self, x: DVec2, slack: f64) -> f64 {
        let d = x.distance(self.lattice.position(self.lattice.start())) - slack - self.early;
        (d / self.speed).max(0.0)
    }

    /// The windows of a lattice point's block, computing them the first time.
    fn windows(&mut self, i: usize, j: usize) -> &[Window] {
        let b = (j / BLOCK) * self.blocks_x + i / BLOCK;
        if self.blocks[b].is_none() {
            let (bi, bj) = (i / BLOCK * BLOCK, j / BLOCK * BLOCK);
            let half = (BLOCK - 1) as f64 * 0.5 * self.lattice.cell();
            let centre = self.lattice.point(bi, bj) + DVec2::splat(half);
            let reach = half * std::f64::consts::SQRT_2;
            let span = (self.earliest(centre, reach), self.horizon);
            let mut out = Vec::new();
            let mut spans = Vec::new();
            for (k, (o, body)) in self.obstacles.iter().zip(&self.bodies).enumerate() {
                spans.clear();
                self.queries += blocked(
                    body,
                    o,
                    centre,
                    self.r + reach,
                    span,
                    BLOCK_QUANTUM,
                    &mut spans,
                );
                out.extend(spans.iter().map(|&span| Window {
                    obstacle: k as u32,
                    span,
                }));
            }
            self.blocks[b] = Some(out);
        }
        self.blocks[b].as_deref().unwrap_or(&[])
    }

    /// The safe intervals of `v` (computing them the first time) and the state of the first.
    pub fn safe(&mut self, v: Vertex) -> (u32, &[Span]) {
        if self.slot[v as usize].1 == u32::MAX {
            self.compute(v);
        }
        let (first, n) = self.slot[v as usize];
        (first, &self.intervals[first as usize..(first + n) as usize])
    }

    fn compute(&mut self, v: Vertex) {
        let u = self.lattice.position(v);
        let from = self.earliest(u, 0.0);
        let mut blocked_spans = std::mem::take(&mut self.scratch);
        blocked_spans.clear();
        match self.lattice.coords(v) {
            Some((i, j)) => {
                let windows = self.windows(i, j).to_vec();
                for w in windows {
                    let k = w.obstacle as usize;
                    let span = (w.span.0.max(from), w.span.1.min(self.horizon));
                    self.queries += blocked(
                        &self.bodies[k],
                        &self.obstacles[k],
                        u,
                        self.r,
                        span,
                        QUANTUM,
                        &mut blocked_spans,
                    );
                }
            }
            None if v == self.lattice.start() => {
                for (o, body) in self.obstacles.iter().zip(&self.bodies) {
                    self.queries += blocked(
                        body,
                        o,
                        u,
                        self.need,
                        (from, self.horizon),
                        QUANTUM,
                        &mut blocked_spans,
                    );
                }
            }
            // The goal: the join into it is checked continuously, and then the run is over.
            None => {}
        }
        blocked_spans.sort_by(|a, b| a.0.total_cmp(&b.0));
        let first = self.intervals.len() as u32;
        let mut cursor = from;
        for &(a, b) in &blocked_spans {
            if a > cursor {
                self.intervals.push((cursor, a));
            }
            cursor = cursor.max(b);
        }
        if cursor < self.horizon {
            self.intervals.push((cursor, self.horizon));
        }
        let n = self.intervals.len() as u32 - first;
        self.owner.extend(std::iter::repeat_n(v, n as usize));
        self.slot[v as usize] = (first, n);
        self.scratch = blocked_spans;
    }

    /// A state's vertex.
    pub fn owner(&self, state: u32) -> Vertex {
        self.owner[state as usize]
    }

    /// A state's safe interval.
    pub fn interval(&self, state: u32) -> Span {
        self.intervals[state as usize]
    }

    /// Whether the robot moving straight from `a` at `t0` to `b` at `t1` keeps the clearance
    /// it needs from every obstacle ([`clear`]).
    pub fn edge_clear(&mut self, a: DVec2, b: DVec2, t0: f64, t1: f64) -> bool {
        self.queries += self.obstacles.len() as u64;
        clear(self.obstacles, self.need, (a, b), (t0, t1))
    }

    /// States defined so far.
    pub fn states(&self) -> usize {
        self.intervals.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::{Polygon, Segment, Workspace};
    use ppide_motion::{Motion, Trajectory};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn wall_moving_right() -> MovingObstacle {
        // A vertical wall at x = 0 (y from 0 to 10) moving right at 1 m/s.
        let wall = Obstacle::Linear(Segment::new(v(0., 0.), v(0., 10.)).unwrap());
        MovingObstacle::new(
            wall,
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        )
    }

    #[test]
    fn blocked_times_cover_the_true_ones_and_little_more() {
        let o = wall_moving_right();
        let body = Body::new(&o, 100.0);
        let mut out = Vec::new();
        // The point (5, 5) is within 0.5 m of the wall for t in (4.5, 5.5); the stepping
        // overshoots by at most a quantum and the step that proves the gap.
        blocked(&body, &o, v(5., 5.), 0.5, (0.0, 20.0), QUANTUM, &mut out);
        assert_eq!(out.len(), 1, "{out:?}");
        let (a, b) = out[0];
        assert!(a <= 4.5 && a > 4.5 - 2.0 * QUANTUM, "{a}");
        assert!((5.5..5.5 + 3.0 * QUANTUM).contains(&b), "{b}");
    }

    #[test]
    fn an_obstacle_blocks_only_while_it_exists() {
        let o = wall_moving_right().present_only(5.2, 100.0);
        let body = Body::new(&o, 100.0);
        let mut out = Vec::new();
        blocked(&body, &o, v(5., 5.), 0.5, (0.0, 20.0), QUANTUM, &mut out);
        assert_eq!(out.len(), 1, "{out:?}");
        assert_eq!(out[0].0, 5.2);
        assert!(out[0].1 >= 5.5, "{out:?}");
    }

    #[test]
    fn a_spinning_bar_blocks_a_nearby_point_twice_a_turn() {
        let bar = Obstacle::Planar(
            Polygon::new(vec![v(-3., -0.1), v(3., -0.1), v(3., 0.1), v(-3., 0.1)]).unwrap(),
        );
        let o = MovingObstacle::new(bar, Motion::new(Trajectory::Static).with_spin(1.0));
        let body = Body::new(&o, 10.0);
        let mut out = Vec::new();
        blocked(
            &body,
            &o,
            v(0., 2.),
            0.3,
            (0.0, 2.0 * std::f64::consts::PI),
            QUANTUM,
            &mut out,
        );
        assert_eq!(out.len(), 2, "{out:?}");
        // Every sampled time reported clear is clear.
        for k in 0..2000 {
            let t = k as f64 * 0.00314;
            let d = o.at(t).signed_distance(v(0., 2.));
            let inside = out.iter().any(|&(a, b)| a <= t && t <= b);
            assert!(inside || d >= 0.3, "t = {t}: d = {d}");
        }
    }

    #[test]
    fn the_field_complements_blocked_times_within_the_horizon() {
        let ws = Workspace::new(v(0., 0.), v(10., 10.)).unwrap();
        let lattice = Lattice::new(
            &ws,
            0.5,
            crate::Moves::Eight,
            v(0., 5.),
            v(10., 5.),
            1 << 20,
        )
        .unwrap();
        let obstacles = [wall_moving_right()];
        let mut field = Field::new(&obstacles, &lattice, (0.5, 0.5), 30.0, 1.0);
        // The lattice point (5, 5): column 10, row 10. The robot cannot be there before 5 s
        // less one longest edge (0.707 m at 1 m/s), so its intervals start then; the wall
        // passes from 4.5 s to 5.5 s.
        let (first, spans) = field.safe(10 * 21 + 10);
        assert_eq!(first, 0);
        assert_eq!(spans.len(), 2, "{spans:?}");
        assert_eq!(spans[0].0, 5.0 - 0.5 * std::f64::consts::SQRT_2);
        assert!(
            spans[0].1 <= 4.5 && spans[0].1 > 4.5 - 2.0 * QUANTUM,
            "{spans:?}"
        );
        assert!(spans[1].0 >= 5.5 && spans[1].1 == 30.0, "{spans:?}");
        // The start's intervals begin at 0, but the wall stands on it then.
        let start = lattice.start();
        let (first, spans) = field.safe(start);
        assert!(spans[0].0 >= 0.5, "{spans:?}");
        assert_eq!((first, field.owner(2)), (2, start));
        assert_eq!(field.states(), 3);
    }
}
