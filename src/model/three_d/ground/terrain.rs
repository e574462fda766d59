//! The ground's shape under the feet: a plane (flat or sloped) or a
//! heightfield, with rocks on it. Each foot meets the terrain where it is
//! deepest in: one contact per foot, on the plane, the heightfield or a
//! rock, whichever the foot is furthest into.

use super::heightfield::{HeightMap, clear};
use super::{Plane, Rock, Touch, disc_lowest};
use crate::description::terrain;
use crate::error::Error;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

/// What the feet stand on.
#[derive(Debug, Clone, PartialEq)]
pub enum Base {
    Plane(Plane),
    Heightfield(Box<HeightMap>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    pub base: Base,
    pub rocks: Vec<Rock>,
}

impl Terrain {
    /// Flat or sloped ground and nothing on it.
    pub fn plane(plane: Plane) -> Terrain {
        Terrain {
            base: Base::Plane(plane),
            rocks: Vec::new(),
        }
    }

    /// The scenario's `[terrain]` over `plane`: its heightfield (read from
    /// its file) instead of the plane, and its rocks on whichever it is.
    pub fn new(plane: Plane, spec: &terrain::Terrain) -> Result<Terrain, Error> {
        let base = match spec.heightfield()? {
            None => Base::Plane(plane),
            Some(grid) => Base::Heightfield(Box::new(HeightMap::new(grid))),
        };
        let mut t = Terrain {
            base,
            rocks: Vec::new(),
        };
        for (i, r) in spec.rocks.iter().enumerate() {
            let Some(z) = t.height_at(r.x_m, r.y_m) else {
                return Err(t.off_grid(&format!("terrain.rock[{i}]"), r.x_m, r.y_m));
            };
            t.rocks.push(Rock::new(r, z));
        }
        Ok(t)
    }

    /// The plane under the feet, if the ground is one with nothing on it.
    pub fn as_plane(&self) -> Option<&Plane> {
        match (&self.base, self.rocks.is_empty()) {
            (Base::Plane(p), true) => Some(p),
            _ => None,
        }
    }

    /// The height of the ground (not of a rock) at (x, y); None off the
    /// heightfield.
    pub fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        match &self.base {
            Base::Plane(p) => Some(p.height_at(x, y)),
            Base::Heightfield(h) => h.height_at(x, y),
        }
    }

    /// Whether the ground goes on under (x, y): a plane does everywhere, a
    /// heightfield over its grid.
    pub fn covers(&self, p: Vector) -> bool {
        match &self.base {
            Base::Plane(_) => true,
            Base::Heightfield(h) => h.covers(p),
        }
    }

    /// The error for `what` at (x, y), off the heightfield's grid.
    pub fn off_grid(&self, what: &str, x: f64, y: f64) -> Error {
        let extent = match &self.base {
            Base::Heightfield(h) => h.extent,
            Base::Plane(_) => unreachable!("a plane covers every point"),
        };
        Error::Usage(format!(
            "{what} at (x, y) = ({x:.3}, {y:.3}) m is off the heightfield, which covers x from \
             {} to {} m and y from {} to {} m: widen the grid (more heights, or a larger \
             spacing_m) or move its origin_m",
            extent[0], extent[1], extent[2], extent[3]
        ))
    }

    /// How far the lowest point of a disc (the body's base: `centre`, its
    /// `axis`, `radius`) is above the ground (m), along the plane's normal
    /// or, on a heightfield, straight up from the grid's height under it
    /// (its rim's lowest point, or a point of its face over relief that
    /// rises nearer), and clear of every rock (negative: into the ground or
    /// a rock); None off the grid.
    ///
    /// Exact where it is under `at_most`; at or over it, any value no less
    /// (a caller that takes the least over a landing, or asks whether the
    /// disc is within a margin, cannot tell): the grid under the face is
    /// searched only for what could come nearer.
    pub fn disc_clearance(
        &self,
        centre: Vector,
        axis: Vector,
        radius: f64,
        at_most: f64,
    ) -> Option<f64> {
        let up = match &self.base {
            Base::Plane(p) => p.normal,
            Base::Heightfield(_) => Vector::Z,
        };
        let lowest = disc_lowest(centre, axis, radius, -up);
        let ground = match &self.base {
            Base::Plane(p) => Some(lowest.dot(p.normal)),
            Base::Heightfield(h) => h.height_at(lowest.x, lowest.y).map(|z| {
                let rim = lowest.z - z;
                // Relief under the face (a boulder under the base's centre)
                // can come nearer than the rim's lowest point.
                if h.is_planar() {
                    rim
                } else {
                    h.under_disc(centre, axis, radius, rim.min(at_most))
                        .map_or(rim, |(_, gap)| gap)
                }
            }),
        };
        let rocks = self
            .rocks
            .iter()
            .map(|r| r.disc_clearance(centre, axis, radius))
            .fold(f64::INFINITY, f64::min);
        ground.map(|g| g.min(rocks))
    }

    /// The least clearance of `discs` (each `(centre, axis, radius)`, as
    /// [`disc_clearance`](Self::disc_clearance)), exact; INFINITY with none
    /// over the ground. Over relief, the grid under a face is searched only
    /// for discs whose lowest point less the grid's top is under the least
    /// found so far, lowest first: a landing's samples near its least.
    pub fn least_disc_clearance(&self, discs: &[(Vector, Vector, f64)]) -> f64 {
        let rims = |at_most: f64| {
            move |&(c, a, r): &(Vector, Vector, f64)| self.disc_clearance(c, a, r, at_most)
        };
        // The rims and the rocks alone (nothing is nearer than -inf).
        let mut least = discs
            .iter()
            .filter_map(rims(f64::NEG_INFINITY))
            .fold(f64::INFINITY, f64::min);
        let Base::Heightfield(grid) = &self.base else {
            return least;
        };
        if grid.is_planar() {
            return least;
        }
        let top = grid.top_m();
        let mut order: Vec<(f64, usize)> = discs
            .iter()
            .enumerate()
            .map(|(k, &(c, a, r))| (disc_lowest(c, a, r, -Vector::Z).z - top, k))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (below, k) in order {
            if below >= least {
                break;
            }
            if let Some(gap) = rims(least)(&discs[k]) {
                least = least.min(gap);
            }
        }
        least
    }

    /// The ground's parts as colliders' shapes and where each sits, for an
    /// engine with a collision pipeline: the plane as a half-space, the
    /// heightfield's grid, each rock as its cap's sphere.
    pub fn shapes(&self) -> Vec<(SharedShape, Pose)> {
        let base = match &self.base {
            Base::Plane(p) => (SharedShape::halfspace(p.normal), Pose::IDENTITY),
            Base::Heightfield(h) => h.shape(),
        };
        std::iter::once(base)
            .chain(self.rocks.iter().map(|r| {
                (
                    SharedShape::ball(r.sphere_radius_m),
                    Pose::from_translation(r.centre),
                )
            }))
            .collect()
    }

    /// Where a spherical foot of `radius` centred at `centre` meets the
    /// ground. Off a heightfield's grid there is no ground: the foot is
    /// clear (the landing stops there and says so). `reach` is how far
    /// clear of the foot a heightfield is looked for: more than the foot
    /// moves in a step.
    #[inline]
    pub fn touch(&self, centre: Vector, radius: f64, reach: f64) -> Touch {
        let mut touch = match &self.base {
            Base::Plane(p) => p.touch(centre, radius),
            Base::Heightfield(h) if h.covers(centre) => h.touch(centre, radius, reach),
            Base::Heightfield(_) => clear(centre, radius, reach),
        };
        for rock in &self.rocks {
            let on_rock = rock.touch(centre, radius);
            if on_rock.depth > touch.depth {
                touch = on_rock;
            }
        }
        touch
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat heightfield is the flat plane, to rounding: the same touch
    /// for feet above, on and into it, anywhere on the grid.
    #[test]
    fn a_flat_heightfield_is_flat_ground() {
        let grid = terrain::Heightfield {
            spacing_m: 0.5,
            origin_m: None,
            heights_m: vec![vec![0.0; 21]; 17],
        };
        let flat = Terrain {
            base: Base::Heightfield(Box::new(HeightMap::new(std::sync::Arc::new(grid)))),
            rocks: Vec::new(),
        };
        for (x, y, z) in [(0.0, 0.0, 0.3), (1.23, -3.1, 0.25), (-4.9, 3.9, 0.5)] {
            let c = Vector::new(x, y, z);
            let (a, b) = (flat.touch(c, 0.3, 0.3), Plane::FLAT.touch(c, 0.3));
            assert!((a.depth - b.depth).abs() < 1e-12, "{a:?} {b:?}");
            assert!((a.point - b.point).length() < 1e-12, "{a:?} {b:?}");
            assert!((a.normal - b.normal).length() < 1e-12, "{a:?} {b:?}");
            for (ta, tb) in a.tangents.iter().zip(b.tangents) {
                assert!((*ta - tb).length() < 1e-12, "{a:?} {b:?}");
            }
        }
        assert!(!flat.covers(Vector::new(5.1, 0.0, 0.0)));
        let off = flat.touch(Vector::new(5.1, 0.0, 0.2), 0.3, 0.1);
        assert_eq!(off.depth, -0.1);
    }

    /// A landing's least clearance, searched only under the samples that
    /// could come nearer, is the least of every sample's exact one: discs
    /// sinking, rising and tilting over bumps, the least found anywhere in
    /// the sequence.
    #[test]
    fn the_least_clearance_skips_no_sample_that_could_be_it() {
        let n = 41;
        let at = |k: usize| -5.0 + 0.25 * k as f64;
        let grid = terrain::Heightfield {
            spacing_m: 0.25,
            origin_m: Some([-5.0, -5.0]),
            heights_m: (0..n)
                .map(|j| {
                    (0..n)
                        .map(|i| 0.3 * (2.3 * at(i)).sin() * (1.9 * at(j)).cos())
                        .collect()
                })
                .collect(),
        };
        let bumps = Terrain {
            base: Base::Heightfield(Box::new(HeightMap::new(std::sync::Arc::new(grid)))),
            rocks: Vec::new(),
        };
        for phase in [0.0, 1.0, 2.5] {
            let discs: Vec<(Vector, Vector, f64)> = (0..300)
                .map(|k| {
                    let t = k as f64 / 300.0;
                    let tilt = 0.3 * (7.0 * t + phase).sin();
                    let axis = Vector::new(tilt.sin(), 0.0, tilt.cos());
                    let centre =
                        Vector::new(2.0 * t - 1.0, 0.5, 0.8 - (3.0 * t + phase).sin() * 0.6);
                    (centre, axis, 1.5)
                })
                .collect();
            let every = discs
                .iter()
                .filter_map(|&(c, a, r)| bumps.disc_clearance(c, a, r, f64::INFINITY))
                .fold(f64::INFINITY, f64::min);
            let rims = discs
                .iter()
                .filter_map(|&(c, a, r)| bumps.disc_clearance(c, a, r, f64::NEG_INFINITY))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(bumps.least_disc_clearance(&discs), every, "phase {phase}");
            // The face's relief is what sets it: the rims alone say more.
            assert!(
                every < rims - 1e-3,
                "phase {phase}: {every} against the rims' {rims}"
            );
        }
    }
}
