//! Variants and their grids.

use serde::{Deserialize, Serialize};

/// The most variants one grid holds.
pub const MAX_VARIANTS: usize = 10_000_000;

/// One variant of a study: the speed it runs at (rpm) and the parameters it overrides, each by
/// its path under the descriptor's `params` (`branch.main.mass`, `branches.3.cam.phase_deg`;
/// docs/model.md, "Parameters"), in the grid's order of parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    pub rpm: f64,
    pub overrides: Vec<(String, f64)>,
}

impl Variant {
    /// The variant's identity in a design database: `rpm=600;branch.main.mass=0.35`, every number
    /// written so that it reads back to the same bits.
    pub fn key(&self) -> String {
        let mut key = format!("rpm={}", self.rpm);
        for (path, value) in &self.overrides {
            key += &format!(";{path}={value}");
        }
        key
    }

    /// The overrides as a JSON object, `{"branch.main.mass":0.35}`.
    pub fn overrides_json(&self) -> String {
        let object: serde_json::Map<String, serde_json::Value> = self
            .overrides
            .iter()
            .map(|(path, value)| (path.clone(), serde_json::Value::from(*value)))
            .collect();
        serde_json::Value::Object(object).to_string()
    }
}

/// Why a grid cannot be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridError {
    #[error("a study needs at least one speed")]
    NoSpeeds,
    #[error("speeds must be positive and finite, not {0} rpm")]
    Speed(f64),
    #[error("`{0}` has no values")]
    NoValues(String),
    #[error("`{path}`: values must be finite, not {value}")]
    Value { path: String, value: f64 },
    #[error("`{0}` is given twice")]
    Repeated(String),
    #[error("{what} has {value} twice")]
    Duplicate { what: String, value: f64 },
    #[error("the grid has more than {MAX_VARIANTS} variants")]
    TooLarge,
}

/// Every combination of the speeds and of the parameters' values: the first parameter varies
/// slowest and the speed fastest, so that each design's speeds come together.
pub fn grid(rpms: &[f64], params: &[(String, Vec<f64>)]) -> Result<Vec<Variant>, GridError> {
    if rpms.is_empty() {
        return Err(GridError::NoSpeeds);
    }
    if let Some(&rpm) = rpms.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
        return Err(GridError::Speed(rpm));
    }
    duplicates("the speeds", rpms)?;
    let mut size = rpms.len();
    for (k, (path, values)) in params.iter().enumerate() {
        if params[..k].iter().any(|(p, _)| p == path) {
            return Err(GridError::Repeated(path.clone()));
        }
        if values.is_empty() {
            return Err(GridError::NoValues(path.clone()));
        }
        if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
            return Err(GridError::Value {
                path: path.clone(),
                value,
            });
        }
        duplicates(&format!("`{path}`"), values)?;
        size = size
            .checked_mul(values.len())
            .filter(|&n| n <= MAX_VARIANTS)
            .ok_or(GridError::TooLarge)?;
    }
    let mut designs: Vec<Vec<(String, f64)>> = vec![Vec::new()];
    for (path, values) in params {
        designs = designs
            .iter()
            .flat_map(|design| {
                values.iter().map(move |&value| {
                    let mut next = design.clone();
                    next.push((path.clone(), value));
                    next
                })
            })
            .collect();
    }
    Ok(designs
        .into_iter()
        .flat_map(|overrides| {
            rpms.iter().map(move |&rpm| Variant {
                rpm,
                overrides: overrides.clone(),
            })
        })
        .collect())
}

/// A value given twice would be one variant run twice, and one row in a design database.
fn duplicates(what: &str, values: &[f64]) -> Result<(), GridError> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.windows(2).find(|pair| pair[0] == pair[1]) {
        Some(pair) => Err(GridError::Duplicate {
            what: what.to_string(),
            value: pair[0],
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_is_every_combination_with_the_speed_fastest() {
        let variants = grid(
            &[600.0, 800.0],
            &[("a".into(), vec![1.0, 2.0]), ("b".into(), vec![0.1])],
        )
        .unwrap();
        let keys: Vec<String> = variants.iter().map(Variant::key).collect();
        assert_eq!(
            keys,
            [
                "rpm=600;a=1;b=0.1",
                "rpm=800;a=1;b=0.1",
                "rpm=600;a=2;b=0.1",
                "rpm=800;a=2;b=0.1"
            ]
        );
        assert_eq!(variants[2].overrides_json(), r#"{"a":2.0,"b":0.1}"#);
    }

    #[test]
    fn keys_keep_every_bit() {
        let value = 0.1 + 0.2;
        let key = Variant {
            rpm: 600.0,
            overrides: vec![("a".into(), value)],
        }
        .key();
        let written: f64 = key.rsplit('=').next().unwrap().parse().unwrap();
        assert_eq!(written.to_bits(), value.to_bits());
    }

    #[test]
    fn bad_grids_say_why() {
        assert_eq!(grid(&[], &[]), Err(GridError::NoSpeeds));
        assert_eq!(grid(&[-1.0], &[]), Err(GridError::Speed(-1.0)));
        assert_eq!(
            grid(&[1.0], &[("a".into(), vec![])]),
            Err(GridError::NoValues("a".into()))
        );
        assert!(matches!(
            grid(&[1.0], &[("a".into(), vec![f64::NAN])]),
            Err(GridError::Value { .. })
        ));
        assert_eq!(
            grid(&[1.0], &[("a".into(), vec![1.0]), ("a".into(), vec![2.0])]),
            Err(GridError::Repeated("a".into()))
        );
        assert!(matches!(
            grid(&[600.0, 600.0], &[]),
            Err(GridError::Duplicate { .. })
        ));
        let many: Vec<f64> = (1..=10_000).map(f64::from).collect();
        assert_eq!(
            grid(&many, &[("a".into(), many.clone())]),
            Err(GridError::TooLarge)
        );
    }
}
