#pragma once
/// \file
/// Dense vector kernels. Reductions sum fixed blocks and then the block sums in order,
/// so a dot product or norm is bit-identical at any thread count.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "../core/scalar.hpp"

namespace sphaml::sparse {

namespace detail {
inline constexpr std::int64_t reduction_block = 4096;

/// Σ_i term(i) for i in [0, n), thread-count independent.
template <class Scalar, class Term>
Scalar deterministic_sum(std::int64_t n, Term term)
{
    const std::int64_t blocks = (n + reduction_block - 1) / reduction_block;
    if (blocks <= 1) {
        Scalar s = Scalar(0);
        for (std::int64_t i = 0; i < n; ++i) s += term(i);
        return s;
    }
    std::vector<Scalar> partial(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < blocks; ++b) {
        const std::int64_t lo = b * reduction_block, hi = lo + reduction_block < n ? lo + reduction_block : n;
        Scalar s = Scalar(0);
        for (std::int64_t i = lo; i < hi; ++i) s += term(i);
        partial[static_cast<std::size_t>(b)] = s;
    }
    Scalar s = Scalar(0);
    for (const auto& p : partial) s += p;
    return s;
}
} // namespace detail

/// a · b, the same at any thread count (a and b of equal size).
template <class Scalar>
Scalar dot(const std::vector<Scalar>& a, const std::vector<Scalar>& b)
{
    return detail::deterministic_sum<Scalar>(static_cast<std::int64_t>(a.size()), [&](std::int64_t i) {
        return a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
    });
}

/// ‖a‖₂, the same at any thread count.
template <class Scalar>
Scalar norm2(const std::vector<Scalar>& a)
{
    return math::sqrt(dot(a, a));
}

/// ‖a − b‖₂
template <class Scalar>
Scalar distance2(const std::vector<Scalar>& a, const std::vector<Scalar>& b)
{
    return math::sqrt(detail::deterministic_sum<Scalar>(static_cast<std::int64_t>(a.size()), [&](std::int64_t i) {
        const Scalar d = a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)];
        return d * d;
    }));
}

/// True when every entry is finite.
template <class Scalar>
bool all_finite(const std::vector<Scalar>& a)
{
    const auto n = static_cast<std::int64_t>(a.size());
    std::int64_t bad = 0;
#pragma omp parallel for schedule(static) reduction(+ : bad)
    for (std::int64_t i = 0; i < n; ++i) bad += math::isfinite(a[static_cast<std::size_t>(i)]) ? 0 : 1;
    return bad == 0;
}

/// y ← a·x + y
template <class Scalar>
void axpy(Scalar a, const std::vector<Scalar>& x, std::vector<Scalar>& y)
{
    const auto n = static_cast<std::int64_t>(x.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] += a * x[static_cast<std::size_t>(i)];
}

} // namespace sphaml::sparse
