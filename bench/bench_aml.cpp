// Google Benchmarks of the AML phases at Np = 256 ... 2048, uniform and disordered:
//   aml_setup    strength, splitting, interpolation, Galerkin products, coarsest LU
//   aml_vcycle   one V(2,2) cycle with the serial Gauss-Seidel smoother (the paper's)
//   spmv         one y = A x with the finest matrix: the unit the others are quoted in
//   smoother_cycle/<smoother>  one V(2,2) cycle with each smoother at 1 and 2 threads, Np = 512,
//                1024; counters: cycles to 1e-8 and convergence factor (from a solve run first)
//   split_setup/<split>  setup with RS, PMIS, HMIS (extended+i interpolation for PMIS/HMIS) at
//                1 and 2 threads; counters: operator complexity, cycles to 1e-8, factor
// Counter spmv_s: one SpMV with the same matrix timed in the same run; time / spmv_s gives
// the SpMV multiples.

#include <omp.h>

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

/// Cycles and convergence factor of a stand-alone V(2,2) solve to relative residual 1e-8.
template <class Hierarchy>
void solve_counters(benchmark::State& state, const Hierarchy& h, const system_t& sys)
{
    std::vector<double> x(sys.rhs.size(), 0.0);
    sphaml::solver::aml_solve_params sp;
    sp.stopping.criterion = sphaml::solver::stopping_criterion::relative_residual;
    sp.stopping.tolerance = 1e-8;
    const auto rep = sphaml::solver::aml_solve(h, sys.rhs, x, sp);
    state.counters["cycles"] = rep.iterations;
    state.counters["factor"] = rep.convergence_factor;
    if (!rep.converged()) state.SkipWithError(("not converged: " + rep.message).c_str());
}

template <template <class, class> class Smoother>
void smoother_cycle(benchmark::State& state)
{
    const bool dis = state.range(1) != 0;
    const auto& sys = system_for(state.range(0), dis);
    const int saved = omp_get_max_threads();
    omp_set_num_threads(static_cast<int>(state.range(2)));
    using policies = sphaml::aml::with_smoother<Smoother>;
    const sphaml::aml::hierarchy<double, std::int32_t, policies> h(sys.matrix);
    solve_counters(state, h, sys);
    std::vector<double> x(sys.rhs.size(), 0.0);
    for (auto _ : state) h.cycle({}, sys.rhs, x);
    state.counters["spmv_s"] = spmv_time(state.range(0), dis);
    omp_set_num_threads(saved);
}

template <class Split, class Interpolation>
struct split_policies : sphaml::aml::paper_policies {
    using split = Split;
    using interpolation = Interpolation;
};

template <class Split, class Interpolation>
void split_setup(benchmark::State& state)
{
    const bool dis = state.range(1) != 0;
    const auto& sys = system_for(state.range(0), dis);
    const int saved = omp_get_max_threads();
    omp_set_num_threads(static_cast<int>(state.range(2)));
    using hierarchy_t = sphaml::aml::hierarchy<double, std::int32_t, split_policies<Split, Interpolation>>;
    double ops = 0.0;
    for (auto _ : state) {
        const hierarchy_t h(sys.matrix);
        ops = h.report().operator_complexity;
        benchmark::DoNotOptimize(&h);
    }
    const hierarchy_t h(sys.matrix);
    solve_counters(state, h, sys);
    state.counters["operator_complexity"] = ops;
    state.counters["spmv_s"] = spmv_time(state.range(0), dis);
    omp_set_num_threads(saved);
}

/// Np = 512, 1024, uniform and disordered, 1 and 2 threads.
void threaded_sizes(benchmark::internal::Benchmark* b)
{
    for (std::int64_t np : {512, 1024})
        for (std::int64_t d : {0, 1})
            for (std::int64_t t : {1, 2}) b->Args({np, d, t});
    b->ArgNames({"np", "disordered", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

} // namespace

BENCHMARK(aml_setup)->Apply(sizes);
BENCHMARK(aml_vcycle)->Apply(sizes);
BENCHMARK(spmv)->Apply(sizes);

using namespace sphaml::smoother;
BENCHMARK_TEMPLATE(smoother_cycle, gauss_seidel)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, gauss_seidel_silva)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, hybrid_gauss_seidel)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, multicolour_gauss_seidel)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, l1_jacobi)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, chebyshev)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, damped_jacobi)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(smoother_cycle, symmetric_gauss_seidel)->Apply(threaded_sizes);

using sphaml::aml::extended_i_interpolation;
using sphaml::aml::standard_interpolation;
BENCHMARK_TEMPLATE(split_setup, sphaml::aml::ruge_stueben_split, standard_interpolation)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(split_setup, sphaml::aml::ruge_stueben_split, extended_i_interpolation)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(split_setup, sphaml::aml::pmis_split, extended_i_interpolation)->Apply(threaded_sizes);
BENCHMARK_TEMPLATE(split_setup, sphaml::aml::hmis_split, extended_i_interpolation)->Apply(threaded_sizes);

BENCHMARK_MAIN();
