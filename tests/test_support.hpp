#pragma once
// Test-only helpers: Eigen direct solves as the independent oracle, and scene set-up.

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <sphaml/sphaml.hpp>

namespace test_support {

template <class Scalar, class Index>
Eigen::SparseMatrix<double> to_eigen(const sphaml::sparse::csr_matrix<Scalar, Index>& a)
{
    std::vector<Eigen::Triplet<double>> t;
    for (Index i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k)
            t.emplace_back(i, a.col_idx()[k], static_cast<double>(a.values()[k]));
    Eigen::SparseMatrix<double> m(a.rows(), a.cols());
    m.setFromTriplets(t.begin(), t.end());
    return m;
}

/// x = A⁻¹ b by sparse LU (works for symmetric and non-symmetric A).
template <class Scalar, class Index>
std::vector<double> direct_solve(const sphaml::sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b)
{
    const Eigen::SparseMatrix<double> m = to_eigen(a);
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(m);
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(b.size()));
    for (std::size_t i = 0; i < b.size(); ++i) rhs[static_cast<Eigen::Index>(i)] = static_cast<double>(b[i]);
    const Eigen::VectorXd x = lu.solve(rhs);
    return std::vector<double>(x.data(), x.data() + x.size());
}

/// Stand-alone AML cycles until ‖b − Ax‖/‖b‖ < tol (the solver tests' common set-up).
template <class Hierarchy, class Scalar>
sphaml::solver::solve_report aml_solve_to_residual(const Hierarchy& h, const std::vector<Scalar>& b,
                                                   std::vector<Scalar>& x, double tol)
{
    sphaml::solver::aml_solve_params sp;
    sp.stopping.criterion = sphaml::solver::stopping_criterion::relative_residual;
    sp.stopping.tolerance = tol;
    return sphaml::solver::aml_solve(h, b, x, sp);
}

inline double relative_difference(const std::vector<double>& x, const std::vector<double>& ref)
{
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        num += (x[i] - ref[i]) * (x[i] - ref[i]);
        den += ref[i] * ref[i];
    }
    return std::sqrt(num / den);
}

inline sphaml::sph::particle_set<double> particles(std::int64_t np, double eta, std::uint64_t seed = 1)
{
    auto p = sphaml::sph::make_uniform_lattice<double>(np);
    sphaml::sph::apply_canonical_disorder(p, {eta, seed});
    return p;
}

template <class Scene>
sphaml::sph::linear_system<double, std::int32_t> brookshaw_system(std::int64_t np, double eta, const Scene& scene,
                                                                   double kappa = 1.0)
{
    return sphaml::sph::assemble_poisson(particles(np, eta), scene,
                                         sphaml::sph::brookshaw_laplacian<>({kappa, 0.0}));
}

/// A with each diagonal set to minus its row's off-diagonal sum: the rows of a layout whose
/// Dirichlet couplings were dropped, singular with the constants in its null space (the
/// assembly itself refuses such a layout).
template <class Scalar, class Index>
sphaml::sparse::csr_matrix<Scalar, Index> without_dirichlet_couplings(const sphaml::sparse::csr_matrix<Scalar, Index>& a)
{
    auto values = a.values();
    for (Index i = 0; i < a.rows(); ++i) {
        Scalar off = Scalar(0);
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k)
            if (a.col_idx()[k] != i) off += values[k];
        values[a.diagonal()[i]] = -off;
    }
    return sphaml::sparse::csr_matrix<Scalar, Index>(a.rows(), a.cols(), a.row_ptr(), a.col_idx(), std::move(values));
}

/// ∂_a(k ∂_a Ψ) summed over a, by central differences of the flux at half steps (k = 1 for a
/// scene without a conductivity).
template <class Scene, std::size_t Dim>
double divergence_of_flux(const Scene& s, std::array<double, Dim> x, double h)
{
    auto k_at = [&s](const std::array<double, Dim>& p) {
        if constexpr (sphaml::scene::has_conductivity_member<Scene, double, Dim>)
            return sphaml::scene::uses_conductivity<double, Dim>(s) ? sphaml::scene::conductivity_at(s, p) : 1.0;
        else return 1.0;
    };
    double sum = 0.0;
    for (std::size_t a = 0; a < Dim; ++a) {
        auto at = [&](double shift) {
            auto p = x;
            p[a] += shift;
            return p;
        };
        const double psi0 = sphaml::scene::exact_at(s, x), plus = sphaml::scene::exact_at(s, at(h)),
                     minus = sphaml::scene::exact_at(s, at(-h));
        sum += (k_at(at(h / 2)) * (plus - psi0) - k_at(at(-h / 2)) * (psi0 - minus)) / (h * h);
    }
    return sum;
}

/// max_i |(b − A Ψ)_i| / max_i A_ii for the scene's exact Ψ at the unknowns: zero for a row
/// that is exact for Ψ.
template <class Particles, class Scene>
double scaled_residual(const Particles& p, const sphaml::sph::linear_system<double, std::int32_t>& sys, const Scene& s)
{
    std::vector<double> exact(sys.unknowns()), r;
    for (std::size_t k = 0; k < exact.size(); ++k) exact[k] = sphaml::scene::exact_at(s, p.point(sys.particle_of_unknown[k]));
    sphaml::sparse::residual(sys.matrix, sys.rhs, exact, r);
    double worst = 0.0, scale = 0.0;
    for (double v : r) worst = std::max(worst, std::abs(v));
    for (std::int32_t i = 0; i < sys.matrix.rows(); ++i) scale = std::max(scale, sys.matrix.diagonal_value(i));
    return worst / scale;
}

/// Restores the OpenMP thread count when a test section ends.
struct thread_count_guard {
    int saved = omp_get_max_threads();
    ~thread_count_guard() { omp_set_num_threads(saved); }
};

/// C1 on Np = 64, η = 0.499999 (3969 unknowns: above the sizes where the parallel smoothers
/// stay on one thread), built once per test program.
inline const sphaml::sph::linear_system<double, std::int32_t>& disordered_system()
{
    static const auto sys = brookshaw_system(64, 0.499999, sphaml::scene::c1_polynomial<double>{});
    return sys;
}

} // namespace test_support
