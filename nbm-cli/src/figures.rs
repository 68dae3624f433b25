//! The figures the commands write, each as SVG and as PNG beside it (the same name, `.png`): a
//! run's branches and frequencies (`simulate --plot`), the resonance curve of a sweep and its
//! bifurcation diagram, the laws of a model's cams (`cams --plot`).

use std::path::{Path, PathBuf};

use nbm_jit::Engine;
use nbm_runtime::analysis::modes_over_revolution;
use nbm_runtime::integrate::Integrator;
use nbm_runtime::nalgebra::Dyn;
use nbm_runtime::plot::{
    bifurcation_figure, branch_figure, branches_figure, frequencies_figure, resonance_figure,
    write_png, PlotError,
};
use nbm_runtime::simulate::{NamedCoordinate, Simulation};
use nbm_runtime::sweep::Sweep;

use crate::files::{publish, Folder};
use crate::Failure;

/// Branches compared in `branches.svg`.
const COMPARED: usize = 3;
/// Frozen cam angles over the revolution, and frequencies drawn, in `frequencies.svg`.
const ANGLES: usize = 72;
const FREQUENCIES: usize = 6;

/// Writes the SVG figure `draw` makes as `path` (`.svg`), then the PNG rendered from it beside
/// it; returns both paths.
pub fn publish_figure(
    path: &Path,
    draw: impl FnOnce(&Path) -> Result<(), PlotError>,
) -> Result<[PathBuf; 2], Failure> {
    publish(path, draw)?;
    let svg = std::fs::read_to_string(path)
        .map_err(|e| Failure::Runtime(format!("cannot read {}: {e}", path.display())))?;
    let png = path.with_extension("png");
    publish(&png, |part| write_png(&svg, part))?;
    Ok([path.to_path_buf(), png])
}

pub fn resonance<E>(sweep: &Sweep<E>, path: &Path) -> Result<[PathBuf; 2], Failure> {
    publish_figure(path, |part| resonance_figure(sweep, part))
}

pub fn bifurcation<E>(
    sweep: &Sweep<E>,
    coordinate: &NamedCoordinate,
    path: &Path,
) -> Result<[PathBuf; 2], Failure> {
    publish_figure(path, |part| bifurcation_figure(sweep, coordinate, part))
}

/// `branch<j>.svg` for every branch, `branches.svg` comparing the (up to) three branches with
/// the largest follower peaks, and `frequencies.svg`: the lowest frequencies over the cam angle at
/// `speed` (rad/s), each with its PNG. Returns the paths written.
pub fn simulation<I: Integrator<Dyn>>(
    simulation: &Simulation<'_, Dyn, Engine, I>,
    model: &Engine,
    speed: f64,
    out: &Folder,
) -> Result<Vec<PathBuf>, Failure> {
    let mut written = Vec::new();
    let branches = model.dynamic().layout().branch_count();
    for branch in 1..=branches {
        let path = out.join(format!("branch{branch}.svg"));
        written.extend(publish_figure(&path, |part| {
            branch_figure(simulation, branch, part)
        })?);
    }
    let path = out.join("branches.svg");
    written.extend(publish_figure(&path, |part| {
        branches_figure(simulation, &compared(simulation, branches), part)
    })?);
    let path = out.join("frequencies.svg");
    let frequencies = modes_over_revolution(model, speed, ANGLES)
        .map_err(|e| Failure::Runtime(format!("cannot write {}: {e}", path.display())))?;
    written.extend(publish_figure(&path, |part| {
        frequencies_figure(&frequencies, FREQUENCIES, part)
    })?);
    Ok(written)
}

/// Every branch when there are at most three, else the three whose followers move most (by
/// their peak perturbation in the summary's window, relative to the lift where there is one),
/// in branch order; the first three when no branch has a follower.
fn compared<I: Integrator<Dyn>>(
    simulation: &Simulation<'_, Dyn, Engine, I>,
    branches: usize,
) -> Vec<usize> {
    if branches <= COMPARED {
        return (1..=branches).collect();
    }
    let mut peaks: Vec<(usize, f64)> = simulation
        .summary()
        .branches
        .iter()
        .filter_map(|b| {
            b.peak_follower
                .map(|p| (b.branch, p.normalized.unwrap_or(p.value).abs()))
                .filter(|(_, p)| p.is_finite())
        })
        .collect();
    if peaks.is_empty() {
        return (1..=COMPARED).collect();
    }
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut chosen: Vec<usize> = peaks.iter().take(COMPARED).map(|&(b, _)| b).collect();
    chosen.sort_unstable();
    chosen
}
