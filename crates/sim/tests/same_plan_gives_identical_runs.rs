//! Determinism: the same plan and options give the same samples, bit for bit, whether run
//! through `run` or tick by tick through `ClosedLoop`.

mod common;

use mcdcm_sim::{ClosedLoop, RunOutput, SimOptions, run};

#[test]
fn two_runs_are_bit_identical() {
    let options = SimOptions {
        settle_time: 0.0,
        ..SimOptions::default()
    };
    let plan = common::planned("wall_lean");
    let a = run(
        plan.clone(),
        options.clone(),
        RunOutput {
            dir: None,
            keep_samples: true,
        },
        &mut |_, _| {},
    )
    .expect("run a");
    let mut sim = ClosedLoop::new(plan, options).expect("loop");
    let mut n = 0;
    while !sim.finished() {
        let s = *sim.step().expect("tick");
        assert_eq!(s, a.samples[n], "tick {n} differs");
        n += 1;
    }
    assert_eq!(n, a.samples.len());
    assert_eq!(n, 7000);
}
