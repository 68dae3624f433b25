//! The figures as PNG: the SVG rendered by resvg with a bundled font, so that the picture is
//! the same on every machine whatever fonts it has installed.

use std::collections::HashMap;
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
    // Encoded in memory and written at once, so that a failed write (a full disk) is an error
    // rather than lost in a buffer dropped.
    let mut png = Vec::new();
    encode(&pixmap, &mut png).map_err(|e| PlotError::Drawing(e.to_string()))?;
    std::fs::write(path, png)
        .map_err(|e| PlotError::Drawing(format!("cannot write {}: {e}", path.display())))
}

/// The picture as an opaque PNG of at most 256 colours, compressed hard: a figure is mostly white
/// with thin lines in a few colours, and anti-aliasing adds a few hundred shades of them. The
/// 256 commonest colours form the palette (over 99.5 % of the pixels of every figure), any other
/// takes the nearest of them; a pixel a byte, the file is a third of its size in RGB.
fn encode(pixmap: &Pixmap, out: impl std::io::Write) -> Result<(), png::EncodingError> {
    let pixels: Vec<[u8; 3]> = pixmap
        .pixels()
        .iter()
        .map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue()]
        })
        .collect();
    let (palette, indices) = indexed(&pixels);
    let mut encoder = png::Encoder::new(out, pixmap.width(), pixmap.height());
    encoder.set_color(png::ColorType::Indexed);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_palette(palette.concat());
    encoder.set_compression(png::Compression::Best);
    encoder.set_filter(png::FilterType::NoFilter);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&indices)?;
    writer.finish()
}

/// The palette of `pixels` (their 256 commonest colours, commonest first; ties by colour, so that
/// the file is the same every time) and each pixel's index into it.
fn indexed(pixels: &[[u8; 3]]) -> (Vec<[u8; 3]>, Vec<u8>) {
    let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
    for &p in pixels {
        *counts.entry(p).or_insert(0) += 1;
    }
    let mut colours: Vec<([u8; 3], usize)> = counts.into_iter().collect();
    colours.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let palette: Vec<[u8; 3]> = colours.iter().take(256).map(|c| c.0).collect();
    let distance = |a: [u8; 3], b: [u8; 3]| -> i32 {
        (0..3)
            .map(|k| (i32::from(a[k]) - i32::from(b[k])).pow(2))
            .sum()
    };
    let index: HashMap<[u8; 3], u8> = colours
        .iter()
        .map(|&(colour, _)| {
            let nearest = (0..palette.len())
                .min_by_key(|&k| distance(colour, palette[k]))
                .unwrap_or(0);
            // At most 256 entries: the index fits a byte.
            (colour, nearest as u8)
        })
        .collect();
    let indices = pixels.iter().map(|p| index[p]).collect();
    (palette, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_past_the_palette_take_the_nearest() {
        // White on most pixels, 255 shades of red on two each, 45 shades a touch greener on one
        // each: those take the red they are next to.
        let mut pixels = vec![[255, 255, 255]; 1000];
        pixels.extend((0..510).map(|k| [(k / 2) as u8, 0, 0]));
        pixels.extend((0..45).map(|k| [k as u8, 1, 0]));
        let (palette, indices) = indexed(&pixels);
        assert_eq!(palette.len(), 256);
        assert_eq!(palette[0], [255, 255, 255]);
        assert_eq!(indices[0], 0);
        for (p, &i) in pixels.iter().zip(&indices) {
            let q = palette[usize::from(i)];
            let off: i32 = (0..3)
                .map(|k| (i32::from(p[k]) - i32::from(q[k])).abs())
                .sum();
            assert!(off <= 1, "{p:?} as {q:?}");
        }
    }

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
