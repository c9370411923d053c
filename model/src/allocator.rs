//! The allocator policy of a popup process: glibc's malloc keeps the memory
//! freed to it instead of handing it back to the kernel.
//!
//! By default glibc returns a freed block of more than ~128 KiB (mmap
//! threshold, raised as such blocks are freed) and the free top of a heap
//! above twice that (trim threshold) to the kernel, and the next allocation
//! of that size takes fresh pages, each a page fault and a page cleared.
//! Back to back on the space arm (N = 1000, one thread), glibc's defaults
//! faulted ~770 pages (3 MB) per preparation, 2.3 ms of kernel time a run
//! on this project's 2-core VM (5.3 ms a run against 2.7 ms with the
//! policy below, which faults none after the first; issue 16). Fixed
//! thresholds (which also stop the dynamic raising) keep freed memory in
//! the process for the next problem: its peak use does not grow, only the
//! pages it already had are kept.

/// Fixed mmap threshold: blocks below it come from the heap (glibc's
/// maximum on 64-bit, `HEAP_MAX_SIZE / 2`).
pub const MMAP_THRESHOLD: usize = 32 << 20;
/// Fixed trim threshold: the free top of a heap is returned to the kernel
/// only above it.
pub const TRIM_THRESHOLD: usize = 256 << 20;

/// Set [`MMAP_THRESHOLD`] and [`TRIM_THRESHOLD`] for this process (glibc
/// on Linux; elsewhere nothing is done). True where both were set.
///
/// For a program's `main` (the `popup` binary and the benches call it
/// first): it changes the whole process's allocator, so the library never
/// calls it on its own (the Python package leaves the interpreter's as it is).
pub fn retain_freed_memory() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: mallopt only sets two of malloc's parameters (under
        // malloc's own lock); any value in range is valid, and it returns
        // 0 for one out of range.
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD as libc::c_int) == 1
                && libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD as libc::c_int) == 1
        }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Minor page faults of the calling thread so far.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn thread_minor_faults() -> i64 {
        // SAFETY: getrusage writes one rusage into the zeroed struct.
        unsafe {
            let mut u: libc::rusage = std::mem::zeroed();
            assert_eq!(libc::getrusage(libc::RUSAGE_THREAD, &mut u), 0);
            u.ru_minflt
        }
    }

    #[test]
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn a_block_freed_and_taken_again_takes_no_fresh_pages() {
        assert!(retain_freed_memory());
        const LEN: usize = 8 << 20;
        let touch = || {
            let v = std::hint::black_box(vec![1u8; LEN]);
            v.iter().step_by(4096).map(|&b| b as usize).sum::<usize>()
        };
        assert_eq!(touch(), LEN / 4096);
        let before = thread_minor_faults();
        assert_eq!(touch(), LEN / 4096);
        let faults = thread_minor_faults() - before;
        // 2048 pages; glibc's defaults (the block mmapped, then unmapped)
        // fault every one of them again.
        assert!(faults < 256, "{faults} page faults for a block taken again");
    }
}
