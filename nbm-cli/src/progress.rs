//! The progress of a long run, a revolution at a time, on stderr in the style of the sweep's
//! bar: revolutions done, with an estimate of the time left when the length is known, or the
//! steady-state test's residual when the run goes on until the motion repeats. Nothing is drawn
//! when stderr is not a terminal, so that logs and pipes get only the results.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar over the revolutions of one run, cleared when dropped.
pub struct Revolutions {
    bar: ProgressBar,
    /// The steady-state tolerance, for a run to a steady state.
    tolerance: Option<f64>,
}

impl Revolutions {
    /// A run of `total` revolutions.
    pub fn of(total: f64) -> Self {
        Revolutions::drawn(
            total.ceil() as u64,
            "{bar:40} {pos}/{len} revolutions, {elapsed} elapsed, ~{eta} left",
            None,
        )
    }

    /// A run to a steady state within `tolerance`, in at most `max` revolutions.
    pub fn to_steady(max: usize, tolerance: f64) -> Self {
        Revolutions::drawn(
            max as u64,
            "{spinner} {pos} revolutions (at most {len}), {msg}, {elapsed} elapsed",
            Some(tolerance),
        )
    }

    fn drawn(length: u64, template: &str, tolerance: Option<f64>) -> Self {
        let bar = if std::io::stderr().is_terminal() {
            ProgressBar::new(length)
        } else {
            ProgressBar::hidden()
        };
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style);
        }
        Revolutions { bar, tolerance }
    }

    /// `done` whole revolutions, and the last two's deviation (the residual of the
    /// steady-state test) when there is one.
    pub fn update(&self, done: usize, residual: Option<f64>) {
        self.bar.set_position(done as u64);
        if let Some(tolerance) = self.tolerance {
            self.bar.set_message(match residual {
                Some(residual) => format!(
                    "the last two differ by {residual:.2e} of their range (steady below \
                     {tolerance:e})"
                ),
                None => "comparing from the third".to_string(),
            });
        }
    }
}

impl Drop for Revolutions {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
