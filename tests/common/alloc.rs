//! A counting global allocator for the no-allocation checks of the step thread (the
//! step-thread rule: no allocation after start-up, measured). A `#[global_allocator]` is set
//! per test binary, so each test file that measures declares it in its crate root:
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: common::alloc::Counting = common::alloc::Counting;
//! ```
//!
//! Counting is per thread and only while armed by [`allocations`]: the harness's threads and the
//! other tests of the same binary (run in parallel) do not count. `alloc`, `alloc_zeroed` and
//! `realloc` count; `dealloc` does not.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

pub struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    // try_with: an allocation during thread-local teardown must not panic in the allocator.
    if ARMED.try_with(Cell::get).unwrap_or(false) {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Disarms the counter when `allocations` returns or `f` panics.
struct Armed;

impl Drop for Armed {
    fn drop(&mut self) {
        ARMED.with(|a| a.set(false));
    }
}

/// Allocations made by `f` on this thread. Then one probe allocation is made while still
/// armed: if it is not seen, [`Counting`] is not this binary's global allocator and a zero
/// would mean nothing, so this panics.
pub fn allocations(f: impl FnOnce()) -> usize {
    assert!(!ARMED.with(Cell::get), "allocations() does not nest");
    COUNT.with(|c| c.set(0));
    let guard = Armed;
    ARMED.with(|a| a.set(true));
    f();
    let n = COUNT.with(Cell::get);
    drop(std::hint::black_box(Box::new(std::hint::black_box(1u64))));
    let probe = COUNT.with(Cell::get) - n;
    drop(guard);
    assert_eq!(
        probe, 1,
        "the probe allocation was not counted: declare `#[global_allocator] static GLOBAL: \
         common::alloc::Counting = common::alloc::Counting;` in the test file"
    );
    n
}
