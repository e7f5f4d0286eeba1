//! The outputs both controller FMUs (MultiContactDcm and RobotDcm) give with the same names,
//! units and meaning, so that one master (the sweeps of `mcdcm-sweep`) reads either: `metrics.*`
//! (a run's numbers, as `mcdcm run`'s summary.json) and `retiming.*` (the plan clock).

/// The `metrics.*` outputs in slot order: name, unit, description.
pub const METRICS_NAMES: [(&str, &str, &str); 7] = [
    (
        "comRms",
        "m",
        "RMS of |x - x_d| over the internal plant's ticks from the first through the last completed one (summary.json com_rms_m)",
    ),
    (
        "comMax",
        "m",
        "Largest |x - x_d| over those ticks (summary.json com_max_m)",
    ),
    (
        "finalComError",
        "m",
        "|x - x_d| at the last completed tick (summary.json final_com_error_m)",
    ),
    (
        "maxTilt",
        "rad",
        "Largest torso tilt over those ticks (summary.json max_torso_tilt_deg, in rad)",
    ),
    (
        "footSlip",
        "m",
        "Largest tangential slip of a foot in a held contact over those ticks (summary.json max_foot_slip_m)",
    ),
    (
        "handSlip",
        "m",
        "Largest tangential slip of a hand in a held contact over those ticks (summary.json max_hand_slip_m)",
    ),
    (
        "fallTime",
        "s",
        "Plan time at which the robot was found fallen (summary.json fall_time_s); -1 while it has not fallen",
    ),
];

/// The `retiming.*` outputs in slot order: name, unit, description.
pub const RETIMING_NAMES: [(&str, &str, &str); 2] = [
    (
        "planTime",
        "s",
        "Plan time tau of the last tick: the time the references, the contact schedule and the limbs' targets were read at; it stops before a lift-off while the measured DCM is too far from the plan for the stance after it (trajectory.csv plan_time)",
    ),
    (
        "delay",
        "s",
        "How far the plan clock lags behind the time, t - tau (summary.json retiming.delay_s); mcdcm run runs this much longer than the plan + its settle time, and a master that wants the same run does too",
    ),
];
