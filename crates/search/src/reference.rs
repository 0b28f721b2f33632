//! The exact optimum as it was before the performance work of issue #12: the visibility graph
//! over free wedges, every candidate edge of every expanded node tested. Kept, unchanged, so
//! the tests can check that the faster [`crate::Visgraph`] finds paths of the same length; not
//! part of the API.

use crate::OpenEntry;
use ppide_geometry::{DVec2, Junction, Sides, Wedge, World, dis};
use std::collections::BinaryHeap;

struct Node {
    pos: DVec2,
    junction: usize,
    /// The node's wedge; `None` for start and goal, which may leave in any free direction.
    arc: Option<Wedge>,
}

/// The graph's nodes for a world: every (vertex, wide free wedge), deduplicated by position.
fn nodes(world: &World, start: DVec2, goal: DVec2) -> (Vec<Node>, Vec<Junction>) {
    let mut junctions = vec![world.junction(start), world.junction(goal)];
    let mut nodes = vec![
        Node {
            pos: start,
            junction: 0,
            arc: None,
        },
        Node {
            pos: goal,
            junction: 1,
            arc: None,
        },
    ];
    let mut points: Vec<DVec2> = world
        .obstacles()
        .iter()
        .flat_map(|o| o.vertices().iter().copied())
        .filter(|&x| world.workspace().contains(x))
        .collect();
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    for x in points {
        let j = world.junction(x);
        let arcs: Vec<Wedge> = j.wedges().collect();
        if arcs.is_empty() {
            continue;
        }
        let ji = junctions.len();
        junctions.push(j);
        nodes.extend(arcs.into_iter().map(|a| Node {
            pos: x,
            junction: ji,
            arc: Some(a),
        }));
    }
    (nodes, junctions)
}

/// Whether a leg may leave node `n` toward `other` (wedge and tangency at `n` only).
fn leaves(n: &Node, junctions: &[Junction], other: DVec2) -> bool {
    let j = &junctions[n.junction];
    match n.arc {
        None => j.is_open() || j.admits(other),
        Some(a) => j.tangent(a, other),
    }
}

/// The sides a leg may be pushed off to at node `n`, leaving toward (or arriving from) `other`.
fn sides(n: &Node, junctions: &[Junction], other: DVec2, leaving: bool) -> Sides {
    let j = &junctions[n.junction];
    match n.arc {
        Some(a) => j.wedge_sides(a, other, leaving),
        None if leaving => j.sides(None, Some(other)),
        None => j.sides(Some(other), None),
    }
}

/// The shortest collision-free path from `start` to `goal`, or `None` when there is none.
/// Both points must already be free (see [`World::point_is_free`]).
pub fn shortest_path(world: &World, start: DVec2, goal: DVec2) -> Option<Vec<DVec2>> {
    if start == goal {
        return Some(vec![start]);
    }
    if world.reach(start, goal) {
        return Some(vec![start, goal]);
    }
    let (nodes, junctions) = nodes(world, start, goal);
    let n = nodes.len();
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    g[0] = 0.0;
    open.push(OpenEntry {
        f: dis(start, goal),
        node: 0,
        extra: (),
    });
    while let Some(OpenEntry { node: u, .. }) = open.pop() {
        if closed[u] {
            continue;
        }
        if u == 1 {
            let mut path = vec![goal];
            let mut k = 1;
            while k != 0 {
                k = parent[k];
                path.push(nodes[k].pos);
            }
            path.reverse();
            return Some(path);
        }
        closed[u] = true;
        let pu = nodes[u].pos;
        for v in 1..n {
            if closed[v] || nodes[v].pos == pu {
                continue;
            }
            let pv = nodes[v].pos;
            let cand = g[u] + dis(pu, pv);
            if cand >= g[v] {
                continue;
            }
            if !leaves(&nodes[u], &junctions, pv) || !leaves(&nodes[v], &junctions, pu) {
                continue;
            }
            let Some(profile) = world.leg_profile(pu, pv) else {
                continue;
            };
            if !profile.admits(
                sides(&nodes[u], &junctions, pv, true),
                sides(&nodes[v], &junctions, pu, false),
            ) {
                continue;
            }
            g[v] = cand;
            parent[v] = u;
            open.push(OpenEntry {
                f: cand + dis(pv, goal),
                node: v,
                extra: (),
            });
        }
    }
    None
}
