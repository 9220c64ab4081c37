//! The floor of a stream of one-way delays: pairs of (sender's time, arrival minus
//! sender's time), whose least values follow the line of the two clocks' skew while the
//! rest lie above it by however long the link and the host made each wait.

use std::collections::VecDeque;

/// The window is cut into this many blocks of scans, and the floor is fitted through the
/// least delayed scan of each: ten points give the fit's scatter, and so its uncertainty,
/// with eight degrees of freedom.
const FLOOR_BLOCKS: usize = 10;
/// Blocks kept at least when those whose floor rose are set aside: a stretch of a loaded
/// host raises every delay in it, so its blocks' least delays sit above the others' line.
const MIN_FLOOR_BLOCKS: usize = 6;
/// A block's least delay is set aside when it sits above the floor's robust line by more
/// than this many times the blocks' robust scatter (and more than [`FLOOR_NOISE_MS`]).
const RISEN_FLOOR_SIGMAS: f64 = 3.0;
/// The least scatter of the blocks' floors believed, ms: the 1 ms counter and the host's
/// timer put at least this much between them.
const FLOOR_NOISE_MS: f64 = 0.05;

/// The slope of the delays' floor and how uncertain it is. The slope is that of the pairs'
/// lower convex hull (the floor under every pair, as Moon, Skelly and Towsley (1999)
/// estimate a clock's skew from one-way delays) between the window's quarter points; a
/// stretch of scans delayed by a loaded host lies above it and leaves it alone, unless it
/// covers a quarter point. The uncertainty is the standard error of the least-squares line
/// through the least delayed pair of each of [`FLOOR_BLOCKS`] blocks of the window (those
/// whose floor rose set aside), each block's least taken after removing the hull's slope.
/// `None` for too few pairs to fill the blocks.
pub(super) fn floor_slope(pairs: &VecDeque<(f64, f64)>) -> Option<(f64, f64)> {
    if pairs.len() < 3 * FLOOR_BLOCKS {
        return None;
    }
    let slope = hull_slope(pairs)?;
    let floor: Vec<(f64, f64)> = (0..FLOOR_BLOCKS)
        .filter_map(|block| {
            let start = block * pairs.len() / FLOOR_BLOCKS;
            let end = (block + 1) * pairs.len() / FLOOR_BLOCKS;
            pairs
                .range(start..end)
                .min_by(|a, b| (a.1 - slope * a.0).total_cmp(&(b.1 - slope * b.0)))
                .copied()
        })
        .collect();
    let (_, uncertainty) = floor_fit(floor)?;
    Some((slope, uncertainty))
}

/// The slope of the lower convex hull of `pairs` (in increasing x) between the window's
/// first and last quarter points: the secant through the hull's heights there.
fn hull_slope(pairs: &VecDeque<(f64, f64)>) -> Option<f64> {
    // z of (b - a) x (c - a): positive for a left turn.
    let cross = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for &point in pairs {
        match hull.last() {
            // Device time runs back (a counter reset): the pairs before are the window.
            Some(last) if last.0 > point.0 => break,
            Some(last) if last.0 == point.0 => {
                if last.1 <= point.1 {
                    continue;
                }
                hull.pop();
            }
            _ => {}
        }
        while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], point) <= 0.0 {
            hull.pop();
        }
        hull.push(point);
    }
    let (first, last) = (hull.first()?.0, hull.last()?.0);
    let height = |x: f64| {
        let edge = hull.windows(2).find(|edge| edge[1].0 >= x)?;
        let (a, b) = (edge[0], edge[1]);
        Some(a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0))
    };
    let (early, late) = (first + (last - first) / 4.0, last - (last - first) / 4.0);
    (late > early).then_some((height(late)? - height(early)?) / (late - early))
}

/// The slope and standard error of the least-squares line through the blocks' least
/// delays `floor`, those set aside that rise above the floor's robust line (the repeated
/// median's) by more than [`RISEN_FLOOR_SIGMAS`] of its robust scatter, highest first, while
/// more than [`MIN_FLOOR_BLOCKS`] remain.
fn floor_fit(floor: Vec<(f64, f64)>) -> Option<(f64, f64)> {
    let (slope, intercept) = repeated_median_line(&floor)?;
    let rise = |p: &(f64, f64)| p.1 - intercept - slope * p.0;
    let mut deviations: Vec<f64> = floor.iter().map(|p| rise(p).abs()).collect();
    deviations.sort_by(f64::total_cmp);
    // The median absolute deviation as a normal distribution's standard deviation.
    let scatter = (1.4826 * deviations[deviations.len() / 2]).max(FLOOR_NOISE_MS);
    let mut kept = floor;
    kept.sort_by(|a, b| rise(a).total_cmp(&rise(b)));
    while kept.len() > MIN_FLOOR_BLOCKS
        && kept
            .last()
            .is_some_and(|p| rise(p) > RISEN_FLOOR_SIGMAS * scatter)
    {
        kept.pop();
    }
    least_squares_slope(&kept)
}

/// Siegel's repeated-median line through `points` (slope, intercept): the median over the
/// points of the median slope to the others; it stands while fewer than half are off it.
fn repeated_median_line(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let median = |values: &mut Vec<f64>| {
        values.sort_by(f64::total_cmp);
        let n = values.len();
        (n > 0).then(|| (values[(n - 1) / 2] + values[n / 2]) / 2.0)
    };
    let mut slopes: Vec<f64> = points
        .iter()
        .filter_map(|a| {
            let mut to_others: Vec<f64> = points
                .iter()
                .filter(|b| b.0 != a.0)
                .map(|b| (b.1 - a.1) / (b.0 - a.0))
                .collect();
            median(&mut to_others)
        })
        .collect();
    let slope = median(&mut slopes)?;
    let mut intercepts: Vec<f64> = points.iter().map(|p| p.1 - slope * p.0).collect();
    Some((slope, median(&mut intercepts)?))
}

/// The least-squares slope through `points` and its standard error (from the residuals,
/// with n - 2 degrees of freedom); `None` for fewer than three points or all at one x.
fn least_squares_slope(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let mean_x = points.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_y = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = points.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    let slope = sxy / sxx;
    let squares: f64 = points
        .iter()
        .map(|p| (p.1 - mean_y - slope * (p.0 - mean_x)).powi(2))
        .sum();
    Some((slope, (squares / (n - 2.0) / sxx).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::XorShift64;

    #[test]
    fn the_hull_finds_the_floor_under_delays_however_long() {
        // A floor of slope -80e-6 under delays up to 30 ms, every tenth pair on the floor.
        let mut rng = XorShift64::new(3);
        let pairs: VecDeque<(f64, f64)> = (0..1000)
            .map(|k| {
                let x = 100.0 * f64::from(k);
                let wait = if k % 10 == 0 {
                    0.0
                } else {
                    30.0 * rng.uniform()
                };
                (x, 5.0 - 80e-6 * x + wait)
            })
            .collect();
        let (slope, uncertainty) = floor_slope(&pairs).expect("enough pairs");
        assert!((slope + 80e-6).abs() < 1e-12, "slope {slope}");
        assert!(uncertainty < 1e-9, "uncertainty {uncertainty}");
    }

    #[test]
    fn the_repeated_median_stands_while_fewer_than_half_are_off() {
        let points: Vec<(f64, f64)> = (0..10)
            .map(|k| {
                let x = f64::from(k);
                (x, 2.0 + 0.5 * x + if k >= 6 { 40.0 } else { 0.0 })
            })
            .collect();
        let (slope, intercept) = repeated_median_line(&points).expect("a line");
        assert!((slope - 0.5).abs() < 1e-12 && (intercept - 2.0).abs() < 1e-12);
        // The risen blocks are set aside; the six on the line give it exactly.
        let (fitted, error) = floor_fit(points).expect("a fit");
        assert!(
            (fitted - 0.5).abs() < 1e-12 && error < 1e-12,
            "{fitted} +- {error}"
        );
    }
}
