//! A sample with NaN and ±∞ in it (what a diverging run can produce) is recorded like any
//! other: the protobuf doubles of the signal channels carry the values bit for bit (NaN with its
//! payload), the JSON scene writes `null` there, and the file reads back.

mod common;

use common::protobuf::{Wire, records};
use common::{planned, read_back, temp_file};
use mcdcm_plant::PlantConfig;
use mcdcm_record::McapRecorder;
use mcdcm_sim::{ClosedLoop, SimOptions};

fn double(msg: &[u8], field: u32) -> u64 {
    records(msg)
        .expect("message decodes")
        .into_iter()
        .find_map(|(n, w)| match (n, w) {
            (n, Wire::I64(bits)) if n == field => Some(bits),
            _ => None,
        })
        .unwrap_or_else(|| panic!("double field {field}"))
}

#[test]
fn non_finite_signals_survive() {
    let (plan, plan_json) = planned("wall_lean");
    let path = temp_file("non-finite");
    let mut rec =
        McapRecorder::create(&path, &plan, &plan_json, &PlantConfig::toro()).expect("recorder");
    let mut sim = ClosedLoop::new(plan, SimOptions::default()).expect("closed loop");
    let odd_nan = f64::from_bits(0x7ff8_0000_dead_beef);
    let mut written = Vec::new();
    for _ in 0..3 {
        let mut s = *sim.step().expect("tick");
        s.com.x = odd_nan;
        s.w_div = f64::INFINITY;
        s.torso_tilt = f64::NEG_INFINITY;
        s.tau[3] = f64::NAN;
        rec.write(&s).expect("write");
        written.push(s);
    }
    rec.finish().expect("finish");

    let (_, messages) = read_back(&path);
    for (k, s) in written.iter().enumerate() {
        let com = &messages["/com"][k];
        assert_eq!(com.json["com"]["x"], "NaN");
        // mcdcm.Com field 3 is `com`, a Vector3 whose field 1 is x.
        let inner = records(&com.data)
            .unwrap()
            .into_iter()
            .find_map(|(n, w)| match (n, w) {
                (3, Wire::Len(b)) => Some(b.to_vec()),
                _ => None,
            })
            .expect("com field");
        assert_eq!(double(&inner, 1), odd_nan.to_bits(), "NaN payload kept");
        let stance = &messages["/stance"][k];
        assert_eq!(stance.json["w_div"], "Infinity");
        assert_eq!(stance.json["torso_tilt"], "-Infinity");
        assert_eq!(double(&stance.data, 4), f64::INFINITY.to_bits());
        let joints = &messages["/joints"][k].json;
        assert_eq!(joints["foot_r"]["tau"]["gamma1"], "NaN");
        assert_eq!(
            joints["foot_r"]["tau"]["alpha"].as_f64(),
            Some(s.tau[0]),
            "finite neighbours unchanged"
        );
    }
    // The scene of the first sample (JSON) has null where the measured CoM was NaN.
    let scene = &messages["/scene"][0].json;
    let com = scene["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "com")
        .expect("com entity");
    assert!(
        com["spheres"][1]["pose"]["position"]["x"].is_null(),
        "{com}"
    );
}
