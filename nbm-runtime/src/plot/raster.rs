//! The figures as PNG: the SVG rendered by resvg with a bundled font, so that the picture is
//! the same on every machine whatever fonts it has installed.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{fontdb, Options, Tree};

use super::PlotError;

/// DejaVu Sans (Bitstream Vera licence, nbm-runtime/fonts/LICENSE), regular and bold: the
/// figures' titles are bold.
const REGULAR: &[u8] = include_bytes!("../../fonts/DejaVuSans.ttf");
const BOLD: &[u8] = include_bytes!("../../fonts/DejaVuSans-Bold.ttf");
const FAMILY: &str = "DejaVu Sans";
/// The largest picture rendered (px): far above any figure (1500 × about 3000), far below what
/// would exhaust the memory (4 bytes a pixel).
const MAX_PIXELS: u64 = 100_000_000;

/// The bundled fonts, with every generic family the figures could name mapped to them.
fn fonts() -> Arc<fontdb::Database> {
    static FONTS: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut fonts = fontdb::Database::new();
            fonts.load_font_data(REGULAR.to_vec());
            fonts.load_font_data(BOLD.to_vec());
            fonts.set_sans_serif_family(FAMILY);
            fonts.set_serif_family(FAMILY);
            fonts.set_monospace_family(FAMILY);
            Arc::new(fonts)
        })
        .clone()
}

/// Renders the SVG document `svg` (a figure of this module, or any SVG) at its own size, one
/// pixel a unit, on white, and writes it to `path` as PNG. Text is drawn in the bundled DejaVu
/// Sans whatever family it asks for, so no installed font is needed or read.
pub fn write_png(svg: &str, path: impl AsRef<Path>) -> Result<(), PlotError> {
    let options = Options {
        fontdb: fonts(),
        font_family: String::from(FAMILY),
        ..Options::default()
    };
    let tree = Tree::from_str(svg, &options)
        .map_err(|e| PlotError::InvalidInput(format!("the SVG cannot be read: {e}")))?;
    let size = tree.size().to_int_size();
    let pixels = u64::from(size.width()) * u64::from(size.height());
    let pixmap = (pixels <= MAX_PIXELS)
        .then(|| Pixmap::new(size.width(), size.height()))
        .flatten();
    let mut pixmap = pixmap.ok_or_else(|| {
        PlotError::InvalidInput(format!(
            "the SVG's size {} × {} cannot be rendered",
            size.width(),
            size.height()
        ))
    })?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, Transform::default(), &mut pixmap.as_mut());
    let path = path.as_ref();
    let cannot_write = |e: &dyn std::fmt::Display| {
        PlotError::Drawing(format!("cannot write {}: {e}", path.display()))
    };
    let file = std::fs::File::create(path).map_err(|e| cannot_write(&e))?;
    encode(&pixmap, std::io::BufWriter::new(file)).map_err(|e| cannot_write(&e))
}

/// The picture as an opaque RGB PNG, compressed hard: a figure is mostly white with thin lines,
/// and the alpha channel and the fast default compression would make it five times larger.
fn encode(pixmap: &Pixmap, out: impl std::io::Write) -> Result<(), png::EncodingError> {
    let mut encoder = png::Encoder::new(out, pixmap.width(), pixmap.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    encoder.set_filter(png::FilterType::Paeth);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let rgb: Vec<u8> = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&rgb)?;
    writer.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unreadable_svg_is_an_error() {
        let path = std::env::temp_dir().join("nbm-plot-not-svg.png");
        assert!(matches!(
            write_png("not an svg", &path),
            Err(PlotError::InvalidInput(_))
        ));
        let empty = r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"></svg>"#;
        assert!(write_png(empty, &path).is_err());
        let huge = r#"<svg xmlns="http://www.w3.org/2000/svg" width="1e6" height="1e6"></svg>"#;
        assert!(matches!(
            write_png(huge, &path),
            Err(PlotError::InvalidInput(_))
        ));
        assert!(!path.exists());
    }
}
