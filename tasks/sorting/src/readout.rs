//! Two output fields, one per container: where the robot goes and where it takes the frame.

use controller::Bump;
use sim::packing::one_bump_target;
use sim::task::Target;

use crate::{LEFT, RIGHT};

/// Each output is read as packing's one output (exactly one bump gives a candidate at its
/// centroid, kept if it moved less than `min_change_cm`). With a candidate in both, the robot
/// keeps the one that matches its current target (same container, within the minimum change),
/// else takes the larger amplitude, to-left on a tie: "none when both bump" would leave the robot
/// idle whenever a small and a large frame are free together, and switching between two frames
/// is a withdrawal each time.
pub fn read_out(
    outputs: &[Vec<Bump>],
    previous: Option<Target>,
    min_change_cm: f64,
) -> Option<Target> {
    let candidate = |destination: usize| -> Option<(Target, f64)> {
        let bumps = outputs.get(destination)?;
        let kept = previous
            .filter(|t| t.destination == destination)
            .map(|t| t.p_cm);
        let p_cm = one_bump_target(bumps, kept, min_change_cm)?;
        Some((
            Target { p_cm, destination },
            bumps.first().map_or(0.0, |b| b.amplitude),
        ))
    };
    match (candidate(LEFT), candidate(RIGHT)) {
        (Some((left, _)), None) => Some(left),
        (None, Some((right, _))) => Some(right),
        (None, None) => None,
        (Some((left, a)), Some((right, b))) => {
            let same = |t: Target| {
                previous.is_some_and(|p| {
                    p.destination == t.destination && (p.p_cm - t.p_cm).abs() < min_change_cm
                })
            };
            Some(if same(left) {
                left
            } else if same(right) || b > a {
                right
            } else {
                left
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bump(centroid: f64, amplitude: f64) -> Bump {
        Bump {
            centroid,
            amplitude,
            width: 4.0,
        }
    }

    #[test]
    fn one_output_with_one_bump_names_its_container() {
        let left = read_out(&[vec![bump(10.0, 1.0)], vec![]], None, 1.0).expect("left");
        assert_eq!((left.p_cm, left.destination), (10.0, LEFT));
        let right = read_out(&[vec![], vec![bump(30.0, 1.0)]], None, 1.0).expect("right");
        assert_eq!((right.p_cm, right.destination), (30.0, RIGHT));
        // Two bumps in one field are no target, as packing's read-out.
        assert!(read_out(&[vec![bump(10.0, 1.0), bump(50.0, 1.0)], vec![]], None, 1.0).is_none());
        assert!(read_out(&[vec![], vec![]], None, 1.0).is_none());
    }

    #[test]
    fn with_both_the_current_target_holds_else_the_stronger_bump_wins() {
        let both = [vec![bump(10.0, 1.0)], vec![bump(30.0, 2.0)]];
        let first = read_out(&both, None, 1.0).expect("target");
        assert_eq!(first.destination, RIGHT, "the stronger bump");
        let held = Target {
            p_cm: 10.2,
            destination: LEFT,
        };
        let kept = read_out(&both, Some(held), 1.0).expect("target");
        assert_eq!(
            (kept.p_cm, kept.destination),
            (10.2, LEFT),
            "the current target holds"
        );
        let tie = [vec![bump(10.0, 1.0)], vec![bump(30.0, 1.0)]];
        assert_eq!(read_out(&tie, None, 1.0).expect("tie").destination, LEFT);
    }
}
