// The design page's example: a smoother of your own plugged into the AML hierarchy. A
// smoother is a class template <Scalar, Index> with a `params` struct (validate()), a
// constructor from the level's matrix, `sweep` (one pass in place, returning Σ Δx_i²) and
// `name()`; the policies pick it by a member template. Here: successive over-relaxation.

#include <cstdio>

#include <sphaml/sphaml.hpp>

template <class Scalar, class Index>
struct sor {
    struct params {
        double omega = 1.1;
        void validate() const
        {
            if (!(omega > 0.0 && omega < 2.0))
                throw sphaml::invalid_parameter("sor: omega = " + sphaml::to_text(omega) + ", expected 0 < omega < 2");
        }
    };
    using matrix = sphaml::sparse::csr_matrix<Scalar, Index>;
    sor() = default;
    sor(const matrix&, params p) : prm(p) { prm.validate(); }
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        Scalar change = 0;
        for (Index i = 0; i < a.rows(); ++i) {
            Scalar r = b[i];
            for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) r -= a.values()[k] * x[a.col_idx()[k]];
            const Scalar dx = Scalar(prm.omega) * r / a.diagonal_value(i);
            x[i] += dx;
            change += dx * dx;
        }
        return change;
    }
    static const char* name() { return "sor"; }
    params prm{};
};

struct sor_policies : sphaml::aml::paper_policies { // θ, Ruge–Stüben, Eqs. 27–28 kept
    template <class Scalar, class Index>
    using smoother = sor<Scalar, Index>;
};

int main()
{
    using namespace sphaml;
    const auto particles = sph::make_uniform_lattice<double>(128);
    const scene::c1_polynomial<double> c1;
    const auto sys = sph::assemble_poisson(particles, c1, sph::brookshaw_laplacian<>{});
    aml::hierarchy<double, std::int32_t, sor_policies>::params prm;
    prm.smoother.omega = 1.2;
    const aml::hierarchy<double, std::int32_t, sor_policies> h(sys.matrix, prm);
    std::vector<double> psi(sys.rhs.size(), 0.0);
    const auto rep = solver::aml_solve(h, sys.rhs, psi); // V(2,2) cycles, the paper's stopping rule
    const double err = scene::measure_error(particles, sys, c1, psi).linf;
    std::printf("AML with SOR (omega 1.2): %s in %d cycles, factor %.3f, L-inf error %.2e\n",
                solver::to_string(rep.status), rep.iterations, rep.convergence_factor, err);
    return rep.converged() && err < 4e-4 ? 0 : 1; // Brookshaw at Np 128: 3.2e-4
}
