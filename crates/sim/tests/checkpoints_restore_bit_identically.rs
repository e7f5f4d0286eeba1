//! A checkpoint restored and run on gives the samples of the uninterrupted run bit for bit;
//! the store keeps at most its bound; and the size of one copy (bytes allocated by the clone)
//! stays under 2 MB (printed: `cargo test --release -p mcdcm-sim --test
//! checkpoints_restore_bit_identically -- --nocapture`).

#![allow(unsafe_code)] // a GlobalAlloc that counts bytes; every call is forwarded unchanged.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use mcdcm_sim::{Checkpoints, ClosedLoop, SimOptions};

/// Counts the bytes allocated (not freed) by all threads.
struct Bytes;

static ALLOCATED: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded to `System` unchanged.
unsafe impl GlobalAlloc for Bytes {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATED.fetch_add(layout.size(), Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATED.fetch_add(new_size.saturating_sub(layout.size()), Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Bytes = Bytes;

#[test]
fn restored_checkpoints_continue_the_run_bit_identically() {
    let plan = common::planned("step_over");
    let mut sim = ClosedLoop::new(plan, SimOptions::default()).expect("loop");
    let mut store = Checkpoints::new(100, 5);
    let mut reference = Vec::new();
    for _ in 0..1600 {
        reference.push(*sim.step().expect("tick"));
        store.offer(&sim);
        if sim.ticks() == 1234 {
            store.save(&sim);
        }
    }
    // At most 5 kept, those at the latest ticks: 1234 and the multiples of 100 after it.
    assert_eq!(
        store.ticks().collect::<Vec<_>>(),
        [1234, 1300, 1400, 1500, 1600]
    );
    for (want, from) in [(1250, 1234), (1399, 1300), (1455, 1400)] {
        let mut back = store.latest_up_to(want).expect("a checkpoint");
        assert_eq!(back.ticks(), from);
        while back.ticks() < 1600 {
            let k = back.ticks() as usize;
            assert_eq!(
                *back.step().expect("tick"),
                reference[k],
                "tick {k} from {from}"
            );
        }
    }
    assert!(store.latest_up_to(1233).is_none());
}

#[test]
#[allow(clippy::print_stdout)]
fn one_checkpoint_is_under_two_megabytes() {
    let plan = common::planned("step_over");
    let mut sim = ClosedLoop::new(plan, SimOptions::default()).expect("loop");
    for _ in 0..3000 {
        sim.step().expect("tick");
    }
    let before = ALLOCATED.load(Ordering::Relaxed);
    let start = std::time::Instant::now();
    let copy = sim.clone();
    let took = start.elapsed();
    let bytes = ALLOCATED.load(Ordering::Relaxed) - before;
    println!(
        "one checkpoint of step_over at 3 s: {bytes} bytes allocated, cloned in {:.1} µs",
        took.as_secs_f64() * 1e6
    );
    assert!(bytes > 10_000 && bytes < 2_000_000, "{bytes} bytes");
    drop(copy);
}
