//! Which piece of a periodic law holds an angle, in O(1): a table of uniform buckets over the
//! revolution gives where to start, and a step or two forward over the breakpoints finishes.
//! The reference path searches the breakpoints from the first; both find the same piece.

use alloc::vec::Vec;
use core::f64::consts::TAU;

/// Bounds of the bucket count: a few per piece, yet a table of at most a few kilobytes however
/// short the shortest piece.
const MIN_BUCKETS: usize = 8;
const MAX_BUCKETS: usize = 1024;

#[derive(Clone, Debug)]
pub(super) struct Breakpoints {
    /// Increasing angles in [0, 2π].
    points: Vec<f64>,
    /// Per bucket, how many points lie below all its angles: those at or below its first angle
    /// less a margin that the rounding of `w × scale` cannot cross (1e-6 of a bucket, where the
    /// rounding is 1e-16 of it), so that the count only ever needs to go up.
    start: Vec<usize>,
    /// Buckets per radian.
    scale: f64,
}

impl Breakpoints {
    /// `points` must be increasing.
    pub(super) fn new(points: Vec<f64>) -> Breakpoints {
        let shortest = points
            .windows(2)
            .map(|pair| pair[1] - pair[0])
            .fold(TAU, f64::min);
        // Two buckets per shortest piece: most angles then start in their own piece.
        let buckets = if shortest > 0.0 {
            libm::ceil(2.0 * TAU / shortest).min(MAX_BUCKETS as f64) as usize
        } else {
            MAX_BUCKETS
        }
        .max(MIN_BUCKETS);
        let scale = buckets as f64 / TAU;
        // One bucket more, for 2π.
        let start = (0..=buckets)
            .map(|b| {
                let below = (b as f64 - 1e-6) / scale;
                points.partition_point(|&point| point <= below)
            })
            .collect();
        Breakpoints {
            points,
            start,
            scale,
        }
    }

    pub(super) fn points(&self) -> &[f64] {
        &self.points
    }

    /// How many points are at or below `w`: the index of the piece holding `w` when the points
    /// are where the pieces after the first begin. O(1) for `w` in [0, 2π].
    #[inline]
    pub(super) fn count_to(&self, w: f64) -> usize {
        // `as` saturates (through i64, which takes fewer instructions than usize); 2π, rounded,
        // lands in the extra bucket, and angles past it lie beyond every point.
        let bucket = (w * self.scale) as i64 as usize;
        let mut k = self.start.get(bucket).copied().unwrap_or(self.points.len());
        while self.points.get(k).is_some_and(|&point| point <= w) {
            k += 1;
        }
        k
    }
}
