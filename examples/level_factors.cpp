// Where a V-cycle loses its factor: for every level of an AML hierarchy, the two-grid factor
// (that level, exact solve of the next) against the V-cycle factor from that level down.
// Each factor is the energy-norm reduction of the 15th V(2,2) cycle on A e = 0 from a random
// start. Usage: example-level-factors [Np = 256] [eta = 0] [two-grid row limit = 20000]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <sphaml/sphaml.hpp>

using namespace sphaml;
using matrix = sparse::csr_matrix<double, std::int32_t>;

namespace {

double energy_factor(const aml::hierarchy<double>& h, const matrix& a)
{
    const std::size_t n = static_cast<std::size_t>(a.rows());
    std::vector<double> zero(n, 0.0), e(n), ae(n);
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& v : e) v = u(gen);
    double factor = 0.0;
    for (int k = 0; k <= 15; ++k) {
        sparse::spmv(a, e, ae);
        const double energy = std::sqrt(sparse::dot(e, ae));
        factor = energy; // the norm after the previous cycle, which started from norm 1
        for (auto& v : e) v /= energy;
        if (k < 15) h.cycle(aml::cycle_params{}, zero, e);
    }
    return factor;
}

} // namespace

int main(int argc, char** argv)
{
    const std::int64_t np = argc > 1 ? std::atoll(argv[1]) : 256;
    const double eta = argc > 2 ? std::atof(argv[2]) : 0.0;
    const std::int64_t two_grid_limit = argc > 3 ? std::atoll(argv[3]) : 20000;
    if (np < 4 || !(eta >= 0.0 && eta < 0.5) || two_grid_limit < 1) {
        std::fprintf(stderr, "usage: example-level-factors [Np >= 4] [0 <= eta < 0.5] [two-grid row limit >= 1]\n");
        return 2;
    }
    auto particles = sph::make_uniform_lattice<double>(np);
    if (eta > 0.0) sph::apply_canonical_disorder(particles, {eta, 1});
    const auto sys = sph::assemble_poisson(particles, scene::c1_polynomial<double>{}, sph::brookshaw_laplacian<>{});
    const aml::hierarchy<double> h(sys.matrix);
    std::printf("C1, Np = %lld, eta = %g: %zu levels; V(2,2), GS, theta 0.25, eps 0.35\n",
                static_cast<long long>(np), eta, h.levels());
    std::printf("level      rows  two-grid  V from here (levels)\n");
    for (std::size_t l = 0; l + 1 < h.levels(); ++l) {
        const matrix& a = h.level_matrix(l);
        aml::hierarchy<double>::params two_levels;
        two_levels.max_levels = 2;
        two_levels.dense_limit = two_grid_limit;
        double two_grid = -1.0;
        if (a.rows() <= two_grid_limit) two_grid = energy_factor(aml::hierarchy<double>(a, two_levels), a);
        const aml::hierarchy<double> below(a);
        const double v = energy_factor(below, a);
        if (two_grid < 0.0) std::printf("%5zu %9lld  (skipped)  %.4f (%zu)\n", l, static_cast<long long>(a.rows()), v, below.levels());
        else std::printf("%5zu %9lld  %8.4f  %.4f (%zu)\n", l, static_cast<long long>(a.rows()), two_grid, v, below.levels());
    }
    return 0;
}
