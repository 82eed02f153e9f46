#pragma once
/// \file
/// Exact solve of the coarsest level: a dense LU from Eigen — the only place the library
/// uses Eigen.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "../../core/error.hpp"
#include "../../core/scalar.hpp"
#include "../../sparse/csr_matrix.hpp"
#include "eigen_float128.hpp"

namespace sphaml::aml {

/// Dense LU with partial pivoting of the coarsest matrix, factored once at setup.
/// A (numerically) singular matrix — e.g. a scene without Dirichlet particles, whose
/// Laplacian has the constants in its null space — is reported at setup, not solved into
/// garbage: the reciprocal condition estimate must exceed n·ε.
template <class Scalar, class Index>
class dense_lu {
public:
    dense_lu() = default;

    /// \throws invalid_matrix when A is singular to working precision
    explicit dense_lu(const sparse::csr_matrix<Scalar, Index>& a)
    {
        const Eigen::Index n = a.rows();
        matrix_type m = matrix_type::Zero(n, n);
        for (Eigen::Index i = 0; i < n; ++i)
            for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) m(i, a.col_idx()[k]) = a.values()[k];
        lu_.compute(m);
        const Scalar rcond = n > 0 ? lu_.rcond() : Scalar(1);
        const Scalar limit = static_cast<Scalar>(n) * math::epsilon<Scalar>();
        if (!(rcond > limit))
            throw invalid_matrix("coarsest level (" + std::to_string(n) + " x " + std::to_string(n) +
                                 ") is singular: reciprocal condition " + to_text(rcond) + " <= " + to_text(limit) +
                                 " (a scene without Dirichlet boundary particles has no unique solution)");
        rcond_ = static_cast<double>(rcond);
    }

    /// x ← A⁻¹ b
    void solve(const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const Eigen::Index n = static_cast<Eigen::Index>(b.size());
        vector_type rhs(n);
        for (Eigen::Index i = 0; i < n; ++i) rhs[i] = b[static_cast<std::size_t>(i)];
        const vector_type sol = lu_.solve(rhs);
        x.resize(b.size());
        for (Eigen::Index i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = sol[i];
    }

    /// Eigen's estimate of the reciprocal condition number of A, as checked at setup.
    double rcond() const { return rcond_; }

private:
    using matrix_type = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
    using vector_type = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    Eigen::PartialPivLU<matrix_type> lu_;
    double rcond_ = 0.0;
};

} // namespace sphaml::aml
