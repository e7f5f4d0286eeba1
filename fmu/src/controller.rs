//! One control tick: the reference at t_k, the DCM controller's force (13) from the measured CoM,
//! and its distribution over the active contacts by the planner's wrench QP (Sec. V-C).
//!
//! The wrench to distribute is w_des = (f − m g, 0) at the measured CoM x, g = (0, 0, −g):
//! when tracking is exact (x = x_d, ẋ = ẋ_d) f = m ẍ_d and w_des is the planner's
//! w_d = (m ẍ_d − m g, 0). The outputs give each contact's wrench in world axes — its force and
//! its torque about the contact point — so a plant applies them where the contact is.

use mcdcm_dcm::{DcmController, Trajectory};
use mcdcm_robot::Limb;
use mcdcm_wrench::{ActiveSetSolver, SolveStatus, WrenchProblem, WrenchSolver};
use nalgebra::{Vector3, Vector6};

use crate::plan_data::PlanData;
use crate::variables::{
    STATUS_PLAN_ENDED, STATUS_QP_FAILED, STATUS_WRENCH_DIVERGENT, bool_out, int_out, real_out,
};

/// The output values of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Real outputs, by [`real_out`] slot.
    pub reals: [f64; real_out::COUNT],
    /// Integer outputs, by [`int_out`] slot.
    pub ints: [i32; int_out::COUNT],
    /// Boolean outputs, by [`bool_out`] slot.
    pub bools: [bool; bool_out::COUNT],
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            reals: [0.0; real_out::COUNT],
            ints: [0; int_out::COUNT],
            bools: [false; bool_out::COUNT],
        }
    }
}

/// The controller's scratch: the wrench QP solver, with its warm start off so that every tick
/// is a function of (t_k, inputs) alone and a restored FMU state continues bit-identically.
pub struct ControllerData {
    solver: ActiveSetSolver,
}

impl Default for ControllerData {
    fn default() -> Self {
        let mut solver = ActiveSetSolver::new();
        solver.set_warm_start(false);
        ControllerData { solver }
    }
}

fn put(out: &mut [f64], at: usize, v: &Vector3<f64>) {
    out[at] = v.x;
    out[at + 1] = v.y;
    out[at + 2] = v.z;
}

impl ControllerData {
    /// The tick at `t_k` (s) on the reference `reference` (the plan's, or the one started from
    /// the measured state) with measured CoM `x` (m) and velocity `xdot` (m/s) and gain `k_xi`
    /// (1/s). Allocates nothing once the solver is warm.
    pub fn tick(
        &mut self,
        plan: &PlanData,
        reference: &Trajectory,
        k_xi: f64,
        t_k: f64,
        x: &Vector3<f64>,
        xdot: &Vector3<f64>,
        out: &mut Outputs,
    ) {
        let robot = &plan.scenario.robot;
        let b = reference.b();
        let s = reference.eval(t_k);
        let r = &mut out.reals;
        put(r, real_out::X_D, &s.com);
        put(r, real_out::XDOT_D, &s.com_vel);
        put(r, real_out::XDDOT_D, &s.com_acc);
        put(r, real_out::XI_D, &s.dcm);
        put(r, real_out::NU_D, &s.vrp);
        let xi = x + xdot * b; // (1)
        put(r, real_out::XI, &xi);
        put(r, real_out::E_XI, &(xi - s.dcm));
        let controller = DcmController::new(robot.mass, b, Vector3::repeat(k_xi));
        let f = controller.force(x, xdot, &s.com, &s.com_vel, &s.com_acc); // (13), (14)
        put(r, real_out::F, &f);
        r[real_out::TOTAL] = plan.total;
        // The internal plant's measurements do not exist with an external plant.
        r[real_out::PLANT_BLOCK].fill(0.0);
        out.bools[bool_out::PLANT_BLOCK].fill(false);

        // After the end the limbs hold their last contacts and the last stance stays active.
        let t_ref = t_k.min(plan.total);
        let stance = plan.stance_at(t_ref);
        out.ints[int_out::STANCE] = stance as i32;
        for limb in Limb::ALL {
            let base = real_out::LIMBS + limb.index() * real_out::LIMB_STRIDE;
            r[base..base + 6].fill(0.0);
            let p_d = plan.timeline.reference(limb, t_ref);
            put(r, base + real_out::P_D, &p_d.unwrap_or_else(Vector3::zeros));
            out.bools[bool_out::HAS_REFERENCE + limb.index()] = p_d.is_some();
            out.bools[bool_out::ACTIVE + limb.index()] = plan.stance_active[stance][limb.index()];
        }

        // w_des = (f − m g, 0) with g = (0, 0, −g), at the measured CoM.
        let w_des = Vector6::new(f.x, f.y, f.z + robot.mass * robot.gravity, 0.0, 0.0, 0.0);
        let problem = WrenchProblem {
            contacts: &plan.stance_contacts[stance],
            com: *x,
            w_d: w_des,
            q_diag: plan.scenario.params.q_diag,
        };
        let sol = self.solver.solve(&problem);
        let mut status = 0;
        if t_k > plan.total {
            status |= STATUS_PLAN_ENDED;
        }
        if sol.status != SolveStatus::Solved {
            status |= STATUS_QP_FAILED;
        } else if !sol.is_feasible(plan.scenario.params.w_div_max) {
            status |= STATUS_WRENCH_DIVERGENT;
        }
        out.ints[int_out::STATUS] = status;
        r[real_out::W_DIV] = sol.w_div_norm();
        for (k, (c, limb)) in plan.stance_contacts[stance]
            .iter()
            .zip(&plan.stance_limbs[stance])
            .enumerate()
        {
            let w = &sol.wrenches[k];
            let force = c.rotation * w.fixed_rows::<3>(0);
            let torque = c.rotation * w.fixed_rows::<3>(3);
            let base = real_out::LIMBS + limb.index() * real_out::LIMB_STRIDE;
            put(r, base, &force);
            put(r, base + 3, &torque);
        }
    }
}
