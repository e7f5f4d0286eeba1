//! Test helpers shared by the workspace's crates.
//!
//! [`CountingAllocator`] is a global allocator for test binaries that forwards every call to the
//! system allocator and counts, per thread, the allocations and reallocations it serves. Tests of
//! the real-time paths (DCM evaluation, the wrench QP, the controller tick, the FMU's doStep) read
//! [`allocations`] before and after the code under test:
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: mcdcm_testkit::CountingAllocator = mcdcm_testkit::CountingAllocator;
//!
//! let before = mcdcm_testkit::allocations();
//! tick();
//! assert_eq!(mcdcm_testkit::allocations() - before, 0);
//! ```
#![allow(unsafe_code)] // GlobalAlloc is an unsafe trait; every call is forwarded unchanged.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // During thread teardown the counter may be gone; such allocations are not counted.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// A global allocator that counts the allocations of each thread; see the crate docs.
#[derive(Debug, Clone, Copy, Default)]
pub struct CountingAllocator;

// SAFETY: every method forwards to `System` with the caller's arguments unchanged.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract for `alloc` is passed on unchanged.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this allocator with this `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as for `dealloc`, with the caller's `new_size`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations and reallocations served to the current thread so far (when
/// [`CountingAllocator`] is the global allocator; 0 otherwise).
pub fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// Scenario YAML text with every stance's `vrp: [...]` removed (stances written one per line as
/// `- {contacts: [...], vrp: [...]}`), so a test can let the planner place the VRPs of a shipped
/// scenario without shipping a copy of it.
pub fn strip_vrps(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        match line.find("vrp:") {
            Some(k) if line.trim_start().starts_with("- {contacts") => {
                let i = line[..k].rfind(',').expect("a comma before vrp");
                let j = k + line[k..].find(']').expect("the vrp's ]") + 1;
                out.push_str(&line[..i]);
                out.push_str(&line[j..]);
            }
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    out
}

/// A URDF of a 10 kg trunk with four limbs `foot_r`, `foot_l`, `hand_r`, `hand_l`, each two
/// revolute joints `<limb>_1` (about y) and `<limb>_2` (about `second_axis`, e.g. `"0 1 0"`) with
/// 1 kg links, and, if `tips`, a massless `<limb>_tip` link fixed 0.3 m below the second: a
/// small robot for the URDF tests of `mcdcm-urdf` and `mcdcm robot`.
pub fn four_limb_urdf(second_axis: &str, tips: bool) -> String {
    let mut s = String::from(
        r#"<robot name="four"><link name="trunk"><inertial><mass value="10"/><inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.2"/></inertial></link>"#,
    );
    for (limb, y, z) in [
        ("foot_r", -0.1, -0.2),
        ("foot_l", 0.1, -0.2),
        ("hand_r", -0.2, 0.3),
        ("hand_l", 0.2, 0.3),
    ] {
        let mut parent = "trunk".to_string();
        for k in 1..=2 {
            let link = format!("{limb}_{k}");
            let axis = if k == 1 { "0 1 0" } else { second_axis };
            s += &format!(
                r#"<link name="{link}"><inertial><origin xyz="0 0 -0.15"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002"/></inertial></link>
<joint name="{link}" type="revolute"><parent link="{parent}"/><child link="{link}"/><origin xyz="0 {y} {z}"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="100" velocity="5"/></joint>"#
            );
            parent = link;
        }
        if tips {
            s += &format!(
                r#"<link name="{limb}_tip"/><joint name="{limb}_tip" type="fixed"><parent link="{parent}"/><child link="{limb}_tip"/><origin xyz="0 0 -0.3"/></joint>"#
            );
        }
    }
    s + "</robot>"
}

/// A random floating-base pose from `rng`: the origin within ±1 m in x and y and 0.5-1.5 m
/// high, roll and pitch within ±0.5 rad, yaw within ±3 rad (the URDF-tree tests' states).
pub fn random_base_pose(rng: &mut mcdcm_robot::rng::SplitMix64) -> nalgebra::Isometry3<f64> {
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(0.5, 1.5),
        ),
        nalgebra::UnitQuaternion::from_euler_angles(
            rng.range(-0.5, 0.5),
            rng.range(-0.5, 0.5),
            rng.range(-3.0, 3.0),
        ),
    )
}
