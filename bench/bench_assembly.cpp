// Google Benchmarks of the discretization and the single-level kernels:
//   assembly      neighbour search + Brookshaw assembly, items = particles
//   gs_sweep      one serial Gauss-Seidel sweep
//   gss_sweep     one parallel Gauss-Seidel-Silva sweep (all threads)
//   spmv          one y = A x with the same matrix, the unit the sweeps are compared with
// at Np = 256 ... 2048, uniform (eta = 0) and disordered (eta = 0.499999, arg 1); and the 3D
// Brookshaw assembly's weights phase taken apart, one thread, at Np = 32 and 48:
//   weights_3d_gather   the cell-list query of every row with r = sqrt(r2) (neighbour lists)
//   weights_3d_kernel   the Brookshaw weights of every stored neighbour list
//   weights_3d_sort     the insertion sort of every row's neighbour indices, in the order the query gives
// (counter "moves": entries an insertion sort shifts, per row).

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

// ---- the 3D weights phase, piece by piece

using neighbour_3d = sphaml::sph::neighbour<double, 3>;
using kernel_3d = sphaml::sph::quintic_spline<double, 3>;

struct rows_3d {
    sphaml::sph::particle_set<double, 3> particles;
    std::unique_ptr<sphaml::sph::cell_list<double, 3>> cells;
    std::vector<std::vector<neighbour_3d>> neighbours; // per free particle, in query order
    sphaml::sph::brookshaw_laplacian<kernel_3d> laplacian;
};

const rows_3d& rows_for(std::int64_t np, bool disordered)
{
    static std::map<std::pair<std::int64_t, bool>, std::unique_ptr<rows_3d>> cache;
    auto& r = cache[{np, disordered}];
    if (r) return *r;
    r = std::make_unique<rows_3d>();
    r->particles = sphaml::sph::make_uniform_lattice<double, 3>(np);
    if (disordered) sphaml::sph::apply_canonical_disorder(r->particles, {0.499999, 1});
    r->laplacian.prepare(r->particles.spacing());
    r->cells = std::make_unique<sphaml::sph::cell_list<double, 3>>(r->particles.coordinates(),
                                                                   r->laplacian.support_radius());
    for (std::size_t i = 0; i < r->particles.size(); ++i) {
        if (r->particles.is_boundary(i)) continue;
        auto& nb = r->neighbours.emplace_back();
        r->cells->for_each_neighbour(r->particles.point(i), [&](std::size_t j, const sphaml::sph::point<double, 3>& d, double r2) {
            if (j != i) nb.push_back({j, d, std::sqrt(r2)});
        });
    }
    return *r;
}

void weights_3d_gather(benchmark::State& state)
{
    const auto& r = rows_for(state.range(0), state.range(1) != 0);
    std::vector<neighbour_3d> nb;
    for (auto _ : state)
        for (std::size_t i = 0; i < r.particles.size(); ++i) {
            if (r.particles.is_boundary(i)) continue;
            nb.clear();
            r.cells->for_each_neighbour(r.particles.point(i), [&](std::size_t j, const sphaml::sph::point<double, 3>& d, double r2) {
                if (j != i) nb.push_back({j, d, std::sqrt(r2)});
            });
            benchmark::DoNotOptimize(nb.data());
        }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(r.neighbours.size()));
}

void weights_3d_kernel(benchmark::State& state)
{
    const auto& r = rows_for(state.range(0), state.range(1) != 0);
    std::vector<double> c;
    double entries = 0.0;
    for (const auto& nb : r.neighbours) entries += static_cast<double>(nb.size());
    for (auto _ : state)
        for (std::size_t k = 0; k < r.neighbours.size(); ++k) {
            c.resize(r.neighbours[k].size());
            r.laplacian.row_weights(k, r.neighbours[k], c);
            benchmark::DoNotOptimize(c.data());
        }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(r.neighbours.size()));
    state.counters["neighbours"] = entries / static_cast<double>(r.neighbours.size());
}

void weights_3d_sort(benchmark::State& state)
{
    const auto& r = rows_for(state.range(0), state.range(1) != 0);
    std::vector<std::size_t> cols;
    double moves = 0.0;
    for (auto _ : state) {
        moves = 0.0;
        for (const auto& nb : r.neighbours) {
            cols.clear();
            for (const auto& q : nb) cols.push_back(q.j);
            for (std::size_t m = 1; m < cols.size(); ++m) { // as assemble_poisson sorts
                const auto e = cols[m];
                std::size_t p = m;
                for (; p > 0 && cols[p - 1] > e; --p) cols[p] = cols[p - 1];
                cols[p] = e;
                moves += static_cast<double>(m - p);
            }
            benchmark::DoNotOptimize(cols.data());
        }
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(r.neighbours.size()));
    state.counters["moves"] = moves / static_cast<double>(r.neighbours.size());
}

void sizes_3d(benchmark::internal::Benchmark* b)
{
    for (std::int64_t np : {32, 48})
        for (std::int64_t d : {0, 1}) b->Args({np, d});
    b->ArgNames({"np", "disordered"})->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(weights_3d_gather)->Apply(sizes_3d);
BENCHMARK(weights_3d_kernel)->Apply(sizes_3d);
BENCHMARK(weights_3d_sort)->Apply(sizes_3d);
BENCHMARK(assembly)->Apply(sizes);
BENCHMARK(sweep<sphaml::smoother::gauss_seidel>)->Name("gs_sweep")->Apply(sizes);
BENCHMARK(sweep<sphaml::smoother::gauss_seidel_silva>)->Name("gss_sweep")->Apply(sizes);
BENCHMARK(spmv)->Apply(sizes);

BENCHMARK_MAIN();
