// SPDX-License-Identifier: MIT
#pragma once
/// A process-wide allocator setting for programs built on fling (the CLI calls it first thing, the Python
/// module on import).

namespace fling {

/// Keeps freed heap memory for reuse: glibc's malloc then serves allocations up to 256 MiB from the heap
/// and returns free memory to the kernel only above 1 GiB. The solvers free and allocate their dense
/// Hessians and sensitivities (MBs each) every iteration; with glibc's adaptive thresholds each one went
/// back to the kernel and was faulted in again (docs/benchmarks.md). Does nothing when GLIBC_TUNABLES sets
/// malloc options (the user's choice wins) or when the C library is not glibc.
void keep_freed_heap_for_reuse();

}  // namespace fling
