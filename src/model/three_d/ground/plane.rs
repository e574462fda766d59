//! The ground's surface: a plane through the origin, flat or sloped. The
//! normal law (`contact`, `series`) says how hard the ground pushes back;
//! the surface says where a foot meets it, and in which directions the
//! normal force and friction act.

use super::Touch;
use parry3d_f64::math::Vector;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal, out of the ground.
    pub normal: Vector,
    /// The plane's tangents: downhill first (x on flat ground), then across.
    pub tangents: [Vector; 2],
}

impl Plane {
    /// Flat ground, z = 0.
    pub const FLAT: Plane = Plane {
        normal: Vector::Z,
        tangents: [Vector::X, Vector::Y],
    };

    /// Ground sloping down at `slope_deg` toward azimuth `azimuth_deg`
    /// (from leg 0, as a tilt's azimuth); a slope of 0 is [`Plane::FLAT`]
    /// to the bit, whatever the azimuth.
    pub fn sloped(slope_deg: f64, azimuth_deg: f64) -> Plane {
        if slope_deg == 0.0 {
            return Plane::FLAT;
        }
        let (s, c) = slope_deg.to_radians().sin_cos();
        let (sa, ca) = azimuth_deg.to_radians().sin_cos();
        let downhill = Vector::new(ca, sa, 0.0);
        let normal = downhill * s + Vector::Z * c;
        let along = downhill * c - Vector::Z * s;
        Plane {
            normal,
            tangents: [along, normal.cross(along)],
        }
    }

    /// The plane's height at (x, y) (m): it passes through the origin.
    #[inline]
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        -(self.normal.x * x + self.normal.y * y) / self.normal.z
    }

    /// Where a spherical foot of `radius` centred at `centre` meets the
    /// plane: its point nearest the plane, and how deep it is in.
    #[inline]
    pub fn touch(&self, centre: Vector, radius: f64) -> Touch {
        Touch {
            point: centre - self.normal * radius,
            normal: self.normal,
            tangents: self.tangents,
            depth: radius - centre.dot(self.normal),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slope_is_a_turned_plane() {
        let p = Plane::sloped(30.0, 90.0);
        let [along, across] = p.tangents;
        for (a, b) in [(p.normal, along), (p.normal, across), (along, across)] {
            assert!(a.dot(b).abs() < 1e-15);
        }
        // Downhill is toward +y, and goes down at 30 degrees.
        assert!((along.z + 0.5).abs() < 1e-15 && along.y > 0.0, "{along:?}");
        assert!((p.normal.length() - 1.0).abs() < 1e-15);
        // A point 1 m uphill of the origin, on the ground, is touching.
        let uphill = -along;
        let t = p.touch(uphill + p.normal * 0.3, 0.3);
        assert!(t.depth.abs() < 1e-15, "{}", t.depth);
        assert!((p.height_at(uphill.x, uphill.y) - uphill.z).abs() < 1e-15);
        assert_eq!(Plane::sloped(0.0, 37.0), Plane::FLAT);
    }
}
