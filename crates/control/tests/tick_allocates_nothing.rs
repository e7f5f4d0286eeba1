//! The real-time contract of `BalanceController::tick` (Model/Data split): after construction
//! and `set_stance`, a tick (kinematics, Jacobians, DCM force, wrench QP, torques) allocates no
//! heap memory, in double support (feet supporting, hands free) and on one foot. Checked with a
//! counting global allocator on the ticking thread over states recorded from the plant.
//!
//! `GlobalAlloc` is an unsafe trait, so this test file (and only it) lifts the workspace's
//! `unsafe_code = "deny"`: the allocator forwards every call unchanged to `System`.
#![allow(unsafe_code)]

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use mcdcm_control::{BalanceGains, ComReference, RobotState};
use nalgebra::Vector3;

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
fn ticks_allocate_nothing() {
    let (_config, mut plant, mut controller) = common::setup(BalanceGains::default());
    let reference = ComReference::constant(Vector3::new(0.03, 0.0, 0.9));
    let mut states = Vec::new();
    for _ in 0..200 {
        let state = RobotState::from_plant(&plant);
        let tau = *controller.tick(&state, &reference);
        plant.step(&tau, 1e-3).expect("step");
        states.push(state);
    }
    let mut one_foot = controller.clone();
    one_foot
        .set_stance(&common::double_support_limits()[..1])
        .expect("stance");
    let mut checksum = 0.0;
    COUNTING.with(|c| c.set(true));
    for state in &states {
        checksum += controller.tick(state, &reference).iter().sum::<f64>();
        checksum += one_foot.tick(state, &reference).iter().sum::<f64>();
    }
    COUNTING.with(|c| c.set(false));
    assert!(checksum.is_finite());
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0, "ticks allocated");
    // The counter does count: one boxed value is one allocation.
    COUNTING.with(|c| c.set(true));
    let boxed = std::hint::black_box(Box::new(checksum));
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 1);
    drop(boxed);
}
