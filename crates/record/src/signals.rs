//! The signal channels: one protobuf message per sample on `/com`, `/dcm`, `/vrp`,
//! `/contact_wrenches`, `/joints` and `/stance`, the groups of `trajectory.csv`, with the
//! messages of [`crate::descriptor`]. Every number is the sample's f64 as a protobuf `double`
//! (8 bytes, bit for bit, non-finite values included); encoding is a few hundred byte copies,
//! with no formatting.

use mcdcm_plant::{JOINTS_PER_LIMB, NUM_LIMBS};
use mcdcm_sim::Sample;
use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::descriptor::{joint_field, limb_field};
use crate::protobuf::{self as pb, begin, double, end};

/// A `Vector3` in `field`.
fn vec3(out: &mut Vec<u8>, field: u32, v: &Vector3<f64>) {
    let m = begin(out, field);
    double(out, 1, v.x);
    double(out, 2, v.y);
    double(out, 3, v.z);
    end(out, m);
}

/// Rows `at..at + 3` of a wrench as a `Vector3` in `field`.
fn part(out: &mut Vec<u8>, field: u32, w: &Vector6<f64>, at: usize) {
    let m = begin(out, field);
    double(out, 1, w[at]);
    double(out, 2, w[at + 1]);
    double(out, 3, w[at + 2]);
    end(out, m);
}

fn quat(out: &mut Vec<u8>, field: u32, q: &UnitQuaternion<f64>) {
    let c = &q.quaternion().coords; // (i, j, k, w)
    let m = begin(out, field);
    double(out, 1, c[0]);
    double(out, 2, c[1]);
    double(out, 3, c[2]);
    double(out, 4, c[3]);
    end(out, m);
}

/// `/com` (`mcdcm.Com`).
pub(crate) fn write_com(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    vec3(out, 2, &s.com_ref);
    vec3(out, 3, &s.com);
    vec3(out, 4, &s.com_vel);
}

/// `/dcm` (`mcdcm.Dcm`).
pub(crate) fn write_dcm(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    vec3(out, 2, &s.dcm_ref);
    vec3(out, 3, &s.dcm);
}

/// `/vrp` (`mcdcm.Vrp`).
pub(crate) fn write_vrp(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    vec3(out, 2, &s.vrp_ref);
    vec3(out, 3, &s.vrp);
}

/// `/contact_wrenches` (`mcdcm.ContactWrenches`), one `LimbWrench` per limb.
pub(crate) fn write_contact_wrenches(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    for l in 0..NUM_LIMBS {
        let m = begin(out, limb_field(l));
        part(out, 1, &s.wrench[l], 0);
        part(out, 2, &s.wrench[l], 3);
        part(out, 3, &s.wrench_cmd[l], 0);
        part(out, 4, &s.wrench_cmd[l], 3);
        double(out, 5, s.normal_force[l]);
        pb::boolean(out, 6, s.planned_contact[l]);
        pb::boolean(out, 7, s.measured_contact[l]);
        end(out, m);
    }
}

fn joint_values(out: &mut Vec<u8>, field: u32, v: &[f64]) {
    let m = begin(out, field);
    for (k, value) in v.iter().enumerate() {
        double(out, joint_field(k), *value);
    }
    end(out, m);
}

/// `/joints` (`mcdcm.Joints`): per limb `q` and `tau` by joint name.
pub(crate) fn write_joints(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    for l in 0..NUM_LIMBS {
        let r = JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1);
        let m = begin(out, limb_field(l));
        joint_values(out, 1, &s.q[r.clone()]);
        joint_values(out, 2, &s.tau[r]);
        end(out, m);
    }
}

/// `/stance` (`mcdcm.Stance`).
pub(crate) fn write_stance(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    pb::uint(out, 2, s.stance as u64);
    double(out, 3, s.torso_tilt);
    double(out, 4, s.w_div);
    vec3(out, 5, &s.base_position);
    quat(out, 6, &s.torso);
}
