//! Charts and figures: a [`Panel`] is one chart (caption, axes with units, grid, curves, legend),
//! a [`Figure`] a title over rows of panels, written as one SVG file.

use std::path::Path;

use plotters::backend::SVGBackend;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{plottable, Axis, Zero};
use super::PlotError;
use crate::simulate::degrees_in_revolution;

const FONT: &str = "sans-serif";
/// The width of every figure (px). Printed about 160 mm wide, a pixel is about 0.107 mm.
const PAGE_WIDTH: u32 = 1500;
/// Text sizes as the SVG gives them (`font-size`, px): none under 14 px, about 1.5 mm in print.
const TITLE_PX: f64 = 26.0;
const SUBTITLE_PX: f64 = 18.0;
const CAPTION_PX: f64 = 19.0;
const AXIS_NAME_PX: f64 = 17.0;
const TICK_PX: f64 = 16.0;
const LEGEND_PX: f64 = 16.0;
/// The longest subtitle line, in characters; a longer subtitle breaks after a "; ".
const SUBTITLE_LINE: usize = 130;

/// The plotters font of text `px` high in the SVG: its SVG backend writes a font of size s as
/// `font-size` s/1.24.
fn font(px: f64) -> FontDesc<'static> {
    (FONT, px * 1.24).into_font()
}
const GRID: RGBColor = RGBColor(208, 208, 208);
const LIGHT_GRID: RGBColor = RGBColor(238, 238, 238);
const AXIS: RGBColor = RGBColor(80, 80, 80);
/// Zero lines and other references.
pub(crate) const REFERENCE: RGBColor = RGBColor(60, 60, 60);
pub(crate) const RED: RGBColor = RGBColor(214, 39, 40);
pub(crate) const GREEN: RGBColor = RGBColor(44, 160, 44);
/// The motion of the rigid mechanism, beneath the elastic one.
pub(crate) const IDEAL: RGBColor = RGBColor(120, 120, 120);
/// Results that are not the mechanism's motion.
pub(crate) const GREY: RGBColor = RGBColor(150, 150, 150);

/// Ten colours that tell apart on white and in print (those of Tableau 10).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of the `i`-th series of a chart.
pub(crate) fn color(i: usize) -> RGBColor {
    match PALETTE.get(i) {
        Some(&c) => c,
        None => {
            let (r, g, b) = Palette99::pick(i).rgb();
            RGBColor(r, g, b)
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Style {
    /// A solid line (with a dot at each point if `Curve::points`).
    Line,
    /// A thin dashed line: references such as zero lines and marked speeds.
    Dashed,
    /// A cross at each point, no line.
    Markers,
    /// A small filled dot at each point, no line: a scatter such as a bifurcation diagram.
    Dots,
}

/// The radius of a [`Style::Dots`] dot in the chart, and of its swatch in the legend (larger,
/// to read).
pub(crate) const DOT_RADIUS: u32 = 2;
const DOT_SWATCH_RADIUS: u32 = 4;

/// One series: what the legend calls it, and its points in runs that are drawn joined.
#[derive(Clone, Debug)]
pub(crate) struct Curve {
    pub label: String,
    pub color: RGBColor,
    pub style: Style,
    /// Line width in pixels.
    pub width: u32,
    pub points: bool,
    pub segments: Vec<Vec<(f64, f64)>>,
}

impl Curve {
    pub(crate) fn line(label: String, color: RGBColor, segments: Vec<Vec<(f64, f64)>>) -> Self {
        Curve {
            label,
            color,
            style: Style::Line,
            width: 2,
            points: false,
            segments,
        }
    }

    pub(crate) fn dashed(label: String, color: RGBColor, from: (f64, f64), to: (f64, f64)) -> Self {
        Curve {
            label,
            color,
            style: Style::Dashed,
            width: 1,
            points: false,
            segments: vec![vec![from, to]],
        }
    }

    pub(crate) fn markers(label: String, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Curve {
            label,
            color,
            style: Style::Markers,
            width: 2,
            points: false,
            segments: vec![points],
        }
    }

    pub(crate) fn dots(label: String, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Curve {
            label,
            color,
            style: Style::Dots,
            width: 1,
            points: false,
            segments: vec![points],
        }
    }

    /// The same curve as a dashed line.
    pub(crate) fn dashed_line(self) -> Self {
        Curve {
            style: Style::Dashed,
            ..self
        }
    }

    pub(crate) fn with_points(self, points: bool) -> Self {
        Curve { points, ..self }
    }

    fn is_empty(&self) -> bool {
        self.segments.iter().all(Vec::is_empty)
    }

    fn values(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.segments.iter().flatten().copied()
    }
}

/// Points split into runs of plottable ones: a NaN or an infinity breaks the line.
pub(crate) fn segments(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (x, y) in points {
        if plottable(x) && plottable(y) {
            run.push((x, y));
        } else if !run.is_empty() {
            runs.push(core::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Values at increasing motor angles (rad) as runs over the cam angle within the revolution
/// (0–360°): where a revolution ends the line runs on to 360° and starts again at 0° through
/// the value interpolated there, so that revolutions after another lie over each other.
pub(crate) fn angle_segments(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut previous: Option<(f64, f64, f64)> = None;
    for (angle, y) in points {
        if !(plottable(angle) && plottable(y)) {
            if !run.is_empty() {
                runs.push(core::mem::take(&mut run));
            }
            previous = None;
            continue;
        }
        let x = degrees_in_revolution(angle);
        if let Some((angle0, x0, y0)) = previous {
            if x < x0 {
                let advance = (angle - angle0).to_degrees();
                if advance > 0.0 && x0 + advance >= 360.0 && advance < 360.0 {
                    let at = y0 + (y - y0) * (360.0 - x0) / advance;
                    run.push((360.0, at));
                    runs.push(core::mem::take(&mut run));
                    run.push((0.0, at));
                } else {
                    runs.push(core::mem::take(&mut run));
                }
            }
        }
        run.push((x, y));
        previous = Some((angle, x, y));
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Runs cut where they rise above `cap`: each part ends (and the next starts) on the cap where
/// the line crosses it, so that a curve leaves the top of a chart instead of stretching its
/// scale.
pub(crate) fn below(runs: Vec<Vec<(f64, f64)>>, cap: f64) -> Vec<Vec<(f64, f64)>> {
    let mut parts = Vec::new();
    for run in runs {
        let mut part: Vec<(f64, f64)> = Vec::new();
        let mut previous: Option<(f64, f64)> = None;
        for (x, y) in run {
            if let Some((x0, y0)) = previous {
                if (y0 > cap) != (y > cap) {
                    let at = (x0 + (x - x0) * (cap - y0) / (y - y0), cap);
                    part.push(at);
                    if y > cap {
                        parts.push(core::mem::take(&mut part));
                    }
                }
            }
            if y <= cap {
                part.push((x, y));
            }
            previous = Some((x, y));
        }
        if !part.is_empty() {
            parts.push(part);
        }
    }
    parts
}

/// One chart.
pub(crate) struct Panel {
    pub caption: String,
    pub x_desc: Option<String>,
    pub y_desc: String,
    pub x: Axis,
    pub y: Axis,
    /// A second scale of the same quantity on the right.
    pub secondary: Option<(Axis, String)>,
    pub curves: Vec<Curve>,
}

impl Panel {
    /// A chart of `curves` over `x`, its y range from their values.
    pub(crate) fn new(
        caption: String,
        y_desc: String,
        x: Axis,
        curves: Vec<Curve>,
        zero: Zero,
    ) -> Self {
        let y = Axis::linear(curves.iter().flat_map(Curve::values).map(|p| p.1), zero, 5);
        Panel {
            caption,
            x_desc: None,
            y_desc,
            x,
            y,
            secondary: None,
            curves,
        }
    }

    pub(crate) fn x_desc(mut self, desc: &str) -> Self {
        self.x_desc = Some(String::from(desc));
        self
    }

    /// A dashed horizontal line at 0 across the chart.
    pub(crate) fn zero_line(mut self, label: &str) -> Self {
        let (lo, hi) = (self.x.lo(), self.x.hi());
        self.curves.push(Curve::dashed(
            String::from(label),
            REFERENCE,
            (lo, 0.0),
            (hi, 0.0),
        ));
        self
    }

    /// A dashed vertical line at `x` from the bottom of the chart to the top.
    pub(crate) fn vertical_line(&mut self, x: f64, label: String, color: RGBColor) {
        let (lo, hi) = (self.y.lo(), self.y.hi());
        let line = Curve::dashed(label, color, (x, lo), (x, hi));
        self.curves.push(Curve { width: 2, ..line });
    }

    /// The values times `scale` on a second axis on the right.
    pub(crate) fn secondary(mut self, scale: f64, desc: String) -> Self {
        if scale.is_finite() && scale > 0.0 {
            self.secondary = Some((self.y.scaled(scale, 5), desc));
        }
        self
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let mut builder = ChartBuilder::on(area);
        builder
            .caption(&self.caption, font(CAPTION_PX))
            .margin_top(6)
            .margin_bottom(8)
            .margin_left(10)
            .margin_right(28)
            .x_label_area_size(if self.x_desc.is_some() { 64 } else { 36 })
            .y_label_area_size(104);
        if self.secondary.is_some() {
            builder.right_y_label_area_size(104);
        }
        let mut chart = builder.build_cartesian_2d(self.x.clone(), self.y.clone())?;
        match &self.secondary {
            Some((axis, desc)) => {
                // The second scale takes the right label area: the mesh comes after it, or it
                // would label the primary scale on both sides.
                let mut dual = chart.set_secondary_coord(self.x.clone(), axis.clone());
                self.draw_mesh(&mut dual)?;
                dual.configure_secondary_axes()
                    .y_desc(desc.as_str())
                    .label_style(font(TICK_PX))
                    .axis_desc_style(font(AXIS_NAME_PX))
                    .axis_style(AXIS)
                    .draw()?;
                self.draw_curves(&mut dual)
            }
            None => {
                self.draw_mesh(&mut chart)?;
                self.draw_curves(&mut chart)
            }
        }
    }

    fn draw_mesh<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<Axis, Axis>>,
    ) -> Result<(), PlotError> {
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(self.y_desc.as_str())
            .label_style(font(TICK_PX))
            .axis_desc_style(font(AXIS_NAME_PX))
            .bold_line_style(GRID)
            .light_line_style(LIGHT_GRID)
            .axis_style(AXIS);
        if let Some(desc) = &self.x_desc {
            mesh.x_desc(desc.as_str());
        }
        mesh.draw()?;
        Ok(())
    }

    fn draw_curves<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<Axis, Axis>>,
    ) -> Result<(), PlotError> {
        let mut labelled = false;
        for curve in &self.curves {
            let (color, width) = (curve.color, curve.width);
            let mut first = true;
            for segment in &curve.segments {
                let points = segment.iter().copied();
                let series = match (curve.style, segment.len()) {
                    (_, 0) => continue,
                    (Style::Markers, _) => chart
                        .draw_series(points.map(|p| Cross::new(p, 5, color.stroke_width(2))))?,
                    (Style::Dots, _) => chart
                        .draw_series(points.map(|p| Circle::new(p, DOT_RADIUS, color.filled())))?,
                    (_, 1) => {
                        chart.draw_series(points.map(|p| Circle::new(p, 3, color.filled())))?
                    }
                    (Style::Line, _) => chart.draw_series(
                        LineSeries::new(points, color.stroke_width(2))
                            .point_size(if curve.points { 2 } else { 0 }),
                    )?,
                    (Style::Dashed, _) => chart.draw_series(DashedLineSeries::new(
                        points,
                        7,
                        5,
                        color.stroke_width(width),
                    ))?,
                };
                if first && !curve.label.is_empty() {
                    labelled = true;
                    series.label(curve.label.as_str());
                    match curve.style {
                        Style::Line => series.legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
                        }),
                        Style::Dashed => series.legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (9, 0)], color.stroke_width(width))
                                + PathElement::new(
                                    vec![(15, 0), (24, 0)],
                                    color.stroke_width(width),
                                )
                        }),
                        Style::Markers => series.legend(move |(x, y)| {
                            Cross::new((x + 12, y), 5, color.stroke_width(2))
                        }),
                        Style::Dots => series.legend(move |(x, y)| {
                            Circle::new((x + 12, y), DOT_SWATCH_RADIUS, color.filled())
                        }),
                    };
                }
                first = false;
            }
        }
        if labelled {
            let corner = self.legend_corner(chart.plotting_area().dim_in_pixel());
            chart
                .configure_series_labels()
                .position(corner)
                .margin(8)
                .legend_area_size(34)
                .label_font(font(LEGEND_PX))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(170, 170, 170))
                .draw()?;
        }
        Ok(())
    }

    /// The corner whose legend box would hide the fewest points of the curves.
    fn legend_corner(&self, (width, height): (u32, u32)) -> SeriesLabelPosition {
        let labels: Vec<&Curve> = self
            .curves
            .iter()
            .filter(|c| !c.label.is_empty() && !c.is_empty())
            .collect();
        let chars = labels
            .iter()
            .map(|c| c.label.chars().count())
            .max()
            .unwrap_or(0);
        let w = (chars as f64 * 0.6 * LEGEND_PX + 64.0) / f64::from(width.max(1));
        let h = (labels.len() as f64 * 1.4 * LEGEND_PX + 18.0) / f64::from(height.max(1));
        let corners = [
            (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0 - h),
            (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - h),
            (SeriesLabelPosition::LowerRight, 1.0 - w, 0.0),
            (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
        ];
        // Points along the lines, not only at their ends: a reference line of two points
        // hides behind a legend as much as a curve does. Markers and dots are not joined.
        let along: Vec<(f64, f64)> = self
            .curves
            .iter()
            .flat_map(|c| {
                let joined = matches!(c.style, Style::Line | Style::Dashed);
                c.segments.iter().map(move |segment| (joined, segment))
            })
            .flat_map(|(joined, segment)| {
                let fractions = segment
                    .iter()
                    .map(|&(x, y)| (self.x.fraction(x), self.y.fraction(y)));
                let mut points = Vec::new();
                let mut previous: Option<(f64, f64)> = None;
                for (fx, fy) in fractions {
                    if let Some((px, py)) = previous.filter(|_| joined) {
                        let steps = (((fx - px).abs() + (fy - py).abs()) * 100.0)
                            .ceil()
                            .min(200.0) as usize;
                        for k in 1..steps {
                            let t = k as f64 / steps as f64;
                            points.push((px + t * (fx - px), py + t * (fy - py)));
                        }
                    }
                    points.push((fx, fy));
                    previous = Some((fx, fy));
                }
                points
            })
            .collect();
        let hidden = |x0: f64, y0: f64| {
            along
                .iter()
                .filter(|&&(fx, fy)| fx >= x0 && fx <= x0 + w && fy >= y0 && fy <= y0 + h)
                .count()
        };
        let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
        for (corner, x0, y0) in corners {
            let count = hidden(x0, y0);
            if count < best.1 {
                best = (corner, count);
            }
        }
        best.0
    }
}

/// A title and a subtitle over rows of panels, [`PAGE_WIDTH`] wide; the panels of a row share
/// its width evenly.
pub(crate) struct Figure {
    pub title: String,
    pub subtitle: String,
    pub row_height: u32,
    pub rows: Vec<Vec<Panel>>,
}

impl Figure {
    pub(crate) fn save(&self, path: &Path) -> Result<(), PlotError> {
        let rows: Vec<&Vec<Panel>> = self.rows.iter().filter(|r| !r.is_empty()).collect();
        if rows.is_empty() {
            return Err(PlotError::NoData(String::from("the figure has no panels")));
        }
        let subtitle = subtitle_lines(&self.subtitle);
        let line = (SUBTITLE_PX * 1.3).round() as u32;
        let header = 64 + line * subtitle.len() as u32;
        let height = header + self.row_height * rows.len() as u32;
        let root = SVGBackend::new(path, (PAGE_WIDTH, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(header);
        let centre = PAGE_WIDTH as i32 / 2;
        let anchor = Pos::new(HPos::Center, VPos::Top);
        top.draw(&Text::new(
            self.title.as_str(),
            (centre, 14),
            font(TITLE_PX)
                .style(FontStyle::Bold)
                .color(&BLACK)
                .pos(anchor),
        ))?;
        for (k, text) in subtitle.iter().enumerate() {
            top.draw(&Text::new(
                text.as_str(),
                (centre, 54 + (line * k as u32) as i32),
                font(SUBTITLE_PX).color(&RGBColor(90, 90, 90)).pos(anchor),
            ))?;
        }
        for (area, row) in body.split_evenly((rows.len(), 1)).iter().zip(rows) {
            for (cell, panel) in area.split_evenly((1, row.len())).iter().zip(row) {
                panel.draw(cell)?;
            }
        }
        root.present()?;
        Ok(())
    }
}

/// The subtitle in lines of at most [`SUBTITLE_LINE`] characters where it can break (after a
/// "; "), so that it stays on the page.
fn subtitle_lines(subtitle: &str) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for part in subtitle.split_inclusive("; ") {
        match lines.last_mut() {
            Some(line) if line.chars().count() + part.chars().count() <= SUBTITLE_LINE => {
                line.push_str(part)
            }
            _ => lines.push(String::from(part)),
        }
    }
    lines.iter().map(|l| String::from(l.trim_end())).collect()
}

/// A speed or an angle in a sentence.
pub(crate) fn number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let digits = if v.abs() >= 100.0 {
        0
    } else if v.abs() >= 10.0 {
        1
    } else {
        2
    };
    format!("{v:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::below;

    #[test]
    fn a_run_above_the_cap_leaves_and_reenters_the_chart_on_the_cap() {
        let run = vec![(0.0, 0.0), (1.0, 2.0), (2.0, 6.0), (3.0, 2.0), (4.0, 0.0)];
        assert_eq!(
            below(vec![run], 4.0),
            vec![
                vec![(0.0, 0.0), (1.0, 2.0), (1.5, 4.0)],
                vec![(2.5, 4.0), (3.0, 2.0), (4.0, 0.0)],
            ]
        );
        let low = vec![(0.0, 1.0), (1.0, 3.0)];
        assert_eq!(below(vec![low.clone()], 4.0), vec![low]);
        assert!(below(vec![vec![(0.0, 5.0), (1.0, 6.0)]], 4.0).is_empty());
    }
}
