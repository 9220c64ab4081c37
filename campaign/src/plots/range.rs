//! The value axis's range: over the finite marks of a figure, padded so no mark sits on
//! the frame, and widened around a single value (one run, or every run alike) so the axis
//! still has ticks. NaN and infinities are left out; a figure with nothing finite, or
//! whose values span more than a float holds, has no range, and says why.

use std::ops::Range;

/// Part of the span added above and below.
const PAD: f64 = 0.05;

/// The range over `values`, or why there is none.
pub fn value_range(values: impl IntoIterator<Item = f64>) -> Result<Range<f64>, &'static str> {
    let (low, high) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if low > high {
        return Err("no finite value to plot");
    }
    let pad = if high > low {
        (high - low) * PAD
    } else if low == 0.0 {
        1.0
    } else {
        low.abs() * 2.0 * PAD
    };
    let range = (low - pad)..(high + pad);
    // Past this the axis's arithmetic (the span, the ticks' steps) overflows.
    if !(range.end - range.start).is_finite() || range.start >= range.end {
        return Err("the values span more than a float holds");
    }
    Ok(range)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_pads_the_finite_values_and_widens_a_single_one() {
        let cases: [(&[f64], Range<f64>); 4] = [
            (&[1.0, 3.0, f64::NAN, f64::INFINITY], 0.9..3.1),
            (&[5.0, 5.0], 4.5..5.5),
            (&[0.0], -1.0..1.0),
            (&[-2.0], -2.2..-1.8),
        ];
        for (values, expected) in cases {
            let range = value_range(values.iter().copied()).expect("a range");
            println!("{values:?}: {range:?}");
            assert!(
                (range.start - expected.start).abs() < 1e-12
                    && (range.end - expected.end).abs() < 1e-12,
                "{values:?}: {range:?}, expected {expected:?}"
            );
        }
    }

    #[test]
    fn nothing_finite_or_an_overflowing_span_has_no_range() {
        for values in [
            vec![],
            vec![f64::NAN, f64::NEG_INFINITY],
            vec![-f64::MAX, f64::MAX],
        ] {
            let range = value_range(values.iter().copied());
            println!("{values:?}: {range:?}");
            assert!(range.is_err(), "{values:?}: {range:?}");
        }
    }
}
