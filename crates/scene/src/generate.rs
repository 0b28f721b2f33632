//! Seeded random scenarios: the worlds of the paper's Table 3 experiments.

use crate::model::{
    AcceleratedSpec, CircularSpec, DEFAULT_ROUND, DEFAULT_SPEED, DEFAULT_TIME_LIMIT, LinearSpec,
    MotionSpec, ObstacleSpec, RobotSpec, Scenario, ScenarioError, ShapeKind, StaticSpec,
    WaypointsSpec, WorkspaceSpec,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::fmt;

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenParams {
    /// Number of obstacles.
    pub obstacles: usize,
    /// Total number of vertices over all obstacles (a segment has 2, a polygon at least 3).
    pub vertices: usize,
    /// The seed; the same parameters always give the same scenario.
    pub seed: u64,
    /// Side of the square workspace, in metres.
    pub size: f64,
    /// When set, every obstacle gets a random motion whose speed stays at or below this
    /// (m/s), and the scenario gets the robot, round and time-limit fields.
    pub max_obstacle_speed: Option<f64>,
}

/// The default side of the square workspace, metres.
pub const DEFAULT_SIZE: f64 = 100.0;

impl GenParams {
    /// `obstacles` static obstacles with `vertices` vertices in a [`DEFAULT_SIZE`] square.
    pub fn new(obstacles: usize, vertices: usize, seed: u64) -> GenParams {
        GenParams {
            obstacles,
            vertices,
            seed,
            size: DEFAULT_SIZE,
            max_obstacle_speed: None,
        }
    }

    /// The same, with random motions up to `max_speed` m/s.
    pub fn moving(self, max_speed: f64) -> GenParams {
        GenParams {
            max_obstacle_speed: Some(max_speed),
            ..self
        }
    }
}

/// Why the parameters cannot be met.
#[derive(Debug, Clone, PartialEq)]
pub enum GenError {
    /// Fewer than two vertices per obstacle.
    TooFewVertices {
        /// The obstacles asked for.
        obstacles: usize,
        /// The vertices asked for.
        vertices: usize,
    },
    /// The size is not a positive finite number.
    BadSize,
    /// No placement without overlap was found (too many obstacles for the workspace).
    Crowded,
    /// The maximum obstacle speed is negative, not finite, or above [`MAX_GEN_SPEED`].
    BadSpeed,
    /// More vertices than a scenario may have ([`crate::limits::MAX_VERTICES`], waypoints of
    /// patrolling obstacles included).
    TooManyVertices {
        /// The vertices (and, with motions, the most waypoints) asked for.
        needed: usize,
    },
    /// The generated scenario failed validation (a bug: please report it).
    Invalid(ScenarioError),
}

impl fmt::Display for GenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GenError::TooFewVertices {
                obstacles,
                vertices,
            } => write!(
                f,
                "vertices: {vertices} vertices cannot make {obstacles} obstacles (at least 2 each)"
            ),
            GenError::BadSize => write!(
                f,
                "size: must be between {MIN_GEN_SIZE} and {:e} metres",
                crate::limits::MAX_MAGNITUDE
            ),
            GenError::Crowded => write!(f, "obstacles: too many to place without overlap"),
            GenError::BadSpeed => write!(
                f,
                "max-obstacle-speed: must be a number from 0 to {MAX_GEN_SPEED}"
            ),
            GenError::TooManyVertices { needed } => write!(
                f,
                "vertices: {needed} vertices (with up to 3 waypoints per obstacle when moving) \
                 are more than the limit of {}",
                crate::limits::MAX_VERTICES
            ),
            GenError::Invalid(e) => write!(f, "generated scenario is invalid (a bug): {e}"),
        }
    }
}

impl std::error::Error for GenError {}

/// The default fastest obstacle speed of `ppide gen --dynamic`, m/s: half the paper's robot
/// speed.
pub const DEFAULT_MAX_OBSTACLE_SPEED: f64 = 1.5;

/// The fastest obstacle speed `generate` accepts, m/s: spin and translation together then move
/// no point faster than 200 m/s, the limit of a round of 1 s
/// ([`crate::limits::MAX_MOVE_PER_ROUND`]).
pub const MAX_GEN_SPEED: f64 = 100.0;
/// The smallest workspace side `generate` accepts, metres: coordinates are rounded to
/// millimetres, and much smaller scenes would round shapes flat.
pub const MIN_GEN_SIZE: f64 = 1.0;
/// Waypoints a patrolling obstacle may get.
const MAX_PATROL_POINTS: usize = 3;

/// Share of obstacles that are segments, when the vertex budget allows it.
const SEGMENT_SHARE: f64 = 0.3;
/// Coordinates are rounded to this many decimals so the files stay readable.
const DECIMALS: f64 = 1000.0;
/// Placement attempts per obstacle before it is shrunk.
pub(crate) const ATTEMPTS: usize = 400;

pub(crate) fn round(x: f64) -> f64 {
    (x * DECIMALS).round() / DECIMALS
}

/// A random scenario: `obstacles` obstacles with `vertices` vertices in all, a mix of segments,
/// convex and star-shaped simple polygons, placed without overlap; the start near the left wall
/// and the goal near the right wall, both in free space.
pub fn generate(params: &GenParams) -> Result<Scenario, GenError> {
    generate_with(params, SEGMENT_SHARE)
}

/// As [`generate`], but every obstacle a polygon (segments only where the vertex budget is
/// under three per obstacle): the scenes of the peer benchmark, since navigation-mesh planners
/// such as Polyanya take polygonal obstacles only.
pub fn generate_polygons(params: &GenParams) -> Result<Scenario, GenError> {
    generate_with(params, 0.0)
}

/// One star-shaped polygon of `vertices` vertices (even, at least 6) around the centre of a
/// `size` square, tips at radius 0.3 size and notches at 0.12 size alternating; start and goal
/// on either side at 2% from the walls. The shortest path wraps around hundreds of tips: the
/// large non-convex obstacle of the performance targets.
pub fn star(vertices: usize, size: f64) -> Result<Scenario, GenError> {
    if vertices < 6 || vertices % 2 != 0 {
        return Err(GenError::TooFewVertices {
            obstacles: 1,
            vertices,
        });
    }
    if vertices > crate::limits::MAX_VERTICES {
        return Err(GenError::TooManyVertices { needed: vertices });
    }
    if !(size.is_finite() && (MIN_GEN_SIZE..=crate::limits::MAX_MAGNITUDE).contains(&size)) {
        return Err(GenError::BadSize);
    }
    let c = size / 2.0;
    // Six decimals: the notches of a 10 000-vertex star in a 100 m square are 8 mm apart.
    let r6 = |x: f64| (x * 1e6).round() / 1e6;
    let pts = (0..vertices)
        .map(|i| {
            let a = TAU * i as f64 / vertices as f64;
            let r = if i % 2 == 0 { 0.3 * size } else { 0.12 * size };
            [r6(c + r * a.cos()), r6(c + r * a.sin())]
        })
        .collect();
    let scenario = Scenario {
        workspace: WorkspaceSpec {
            min: [0.0, 0.0],
            max: [size, size],
        },
        start: [r6(0.02 * size), c],
        goal: [r6(0.98 * size), c],
        obstacles: vec![ObstacleSpec {
            kind: ShapeKind::Polygon,
            vertices: pts,
            motion: None,
            present: None,
            spin_bound: None,
        }],
        robot: None,
        round: None,
        time_limit: None,
        obstacle_speed_bound: None,
        obstacle_spin_bound: None,
    };
    scenario.validate().map_err(GenError::Invalid)?;
    Ok(scenario)
}

fn generate_with(params: &GenParams, segment_share: f64) -> Result<Scenario, GenError> {
    check_params(params)?;
    let (n, size) = (params.obstacles, params.size);
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let counts = vertex_counts(&mut rng, n, params.vertices, segment_share);
    let margin = size * 0.05;
    let start = [round(margin), round(rng.random_range(0.1..0.9) * size)];
    let goal = [
        round(size - margin),
        round(rng.random_range(0.1..0.9) * size),
    ];
    let reserved = [(start, margin * 0.6), (goal, margin * 0.6)];
    let (discs, specs) = place_obstacles(&mut rng, &counts, size, &reserved)?;
    let mut scenario = Scenario {
        workspace: WorkspaceSpec {
            min: [0.0, 0.0],
            max: [size, size],
        },
        start,
        goal,
        obstacles: specs,
        robot: None,
        round: None,
        time_limit: None,
        obstacle_speed_bound: None,
        obstacle_spin_bound: None,
    };
    if let Some(max_speed) = params.max_obstacle_speed {
        add_motions(&mut rng, &mut scenario, &discs, max_speed);
        let problem = scenario.validate_dynamic().map_err(GenError::Invalid)?;
        scenario.obstacle_speed_bound = Some(declared_speed(&problem, max_speed));
        scenario.validate_dynamic().map_err(GenError::Invalid)?;
    } else {
        scenario.validate().map_err(GenError::Invalid)?;
    }
    Ok(scenario)
}

/// The speed bound a generated scene declares, m/s: `max_speed`, or the fastest reference
/// point of its motions when that is faster (an orbit is drawn about the obstacle's disc, and
/// its centroid lies off the disc's centre; speeds are rounded to thousandths), rounded up to
/// centimetres per second.
fn declared_speed(problem: &crate::DynamicProblem, max_speed: f64) -> f64 {
    let fastest = problem
        .obstacles
        .iter()
        .map(|o| o.max_reference_speed(0.0, problem.time_limit))
        .fold(max_speed, f64::max);
    (fastest * 100.0).ceil() / 100.0
}

/// A disc: centre and radius.
type Disc = ([f64; 2], f64);

/// Refuses parameters the generator cannot honour: too few vertices for the obstacles, more
/// than the scenario limits allow, a size or speed out of range.
fn check_params(params: &GenParams) -> Result<(), GenError> {
    let GenParams {
        obstacles: n,
        vertices: total,
        size,
        ..
    } = *params;
    if total < 2 * n.min(usize::MAX / 2) || (n == 0 && total > 0) {
        return Err(GenError::TooFewVertices {
            obstacles: n,
            vertices: total,
        });
    }
    let moving = params.max_obstacle_speed.is_some();
    let needed = total.saturating_add(if moving {
        n.saturating_mul(MAX_PATROL_POINTS)
    } else {
        0
    });
    if needed > crate::limits::MAX_VERTICES {
        return Err(GenError::TooManyVertices { needed });
    }
    if !(size.is_finite() && (MIN_GEN_SIZE..=crate::limits::MAX_MAGNITUDE).contains(&size)) {
        return Err(GenError::BadSize);
    }
    if let Some(speed) = params.max_obstacle_speed
        && !(speed.is_finite() && (0.0..=MAX_GEN_SPEED).contains(&speed))
    {
        return Err(GenError::BadSpeed);
    }
    Ok(())
}

/// Each obstacle's vertex count, in random order: segments take 2, polygons 3 plus a random
/// share of the rest of the `total` budget.
fn vertex_counts(rng: &mut ChaCha8Rng, n: usize, total: usize, segment_share: f64) -> Vec<usize> {
    let mut segments = ((n as f64) * segment_share).round() as usize;
    segments = segments.max((3 * n).saturating_sub(total)).min(n);
    if segments == n && total > 2 * n {
        segments = n - 1;
    }
    let polygons = n - segments;
    let mut counts = vec![2usize; segments];
    counts.extend(std::iter::repeat_n(3usize, polygons));
    let mut spare = total - 2 * segments - 3 * polygons;
    if polygons == 0 {
        spare = 0;
    }
    while spare > 0 {
        let k = segments + rng.random_range(0..polygons);
        counts[k] += 1;
        spare -= 1;
    }
    // Interleave kinds so that segments are not all first.
    for i in (1..counts.len()).rev() {
        let j = rng.random_range(0..=i);
        counts.swap(i, j);
    }
    counts
}

/// One obstacle of each vertex count, each in a disc clear of the others and of the
/// `reserved` discs (start and goal), shrinking a disc when it finds no room; the discs and
/// the obstacles.
fn place_obstacles(
    rng: &mut ChaCha8Rng,
    counts: &[usize],
    size: f64,
    reserved: &[Disc],
) -> Result<(Vec<Disc>, Vec<ObstacleSpec>), GenError> {
    // Radius scale: the discs together cover about a third of the workspace.
    let base_r = size * 0.33 / (counts.len().max(1) as f64).sqrt();
    let gap = size * 0.005;
    let mut discs: Vec<Disc> = Vec::new();
    let mut specs = Vec::with_capacity(counts.len());
    for &k in counts {
        let mut r = base_r * rng.random_range(0.6..1.0);
        let mut placed = None;
        'shrink: for _ in 0..8 {
            for _ in 0..ATTEMPTS {
                let lo = r + gap;
                let hi = size - r - gap;
                if lo >= hi {
                    break;
                }
                let c = [rng.random_range(lo..hi), rng.random_range(lo..hi)];
                let clear = discs.iter().chain(reserved.iter()).all(|(d, dr)| {
                    ((c[0] - d[0]).powi(2) + (c[1] - d[1]).powi(2)).sqrt() > r + dr + gap
                });
                if !clear {
                    continue;
                }
                let spec = shape(rng, k, c, r);
                if spec.build().is_ok() {
                    placed = Some((c, spec));
                    break 'shrink;
                }
            }
            r *= 0.8;
        }
        let (c, spec) = placed.ok_or(GenError::Crowded)?;
        discs.push((c, r));
        specs.push(spec);
    }
    Ok((discs, specs))
}

/// Random motions for a generated scenario (see docs/scenario.md for the mix).
fn add_motions(rng: &mut ChaCha8Rng, s: &mut Scenario, discs: &[([f64; 2], f64)], max_speed: f64) {
    let size = s.workspace.max[0];
    let r3 = |x: f64| round(x);
    for (spec, &(c, r)) in s.obstacles.iter_mut().zip(discs) {
        let speed = max_speed * rng.random_range(0.3..1.0);
        let dir = rng.random_range(0.0..TAU);
        let vel = [r3(speed * dir.cos()), r3(speed * dir.sin())];
        let pick = rng.random_range(0.0..1.0);
        let bounce = Some(true);
        let mut m = if max_speed == 0.0 || pick < 0.15 {
            MotionSpec::Static(StaticSpec::default())
        } else if pick < 0.5 {
            MotionSpec::Linear(LinearSpec {
                velocity: vel,
                spin: None,
                bounce,
            })
        } else if pick < 0.65 {
            // Uniformly decelerated: the velocity reverses over two time limits at most, so
            // the speed never exceeds its start value within the time limit.
            let k = rng.random_range(0.5..1.0) * 2.0 / DEFAULT_TIME_LIMIT;
            // Accelerations are small, so they keep six decimals.
            let r6 = |x: f64| (x * 1e6).round() / 1e6;
            MotionSpec::Accelerated(AcceleratedSpec {
                velocity: vel,
                acceleration: [r6(-vel[0] * k), r6(-vel[1] * k)],
                spin: None,
                bounce,
            })
        } else if pick < 0.85 {
            let radius = rng.random_range(3.0..12.0);
            let a = rng.random_range(0.0..TAU);
            let center = [r3(c[0] + radius * a.cos()), r3(c[1] + radius * a.sin())];
            let w = speed / radius;
            MotionSpec::Circular(CircularSpec {
                center,
                angular_speed: r3(if rng.random_bool(0.5) { w } else { -w }),
                spin: None,
                bounce,
            })
        } else {
            let lo = r + 1.0;
            let hi = size - r - 1.0;
            let n = rng.random_range(1..=MAX_PATROL_POINTS);
            MotionSpec::Waypoints(WaypointsSpec {
                points: (0..n)
                    .map(|_| [r3(rng.random_range(lo..hi)), r3(rng.random_range(lo..hi))])
                    .collect(),
                speed: r3(speed),
                cyclic: Some(true),
                spin: None,
                bounce: None,
            })
        };
        if spec.kind == ShapeKind::Polygon && max_speed > 0.0 && rng.random_bool(0.3) {
            // Spin so that no vertex moves faster than max_speed from the spin alone.
            let w = rng.random_range(0.2..1.0) * max_speed / r.max(1e-9);
            m.set_spin(r3(if rng.random_bool(0.5) { w } else { -w }));
            // The kind's bound: a spinning polygon turns at less than max_speed / r.
            spec.spin_bound = Some(r3(max_speed / r.max(1e-9)));
        }
        spec.motion = Some(m);
    }
    // No turning, but for the spinning polygons' own bound; `generate` then raises the speed
    // to what the motions reach.
    s.obstacle_speed_bound = Some(max_speed);
    s.obstacle_spin_bound = Some(0.0);
    s.robot = Some(RobotSpec {
        speed: Some(DEFAULT_SPEED),
        radius: None,
    });
    s.round = Some(DEFAULT_ROUND);
    s.time_limit = Some(DEFAULT_TIME_LIMIT);
}

/// One obstacle with `k` vertices inside the disc (c, r).
fn shape(rng: &mut ChaCha8Rng, k: usize, c: [f64; 2], r: f64) -> ObstacleSpec {
    let at = |a: f64, rad: f64| [round(c[0] + rad * a.cos()), round(c[1] + rad * a.sin())];
    if k == 2 {
        let a = rng.random_range(0.0..TAU);
        return ObstacleSpec {
            kind: ShapeKind::Segment,
            vertices: vec![at(a, r), at(a + std::f64::consts::PI, r)],
            motion: None,
            present: None,
            spin_bound: None,
        };
    }
    // Angles: k sorted draws with a minimum gap, so the polygon is star-shaped and simple.
    let min_gap = TAU / (k as f64) * 0.3;
    let free = TAU - min_gap * k as f64;
    let mut cuts: Vec<f64> = (0..k).map(|_| rng.random_range(0.0..free)).collect();
    cuts.sort_by(f64::total_cmp);
    let offset = rng.random_range(0.0..TAU);
    let convex = rng.random_bool(0.5);
    let vertices = cuts
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let rad = if convex {
                r
            } else {
                r * rng.random_range(0.35..1.0)
            };
            at(offset + t + min_gap * i as f64, rad)
        })
        .collect();
    ObstacleSpec {
        kind: ShapeKind::Polygon,
        vertices,
        motion: None,
        present: None,
        spin_bound: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(n: usize, v: usize, seed: u64) -> GenParams {
        GenParams::new(n, v, seed)
    }

    #[test]
    fn dynamic_scenarios_validate_and_are_deterministic() {
        let p = GenParams {
            max_obstacle_speed: Some(1.5),
            ..params(10, 50, 4)
        };
        let a = generate(&p).unwrap();
        a.validate_dynamic().unwrap();
        assert!(a.obstacles.iter().all(|o| o.motion.is_some()));
        assert_eq!(a.to_json(), generate(&p).unwrap().to_json());
        let back = crate::Scenario::from_json(&a.to_json()).unwrap();
        assert_eq!(back, a);
    }

    #[test]
    fn generated_scenarios_meet_the_counts_and_validate() {
        for (n, v) in [(10, 50), (50, 250), (1, 2), (3, 7), (5, 10)] {
            for seed in 0..5 {
                let s = generate(&params(n, v, seed)).unwrap();
                assert_eq!(s.obstacles.len(), n);
                assert_eq!(
                    s.obstacles.iter().map(|o| o.vertices.len()).sum::<usize>(),
                    v
                );
                s.validate().unwrap();
            }
        }
    }

    #[test]
    fn same_seed_same_bytes() {
        let a = generate(&params(10, 50, 7)).unwrap().to_json();
        assert_eq!(a, generate(&params(10, 50, 7)).unwrap().to_json());
        assert_ne!(a, generate(&params(10, 50, 8)).unwrap().to_json());
    }

    #[test]
    fn mix_has_segments_and_polygons() {
        let s = generate(&params(10, 50, 1)).unwrap();
        assert!(s.obstacles.iter().any(|o| o.kind == ShapeKind::Segment));
        assert!(s.obstacles.iter().any(|o| o.kind == ShapeKind::Polygon));
    }

    #[test]
    fn polygon_scenes_and_the_star_validate() {
        let s = generate_polygons(&params(50, 250, 1)).unwrap();
        assert!(s.obstacles.iter().all(|o| o.kind == ShapeKind::Polygon));
        assert_eq!(s.obstacles.len(), 50);
        let star = star(5000, 100.0).unwrap();
        assert_eq!(star.obstacles[0].vertices.len(), 5000);
        assert_eq!((star.start, star.goal), ([2.0, 50.0], [98.0, 50.0]));
        // The mixed generator's stream is unchanged by the refactoring.
        assert!(
            generate(&params(10, 50, 1))
                .unwrap()
                .obstacles
                .iter()
                .any(|o| o.kind == ShapeKind::Segment)
        );
    }

    #[test]
    fn impossible_budgets_are_refused() {
        assert!(matches!(
            generate(&params(10, 15, 1)),
            Err(GenError::TooFewVertices { .. })
        ));
    }
}
