//! The real-time contract of `ActiveSetSolver` (Model/Data split: the solver owns its scratch):
//! once constructed, a solve allocates no heap memory, cold or warm, for K = 1..4 contacts and
//! across stance changes. Checked with a counting global allocator on the solving thread.

mod common_active_set;

use common_active_set::random_set;
use mcdcm_wrench::{ActiveSetSolver, WrenchSolver};

#[global_allocator]
static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;

#[test]
fn solves_allocate_nothing() {
    let set = random_set(0xA110C, 200, 10);
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let mut warm = ActiveSetSolver::new();
    let mut checksum = 0.0;
    let before = mcdcm_testkit::allocations();
    for scenario in &set {
        for i in 0..scenario.len() {
            let problem = scenario.problem(i);
            checksum += cold.solve(&problem).objective + warm.solve(&problem).objective;
        }
    }
    let during = mcdcm_testkit::allocations() - before;
    assert!(checksum.is_finite());
    assert_eq!(during, 0, "solves allocated");
    // The counter does count: one boxed value is one allocation.
    let before = mcdcm_testkit::allocations();
    let boxed = std::hint::black_box(Box::new(checksum));
    assert_eq!(mcdcm_testkit::allocations() - before, 1);
    drop(boxed);
}
