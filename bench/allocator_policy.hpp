#pragma once
// How the benchmark executables ask glibc to treat freed memory.
//
// Why: glibc serves every block above 32 MB with its own mmap and unmaps it on free, so each
// temporary of a large setup (strength graph, interpolation buffers, Galerkin accumulators,
// work vectors) is faulted in page by page again the next time. On this project's VM a first
// touch costs 2-9 µs a page; at 4097² particles the default run took 4.9 M minor faults and
// 44 s of system time (measured 2026-12-17). "keep" (the default) makes malloc take large
// blocks from the heap and never give freed memory back, so it is reused without faults; the
// peak resident memory is what the run needed at its largest, as before. "default" leaves
// glibc as it is. A code that links sphaml can do the same with these two mallopt calls.

#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace sphaml_tools {

/// The mode in force ("keep" or "default"), for the JSON output.
inline std::string& malloc_mode()
{
    static std::string mode = "default";
    return mode;
}

/// Applies `mode`, "keep" or "default"; malloc_mode() says what is in force.
inline void apply_malloc_mode(const std::string& mode)
{
    malloc_mode() = mode;
    if (mode != "keep") return;
#if defined(__GLIBC__)
    const bool ok = mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, -1) == 1 /* -1: never trim */ &&
                    mallopt(M_TOP_PAD, 64 << 20) == 1;
    if (!ok) malloc_mode() = "default (mallopt refused)";
#else
    malloc_mode() = "default (not glibc)";
#endif
}

} // namespace sphaml_tools
