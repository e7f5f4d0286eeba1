//! `recordPath`: an instance with the internal plant records every tick of its run to an MCAP
//! file (the `mcdcm run` recording): after 300 steps of 1 ms and fmi2Terminate the file reads
//! back with the mcap crate with one `/com` message per tick (ticks 0..=300) at t_k, whose
//! measured CoM equals the FMU's `plant.com.x` output of that tick. With the external plant a
//! recordPath is an error at initialization; an unwritable path too. Prints the cost of a
//! doStep with and without recording (the recording is encoded on a worker thread).

use std::ffi::CString;
use std::path::PathBuf;
use std::time::Instant;

use MultiContactDcm::fmi2_types::{Fmi2CallbackFunctions, Status};
use MultiContactDcm::instance::Instance;
use MultiContactDcm::logger::Logger;
use MultiContactDcm::variables::by_name;

const H: f64 = 0.001;

fn instance(name: &str) -> Instance {
    let callbacks = Fmi2CallbackFunctions::with_logger(None);
    let log = Logger::new(callbacks, CString::new(name).unwrap(), false);
    Instance::new(
        log,
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")),
    )
}

fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("variable {name}"))
        .vr
}

fn start(inst: &mut Instance, record: Option<&str>, internal: bool) -> Status {
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let scenario = b"scenarios/wall_lean.yaml";
    assert_eq!(
        inst.set_string(&[vr("scenario")], &[Some(&scenario[..])]),
        Status::Ok
    );
    if let Some(path) = record {
        assert_eq!(
            inst.set_string(&[vr("recordPath")], &[Some(path.as_bytes())]),
            Status::Ok
        );
    }
    assert_eq!(
        inst.set_integer(&[vr("plant")], &[if internal { 1 } else { 2 }]),
        Status::Ok
    );
    inst.exit_initialization_mode()
}

fn run(inst: &mut Instance, steps: usize) -> (f64, Vec<f64>) {
    let mut com_x = vec![0.0; 1];
    assert_eq!(
        inst.get_real(&[vr("plant.com.x")], &mut com_x[..1]),
        Status::Ok
    );
    let begin = Instant::now();
    for k in 0..steps {
        assert_eq!(inst.do_step(k as f64 * H, H), Status::Ok);
        let mut x = [0.0];
        assert_eq!(inst.get_real(&[vr("plant.com.x")], &mut x), Status::Ok);
        com_x.push(x[0]);
    }
    (begin.elapsed().as_secs_f64() / steps as f64, com_x)
}

fn varint(b: &[u8], at: &mut usize) -> u64 {
    let mut v = 0;
    for shift in (0..64).step_by(7) {
        let byte = b[*at];
        *at += 1;
        v |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            break;
        }
    }
    v
}

/// The value bytes of field `n` of a protobuf message (the wire format: a key varint
/// `number << 3 | wire type`, then a varint, 8 bytes, a length-prefixed run, or 4 bytes).
fn pb_field(msg: &[u8], n: u64) -> Option<&[u8]> {
    let mut at = 0;
    while at < msg.len() {
        let key = varint(msg, &mut at);
        let start = at;
        let len = match key & 7 {
            0 => {
                varint(msg, &mut at);
                at - start
            }
            1 => 8,
            2 => varint(msg, &mut at) as usize,
            5 => 4,
            _ => return None,
        };
        let value = if key & 7 == 0 { start } else { at };
        if key >> 3 == n {
            return msg.get(value..value + len);
        }
        at = value + len;
    }
    None
}

#[test]
fn the_run_is_recorded_tick_by_tick() {
    let dir = std::env::temp_dir().join(format!("mcdcm-fmu-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let steps = 300;

    let mut plain = instance("plain");
    assert_eq!(start(&mut plain, None, true), Status::Ok);
    let (plain_cost, plain_x) = run(&mut plain, steps);

    let mut rec = instance("recording");
    assert_eq!(
        start(&mut rec, Some(path.to_str().unwrap()), true),
        Status::Ok
    );
    let (rec_cost, com_x) = run(&mut rec, steps);
    assert_eq!(com_x, plain_x, "recording changes nothing in the loop");
    assert_eq!(rec.terminate(), Status::Ok);
    eprintln!(
        "doStep: {:.1} µs without recording, {:.1} µs with (ratio {:.3})",
        plain_cost * 1e6,
        rec_cost * 1e6,
        rec_cost / plain_cost
    );

    let bytes = std::fs::read(&path).expect("the recording exists");
    let mut times = Vec::new();
    let mut values = Vec::new();
    for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let message = message.expect("a message");
        if message.channel.topic == "/com" {
            times.push(message.log_time);
            values.push(message.data.to_vec());
        }
    }
    assert_eq!(
        times.len(),
        steps + 1,
        "one /com message per tick 0..={steps}"
    );
    for (k, t) in times.iter().enumerate() {
        assert_eq!(*t, (k as f64 * H * 1e9).round() as u64);
    }
    // mcdcm.Com (protobuf): field 3 `com`, a Vector3 whose field 1 is `x`, a double.
    let expected = com_x[steps];
    let found = pb_field(&values[steps], 3)
        .and_then(|com| pb_field(com, 1))
        .map(|x| f64::from_le_bytes(x.try_into().expect("8 bytes")));
    assert_eq!(
        found,
        Some(expected),
        "the last /com message {:?}",
        values[steps]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn record_path_needs_the_internal_plant_and_a_writable_file() {
    let mut external = instance("external");
    assert_eq!(
        start(&mut external, Some("/tmp/never.mcap"), false),
        Status::Error
    );
    let mut bad = instance("bad");
    assert_eq!(
        start(&mut bad, Some("/no/such/dir/run.mcap"), true),
        Status::Error
    );
}
