//! # RobotDcm: the model of the FMU of a URDF humanoid's planner and controller
//!
//! `mcdcm run --urdf-robot`'s controller half as an FMI 2.0 co-simulation model for an external
//! plant (MuJoCo, a robot's own simulator): at initialization it plans the `scenario` on the
//! robot's derived planning model; then at each communication point t_k = t_0 + k Δt
//! (Δt = `controlPeriod`) it maps the measured floating-base state — the base link's pose and
//! twist `sensor.base.*` and every joint's position and velocity `sensor.q.<joint>`,
//! `sensor.qd.<joint>` — to the joint torques `tau.<joint>` of
//! [`mcdcm_sim::TreePlanController`]: the schedule's limb tasks, the plan's CoM reference on the
//! re-timed clock, the DCM force (13)/(14) with the force observer and CoM-offset estimate, the
//! wrench QP over the stance's contacts, τ = g_q − Σ J_kᵀ (F_k + D v_k) plus impedances, the
//! posture PD and the joint-limit springs, fall detection and the fallback. `init.*` is the
//! posture at rest the plan starts from, for the plant's initial state.
//!
//! **Which robot.** One library serves every robot; an FMU is packed for one
//! (`mcdcm-fmu-package --robot DESCRIPTION`): its resources/ hold the repository's
//! `scenarios/` and `scripts/`, the URDF the description names (under `robot-data/`, the root
//! of its `package://` path) and `robot.txt`, which names the description and the default
//! scenario. The variables follow the robot's URDF joints in tree order, named
//! `sensor.q.<joint>`, `sensor.qd.<joint>`, `tau.<joint>`, `init.q.<joint>` (a joint name that
//! is not an identifier is quoted, `'…'`), in SI units: rad, rad/s and N·m for revolute joints,
//! m, m/s and N for prismatic ones. fmi2Instantiate loads the robot from the resources and
//! accepts the GUID of the interface it makes, so the library refuses another robot's
//! modelDescription.
//!
//! Layers: [`robot`] (the robot from the resources), [`variables`] (its table),
//! [`instance`] (state machine, getters and setters, the tick; implements
//! [`mcdcm_fmi2::Model`]), [`snapshot`] (FMU states, in memory only), [`model_description`]
//! (the XML and GUID), [`package`] (the `.fmu` entries).

pub mod instance;
pub mod logger;
pub mod model_description;
pub mod package;
pub mod robot;
pub mod snapshot;
pub mod variables;
