// Google Benchmarks of the discretization and the single-level kernels:
//   assembly      neighbour search + Brookshaw assembly, items = particles
//   gs_sweep      one serial Gauss-Seidel sweep
//   gss_sweep     one parallel Gauss-Seidel-Silva sweep (all threads)
//   spmv          one y = A x with the same matrix, the unit the sweeps are compared with
// at Np = 256 ... 2048, uniform (eta = 0) and disordered (eta = 0.499999, arg 1).

#include "bench_common.hpp"

namespace {

using namespace sphaml_bench;

void assembly(benchmark::State& state)
{
    const auto particles = particles_for(state.range(0), state.range(1) != 0);
    for (auto _ : state) {
        auto sys = sphaml::sph::assemble_poisson(particles, sphaml::scene::c1_polynomial<double>{},
                                                 sphaml::sph::brookshaw_laplacian<>{});
        benchmark::DoNotOptimize(sys.matrix.values().data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(particles.size()));
}

template <template <class, class> class Smoother>
void sweep(benchmark::State& state)
{
    const auto& sys = system_for(state.range(0), state.range(1) != 0);
    const Smoother<double, std::int32_t> smoother(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    for (auto _ : state) benchmark::DoNotOptimize(smoother.sweep(sys.matrix, sys.rhs, x));
    state.counters["nnz"] = static_cast<double>(sys.matrix.nonzeros());
}

} // namespace

BENCHMARK(assembly)->Apply(sizes);
BENCHMARK(sweep<sphaml::smoother::gauss_seidel>)->Name("gs_sweep")->Apply(sizes);
BENCHMARK(sweep<sphaml::smoother::gauss_seidel_silva>)->Name("gss_sweep")->Apply(sizes);
BENCHMARK(spmv)->Apply(sizes);

BENCHMARK_MAIN();
