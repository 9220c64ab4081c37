//! The voxels a ray crosses, in order (Amanatides and Woo, "A fast voxel traversal
//! algorithm for ray tracing", Eurographics 1987).

use std::ops::ControlFlow;

use nalgebra::{Point3, Vector3};

/// A regular grid of `dims` voxels of edge `voxel_m` from `origin_m` (its lowest corner).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Grid {
    pub origin_m: Point3<f64>,
    pub voxel_m: f64,
    pub dims: [usize; 3],
}

impl Grid {
    /// The voxel holding `point`, if it is inside the grid.
    pub fn voxel_of(&self, point: &Point3<f64>) -> Option<[usize; 3]> {
        let local = (point - self.origin_m) / self.voxel_m;
        let mut voxel = [0; 3];
        for axis in 0..3 {
            let cell = local[axis].floor();
            if !(cell >= 0.0 && cell < self.dims[axis] as f64) {
                return None;
            }
            voxel[axis] = cell as usize;
        }
        Some(voxel)
    }

    /// `voxel`'s place in a row-major (x fastest) array of the grid's voxels.
    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        (k * self.dims[1] + j) * self.dims[0] + i
    }

    /// The voxels within `reach` of `voxel` along every axis (itself included) that lie in
    /// the grid.
    pub fn neighbours(
        &self,
        voxel: [usize; 3],
        reach: usize,
    ) -> impl Iterator<Item = [usize; 3]> + '_ {
        let span = move |axis: usize| {
            voxel[axis].saturating_sub(reach)..=(voxel[axis] + reach).min(self.dims[axis] - 1)
        };
        span(2).flat_map(move |k| span(1).flat_map(move |j| span(0).map(move |i| [i, j, k])))
    }

    /// The centre of `voxel`, m.
    pub fn centre_of(&self, voxel: [usize; 3]) -> Point3<f64> {
        self.origin_m + Vector3::from(voxel.map(|cell| (cell as f64 + 0.5) * self.voxel_m))
    }

    /// Calls `visit` with every voxel the segment from `from` along the unit `direction`
    /// for `length_m` crosses inside the grid, in order, with the distance from `from` at
    /// which the segment leaves it; stops where `visit` breaks.
    pub fn walk<B>(
        &self,
        from: &Point3<f64>,
        direction: &Vector3<f64>,
        length_m: f64,
        mut visit: impl FnMut([usize; 3], f64) -> ControlFlow<B>,
    ) -> Option<B> {
        let size = Vector3::from(self.dims.map(|cells| cells as f64 * self.voxel_m));
        let local = from - self.origin_m;
        // Clip the segment to the grid's box (slabs).
        let (mut t_in, mut t_out) = (0.0_f64, length_m);
        for axis in 0..3 {
            if direction[axis].abs() < 1e-12 {
                if local[axis] < 0.0 || local[axis] >= size[axis] {
                    return None;
                }
                continue;
            }
            let a = (0.0 - local[axis]) / direction[axis];
            let b = (size[axis] - local[axis]) / direction[axis];
            t_in = t_in.max(a.min(b));
            t_out = t_out.min(a.max(b));
        }
        if t_in >= t_out || t_in.is_nan() || t_out.is_nan() {
            return None;
        }
        let start = local + direction * (t_in + 1e-9);
        let mut voxel = [0_i64; 3];
        let mut step = [0_i64; 3];
        let mut t_max = [f64::INFINITY; 3];
        let mut t_delta = [f64::INFINITY; 3];
        for axis in 0..3 {
            let cell = (start[axis] / self.voxel_m)
                .floor()
                .clamp(0.0, self.dims[axis] as f64 - 1.0);
            voxel[axis] = cell as i64;
            if direction[axis] > 1e-12 {
                step[axis] = 1;
                t_max[axis] = t_in + ((cell + 1.0) * self.voxel_m - start[axis]) / direction[axis];
                t_delta[axis] = self.voxel_m / direction[axis];
            } else if direction[axis] < -1e-12 {
                step[axis] = -1;
                t_max[axis] = t_in + (cell * self.voxel_m - start[axis]) / direction[axis];
                t_delta[axis] = -self.voxel_m / direction[axis];
            }
        }
        loop {
            let axis = (0..3)
                .min_by(|&a, &b| t_max[a].total_cmp(&t_max[b]))
                .unwrap_or(0);
            let leaves_m = t_max[axis].min(t_out);
            let cell = voxel.map(|index| index as usize);
            if let ControlFlow::Break(found) = visit(cell, leaves_m) {
                return Some(found);
            }
            if t_max[axis] >= t_out {
                return None;
            }
            voxel[axis] += step[axis];
            if voxel[axis] < 0 || voxel[axis] >= self.dims[axis] as i64 {
                return None;
            }
            t_max[axis] += t_delta[axis];
        }
    }
}
