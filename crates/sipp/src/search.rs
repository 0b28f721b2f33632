//! Safe interval path planning (Phillips and Likhachev, ICRA 2011) on the lattice: A* over
//! states (vertex, safe interval), each reached as early as possible, with waiting allowed.
//!
//! A move along an edge of length L takes L / v0. Between lattice points, the robot spends the
//! first half of it within L / 2 of the vertex it leaves and the second half within L / 2 of
//! the one it reaches; the field gives lattice intervals for a clearance of the robot's need
//! plus half the longest edge, so a move is safe when the vertex left is safe until the
//! half-way time and the vertex reached is safe from then until the arrival. Within those rules
//! the search is exact in time. The joins of the start and the goal to the lattice are checked
//! continuously instead (`Field::edge_clear`), for departures every [`JOIN_STEP`] seconds from
//! the earliest: the start then only needs the robot's own clearance while it waits, and the
//! goal none.
//!
//! Two targets ([`Target`]). To the goal, the search returns the earliest arrival at the goal
//! on the lattice (the heuristic, the straight-line distance over v0, is consistent): the
//! space-time reference. To a horizon, it returns the trajectory that minimises the estimated
//! arrival: the time at which it can stand still until the horizon (or reach the goal) plus a
//! [`Guide`]'s time to go from where it ends, the receding-horizon planner of the loop. Every
//! state whose safe interval runs to the field's horizon may end the plan there; the guide's
//! `estimate` is the heuristic and its `finish` (never below the estimate) the cost of ending,
//! so A* stays exact for this objective.

use crate::field::Field;
use crate::lattice::{Lattice, Vertex};
use ppide_geometry::DVec2;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How far from the goal the robot is, beyond what the search sees: the receding-horizon
/// planner's guide (from the static route).
pub trait Guide {
    /// A lower bound on the seconds from `x` to the goal, consistent: never more than the time
    /// straight to a point `y` at v0 plus `estimate(y)`.
    fn estimate(&self, x: DVec2) -> f64;
    /// The seconds to the goal from `x` if the plan ends there (at least `estimate(x)`); `None`
    /// where a plan may not end (no route from there).
    fn finish(&self, x: DVec2) -> Option<f64>;
}

/// What the search looks for.
#[derive(Clone, Copy)]
pub enum Target<'g> {
    /// The goal vertex, as early as possible.
    Goal,
    /// The best trajectory until `at` seconds (after the field's origin) by the guide's
    /// estimate of the arrival.
    Horizon {
        /// The horizon, s: a plan ends standing still at a vertex free until the field's
        /// horizon (which should be a move later), waiting there until `at` if it is early.
        at: f64,
        /// The time to go beyond it.
        guide: &'g dyn Guide,
    },
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SearchOutcome {
    /// The vertices passed, with the time the robot leaves the previous one and the time it
    /// arrives (the start's arrival is 0). To a horizon, the robot then waits at the last one
    /// until the horizon (unless it is the goal); the estimated arrival is given.
    Found(Vec<Hop>, f64),
    /// The start is not safe at t = 0.
    StartBlocked,
    /// No state reaches the goal within the horizon.
    Exhausted,
    /// A bound on the work was reached.
    Limit,
}

/// One vertex of the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hop {
    /// The vertex.
    pub vertex: Vertex,
    /// When the robot left the previous vertex (0 for the start).
    pub depart: f64,
    /// When it arrived here.
    pub arrive: f64,
}

/// The spacing of the departure times tried on a join of the start or goal, s.
pub const JOIN_STEP: f64 = 0.02;

/// The most departure times tried on one join into one safe interval.
pub const MAX_JOIN_TRIALS: usize = 500;

/// The bounds on one search.
#[derive(Debug, Clone, Copy)]
pub struct Bounds {
    /// No state later than this, s (to the goal: none that could not reach it by then).
    pub horizon: f64,
    /// The most states expanded.
    pub max_expansions: usize,
    /// The most states created.
    pub max_states: usize,
    /// Nothing whose estimated arrival exceeds this is explored (a plan already in hand, such
    /// as last round's, that the search need only beat); infinity for none.
    pub ceiling: f64,
    /// The heuristic's weight (1 for exact A*; above 1, weighted A*: far fewer expansions, and
    /// a plan whose cost is at most this factor times the optimum's on the time to go).
    pub weight: f64,
}

/// Marks a heap entry that ends the plan (to a horizon) rather than a state to expand.
const END: u32 = 1 << 31;

/// Marks an ending entry whose key is only a lower bound (the guide's estimate): its cost
/// (the guide's `finish`) is computed when it is popped, which most never are.
const LAZY: u32 = 1 << 30;

/// The search's bookkeeping, indexed by state.
#[derive(Default)]
struct Book {
    g: Vec<f64>,
    parent: Vec<u32>,
    depart: Vec<f64>,
    closed: Vec<bool>,
}

impl Book {
    fn grow(&mut self, n: usize) {
        if self.g.len() < n {
            self.g.resize(n, f64::INFINITY);
            self.parent.resize(n, u32::MAX);
            self.depart.resize(n, 0.0);
            self.closed.resize(n, false);
        }
    }
}

/// The heap key: lowest f first, then the latest arrival (nearest the goal), then the state.
type Key = Reverse<(u64, u64, u32)>;

fn key(f: f64, g: f64, state: u32) -> Key {
    // Non-negative floats order like their bit patterns.
    Reverse((f.to_bits(), u64::MAX - g.to_bits(), state))
}

/// The heuristic and the pruning rule of a target.
struct Aim<'g> {
    target: Target<'g>,
    goal: DVec2,
    speed: f64,
    horizon: f64,
    weight: f64,
}

impl<'g> Aim<'g> {
    fn new(target: Target<'g>, lattice: &Lattice, speed: f64, bounds: &Bounds) -> Aim<'g> {
        Aim {
            target,
            goal: lattice.position(lattice.goal()),
            speed,
            horizon: bounds.horizon,
            weight: bounds.weight,
        }
    }

    fn h(&self, x: DVec2) -> f64 {
        match self.target {
            Target::Goal => x.distance(self.goal) / self.speed,
            Target::Horizon { guide, .. } => self.weight * guide.estimate(x),
        }
    }

    /// Whether a state reached at `arrive` with heuristic `h` is past the bound.
    fn beyond(&self, arrive: f64, h: f64) -> bool {
        match self.target {
            Target::Goal => arrive + h > self.horizon,
            Target::Horizon { .. } => arrive > self.horizon,
        }
    }
}

/// Runs the search; also returns the expansions made.
pub fn search(
    field: &mut Field<'_>,
    lattice: &Lattice,
    speed: f64,
    bounds: Bounds,
    target: Target<'_>,
) -> (SearchOutcome, usize) {
    let aim = Aim::new(target, lattice, speed, &bounds);
    // The heuristic of each vertex, computed once (a guide's estimate is not free).
    let mut cache = vec![f64::NAN; lattice.vertices()];
    let mut h = |v: Vertex| {
        let c = &mut cache[v as usize];
        if c.is_nan() {
            *c = aim.h(lattice.position(v));
        }
        *c
    };
    let (s0, spans) = field.safe(lattice.start());
    if spans.first().is_none_or(|s| s.0 > 0.0) {
        return (SearchOutcome::StartBlocked, 0);
    }
    let mut book = Book::default();
    book.grow(field.states());
    book.g[s0 as usize] = 0.0;
    let mut open = BinaryHeap::new();
    open.push(key(h(lattice.start()), 0.0, s0));
    let mut expansions = 0;
    let mut next = Vec::new();
    while let Some(Reverse((f, _, entry))) = open.pop() {
        if entry & END != 0 {
            let s = entry & !(END | LAZY);
            if entry & LAZY != 0 {
                requeue_with_true_cost(field, lattice, &book, &mut open, (s, target), &bounds);
                continue;
            }
            return (
                SearchOutcome::Found(unwind(field, &book, s), f64::from_bits(f)),
                expansions,
            );
        }
        let s = entry;
        if std::mem::replace(&mut book.closed[s as usize], true) {
            continue;
        }
        expansions += 1;
        if expansions > bounds.max_expansions || field.states() > bounds.max_states {
            return (SearchOutcome::Limit, expansions);
        }
        let v = field.owner(s);
        let g = book.g[s as usize];
        if v == lattice.goal() {
            return (SearchOutcome::Found(unwind(field, &book, s), g), expansions);
        }
        if let Target::Horizon { at, .. } = target
            && field.interval(s).1 >= field.horizon()
        {
            // The plan may end here; its cost is at least the estimate.
            let bound = g.max(at) + h(v);
            if bound <= bounds.ceiling {
                open.push(key(bound, g, s | END | LAZY));
            }
            if g >= at {
                continue;
            }
        }
        lattice.neighbours(v, &mut next);
        for &(w, len) in &next {
            let edge = (s, w, len / speed);
            let ceiling = (h(w), bounds.ceiling);
            if lattice.coords(v).is_some() && lattice.coords(w).is_some() {
                expand(field, &mut book, &mut open, edge, ceiling, &aim);
            } else {
                let ends = (lattice.position(v), lattice.position(w));
                join(field, &mut book, &mut open, edge, ends, ceiling, &aim);
            }
        }
    }
    (SearchOutcome::Exhausted, expansions)
}

/// A plan ending at state `s` at the horizon was queued with only a lower bound on its cost:
/// queues it again with its true cost, the guide's rest of the way (if the guide has one and
/// it is within the ceiling).
fn requeue_with_true_cost(
    field: &Field<'_>,
    lattice: &Lattice,
    book: &Book,
    open: &mut BinaryHeap<Key>,
    (s, target): (u32, Target<'_>),
    bounds: &Bounds,
) {
    if let Target::Horizon { at, guide } = target
        && let Some(rest) = guide.finish(lattice.position(field.owner(s)))
    {
        let g = book.g[s as usize];
        let end = g.max(at) + bounds.weight * rest;
        if end <= bounds.ceiling {
            open.push(key(end, g, s | END));
        }
    }
}

/// Pushes every state of `w` reachable from state `s` over an edge taking `tau` seconds.
fn expand(
    field: &mut Field<'_>,
    book: &mut Book,
    open: &mut BinaryHeap<Key>,
    (s, w, tau): (u32, Vertex, f64),
    (hw, ceiling): (f64, f64),
    aim: &Aim<'_>,
) {
    let (t, b) = (book.g[s as usize], field.interval(s).1);
    let half = 0.5 * tau;
    let (first, count) = usable_intervals(field, w, t + tau);
    book.grow(field.states());
    for state in first..first + count as u32 {
        let (a2, b2) = field.interval(state);
        // Leave as early as possible, but not before the robot may cross into w's interval.
        let depart = t.max(a2 - half);
        if depart + half > b {
            // Later intervals start later still: none is reachable while v is safe.
            break;
        }
        let arrive = depart + tau;
        if aim.beyond(arrive, hw) || arrive + hw > ceiling {
            break;
        }
        let i = state as usize;
        if arrive > b2 || book.closed[i] || book.g[i] <= arrive {
            continue;
        }
        book.g[i] = arrive;
        book.parent[i] = s;
        book.depart[i] = depart;
        open.push(key(arrive + hw, arrive, state));
    }
}

/// The first of `w`'s safe-interval states that does not end before `arrival` (earlier ones
/// are of no use), and how many there are from it on.
fn usable_intervals(field: &mut Field<'_>, w: Vertex, arrival: f64) -> (u32, usize) {
    let (first, spans) = field.safe(w);
    let k0 = spans.partition_point(|iv| iv.1 < arrival);
    (first + k0 as u32, spans.len() - k0)
}

/// Pushes every state of `w` reachable from state `s` over a join of the start or goal, from
/// `a` to `b`, taking `tau` seconds: the earliest departure tried that the continuous check
/// clears, for each of w's intervals.
fn join(
    field: &mut Field<'_>,
    book: &mut Book,
    open: &mut BinaryHeap<Key>,
    (s, w, tau): (u32, Vertex, f64),
    (a, b): (DVec2, DVec2),
    (hw, ceiling): (f64, f64),
    aim: &Aim<'_>,
) {
    let (t, end) = (book.g[s as usize], field.interval(s).1);
    let (first, count) = usable_intervals(field, w, t + tau);
    book.grow(field.states());
    for state in first..first + count as u32 {
        let (a2, b2) = field.interval(state);
        let i = state as usize;
        let earliest = t.max(a2 - tau);
        if earliest > end || aim.beyond(earliest + tau, hw) || earliest + tau + hw > ceiling {
            break;
        }
        if book.closed[i] || book.g[i] <= earliest + tau {
            continue;
        }
        // Wait at v (safe until `end`) and arrive within w's interval.
        let last = end.min(b2 - tau);
        let found = (0..MAX_JOIN_TRIALS)
            .map(|k| earliest + k as f64 * JOIN_STEP)
            .take_while(|&d| d <= last)
            .find(|&d| field.edge_clear(a, b, d, d + tau));
        if let Some(depart) = found {
            let arrive = depart + tau;
            if book.g[i] > arrive {
                book.g[i] = arrive;
                book.parent[i] = s;
                book.depart[i] = depart;
                open.push(key(arrive + hw, arrive, state));
            }
        }
    }
}

/// The hops from the start to state `s`.
fn unwind(field: &Field<'_>, book: &Book, mut s: u32) -> Vec<Hop> {
    let mut hops = Vec::new();
    loop {
        let i = s as usize;
        hops.push(Hop {
            vertex: field.owner(s),
            depart: book.depart[i],
            arrive: book.g[i],
        });
        if book.parent[i] == u32::MAX {
            break;
        }
        s = book.parent[i];
    }
    hops.reverse();
    hops
}
