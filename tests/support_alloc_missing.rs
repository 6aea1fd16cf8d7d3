//! `common::alloc::allocations` in a test binary that did not install the counting allocator:
//! its probe allocation goes uncounted, so it panics instead of reporting a zero that would pass
//! every no-allocation check.

mod common;

#[test]
#[should_panic(expected = "the probe allocation was not counted")]
fn allocations_without_the_counting_allocator_fail() {
    common::alloc::allocations(|| ());
}
