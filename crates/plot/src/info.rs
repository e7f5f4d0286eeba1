//! What a plot function reports about the image it drew.

/// A closed interval `[min, max]` in the unit of its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl Span {
    /// `max − min`.
    pub fn len(&self) -> f64 {
        self.max - self.min
    }

    /// Whether `other` lies inside `self`, allowing `tol` (same unit) at each end.
    pub fn contains(&self, other: &Span, tol: f64) -> bool {
        other.min >= self.min - tol && other.max <= self.max + tol
    }
}

/// One panel (one set of axes) of a figure.
///
/// `x_axis` and `y_axis` are the ranges the axes show; `x_data` and `y_data` are the extents
/// of everything plotted in the panel (lines, bands, limits, rectangles), in the axes' units.
/// Time axes are tight (`x_axis == x_data`); value axes add 5 % of the data span at each end,
/// except when the data span is below the panel's `min_span`: then the axis is `min_span` wide,
/// centred on the data (a constant signal is drawn mid-panel, not as a line on the frame).
/// The top view widens one axis further so that 1 m is as long in x as in y.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelInfo {
    /// Short name, unique in the figure: `x`, `com_y`, `forces_feet`, `top_view`, ….
    pub name: String,
    /// Horizontal axis label, with its unit.
    pub x_label: String,
    /// Vertical axis label, with its unit.
    pub y_label: String,
    /// Horizontal axis range.
    pub x_axis: Span,
    /// Vertical axis range.
    pub y_axis: Span,
    /// Horizontal extent of the plotted data.
    pub x_data: Span,
    /// Vertical extent of the plotted data.
    pub y_data: Span,
    /// The smallest vertical axis range the panel uses (y unit).
    pub min_span: f64,
    /// Size of the plotting area inside the axes (pixels, width × height).
    pub plot_size: (u32, u32),
    /// Top-left pixel of the plotting area in the image (x right, y down).
    pub plot_origin: (i32, i32),
}

impl PanelInfo {
    /// The image pixel (x right, y down) of the point (`x`, `y`) in the axes' units: the
    /// axes map linearly onto the plotting area, `y_axis.max` at its top.
    pub fn pixel(&self, x: f64, y: f64) -> (i32, i32) {
        let (w, h) = (self.plot_size.0 as f64, self.plot_size.1 as f64);
        let u = (x - self.x_axis.min) / self.x_axis.len();
        let v = (self.y_axis.max - y) / self.y_axis.len();
        (
            self.plot_origin.0 + (u * (w - 1.0)).round() as i32,
            self.plot_origin.1 + (v * (h - 1.0)).round() as i32,
        )
    }
}

/// One legend entry as drawn: its label and the pixels it covers (swatch and text).
#[derive(Debug, Clone, PartialEq)]
pub struct LegendItem {
    /// The label text (lines of a wrapped label joined by a space).
    pub label: String,
    /// Left, top, right, bottom pixel of the entry in the image (inclusive).
    pub bounds: (i32, i32, i32, i32),
    /// Left, top, right, bottom pixel of the swatch alone.
    pub swatch: (i32, i32, i32, i32),
}

/// What a plot function drew.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotInfo {
    /// Image width (pixels).
    pub width: u32,
    /// Image height (pixels).
    pub height: u32,
    /// The panels, top to bottom and left to right.
    pub panels: Vec<PanelInfo>,
    /// The legend entries.
    pub legend: Vec<LegendItem>,
}

impl PlotInfo {
    /// The panel called `name`.
    pub fn panel(&self, name: &str) -> Option<&PanelInfo> {
        self.panels.iter().find(|p| p.name == name)
    }

    /// The legend entry whose label starts with `prefix`.
    pub fn legend_item(&self, prefix: &str) -> Option<&LegendItem> {
        self.legend.iter().find(|l| l.label.starts_with(prefix))
    }
}
