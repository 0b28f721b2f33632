//! Free wedges of directions around a point where obstacle boundaries meet.
//!
//! At a point `x` on the boundary of one or more obstacles, the directions a path may take form
//! a circle cut by *rays* (segment walls leaving `x`, polygon edges at `x`, the workspace wall)
//! into *arcs*. An arc inside a polygon's interior (or outside the workspace) is occupied; every
//! other arc is a free wedge. A path may pass through `x` only if it arrives and leaves within
//! one closed free wedge: that is what makes touching obstacles a single barrier, while a lone
//! vertex can still be grazed. Every comparison of directions is exact.
//!
//! A path that turns straight back at `x` is the one exception to keeping its side: pushed off,
//! it is a hairpin on one side of the line it runs along, which is its left on the way in and
//! its right on the way out, or the reverse ([`Passage`]). Only where nothing but that line
//! touches `x` (a lone wall's end) may it instead wind round `x` and keep its side.
//!
//! The public surface is [`Junction`]'s queries, in points (a direction is "toward `p`"),
//! [`Wedge`] (one of its free wedges wider than π), [`Sides`] and [`Passage`]; the directions,
//! contacts and arcs they are computed from stay inside the crate.

use crate::predicates::orient;
use glam::DVec2;
use smallvec::SmallVec;
use std::cmp::Ordering;
use std::ops::{BitAnd, BitAndAssign, BitOr};

/// The sides, left and right of the direction of travel, to which a path through a point (or
/// along a stretch of contact) may be pushed off into free space. Empty: the path cannot pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Sides(u8);

impl Sides {
    /// Neither side: blocked.
    pub const NONE: Sides = Sides(0);
    /// The left side only.
    pub const LEFT: Sides = Sides(1);
    /// The right side only.
    pub const RIGHT: Sides = Sides(2);
    /// Both sides: nothing touches the path here.
    pub const BOTH: Sides = Sides(3);

    /// The sides whose flag is set.
    pub fn new(left: bool, right: bool) -> Sides {
        Sides(u8::from(left) | u8::from(right) << 1)
    }

    /// Neither side.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Whether the left side is free.
    pub fn left(self) -> bool {
        self.0 & 1 != 0
    }

    /// Whether the right side is free.
    pub fn right(self) -> bool {
        self.0 & 2 != 0
    }

    /// Left for right and right for left.
    fn swapped(self) -> Sides {
        Sides::new(self.right(), self.left())
    }
}

impl BitAnd for Sides {
    type Output = Sides;
    /// The sides free in both.
    fn bitand(self, o: Sides) -> Sides {
        Sides(self.0 & o.0)
    }
}

impl BitAndAssign for Sides {
    fn bitand_assign(&mut self, o: Sides) {
        self.0 &= o.0;
    }
}

impl BitOr for Sides {
    type Output = Sides;
    /// The sides free in either.
    fn bitor(self, o: Sides) -> Sides {
        Sides(self.0 | o.0)
    }
}

/// How a path through a junction's centre carries the sides of its run of contact: to which
/// sides it may be pushed off as it leaves, given those it may be pushed off to as it arrives
/// (both relative to its direction of travel). A path that turns keeps its side; one that
/// turns straight back on itself swaps them, unless it may wind round the centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Passage {
    /// The sides a path may keep through the centre.
    keep: Sides,
    /// The sides of arrival from which a path may leave on the other side.
    swap: Sides,
}

impl Passage {
    /// No way through.
    pub(crate) const BLOCKED: Passage = Passage {
        keep: Sides::NONE,
        swap: Sides::NONE,
    };

    /// A passage that keeps the sides `sides`, as every path that does not turn back does.
    pub(crate) fn keeping(sides: Sides) -> Passage {
        Passage {
            keep: sides,
            swap: Sides::NONE,
        }
    }

    /// The sides a path may leave on when it may arrive on any of `arriving`. Empty: the path
    /// cannot pass.
    pub fn carry(self, arriving: Sides) -> Sides {
        (arriving & self.keep) | (arriving & self.swap).swapped()
    }
}

/// A direction seen from a junction's centre `x`, represented so that comparisons stay exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Dir {
    /// From `x` toward this point.
    Toward(DVec2),
    /// From `x` away from this point (the direction of `x - p`).
    Away(DVec2),
    /// An axis direction: exactly one of the two components is ±1, the other 0.
    Axis(i8, i8),
}

fn sign(o: Ordering) -> i8 {
    o as i8
}

impl Dir {
    /// Signs of the direction's x and y components (exact).
    fn signs(self, x: DVec2) -> (i8, i8) {
        match self {
            Dir::Toward(p) => (sign(p.x.total_cmp(&x.x)), sign(p.y.total_cmp(&x.y))),
            Dir::Away(p) => (sign(x.x.total_cmp(&p.x)), sign(x.y.total_cmp(&p.y))),
            Dir::Axis(ax, ay) => (ax, ay),
        }
    }

    /// 0 for angles in [0, π), 1 for [π, 2π).
    fn half(self, x: DVec2) -> u8 {
        let (sx, sy) = self.signs(x);
        if sy > 0 || (sy == 0 && sx > 0) { 0 } else { 1 }
    }
}

/// Sign of the cross product d1 × d2 (exact).
fn cross(x: DVec2, d1: Dir, d2: Dir) -> i8 {
    match (d1, d2) {
        (Dir::Axis(ax, ay), Dir::Axis(bx, by)) => (ax * by - ay * bx).signum(),
        (Dir::Axis(ax, ay), d) => {
            let (sx, sy) = d.signs(x);
            // One of ax, ay is zero, so the sign of ax*dy - ay*dx is the sign of one term.
            (ax * sy - ay * sx).signum()
        }
        (d, Dir::Axis(..)) => -cross(x, d2, d),
        (d1, d2) => {
            let (a, fa) = match d1 {
                Dir::Toward(a) => (a, 1),
                Dir::Away(a) => (a, -1),
                Dir::Axis(..) => unreachable!(),
            };
            let (b, fb) = match d2 {
                Dir::Toward(b) => (b, 1),
                Dir::Away(b) => (b, -1),
                Dir::Axis(..) => unreachable!(),
            };
            sign(orient(x, a, b)) * fa * fb
        }
    }
}

/// Counter-clockwise angular order of directions around `x`, starting at angle 0 (exact).
pub(crate) fn cmp_angle(x: DVec2, d1: Dir, d2: Dir) -> Ordering {
    d1.half(x)
        .cmp(&d2.half(x))
        .then_with(|| match cross(x, d1, d2) {
            1 => Ordering::Less,
            0 => Ordering::Equal,
            _ => Ordering::Greater,
        })
}

/// Whether `a` and `b` point the same way (exact; only meaningful when collinear).
fn same_dir(x: DVec2, a: Dir, b: Dir) -> bool {
    cross(x, a, b) == 0 && a.signs(x) == b.signs(x)
}

/// Order of `a` and `b` by their counter-clockwise angle from `reference`, in [0, 2π) (exact).
fn cmp_from(x: DVec2, reference: Dir, a: Dir, b: Dir) -> Ordering {
    let half = |d: Dir| -> u8 {
        let c = cross(x, reference, d);
        if c > 0 || (c == 0 && same_dir(x, reference, d)) {
            0
        } else {
            1
        }
    };
    half(a).cmp(&half(b)).then_with(|| match cross(x, a, b) {
        1 => Ordering::Less,
        0 => Ordering::Equal,
        _ => Ordering::Greater,
    })
}

/// One obstacle's presence at a junction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Contact {
    /// A wall ray from the centre (a segment leaving it).
    Ray(Dir),
    /// An occupied sector, counter-clockwise from the first ray to the second.
    Sector(Dir, Dir),
}

/// The free wedges around one point, from every obstacle touching it and the workspace wall.
/// Build it with [`crate::World::junction`]; ask it which directions, given as points the path
/// comes from or goes to, a path through its centre may take ([`Junction::admits`],
/// [`Junction::sides`]), and, for shortest paths, in which wide wedges a path may bend
/// ([`Junction::wedges`], [`Junction::tangent`], [`Junction::wedge_sides`]).
#[derive(Debug, Clone)]
pub struct Junction {
    at: DVec2,
    rays: SmallVec<[Dir; 8]>,
    occupied: SmallVec<[bool; 8]>,
    solid: bool,
}

/// One free wedge of a [`Junction`] wider than π, where a shortest path may bend around the
/// junction's centre ([`Junction::wedges`]). Meaningful only with the junction it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Wedge(usize);

/// Where a direction falls among a junction's rays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Ray(usize),
    Arc(usize),
}

impl Junction {
    /// A junction at `at` from the contacts of every obstacle touching it; `solid` when `at` is
    /// strictly inside some obstacle (then no direction is free).
    pub(crate) fn new(at: DVec2, contacts: &[Contact], solid: bool) -> Junction {
        let mut rays: SmallVec<[Dir; 8]> = SmallVec::new();
        for c in contacts {
            match *c {
                Contact::Ray(d) => rays.push(d),
                Contact::Sector(a, b) => {
                    rays.push(a);
                    rays.push(b);
                }
            }
        }
        rays.sort_by(|&a, &b| cmp_angle(at, a, b));
        rays.dedup_by(|a, b| cmp_angle(at, *a, *b) == Ordering::Equal);
        let k = rays.len();
        let mut j = Junction {
            at,
            occupied: smallvec::smallvec![false; k],
            rays,
            solid,
        };
        for c in contacts {
            if let Contact::Sector(a, b) = *c {
                let (Slot::Ray(s), Slot::Ray(e)) = (j.slot(a), j.slot(b)) else {
                    continue;
                };
                let mut i = s;
                while i != e {
                    j.occupied[i] = true;
                    i = (i + 1) % k;
                }
            }
        }
        j
    }

    /// The centre.
    pub fn at(&self) -> DVec2 {
        self.at
    }

    /// Whether no obstacle touches the centre (every direction is free).
    pub fn is_open(&self) -> bool {
        self.rays.is_empty() && !self.solid
    }

    fn slot(&self, d: Dir) -> Slot {
        let k = self.rays.len();
        for (i, &r) in self.rays.iter().enumerate() {
            match cmp_angle(self.at, d, r) {
                Ordering::Equal => return Slot::Ray(i),
                Ordering::Less => return Slot::Arc((i + k - 1) % k),
                Ordering::Greater => {}
            }
        }
        Slot::Arc(k - 1)
    }

    /// The free arcs whose closure holds `d` (at most two), as a bit mask over arc indices
    /// (arcs beyond 63 share bit 63, which can only make two directions look compatible when
    /// they are not if a single point has more than 63 rays).
    fn free_mask(&self, d: Dir) -> u64 {
        if self.solid {
            return 0;
        }
        let k = self.rays.len();
        if k == 0 {
            return u64::MAX;
        }
        let bit = |i: usize| -> u64 {
            if self.occupied[i] {
                0
            } else {
                1u64 << i.min(63)
            }
        };
        match self.slot(d) {
            Slot::Arc(i) => bit(i),
            Slot::Ray(i) => bit(i) | bit((i + k - 1) % k),
        }
    }

    fn arc_free(&self, i: usize) -> bool {
        !self.occupied[i]
    }

    /// The arc just counter-clockwise of `d`.
    fn arc_after(&self, d: Dir) -> usize {
        match self.slot(d) {
            Slot::Ray(i) | Slot::Arc(i) => i,
        }
    }

    /// The arc just clockwise of `d`.
    fn arc_before(&self, d: Dir) -> usize {
        let k = self.rays.len();
        match self.slot(d) {
            Slot::Ray(i) => (i + k - 1) % k,
            Slot::Arc(i) => i,
        }
    }

    /// Whether the open counter-clockwise sector from `a` to `b` (not the same direction) is
    /// free: no ray strictly inside it, and not occupied.
    fn sector_free(&self, a: Dir, b: Dir) -> bool {
        let inside = self
            .rays
            .iter()
            .any(|&r| !same_dir(self.at, a, r) && cmp_from(self.at, a, r, b) == Ordering::Less);
        !inside && self.arc_free(self.arc_after(a))
    }

    /// The sides to which a path through the centre may be pushed off into free space as it
    /// leaves, arriving from the point `from` and leaving toward the point `to` (`None` at the
    /// path's start or end; neither may be the centre itself), whatever side it arrived on.
    /// Empty: the path cannot pass here. A path that turns back on itself may swap sides:
    /// follow a run of contact through the centre with [`Junction::passage`].
    pub fn sides(&self, from: Option<DVec2>, to: Option<DVec2>) -> Sides {
        self.passage(from, to).carry(Sides::BOTH)
    }

    /// How a path through the centre, arriving from the point `from` and leaving toward the
    /// point `to` (as in [`Junction::sides`]), carries the sides of its run of contact.
    pub fn passage(&self, from: Option<DVec2>, to: Option<DVec2>) -> Passage {
        self.passage_dir(from.map(Dir::Toward), to.map(Dir::Toward))
    }

    /// [`Junction::passage`] for directions.
    fn passage_dir(&self, from: Option<Dir>, to: Option<Dir>) -> Passage {
        if self.solid {
            return Passage::BLOCKED;
        }
        if self.rays.is_empty() {
            return Passage::keeping(Sides::BOTH);
        }
        let sides = match (from, to) {
            (None, None) => Sides::BOTH,
            (None, Some(d)) => Sides::new(
                self.arc_free(self.arc_after(d)),
                self.arc_free(self.arc_before(d)),
            ),
            (Some(r), None) => Sides::new(
                self.arc_free(self.arc_before(r)),
                self.arc_free(self.arc_after(r)),
            ),
            (Some(r), Some(d)) if same_dir(self.at, r, d) => return self.turn_back(r),
            (Some(r), Some(d)) => Sides::new(self.sector_free(d, r), self.sector_free(r, d)),
        };
        Passage::keeping(sides)
    }

    /// A path that arrives from direction `r` and leaves back the same way. Pushed off to one
    /// side of the line it runs along, it is a hairpin: that side is its left on the way in
    /// (the arc clockwise of `r`) and its right on the way out, or the reverse, and the arc must
    /// be free. It keeps its side only by winding round the centre, which crosses every ray but
    /// `r`'s own: only where no other ray leaves the centre.
    fn turn_back(&self, r: Dir) -> Passage {
        let swap = Sides::new(
            self.arc_free(self.arc_before(r)),
            self.arc_free(self.arc_after(r)),
        );
        // With no ray but r's own, the one arc is the whole circle but r, on both sides of r.
        let round = self.rays.iter().all(|&x| same_dir(self.at, r, x));
        Passage {
            keep: if round { swap } else { Sides::NONE },
            swap,
        }
    }

    /// The sides of a path bending in wedge `w` that leaves the centre toward `p` (`leaving`),
    /// or arrives at it from `p`: both, unless the leg runs along one of the wedge's bounding
    /// rays, where the wedge fixes the side.
    pub fn wedge_sides(&self, w: Wedge, p: DVec2, leaving: bool) -> Sides {
        let k = self.rays.len();
        match self.slot(Dir::Toward(p)) {
            Slot::Arc(_) => Sides::BOTH,
            Slot::Ray(i) => {
                let before = (i + k - 1) % k;
                let (l, r) = if leaving { (i, before) } else { (before, i) };
                Sides::new(w.0 == l, w.0 == r)
            }
        }
    }

    /// Whether a path may leave the centre toward `p` (or arrive from it): the direction lies
    /// in some closed free wedge.
    pub fn admits(&self, p: DVec2) -> bool {
        self.free_mask(Dir::Toward(p)) != 0
    }

    /// Whether a path may arrive from direction `a` and leave in direction `b` (both seen from
    /// the centre): they must share a closed free wedge.
    #[cfg(test)]
    fn admits_pair(&self, a: Dir, b: Dir) -> bool {
        self.free_mask(a) & self.free_mask(b) != 0
    }

    /// Whether the closed arc `arc` holds `d` and is free.
    fn arc_admits(&self, arc: usize, d: Dir) -> bool {
        self.free_mask(d) & (1u64 << arc.min(63)) != 0
    }

    /// Whether a leg toward `p` (or from it) is tangent to the obstacles at the centre within
    /// wedge `w`: the closed wedge holds both the direction toward `p` and its extension beyond
    /// the centre, as every leg of a shortest path that bends here does.
    pub fn tangent(&self, w: Wedge, p: DVec2) -> bool {
        match self.rays.len() {
            // A lone ray (a segment's end): its one free wedge is the whole circle.
            1 if !self.solid => true,
            // Two rays: the wedge holds every direction but those strictly inside the other arc
            // (narrower than π), and its extension, those strictly inside the opposite arc. Two
            // orientation tests instead of the slot searches below; the same answer.
            2 if !self.solid && !self.occupied[w.0] => {
                let (from, to) = (self.rays[w.0], self.rays[(w.0 + 1) % 2]);
                let d = Dir::Toward(p);
                let (a, b) = (cross(self.at, to, d), cross(self.at, d, from));
                !((a > 0 && b > 0) || (a < 0 && b < 0))
            }
            _ => self.arc_admits(w.0, Dir::Toward(p)) && self.arc_admits(w.0, Dir::Away(p)),
        }
    }

    /// The free wedges wider than π: the only wedges a shortest path can bend in (a bend in a
    /// narrower wedge can always be cut short through free space).
    pub fn wedges(&self) -> impl Iterator<Item = Wedge> + '_ {
        let k = self.rays.len();
        (0..k)
            .filter(move |&i| {
                !self.solid
                    && !self.occupied[i]
                    && (k == 1 || cross(self.at, self.rays[i], self.rays[(i + 1) % k]) < 0)
            })
            .map(Wedge)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn angular_order_is_counter_clockwise_from_east() {
        let x = v(0., 0.);
        let ds = [
            Dir::Toward(v(1., 0.)),
            Dir::Toward(v(1., 1.)),
            Dir::Axis(0, 1),
            Dir::Toward(v(-1., 0.)),
            Dir::Away(v(1., 1.)),
            Dir::Toward(v(0., -3.)),
        ];
        for w in ds.windows(2) {
            assert_eq!(cmp_angle(x, w[0], w[1]), Ordering::Less, "{w:?}");
        }
        assert_eq!(
            cmp_angle(x, Dir::Axis(-1, 0), Dir::Toward(v(-5., 0.))),
            Ordering::Equal
        );
    }

    #[test]
    fn lone_segment_endpoint_can_be_grazed_from_any_side() {
        let x = v(0., 0.);
        let j = Junction::new(x, &[Contact::Ray(Dir::Toward(v(0., 1.)))], false);
        assert!(j.admits_pair(Dir::Toward(v(-1., 1.)), Dir::Toward(v(1., 1.))));
        assert_eq!(j.wedges().count(), 1);
    }

    #[test]
    fn two_walls_meeting_at_a_point_split_it_into_two_wedges() {
        let x = v(0., 0.);
        let j = Junction::new(
            x,
            &[
                Contact::Ray(Dir::Toward(v(0., 1.))),
                Contact::Ray(Dir::Toward(v(0., -1.))),
            ],
            false,
        );
        assert!(!j.admits_pair(Dir::Toward(v(-1., 0.)), Dir::Toward(v(1., 0.))));
        assert!(j.admits_pair(Dir::Toward(v(-1., 1.)), Dir::Toward(v(-1., -1.))));
        // Sliding along the wall belongs to both closed wedges.
        assert!(j.admits_pair(Dir::Toward(v(0., 2.)), Dir::Toward(v(1., 0.))));
    }

    #[test]
    fn polygon_corner_blocks_its_interior_sector() {
        // Unit square corner at the origin, interior toward +x,+y.
        let x = v(0., 0.);
        let j = Junction::new(
            x,
            &[Contact::Sector(
                Dir::Toward(v(1., 0.)),
                Dir::Toward(v(0., 1.)),
            )],
            false,
        );
        assert!(!j.admits(v(1., 1.)));
        assert!(j.admits(v(1., 0.)));
        assert!(j.admits(v(-1., 1.)));
        assert_eq!(j.wedges().count(), 1);
    }

    #[test]
    fn turning_back_swaps_sides_unless_it_can_wind_round() {
        let x = v(0., 0.);
        let east = Dir::Toward(v(1., 0.));
        // A wall's interior: back along it, the side below stays below, which was the left
        // (travelling west) and is now the right.
        let wall = Junction::new(
            x,
            &[Contact::Ray(east), Contact::Ray(Dir::Axis(-1, 0))],
            false,
        );
        let back = wall.passage_dir(Some(east), Some(east));
        assert_eq!(back.carry(Sides::LEFT), Sides::RIGHT);
        assert_eq!(back.carry(Sides::RIGHT), Sides::LEFT);
        // A lone wall's end: round it, either side may become either.
        let end = Junction::new(x, &[Contact::Ray(east)], false);
        let round = end.passage_dir(Some(east), Some(east));
        assert_eq!(round.carry(Sides::LEFT), Sides::BOTH);
        // A polygon's edge, the polygon above: only the outside, the left on the way in.
        let edge = Junction::new(x, &[Contact::Sector(east, Dir::Axis(-1, 0))], false);
        let back = edge.passage_dir(Some(east), Some(east));
        assert_eq!(back.carry(Sides::BOTH), Sides::RIGHT);
        assert_eq!(back.carry(Sides::RIGHT), Sides::NONE);
    }
}
