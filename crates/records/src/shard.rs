//! Shards: part K of N of a batch, as contiguous, nearly equal ranges of its seeds.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Part `index` (1-based) of `count` of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// Which part, from 1 (a Slurm array task id or a GNU parallel argument).
    pub index: u64,
    /// How many parts.
    pub count: u64,
}

/// The most shards a batch may be split into.
pub const MAX_SHARDS: u64 = 100_000;

impl Shard {
    /// The whole batch as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// The seeds of this shard of `sims` runs from `first`: (first seed, runs). Shard k of n
    /// holds runs `floor((k-1) sims / n) .. floor(k sims / n)`, so sizes differ by at most
    /// one and the shards, in order, are the batch.
    pub fn range(self, first: u64, sims: u64) -> (u64, u64) {
        let at = |k: u64| ((k as u128 * sims as u128) / self.count as u128) as u64;
        let (a, b) = (at(self.index - 1), at(self.index));
        (first + a, b - a)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A `K/N` that is not a shard.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadShard(pub String);

impl fmt::Display for BadShard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` is not a shard: K/N with 1 <= K <= N <= {MAX_SHARDS}",
            self.0
        )
    }
}

impl std::error::Error for BadShard {}

impl FromStr for Shard {
    type Err = BadShard;
    fn from_str(s: &str) -> Result<Shard, BadShard> {
        let bad = || BadShard(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if !(1..=count).contains(&index) || count > MAX_SHARDS {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_seeds_in_order() {
        for (sims, n) in [(10, 4), (500, 7), (3, 3), (1, 1), (10_000, 9_999)] {
            let mut next = 5;
            for k in 1..=n {
                let (first, runs) = Shard { index: k, count: n }.range(5, sims);
                assert_eq!(first, next, "{sims} runs, shard {k}/{n}");
                assert!(runs + 1 >= sims / n && runs <= sims / n + 1);
                next = first + runs;
            }
            assert_eq!(next, 5 + sims);
        }
    }

    #[test]
    fn shard_names_parse_and_bad_ones_are_refused() {
        assert_eq!("2/4".parse::<Shard>(), Ok(Shard { index: 2, count: 4 }));
        assert_eq!(Shard { index: 2, count: 4 }.to_string(), "2/4");
        for bad in ["0/4", "5/4", "4", "a/b", "1/0", "-1/3", "1/100001"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
