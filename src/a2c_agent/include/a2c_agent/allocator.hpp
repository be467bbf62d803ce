#pragma once
// glibc's allocator set for LibTorch's big, short-lived tensors. Call it first thing in
// main(), before any thread starts; every process that runs the network (a2c_agent,
// follow_deploy, the benchmarks) calls it.

namespace follow::a2c {

/// Keeps freed tensor memory in the process for the next use, instead of handing it back
/// to the OS and faulting it in again, page by page, on every use:
/// - the mmap and trim thresholds raised to 1 GiB, so big blocks come from the heap and
///   stay there;
/// - one arena for every thread. Without it a thread other than the main one (the update
///   worker, OpenMP's threads) allocates from an arena of its own, whose heaps glibc caps
///   at 64 MiB: a tensor larger than that (a rollout's first activations are 84 MB) is
///   mapped afresh and unmapped again on every update, whatever the thresholds. Measured:
///   the update ran 3x slower on its own thread than on the main one (docs/benchmarks.md).
/// Returns false (and changes what it could) where glibc refused a setting.
bool keep_freed_memory();

}  // namespace follow::a2c
