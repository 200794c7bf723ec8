//! A chain of minimum-jerk segments through via points, stopping at each (zero velocity there).

use nalgebra::Point3;

use crate::minimum_jerk::MinimumJerk;

/// Segments played back to back from an absolute start time.
#[derive(Debug, Clone)]
pub(crate) struct Path {
    /// Simulation time the first segment starts at, in seconds.
    start: f64,
    /// The segments, each starting where the previous one ended.
    segments: Vec<MinimumJerk>,
    /// Where the path starts (kept for a path without segments).
    from: Point3<f64>,
}

impl Path {
    /// From `from` through `via` (the last is the end), starting at time `start`: `duration`
    /// is shared in proportion to the segments' lengths, so every segment has the same peak
    /// speed, and each is lengthened as needed to keep that speed within `max_speed`.
    pub(crate) fn through(
        start: f64,
        from: Point3<f64>,
        via: &[Point3<f64>],
        duration: f64,
        max_speed: f64,
    ) -> Self {
        let mut ends = Vec::with_capacity(via.len());
        let mut at = from;
        for &point in via {
            // A zero-length segment would only add a pause and a 0/0 share of the duration.
            if point != at {
                ends.push((at, point));
                at = point;
            }
        }
        let total: f64 = ends.iter().map(|(a, b)| (b - a).norm()).sum();
        let segments = ends
            .into_iter()
            .map(|(a, b)| {
                let length = (b - a).norm();
                let share = duration * length / total;
                MinimumJerk::new(
                    a,
                    b,
                    share.max(MinimumJerk::min_duration(length, max_speed)),
                )
            })
            .collect();
        Self {
            start,
            segments,
            from,
        }
    }

    /// The path with one more segment after its end, to `to`, taking `duration` (or longer, to
    /// keep within `max_speed`).
    pub(crate) fn then(mut self, to: Point3<f64>, duration: f64, max_speed: f64) -> Self {
        let at = self.end();
        if to != at {
            let length = (to - at).norm();
            self.segments.push(MinimumJerk::new(
                at,
                to,
                duration.max(MinimumJerk::min_duration(length, max_speed)),
            ));
        }
        self
    }

    /// Where the path is at simulation time `t`.
    pub(crate) fn position(&self, t: f64) -> Point3<f64> {
        let mut local = t - self.start;
        for segment in &self.segments {
            if local < segment.duration {
                return segment.position(local);
            }
            local -= segment.duration;
        }
        self.end()
    }

    /// Where the path ends.
    pub(crate) fn end(&self) -> Point3<f64> {
        self.segments.last().map_or(self.from, |s| s.to)
    }

    /// Whether the path has ended at time `t`, to within half a step of `dt`.
    pub(crate) fn is_done(&self, t: f64, dt: f64) -> bool {
        let duration: f64 = self.segments.iter().map(|s| s.duration).sum();
        t + 0.5 * dt >= self.start + duration
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_at_via_points_and_ends_exactly() {
        let a = Point3::origin();
        let b = Point3::new(0.0, 0.0, 0.3);
        let c = Point3::new(0.6, 0.0, 0.3);
        let path = Path::through(1.0, a, &[b, b, c], 1.5, 10.0);
        assert_eq!(path.segments.len(), 2);
        assert!((path.segments[0].duration - 0.5).abs() < 1e-12);
        assert_eq!(path.position(0.0), a);
        assert!((path.position(1.5) - b).norm() < 1e-12);
        assert_eq!(path.position(2.5), c);
        assert!(path.is_done(2.5, 0.0) && !path.is_done(2.4, 0.0));
    }

    #[test]
    fn slow_enough_for_max_speed() {
        let path = Path::through(
            0.0,
            Point3::origin(),
            &[Point3::new(1.0, 0.0, 0.0)],
            0.1,
            2.0,
        );
        assert!(path.segments[0].peak_speed() <= 2.0 + 1e-12);
    }

    #[test]
    fn empty_path_stays_put() {
        let p = Point3::new(1.0, 2.0, 3.0);
        let path = Path::through(0.0, p, &[p], 1.0, 1.0);
        assert_eq!(path.position(0.3), p);
        assert!(path.is_done(0.0, 0.0));
    }
}
