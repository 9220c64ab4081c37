//! Nearest-neighbour look-up in the target point set: a k-d tree (kiddo's immutable tree)
//! built once per registration and queried once per source point and iteration.
//!
//! The tree is private to the ICP: the rest of the module sees only [`NearestPoints`], so
//! the tree crate can be swapped without touching the registration loop.

use std::num::NonZeroUsize;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;

/// The target points in a k-d tree (3-d, squared Euclidean distance, m²).
pub(super) struct NearestPoints {
    tree: ImmutableKdTree<f64, 3>,
    len: usize,
}

impl std::fmt::Debug for NearestPoints {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NearestPoints")
            .field("len", &self.len)
            .finish_non_exhaustive()
    }
}

impl NearestPoints {
    /// The tree over `points_m`, or `None` if it cannot be built (more points than a `u32`
    /// indexes). The caller has checked that the points are finite and not empty.
    pub(super) fn new(points_m: &[Point3<f64>]) -> Option<Self> {
        let entries: Vec<[f64; 3]> = points_m.iter().map(|p| [p.x, p.y, p.z]).collect();
        let tree = ImmutableKdTree::new_from_slice(&entries).ok()?;
        Some(Self {
            tree,
            len: points_m.len(),
        })
    }

    /// Index of the point nearest to `query_m` and its squared distance, m², or `None` if
    /// the tree is empty or the answer is not usable (a non-finite distance).
    pub(super) fn nearest(&self, query_m: &Point3<f64>) -> Option<(usize, f64)> {
        if self.len == 0 {
            return None;
        }
        let found = self
            .tree
            .query(&[query_m.x, query_m.y, query_m.z])
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute();
        let index = usize::try_from(found.item).ok()?;
        (index < self.len && found.distance.is_finite()).then_some((index, found.distance))
    }

    /// Indices of the (up to) `count` points nearest to `query_m`, nearest first (the
    /// query point itself included when it is in the set); empty for `count` 0.
    pub(super) fn nearest_n(&self, query_m: &Point3<f64>, count: usize) -> Vec<usize> {
        let Some(count) = NonZeroUsize::new(count.min(self.len)) else {
            return Vec::new();
        };
        self.tree
            .query(&[query_m.x, query_m.y, query_m.z])
            .nearest_n::<SquaredEuclidean<f64>>(count)
            .execute()
            .into_iter()
            .filter_map(|found| usize::try_from(found.item).ok())
            .filter(|&index| index < self.len)
            .collect()
    }
}
