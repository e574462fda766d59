//! How each law and model looks in every sink, in one exhaustive table: the
//! viewer, the SVG plots and the terminal agree, and a new law is one arm
//! here that the compiler asks for.

use crate::damper::DamperKind;

/// What a plotted series is: a law's landing, or the 1-DOF reference drawn
/// beside a 3D landing (grey, whatever its law).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Series {
    Law(DamperKind),
    Reference,
}

/// A series' look: its name in a legend, its short name in a terminal
/// column, its colour (sRGB).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Style {
    pub legend: &'static str,
    pub short: &'static str,
    pub rgb: [u8; 3],
}

impl Series {
    pub const fn style(self) -> Style {
        match self {
            Series::Law(kind) => law(kind),
            Series::Reference => Style {
                legend: "1-DOF",
                short: "1-DOF",
                rgb: [110, 110, 110],
            },
        }
    }
}

/// The look of a law's runs.
pub const fn law(kind: DamperKind) -> Style {
    match kind {
        DamperKind::Mr => Style {
            legend: "skyhook MR",
            short: "MR",
            rgb: [230, 120, 30],
        },
        DamperKind::Passive => Style {
            legend: "passive",
            short: "pas",
            rgb: [40, 120, 220],
        },
        DamperKind::SkyhookContinuous => Style {
            legend: "continuous skyhook",
            short: "skyC",
            rgb: [44, 160, 44],
        },
        DamperKind::ForceLimit => Style {
            legend: "force limit",
            short: "flim",
            rgb: [148, 103, 189],
        },
        DamperKind::PeakMin => Style {
            legend: "peak-minimising",
            short: "pmin",
            rgb: [40, 40, 40],
        },
        DamperKind::Crush => Style {
            legend: "crushable honeycomb",
            short: "crush",
            rgb: [188, 150, 40],
        },
        DamperKind::Custom => Style {
            legend: "custom (Python)",
            short: "cust",
            rgb: [214, 39, 120],
        },
    }
}

/// Leg `leg` of `legs`' shade of a colour: from darker (leg 0) to lighter
/// (the last), so that a reader tells one leg's curve from another's and
/// matches it to its strut and foot, each drawn in the same shade.
pub fn leg_shade([r, g, b]: [u8; 3], leg: usize, legs: usize) -> [u8; 3] {
    let t = if legs <= 1 {
        0.0
    } else {
        2.0 * leg as f64 / (legs - 1) as f64 - 1.0
    };
    // Up to 45% toward black or white: the extremes stay the law's hue.
    let amount = 0.45 * t;
    let shade = |c: u8| {
        let c = f64::from(c);
        let c = if amount < 0.0 {
            c * (1.0 + amount)
        } else {
            c + (255.0 - c) * amount
        };
        c.round() as u8
    };
    [shade(r), shade(g), shade(b)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each leg of a law has its own shade, the middle one near the law's
    /// own colour, none the same as another's for up to sixteen legs.
    #[test]
    fn every_leg_has_its_own_shade() {
        for kind in DamperKind::ALL {
            let rgb = law(kind).rgb;
            for legs in 3..=16 {
                let shades: Vec<[u8; 3]> = (0..legs).map(|i| leg_shade(rgb, i, legs)).collect();
                for (i, a) in shades.iter().enumerate() {
                    assert!(
                        !shades[..i].contains(a),
                        "{kind:?}, {legs} legs: {shades:?}"
                    );
                }
            }
            assert_eq!(leg_shade(rgb, 2, 5), rgb);
        }
    }

    /// Every law can be told apart from every other, and from the
    /// reference, in a legend, a column and a colour.
    #[test]
    fn every_law_has_its_own_look() {
        let mut looks: Vec<Style> = DamperKind::ALL.iter().map(|&k| law(k)).collect();
        looks.push(law(DamperKind::Custom));
        looks.push(Series::Reference.style());
        for (i, a) in looks.iter().enumerate() {
            for b in &looks[..i] {
                assert!(a.legend != b.legend && a.short != b.short && a.rgb != b.rgb);
            }
        }
    }
}
