//! The signal channels: one protobuf message per sample on `/com`, `/dcm`, `/vrp`,
//! `/contact_wrenches`, `/joints` and `/stance`, the groups of `trajectory.csv`, with the
//! messages of [`crate::descriptor`]. Every number is the sample's f64 as a protobuf `double`
//! (8 bytes, bit for bit, non-finite values included); encoding is a few hundred byte copies,
//! with no formatting. As proto3 encoders do, a scalar field holding its default — a double
//! whose bits are all zero (+0.0; −0.0 is written), `false`, 0 — is left out, and a reader
//! takes the default: the wrenches of limbs out of contact, most of `/contact_wrenches`, cost
//! nothing. Nested messages are always written (a `Vector3` of zeros is an empty one), so
//! every path a plot names exists in every message.

use mcdcm_plant::{JOINTS_PER_LIMB, NUM_LIMBS};
use mcdcm_sim::Sample;
use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::descriptor::{joint_field, limb_field};
use crate::protobuf::{self as pb, begin, end};

/// A `double` field, left out when it holds the default +0.0.
fn double(out: &mut Vec<u8>, field: u32, v: f64) {
    if v.to_bits() != 0 {
        pb::double(out, field, v);
    }
}

/// A `bool` field, left out when false.
fn boolean(out: &mut Vec<u8>, field: u32, v: bool) {
    if v {
        pb::boolean(out, field, v);
    }
}

/// A nested message of doubles in fields 1..=n, `field` and its length written up front
/// (9 bytes for each value that is not +0.0: fields 1..=15 have one-byte keys).
fn doubles(out: &mut Vec<u8>, field: u32, values: &[f64]) {
    debug_assert!(values.len() < 16);
    let written = values.iter().filter(|v| v.to_bits() != 0).count();
    pb::sized(out, field, 9 * written);
    for (k, v) in values.iter().enumerate() {
        double(out, k as u32 + 1, *v);
    }
}

/// A `Vector3` in `field`.
fn vec3(out: &mut Vec<u8>, field: u32, v: &Vector3<f64>) {
    doubles(out, field, &[v.x, v.y, v.z]);
}

/// Rows `at..at + 3` of a wrench as a `Vector3` in `field`.
fn part(out: &mut Vec<u8>, field: u32, w: &Vector6<f64>, at: usize) {
    doubles(out, field, &[w[at], w[at + 1], w[at + 2]]);
}

fn quat(out: &mut Vec<u8>, field: u32, q: &UnitQuaternion<f64>) {
    let c = &q.quaternion().coords; // (i, j, k, w)
    doubles(out, field, &[c[0], c[1], c[2], c[3]]);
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
        boolean(out, 6, s.planned_contact[l]);
        boolean(out, 7, s.measured_contact[l]);
        end(out, m);
    }
}

fn joint_values(out: &mut Vec<u8>, field: u32, v: &[f64]) {
    debug_assert!((0..v.len()).all(|k| joint_field(k) == k as u32 + 1));
    doubles(out, field, v);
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
    if s.stance != 0 {
        pb::uint(out, 2, s.stance as u64);
    }
    double(out, 3, s.torso_tilt);
    double(out, 4, s.w_div);
    vec3(out, 5, &s.base_position);
    quat(out, 6, &s.torso);
}

/// `/estimate` (`mcdcm.Estimate`).
pub(crate) fn write_estimate(out: &mut Vec<u8>, s: &Sample) {
    double(out, 1, s.t);
    vec3(out, 2, &s.com_true);
    vec3(out, 3, &s.com_offset_estimate);
    vec3(out, 4, &s.com_shift);
    vec3(out, 5, &s.force_estimate);
}
