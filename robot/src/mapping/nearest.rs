//! Nearest-neighbour look-up in the target point set: a k-d tree (kiddo's immutable tree)
//! built once per registration and queried once per source point and iteration.
//!
//! The tree is private to the ICP: the rest of the module sees only [`NearestPoints`], so
//! the tree crate can be swapped without touching the registration loop.

use std::num::NonZeroUsize;

use kiddo::leaf_strategies::VecOfArenas;
use kiddo::{Eytzinger, KdTree, SquaredEuclidean};
use nalgebra::Point3;

/// Points per leaf: small, since scan points crowd along lines and a leaf is scanned whole
/// (8 measured fastest on a 683-beam corridor pair, a third faster than kiddo's 32).
const BUCKET: usize = 8;

/// kiddo's immutable layout (as its `ImmutableKdTree`) with small leaves.
type Tree = KdTree<f32, u32, Eytzinger, VecOfArenas<f32, u32, 3, BUCKET>, 3, BUCKET>;

/// The target points in a k-d tree (3-d, squared Euclidean distance, m²).
///
/// The tree holds the points in `f32` (a micrometre within 10 m, twice as many per cache
/// line): it only ranks candidates. Distances are computed again in `f64` from `points_m`.
pub(super) struct NearestPoints {
    tree: Tree,
    points_m: Vec<Point3<f64>>,
}

impl std::fmt::Debug for NearestPoints {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NearestPoints")
            .field("len", &self.points_m.len())
            .finish_non_exhaustive()
    }
}

impl NearestPoints {
    /// The tree over `points_m`, or `None` if it cannot be built (more points than a `u32`
    /// indexes). The caller has checked that the points are finite and not empty.
    pub(super) fn new(points_m: &[Point3<f64>]) -> Option<Self> {
        let entries: Vec<[f32; 3]> = points_m.iter().map(to_f32).collect();
        let tree = Tree::new_from_slice(&entries).ok()?;
        Some(Self {
            tree,
            points_m: points_m.to_vec(),
        })
    }

    /// Index of the point nearest to `query_m` and its squared distance, m², or `None` if
    /// the tree is empty or the answer is not usable (a non-finite distance).
    pub(super) fn nearest(&self, query_m: &Point3<f64>) -> Option<(usize, f64)> {
        if self.points_m.is_empty() {
            return None;
        }
        let found = self
            .tree
            .query(&to_f32(query_m))
            .nearest_one::<SquaredEuclidean<f32>>()
            .execute();
        let index = usize::try_from(found.item).ok()?;
        let distance_sq_m2 = (self.points_m.get(index)? - query_m).norm_squared();
        distance_sq_m2
            .is_finite()
            .then_some((index, distance_sq_m2))
    }

    /// Indices of the (up to) `count` points nearest to `query_m`, nearest first (the
    /// query point itself included when it is in the set); empty for `count` 0.
    pub(super) fn nearest_n(&self, query_m: &Point3<f64>, count: usize) -> Vec<usize> {
        let Some(count) = NonZeroUsize::new(count.min(self.points_m.len())) else {
            return Vec::new();
        };
        self.tree
            .query(&to_f32(query_m))
            .nearest_n::<SquaredEuclidean<f32>>(count)
            .execute()
            .into_iter()
            .filter_map(|found| usize::try_from(found.item).ok())
            .filter(|&index| index < self.points_m.len())
            .collect()
    }

    /// Indices of the points within `radius_m` of `query_m` (the query point itself
    /// included when it is in the set), in no particular order.
    pub(super) fn within(&self, query_m: &Point3<f64>, radius_m: f64) -> Vec<usize> {
        #[allow(clippy::cast_possible_truncation)]
        let radius_sq = (radius_m * radius_m) as f32;
        self.tree
            .query(&to_f32(query_m))
            .within::<SquaredEuclidean<f32>>(radius_sq)
            .unsorted()
            .execute()
            .into_iter()
            .filter_map(|found| usize::try_from(found.item).ok())
            .filter(|&index| index < self.points_m.len())
            .collect()
    }
}

/// `point_m` in the tree's precision.
#[allow(clippy::cast_possible_truncation)]
fn to_f32(point_m: &Point3<f64>) -> [f32; 3] {
    [point_m.x as f32, point_m.y as f32, point_m.z as f32]
}
