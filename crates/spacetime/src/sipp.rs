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
//! goal none. The search returns the earliest arrival at the goal on the lattice (the
//! heuristic, the straight-line distance over v0, is consistent).

use crate::field::Field;
use crate::lattice::{Lattice, Vertex};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Outcome {
    /// The vertices passed, with the time the robot leaves the previous one and the time it
    /// arrives (the start's arrival is 0).
    Found(Vec<Hop>),
    /// The start is not safe at t = 0.
    StartBlocked,
    /// No state reaches the goal within the horizon.
    Exhausted,
    /// A bound on the work was reached.
    Limit,
}

/// One vertex of the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Hop {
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
pub(crate) struct Bounds {
    pub horizon: f64,
    pub max_expansions: usize,
    pub max_states: usize,
}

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

/// Runs the search; also returns the expansions made.
pub(crate) fn search(
    field: &mut Field<'_>,
    lattice: &Lattice,
    speed: f64,
    bounds: Bounds,
) -> (Outcome, usize) {
    let goal = lattice.position(lattice.goal());
    let h = |v: Vertex| lattice.position(v).distance(goal) / speed;
    let (s0, spans) = field.safe(lattice.start());
    if spans.first().is_none_or(|s| s.0 > 0.0) {
        return (Outcome::StartBlocked, 0);
    }
    let mut book = Book::default();
    book.grow(field.states());
    book.g[s0 as usize] = 0.0;
    let mut open = BinaryHeap::new();
    open.push(key(h(lattice.start()), 0.0, s0));
    let mut expansions = 0;
    let mut next = Vec::new();
    while let Some(Reverse((_, _, s))) = open.pop() {
        if std::mem::replace(&mut book.closed[s as usize], true) {
            continue;
        }
        expansions += 1;
        if expansions > bounds.max_expansions || field.states() > bounds.max_states {
            return (Outcome::Limit, expansions);
        }
        let v = field.owner(s);
        if v == lattice.goal() {
            return (Outcome::Found(unwind(field, &book, s)), expansions);
        }
        lattice.neighbours(v, &mut next);
        for &(w, len) in &next {
            let edge = (s, w, len / speed);
            if lattice.coords(v).is_some() && lattice.coords(w).is_some() {
                expand(field, &mut book, &mut open, edge, h(w), bounds.horizon);
            } else {
                let ends = (lattice.position(v), lattice.position(w));
                join(
                    field,
                    &mut book,
                    &mut open,
                    edge,
                    ends,
                    (h(w), bounds.horizon),
                );
            }
        }
    }
    (Outcome::Exhausted, expansions)
}

/// Pushes every state of `w` reachable from state `s` over an edge taking `tau` seconds.
fn expand(
    field: &mut Field<'_>,
    book: &mut Book,
    open: &mut BinaryHeap<Key>,
    (s, w, tau): (u32, Vertex, f64),
    hw: f64,
    horizon: f64,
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
        if arrive + hw > horizon {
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
    (a, b): (ppide_geometry::DVec2, ppide_geometry::DVec2),
    (hw, horizon): (f64, f64),
) {
    let (t, end) = (book.g[s as usize], field.interval(s).1);
    let (first, count) = usable_intervals(field, w, t + tau);
    book.grow(field.states());
    for state in first..first + count as u32 {
        let (a2, b2) = field.interval(state);
        let i = state as usize;
        let earliest = t.max(a2 - tau);
        if earliest > end || earliest + tau + hw > horizon {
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
