//! Is the lander standing? The static stability margin of a sample, and
//! the outcome of a landing, from its frames (either engine's).
//!
//! The margin is the lander engineer's: the distance from the centre of
//! mass's projection along gravity to the nearest edge of the support
//! polygon (the convex hull of the feet's contact points in the ground),
//! positive inside, negative outside; with one or two feet down the polygon
//! is a point or a segment, and the margin the distance to it, negative.

use super::figures::TIP_OVER_DEG;
use super::{Frame, ThreeDModel};
use smallvec::SmallVec;

// The outcome is a figure of the landing: it lives with the metrics.
pub use crate::metrics::Outcome;

/// Tilt rate under which the body has stopped turning (deg/s).
pub const UPRIGHT_TILT_RATE_DEG_S: f64 = 0.5;
/// Sink rate under which the body has stopped sinking (m/s).
pub const UPRIGHT_SINK_RATE_MPS: f64 = 0.02;
/// Over how long the end's tilt rate is read (s).
const RATE_SPAN_S: f64 = 0.1;

/// How long a landing stays upright before a run until decided stops (s):
/// longer than a strut's rebound, whose turning points pass the rate
/// bounds for an instant.
pub const UPRIGHT_HOLD_S: f64 = 0.5;
/// How often a run until decided looks at its outcome (s).
const DECIDE_EVERY_S: f64 = 0.01;

/// Whether a landing run until decided is over: tipped past the tip-over
/// angle, or upright at every look for [`UPRIGHT_HOLD_S`].
#[derive(Debug, Clone, Default)]
pub struct Decider {
    upright_since_s: Option<f64>,
}

impl Decider {
    /// Look at the landing's samples so far (the last one just taken).
    pub fn decided(&mut self, model: &ThreeDModel, frames: &[Frame]) -> bool {
        let Some(last) = frames.last() else {
            return false;
        };
        if last.tilted_past(TIP_OVER_DEG) {
            return true;
        }
        let every = ((DECIDE_EVERY_S / model.dt_s).round() as usize).max(1);
        if !frames.len().is_multiple_of(every) {
            return false;
        }
        match outcome(model, frames, false, margin(model, last)) {
            Outcome::Upright => {
                let since = *self.upright_since_s.get_or_insert(last.t_s);
                last.t_s - since >= UPRIGHT_HOLD_S
            }
            _ => {
                self.upright_since_s = None;
                false
            }
        }
    }
}

/// The static stability margin of a sample (m); None with no foot down.
pub fn margin(model: &ThreeDModel, frame: &Frame) -> Option<f64> {
    let feet: Points = frame
        .legs
        .iter()
        .filter(|l| l.in_contact)
        .map(|l| {
            let p = l.foot - l.ground_normal * model.foot_radius_m;
            [p.x, p.y]
        })
        .collect();
    if feet.is_empty() {
        return None;
    }
    let com = [frame.com.x, frame.com.y];
    // Feet down in leg order are usually already their own hull: the
    // sort and the chain then only find the same edges again.
    Some(match in_convex_position(&feet) {
        Some(true) => signed_distance(&feet, com),
        Some(false) => {
            let mut ccw = feet;
            ccw.reverse();
            signed_distance(&ccw, com)
        }
        None => signed_distance(&convex_hull(feet), com),
    })
}

/// Whether three or more points, taken in their order, are the corners of
/// a convex polygon with every other point strictly inside each edge's
/// line: counter-clockwise (`Some(true)`) or clockwise (`Some(false)`);
/// `None` otherwise (fewer points, a point on or past an edge's line, or a
/// polygon that crosses itself). The hull of such points is the points
/// themselves, edge for edge, so the margin over them is the chain's (to
/// the bit, unless three of them are in line to rounding, where the chain
/// may drop the middle one).
fn in_convex_position(p: &[[f64; 2]]) -> Option<bool> {
    let n = p.len();
    if n < 3 {
        return None;
    }
    let side = |a: [f64; 2], b: [f64; 2], q: [f64; 2]| {
        (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
    };
    let (mut left, mut right) = (true, true);
    for i in 0..n {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let (a, b) = (p[i], p[j]);
        for (k, &q) in p.iter().enumerate() {
            if k == i || k == j {
                continue;
            }
            let s = side(a, b, q);
            left &= s > 0.0;
            right &= s < 0.0;
        }
        if !left && !right {
            return None;
        }
    }
    Some(left)
}

/// How the landing ended, from its last samples and the margin of the last
/// (`margin`): `tipped` past the tip-over angle; `upright` with the margin
/// positive and the tilt and sink rates under their bounds; `tipping` with
/// the margin negative and the tilt growing; else `moving`, which is also a
/// body with no foot down (bounced off the ground at 30 m/s, level: its
/// tilt's drift of a hundredth of a degree was called tipping).
pub fn outcome(
    model: &ThreeDModel,
    frames: &[Frame],
    tipped: bool,
    margin: Option<f64>,
) -> Outcome {
    if tipped {
        return Outcome::Tipped;
    }
    if frames.len() < 2 {
        return Outcome::Moving;
    }
    let back = ((RATE_SPAN_S / model.dt_s).round() as usize).clamp(1, frames.len() - 1);
    let (before, last) = (&frames[frames.len() - 1 - back], &frames[frames.len() - 1]);
    let span = (last.t_s - before.t_s).max(model.dt_s);
    let tilt_rate = (last.tilt_deg() - before.tilt_deg()) / span;
    let sink_rate = last.com_velocity.z.abs();
    match margin {
        Some(m)
            if m > 0.0
                && tilt_rate.abs() < UPRIGHT_TILT_RATE_DEG_S
                && sink_rate < UPRIGHT_SINK_RATE_MPS =>
        {
            Outcome::Upright
        }
        Some(m) if m < 0.0 && tilt_rate > 0.0 => Outcome::Tipping,
        _ => Outcome::Moving,
    }
}

/// Points in the plane: the feet down, or their hull; on the stack for up
/// to eight legs (a sample's margin is formed every step).
type Points = SmallVec<[[f64; 2]; 8]>;

/// The convex hull of points in the plane, counter-clockwise (Andrew's
/// monotone chain); one or two points stay as they are.
fn convex_hull(mut p: Points) -> Points {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull = Points::new();
    // The lower chain left to right, then the upper one back.
    let chain = |hull: &mut Points, pass: &mut dyn Iterator<Item = [f64; 2]>| {
        let start = hull.len();
        for q in pass {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    };
    chain(&mut hull, &mut p.iter().copied());
    chain(&mut hull, &mut p.iter().rev().copied());
    hull
}

/// Squared distance from `c` to the segment a-b (the root is taken once,
/// of the nearest edge's: a margin is formed every sample).
fn to_segment_squared(c: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 {
        (((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (x, y) = (c[0] - a[0] - t * dx, c[1] - a[1] - t * dy);
    x * x + y * y
}

/// Signed distance from `c` to the edge of a counter-clockwise convex
/// polygon: positive inside; a point or a segment has no inside.
fn signed_distance(hull: &[[f64; 2]], c: [f64; 2]) -> f64 {
    let edges = (0..hull.len()).map(|i| (hull[i], hull[(i + 1) % hull.len()]));
    let nearest = edges
        .clone()
        .map(|(a, b)| to_segment_squared(c, a, b))
        .fold(f64::INFINITY, f64::min)
        .sqrt();
    let inside = hull.len() >= 3
        && edges
            .into_iter()
            .all(|(a, b)| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0);
    if inside { nearest } else { -nearest }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side 2 about the origin: the centre is 1 inside; a point
    /// 0.5 past an edge is 0.5 outside; two feet make a segment, and the
    /// margin is the distance to it, negative.
    #[test]
    fn the_margin_of_a_square_a_point_outside_and_a_segment() {
        let square = convex_hull(
            vec![
                [1.0, 1.0],
                [-1.0, 1.0],
                [-1.0, -1.0],
                [1.0, -1.0],
                [0.0, 0.5],
            ]
            .into(),
        );
        assert_eq!(square.len(), 4, "{square:?}");
        assert!((signed_distance(&square, [0.0, 0.0]) - 1.0).abs() < 1e-15);
        assert!((signed_distance(&square, [1.5, 0.0]) + 0.5).abs() < 1e-15);
        let pair = convex_hull(vec![[1.0, 0.0], [-1.0, 0.0]].into());
        assert!((signed_distance(&pair, [0.0, 0.25]) + 0.25).abs() < 1e-15);
    }

    /// Feet in leg order that are their own hull (3 to 8 legs, a splayed
    /// stance jittered, either way round) give the chain's margin to the
    /// bit, inside and out; out of order (a bowtie), with a foot inside the
    /// others, or in line, they are not taken as a hull.
    #[test]
    fn feet_in_leg_order_are_their_own_hull_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(25);
        let mut taken = 0;
        for _ in 0..2000 {
            let n = rng.random_range(3..=8);
            let turn = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let feet: Points = (0..n)
                .map(|i| {
                    let a = turn * std::f64::consts::TAU * (i as f64 + rng.random_range(-0.2..0.2))
                        / n as f64;
                    let r = rng.random_range(4.0..6.0);
                    [r * a.cos() + 0.3, r * a.sin() - 0.1]
                })
                .collect();
            let com = [rng.random_range(-7.0..7.0), rng.random_range(-7.0..7.0)];
            let chain = signed_distance(&convex_hull(feet.clone()), com);
            let fast = match in_convex_position(&feet) {
                Some(true) => signed_distance(&feet, com),
                Some(false) => {
                    signed_distance(&feet.iter().rev().copied().collect::<Points>(), com)
                }
                None => continue,
            };
            taken += 1;
            assert_eq!(fast.to_bits(), chain.to_bits(), "{feet:?} {com:?}");
            assert_eq!(in_convex_position(&feet), Some(turn > 0.0));
        }
        // A jittered stance of three to eight legs is convex most times.
        assert!(taken > 1500, "{taken}");
        let bowtie = [[1.0, 1.0], [-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0]];
        assert_eq!(in_convex_position(&bowtie), None);
        let inside = [
            [1.0, 1.0],
            [-1.0, 1.0],
            [0.0, 0.5],
            [-1.0, -1.0],
            [1.0, -1.0],
        ];
        assert_eq!(in_convex_position(&inside), None);
        let in_line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert_eq!(in_convex_position(&in_line), None);
        assert_eq!(in_convex_position(&[[0.0, 0.0], [1.0, 0.0]]), None);
    }
}
