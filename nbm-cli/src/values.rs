//! The checks of option values, run by clap as it parses: each message says what the value
//! must be, and clap puts the option and the value in front of it.

use nbm_runtime::ContactLaw;

fn number(text: &str) -> Result<f64, String> {
    let x: f64 = text.parse().map_err(|_| "not a number".to_string())?;
    // Digits that overflow read as infinity: say so rather than call them infinite.
    if x.is_infinite() && text.bytes().any(|b| b.is_ascii_digit()) {
        return Err("beyond the range of a 64-bit float (about 1.8e308)".to_string());
    }
    Ok(x)
}

/// A whole number, in digits or in exponent form (`1e4`); one beyond `usize` saturates, for the
/// caller's bound to refuse.
fn whole(text: &str) -> Result<usize, String> {
    if let Ok(count) = text.parse::<usize>() {
        return Ok(count);
    }
    match number(text) {
        Ok(x) if x >= 0.0 && x.fract() == 0.0 => Ok(x as usize),
        Err(e) if e.starts_with("beyond") => Err(e),
        _ => Err("not a whole number".to_string()),
    }
}

pub fn finite(text: &str) -> Result<f64, String> {
    Some(number(text)?)
        .filter(|x| x.is_finite())
        .ok_or_else(|| "must be finite".to_string())
}

pub fn positive(text: &str) -> Result<f64, String> {
    Some(number(text)?)
        .filter(|&x| x > 0.0 && x.is_finite())
        .ok_or_else(|| "must be positive and finite".to_string())
}

pub fn non_negative(text: &str) -> Result<f64, String> {
    Some(number(text)?)
        .filter(|&x| x >= 0.0 && x.is_finite())
        .ok_or_else(|| "must be non-negative and finite".to_string())
}

/// A number of revolutions: positive, fractions allowed, at most the runtime's cap.
pub fn revolutions(text: &str) -> Result<f64, String> {
    use nbm_runtime::simulate::MAX_REVOLUTIONS;
    Some(positive(text)?)
        .filter(|&k| k <= MAX_REVOLUTIONS as f64)
        .ok_or_else(|| format!("must be at most {MAX_REVOLUTIONS}"))
}

/// A tolerance relative to a range: above 0, below 1.
pub fn fraction(text: &str) -> Result<f64, String> {
    Some(number(text)?)
        .filter(|&x| x > 0.0 && x < 1.0)
        .ok_or_else(|| "must be positive and below 1".to_string())
}

/// A count of at least `min`.
pub fn at_least(min: usize) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync {
    move |text| {
        let count = whole(text)?;
        Some(count)
            .filter(|&count| count >= min)
            .ok_or_else(|| format!("must be at least {min}"))
    }
}

/// A count from `min` to `max`.
pub fn count_in(
    min: usize,
    max: usize,
) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync {
    move |text| {
        let count = at_least(min)(text)?;
        Some(count)
            .filter(|&count| count <= max)
            .ok_or_else(|| format!("must be at most {max}"))
    }
}

/// Worker threads: from 1 to `sweep::max_threads` (4 a core).
pub fn threads(text: &str) -> Result<usize, String> {
    use nbm_runtime::sweep::{max_threads, MAX_THREADS_PER_CORE};
    count_in(1, max_threads())(text).map_err(|e| format!("{e} ({MAX_THREADS_PER_CORE} a core)"))
}

/// An output folder: a path, not an empty string (which would write into the current folder).
pub fn folder(text: &str) -> Result<String, String> {
    if text.trim().is_empty() {
        return Err("an output folder cannot be empty".to_string());
    }
    Ok(text.to_string())
}

/// A contact law by its name.
pub fn contact_law(text: &str) -> Result<ContactLaw, String> {
    ContactLaw::ALL
        .into_iter()
        .find(|law| law.as_str() == text)
        .ok_or_else(|| {
            let names: Vec<&str> = ContactLaw::ALL.iter().map(|law| law.as_str()).collect();
            format!("not a contact law (the laws are: {})", names.join(", "))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_out_of_range_say_so() {
        assert_eq!(
            positive("1e309").unwrap_err(),
            "beyond the range of a 64-bit float (about 1.8e308)"
        );
        assert_eq!(positive("inf").unwrap_err(), "must be positive and finite");
        assert_eq!(positive("-3").unwrap_err(), "must be positive and finite");
        assert_eq!(finite("1e308").unwrap(), 1e308);
    }

    #[test]
    fn counts_may_be_written_with_an_exponent() {
        let samples = count_in(1, 100_000);
        assert_eq!(samples("1e4").unwrap(), 10_000);
        assert_eq!(samples("360").unwrap(), 360);
        assert_eq!(samples("1e9").unwrap_err(), "must be at most 100000");
        assert_eq!(
            samples("18446744073709551615").unwrap_err(),
            "must be at most 100000"
        );
        assert_eq!(
            samples("1e400").unwrap_err(),
            "beyond the range of a 64-bit float (about 1.8e308)"
        );
        assert_eq!(samples("2.5").unwrap_err(), "not a whole number");
        assert_eq!(samples("-1").unwrap_err(), "not a whole number");
        assert_eq!(samples("0").unwrap_err(), "must be at least 1");
    }
}
