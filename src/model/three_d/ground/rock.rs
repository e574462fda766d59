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

    /// How far a flat disc (centre, unit normal `axis`, `radius`: the
    /// body's base) is clear of the rock's sphere, negative inside it: the
    /// distance from the sphere's centre to the disc's nearest point, less
    /// the sphere's radius. Where that point is under the ground, the
    /// ground's clearance is the lesser.
    pub fn disc_clearance(&self, centre: Vector, axis: Vector, radius: f64) -> f64 {
        let d = self.centre - centre;
        let radial = d - axis * d.dot(axis);
        let nearest = centre + radial.clamp_length_max(radius);
        (self.centre - nearest).length() - self.sphere_radius_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5 m-high rock of 2 m base radius under a level disc 3.8 m up: the
    /// disc is 1.2 m into it at its top; moved off sideways, clear of it by
    /// the closed form.
    #[test]
    fn a_disc_over_a_rock_is_as_far_from_it_as_its_top() {
        let rock = Rock::new(
            &terrain::Rock {
                x_m: 0.0,
                y_m: 0.0,
                radius_m: 2.0,
                height_m: 5.0,
            },
            0.0,
        );
        let level = rock.disc_clearance(Vector::new(0.0, 0.0, 3.8), Vector::Z, 1.83);
        assert!((level + 1.2).abs() < 1e-12, "{level}");
        // Far off to the side, the rim's nearest point: the sphere (radius
        // 2.9, centre 2.1 m up) is 10 - 1 - 2.9 from a rim 10 m out.
        let side = rock.disc_clearance(Vector::new(11.0, 0.0, 2.1), Vector::Z, 1.0);
        assert!((side - (10.0 - 2.9)).abs() < 1e-12, "{side}");
    }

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
