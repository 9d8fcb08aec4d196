//! A deterministic slice of a sweep's samples, for spreading one sweep over many machines.
//!
//! Shard `K/M` (0 ≤ K < M, 0-based like Slurm's `$SLURM_ARRAY_TASK_ID` from `--array=0-…`
//! and Kubernetes' `$JOB_COMPLETION_INDEX`) holds the contiguous sample indices
//! `[⌊K·N/M⌋, ⌊(K+1)·N/M⌋)` of an N-sample sweep: the M shards cover every sample exactly
//! once, and their sizes differ by at most one.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Shard `index` of `count` (0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: u64,
    /// Number of shards the sweep is split into, ≥ 1.
    pub count: u64,
}

/// Why a `K/M` shard specification was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not of the form `K/M` with two whole numbers.
    #[error("`{0}` is not K/M (two whole numbers, e.g. 0/8)")]
    Syntax(String),
    /// `M` is zero or `K ≥ M`.
    #[error("shard {index}/{count}: need 0 ≤ K < M (shards are numbered from 0)")]
    Range {
        /// K.
        index: u64,
        /// M.
        count: u64,
    },
}

impl Shard {
    /// The whole sweep as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`.
    ///
    /// # Errors
    ///
    /// [`ShardError::Range`] unless `index < count`.
    pub fn try_new(index: u64, count: u64) -> Result<Self, ShardError> {
        if index < count {
            Ok(Self { index, count })
        } else {
            Err(ShardError::Range { index, count })
        }
    }

    /// The sample indices of this shard of a `samples`-sample sweep.
    ///
    /// ```
    /// use sweep::Shard;
    /// let parts: Vec<_> = (0..3).map(|k| Shard::try_new(k, 3).unwrap().range(10)).collect();
    /// assert_eq!(parts, [0..3, 3..6, 6..10]);
    /// ```
    pub fn range(self, samples: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(samples) / u128::from(self.count)) as u64;
        at(self.index)..at(self.index + 1)
    }

    /// Whether this is the whole sweep.
    pub fn is_whole(self) -> bool {
        self.count == 1
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Self, ShardError> {
        let syntax = || ShardError::Syntax(s.to_owned());
        let (k, m) = s.split_once('/').ok_or_else(syntax)?;
        let k = k.trim().parse().map_err(|_| syntax())?;
        let m = m.trim().parse().map_err(|_| syntax())?;
        Shard::try_new(k, m)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_samples() {
        for samples in [0u64, 1, 7, 100, 2001] {
            for count in 1..=9 {
                let mut next = 0;
                for index in 0..count {
                    let r = Shard::try_new(index, count).unwrap().range(samples);
                    assert_eq!(r.start, next);
                    assert!(r.end - r.start <= samples / count + 1);
                    next = r.end;
                }
                assert_eq!(next, samples);
            }
        }
    }

    #[test]
    fn parsing() {
        assert_eq!("3/8".parse(), Ok(Shard { index: 3, count: 8 }));
        assert_eq!(
            "8/8".parse::<Shard>(),
            Err(ShardError::Range { index: 8, count: 8 })
        );
        assert_eq!(
            "0/0".parse::<Shard>(),
            Err(ShardError::Range { index: 0, count: 0 })
        );
        assert!(matches!("3".parse::<Shard>(), Err(ShardError::Syntax(_))));
        assert!(matches!(
            "-1/4".parse::<Shard>(),
            Err(ShardError::Syntax(_))
        ));
        assert_eq!(Shard { index: 3, count: 8 }.to_string(), "3/8");
    }
}
