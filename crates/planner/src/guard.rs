//! The guarded mode's guarantee: the round's committed motion stays out of every obstacle's
//! reachable set under the scenario's declared speed bound, and ends where a contingency stays
//! out of them for the next rounds.
//!
//! An obstacle sensed at time t with its shape S and a bound g on the speed of its points (the
//! declared speed, plus the spin bound times its reach when one is declared) can be anywhere
//! within g·(τ − t) of S at time τ: its reachable set is S grown by that distance. The robot's
//! centre must keep its radius (plus the floor every check demands, plus the sensor's noise
//! allowance) beyond it. The reachable sets only grow with τ, and the next round's sets, from
//! a later sensing, lie inside this round's: a contingency found now stays a way out next round,
//! so the next round always has a committed motion while the contingency lasts. What the check
//! cannot see: an obstacle that is not sensed (not yet present), and an obstacle that breaks
//! its bound (the judge counts those, `bound_violations`).

use crate::NEED_FLOOR;
use crate::choose::Needs;
use ppide_geometry::{DVec2, Obstacle, Workspace, distance_point_segment};
use ppide_motion::{Motion, MovingObstacle, Pose, Trajectory};
use ppide_sim::{Mission, ReachableSet, TimedPath};
use ppide_sipp::Need;

/// Slices per round of the reachable-set check: within a slice the set is taken at its
/// largest (the slice's end), so the check is conservative by the bound's speed times a round
/// over this (0.19 m at Table 3's 1.5 m/s and 1 s rounds).
pub const GUARD_SLICES: usize = 8;

/// Standard deviations of the sensor's noise the reachable sets are grown by: a sensed
/// position is off by more than 4σ with probability e⁻⁸ ≈ 3·10⁻⁴ (the noise is Gaussian per
/// coordinate, so the radial error is Rayleigh).
pub const GUARD_NOISE_SIGMAS: f64 = 4.0;

/// The default number of rounds after the committed one through which a contingency must stay
/// out of the reachable sets.
pub const DEFAULT_CONTINGENCY_ROUNDS: usize = 1;

/// Headings of the straight contingencies tried from a committed motion's end.
const HEADINGS: usize = 32;

/// The largest gap, m, between the rotated copies of a robot's move that the rotation sweep
/// of a turning obstacle's set is checked on (the distance found is lowered by half of it, so
/// the check stays conservative).
pub const SWEEP_STEP: f64 = 0.05;

/// The most rotated copies one sweep check takes; past it (a far move about a fast turn) the
/// set is grown by the fastest point's speed instead, which contains the sweep.
pub const MAX_SWEEP_COPIES: usize = 64;

/// One obstacle's reachable set: its sensed shape, turned about its reference point by up to
/// `spin`·τ either way and grown by `speed`·τ, τ after the sensing.
struct Reachable {
    /// The obstacle's index in the mission.
    index: usize,
    shape: Obstacle,
    centre: DVec2,
    reach: f64,
    /// How fast the set grows by translation (every point's bound when no spin is declared).
    speed: f64,
    /// The turn-rate bound, rad/s (0: it does not turn, or the speed bound covers it).
    spin: f64,
}

impl Reachable {
    /// The fastest any point of the set moves, m/s.
    fn point_speed(&self) -> f64 {
        self.speed + self.spin * self.reach
    }

    /// Whether the move p→q keeps `need` plus the translation's growth over `lead` seconds
    /// from the set's shape turned by up to `spin`·`lead` either way.
    fn clear_of(&self, p: DVec2, q: DVec2, lead: f64, base: f64) -> bool {
        let need = base + self.speed * lead;
        if distance_point_segment(self.centre, p, q) - self.reach >= need {
            return true;
        }
        let theta = self.spin * lead;
        if theta == 0.0 {
            return self.shape.distance_to_segment(p, q) >= need;
        }
        // The shape turned by φ is as far from the move as the move turned by −φ is from the
        // shape: check the move's copies turned over [−θ, θ].
        let rho = p.distance(self.centre).max(q.distance(self.centre));
        let copies = ((rho * 2.0 * theta / SWEEP_STEP).ceil() as usize + 1).max(2);
        if copies > MAX_SWEEP_COPIES {
            let grown = base + self.point_speed() * lead;
            return self.shape.distance_to_segment(p, q) >= grown;
        }
        let step = 2.0 * theta / (copies - 1) as f64;
        let slack = rho * step / 2.0;
        (0..copies).all(|k| {
            let r = DVec2::from_angle(-theta + k as f64 * step);
            let turn = |x: DVec2| self.centre + r.rotate(x - self.centre);
            self.shape.distance_to_segment(turn(p), turn(q)) - slack >= need
        })
    }
}

/// One round's reachable sets.
pub struct Guard {
    /// Per sensed obstacle with a bound, its reachable set.
    sets: Vec<Reachable>,
    /// The clearance kept from a set beyond its growth, m.
    base: f64,
    /// When the obstacles were sensed, s.
    t: f64,
    round: f64,
    /// Until when a contingency must stay clear, s.
    until: f64,
    speed: f64,
    workspace: Workspace,
}

impl Guard {
    /// The reachable sets of the obstacles sensed at `t`, under the mission's declared bound;
    /// `None` when it declares none. `noise` is the sensor's standard deviation, m.
    pub fn new(
        mission: &Mission,
        sensed: &[Option<Pose>],
        t: f64,
        noise: f64,
        contingency_rounds: usize,
    ) -> Option<Guard> {
        if mission.bounds.iter().all(Option::is_none) {
            return None;
        }
        // An obstacle with no declared bound could be anywhere by the round's end: only the
        // ones with one are guarded against (a scenario declares all or none).
        let sets = mission
            .outlines
            .iter()
            .zip(sensed)
            .zip(&mission.bounds)
            .enumerate()
            .filter_map(|(index, ((o, s), b))| {
                let (pose, bound) = ((*s)?, (*b)?);
                let (speed, spin) = match (o.is_mapped(), bound.spin) {
                    (true, _) => (0.0, 0.0),
                    (false, Some(w)) => (bound.speed, w),
                    (false, None) => (bound.speed, 0.0),
                };
                Some(Reachable {
                    index,
                    shape: o.at_pose(pose),
                    centre: pose.position,
                    reach: o.reach(),
                    speed,
                    spin,
                })
            })
            .collect();
        Some(Guard {
            sets,
            base: mission.radius + NEED_FLOOR + GUARD_NOISE_SIGMAS * noise,
            t,
            round: mission.round,
            until: t + (1 + contingency_rounds) as f64 * mission.round,
            speed: mission.speed,
            workspace: mission.workspace,
        })
    }

    /// The reachable sets at the round's end, for the trace: those of the obstacles that may
    /// move (a mapped one's is its shape, drawn already).
    pub fn drawn(&self) -> Vec<ReachableSet> {
        self.sets
            .iter()
            .filter(|s| s.speed > 0.0 || s.spin > 0.0)
            .map(|s| ReachableSet {
                obstacle: s.index,
                shape: s.shape.clone(),
                centre: s.centre,
                grow: s.speed * self.round,
                turn: s.spin * self.round,
            })
            .collect()
    }

    /// Whether `m` keeps out of every reachable set over its whole span.
    pub fn clear(&self, m: &TimedPath) -> bool {
        let slice = self.round / GUARD_SLICES as f64;
        m.pieces().all(|(a, b, t0, t1)| {
            let at = |t: f64| {
                if t1 > t0 {
                    a.lerp(b, ((t - t0) / (t1 - t0)).clamp(0.0, 1.0))
                } else {
                    a
                }
            };
            let mut s = t0;
            loop {
                // Slices on a grid from the sensing time, so each has one growth.
                let k = ((s - self.t) / slice).floor() + 1.0;
                let e = (self.t + k * slice).max(s + slice * 1e-9).min(t1);
                if !self.piece_clear(at(s), at(e), e) {
                    return false;
                }
                if e >= t1 {
                    return true;
                }
                s = e;
            }
        })
    }

    /// Whether the straight move p→q, ending at `by`, keeps out of every set at its size then.
    fn piece_clear(&self, p: DVec2, q: DVec2, by: f64) -> bool {
        let lead = (by - self.t).max(0.0);
        self.sets.iter().all(|s| s.clear_of(p, q, lead, self.base))
    }

    /// The committed motion `first` (this round's) admitted: it keeps out of the sets and a
    /// contingency from its end does until the guard's horizon, `then` first if given (the
    /// rest of the plan it was cut from), else standing still or a straight move. Returns the
    /// contingency.
    pub fn admit(&self, first: &TimedPath, then: Option<&TimedPath>) -> Option<TimedPath> {
        if !self.clear(first) {
            return None;
        }
        let (t1, p1) = first.end();
        if t1 >= self.until {
            return Some(TimedPath::wait(p1, t1, t1));
        }
        let own = then
            .filter(|m| m.start() == (t1, p1))
            .map(|m| m.between(t1, self.until).hold_until(self.until));
        own.into_iter()
            .chain(self.straight(p1, (t1, self.until), &[1.0, 0.75, 0.5, 0.25]))
            .find(|c| c.inside(&self.workspace) && self.clear(c))
    }

    /// Standing still at `p` from `t0` to `t1`, then straight moves over that time at each of
    /// `shares` of the top speed in [`HEADINGS`] headings, each stopping at the workspace's edge.
    fn straight(
        &self,
        p: DVec2,
        (t0, t1): (f64, f64),
        shares: &'static [f64],
    ) -> impl Iterator<Item = TimedPath> + '_ {
        let secs = t1 - t0;
        let moves = (0..HEADINGS).flat_map(move |k| {
            let d = DVec2::from_angle(k as f64 * std::f64::consts::TAU / HEADINGS as f64);
            let room = crate::candidates::room(&self.workspace, p, d);
            shares.iter().map(move |&f| {
                let to = p + d * (self.speed * f * secs).min(room);
                TimedPath::along(&[p, to], self.speed * f, t0, t1)
            })
        });
        std::iter::once(TimedPath::wait(p, t0, t1)).chain(moves)
    }

    /// The reachable sets the robot at `pos` could meet this round, as obstacles present only
    /// during the round with a need that grows as the set does (the space-time search's terms:
    /// its plan then keeps out of them by construction). The need is relative to the sensing
    /// time.
    pub fn sets_near(&self, pos: DVec2) -> Vec<(MovingObstacle, Need)> {
        let end = self.t + self.round;
        let within = self.speed * self.round;
        self.sets
            .iter()
            .filter(|s| {
                let grown = self.base + s.point_speed() * self.round;
                s.shape.distance_to_segment(pos, pos) < within + grown
            })
            .filter_map(|s| {
                // The search takes the set grown by its fastest point: larger than the sweep,
                // so its plans are admitted more often than not.
                let grown = self.base + s.point_speed() * self.round;
                let knots = [(0.0, self.base), (self.round, grown)];
                let still = MovingObstacle::new(s.shape.clone(), Motion::new(Trajectory::Static));
                Some((still.present_only(self.t, end), Need::through(&knots)?))
            })
            .collect()
    }

    /// The prediction sets beyond what physics allows, replaced by the reachable sets: at each
    /// lead of a non-turning obstacle whose predicted region (its shape at the predicted pose
    /// grown by the lead's need) holds the reachable one at the lead's end, the prediction
    /// becomes the sensed pose with the reachable set's need. A round that ends on a replaced
    /// lead starts where the lead before it ends, so its need also covers that distance: the
    /// obstacle stays inside the region throughout the round while it keeps its bound.
    /// `sensed` is every obstacle's sensed pose, `ahead` its predicted poses by lead.
    pub fn clip(&self, sensed: &[Pose], ahead: &mut [Option<Vec<Pose>>], needs: &mut Needs) {
        for s in self.sets.iter().filter(|s| s.spin == 0.0) {
            let (Some(Some(poses)), Some(by_lead)) =
                (ahead.get_mut(s.index), needs.by_lead.get_mut(s.index))
            else {
                continue;
            };
            let at = sensed[s.index];
            let mut before = at.position;
            for (k, (pose, need)) in poses.iter_mut().zip(by_lead.iter_mut()).enumerate() {
                let reachable = self.base + s.speed * (k + 1) as f64 * self.round;
                let replaced = reachable + before.distance(at.position);
                let holds = pose.heading == at.heading
                    && replaced + pose.position.distance(at.position) <= *need;
                if holds {
                    *pose = at;
                    *need = replaced;
                }
                before = pose.position;
            }
        }
    }

    /// This round's alternatives to commit to when the plan's first round is not admitted:
    /// standing still and the straight moves from `pos` over the round, at full and half speed.
    pub fn moves_from(&self, pos: DVec2) -> Vec<TimedPath> {
        let round = (self.t, self.t + self.round);
        self.straight(pos, round, &[1.0, 0.5]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ppide_geometry::Polygon;
    use ppide_motion::SpeedBound;
    use ppide_sim::Outline;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn mission_with_a_box(bound: Option<SpeedBound>) -> Mission {
        let square = Polygon::new(vec![v(9., 9.), v(11., 9.), v(11., 11.), v(9., 11.)]).unwrap();
        let o = MovingObstacle::new(
            Obstacle::Polygon(square),
            Motion::new(Trajectory::Linear {
                velocity: v(1., 0.),
            }),
        );
        Mission {
            workspace: Workspace::new(v(0., 0.), v(40., 40.)).unwrap(),
            start: v(1., 10.),
            goal: v(39., 10.),
            speed: 3.0,
            radius: 0.5,
            round: 1.0,
            time_limit: 100.0,
            outlines: vec![Outline::of(&o, false)],
            bounds: vec![bound],
        }
    }

    const AT: Pose = Pose {
        position: DVec2::new(10., 10.),
        heading: 0.0,
    };

    #[test]
    fn without_a_declared_bound_there_is_no_guard() {
        let m = mission_with_a_box(None);
        assert!(Guard::new(&m, &[Some(AT)], 0.0, 0.0, 1).is_none());
    }

    #[test]
    fn a_motion_is_refused_where_the_obstacle_could_be_by_then() {
        // The box's side is at x = 9; at 1.5 m/s it can reach x = 7.5 within the round, so a
        // robot of radius 0.5 must end left of 6.99 (and never be inside the set on the way).
        let bound = SpeedBound {
            speed: 1.5,
            spin: None,
        };
        let m = mission_with_a_box(Some(bound));
        let g = Guard::new(&m, &[Some(AT)], 0.0, 0.0, 1).unwrap();
        let up_to = |x: f64| TimedPath::along(&[v(4., 10.), v(x, 10.)], 3.0, 0.0, 1.0);
        assert!(g.clear(&up_to(6.9)));
        assert!(!g.clear(&up_to(7.0)));
        // Standing 1.8 m from the box is fine for half a round (it needs 0.51 + 0.75 m) and not
        // for the whole one (0.51 + 1.5 m).
        assert!(g.clear(&TimedPath::wait(v(7.2, 10.), 0.0, 0.5)));
        assert!(!g.clear(&TimedPath::wait(v(7.2, 10.), 0.0, 1.0)));
    }

    #[test]
    fn a_turning_obstacle_is_swept_by_its_rotation_not_grown_by_its_fastest_point() {
        // The box (reach 1.414 m) may turn at 1 rad/s and not move: within a round a corner
        // turns onto the x axis at x = 11.414, so a robot of radius 0.5 at x = 12 is clear
        // and one at 11.8 is not (grown by the corners' speed instead, the set would reach
        // x = 12.414 and refuse both).
        let bound = SpeedBound {
            speed: 0.0,
            spin: Some(1.0),
        };
        let m = mission_with_a_box(Some(bound));
        let g = Guard::new(&m, &[Some(AT)], 0.0, 0.0, 1).unwrap();
        let wait_at = |x: f64| TimedPath::wait(v(x, 10.), 0.0, 1.0);
        assert!(g.clear(&wait_at(12.0)));
        assert!(!g.clear(&wait_at(11.8)));
    }

    #[test]
    fn a_prediction_wider_than_physics_allows_is_replaced_by_the_reachable_set() {
        // Sensed at (10, 10), predicted 1 m further right each round, with needs of 1, 3 and 11
        // m: within 1.5 m/s the box is within 0.51 + 1.5 k m of where it was sensed. The first
        // lead's set is smaller than that and stays; the second's (3 m about a pose 2 m off)
        // would hold the 3.51 m set only at 5.51 m, so it stays; the third becomes the sensed
        // pose with the reachable need plus the way back from the second lead's pose (5.01 + 2
        // = 7.01 m), a region the third's (11 m about a pose 3 m off) holds.
        let bound = SpeedBound {
            speed: 1.5,
            spin: Some(0.0),
        };
        let m = mission_with_a_box(Some(bound));
        let g = Guard::new(&m, &[Some(AT)], 0.0, 0.0, 1).unwrap();
        let right = |dx: f64| Pose {
            position: AT.position + DVec2::new(dx, 0.0),
            heading: 0.0,
        };
        let mut ahead = vec![Some(vec![right(1.0), right(2.0), right(3.0)])];
        let mut needs = Needs {
            t: 0.0,
            round: 1.0,
            by_lead: vec![vec![1.0, 3.0, 11.0]],
        };
        g.clip(&[AT], &mut ahead, &mut needs);
        assert_eq!(
            ahead[0].as_ref().unwrap(),
            &vec![right(1.0), right(2.0), AT]
        );
        let by_lead = &needs.by_lead[0];
        assert_eq!(by_lead[..2], [1.0, 3.0]);
        assert!((by_lead[2] - 7.01).abs() < 1e-12, "{by_lead:?}");
    }

    #[test]
    fn a_committed_motion_needs_a_contingency() {
        // Ending 2.6 m from the box is clear this round, and from there the robot can get
        // away faster than the set grows; in a corridor as wide as the box, with a wall 0.6 m
        // behind it, it cannot.
        let bound = SpeedBound {
            speed: 1.5,
            spin: None,
        };
        let m = mission_with_a_box(Some(bound));
        let g = Guard::new(&m, &[Some(AT)], 0.0, 0.0, 2).unwrap();
        let stay = |x: f64| TimedPath::wait(v(x, 10.), 0.0, 1.0);
        let c = g.admit(&stay(6.4), None).expect("a way out");
        assert_eq!(c.start(), (1.0, v(6.4, 10.)));
        assert_eq!(c.end().0, 3.0);
        assert!(g.clear(&c));
        let boxed_in = Mission {
            workspace: Workspace::new(v(5.8, 9.), v(40., 11.)).unwrap(),
            ..m
        };
        let g = Guard::new(&boxed_in, &[Some(AT)], 0.0, 0.0, 2).unwrap();
        assert!(g.clear(&stay(6.4)));
        assert!(g.admit(&stay(6.4), None).is_none());
    }
}
