//! The plant half of `mcdcm_sim::ClosedLoop` alone: the rapier TORO in the scenario's
//! environment, started at the controller's initial posture at rest, stepped under the joint
//! torques it is given, and the measurements it reports.
//!
//! Built exactly as `ClosedLoop::new` builds its plant — the scenario planned with the
//! scenario's own seed and margin (`PlanOptions::default()`), the posture of
//! `PlanController::initial_posture` (the posture MultiContactDcm reports as `init.*`), the
//! plant of `PlanController::config` in `plant_environment` — and stepped exactly as
//! `ClosedLoop::step` steps it (`Plant::step(τ, Δt)`), so the two plants are the same function
//! of the torques, bit for bit.

use mcdcm_control::{MeasuredState, WholeBodyCom};
use mcdcm_planner::{PlanOptions, plan};
use mcdcm_plant::{NUM_JOINTS, NUM_LIMBS, Plant, Posture};
use mcdcm_sim::{ExecutionPlan, PlanController, SimOptions, plant_environment};
use nalgebra::Vector3;

use crate::variables::out;

/// The simulated robot of one instance.
#[derive(Clone)]
pub struct Simulation {
    plant: Plant,
    com_model: WholeBodyCom,
    posture: Posture,
    fall_tilt: f64,
    fallen: bool,
    steps: u64,
}

impl Simulation {
    /// Plans the scenario file at `path` (for its initial posture) and builds the plant there,
    /// at rest. An unreadable or infeasible scenario is an error naming the file.
    pub fn build(path: &std::path::Path) -> Result<Simulation, String> {
        let scenario = mcdcm_script::load_any(path, &mcdcm_script::Params::new())
            .map_err(|e| format!("scenario error: {e}"))?;
        let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
        if !outcome.feasible {
            let why = outcome
                .failure
                .map(|f| f.to_string())
                .unwrap_or_else(|| "no failure recorded".into());
            return Err(format!(
                "scenario '{}' ({}) is infeasible, so it has no initial posture: {why}",
                scenario.name,
                path.display()
            ));
        }
        let exec = ExecutionPlan::from_outcome(scenario, &outcome).map_err(|e| e.to_string())?;
        let options = SimOptions::default();
        let env = plant_environment(&exec.scenario.environment).map_err(|e| e.to_string())?;
        let control = PlanController::new(exec, options.clone()).map_err(|e| e.to_string())?;
        let mut plant = Plant::new(control.config(), &env).map_err(|e| e.to_string())?;
        let posture = control.initial_posture().clone();
        plant
            .set_configuration(&posture.base, &posture.q)
            .map_err(|e| e.to_string())?;
        Ok(Simulation {
            com_model: WholeBodyCom::new(control.config()),
            plant,
            posture,
            fall_tilt: options.fall_tilt,
            fallen: false,
            steps: 0,
        })
    }

    /// One plant step of `dt` (s) under `tau`. A plant error (a non-finite state) is an error.
    pub fn step(&mut self, tau: &[f64; NUM_JOINTS], dt: f64) -> Result<(), String> {
        self.plant
            .step(tau, dt)
            .map_err(|e| format!("plant step {}: {e}", self.steps + 1))?;
        self.steps += 1;
        if tilt(&self.plant) > self.fall_tilt {
            self.fallen = true;
        }
        Ok(())
    }

    /// Plant steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Whether the torso has tilted beyond the fall threshold at a step so far.
    pub fn fallen(&self) -> bool {
        self.fallen
    }

    /// The posture the plant started from.
    pub fn initial_posture(&self) -> &Posture {
        &self.posture
    }

    /// The simulated robot.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The Real outputs ([`out`]) of the current state. Allocates nothing.
    pub fn outputs(&self, o: &mut [f64; out::COUNT]) {
        let m = MeasuredState::from_plant(&self.plant);
        let p = m.base.translation.vector;
        let q = m.base.rotation.quaternion();
        o[out::BASE_P..out::BASE_P + 3].copy_from_slice(p.as_slice());
        o[out::BASE_Q..out::BASE_Q + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
        o[out::BASE_V..out::BASE_V + 3].copy_from_slice(m.base_linear_velocity.as_slice());
        o[out::BASE_OMEGA..out::BASE_OMEGA + 3].copy_from_slice(m.base_angular_velocity.as_slice());
        o[out::Q..out::Q + NUM_JOINTS].copy_from_slice(&m.q);
        o[out::QD..out::QD + NUM_JOINTS].copy_from_slice(&m.q_dot);
        let (com, comdot) = self.com_model.com(&m);
        o[out::COM..out::COM + 3].copy_from_slice(com.as_slice());
        o[out::COMDOT..out::COMDOT + 3].copy_from_slice(comdot.as_slice());
        for l in 0..NUM_LIMBS {
            let w = self.plant.contact_wrench(l);
            let at = out::MEASURED + l * out::MEASURED_STRIDE;
            o[at..at + 3].copy_from_slice(w.force.as_slice());
            o[at + 3..at + 6].copy_from_slice(w.torque.as_slice());
            o[at + 6] = w.normal_force;
        }
        o[out::TILT] = tilt(&self.plant);
    }
}

/// The angle between the torso's z axis and the world's (rad).
fn tilt(plant: &Plant) -> f64 {
    let z = plant.base_pose().rotation * Vector3::z();
    z.z.clamp(-1.0, 1.0).acos()
}
