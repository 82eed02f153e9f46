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
    struct params {
        void validate() const {}
    };
    using matrix = sparse::csr_matrix<Scalar, Index>;

    symmetric_gauss_seidel() = default;
    symmetric_gauss_seidel(const matrix& a, params prm = {}) : gs_(a), prm_(prm) {}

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

    const params& parameters() const { return prm_; }
    static const char* name() { return "sgs"; }

private:
    gauss_seidel<Scalar, Index> gs_;
    params prm_{};
};

} // namespace sphaml::smoother
