//! Sensing: the obstacles' poses at the start of a round, as the robot perceives them.

use ppide_motion::{MovingObstacle, Pose};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Reads the true poses, adding seeded Gaussian noise of standard deviation `sigma` metres to
/// each position coordinate (headings are sensed exactly: the noise models a position
/// tracker).
pub struct Sensor {
    noise: Option<Normal<f64>>,
    rng: ChaCha8Rng,
}

impl Sensor {
    /// A sensor with noise `sigma` (0 for exact sensing) and a seed.
    pub fn new(sigma: f64, seed: u64) -> Sensor {
        Sensor {
            noise: (sigma > 0.0)
                .then(|| Normal::new(0.0, sigma).ok())
                .flatten(),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The poses sensed at time t, and which obstacles are there to be sensed (an absent
    /// obstacle's pose is meaningless).
    pub fn sense(&mut self, obstacles: &[MovingObstacle], t: f64) -> (Vec<Pose>, Vec<bool>) {
        let present = obstacles.iter().map(|o| o.present_at(t)).collect();
        let poses = obstacles
            .iter()
            .map(|o| {
                let mut p = o.pose(t);
                if let Some(n) = &self.noise {
                    p.position.x += n.sample(&mut self.rng);
                    p.position.y += n.sample(&mut self.rng);
                }
                p
            })
            .collect();
        (poses, present)
    }
}
