#pragma once
/// \file
/// Symmetric Gauss–Seidel: a forward then a backward sweep.

#include <cstdint>
#include <vector>

#include "../sparse/csr_matrix.hpp"
#include "gauss_seidel.hpp"

namespace sphaml::smoother {

/// One step = forward sweep + backward sweep. Its iteration operator is self-adjoint in the
/// A-inner product for symmetric A, so a cycle smoothed with it on both legs is a symmetric
/// preconditioner — what conjugate gradients needs. Serial and deterministic.
template <class Scalar = double, class Index = std::int32_t>
class symmetric_gauss_seidel {
public:
    /// Symmetric Gauss–Seidel has no parameters.
    struct params {
        /// Nothing to check.
        void validate() const {}
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    symmetric_gauss_seidel() = default;
    /// Set-up for A: that of the forward and backward gauss_seidel sweeps.
    symmetric_gauss_seidel(const matrix& a, params prm = {}) : gs_(a), prm_(prm) {}

    /// A forward then a backward sweep in place; returns the sum of both sweeps'
    /// Σ_i (x_i^new − x_i^old)².
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        return gs_.sweep(a, b, x) + gs_.sweep_backward(a, b, x);
    }

    /// The first step from x = 0: the forward half reads only the lower triangle.
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        gs_.sweep_from_zero(a, b, x);
        gs_.sweep_backward(a, b, x);
    }

    /// sweep(), then r = b − A x from the backward half's own update (half a pass over A).
    void sweep_and_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                            std::vector<Scalar>& r) const
    {
        gs_.sweep(a, b, x);
        gs_.sweep_backward_and_residual(a, b, x, r);
    }

    /// sweep_from_zero(), then r = b − A x likewise.
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                         std::vector<Scalar>& r) const
    {
        gs_.sweep_from_zero(a, b, x);
        gs_.sweep_backward_and_residual(a, b, x, r);
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "sgs".
    static const char* name() { return "sgs"; }

private:
    gauss_seidel<Scalar, Index> gs_;
    params prm_{};
};

} // namespace sphaml::smoother
