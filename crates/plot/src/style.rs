//! Colours, fonts and sizes shared by the figures, and the embedded font.
//!
//! Text is drawn with DejaVu Sans (`fonts/DejaVuSans.ttf`, Bitstream Vera licence in
//! `fonts/DejaVuSans-LICENSE`), compiled into the crate and rendered by ab_glyph, so plotting
//! needs no system fonts, fontconfig or freetype.

use std::sync::OnceLock;

use plotters::style::{Color, FontStyle, RGBColor, TextStyle, register_font};

use crate::error::PlotError;

/// Font family the figures use; the embedded font is registered under this name.
pub(crate) const FONT: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Registers the embedded font with plotters (once per process).
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok =
        *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Drawing(
            "the embedded DejaVu Sans font is invalid".into(),
        ))
    }
}

/// Figure title (pixels).
pub(crate) const TITLE_SIZE: u32 = 30;
/// Tick labels (pixels).
pub(crate) const TICK_SIZE: u32 = 17;
/// Axis descriptions and panel titles (pixels).
pub(crate) const LABEL_SIZE: u32 = 20;
/// Legend entries (pixels).
pub(crate) const LEGEND_SIZE: u32 = 19;
/// Annotations inside a plot: stance and contact names (pixels).
pub(crate) const NOTE_SIZE: u32 = 16;

pub(crate) fn text(size: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, size))
}

pub(crate) fn text_colored(size: u32, color: RGBColor) -> TextStyle<'static> {
    TextStyle {
        color: color.to_backend_color(),
        ..text(size)
    }
}

/// Reference signals (Okabe–Ito colours, safe for colour-blind readers).
pub(crate) const VRP: RGBColor = RGBColor(0xD5, 0x5E, 0x00);
pub(crate) const DCM: RGBColor = RGBColor(0x00, 0x72, 0xB2);
pub(crate) const COM: RGBColor = RGBColor(0x1A, 0x1A, 0x1A);

/// One colour per limb, in the order foot_r, foot_l, hand_r, hand_l.
pub(crate) const LIMB: [RGBColor; 4] = [
    RGBColor(0x88, 0x2E, 0x9B),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0x8C, 0x51, 0x0A),
];

/// Limb names in the order of [`LIMB`].
pub(crate) const LIMB_NAMES: [&str; 4] = ["foot_r", "foot_l", "hand_r", "hand_l"];

/// The colour of the limb called `name` (grey for an unknown limb).
pub(crate) fn limb_color(name: &str) -> RGBColor {
    LIMB_NAMES
        .iter()
        .position(|l| *l == name)
        .map_or(RGBColor(0x60, 0x60, 0x60), |i| LIMB[i])
}

/// Marker of a fall or a planning failure (vertical line).
pub(crate) const FAILURE: RGBColor = rgb(crate::FAILURE_RGB);
/// Environment objects in the top view: fill (drawn at 35 % opacity) and outline.
pub(crate) const ENV: RGBColor = rgb(crate::ENVIRONMENT_RGB);

const fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Alternating background bands of the stances.
pub(crate) const STANCE_BG: [RGBColor; 2] =
    [RGBColor(0xEE, 0xEE, 0xEE), RGBColor(0xFF, 0xF6, 0xE0)];
/// Vertical lines at the transitions.
pub(crate) const TRANSITION: RGBColor = RGBColor(0x70, 0x70, 0x70);
/// Grid lines.
pub(crate) const GRID_BOLD: RGBColor = RGBColor(0xCC, 0xCC, 0xCC);
/// Ink for text and frames.
pub(crate) const INK: RGBColor = RGBColor(0x20, 0x20, 0x20);

/// Tick labels for `n` ticks over `axis`: as many decimals as the tick step needs, no more
/// ("800", "0.905"), and no "-0" at zero.
pub(crate) fn tick_formatter(axis: crate::info::Span, n: usize) -> impl Fn(&f64) -> String {
    let step = axis.len() / n.max(1) as f64;
    let decimals = if step > 0.0 {
        (-step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    move |v: &f64| {
        let s = format!("{v:.decimals$}");
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

/// Support polygons: one colour per stance, cycling.
pub(crate) const STANCE: [RGBColor; 8] = [
    RGBColor(0x1F, 0x77, 0xB4),
    RGBColor(0xFF, 0x7F, 0x0E),
    RGBColor(0x2C, 0xA0, 0x2C),
    RGBColor(0xD6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xBD),
    RGBColor(0x8C, 0x56, 0x4B),
    RGBColor(0xE3, 0x77, 0xC2),
    RGBColor(0x17, 0xBE, 0xCF),
];

/// The label of stance `i` (0-based): σ1, σ2, … as in the paper.
pub(crate) fn stance_label(i: usize) -> String {
    format!("σ{}", i + 1)
}
