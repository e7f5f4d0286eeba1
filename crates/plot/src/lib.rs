//! PNG plots of mcdcm plans and tracking runs.
//!
//! - [`plan_preview`]: the VRP ν_d, DCM ξ_d and CoM x_d references (m) of a [`PlanJson`] over
//!   time (s), one panel per axis, stances σ1…σN as background bands, transitions as lines.
//! - [`top_view`]: the stance sequence seen from above (x–y, m, equal aspect): the CoP
//!   rectangles of the contacts, each stance's support polygon, the CoM, DCM and VRP paths and
//!   the swing paths of the end effectors, over the environment's boxes and spheres (outlines
//!   projected along z).
//! - [`tracking`]: a closed-loop run ([`TrackingData`]): CoM and DCM reference against measured
//!   (m), normal contact forces with their limits (N), torque envelopes of the revolute joints
//!   per limb (N·m) and the prismatic `d` joints' forces (N) on their own panels, the
//!   controller's estimates (CoM offset and reference shift (m), force observer (N)); a fall is
//!   a vertical line at its time.
//!
//! Every function checks its input first (non-empty, finite, one value per time sample),
//! writes one PNG and returns a [`PlotInfo`]: the image size and, per panel, the axis ranges
//! and the extent of the data drawn, so a test can check that the data fill the axes.
//! All quantities are SI: m, s, N, N·m.
//!
//! Text uses DejaVu Sans compiled into the crate and rendered by ab_glyph (plotters without
//! its `ttf` feature), so no system font, fontconfig or freetype is needed.

mod error;
mod extent;
mod footprint;
mod hull;
mod info;
mod legend;
mod output;
mod panel;
mod plan_file;
mod preview;
mod scene;
mod style;
mod top_view;
mod tracking;
mod validate;

pub use error::PlotError;
pub use footprint::contact_corners;
pub use hull::convex_hull;
pub use info::{LegendItem, PanelInfo, PlotInfo, Span};
pub use plan_file::load_plan;
pub use preview::{POSITION_MIN_SPAN, PREVIEW_SIZE, plan_preview};
pub use top_view::{TOP_VIEW_PLOT_WIDTH, top_view};
pub use tracking::{FORCE_MIN_SPAN, LIMBS, TORQUE_MIN_SPAN, TRACKING_SIZE, TrackingData, tracking};

pub use mcdcm_planner::PlanJson;

/// Colour of the fall marker in [`tracking`] and of the failure marker in [`plan_preview`]
/// (vertical lines, RGB).
pub const FAILURE_RGB: [u8; 3] = [0xE0, 0x00, 0x00];
/// Outline colour of the environment objects in [`top_view`] (RGB; filled at 35 % opacity).
pub const ENVIRONMENT_RGB: [u8; 3] = [0x4A, 0x5A, 0x70];
