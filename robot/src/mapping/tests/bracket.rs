//! Choosing the model scans: brackets, the fallbacks, and nearest-height ties.

use crate::mapping::{Bracket, BracketError, choose_bracket, nearest_height};

/// The bracket, which must be defined.
fn bracket(history_heights_m: &[f64], height_m: f64) -> Bracket {
    choose_bracket(history_heights_m, height_m).unwrap_or_else(|err| panic!("{err}"))
}

/// Asserts `actual` is `Interpolated { lower, upper, r }` with r within 1e-12.
fn assert_interpolated(actual: Bracket, lower: usize, upper: usize, r: f64) {
    match actual {
        Bracket::Interpolated {
            lower: l,
            upper: u,
            r: ratio,
        } if l == lower && u == upper && (ratio - r).abs() < 1e-12 => {}
        other => panic!("expected lower {lower}, upper {upper}, r {r}; got {other:?}"),
    }
}

#[test]
fn the_bracket_takes_the_most_recent_scan_on_each_side() {
    // A sweep while driving: up, then down.
    let history_m = [0.00, 0.10, 0.20, 0.30, 0.34, 0.25, 0.15, 0.05];
    // 0.22: the most recent at or below is index 7 (0.05), not the nearer-in-height 0.20
    // (index 2) or 0.15 (index 6); the most recent above is index 5 (0.25).
    assert_interpolated(
        bracket(&history_m, 0.22),
        7,
        5,
        (0.22 - 0.05) / (0.25 - 0.05),
    );
    assert_interpolated(
        bracket(&history_m, 0.10),
        7,
        6,
        (0.10 - 0.05) / (0.15 - 0.05),
    );
    assert_interpolated(bracket(&history_m, 0.01), 0, 7, 0.01 / 0.05);
    assert_interpolated(bracket(&history_m[..4], 0.25), 2, 3, 0.5);
}

#[test]
fn an_equal_height_is_a_bracket_with_r_zero() {
    let history_m = [0.1, 0.2, 0.3];
    assert_interpolated(bracket(&history_m, 0.2), 1, 2, 0.0);
    assert_interpolated(bracket(&history_m, 0.1), 0, 2, 0.0);
}

#[test]
fn without_a_scan_on_one_side_the_nearest_height_is_the_model() {
    let history_m = [0.1, 0.3, 0.2];
    assert_eq!(bracket(&history_m, 0.05), Bracket::NoBracket { nearest: 0 });
    assert_eq!(bracket(&history_m, 0.34), Bracket::NoBracket { nearest: 1 });
    // Equal to the highest: h1 = h_i but no h2 above it.
    assert_eq!(bracket(&history_m, 0.3), Bracket::NoBracket { nearest: 1 });
}

#[test]
fn the_first_scan_has_no_model() {
    assert_eq!(bracket(&[], 0.2), Bracket::Empty);
    assert_eq!(nearest_height(&[], 0.2), Ok(None));
}

#[test]
fn nearest_height_ties_go_to_the_most_recent() {
    // 0.125 and 0.375 are exactly 0.125 from 0.25 in binary floating point.
    assert_eq!(nearest_height(&[0.125, 0.375], 0.25), Ok(Some(1)));
    assert_eq!(nearest_height(&[0.375, 0.125], 0.25), Ok(Some(1)));
    assert_eq!(nearest_height(&[0.2, 0.1, 0.2, 0.3], 0.2), Ok(Some(2)));
    assert_eq!(nearest_height(&[0.2, 0.1, 0.21, 0.3], 0.2), Ok(Some(0)));
}

#[test]
fn non_finite_heights_are_errors() {
    assert!(matches!(
        choose_bracket(&[0.1, 0.2], f64::NAN),
        Err(BracketError::NonFiniteCurrent { .. })
    ));
    assert!(matches!(
        nearest_height(&[0.1, f64::INFINITY], 0.2),
        Err(BracketError::NonFiniteHistory { index: 1, .. })
    ));
}
