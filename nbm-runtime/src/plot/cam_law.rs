//! A cam's position function and its derivatives over a revolution: the paper's Fig. 5.1.

use std::path::Path;

use super::axis::{Axis, Zero};
use super::panel::{color, number, segments, Curve, Figure, Panel};
use super::PlotError;
use crate::position::Cam;

/// Cam angles drawn over the revolution: every 0.1°, both ends included.
const STEPS: usize = 3600;

/// The paper's Fig. 5.1 for the cam of `branch`: the ideal lift Π (mm) and its derivatives Π′
/// (mm/rad), Π″ (mm/rad²) and Π‴ (mm/rad³) with respect to the cam angle, over 0–360° of it
/// (the cam's phase included), sampled every 0.1°. The subtitle gives the lift h (the largest
/// |Π|) and the profile segments where the acceleration jumps
/// ([`Cam::acceleration_jumps`]: infinite jerk there, which Π‴ cannot show). A cam whose law
/// gives no finite value is an error.
pub fn cam_law_figure(cam: &Cam, branch: usize, path: impl AsRef<Path>) -> Result<(), PlotError> {
    let lifts: Vec<(f64, [f64; 4])> = (0..=STEPS)
        .map(|k| {
            let degrees = 360.0 * k as f64 / STEPS as f64;
            let lift = cam.eval(degrees.to_radians());
            (
                degrees,
                [lift.value, lift.d1, lift.d2, lift.d3].map(|v| 1e3 * v),
            )
        })
        .collect();
    if !lifts.iter().any(|(_, l)| l.iter().all(|v| v.is_finite())) {
        return Err(PlotError::NoData(format!(
            "the cam of branch {branch} has no finite lift over the revolution"
        )));
    }
    let names = [
        ("Π", "ideal lift Π", "Π (mm)"),
        ("Π′", "velocity Π′ = dΠ/dφ", "Π′ (mm/rad)"),
        ("Π″", "acceleration Π″ = d²Π/dφ²", "Π″ (mm/rad²)"),
        ("Π‴", "jerk Π‴ = d³Π/dφ³", "Π‴ (mm/rad³)"),
    ];
    let panels: Vec<Panel> = names
        .iter()
        .enumerate()
        .map(|(k, &(symbol, caption, unit))| {
            let curve = Curve::line(
                format!("{symbol}{branch}"),
                color(k),
                segments(lifts.iter().map(|&(x, l)| (x, l[k]))),
            );
            Panel::new(
                format!("Cam of branch {branch}: {caption}"),
                String::from(unit),
                Axis::degrees(),
                vec![curve],
                if k == 0 { Zero::Edge } else { Zero::Within },
            )
            .x_desc("cam angle φ (°)")
        })
        .collect();
    let mut panels = panels.into_iter();
    let rows = vec![panels.by_ref().take(2).collect(), panels.take(2).collect()];
    let jumps = cam.acceleration_jumps();
    let jumps = if jumps.is_empty() {
        String::from("no jump in acceleration")
    } else {
        let segments: Vec<String> = jumps.iter().map(|s| (s + 1).to_string()).collect();
        format!(
            "the acceleration jumps at segment{} {} (infinite jerk)",
            if jumps.len() == 1 { "" } else { "s" },
            segments.join(", ")
        )
    };
    Figure {
        title: format!("Position function of the cam of branch {branch} and its derivatives"),
        subtitle: format!(
            "lift h = {} mm; derivatives per radian of cam angle, sampled every 0.1°; {jumps}",
            number(1e3 * cam.max_lift())
        ),
        row_height: 460,
        rows,
    }
    .save(path.as_ref())
}
