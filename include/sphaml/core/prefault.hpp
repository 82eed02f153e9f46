#pragma once
/// \file
/// Resizing a large vector with its fresh pages faulted in by all threads at once.
///
/// Why: `std::vector<T>(n)` zero-fills on one thread, and on a virtual machine each first
/// touch of a 4 KiB page is a page fault of microseconds. At 16.8 M unknowns the matrix alone
/// is 5 GB, about 1.3 M pages: seconds of one-thread page faults before the parallel loop that
/// fills it, which faulting the pages in on every thread at once shortens (measured in
/// bench/reference/np4096/README.md).

#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace sphaml::detail {

/// Below this many bytes a plain resize is as fast.
inline constexpr std::size_t prefault_threshold = std::size_t(32) << 20;

/// Faults in the whole pages of [p, p + bytes) for writing, each thread a slice; a no-op
/// where the system has no MADV_POPULATE_WRITE (Linux < 5.14): the pages are then faulted
/// in by the first write as usual.
inline void prefault(void* p, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
    if (end <= begin) return;
    const std::int64_t pages = static_cast<std::int64_t>((end - begin) / page);
#pragma omp parallel
    {
        const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
        const std::int64_t lo = pages * t / nt, hi = pages * (t + 1) / nt;
        if (hi > lo)
            (void)madvise(reinterpret_cast<void*>(begin + static_cast<std::uintptr_t>(lo) * page),
                          static_cast<std::size_t>(hi - lo) * page, MADV_POPULATE_WRITE);
    }
#else
    (void)p;
    (void)bytes;
#endif
}

/// v.resize(n), with the pages of the new elements faulted in by all threads first when they
/// are many; existing elements are kept, as by resize.
template <class T>
void resize_prefaulted(std::vector<T>& v, std::size_t n)
{
    if (n <= v.size() || (n - v.size()) * sizeof(T) < prefault_threshold) {
        v.resize(n);
        return;
    }
    if (n > v.capacity()) {
        std::vector<T> fresh;
        fresh.reserve(n);
        prefault(fresh.data(), n * sizeof(T));
        fresh.assign(v.begin(), v.end());
        fresh.resize(n);
        v.swap(fresh);
        return;
    }
    prefault(v.data() + v.size(), (n - v.size()) * sizeof(T));
    v.resize(n);
}

/// A vector of n value-initialised elements (see resize_prefaulted).
template <class T>
std::vector<T> prefaulted_vector(std::size_t n)
{
    std::vector<T> v;
    resize_prefaulted(v, n);
    return v;
}

} // namespace sphaml::detail
