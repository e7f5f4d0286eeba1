//! Tracking plots of a synthetic run built from step_over's reference: the measured CoM and
//! DCM are the reference plus 5 mm · sin(2π t / 1.3 s) on each axis, the foot forces share m g
//! between the feet, the hand forces stay below their 50 N limit and the torques are
//! sinusoids. Twelve panels whose axes fit the data; the force panels include their limits,
//! the torque panels the per-limb envelopes of the revolute joints and the prismatic panels the
//! `d` joints' forces (N), kept apart from the torques (N·m).

mod common;

use std::f64::consts::TAU;

use common::{assert_data_fill_axes, assert_rich_png, cleanup, keep_sample, step_over, temp_png};
use mcdcm_plot::TrackingData;

/// Amplitude of the synthetic tracking error (m).
const ERR: f64 = 0.005;

fn synthetic() -> TrackingData {
    let plan = step_over();
    let t: Vec<f64> = plan.samples.iter().map(|s| s.t).collect();
    let wiggle = |x: [f64; 3], t: f64| x.map(|v| v + ERR * (TAU * t / 1.3).sin());
    let weight = plan.robot.mass * plan.robot.gravity;
    let share = |t: f64| 0.5 + 0.4 * (TAU * t / plan.total).sin();
    let limits = ["foot_r", "foot_l", "hand_r", "hand_l"].map(|l| plan.robot.limbs[l].fz_max);
    TrackingData {
        name: "synthetic step_over".into(),
        com_ref: plan.samples.iter().map(|s| s.com).collect(),
        com_meas: plan.samples.iter().map(|s| wiggle(s.com, s.t)).collect(),
        dcm_ref: plan.samples.iter().map(|s| s.dcm).collect(),
        dcm_meas: plan.samples.iter().map(|s| wiggle(s.dcm, s.t)).collect(),
        normal_force: [
            t.iter().map(|&t| weight * share(t)).collect(),
            t.iter().map(|&t| weight * (1.0 - share(t))).collect(),
            t.iter()
                .map(|&t| 10.0 + 5.0 * (TAU * t / 2.0).sin())
                .collect(),
            t.iter()
                .map(|&t| 30.0 + 15.0 * (TAU * t / 3.0).cos())
                .collect(),
        ],
        normal_force_limit: limits,
        tau: t
            .iter()
            .map(|&t| {
                std::array::from_fn(|j| {
                    (20.0 + j as f64) * (TAU * t / (1.0 + 0.1 * j as f64)).sin()
                })
            })
            .collect(),
        stance_start_times: std::iter::once(0.0)
            .chain(plan.transitions.iter().copied())
            .collect(),
        fall_time: None,
        com_offset_estimate: t
            .iter()
            .map(|&t| [0.02 * (1.0 - (-2.0 * t).exp()), -0.01 * t / plan.total, 0.0])
            .collect(),
        com_shift: t
            .iter()
            .map(|&t| [0.02 * (1.0 - (-t).exp()), -0.01 * t / plan.total, 0.0])
            .collect(),
        force_estimate: t
            .iter()
            .map(|&t| [3.0 * (TAU * t).sin(), -2.0, 40.0 * t / plan.total])
            .collect(),
        t,
    }
}

#[test]
fn tracking_has_fourteen_panels_that_fit_their_data() {
    let data = synthetic();
    let png = temp_png("step_over_tracking.png");
    let info = mcdcm_plot::tracking(&data, &png).expect("tracking drawn");
    keep_sample(&png);
    assert_rich_png(&png, &info);
    let names: Vec<&str> = info.panels.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "com_x",
            "dcm_x",
            "com_y",
            "dcm_y",
            "com_z",
            "dcm_z",
            "force_feet",
            "force_hands",
            "torque_legs",
            "torque_arms",
            "prismatic_legs",
            "prismatic_arms",
            "estimate_com_offset",
            "estimate_force"
        ]
    );
    for p in &info.panels {
        assert_data_fill_axes(p);
    }
    // The measured CoM z swings ±5 mm about a constant reference: the panel spans ≥ 1 cm.
    let z = info.panel("com_z").expect("com_z");
    assert!(
        z.y_data.len() >= 2.0 * ERR * 0.99,
        "com_z data {:?}",
        z.y_data
    );
    // Limits are part of what is drawn: the hands' panel reaches f_z,max = 50 N.
    let hands = info.panel("force_hands").expect("force_hands");
    assert_eq!(
        hands.y_data.max,
        data.normal_force_limit[2].max(data.normal_force_limit[3])
    );
    // The envelope of the legs is the min and max over their revolute joints (0..12 without
    // the prismatic joints 2 and 8), the prismatic panel the min and max of joints 2 and 8.
    let fold = |j: &dyn Fn(usize) -> bool| {
        data.tau
            .iter()
            .flat_map(|tau| (0..12).filter(|&k| j(k)).map(|k| tau[k]))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    // The estimate panels span what they draw: the offset x rises to (nearly) 2 cm, d̂_z to
    // (nearly) 40 N.
    let offset = info
        .panel("estimate_com_offset")
        .expect("estimate_com_offset");
    assert!(
        offset.y_data.max > 0.019 && offset.y_data.max <= 0.02,
        "{:?}",
        offset.y_data
    );
    assert!(offset.y_label.contains("(m)"), "{}", offset.y_label);
    let force = info.panel("estimate_force").expect("estimate_force");
    let fz_max = data
        .force_estimate
        .iter()
        .map(|f| f[2])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(fz_max > 39.0);
    assert_eq!(force.y_data.max, fz_max);
    assert!(
        force.y_data.min <= -2.0 && force.y_data.min >= -3.0,
        "{:?}",
        force.y_data
    );
    let legs = info.panel("torque_legs").expect("torque_legs");
    assert_eq!((legs.y_data.min, legs.y_data.max), fold(&|k| k % 6 != 2));
    assert!(legs.y_label.contains("N·m"), "{}", legs.y_label);
    let d = info.panel("prismatic_legs").expect("prismatic_legs");
    assert_eq!((d.y_data.min, d.y_data.max), fold(&|k| k % 6 == 2));
    assert!(d.y_label.contains("(N)"), "{}", d.y_label);
    cleanup(&png);
}

#[test]
fn torque_envelope_is_min_and_max_over_the_limbs_revolute_joints() {
    let mut data = TrackingData::default();
    let mut tau = [0.0; 24];
    tau[12..18].copy_from_slice(&[3.0, -2.0, 690.0, 0.0, 1.0, -4.25]);
    tau[18] = 100.0; // the next limb's first joint must not count
    data.tau = vec![tau];
    // Joint 2 of a limb is the prismatic d (a force, N): not in the torque envelope.
    assert_eq!(data.torque_envelope(2), (vec![-4.25], vec![3.0]));
    assert_eq!(data.prismatic_force(2), vec![690.0]);
    assert_eq!(data.torque_envelope(0), (vec![0.0], vec![0.0]));
}
