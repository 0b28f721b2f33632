//! Safe intervals: the times at which a vertex is clear of every obstacle by a radius `r` (the
//! clearance the robot needs from that obstacle plus half the longest edge, or for the start,
//! where the robot only waits before its join to the lattice is checked continuously, the
//! clearance alone), computed lazily, the first time the search reaches a vertex. The goal
//! needs none: arriving ends the run.
//!
//! Times are seconds after the field's origin `t0` (the moment the search starts from); the
//! obstacles are asked at `t0 + τ`. The clearance needed from each obstacle is a [`Need`]: a
//! constant for the reference among the true motions, growing with the time ahead for a
//! robot among predictions (a prediction set widens with lead).
//!
//! The distance from a fixed point to an obstacle changes no faster than the obstacle's
//! fastest point moves (`MovingObstacle::max_vertex_speed`, spin included), and the need grows
//! no faster than its steepest slope. So one distance `d >= r` at time τ proves the point
//! clear until τ + (d - r) / (vmax + slope), and one `d < r` proves nothing for (r - d) / vmax:
//! the stepping below jumps by those amounts, never by less than the time the obstacle needs to
//! move [`QUANTUM`]. What it calls blocked is a superset of the truly blocked times (by at most
//! that quantum at each end, and when the obstacle passes within a quantum of `r`); what it
//! calls safe is safe. Static obstacles with a constant need take one step.
//!
//! To keep the per-vertex work small, the lattice is cut into blocks of [`BLOCK`] × [`BLOCK`]
//! points: for each block and obstacle, the same stepping at the block's centre with the
//! block's half-diagonal added to `r` finds the windows in which the obstacle may come near any
//! point of the block. A vertex then steps only inside its block's windows.

use crate::lattice::{Lattice, Vertex};
use ppide_geometry::{DVec2, Obstacle};
use ppide_motion::MovingObstacle;
use ppide_motion::clearance::{Check, SUBSTEP_MOVE, check};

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

/// A time interval [from, to], s after the field's origin.
pub type Span = (f64, f64);

/// The clearance the robot's centre must keep from one obstacle, m, as a function of the time
/// ahead τ (s after the field's origin): piecewise linear through its knots, constant before
/// the first and after the last, never decreasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Need {
    knots: Vec<(f64, f64)>,
    slope: f64,
}

impl Need {
    /// The same clearance at every time.
    pub fn constant(need: f64) -> Need {
        Need {
            knots: vec![(0.0, need)],
            slope: 0.0,
        }
    }

    /// Through the knots (τ, need), τ increasing; each need is raised to the largest before it,
    /// so the profile never decreases. `None` for no knots, times not increasing, or a value
    /// that is not finite.
    pub fn through(knots: &[(f64, f64)]) -> Option<Need> {
        let finite = knots.iter().all(|(t, n)| t.is_finite() && n.is_finite());
        let increasing = knots.windows(2).all(|w| w[1].0 > w[0].0);
        if knots.is_empty() || !finite || !increasing {
            return None;
        }
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(knots.len());
        let mut slope: f64 = 0.0;
        for &(t, n) in knots {
            let n = out.last().map_or(n, |&(_, m)| n.max(m));
            if let Some(&(t0, n0)) = out.last() {
                slope = slope.max((n - n0) / (t - t0));
            }
            out.push((t, n));
        }
        Some(Need { knots: out, slope })
    }

    /// The clearance at τ.
    pub fn at(&self, tau: f64) -> f64 {
        let k = self.knots.partition_point(|&(t, _)| t <= tau);
        match (k.checked_sub(1).map(|i| self.knots[i]), self.knots.get(k)) {
            (None, _) => self.knots[0].1,
            (Some((_, n)), None) => n,
            (Some((t0, n0)), Some(&(t1, n1))) => n0 + (n1 - n0) * (tau - t0) / (t1 - t0),
        }
    }

    /// The steepest growth, m/s.
    pub fn slope(&self) -> f64 {
        self.slope
    }

    /// The largest clearance at any time.
    pub fn most(&self) -> f64 {
        self.knots[self.knots.len() - 1].1
    }
}

/// An obstacle's shape at t = 0 (its body frame) with what a distance query needs.
struct Body {
    /// Edges as (start, direction, 1 / |direction|²).
    edges: Vec<(DVec2, DVec2, f64)>,
    polygon: bool,
    origin: DVec2,
    /// The fastest any point of the obstacle moves within the horizon, m/s.
    vmax: f64,
    /// The field's origin, s: distances are asked at `t0 + τ`.
    t0: f64,
}

impl Body {
    fn new(o: &MovingObstacle, t0: f64, horizon: f64) -> Body {
        let base = o.base();
        Body {
            edges: base
                .edges()
                .map(|(a, b)| {
                    let d = b - a;
                    (a, d, 1.0 / d.length_squared())
                })
                .collect(),
            polygon: matches!(base, Obstacle::Polygon(_)),
            origin: o.origin(),
            vmax: o.max_vertex_speed(t0, t0 + horizon),
            t0,
        }
    }

    /// The signed distance from `u` to the obstacle at τ: negative inside a polygon.
    fn distance(&self, o: &MovingObstacle, u: DVec2, tau: f64) -> f64 {
        let pose = o.pose(self.t0 + tau);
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

/// Appends to `out` (in order, merged) the times in `span` at which the point `u` may be
/// closer than `need.at(τ) + extra + reach` to the obstacle (`extra`: half the longest edge for
/// a lattice point; `reach`: a block's half-diagonal for a block window). Returns the distance
/// queries made.
fn blocked(
    body: &Body,
    o: &MovingObstacle,
    u: DVec2,
    (need, extra, reach): (&Need, f64, f64),
    span: Span,
    quantum: f64,
    out: &mut Vec<Span>,
) -> u64 {
    // An obstacle that exists only part of the time (a recorded pedestrian) blocks nothing
    // outside it.
    let Some((a, b)) = o.present_during(body.t0 + span.0, body.t0 + span.1) else {
        return 0;
    };
    let (t0, t1) = (a - body.t0, b - body.t0);
    if t0 > t1 {
        return 0;
    }
    let r = |tau: f64| need.at(tau) + extra + reach;
    let closing = body.vmax + need.slope();
    if closing <= 0.0 {
        if body.distance(o, u, t0) < r(t0) {
            push_merged(out, (t0, t1));
        }
        return 1;
    }
    if !closing.is_finite() {
        push_merged(out, (t0, t1));
        return 0;
    }
    let tau = quantum / closing;
    let (mut t, mut steps) = (t0, 0);
    while t <= t1 {
        if steps >= MAX_STEPS {
            push_merged(out, (t, t1));
            break;
        }
        let d = body.distance(o, u, t);
        let rt = r(t);
        steps += 1;
        if d >= rt + quantum {
            // Clear until the obstacle, and the growing need, could have closed the gap.
            t += (d - rt) / closing;
            continue;
        }
        // Blocked at least until the obstacle could have moved out of reach (the need only
        // grows); a static obstacle under a growing need stays blocked.
        let step = if body.vmax > 0.0 {
            ((rt - d) / body.vmax).max(tau)
        } else {
            f64::INFINITY
        };
        push_merged(out, (t, (t + step).min(t1)));
        t += step;
    }
    steps
}

/// Whether the robot moving straight from `a` at `t0` to `b` at `t1` (s after `origin`) stays
/// at least its need away from every obstacle (the need at `t1`, the largest over the move):
/// the continuous check the judge uses, made conservative (a sub-stepped distance loses a
/// sub-step's motion, [`SUBSTEP_MOVE`]), so that the judge can only agree.
pub fn clear(
    obstacles: &[MovingObstacle],
    needs: &[Need],
    origin: f64,
    (a, b): (DVec2, DVec2),
    (t0, t1): Span,
) -> bool {
    obstacles.iter().zip(needs).all(|(o, need)| {
        let n = need.at(t1);
        let c = Check {
            need: n,
            cap: n,
            step: SUBSTEP_MOVE,
            conservative: true,
        };
        check(o, a, b, origin + t0, origin + t1, &c)
            .first_below
            .is_none()
    })
}

/// A block's window: obstacle `obstacle` may come near a point of the block during `span`.
#[derive(Debug, Clone, Copy)]
struct Window {
    obstacle: u32,
    span: Span,
}

/// The lazily computed safe intervals of every vertex, and the search states they define: one
/// state per (vertex, safe interval), numbered in the order the intervals were computed.
pub struct Field<'a> {
    obstacles: &'a [MovingObstacle],
    /// The clearance the robot needs from each obstacle.
    needs: &'a [Need],
    bodies: Vec<Body>,
    lattice: &'a Lattice,
    /// The clearance a lattice vertex needs beyond the robot's: half the longest edge, m.
    extra: f64,
    /// The field's origin, s: interval times are seconds after it.
    origin: f64,
    quantum: f64,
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

/// What a field is computed for.
#[derive(Debug, Clone, Copy)]
pub struct FieldFrame {
    /// The smallest spatial step of the stepping, m ([`QUANTUM`] for the reference): a blocked
    /// interval may be this much obstacle motion longer at each end than the truth, and a
    /// coarser quantum takes fewer distance queries.
    pub quantum: f64,
    /// The absolute time of τ = 0, s (the search starts then).
    pub origin: f64,
    /// How far ahead intervals are computed, s after the origin: the last safe interval of a
    /// vertex free then ends at the horizon.
    pub horizon: f64,
    /// The robot's top speed, m/s.
    pub speed: f64,
}

impl<'a> Field<'a> {
    /// The field for a robot that needs `needs[i]` from obstacle `i`; lattice vertices need
    /// half the longest edge more.
    pub fn new(
        obstacles: &'a [MovingObstacle],
        needs: &'a [Need],
        lattice: &'a Lattice,
        frame: FieldFrame,
    ) -> Field<'a> {
        let (nx, ny) = lattice.dims();
        let blocks_x = nx.div_ceil(BLOCK);
        Field {
            obstacles,
            needs,
            bodies: obstacles
                .iter()
                .map(|o| Body::new(o, frame.origin, frame.horizon))
                .collect(),
            lattice,
            extra: 0.5 * lattice.longest_edge(),
            origin: frame.origin,
            quantum: frame.quantum,
            horizon: frame.horizon,
            speed: frame.speed,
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

    /// The horizon, s after the origin.
    pub fn horizon(&self) -> f64 {
        self.horizon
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
            for (k, ((o, body), need)) in self
                .obstacles
                .iter()
                .zip(&self.bodies)
                .zip(self.needs)
                .enumerate()
            {
                spans.clear();
                self.queries += blocked(
                    body,
                    o,
                    centre,
                    (need, self.extra, reach),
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
                        (&self.needs[k], self.extra, 0.0),
                        span,
                        self.quantum,
                        &mut blocked_spans,
                    );
                }
            }
            None if v == self.lattice.start() => {
                for ((o, body), need) in self.obstacles.iter().zip(&self.bodies).zip(self.needs) {
                    self.queries += blocked(
                        body,
                        o,
                        u,
                        (need, 0.0, 0.0),
                        (from, self.horizon),
                        self.quantum,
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
        clear(self.obstacles, self.needs, self.origin, (a, b), (t0, t1))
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

    #[test]
    fn a_need_through_knots_never_decreases_and_holds_outside_them() {
        let n = Need::through(&[(0.0, 0.5), (1.0, 0.7), (2.0, 0.6), (4.0, 1.1)]).unwrap();
        assert_eq!(n.at(-1.0), 0.5);
        assert!((n.at(0.5) - 0.6).abs() < 1e-12);
        assert_eq!(n.at(2.0), 0.7);
        assert!((n.at(3.0) - 0.9).abs() < 1e-12);
        assert_eq!(n.at(9.0), 1.1);
        assert!((n.slope() - 0.2).abs() < 1e-12);
        assert_eq!(n.most(), 1.1);
        assert!(Need::through(&[]).is_none());
        assert!(Need::through(&[(1.0, 0.5), (1.0, 0.6)]).is_none());
        assert_eq!(Need::constant(0.3).slope(), 0.0);
    }

    #[test]
    fn a_growing_need_blocks_a_static_obstacle_from_when_it_reaches_it() {
        // A wall 1 m away; the need grows from 0.5 m at τ = 0 to 1.5 m at τ = 2: it reaches
        // 1 m at τ = 1, and the point stays blocked from then on.
        let wall = Obstacle::Segment(Segment::new(v(1., -5.), v(1., 5.)).unwrap());
        let o = MovingObstacle::new(wall, Motion::new(Trajectory::Static));
        let body = Body::new(&o, 0.0, 10.0);
        let need = Need::through(&[(0.0, 0.5), (2.0, 1.5)]).unwrap();
        let mut out = Vec::new();
        blocked(
            &body,
            &o,
            v(0., 0.),
            (&need, 0.0, 0.0),
            (0.0, 10.0),
            QUANTUM,
            &mut out,
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].0 <= 1.0 && out[0].0 > 1.0 - 3.0 * QUANTUM, "{out:?}");
        assert_eq!(out[0].1, 10.0);
    }

    #[test]
    fn a_field_later_in_time_sees_the_obstacle_where_it_is_then() {
        // The wall moving right at 1 m/s, seen from t = 3: at τ = 0 it is at x = 3, so the point
        // (5, 5) is within 0.5 m of it for τ in (1.5, 2.5).
        let o = wall_moving_right();
        let body = Body::new(&o, 3.0, 100.0);
        let mut out = Vec::new();
        let half = Need::constant(0.5);
        blocked(
            &body,
            &o,
            v(5., 5.),
            (&half, 0.0, 0.0),
            (0.0, 20.0),
            QUANTUM,
            &mut out,
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].0 <= 1.5 && out[0].0 > 1.5 - 2.0 * QUANTUM, "{out:?}");
    }

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn wall_moving_right() -> MovingObstacle {
        // A vertical wall at x = 0 (y from 0 to 10) moving right at 1 m/s.
        let wall = Obstacle::Segment(Segment::new(v(0., 0.), v(0., 10.)).unwrap());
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
        let body = Body::new(&o, 0.0, 100.0);
        let mut out = Vec::new();
        // The point (5, 5) is within 0.5 m of the wall for t in (4.5, 5.5); the stepping
        // overshoots by at most a quantum and the step that proves the gap.
        let half = Need::constant(0.5);
        blocked(
            &body,
            &o,
            v(5., 5.),
            (&half, 0.0, 0.0),
            (0.0, 20.0),
            QUANTUM,
            &mut out,
        );
        assert_eq!(out.len(), 1, "{out:?}");
        let (a, b) = out[0];
        assert!(a <= 4.5 && a > 4.5 - 2.0 * QUANTUM, "{a}");
        assert!((5.5..5.5 + 3.0 * QUANTUM).contains(&b), "{b}");
    }

    #[test]
    fn an_obstacle_blocks_only_while_it_exists() {
        let o = wall_moving_right().present_only(5.2, 100.0);
        let body = Body::new(&o, 0.0, 100.0);
        let mut out = Vec::new();
        let half = Need::constant(0.5);
        blocked(
            &body,
            &o,
            v(5., 5.),
            (&half, 0.0, 0.0),
            (0.0, 20.0),
            QUANTUM,
            &mut out,
        );
        assert_eq!(out.len(), 1, "{out:?}");
        assert_eq!(out[0].0, 5.2);
        assert!(out[0].1 >= 5.5, "{out:?}");
    }

    #[test]
    fn a_spinning_bar_blocks_a_nearby_point_twice_a_turn() {
        let bar = Obstacle::Polygon(
            Polygon::new(vec![v(-3., -0.1), v(3., -0.1), v(3., 0.1), v(-3., 0.1)]).unwrap(),
        );
        let o = MovingObstacle::new(bar, Motion::new(Trajectory::Static).with_spin(1.0));
        let body = Body::new(&o, 0.0, 10.0);
        let mut out = Vec::new();
        blocked(
            &body,
            &o,
            v(0., 2.),
            (&Need::constant(0.3), 0.0, 0.0),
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
        // Need 0.5 - half an edge, so that a lattice point needs 0.5 m.
        let needs = [Need::constant(0.5 - 0.5 * lattice.longest_edge())];
        let frame = FieldFrame {
            quantum: QUANTUM,
            origin: 0.0,
            horizon: 30.0,
            speed: 1.0,
        };
        let mut field = Field::new(&obstacles, &needs, &lattice, frame);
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
        // The start's intervals begin at 0, but the wall stands on it then, until it is the
        // robot's own need away.
        let start = lattice.start();
        let (first, spans) = field.safe(start);
        assert!(spans[0].0 >= needs[0].most(), "{spans:?}");
        assert_eq!((first, field.owner(2)), (2, start));
        assert_eq!(field.states(), 3);
    }
}
