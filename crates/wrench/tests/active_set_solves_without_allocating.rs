//! The real-time contract of `ActiveSetSolver` (Model/Data split: the solver owns its scratch):
//! once constructed, a solve allocates no heap memory, cold or warm, for K = 1..4 contacts and
//! across stance changes. Checked with a counting global allocator on the solving thread.
//!
//! `GlobalAlloc` is an unsafe trait, so this test file (and only it) lifts the workspace's
//! `unsafe_code = "deny"`: the allocator forwards every call unchanged to `System`.
#![allow(unsafe_code)]

mod common_active_set;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use common_active_set::random_set;
use mcdcm_wrench::{ActiveSetSolver, WrenchSolver};

/// Counts allocations made while the current thread has counting switched on.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solves_allocate_nothing() {
    let set = random_set(0xA110C, 200, 10);
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let mut warm = ActiveSetSolver::new();
    let mut checksum = 0.0;
    COUNTING.with(|c| c.set(true));
    for scenario in &set {
        for i in 0..scenario.len() {
            let problem = scenario.problem(i);
            checksum += cold.solve(&problem).objective + warm.solve(&problem).objective;
        }
    }
    COUNTING.with(|c| c.set(false));
    assert!(checksum.is_finite());
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0, "solves allocated");
    // The counter does count: one boxed value is one allocation.
    COUNTING.with(|c| c.set(true));
    let boxed = std::hint::black_box(Box::new(checksum));
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 1);
    drop(boxed);
}
