//! Units. Everything inside is SI; these convert to the units the study
//! prints (kN, cm, ms) at the edges.

/// Standard gravity used by the study, m/s^2.
pub const GRAVITY: f64 = 9.81;

pub fn kn(newtons: f64) -> f64 {
    newtons / 1e3
}

pub fn cm(metres: f64) -> f64 {
    metres * 1e2
}

pub fn ms(seconds: f64) -> f64 {
    seconds * 1e3
}

/// Springs in series: the leg spring k and the ground spring kg act as one
/// spring of stiffness k kg / (k + kg).
pub fn series_stiffness(k: f64, kg: f64) -> f64 {
    k * kg / (k + kg)
}

/// Relative reduction of `mr` against `passive`, in percent (positive when
/// the MR value is lower).
pub fn reduction_pct(passive: f64, mr: f64) -> f64 {
    (passive - mr) / passive * 100.0
}
