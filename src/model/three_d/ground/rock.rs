//! A rock on the ground: a spherical cap, its base a circle of radius a on
//! the ground, its top b above the ground at its centre. The cap is part of
//! a sphere of radius (a^2 + b^2) / 2b, so a spherical foot meets it where
//! the line between the two centres crosses it: a closed form, smooth over
//! the whole cap.

use super::Touch;
use super::heightfield::tangents;
use crate::description::terrain;
use parry3d_f64::math::Vector;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rock {
    /// Centre of the cap's sphere (m).
    pub centre: Vector,
    /// Radius of the cap's sphere (m).
    pub sphere_radius_m: f64,
    /// As the scenario gave it.
    pub source: terrain::Rock,
    /// Height of the ground under the rock's centre (m).
    pub base_z_m: f64,
}

impl Rock {
    /// `rock` standing on the ground at height `base_z_m` under its centre.
    pub fn new(rock: &terrain::Rock, base_z_m: f64) -> Rock {
        let (a, b) = (rock.radius_m, rock.height_m);
        let sphere = (a * a + b * b) / (2.0 * b);
        Rock {
            centre: Vector::new(rock.x_m, rock.y_m, base_z_m + b - sphere),
            sphere_radius_m: sphere,
            source: *rock,
            base_z_m,
        }
    }

    /// Where a spherical foot of `radius` centred at `centre` meets the
    /// rock's sphere (its part above the ground is the rock; below, the
    /// ground itself is nearer the foot).
    pub fn touch(&self, centre: Vector, radius: f64) -> Touch {
        let offset = centre - self.centre;
        let dist = offset.length();
        let normal = if dist > 1e-12 {
            offset / dist
        } else {
            Vector::Z
        };
        Touch {
            point: centre - normal * radius,
            normal,
            tangents: tangents(normal),
            depth: radius + self.sphere_radius_m - dist,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cap 1 m across and 0.25 m high: a foot right above it touches its
    /// top, b above the ground; one beside its base edge touches nothing.
    #[test]
    fn a_cap_is_as_wide_and_as_high_as_asked() {
        let source = terrain::Rock {
            x_m: 2.0,
            y_m: -1.0,
            radius_m: 0.5,
            height_m: 0.25,
        };
        let rock = Rock::new(&source, 0.1);
        let top = rock.touch(Vector::new(2.0, -1.0, 0.1 + 0.25 + 0.3), 0.3);
        assert!(
            top.depth.abs() < 1e-12 && top.normal == Vector::Z,
            "{top:?}"
        );
        // The base circle lies on the ground: its rim is on the sphere.
        let rim = Vector::new(2.5, -1.0, 0.1);
        assert!(((rim - rock.centre).length() - rock.sphere_radius_m).abs() < 1e-12);
        let beside = rock.touch(Vector::new(2.9, -1.0, 0.4), 0.3);
        assert!(beside.depth < 0.0, "{beside:?}");
    }
}
