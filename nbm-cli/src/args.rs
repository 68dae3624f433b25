//! A small command-line parser: flags with values, switches, and positional arguments, every
//! mistake a one-line message.

use std::collections::BTreeMap;
use std::str::FromStr;

use nbm_runtime::simulate::Duration;

/// The arguments of one subcommand, checked against what it accepts.
pub struct Args {
    positional: Vec<String>,
    values: BTreeMap<&'static str, String>,
    switches: Vec<&'static str>,
}

impl Args {
    /// Splits `raw` into positionals, `--flag VALUE` pairs (flags in `valued`) and switches (in
    /// `switches`); `--flag=VALUE` works too. Unknown or repeated flags are errors.
    pub fn parse(
        raw: &[String],
        valued: &[&'static str],
        switches: &[&'static str],
    ) -> Result<Args, String> {
        let mut args = Args {
            positional: Vec::new(),
            values: BTreeMap::new(),
            switches: Vec::new(),
        };
        let mut rest = raw.iter();
        while let Some(arg) = rest.next() {
            let Some(flag) = arg.strip_prefix("--") else {
                args.positional.push(arg.clone());
                continue;
            };
            let (name, inline) = match flag.split_once('=') {
                Some((name, value)) => (name, Some(value.to_string())),
                None => (flag, None),
            };
            if let Some(&known) = valued.iter().find(|&&v| v == name) {
                let value = match inline {
                    Some(value) => value,
                    None => rest
                        .next()
                        .cloned()
                        .ok_or_else(|| format!("--{name} needs a value"))?,
                };
                if args.values.insert(known, value).is_some() {
                    return Err(format!("--{name} is given twice"));
                }
            } else if let Some(&known) = switches.iter().find(|&&s| s == name) {
                if inline.is_some() {
                    return Err(format!("--{name} takes no value"));
                }
                if args.switches.contains(&known) {
                    return Err(format!("--{name} is given twice"));
                }
                args.switches.push(known);
            } else {
                return Err(format!("unknown option {arg}"));
            }
        }
        Ok(args)
    }

    /// The only positional argument, named `what` in the error when it is missing or not alone.
    pub fn single_positional(&self, what: &str) -> Result<&str, String> {
        match self.positional.as_slice() {
            [one] => Ok(one),
            [] => Err(format!("missing {what}")),
            [_, extra, ..] => Err(format!("unexpected argument {extra}")),
        }
    }

    pub fn switch(&self, name: &str) -> bool {
        self.switches.contains(&name)
    }

    pub fn text(&self, name: &str) -> Option<&str> {
        self.values.get(name).map(String::as_str)
    }

    /// A flag's value read as `T`, or `None` when the flag is absent.
    pub fn value<T: FromStr>(&self, name: &str) -> Result<Option<T>, String> {
        self.text(name)
            .map(|text| {
                text.parse()
                    .map_err(|_| format!("--{name}: cannot read {text:?} as a number"))
            })
            .transpose()
    }

    /// A positive, finite number.
    pub fn positive(&self, name: &str) -> Result<Option<f64>, String> {
        match self.value::<f64>(name)? {
            Some(x) if !(x > 0.0 && x.is_finite()) => {
                Err(format!("--{name} must be positive and finite, not {x}"))
            }
            x => Ok(x),
        }
    }

    /// `--revs K` or `--steady` (not both); `default_revolutions` without either.
    pub fn duration(&self, default_revolutions: f64) -> Result<Duration, String> {
        match (self.positive("revs")?, self.switch("steady")) {
            (Some(_), true) => Err("--revs and --steady exclude each other".to_string()),
            (Some(k), false) => Ok(Duration::Revolutions(k)),
            (None, true) => Ok(Duration::steady_state()),
            (None, false) => Ok(Duration::Revolutions(default_revolutions)),
        }
    }
}
