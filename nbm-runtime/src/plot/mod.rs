//! Figures as SVG (issue 5).
