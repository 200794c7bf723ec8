//! A zstd bomb costs the receiver no more memory than the decoded bound: every allocation of
//! this test binary is counted (one test, so nothing else allocates meanwhile), and the peak
//! while decoding a bomb that expands to gigabytes stays near `MAX_DECODED_BYTES` (streamed)
//! or near nothing (refused from its header).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cluster::testing::zstd_bomb;
use cluster::wire::{decode, WireError, MAX_DECODED_BYTES};

struct Counting;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(by: usize) {
    let now = CURRENT.fetch_add(by, Ordering::SeqCst) + by;
    PEAK.fetch_max(now, Ordering::SeqCst);
}

// SAFETY: every call goes to the system allocator unchanged; only sizes are counted.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::SeqCst);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            CURRENT.fetch_sub(layout.size(), Ordering::SeqCst);
            grew(new_size);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The most `f` allocated beyond what was live before it.
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = CURRENT.load(Ordering::SeqCst);
    PEAK.store(base, Ordering::SeqCst);
    let value = f();
    (value, PEAK.load(Ordering::SeqCst).saturating_sub(base))
}

/// What zstd's own (C) allocations and the error may add.
const SLACK: usize = 1 << 20;

#[test]
fn a_zstd_bomb_costs_at_most_the_decoded_bound() {
    let declared = zstd_bomb(16 << 30, true);
    let (result, peak) = peak_of(|| decode::<serde_json::Value>(&declared));
    assert!(
        matches!(result, Err(WireError::DeclaresTooMuch { .. })),
        "{result:?}"
    );
    assert!(
        peak < SLACK,
        "a bomb refused from its header allocated {peak} bytes"
    );

    let streamed = zstd_bomb(4 << 30, false);
    let (result, peak) = peak_of(|| decode::<serde_json::Value>(&streamed));
    assert!(
        matches!(result, Err(WireError::ExpandsTooMuch { .. })),
        "{result:?}"
    );
    assert!(
        peak <= MAX_DECODED_BYTES + SLACK,
        "a streamed bomb allocated {peak} bytes, over the bound of {MAX_DECODED_BYTES}"
    );
}
