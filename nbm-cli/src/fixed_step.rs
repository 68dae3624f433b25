//! A fixed step checked against the model before a run: above the limit of the model's fastest
//! mode at the start (`nbm_runtime::analysis::fixed_step_limit`) it is refused, or with `--force`
//! run with a warning.

use nbm_jit::Engine;
use nbm_runtime::analysis::fixed_step_limit;
use nbm_runtime::integrate::{Method, State};
use nbm_runtime::nalgebra::Dyn;

use crate::output::tell;
use crate::Failure;

/// `Err` (exit 2) when `method` takes a fixed step above the model's limit at `start`, unless
/// `force`, when it says so on stderr and lets the run go on.
pub fn check(
    model: &Engine,
    start: &State<Dyn>,
    method: &Method,
    force: bool,
) -> Result<(), Failure> {
    let Some(step) = method.fixed_step() else {
        return Ok(());
    };
    let limit = fixed_step_limit(model, start, method.name())
        .map_err(|e| Failure::Runtime(format!("no step limit at the start: {e}")))?;
    let Some(Err(too_large)) = limit.map(|limit| limit.check(step)) else {
        return Ok(());
    };
    if force {
        tell!("warning: {too_large}; running it as --force asks");
        Ok(())
    } else {
        Err(Failure::Usage(format!(
            "{too_large}; give a smaller --step, or --force to run it anyway"
        )))
    }
}
