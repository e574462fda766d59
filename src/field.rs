//! One descriptor per numeric input, so that a TOML file and a command-line
//! flag are checked against the same range and named the way the user wrote
//! them.

use crate::error::{InputError, Origin};

/// One end of an allowed range.
#[derive(Debug, Clone, Copy)]
pub enum Bound {
    Open(f64),
    Closed(f64),
    Unbounded,
}

/// A number as a person reads it in a message: 3000 and 0.85 as they
/// are, 1e6 and 1e-300 in exponent form (not 300 digits).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `x` to four significant figures, rounded by `round` (up for a least
/// value a message advises, down for a most, so that the advice holds).
pub fn four_figures(x: f64, round: fn(f64) -> f64) -> String {
    let rounded = |decimals: i32| {
        let scale = 10f64.powi(decimals);
        round(x * scale) / scale
    };
    let mut decimals = (3 - x.abs().log10().floor() as i32).max(0);
    // 99.996 rounds to 100.00: one figure too many.
    if decimals > 0 && rounded(decimals).abs() >= 10f64.powi(4 - decimals) {
        decimals -= 1;
    }
    format!("{:.*}", decimals as usize, rounded(decimals))
}

/// A numeric input: its TOML key, its flag, its unit and its allowed range.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    pub key: &'static str,
    pub flag: &'static str,
    pub unit: &'static str,
    pub min: Bound,
    pub max: Bound,
}

impl Field {
    pub const fn new(key: &'static str, flag: &'static str, unit: &'static str) -> Self {
        Field {
            key,
            flag,
            unit,
            min: Bound::Unbounded,
            max: Bound::Unbounded,
        }
    }

    /// The same range under another name (a CSV column for a TOML key).
    pub const fn keyed(mut self, key: &'static str) -> Self {
        self.key = key;
        self.flag = "";
        self
    }

    pub const fn min(mut self, b: Bound) -> Self {
        self.min = b;
        self
    }

    pub const fn max(mut self, b: Bound) -> Self {
        self.max = b;
        self
    }

    /// The name the user knows this field by, given where the value came from.
    pub fn name(&self, origin: &Origin) -> &'static str {
        match origin {
            Origin::File(_) => self.key,
            Origin::CommandLine => self.flag,
        }
    }

    /// The allowed range, written out, e.g. `0 < mass_kg (kg)`.
    pub fn allowed(&self, origin: &Origin) -> String {
        let name = self.name(origin);
        let lo = match self.min {
            Bound::Open(v) => format!("{} < ", number(v)),
            Bound::Closed(v) => format!("{} <= ", number(v)),
            Bound::Unbounded => String::new(),
        };
        let hi = match self.max {
            Bound::Open(v) => format!(" < {}", number(v)),
            Bound::Closed(v) => format!(" <= {}", number(v)),
            Bound::Unbounded => String::new(),
        };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" ({})", self.unit)
        };
        format!("finite number, {lo}{name}{hi}{unit}")
    }

    fn error(&self, origin: &Origin, problem: String) -> InputError {
        InputError {
            origin: origin.clone(),
            field: self.name(origin).to_string(),
            problem,
            allowed: self.allowed(origin),
        }
    }

    /// Accept `value` if it is finite and inside the range.
    pub fn check(&self, value: f64, origin: &Origin) -> Result<f64, InputError> {
        if !value.is_finite() {
            return Err(self.error(origin, format!("= {value} is not a finite number")));
        }
        let above_min = match self.min {
            Bound::Open(v) => value > v,
            Bound::Closed(v) => value >= v,
            Bound::Unbounded => true,
        };
        let below_max = match self.max {
            Bound::Open(v) => value < v,
            Bound::Closed(v) => value <= v,
            Bound::Unbounded => true,
        };
        if above_min && below_max {
            Ok(value)
        } else {
            Err(self.error(origin, format!("= {} is out of range", number(value))))
        }
    }

    /// Check an optional value; `None` passes.
    pub fn check_opt(
        &self,
        value: Option<f64>,
        origin: &Origin,
    ) -> Result<Option<f64>, InputError> {
        value.map(|v| self.check(v, origin)).transpose()
    }
}

/// A cross-field error (two fields that cannot both hold).
pub fn conflict(origin: &Origin, field: &str, problem: &str, allowed: &str) -> InputError {
    InputError {
        origin: origin.clone(),
        field: field.to_string(),
        problem: problem.to_string(),
        allowed: allowed.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const F: Field = Field::new("mass_kg", "--mass", "kg").min(Bound::Open(0.0));

    #[test]
    fn names_follow_the_origin() {
        let file = Origin::File("v.toml".into());
        let e = F.check(-1.0, &file).unwrap_err();
        assert_eq!(
            e.to_string(),
            "v.toml: mass_kg = -1 is out of range; allowed: finite number, 0 < mass_kg (kg)"
        );
        let e = F.check(f64::NAN, &Origin::CommandLine).unwrap_err();
        assert!(
            e.to_string()
                .contains("--mass = NaN is not a finite number"),
            "{e}"
        );
        assert_eq!(F.check(0.5, &file).unwrap(), 0.5);
        assert!(F.check(0.0, &file).is_err());
    }

    #[test]
    fn four_figures_round_the_way_asked() {
        assert_eq!(four_figures(42723.41, f64::floor), "42723");
        assert_eq!(four_figures(251.327, f64::floor), "251.3");
        assert_eq!(four_figures(0.0099479, f64::ceil), "0.009948");
        assert_eq!(four_figures(1.98996, f64::ceil), "1.990");
        assert_eq!(four_figures(99.99999, f64::round), "100.0");
        assert_eq!(four_figures(1414.2136, f64::round), "1414");
    }
}
