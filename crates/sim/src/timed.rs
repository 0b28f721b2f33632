//! Timed motions of the robot: `(t, position)` samples, linear in between. Candidate motions,
//! the motion a round executes, and what the judge checks are all timed paths.

use ppide_geometry::{DVec2, Workspace};

/// A piecewise-linear motion in time: samples with non-decreasing times; the robot stands
/// still where two samples share a position.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    samples: Vec<(f64, DVec2)>,
}

impl TimedPath {
    /// Standing at `at` from `t0` to `t1`.
    pub fn wait(at: DVec2, t0: f64, t1: f64) -> TimedPath {
        TimedPath {
            samples: vec![(t0, at), (t1.max(t0), at)],
        }
    }

    /// A path from samples (times must not decrease). The harness refuses a motion of fewer
    /// than two samples ([`crate::check_contract`]); the other methods assume at least one.
    pub fn from_samples(samples: Vec<(f64, DVec2)>) -> TimedPath {
        TimedPath { samples }
    }

    /// Follows the polyline `path` from its start at `t0`, at `speed`, until `t1` (stopping at
    /// the path's end and standing there until `t1`).
    pub fn along(path: &[DVec2], speed: f64, t0: f64, t1: f64) -> TimedPath {
        let mut samples = vec![(t0, path[0])];
        let mut t = t0;
        for w in path.windows(2) {
            let dt = w[0].distance(w[1]) / speed;
            if t + dt >= t1 {
                let f = ((t1 - t) / dt).clamp(0.0, 1.0);
                samples.push((t1, w[0].lerp(w[1], f)));
                return TimedPath { samples };
            }
            t += dt;
            samples.push((t, w[1]));
        }
        let end = samples[samples.len() - 1].1;
        if t < t1 {
            samples.push((t1, end));
        }
        TimedPath { samples }
    }

    /// The samples.
    pub fn samples(&self) -> &[(f64, DVec2)] {
        &self.samples
    }

    /// Where and when it starts.
    pub fn start(&self) -> (f64, DVec2) {
        self.samples[0]
    }

    /// Where and when it ends.
    pub fn end(&self) -> (f64, DVec2) {
        self.samples[self.samples.len() - 1]
    }

    /// The straight pieces: (from, to, t0, t1).
    pub fn pieces(&self) -> impl Iterator<Item = (DVec2, DVec2, f64, f64)> + '_ {
        self.samples
            .windows(2)
            .map(|w| (w[0].1, w[1].1, w[0].0, w[1].0))
    }

    /// The position at time t (held outside the samples).
    pub fn position(&self, t: f64) -> DVec2 {
        if t <= self.samples[0].0 {
            return self.samples[0].1;
        }
        for w in self.samples.windows(2) {
            if t <= w[1].0 {
                let dt = w[1].0 - w[0].0;
                let f = if dt > 0.0 { (t - w[0].0) / dt } else { 1.0 };
                return w[0].1.lerp(w[1].1, f);
            }
        }
        self.end().1
    }

    /// The part from `t0` to `t1` (clamped to the path's own span), with exact end samples.
    pub fn between(&self, t0: f64, t1: f64) -> TimedPath {
        let (a, b) = (t0.max(self.start().0), t1.min(self.end().0).max(t0));
        let mut samples = vec![(a, self.position(a))];
        samples.extend(self.samples.iter().copied().filter(|s| s.0 > a && s.0 < b));
        samples.push((b, self.position(b)));
        TimedPath { samples }
    }

    /// The round from `t` to `end` of this planned trajectory, which ends on `goal`, as a
    /// controller that follows it hands it to the harness: starting exactly at `(t, pos)`
    /// (where the harness has the robot), with the samples inside the round, and stopping at
    /// the arrival, the last sample, kept exactly so that the harness sees the goal (arriving
    /// exactly at `end` is arriving in this round).
    pub fn round_of(&self, goal: DVec2, t: f64, pos: DVec2, end: f64) -> TimedPath {
        let s = &self.samples;
        let mut out = vec![(t, pos)];
        let last = s.len() - 1;
        for (k, &(ts, p)) in s.iter().enumerate() {
            if ts <= t {
                continue;
            }
            if ts >= end && !(k == last && ts <= end) {
                break;
            }
            out.push((ts, p));
            if k == last && p == goal {
                return TimedPath { samples: out };
            }
        }
        out.push((end, self.position(end)));
        TimedPath { samples: out }
    }

    /// The same path, standing at its end until `t1`.
    pub fn hold_until(mut self, t1: f64) -> TimedPath {
        let (t, at) = self.end();
        if t1 > t {
            self.samples.push((t1, at));
        }
        self
    }

    /// The first time it reaches `goal`, if it does.
    pub fn arrival(&self, goal: DVec2) -> Option<f64> {
        self.samples.iter().find(|s| s.1 == goal).map(|s| s.0)
    }

    /// Metres travelled.
    pub fn length(&self) -> f64 {
        self.pieces().map(|(a, b, _, _)| a.distance(b)).sum()
    }

    /// Whether it never moves.
    pub fn is_still(&self) -> bool {
        let at = self.samples[0].1;
        self.samples.iter().all(|s| s.1 == at)
    }

    /// The same path with every sample moved to the nearest point of the workspace: an
    /// interpolated position aimed at a wall can land an ulp beyond it, and a robot outside the
    /// workspace has no candidate left (a run stood still for 560 rounds at x = 100 + 1 ulp).
    pub fn clamped(mut self, ws: &Workspace) -> TimedPath {
        for s in &mut self.samples {
            s.1 = ws.clamp(s.1);
        }
        self
    }

    /// Whether every sample lies in the workspace (then, the workspace being convex, so does
    /// every piece).
    pub fn inside(&self, ws: &Workspace) -> bool {
        self.samples.iter().all(|s| ws.contains(s.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn rounds_of_a_plan_start_where_the_robot_is_and_stop_on_the_goal() {
        let goal = v(2., 0.);
        let plan = TimedPath::from_samples(vec![(0.0, v(0., 0.)), (1.5, v(0., 0.)), (3.5, goal)]);
        let r0 = plan.round_of(goal, 0.0, v(0., 0.), 1.0);
        assert_eq!(r0.samples(), &[(0.0, v(0., 0.)), (1.0, v(0., 0.))]);
        let r1 = plan.round_of(goal, 1.0, v(0., 0.), 2.0);
        assert_eq!(
            r1.samples(),
            &[(1.0, v(0., 0.)), (1.5, v(0., 0.)), (2.0, v(0.5, 0.))]
        );
        let r3 = plan.round_of(goal, 3.0, v(1.5, 0.), 4.0);
        assert_eq!(r3.end(), (3.5, goal));
        assert_eq!(r3.arrival(goal), Some(3.5));
        // Arriving exactly at the round's end is arriving in that round.
        let r = plan.round_of(goal, 2.5, v(1.0, 0.), 3.5);
        assert_eq!(r.arrival(goal), Some(3.5));
    }

    #[test]
    fn an_interpolated_point_an_ulp_past_the_wall_is_clamped_back() {
        let ws = Workspace::new(v(0., 0.), v(100., 100.)).unwrap();
        let outside = v(f64::from_bits(100f64.to_bits() + 1), 56.3);
        let p = TimedPath::from_samples(vec![(0.0, v(99.5, 55.0)), (1.0, outside)]);
        assert!(!p.inside(&ws));
        let q = p.clamped(&ws);
        assert!(q.inside(&ws));
        assert_eq!(q.end(), (1.0, v(100., 56.3)));
        assert_eq!(q.start(), (0.0, v(99.5, 55.0)));
    }

    #[test]
    fn along_stops_at_the_end_and_waits() {
        let p = TimedPath::along(&[v(0., 0.), v(3., 0.), v(3., 4.)], 2.0, 1.0, 6.0);
        assert_eq!(p.start(), (1.0, v(0., 0.)));
        assert_eq!(p.position(2.5), v(3., 0.));
        assert_eq!(p.position(3.5), v(3., 2.));
        assert_eq!(p.end(), (6.0, v(3., 4.)));
        assert_eq!(p.arrival(v(3., 4.)), Some(4.5));
        let q = p.between(2.0, 3.0);
        assert_eq!(q.start(), (2.0, v(2., 0.)));
        assert_eq!(q.end(), (3.0, v(3., 1.)));
        assert_eq!(q.samples().len(), 3);
        assert!((p.length() - 7.0).abs() < 1e-12);
    }

    #[test]
    fn along_cuts_a_long_path_at_the_end_time() {
        let p = TimedPath::along(&[v(0., 0.), v(10., 0.)], 1.0, 0.0, 2.0);
        assert_eq!(p.end(), (2.0, v(2., 0.)));
        assert!(!p.is_still());
        assert!(TimedPath::wait(v(1., 1.), 0.0, 1.0).is_still());
    }
}
