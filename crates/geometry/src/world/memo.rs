//! Remembered answers of one world's queries, for callers that ask the same ones many
//! times (a search's repairs, a prepared visibility graph).

use super::World;
use super::path::PathFacts;
use super::query::LegProfile;
use crate::junction::{Junction, Passage};
use glam::DVec2;
use std::collections::HashMap;

/// Remembered answers of one world's queries (see [`World::path_defect_memo`]), keyed by the
/// exact bits of the points. Start a new one for every world.
#[derive(Default)]
pub struct Memo {
    pub(super) reach: HashMap<[u64; 4], bool, Fx>,
    pub(super) legs: HashMap<[u64; 4], Option<LegProfile>, Fx>,
    pub(super) free: HashMap<[u64; 2], bool, Fx>,
    pub(super) junctions: HashMap<[u64; 2], Junction, Fx>,
}

impl std::fmt::Debug for Memo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Memo({} legs)", self.legs.len())
    }
}

pub(super) fn key1(x: DVec2) -> [u64; 2] {
    [x.x.to_bits(), x.y.to_bits()]
}

pub(super) fn key2(p: DVec2, q: DVec2) -> [u64; 4] {
    [p.x.to_bits(), p.y.to_bits(), q.x.to_bits(), q.y.to_bits()]
}

/// The memo's hasher: Fx (the default SipHash costs more than many of the answers it would
/// cache; these keys are not attacker-chosen within one plan).
type Fx = rustc_hash::FxBuildHasher;

pub(super) struct Memoised<'a>(pub(super) &'a World, pub(super) &'a mut Memo);

impl PathFacts for Memoised<'_> {
    fn point_is_free(&mut self, _: usize, x: DVec2) -> bool {
        let w = self.0;
        *self
            .1
            .free
            .entry(key1(x))
            .or_insert_with(|| w.point_is_free(x))
    }
    fn leg_profile(&mut self, _: usize, p: DVec2, q: DVec2) -> Option<LegProfile> {
        let w = self.0;
        *self
            .1
            .legs
            .entry(key2(p, q))
            .or_insert_with(|| w.leg_profile(p, q))
    }
    fn passage(&mut self, _: usize, x: DVec2, from: Option<DVec2>, to: Option<DVec2>) -> Passage {
        let w = self.0;
        self.1
            .junctions
            .entry(key1(x))
            .or_insert_with(|| w.junction(x))
            .passage(from, to)
    }
}
