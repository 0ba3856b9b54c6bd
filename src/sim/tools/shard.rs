//! A share of independent work (`--shard K/N`): what one machine of many runs.

use serde::{Deserialize, Serialize};

/// Every N-th unit of work, from the K-th (`--shard K/N`, K from 1): unit i belongs to
/// shard K/N when i mod N = K − 1 (the gain map's cells numbered row by row, i = iy·nx +
/// ix; the comparison's tracks in the order of its learners, then seeds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl Shard {
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    pub fn contains(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    pub fn is_all(&self) -> bool {
        self.n == 1
    }
}

impl Default for Shard {
    fn default() -> Self {
        Shard::ALL
    }
}

/// Parses `K/N` (1 ≤ K ≤ N).
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected K/N, e.g. 1/4"))?;
    let k: usize = k.trim().parse().map_err(|e| format!("K `{k}`: {e}"))?;
    let n: usize = n.trim().parse().map_err(|e| format!("N `{n}`: {e}"))?;
    if n == 0 || k == 0 || k > n {
        return Err(format!("`{s}`: K/N needs 1 ≤ K ≤ N"));
    }
    Ok(Shard { k, n })
}
