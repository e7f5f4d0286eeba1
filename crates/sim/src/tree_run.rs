//! A plan executed on a URDF robot: the schedule's limb tasks and the plan's CoM reference
//! (with the re-timed clock) drive [`TreeBalanceController`] on the measured state of the
//! robot's own rapier multibody ([`crate::tree_plant`]); fall detection, the fallback after a
//! fall and the metrics are [`crate::ClosedLoop`]'s. The [`Sample`]s carry everything but the
//! joint columns (`q`, `tau`: TORO's 24 joints), which stay zero.

use crate::closed_loop::SimOptions;
use crate::environment::plant_environment;
use crate::error::SimError;
use crate::metrics::{Metrics, Summary};
use crate::plan::ExecutionPlan;
use crate::sample::Sample;
use crate::tree_loop::{measure, tree_plant};
use crate::tree_plan_controller::TreePlanController;
use mcdcm_control::{BalanceGains, TreeBalanceController, TreeMeasured};
use mcdcm_plant::{NUM_LIMBS, TreePlant, TreeWorldSettings};
use mcdcm_robot::Limb;
use mcdcm_urdf::UrdfRobot;

/// The end-effector dampers of a supporting limb of a tree robot (N·s/m, N·m·s/rad), for a
/// base of smallest principal moment `base_inertia` (kg·m²) at CoM height `height` (m) and
/// control period `dt` (s): D_lin = min(500, 2.5 I / (Δt h²)), D_ang = D_lin / 50.
///
/// The dampers act on the end effectors' world twists, so through the legs they also damp the
/// base: about D_lin h² on its rotation, applied explicitly once per tick, which a base of
/// inertia I carries only while D Δt / I stays of order one. TORO's torso (I ≥ 1 kg·m²) takes
/// the controller's 500 and 10 (the cap); a humanoid's pelvis is light (G1's 0.008 kg·m²,
/// Talos's 0.04): measured, G1 diverged within 10 ms with 500/10 and within 1 s of step_over
/// with 100/2, and stood with 50/1 (this rule gives G1 45/0.9, Talos 149/3).
pub fn tree_contact_damping(base_inertia: f64, height: f64, dt: f64) -> (f64, f64) {
    let linear = (2.5 * base_inertia / (dt * height * height)).min(500.0);
    (linear, linear / 50.0)
}

/// `gains` adapted to the tree robot `robot` with time constant `b` (s) and control period
/// `dt` (s): b and Δt set; the contact dampers from [`tree_contact_damping`] (the base's
/// smallest principal moment, the CoM height b² g) and the swing impedances' damping capped by
/// them; the CoP margin at most a tenth of the narrowest sole's width (G1's is 5 cm wide; the
/// controller's 1 cm on each side would leave it 3 cm).
pub fn tree_gains(robot: &UrdfRobot, mut gains: BalanceGains, b: f64, dt: f64) -> BalanceGains {
    gains.b = b;
    gains.dt = dt;
    let base_inertia = robot.tree.bodies[0]
        .inertia
        .symmetric_eigen()
        .eigenvalues
        .min();
    let (d_linear, d_angular) = tree_contact_damping(base_inertia, b * b * robot.gravity, dt);
    (gains.d_contact_linear, gains.d_contact_angular) = (d_linear, d_angular);
    let narrowest = robot
        .end_effectors
        .iter()
        .filter(|ee| ee.limb.starts_with("foot"))
        .map(|ee| (ee.cop_max[0] - ee.cop_min[0]).min(ee.cop_max[1] - ee.cop_min[1]))
        .fold(f64::INFINITY, f64::min);
    gains.cop_margin = gains.cop_margin.min(0.1 * narrowest);
    // The swing impedances damp the end effectors' world twists too, so the same bound.
    for limb_gains in [&mut gains.foot, &mut gains.hand] {
        limb_gains.d_linear = limb_gains.d_linear.min(d_linear);
        limb_gains.d_angular = limb_gains.d_angular.min(d_angular);
    }
    gains
}

/// What one tick on a tree plant adds to its [`Sample`] and to the run's [`Metrics`] around
/// the controller's tick, written once for [`TreePlanLoop`] and the RobotDcm FMU's internal
/// plant: before it, the plant's measured contact wrenches and end-effector positions; after
/// it, the plant's own CoM (`com_true`), the VRP the measured forces give, the tick's
/// metrics (the swing clearance of the limbs in flight) and a fall the tick found.
#[derive(Debug, Clone, Copy)]
pub struct TreeTickAccount {
    fz_max: [f64; NUM_LIMBS],
    threshold: f64,
}

impl TreeTickAccount {
    /// The account of `control`'s plan, and the empty metrics of its run (the contacts the
    /// plan starts in are no events).
    pub fn new(control: &TreePlanController) -> (Self, Metrics) {
        let model = &control.plan().scenario.robot;
        let mut fz_max = [0.0; NUM_LIMBS];
        for limb in Limb::ALL {
            fz_max[limb.index()] = model.limb(limb).fz_max;
        }
        let account = Self {
            fz_max,
            threshold: control.options().contact_threshold,
        };
        (account, Metrics::new(control.commands().map(|c| c.holding)))
    }

    /// Before the tick: `plant`'s contact wrenches and contact frames into `s`.
    pub fn before(&self, plant: &TreePlant, s: &mut Sample) {
        for l in 0..NUM_LIMBS {
            let position = plant.contact_pose(l).translation.vector;
            s.set_measured_contact(l, &plant.contact_wrench(l), position, self.threshold);
        }
    }

    /// After `control`'s tick (`was_fallen`: whether it had found a fall before it): the
    /// plant's CoM and the measured VRP into `s`, and the tick into `metrics`.
    pub fn after(
        &self,
        plant: &TreePlant,
        control: &TreePlanController,
        was_fallen: bool,
        s: &mut Sample,
        metrics: &mut Metrics,
    ) {
        s.com_true = plant.com();
        let mut normals = [None; NUM_LIMBS];
        let mut clearance: Option<f64> = None;
        for (l, command) in control.commands().iter().enumerate() {
            normals[l] = command.contact_normal;
            if command.swinging
                && let Some((d, _)) = plant.contact_clearance(l)
            {
                clearance = Some(clearance.map_or(d, |c: f64| c.min(d)));
            }
        }
        let model = &control.plan().scenario.robot;
        s.set_measured_vrp(control.time_constant(), model.mass, model.gravity);
        metrics.add(s, &normals, &self.fz_max, clearance);
        if !was_fallen && let Some(at) = control.fell_at() {
            metrics.fell(at);
        }
    }
}

/// A plan on a URDF robot, closed loop: [`TreePlanController`] on the measured state of the
/// robot's rapier multibody.
pub struct TreePlanLoop {
    control: TreePlanController,
    plant: TreePlant,
    measured: TreeMeasured,
    metrics: Metrics,
    sample: Sample,
    account: TreeTickAccount,
    k: u64,
    last_tick: u64,
    plant_seconds: f64,
}

impl TreePlanLoop {
    /// The robot `robot` (its description; the plan's robot model is the one derived from it)
    /// standing at the plan's start, the scenario's environment around it. The plant is built
    /// with `options`' model error ([`mcdcm_plant::ModelError::apply_to_tree`]; its friction
    /// replaces `settings.friction`) and pushed by `options.push`; the controller keeps the
    /// nominal tree.
    pub fn new(
        plan: ExecutionPlan,
        options: SimOptions,
        robot: &UrdfRobot,
        settings: TreeWorldSettings,
    ) -> Result<Self, SimError> {
        let env = plant_environment(&plan.scenario.environment)?;
        let control = TreePlanController::new(plan, options.clone(), robot)?;
        let (base, q) = control.initial_posture();
        let (base, q) = (*base, q.to_vec());
        let simulated = UrdfRobot {
            tree: options.model_error.apply_to_tree(&robot.tree)?,
            ..robot.clone()
        };
        let settings = TreeWorldSettings {
            friction: options.model_error.friction,
            ..settings
        };
        let mut plant = tree_plant(&simulated, &env, settings)?;
        plant.set_configuration(&base, &q)?;
        let last_tick = options.last_tick(control.plan().total);
        let (account, metrics) = TreeTickAccount::new(&control);
        Ok(Self {
            measured: TreeMeasured::at_rest(base, q),
            control,
            plant,
            metrics,
            sample: Sample::default(),
            account,
            k: 0,
            last_tick,
            plant_seconds: 0.0,
        })
    }

    /// The simulated robot.
    pub fn plant(&self) -> &TreePlant {
        &self.plant
    }

    /// The controller half.
    pub fn plan_controller(&self) -> &TreePlanController {
        &self.control
    }

    /// The tree balance controller.
    pub fn controller(&self) -> &TreeBalanceController {
        self.control.controller()
    }

    /// Ticks a full run takes (the plan, the settling time, the re-timing's delay so far).
    pub fn total_ticks(&self) -> u64 {
        let dt = self.control.options().dt;
        self.last_tick + (self.control.retimer().delay() / dt).ceil() as u64
    }

    /// Whether the run is over: every tick done, or fallen.
    pub fn finished(&self) -> bool {
        self.k >= self.total_ticks() || self.metrics.fallen()
    }

    /// Time of the next tick (s).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.control.options().dt
    }

    /// Wall-clock time in the plant's steps so far (s).
    pub fn plant_seconds(&self) -> f64 {
        self.plant_seconds
    }

    /// One tick: measure, the controller half, the metrics, one plant step.
    pub fn step(&mut self) -> Result<&Sample, SimError> {
        let t = self.time();
        measure(&self.plant, &mut self.measured);
        let dt = self.control.options().dt;
        let s = &mut self.sample;
        self.account.before(&self.plant, s);
        let was_fallen = self.control.fell_at().is_some();
        self.control.tick(t, &self.measured, s)?;
        self.account
            .after(&self.plant, &self.control, was_fallen, s, &mut self.metrics);
        if let Some(push) = &self.control.options().push {
            self.plant
                .set_base_external_force(push.force_on_tick(self.k, dt));
        }
        let start = std::time::Instant::now();
        self.plant.step(self.control.torques(), dt)?;
        self.plant_seconds += start.elapsed().as_secs_f64();
        self.k += 1;
        Ok(&self.sample)
    }

    /// The metrics so far; `wall_s` the wall-clock time the run took (s).
    pub fn summary(&self, wall_s: f64) -> Summary {
        let c = &self.control;
        crate::closed_loop::run_summary(
            &self.metrics,
            c.plan(),
            c.schedule(),
            c.options(),
            c.retimer(),
            c.calibration(),
            wall_s,
        )
    }
}

/// Runs `plan` on `robot` closed loop ([`TreePlanLoop`]) and, with `output.dir`, writes
/// `summary.json` and `trajectory.csv` there (TORO's columns, the joint columns named after the
/// URDF's joints: `tau.<joint>`, `q.<joint>`, [`crate::csv_columns_named`]).
/// `progress(t, t_end)` every 100 ticks and at the end. A fall ends the run early and is in
/// the summary, not an error.
pub fn run_tree(
    plan: ExecutionPlan,
    options: SimOptions,
    robot: &UrdfRobot,
    settings: TreeWorldSettings,
    output: crate::RunOutput<'_>,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<crate::RunResult, SimError> {
    run_tree_with(
        plan,
        options,
        robot,
        settings,
        output,
        progress,
        &mut |_, _| Ok(()),
    )
}

/// What [`run_tree_with`] hands every tick's sample and joint positions (tree order) to; an
/// `Err` ends the run.
pub type TreeSampleSink<'a> = dyn FnMut(&Sample, &[f64]) -> Result<(), String> + 'a;

/// [`run_tree`] that also hands every sample and the tree's measured joint positions (tree
/// order) to `on_sample` (a recorder); its error ends the run as [`SimError::Sink`].
pub fn run_tree_with(
    plan: ExecutionPlan,
    options: SimOptions,
    robot: &UrdfRobot,
    settings: TreeWorldSettings,
    output: crate::RunOutput<'_>,
    progress: &mut dyn FnMut(f64, f64),
    on_sample: &mut TreeSampleSink<'_>,
) -> Result<crate::RunResult, SimError> {
    let mut sim = TreePlanLoop::new(plan, options, robot, settings)?;
    let mut csv = match output.dir {
        Some(dir) => {
            crate::run::create_dir(dir)?;
            let names: Vec<String> = robot
                .tree
                .bodies
                .iter()
                .filter_map(|b| b.joint.as_ref().map(|j| j.name.clone()))
                .collect();
            Some(crate::CsvRecorder::create_named(
                &dir.join("trajectory.csv"),
                &names,
            )?)
        }
        None => None,
    };
    let t_end = sim.total_ticks() as f64 * sim.control.options().dt;
    let mut samples = Vec::new();
    if output.keep_samples {
        samples.reserve(sim.total_ticks() as usize);
    }
    let mut wall = 0.0;
    while !sim.finished() {
        let start = std::time::Instant::now();
        let sample = *sim.step()?;
        wall += start.elapsed().as_secs_f64();
        if let Some(csv) = csv.as_mut() {
            csv.write_joints(&sample, sim.control.torques(), &sim.measured.q)?;
        }
        on_sample(&sample, &sim.measured.q).map_err(SimError::Sink)?;
        if output.keep_samples {
            samples.push(sample);
        }
        if sim.k % 100 == 0 {
            progress(sim.time(), t_end);
        }
    }
    progress(sim.time(), t_end);
    let summary = sim.summary(wall);
    if let (Some(dir), Some(csv)) = (output.dir, csv) {
        csv.finish()?;
        crate::run::write_summary(dir, &summary)?;
    }
    Ok(crate::RunResult { summary, samples })
}
