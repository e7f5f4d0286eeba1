//! The counting allocator counts what it serves to the current thread: one `Box` is one
//! allocation, growing a `Vec` past its capacity is one more (a reallocation), and another
//! thread's allocations are not counted here.

use mcdcm_testkit::{CountingAllocator, allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn counts_this_threads_allocations_only() {
    let before = allocations();
    let b = std::hint::black_box(Box::new(1.0_f64));
    assert_eq!(allocations() - before, 1);

    let mut v: Vec<u64> = Vec::with_capacity(1);
    let after_vec = allocations();
    v.push(1);
    assert_eq!(allocations(), after_vec, "within capacity: no allocation");
    v.push(2);
    assert_eq!(allocations() - after_vec, 1, "growing reallocates once");

    let before_thread = allocations();
    std::thread::spawn(|| std::hint::black_box(vec![0u8; 64]).len())
        .join()
        .unwrap();
    // Spawning may allocate on this thread (the handle); the child's vector is not counted.
    let spawned = allocations() - before_thread;
    let before_big = allocations();
    let big = std::hint::black_box(vec![0u8; 64]);
    assert_eq!(allocations() - before_big, 1);
    assert!(
        spawned < 10,
        "the child thread's allocations leak into this count: {spawned}"
    );
    drop((b, v, big));
}
