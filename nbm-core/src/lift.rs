//! Measured lift points: a cam's lift at angles of any spacing over one revolution, as a lift
//! table file gives them (docs/model.md, "Position functions"). The rules the points follow are
//! here, once: the loader checks a file's points with them (and names the line of the point at
//! fault), the runtime checks points built in code with them before fitting its spline.

use alloc::vec::Vec;
use core::f64::consts::TAU;
use core::fmt;

/// The fewest points a lift table file may have: a periodic quintic spline has at least six
/// knots, so that each B-spline of its basis spans no more than one revolution.
pub const MIN_POINTS: usize = 6;

/// The fewest knots of a smoothing spline (as [`MIN_POINTS`]).
pub const MIN_KNOTS: usize = MIN_POINTS;

/// How much larger than the largest spacing between points the gap closing the revolution (from
/// the last point round to the first) may be before the points are taken not to cover it.
pub const MAX_CLOSING_GAP_RATIO: f64 = 2.0;

/// The lift at each of `angles`, fitted by a periodic quintic spline: through every point, or in
/// the least-squares sense with `smoothing`.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftPoints {
    /// Radians, increasing, in [0, 2π); the last may be 2π when it repeats a first point at 0.
    pub angles: Vec<f64>,
    /// Metres, one per angle.
    pub lifts: Vec<f64>,
    pub smoothing: Option<Smoothing>,
}

/// A least-squares fit instead of interpolation: a periodic quintic spline on `knots` uniformly
/// spaced knots (a knot every 360°/knots), fitted to the points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Smoothing {
    pub knots: usize,
}

/// Why points cannot make a lift law; `point` (0-based, in the order given) is the point at
/// fault where there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct PointsError {
    pub point: Option<usize>,
    pub problem: PointsProblem,
}

/// What is wrong with the points. Angles are in radians and lifts in metres; the messages give
/// angles in degrees.
#[derive(Clone, Debug, PartialEq)]
pub enum PointsProblem {
    /// Not as many angles as lifts (points built in code).
    Unpaired {
        angles: usize,
        lifts: usize,
    },
    TooFew {
        count: usize,
        needed: usize,
    },
    TooManyKnots {
        knots: usize,
        points: usize,
    },
    TooFewKnots {
        knots: usize,
    },
    NotFinite,
    /// Outside [0, 2π), or 2π without a point at 0 to repeat.
    OutsideRevolution {
        angle: f64,
    },
    NotIncreasing {
        angle: f64,
        previous: f64,
    },
    /// Interpolation takes one lift per angle: a point at 2π must repeat the one at 0.
    OpenRevolution {
        lift: f64,
        first: f64,
    },
    /// The gap from the last point round to the first is more than [`MAX_CLOSING_GAP_RATIO`]
    /// times the largest spacing between points.
    Uncovered {
        first: f64,
        last: f64,
        spacing: f64,
    },
}

impl fmt::Display for PointsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let degrees = |radians: f64| libm::round(radians.to_degrees() * 1e6) / 1e6;
        match self.problem {
            PointsProblem::Unpaired { angles, lifts } => {
                write!(
                    f,
                    "{angles} angle(s) but {lifts} lift(s): give one lift per angle"
                )
            }
            PointsProblem::TooFew { count, needed } => write!(
                f,
                "{count} point(s); a lift table needs at least {needed} (a periodic quintic \
                 spline has at least {MIN_POINTS} knots)"
            ),
            PointsProblem::TooManyKnots { knots, points } => write!(
                f,
                "smoothing with {knots} knots needs at least as many points, but there are \
                 {points}"
            ),
            PointsProblem::TooFewKnots { knots } => write!(
                f,
                "smoothing with {knots} knot(s); a periodic quintic spline needs at least \
                 {MIN_KNOTS}"
            ),
            PointsProblem::NotFinite => f.write_str("the angle or the lift is not finite"),
            PointsProblem::OutsideRevolution { angle } => write!(
                f,
                "the angle {}° lies outside one revolution: angles run from 0° to below 360° \
                 (360° only to repeat a point at 0°)",
                degrees(angle)
            ),
            PointsProblem::NotIncreasing { angle, previous } => write!(
                f,
                "the angle {}° does not follow the previous one, {}°: angles must increase",
                degrees(angle),
                degrees(previous)
            ),
            PointsProblem::OpenRevolution { lift, first } => write!(
                f,
                "the point at 360° is the one at 0° again, but its lift {lift} m differs from \
                 that one's, {first} m: give the same lift or leave the point out"
            ),
            PointsProblem::Uncovered {
                first,
                last,
                spacing,
            } => write!(
                f,
                "the points run from {}° to {}°, so {}° of the revolution have no point, more \
                 than {MAX_CLOSING_GAP_RATIO} times their largest spacing ({}°): the points \
                 must cover one revolution, 0° to 360° (if the angles are in radians, say \
                 `angle: rad`)",
                degrees(first),
                degrees(last),
                degrees(first + TAU - last),
                degrees(spacing)
            ),
        }
    }
}

impl LiftPoints {
    /// The points that make the law: these, without a last point at 2π when it repeats the one
    /// at 0 for interpolation (a least-squares fit keeps it as a measurement at 0).
    ///
    /// Errors, in the order checked: unpaired lists, a bad knot count, too few points, a point
    /// not finite, outside the revolution or not after the previous one, a last point at 2π
    /// with another lift than the first (interpolation), a revolution the points do not cover.
    pub fn checked(&self) -> Result<(&[f64], &[f64]), PointsError> {
        let fail = |point: Option<usize>, problem| Err(PointsError { point, problem });
        let (angles, lifts) = (&self.angles[..], &self.lifts[..]);
        if angles.len() != lifts.len() {
            return fail(
                None,
                PointsProblem::Unpaired {
                    angles: angles.len(),
                    lifts: lifts.len(),
                },
            );
        }
        let needed = match self.smoothing {
            Some(Smoothing { knots }) if knots < MIN_KNOTS => {
                return fail(None, PointsProblem::TooFewKnots { knots })
            }
            Some(Smoothing { knots }) if knots > angles.len() => {
                return fail(
                    None,
                    PointsProblem::TooManyKnots {
                        knots,
                        points: angles.len(),
                    },
                )
            }
            Some(_) | None => MIN_POINTS,
        };
        for (index, (&angle, &lift)) in angles.iter().zip(lifts).enumerate() {
            if !angle.is_finite() || !lift.is_finite() {
                return fail(Some(index), PointsProblem::NotFinite);
            }
            let repeats_first = angle == TAU && index > 0 && angles[0] == 0.0;
            if !(0.0..TAU).contains(&angle) && !repeats_first {
                return fail(Some(index), PointsProblem::OutsideRevolution { angle });
            }
            if let Some(&previous) = index.checked_sub(1).and_then(|i| angles.get(i)) {
                if angle <= previous {
                    return fail(
                        Some(index),
                        PointsProblem::NotIncreasing { angle, previous },
                    );
                }
            }
        }
        // Strictly increasing from 0, only the last point can be at 2π.
        let closing = angles.len() > 1 && angles[angles.len() - 1] == TAU;
        let distinct = angles.len() - usize::from(closing);
        if distinct < needed {
            return fail(
                None,
                PointsProblem::TooFew {
                    count: distinct,
                    needed,
                },
            );
        }
        let largest = lifts.iter().fold(0.0_f64, |m, y| m.max(libm::fabs(*y)));
        let (first, last) = (lifts[0], lifts[angles.len() - 1]);
        if closing && self.smoothing.is_none() && libm::fabs(last - first) > 1e-9 * largest {
            return fail(
                Some(angles.len() - 1),
                PointsProblem::OpenRevolution { lift: last, first },
            );
        }
        let spacing = angles[..distinct]
            .windows(2)
            .fold(0.0_f64, |m, pair| m.max(pair[1] - pair[0]));
        let (start, end) = (angles[0], angles[distinct - 1]);
        if start + TAU - end > MAX_CLOSING_GAP_RATIO * spacing {
            return fail(
                None,
                PointsProblem::Uncovered {
                    first: start,
                    last: end,
                    spacing,
                },
            );
        }
        let kept = if self.smoothing.is_none() {
            distinct
        } else {
            angles.len()
        };
        Ok((&angles[..kept], &lifts[..kept]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;
    use alloc::vec;

    fn points(degrees: &[f64], smoothing: Option<Smoothing>) -> LiftPoints {
        LiftPoints {
            angles: degrees.iter().map(|d| d.to_radians()).collect(),
            lifts: degrees.iter().map(|d| libm::sin(d.to_radians())).collect(),
            smoothing,
        }
    }

    fn problem(points: &LiftPoints) -> String {
        points.checked().unwrap_err().to_string()
    }

    #[test]
    fn a_point_at_360_repeating_the_first_is_left_out_for_interpolation_only() {
        let mut closed = points(&[0.0, 60.0, 120.0, 180.0, 240.0, 300.0, 360.0], None);
        closed.lifts[6] = closed.lifts[0];
        assert_eq!(closed.checked().unwrap().0.len(), 6);
        closed.lifts[6] = 1.0;
        assert!(problem(&closed).starts_with("the point at 360° is the one at 0° again"));
        closed.smoothing = Some(Smoothing { knots: 6 });
        assert_eq!(closed.checked().unwrap().1.len(), 7);
    }

    #[test]
    fn the_points_must_cover_one_revolution_in_order() {
        let half: Vec<f64> = (0..=180).map(f64::from).collect();
        assert!(problem(&points(&half, None)).starts_with(
            "the points run from 0° to 180°, so 180° of the revolution have no point"
        ));
        let radians: Vec<f64> = (0..360).map(|d| f64::from(d).to_radians()).collect();
        assert!(problem(&points(&radians, None)).contains("say `angle: rad`"));
        let back = points(&[0.0, 60.0, 50.0, 180.0, 240.0, 300.0], None);
        assert_eq!(back.checked().unwrap_err().point, Some(2));
        assert_eq!(
            problem(&back),
            "the angle 50° does not follow the previous one, 60°: angles must increase"
        );
        let beyond = points(&[0.0, 60.0, 120.0, 180.0, 240.0, 400.0], None);
        assert!(problem(&beyond).starts_with("the angle 400° lies outside one revolution"));
        let few = points(&[0.0, 90.0, 180.0, 270.0], None);
        assert!(problem(&few).starts_with("4 point(s); a lift table needs at least 6"));
        let knots = points(
            &[0.0, 60.0, 120.0, 180.0, 240.0, 300.0],
            Some(Smoothing { knots: 8 }),
        );
        assert_eq!(
            problem(&knots),
            "smoothing with 8 knots needs at least as many points, but there are 6"
        );
        let mut nan = points(&[0.0, 60.0, 120.0, 180.0, 240.0, 300.0], None);
        nan.lifts[3] = f64::NAN;
        assert_eq!(nan.checked().unwrap_err().point, Some(3));
        let unpaired = LiftPoints {
            angles: vec![0.0; 6],
            lifts: vec![0.0; 5],
            smoothing: None,
        };
        assert!(problem(&unpaired).starts_with("6 angle(s) but 5 lift(s)"));
    }
}
