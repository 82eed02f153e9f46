#pragma once
/// \file
/// The paper's parallel Gauss–Seidel–Silva (Algorithm 2).

#include <omp.h>

#include <atomic>
#include <cstdint>
#include <vector>

#include "../sparse/csr_matrix.hpp"
#include "gauss_seidel.hpp"

namespace sphaml::smoother {

/// Parallel Gauss–Seidel–Silva (Algorithm 2): the rows are split among OpenMP threads and
/// every thread updates its rows in place, in order, with no barrier inside a sweep; a row
/// reads whatever value a neighbour's thread has written by then (Gauss–Seidel inside a
/// thread's block, a timing-dependent mix of Gauss–Seidel and Jacobi across blocks).
///
/// What it guarantees: on the M-matrices of the SPH Laplacian every such mix is a
/// convergent splitting (each read value is an older or newer iterate, an asynchronous
/// iteration in the sense of Chazan–Miranker, which converges when ρ(|D⁻¹(L+U)|) < 1, true
/// for diagonally dominant M-matrices). What it does not: the iterates, the iteration count
/// and the last digits of the solution depend on the thread count and on timing, so
/// results are compared with a direct solve, never bit for bit.
///
/// Every write and every read of another thread's block goes through relaxed
/// std::atomic_ref (plain loads and stores on x86-64, but defined behaviour in C++: no data
/// race); a thread reads its own block plainly. Scalars without lock-free atomics
/// (e.g. __float128) fall back to the serial sweep.
template <class Scalar = double, class Index = std::int32_t>
class gauss_seidel_silva {
public:
    /// G-S-S has no parameters.
    struct params {
        /// Nothing to check.
        void validate() const {}
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    gauss_seidel_silva() = default;
    /// Nothing to set up: A is not read.
    gauss_seidel_silva(const matrix& a, params prm = {}) : prm_(prm) { (void)a; }

    /// Whether sweeps can run in parallel: Scalar has lock-free atomics.
    static constexpr bool parallel = std::atomic_ref<Scalar>::is_always_lock_free;

    /// One sweep in place, in parallel when `parallel` holds and more than one thread runs, else
    /// serial Gauss–Seidel; returns Σ_i (x_i^new − x_i^old)².
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        if constexpr (!parallel) {
            return gauss_seidel<Scalar, Index>(a).sweep(a, b, x);
        } else {
            // One thread cannot race: G-S-S is then exactly Gauss-Seidel, at its speed (S_1 = 1).
            if (omp_get_max_threads() == 1) return gauss_seidel<Scalar, Index>(a).sweep(a, b, x);
            const auto& rp = a.row_ptr();
            const auto& ci = a.col_idx();
            const auto& v = a.values();
            const auto& d = a.diagonal();
            const std::int64_t n = a.rows();
            Scalar* xp = x.data();
            Scalar change = Scalar(0);
#pragma omp parallel reduction(+ : change)
            {
                // Each thread owns a contiguous block of rows (Algorithm 2's static split). Only
                // the owner writes x inside its block, so it reads its own block plainly and
                // every other entry, which another thread may be writing, atomically.
                const std::int64_t threads = omp_get_num_threads(), t = omp_get_thread_num();
                const std::int64_t lo = n * t / threads, hi = n * (t + 1) / threads;
                for (std::int64_t i = lo; i < hi; ++i) {
                    Scalar s = b[i];
                    for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                        const std::int64_t c = ci[k];
                        const Scalar xc = (c >= lo && c < hi)
                                              ? xp[c]
                                              : std::atomic_ref<Scalar>(xp[c]).load(std::memory_order_relaxed);
                        s -= v[k] * xc;
                    }
                    const Scalar old = xp[i];
                    const Scalar xi = old + s / v[d[i]];
                    change += (xi - old) * (xi - old);
                    std::atomic_ref<Scalar>(xp[i]).store(xi, std::memory_order_relaxed);
                }
            }
            return change;
        }
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "gss".
    static const char* name() { return "gss"; }

private:
    params prm_{};
};

} // namespace sphaml::smoother
