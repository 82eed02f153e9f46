// Google Benchmarks of the AML phases at Np = 256 ... 2048, uniform and disordered:
//   aml_setup    strength, splitting, interpolation, Galerkin products, coarsest LU
//   aml_vcycle   one V(2,2) cycle with the serial Gauss-Seidel smoother (the paper's)
//   spmv         one y = A x with the finest matrix: the unit the others are quoted in
// Counters: spmv_multiples = time / the SpMV time measured in the same run.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include <sphaml/sphaml.hpp>

namespace {

using system_t = sphaml::sph::linear_system<double, std::int32_t>;

const system_t& system_for(std::int64_t np, bool disordered)
{
    static std::map<std::pair<std::int64_t, bool>, std::unique_ptr<system_t>> cache;
    auto& s = cache[{np, disordered}];
    if (!s) {
        auto p = sphaml::sph::make_uniform_lattice<double>(np);
        if (disordered) sphaml::sph::apply_canonical_disorder(p, {0.499999, 1});
        s = std::make_unique<system_t>(sphaml::sph::assemble_poisson(p, sphaml::scene::c1_polynomial<double>{},
                                                                     sphaml::sph::brookshaw_laplacian<>{}));
    }
    return *s;
}

std::map<std::pair<std::int64_t, bool>, double>& spmv_seconds()
{
    static std::map<std::pair<std::int64_t, bool>, double> t;
    return t;
}

double spmv_time(std::int64_t np, bool disordered)
{
    auto& t = spmv_seconds()[{np, disordered}];
    if (t == 0.0) { // median of 9 timed products
        const auto& sys = system_for(np, disordered);
        std::vector<double> x(sys.rhs.size(), 1.0), y;
        std::vector<double> samples;
        for (int k = 0; k < 9; ++k) {
            sphaml::stopwatch c;
            sphaml::sparse::spmv(sys.matrix, x, y);
            samples.push_back(c.seconds());
        }
        std::sort(samples.begin(), samples.end());
        t = samples[4];
    }
    return t;
}

void aml_setup(benchmark::State& state)
{
    const bool dis = state.range(1) != 0;
    const auto& sys = system_for(state.range(0), dis);
    double ops = 0.0;
    for (auto _ : state) {
        const sphaml::aml::hierarchy<double> h(sys.matrix);
        ops = h.report().operator_complexity;
        benchmark::DoNotOptimize(&h);
    }
    state.counters["operator_complexity"] = ops;
    state.counters["spmv_s"] = spmv_time(state.range(0), dis);
}

void aml_vcycle(benchmark::State& state)
{
    const bool dis = state.range(1) != 0;
    const auto& sys = system_for(state.range(0), dis);
    const sphaml::aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    for (auto _ : state) h.cycle({}, sys.rhs, x);
    state.counters["spmv_s"] = spmv_time(state.range(0), dis);
}

void spmv(benchmark::State& state)
{
    const auto& sys = system_for(state.range(0), state.range(1) != 0);
    std::vector<double> x(sys.rhs.size(), 1.0), y;
    for (auto _ : state) {
        sphaml::sparse::spmv(sys.matrix, x, y);
        benchmark::DoNotOptimize(y.data());
    }
}

void sizes(benchmark::internal::Benchmark* b)
{
    for (std::int64_t np : {256, 512, 1024, 2048})
        for (std::int64_t d : {0, 1}) b->Args({np, d});
    b->ArgNames({"np", "disordered"})->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(aml_setup)->Apply(sizes);
BENCHMARK(aml_vcycle)->Apply(sizes);
BENCHMARK(spmv)->Apply(sizes);

BENCHMARK_MAIN();
