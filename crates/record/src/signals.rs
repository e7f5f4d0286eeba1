//! The signal channels: one JSON message per sample on `/com`, `/dcm`, `/vrp`,
//! `/contact_wrenches`, `/joints` and `/stance`, the groups of `trajectory.csv`. Every number is
//! the sample's f64 in shortest round-trip form, so reading it back gives the same value.

use mcdcm_plant::{JOINTS_PER_LIMB, NUM_LIMBS};
use mcdcm_sim::Sample;
use nalgebra::Vector3;

use crate::frames::JOINT_NAMES;
use crate::json::{self, num, vec3};

fn open(out: &mut String, s: &Sample) {
    out.push_str("{\"t\":");
    num(out, s.t);
}

fn field(out: &mut String, key: &str, v: &Vector3<f64>) {
    out.push_str(",\"");
    out.push_str(key);
    out.push_str("\":");
    vec3(out, v);
}

/// `/com` (`mcdcm.Com`).
pub(crate) fn write_com(out: &mut String, s: &Sample) {
    open(out, s);
    field(out, "com_ref", &s.com_ref);
    field(out, "com", &s.com);
    field(out, "com_vel", &s.com_vel);
    out.push('}');
}

/// `/dcm` (`mcdcm.Dcm`).
pub(crate) fn write_dcm(out: &mut String, s: &Sample) {
    open(out, s);
    field(out, "dcm_ref", &s.dcm_ref);
    field(out, "dcm", &s.dcm);
    out.push('}');
}

/// `/vrp` (`mcdcm.Vrp`).
pub(crate) fn write_vrp(out: &mut String, s: &Sample) {
    open(out, s);
    field(out, "vrp_ref", &s.vrp_ref);
    field(out, "vrp", &s.vrp);
    out.push('}');
}

/// `/contact_wrenches` (`mcdcm.ContactWrenches`), limbs keyed by name.
pub(crate) fn write_contact_wrenches(out: &mut String, s: &Sample, limbs: &[String]) {
    open(out, s);
    for l in 0..NUM_LIMBS {
        out.push_str(",\"");
        out.push_str(&limbs[l]);
        out.push_str("\":{\"force\":");
        let w = &s.wrench[l];
        let c = &s.wrench_cmd[l];
        vec3(out, &Vector3::new(w[0], w[1], w[2]));
        field(out, "torque", &Vector3::new(w[3], w[4], w[5]));
        field(out, "force_cmd", &Vector3::new(c[0], c[1], c[2]));
        field(out, "torque_cmd", &Vector3::new(c[3], c[4], c[5]));
        out.push_str(",\"normal_force\":");
        num(out, s.normal_force[l]);
        out.push_str(",\"planned_contact\":");
        json::boolean(out, s.planned_contact[l]);
        out.push_str(",\"measured_contact\":");
        json::boolean(out, s.measured_contact[l]);
        out.push('}');
    }
    out.push('}');
}

fn joint_values(out: &mut String, key: &str, v: &[f64]) {
    out.push('"');
    out.push_str(key);
    out.push_str("\":{");
    for (k, name) in JOINT_NAMES.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push('"');
        out.push_str(name);
        out.push_str("\":");
        num(out, v[k]);
    }
    out.push('}');
}

/// `/joints` (`mcdcm.Joints`): per limb `q` and `tau` keyed by joint name.
pub(crate) fn write_joints(out: &mut String, s: &Sample, limbs: &[String]) {
    open(out, s);
    for l in 0..NUM_LIMBS {
        let r = JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1);
        out.push_str(",\"");
        out.push_str(&limbs[l]);
        out.push_str("\":{");
        joint_values(out, "q", &s.q[r.clone()]);
        out.push(',');
        joint_values(out, "tau", &s.tau[r]);
        out.push('}');
    }
    out.push('}');
}

/// `/stance` (`mcdcm.Stance`).
pub(crate) fn write_stance(out: &mut String, s: &Sample) {
    open(out, s);
    out.push_str(",\"stance\":");
    json::int(out, s.stance as u64);
    out.push_str(",\"torso_tilt\":");
    num(out, s.torso_tilt);
    out.push_str(",\"w_div\":");
    num(out, s.w_div);
    field(out, "base_position", &s.base_position);
    out.push_str(",\"torso\":");
    json::quat(out, &s.torso, true);
    out.push('}');
}
