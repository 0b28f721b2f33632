//! Sensing: the obstacles' poses at the start of a round, as the robot perceives them. The
//! harness senses for the robot, so that no controller reads the true poses itself.

use ppide_motion::{MovingObstacle, Pose};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// How the robot senses: seeded Gaussian noise of standard deviation `noise` metres on each
/// position coordinate (headings are sensed exactly: the noise models a position tracker).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensing {
    /// The noise's standard deviation, m (0 for exact sensing).
    pub noise: f64,
    /// The noise's seed.
    pub seed: u64,
}

impl Sensing {
    /// Exact sensing.
    pub const EXACT: Sensing = Sensing {
        noise: 0.0,
        seed: 1,
    };
}

/// The sensor of one run.
pub(crate) struct Sensor {
    noise: Option<Normal<f64>>,
    rng: ChaCha8Rng,
}

impl Sensor {
    pub(crate) fn new(sensing: &Sensing) -> Sensor {
        Sensor {
            noise: (sensing.noise > 0.0)
                .then(|| Normal::new(0.0, sensing.noise).ok())
                .flatten(),
            rng: ChaCha8Rng::seed_from_u64(sensing.seed),
        }
    }

    /// The poses sensed at time t; `None` for an obstacle that is not there.
    pub(crate) fn sense(&mut self, obstacles: &[MovingObstacle], t: f64) -> Vec<Option<Pose>> {
        obstacles
            .iter()
            .map(|o| {
                let mut p = o.pose(t);
                // Noise is drawn for an absent obstacle too, so that the stream an obstacle
                // sees does not depend on when the others are present.
                if let Some(n) = &self.noise {
                    p.position.x += n.sample(&mut self.rng);
                    p.position.y += n.sample(&mut self.rng);
                }
                o.present_at(t).then_some(p)
            })
            .collect()
    }
}
