//! `Trajectory::eval` performs zero heap allocations (real-time path), and `rebuild` of a plan
//! that fits the existing capacity performs zero allocations too; counted with a global
//! allocator wrapper on the test thread.

// A counting allocator needs `unsafe impl GlobalAlloc`; it only forwards to `System`.
#![allow(unsafe_code)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::{b_paper, plan_60s};
use mcdcm_dcm::Trajectory;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call is forwarded unchanged to the system allocator; the thread-local counter
// has a const initialiser and no destructor, so touching it never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

#[test]
fn eval_and_rebuild_in_capacity_do_not_allocate() {
    let plan = plan_60s();
    let mut traj = Trajectory::new(b_paper(), plan.x0, plan.xi_end, &plan.specs).unwrap();
    let shorter = &plan.specs[..7];
    let xi_short = shorter[6].vrp_end;

    let before = allocations();
    let mut acc = 0.0;
    for k in 0..100_000 {
        let t = -1.0 + k as f64 * 1e-3 * (traj.duration() + 5.0) / 100.0;
        acc += traj.eval(t).com_acc.x;
        acc += traj.segment(traj.segment_at(t)).eval(0.01).dcm.y;
    }
    let after_eval = allocations();
    traj.rebuild(plan.x0, plan.xi_end, &plan.specs).unwrap();
    traj.rebuild(plan.x0, xi_short, shorter).unwrap();
    traj.rebuild(plan.x0, plan.xi_end, &plan.specs).unwrap();
    let after_rebuild = allocations();

    assert!(acc.is_finite());
    assert_eq!(after_eval - before, 0, "eval allocated");
    assert_eq!(
        after_rebuild - after_eval,
        0,
        "rebuild within capacity allocated"
    );
}
