//! Labels on the screen of the opening view: where a label lands as the eye of a
//! [`Framing`] sees it, and which of a set of labels can be shown without any two
//! overlapping there.

use nalgebra::{Point3, Vector3};

use super::framing::Framing;

/// A label's height on the screen, in units of the image plane at unit distance: a line
/// of text (about 20 points) in a view about 600 points high spanning about 50 deg.
const LINE_HEIGHT: f64 = 0.035;
/// A character's width on the same scale.
const CHAR_WIDTH: f64 = 0.016;

/// A label's rectangle on the image plane at unit distance: centre and half-sizes.
#[derive(Debug, Clone, Copy)]
struct ScreenBox {
    centre: [f64; 2],
    half: [f64; 2],
}

impl ScreenBox {
    fn overlaps(&self, other: &Self) -> bool {
        (0..2).all(|i| (self.centre[i] - other.centre[i]).abs() < self.half[i] + other.half[i])
    }
}

/// Where `point` lands on the image plane of `framing`'s eye (right, up), or `None`
/// behind the eye.
fn project(framing: &Framing, point: &Point3<f64>) -> Option<[f64; 2]> {
    let sight = framing.sight()?;
    let right = sight.cross(&Vector3::z()).try_normalize(1e-9)?;
    let up = right.cross(&sight);
    let to_point = point - framing.eye_m;
    let depth = to_point.dot(&sight);
    (depth > 1e-6).then(|| [to_point.dot(&right) / depth, to_point.dot(&up) / depth])
}

/// Which of `labels` (each its anchor and text, in order of priority) to show so that no
/// two overlap on the screen of `framing`'s eye: each is kept unless it overlaps one kept
/// before it. Without a framing every label is kept.
pub fn without_overlaps(labels: &[(Point3<f64>, &str)], framing: Option<&Framing>) -> Vec<bool> {
    let Some(framing) = framing else {
        return vec![true; labels.len()];
    };
    let mut kept: Vec<ScreenBox> = Vec::new();
    labels
        .iter()
        .map(|(anchor, text)| {
            let Some(centre) = project(framing, anchor) else {
                return false;
            };
            let screen = ScreenBox {
                centre,
                half: [
                    CHAR_WIDTH * text.chars().count().max(1) as f64 / 2.0,
                    LINE_HEIGHT / 2.0,
                ],
            };
            let free = kept.iter().all(|other| !screen.overlaps(other));
            if free {
                kept.push(screen);
            }
            free
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn framing() -> Framing {
        Framing {
            low_m: Point3::new(-1.0, -1.0, 0.0),
            high_m: Point3::new(1.0, 1.0, 1.0),
            target_m: Point3::origin(),
            eye_m: Point3::new(-3.0, 0.0, 0.0),
            robot_centre_m: Point3::origin(),
        }
    }

    /// A flight of steps seen from the front: each step's label lands just above the last.
    #[test]
    fn labels_that_would_overlap_are_left_out_and_apart_ones_kept() {
        let steps: Vec<(Point3<f64>, &str)> = (0..5)
            .map(|i| {
                (
                    Point3::new(f64::from(i) * 0.08, 0.0, f64::from(i) * 0.02),
                    "step",
                )
            })
            .chain([(Point3::new(0.0, 1.0, 0.0), "wall")])
            .collect();
        let shown = without_overlaps(&steps, Some(&framing()));
        assert!(shown[0], "the first is always shown");
        assert!(
            shown[1..5].iter().any(|kept| !kept),
            "steps 20 mm apart at 3 m overlap: {shown:?}"
        );
        assert!(shown[5], "a label a metre aside is shown: {shown:?}");
        let behind = [(Point3::new(-4.0, 0.0, 0.0), "behind")];
        assert_eq!(without_overlaps(&behind, Some(&framing())), [false]);
        assert_eq!(without_overlaps(&steps, None), [true; 6]);
    }
}
