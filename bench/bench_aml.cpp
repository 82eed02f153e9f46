// Google Benchmarks of the AML phases at Np = 256 ... 2048, uniform and disordered:
//   aml_setup    strength, splitting, interpolation, Galerkin products, coarsest LU
//   aml_vcycle   one V(2,2) cycle with the serial Gauss-Seidel smoother (the paper's)
//   spmv         one y = A x with the finest matrix: the unit the others are quoted in
// Counter spmv_s: one SpMV with the same matrix timed in the same run; time / spmv_s gives
// the SpMV multiples.

#include <algorithm>

#include "bench_common.hpp"

namespace {

using namespace sphaml_bench;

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

} // namespace

BENCHMARK(aml_setup)->Apply(sizes);
BENCHMARK(aml_vcycle)->Apply(sizes);
BENCHMARK(spmv)->Apply(sizes);

BENCHMARK_MAIN();
