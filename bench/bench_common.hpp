#pragma once
// What the Google Benchmarks share: the C1 Brookshaw system per (Np, disordered), built once,
// the SpMV benchmark every other time is compared with, and the size sweep.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include <sphaml/sphaml.hpp>

namespace sphaml_bench {

using system_t = sphaml::sph::linear_system<double, std::int32_t>;

inline sphaml::sph::particle_set<double> particles_for(std::int64_t np, bool disordered)
{
    auto p = sphaml::sph::make_uniform_lattice<double>(np);
    if (disordered) sphaml::sph::apply_canonical_disorder(p, {0.499999, 1});
    return p;
}

inline const system_t& system_for(std::int64_t np, bool disordered)
{
    static std::map<std::pair<std::int64_t, bool>, std::unique_ptr<system_t>> cache;
    auto& s = cache[{np, disordered}];
    if (!s)
        s = std::make_unique<system_t>(sphaml::sph::assemble_poisson(
            particles_for(np, disordered), sphaml::scene::c1_polynomial<double>{}, sphaml::sph::brookshaw_laplacian<>{}));
    return *s;
}

inline void spmv(benchmark::State& state)
{
    const auto& sys = system_for(state.range(0), state.range(1) != 0);
    std::vector<double> x(sys.rhs.size(), 1.0), y;
    for (auto _ : state) {
        sphaml::sparse::spmv(sys.matrix, x, y);
        benchmark::DoNotOptimize(y.data());
    }
    state.counters["nnz"] = static_cast<double>(sys.matrix.nonzeros());
}

/// Np = 256 … 2048, uniform (0) and η = 0.499999 (1).
inline void sizes(benchmark::internal::Benchmark* b)
{
    for (std::int64_t np : {256, 512, 1024, 2048})
        for (std::int64_t d : {0, 1}) b->Args({np, d});
    b->ArgNames({"np", "disordered"})->Unit(benchmark::kMillisecond);
}

} // namespace sphaml_bench
