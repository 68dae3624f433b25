//! Figures as SVG, and as PNG rendered from it: the paper's Figs 5.2–5.6 from a simulation, a
//! cam's position function and its derivatives (Fig. 5.1), natural frequencies over the cam
//! angle, the resonance curve of a sweep and its bifurcation diagram (docs/model.md,
//! "Figures").
//!
//! ```no_run
//! # use nbm_runtime::{DynamicModel, System};
//! # use nbm_runtime::integrate::{Dopri5, Dopri5Options};
//! # use nbm_runtime::simulate::{rigid_rotation, Duration, Simulation, SimulationOptions};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let model = DynamicModel::from_yaml(&std::fs::read_to_string("model.yaml")?)?;
//! # let integrator = Dopri5::new(model.dim(), Dopri5Options::default())?;
//! let start = rigid_rotation(&model, 600.0 * std::f64::consts::TAU / 60.0);
//! let options = SimulationOptions { duration: Duration::steady_state(), ..Default::default() };
//! let mut simulation = Simulation::new(&model, integrator, start, options)?;
//! simulation.run()?;
//! nbm_runtime::plot::branch_figure(&simulation, 1, "branch1.svg")?;
//! nbm_runtime::plot::branches_figure(&simulation, &[1, 2, 3], "branches.svg")?;
//! nbm_runtime::plot::write_png(&std::fs::read_to_string("branch1.svg")?, "branch1.png")?;
//! nbm_runtime::plot::cam_law_figure(&model.cams()[0], 1, "cam1.svg")?;
//! # Ok(())
//! # }
//! ```
//!
//! Every figure is one SVG file, 1500 px wide: a title, a line saying what the data is, and
//! panels with a caption, axes named with their units, a grid and a legend placed where it hides
//! least. No text is under 14 px, so that printed 160 mm wide every text is at least 1.5 mm
//! high. The cam angle axis runs over one revolution, 0–360°, from the simulation's
//! [`window`](crate::simulate::Simulation::window) (the last revolution of a steady state; the
//! revolutions of any other run lie over each other). Non-finite values leave gaps; nothing to
//! plot at all is an error.
//!
//! Text is SVG `<text>` in the generic `sans-serif` family, which an SVG viewer renders with its
//! own fonts. [`write_png`] renders a figure (resvg) with the DejaVu Sans font bundled in the
//! crate (`fonts/`, with its licence), mapped to every generic family: the PNG is the same on
//! every machine and reads no installed font.

mod axis;
mod bifurcation;
mod branch;
mod branches;
mod cam_angle;
mod cam_law;
mod frequencies;
mod panel;
mod raster;
mod resonance;

use plotters::drawing::DrawingAreaErrorKind;

pub use bifurcation::bifurcation_figure;
pub use branch::branch_figure;
pub use branches::branches_figure;
pub use cam_law::cam_law_figure;
pub use frequencies::frequencies_figure;
pub use raster::write_png;
pub use resonance::resonance_figure;

/// The legend of results in which the bilateral contact law holds a follower on its cam past
/// the loss of contact (docs/model.md, "Contact"): not the mechanism's motion.
pub(crate) const HELD_ON_CAM: &str = "non-physical: follower held on its cam (bilateral contact)";

/// Why a figure was not written.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlotError {
    /// There is nothing to plot; the text says what is missing.
    #[error("nothing to plot: {0}")]
    NoData(String),
    /// An argument is unusable (an unknown branch, a count of 0); the text says which.
    #[error("cannot plot: {0}")]
    InvalidInput(String),
    /// Drawing or writing the file failed (an I/O error, for instance).
    #[error("cannot draw the figure: {0}")]
    Drawing(String),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Drawing(error.to_string())
    }
}
