//! The paper's static search (Algorithm 1): left and right candidate paths around the obstacles
//! that cut pq, the shorter wins. docs/algorithm-1.md maps every step to this file and lists
//! the readings chosen where the paper is ambiguous.

use crate::smooth::shortcut_memo;
use crate::visgraph::shortest_path;
use crate::{Plan, PlanError, Planner, check_endpoints, verified};
use ppide_geometry::{DVec2, Defect, Memo, Obstacle, Polygon, World, orient, path_length};
use std::cmp::Ordering;

/// How deep a blocked leg may be re-planned by the same search before giving up on it.
pub const MAX_REPAIR_DEPTH: u32 = 3;
/// How many Algorithm 1 runs one plan may spend on repairs, so a pathological scene cannot
/// make the search explode; past it the planner falls back to the optimum.
pub const MAX_SEARCH_CALLS: u32 = 256;

/// The paper's search, made safe: every leg is checked with reach and repaired, and if that
/// fails while a path exists the exact optimum is returned with `fallback = true`.
#[derive(Debug, Clone, Copy, Default)]
pub struct PaperSearch {
    /// Run the shortcut pass (drop a vertex whenever its neighbours reach each other).
    pub smooth: bool,
}

impl Planner for PaperSearch {
    fn name(&self) -> &'static str {
        if self.smooth { "paper+smooth" } else { "paper" }
    }

    fn plan(&self, world: &World, start: DVec2, goal: DVec2) -> Result<Plan, PlanError> {
        check_endpoints(world, start, goal)?;
        let mut ctx = Ctx {
            world,
            calls: 0,
            repairs: 0,
            memo: Memo::default(),
        };
        let (mut path, fallback) = match ctx.search(start, goal, 0) {
            Some(path) => (path, false),
            None => (
                shortest_path(world, start, goal).ok_or(PlanError::NoPath)?,
                true,
            ),
        };
        if self.smooth {
            path = shortcut_memo(world, path, &mut ctx.memo);
        }
        let plan = Plan {
            path,
            repairs: ctx.repairs,
            fallback,
            self_check_failed: false,
        };
        // Repair leaves no defect and the shortcut pass keeps validity, so this check should
        // never fail; if it does, the optimum is the honest answer, flagged as a failed
        // self-check (not as a fallback, which is a legitimate give-up).
        verified(world, start, goal, plan).or_else(|_| {
            let path = shortest_path(world, start, goal).ok_or(PlanError::NoPath)?;
            verified(
                world,
                start,
                goal,
                Plan {
                    path,
                    repairs: ctx.repairs,
                    fallback: false,
                    self_check_failed: true,
                },
            )
        })
    }
}

struct Ctx<'a> {
    world: &'a World,
    calls: u32,
    repairs: u32,
    /// Answers of `reach` and of the path checks, remembered for this plan: the repair loop
    /// re-checks whole paths of which it changed one piece, and sub-searches ask the same
    /// `reach` questions again (measured in docs/performance.md).
    memo: Memo,
}

/// One of the two candidate paths under construction: path1 (left) or path2 (right).
struct Side {
    path: Vec<DVec2>,
    /// The paper's p1 / p2: where the next piece starts.
    cur: DVec2,
    /// This side already reached q (steps 23 and 33).
    done: bool,
    /// +1 for the left side of pq, -1 for the right.
    sign: f64,
}

impl Side {
    /// A side starting at p: `sign` +1 for the left of pq, -1 for the right.
    fn new(p: DVec2, sign: f64) -> Side {
        Side {
            path: vec![p],
            cur: p,
            done: false,
            sign,
        }
    }

    /// Steps 6-19 on this side: past a segment that cuts pq at `h`, to its end `target` on
    /// this side (through `h` when the end is not reachable directly).
    fn past_segment(&mut self, w: &World, memo: &mut Memo, h: DVec2, target: DVec2) {
        if !w.reach_memo(self.cur, target, memo) {
            self.push(h);
        }
        self.push(target);
    }

    /// Steps 20-42 on this side: around a polygon that pq first meets at `h` on edge
    /// `entry_edge`, along its boundary to its vertex farthest out on this side; or straight
    /// to q when q is already reachable.
    fn around_polygon(
        &mut self,
        w: &World,
        memo: &mut Memo,
        poly: &Polygon,
        (p, q): (DVec2, DVec2),
        (h, entry_edge): (DVec2, usize),
    ) {
        if w.reach_memo(self.cur, q, memo) {
            self.push(q);
            self.done = true;
            return;
        }
        let vs = poly.vertices();
        let mut on_side: Vec<usize> = (0..vs.len())
            .filter(|&k| {
                let o = orient(p, q, vs[k]);
                if self.sign > 0.0 {
                    o == Ordering::Greater
                } else {
                    o == Ordering::Less
                }
            })
            .collect();
        // Extreme vertex first (the paper's sort by ordinate, for any pq).
        on_side.sort_by(|&x, &y| {
            (lateral(p, q, vs[y]) * self.sign)
                .total_cmp(&(lateral(p, q, vs[x]) * self.sign))
                .then(x.cmp(&y))
        });
        let Some(&extreme) = on_side.first() else {
            self.push(h);
            return;
        };
        let from = on_side
            .iter()
            .copied()
            .find(|&k| w.reach_memo(self.cur, vs[k], memo))
            .map_or(From::OnEdge(entry_edge, h), From::Vertex);
        match from {
            From::Vertex(k) => self.push(vs[k]),
            From::OnEdge(_, h) => self.push(h),
        }
        for x in walk(poly, from, extreme, p, q, self.sign) {
            self.push(x);
        }
    }

    fn push(&mut self, x: DVec2) {
        if self.path.last() != Some(&x) {
            self.path.push(x);
        }
        self.cur = x;
    }
}

/// The signed distance-like measure of `v` from line pq (positive on the left). Used only to
/// order vertices, never to decide reachability.
fn lateral(p: DVec2, q: DVec2, v: DVec2) -> f64 {
    (q - p).perp_dot(v - p)
}

/// Parameter along pq (0 at p, 1 at q) of the point x on line pq.
fn along(p: DVec2, q: DVec2, x: DVec2) -> f64 {
    let d = q - p;
    (x - p).dot(d) / d.length_squared()
}

/// The first point where pq meets the obstacle's boundary, with its parameter and edge.
fn first_contact(o: &Obstacle, p: DVec2, q: DVec2) -> Option<(f64, DVec2, usize)> {
    let d = q - p;
    let mut best: Option<(f64, DVec2, usize)> = None;
    for (k, (a, b)) in o.edges().enumerate() {
        let e = b - a;
        let denom = d.perp_dot(e);
        let mut consider = |t: f64, x: DVec2| {
            if (0.0..=1.0).contains(&t) && best.is_none_or(|(bt, _, _)| t < bt) {
                best = Some((t, x, k));
            }
        };
        if denom != 0.0 {
            let t = (a - p).perp_dot(e) / denom;
            let s = (a - p).perp_dot(d) / denom;
            if (0.0..=1.0).contains(&s) {
                consider(t, p + d * t);
            }
        } else if orient(p, q, a) == Ordering::Equal {
            // Collinear edge: its endpoints on pq, or p itself when p lies on it.
            for x in [a, b] {
                consider(along(p, q, x), x);
            }
            if ppide_geometry::on_segment(a, b, p) {
                consider(0.0, p);
            }
        }
    }
    best
}

/// Step 5: the obstacles that cut pq, in order along pq: (parameter of the first contact,
/// obstacle, contact point, edge).
fn cut_obstacles(w: &World, p: DVec2, q: DVec2) -> Vec<(f64, usize, DVec2, usize)> {
    let seg_box = ppide_geometry::Aabb::of_segment(p, q);
    let mut cut: Vec<(f64, usize, DVec2, usize)> = (0..w.obstacles().len())
        .filter(|&i| w.aabb(i).overlaps(&seg_box) && w.blocks(i, p, q))
        .filter_map(|i| first_contact(&w.obstacles()[i], p, q).map(|(t, h, e)| (t, i, h, e)))
        .collect();
    cut.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    cut
}

/// Where a walk along a polygon's boundary starts: a vertex, or the entry point h on an edge.
#[derive(Clone, Copy)]
enum From {
    Vertex(usize),
    OnEdge(usize, DVec2),
}

/// The boundary walk from `from` to vertex `to`, excluding the start and including `to`, in the
/// direction around the polygon that stays on the side `sign` of pq (fewest vertices on the
/// wrong side, then shortest).
fn walk(poly: &Polygon, from: From, to: usize, p: DVec2, q: DVec2, sign: f64) -> Vec<DVec2> {
    let vs = poly.vertices();
    let n = vs.len();
    let (fwd_first, bwd_first, origin) = match from {
        From::Vertex(s) if s == to => return vec![vs[to]],
        From::Vertex(s) => ((s + 1) % n, (s + n - 1) % n, vs[s]),
        From::OnEdge(e, h) => ((e + 1) % n, e, h),
    };
    let run = |first: usize, step: usize| -> Vec<usize> {
        let mut ids = vec![first];
        let mut i = first;
        while i != to && ids.len() <= n {
            i = (i + step) % n;
            ids.push(i);
        }
        ids
    };
    let score = |ids: &[usize]| -> (usize, f64) {
        let wrong = ids
            .iter()
            .filter(|&&i| lateral(p, q, vs[i]) * sign < 0.0)
            .count();
        let mut len = 0.0;
        let mut prev = origin;
        for &i in ids {
            len += prev.distance(vs[i]);
            prev = vs[i];
        }
        (wrong, len)
    };
    let f = run(fwd_first, 1);
    let b = run(bwd_first, n - 1);
    let (sf, sb) = (score(&f), score(&b));
    let pick = if sf.0 < sb.0 || (sf.0 == sb.0 && sf.1 <= sb.1) {
        f
    } else {
        b
    };
    pick.into_iter().map(|i| vs[i]).collect()
}

impl Ctx<'_> {
    /// Algorithm 1 from p to q, then repair; `None` when no valid path was found in budget.
    fn search(&mut self, p: DVec2, q: DVec2, depth: u32) -> Option<Vec<DVec2>> {
        self.calls += 1;
        if self.calls > MAX_SEARCH_CALLS {
            return None;
        }
        let (path1, path2) = self.algorithm1(p, q);
        let mut best: Option<Vec<DVec2>> = None;
        for cand in [path1, path2] {
            if let Some(ok) = self.repair(cand, depth)
                && best
                    .as_ref()
                    .is_none_or(|b| path_length(&ok) < path_length(b))
            {
                best = Some(ok);
            }
        }
        best
    }

    /// Steps 1-48: builds path1 (left) and path2 (right), unchecked.
    fn algorithm1(&mut self, p: DVec2, q: DVec2) -> (Vec<DVec2>, Vec<DVec2>) {
        let w = self.world;
        let memo = &mut self.memo;
        // Steps 2-4.
        if w.reach_memo(p, q, memo) {
            return (vec![p, q], vec![p, q]);
        }
        let mut sides = [Side::new(p, 1.0), Side::new(p, -1.0)];
        for (_, i, h, entry_edge) in cut_obstacles(w, p, q) {
            match &w.obstacles()[i] {
                // Steps 6-19.
                Obstacle::Segment(s) => {
                    let [a, b] = *s.ends();
                    let (left, right) = if lateral(p, q, a) >= lateral(p, q, b) {
                        (a, b)
                    } else {
                        (b, a)
                    };
                    for (side, target) in sides.iter_mut().zip([left, right]) {
                        if !side.done {
                            side.past_segment(w, memo, h, target);
                        }
                    }
                }
                // Steps 20-42.
                Obstacle::Polygon(poly) => {
                    for side in sides.iter_mut() {
                        if !side.done {
                            side.around_polygon(w, memo, poly, (p, q), (h, entry_edge));
                        }
                    }
                }
            }
        }
        // Step 46.
        for side in sides.iter_mut() {
            if !side.done {
                side.push(q);
            }
        }
        let [s1, s2] = sides;
        (s1.path, s2.path)
    }

    /// Checks every vertex, leg and turn; re-plans what is blocked with the same search.
    fn repair(&mut self, mut path: Vec<DVec2>, depth: u32) -> Option<Vec<DVec2>> {
        path.dedup();
        for _ in 0..64 {
            let (lo, hi) = match self.world.path_defect_memo(&path, &mut self.memo) {
                None => return Some(path),
                Some(Defect::Leg(i)) => (i, i + 1),
                Some(Defect::Turn(i)) | Some(Defect::Vertex(i)) => {
                    if i == 0 || i + 1 >= path.len() {
                        return None;
                    }
                    (i - 1, i + 1)
                }
            };
            if depth >= MAX_REPAIR_DEPTH {
                return None;
            }
            let sub = self.search(path[lo], path[hi], depth + 1)?;
            path.splice(lo..=hi, sub);
            path.dedup();
            self.repairs += 1;
        }
        None
    }
}
