//! Counting allocations, to prove that code allocates nothing.
//!
//! A `#[global_allocator]` serves a whole binary, so each test binary that counts installs one:
//!
//! ```
//! use nbm_testkit::alloc::{allocations_during, CountingAllocator};
//!
//! #[global_allocator]
//! static ALLOCATOR: CountingAllocator = CountingAllocator;
//!
//! fn main() {
//!     assert_eq!(allocations_during(|| drop(std::hint::black_box(Box::new(1.0)))), 1);
//!     assert_eq!(allocations_during(|| drop(std::hint::black_box([1.0; 4]))), 0);
//! }
//! ```
//!
//! The count is per thread: the test harness runs tests in parallel, and another test's
//! allocations must not show up in this one's count. Without the allocator installed, nothing is
//! counted and every count is zero, so a test should first check that a known allocation counts.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting the allocations of each thread.
pub struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; counting touches only a
// thread-local `Cell` that needs no allocation.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        System.alloc(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

/// Runs `f` and returns how many allocations the calling thread made meanwhile (through
/// [`CountingAllocator`] installed as the global allocator).
pub fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}
