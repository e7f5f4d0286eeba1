//! Tracking plots of a closed-loop run: CoM and DCM reference against measured, contact
//! forces, joint torques and the controller's estimates (CoM offset and the reference shift
//! that follows it, the force observer's d̂).

use std::path::Path;

use plotters::prelude::*;

use crate::error::{PlotError, drawing};
use crate::info::{PlotInfo, Span};
use crate::legend::{self, Entry, Swatch};
use crate::output;
use crate::panel::{self, Band, MARKER_WIDTH, Marker, Panel, Stances, Trace};
use crate::preview::POSITION_MIN_SPAN;
use crate::style::{self, DCM, FAILURE, INK, LIMB, STANCE_BG, TITLE_SIZE, TRANSITION};
use crate::validate;

/// The limbs, in the order of [`TrackingData::normal_force`], [`TrackingData::normal_force_limit`]
/// and the joint blocks of [`TrackingData::tau`].
pub const LIMBS: [&str; 4] = style::LIMB_NAMES;

/// Image size (pixels).
pub const TRACKING_SIZE: (u32, u32) = (1800, 2600);
/// Index of the prismatic joint `d` within a limb's six joints (α, β, d, γ₁, γ₂, γ₃): its
/// generalized force is a force (N), drawn apart from the revolute joints' torques (N·m).
pub const PRISMATIC_JOINT: usize = 2;
/// Smallest vertical axis range of a force panel (N).
pub const FORCE_MIN_SPAN: f64 = 10.0;
/// Smallest vertical axis range of a torque panel (N·m).
pub const TORQUE_MIN_SPAN: f64 = 1.0;
/// Smallest vertical axis range of the CoM-offset estimate panel (m).
pub const OFFSET_MIN_SPAN: f64 = 0.01;
/// Colours of the x, y, z components in the estimate panels.
const AXIS_COLORS: [RGBColor; 3] = [
    RGBColor(0xD6, 0x27, 0x28),
    RGBColor(0x2C, 0xA0, 0x2C),
    RGBColor(0x1F, 0x77, 0xB4),
];

/// Measured CoM line colour (the reference is dashed black).
const COM_MEAS: RGBColor = RGBColor(0x00, 0x9E, 0x73);
const REFERENCE: RGBColor = RGBColor(0x10, 0x10, 0x10);

/// A recorded closed-loop run, one entry per time sample (SI units).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrackingData {
    /// Run name for the title (may be empty).
    pub name: String,
    /// Sample times (s), increasing.
    pub t: Vec<f64>,
    /// CoM reference x_d (m).
    pub com_ref: Vec<[f64; 3]>,
    /// Measured CoM x (m).
    pub com_meas: Vec<[f64; 3]>,
    /// DCM reference ξ_d (m).
    pub dcm_ref: Vec<[f64; 3]>,
    /// Measured DCM ξ (m).
    pub dcm_meas: Vec<[f64; 3]>,
    /// Normal contact force per limb in the order of [`LIMBS`] (N; 0 when not in contact).
    pub normal_force: [Vec<f64>; 4],
    /// f_z,max per limb in the order of [`LIMBS`] (N), drawn as dashed lines.
    pub normal_force_limit: [f64; 4],
    /// Joint torques (N·m) and, for the prismatic joints, forces (N): joints `6 l .. 6 l + 6`
    /// belong to limb `l` of [`LIMBS`], joint `6 l + PRISMATIC_JOINT` is its `d` joint.
    pub tau: Vec<[f64; 24]>,
    /// Start time of each stance (s); the first is usually `t[0]`.
    pub stance_start_times: Vec<f64>,
    /// When the robot fell (s), if it did: a red vertical line in every panel.
    pub fall_time: Option<f64>,
    /// The controller's CoM-offset estimate δ̂ (m), drawn x and y solid; empty: not drawn.
    pub com_offset_estimate: Vec<[f64; 3]>,
    /// The CoM reference shift that follows δ̂ (m), x and y dashed; empty: not drawn.
    pub com_shift: Vec<[f64; 3]>,
    /// The force observer's estimate d̂ (N), x, y, z; empty: not drawn.
    pub force_estimate: Vec<[f64; 3]>,
}

impl TrackingData {
    fn validate(&self) -> Result<(), PlotError> {
        let n = self.t.len();
        validate::non_empty("tracking.t", n)?;
        validate::finite("tracking.t", self.t.iter().map(std::slice::from_ref))?;
        for (name, v) in [
            ("tracking.com_ref", &self.com_ref),
            ("tracking.com_meas", &self.com_meas),
            ("tracking.dcm_ref", &self.dcm_ref),
            ("tracking.dcm_meas", &self.dcm_meas),
        ] {
            validate::same_len(name, v.len(), n)?;
            validate::finite(name, v.iter().map(|x| &x[..]))?;
        }
        for (l, f) in self.normal_force.iter().enumerate() {
            let name = format!("tracking.normal_force.{}", LIMBS[l]);
            validate::same_len(&name, f.len(), n)?;
            validate::finite(&name, f.iter().map(std::slice::from_ref))?;
        }
        validate::finite(
            "tracking.normal_force_limit",
            self.normal_force_limit.iter().map(std::slice::from_ref),
        )?;
        for (name, v) in [
            ("tracking.com_offset_estimate", &self.com_offset_estimate),
            ("tracking.com_shift", &self.com_shift),
            ("tracking.force_estimate", &self.force_estimate),
        ] {
            if !v.is_empty() {
                validate::same_len(name, v.len(), n)?;
                validate::finite(name, v.iter().map(|x| &x[..]))?;
            }
        }
        validate::same_len("tracking.tau", self.tau.len(), n)?;
        validate::finite("tracking.tau", self.tau.iter().map(|x| &x[..]))?;
        validate::finite(
            "tracking.stance_start_times",
            self.stance_start_times.iter().map(std::slice::from_ref),
        )?;
        validate::finite(
            "tracking.fall_time",
            self.fall_time.as_slice().iter().map(std::slice::from_ref),
        )
    }

    /// Per-limb torque envelope of the five revolute joints: (min, max) over them at each sample
    /// (N·m); the prismatic joint is left out (see [`Self::prismatic_force`]).
    pub fn torque_envelope(&self, limb: usize) -> (Vec<f64>, Vec<f64>) {
        let joints = 6 * limb..6 * limb + 6;
        let d = 6 * limb + PRISMATIC_JOINT;
        self.tau
            .iter()
            .map(|tau| {
                joints
                    .clone()
                    .filter(|&j| j != d)
                    .map(|j| tau[j])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            })
            .unzip()
    }

    /// The force of the prismatic joint `d` of `limb` at each sample (N).
    pub fn prismatic_force(&self, limb: usize) -> Vec<f64> {
        self.tau
            .iter()
            .map(|tau| tau[6 * limb + PRISMATIC_JOINT])
            .collect()
    }
}

/// Draws the tracking plots of `data` into the PNG file `path`.
///
/// Twelve panels in six rows: CoM x, y, z (m) and DCM x, y, z (m), reference dashed black and
/// measured solid (`com_x` … `dcm_z`); normal contact forces of the feet and of the hands (N),
/// measured solid and each limb's f_z,max dashed, both in the limb's colour (`force_feet`,
/// `force_hands`); the torque envelopes of the legs and of the arms (N·m), a band from the
/// minimum to the maximum over the limb's five revolute joints at each time (`torque_legs`,
/// `torque_arms`); the prismatic `d` joints' forces (N) of the legs and of the arms
/// (`prismatic_legs`, `prismatic_arms`). Stances are background bands starting at
/// `stance_start_times`, with a vertical line at each later start; a fall (`fall_time`) is a
/// red vertical line in every panel, named in the legend.
///
/// # Errors
/// [`PlotError::EmptyData`] without samples, [`PlotError::LengthMismatch`] when a series does
/// not have one value per sample, [`PlotError::NonFinite`] naming the series
/// (`tracking.dcm_meas`, `tracking.normal_force.hand_l`, `tracking.tau`, …) and the index,
/// [`PlotError::Io`] when `path` cannot be created, [`PlotError::Drawing`] from plotters.
pub fn tracking(data: &TrackingData, path: &Path) -> Result<PlotInfo, PlotError> {
    data.validate()?;
    let t = &data.t;
    let t_axis = Span {
        min: t[0],
        max: t[t.len() - 1],
    };
    let mut starts: Vec<f64> = data
        .stance_start_times
        .iter()
        .map(|&s| s.clamp(t_axis.min, t_axis.max))
        .collect();
    starts.dedup();
    let stances = Stances::from_starts(&starts, t_axis.max);

    let root = output::png_root(path, TRACKING_SIZE)?;
    let title = if data.name.is_empty() {
        "Tracking: reference against measured".to_string()
    } else {
        format!("{}: tracking, reference against measured", data.name)
    };
    let body = root
        .titled(&title, style::text_colored(TITLE_SIZE, INK))
        .map_err(drawing)?;
    let fall = data.fall_time.map(|t| t.clamp(t_axis.min, t_axis.max));
    let (legend_area, panels_area) = body.split_vertically(76);
    let mut entries = vec![
        Entry::new(Swatch::Dashed(REFERENCE, 2), "reference"),
        Entry::new(Swatch::Line(COM_MEAS, 2), "CoM measured"),
        Entry::new(Swatch::Line(DCM, 2), "DCM measured"),
    ];
    for (l, name) in LIMBS.iter().enumerate() {
        entries.push(Entry::new(Swatch::Fill(LIMB[l], 0.3), *name));
    }
    entries.push(Entry::new(
        Swatch::DashedMulti(LIMB, 2),
        "f_z,max (limb colour)",
    ));
    for (a, name) in ["x", "y", "z"].iter().enumerate() {
        entries.push(Entry::new(
            Swatch::Line(AXIS_COLORS[a], 2),
            format!("estimate {name}"),
        ));
    }
    entries.push(Entry::new(Swatch::Line(TRANSITION, 1), "transition"));
    entries.push(Entry::new(
        Swatch::Fill(STANCE_BG[1], 1.0),
        "stances σ1, σ2, …",
    ));
    if let Some(t) = data.fall_time {
        entries.push(Entry::new(
            Swatch::Line(FAILURE, MARKER_WIDTH),
            format!("fall at t = {t:.3} s"),
        ));
    }
    let legend = legend::draw_rows(&legend_area, &entries)?;
    let markers = || -> Vec<Marker> {
        fall.map(|t| Marker { t, color: FAILURE })
            .into_iter()
            .collect()
    };

    let line = |points: Vec<(f64, f64)>, color, dashed| Trace {
        points,
        color,
        width: 2,
        dashed,
    };
    let axis_panel = |what: &str, r: &[[f64; 3]], m: &[[f64; 3]], color, axis: usize| Panel {
        name: format!("{}_{}", what.to_lowercase(), ["x", "y", "z"][axis]),
        y_label: format!("{what} {} (m)", ["x", "y", "z"][axis]),
        time_label: false,
        stance_labels: axis == 0,
        min_span: POSITION_MIN_SPAN,
        traces: vec![
            line(
                t.iter().zip(m).map(|(&t, v)| (t, v[axis])).collect(),
                color,
                false,
            ),
            line(
                t.iter().zip(r).map(|(&t, v)| (t, v[axis])).collect(),
                REFERENCE,
                true,
            ),
        ],
        bands: vec![],
        markers: markers(),
    };
    let force_panel = |name: &str, label: &str, limbs: [usize; 2]| Panel {
        name: name.into(),
        y_label: label.into(),
        time_label: false,
        stance_labels: false,
        min_span: FORCE_MIN_SPAN,
        traces: limbs
            .iter()
            .flat_map(|&l| {
                let f = &data.normal_force[l];
                let lim = data.normal_force_limit[l];
                [
                    line(
                        t.iter().copied().zip(f.iter().copied()).collect(),
                        LIMB[l],
                        false,
                    ),
                    line(vec![(t_axis.min, lim), (t_axis.max, lim)], LIMB[l], true),
                ]
            })
            .collect(),
        bands: vec![],
        markers: markers(),
    };
    let prismatic_panel = |name: &str, label: &str, limbs: [usize; 2]| Panel {
        name: name.into(),
        y_label: label.into(),
        time_label: false,
        stance_labels: false,
        min_span: FORCE_MIN_SPAN,
        traces: limbs
            .iter()
            .map(|&l| {
                line(
                    t.iter().copied().zip(data.prismatic_force(l)).collect(),
                    LIMB[l],
                    false,
                )
            })
            .collect(),
        bands: vec![],
        markers: markers(),
    };
    let torque_panel = |name: &str, label: &str, limbs: [usize; 2]| Panel {
        name: name.into(),
        y_label: label.into(),
        time_label: false,
        stance_labels: false,
        min_span: TORQUE_MIN_SPAN,
        traces: vec![],
        bands: limbs
            .iter()
            .map(|&l| {
                let (lo, hi) = data.torque_envelope(l);
                Band {
                    t: t.clone(),
                    lo,
                    hi,
                    color: LIMB[l],
                }
            })
            .collect(),
        markers: markers(),
    };
    // The estimates: each component its colour, the shift dashed beside the offset.
    let components = |v: &[[f64; 3]], axes: &[usize], dashed: bool| -> Vec<Trace> {
        if v.is_empty() {
            return vec![];
        }
        axes.iter()
            .map(|&a| {
                line(
                    t.iter().zip(v).map(|(&t, x)| (t, x[a])).collect(),
                    AXIS_COLORS[a],
                    dashed,
                )
            })
            .collect()
    };
    // z only when an estimate has one (the standing calibration's δ̂_z), so that a panel of
    // millimetres of x and y is not squeezed by a zero line otherwise.
    let has_z = data.com_offset_estimate.iter().any(|v| v[2] != 0.0);
    let offset_axes: &[usize] = if has_z { &[0, 1, 2] } else { &[0, 1] };
    let mut offset_traces = components(&data.com_offset_estimate, offset_axes, false);
    offset_traces.extend(components(&data.com_shift, offset_axes, true));
    let estimate_panel = |name: &str, label: &str, traces: Vec<Trace>, min_span| Panel {
        name: name.into(),
        y_label: label.into(),
        time_label: true,
        stance_labels: false,
        min_span,
        traces,
        bands: vec![],
        markers: markers(),
    };
    let panels = [
        axis_panel("CoM", &data.com_ref, &data.com_meas, COM_MEAS, 0),
        axis_panel("DCM", &data.dcm_ref, &data.dcm_meas, DCM, 0),
        axis_panel("CoM", &data.com_ref, &data.com_meas, COM_MEAS, 1),
        axis_panel("DCM", &data.dcm_ref, &data.dcm_meas, DCM, 1),
        axis_panel("CoM", &data.com_ref, &data.com_meas, COM_MEAS, 2),
        axis_panel("DCM", &data.dcm_ref, &data.dcm_meas, DCM, 2),
        force_panel("force_feet", "feet f_z (N)", [0, 1]),
        force_panel("force_hands", "hands f_z (N)", [2, 3]),
        torque_panel("torque_legs", "leg torques τ, revolute (N·m)", [0, 1]),
        torque_panel("torque_arms", "arm torques τ, revolute (N·m)", [2, 3]),
        prismatic_panel("prismatic_legs", "leg d-joint forces (N)", [0, 1]),
        prismatic_panel("prismatic_arms", "arm d-joint forces (N)", [2, 3]),
        estimate_panel(
            "estimate_com_offset",
            if has_z {
                "CoM offset est. x, y, z; shift dashed (m)"
            } else {
                "CoM offset est. x, y; shift dashed (m)"
            },
            offset_traces,
            OFFSET_MIN_SPAN,
        ),
        estimate_panel(
            "estimate_force",
            "force est. d̂ x, y, z (N)",
            components(&data.force_estimate, &[0, 1, 2], false),
            FORCE_MIN_SPAN,
        ),
    ];
    let areas = panels_area.split_evenly((7, 2));
    let infos = panels
        .iter()
        .zip(&areas)
        .map(|(p, a)| panel::draw(a, p, &stances, t_axis))
        .collect::<Result<Vec<_>, _>>()?;
    output::finish(root)?;
    Ok(PlotInfo {
        width: TRACKING_SIZE.0,
        height: TRACKING_SIZE.1,
        panels: infos,
        legend,
    })
}
