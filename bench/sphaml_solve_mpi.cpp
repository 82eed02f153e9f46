// sphaml-solve-mpi: one scene of the paper decomposed over MPI ranks, each rank assembling
// its slab of the lattice (or, with --partition curve, its stretch of a space-filling curve, the
// lattice handed over as a user layout), solved by hypre's PCG (Brookshaw) or FlexGMRES (least
// squares) with BoomerAMG configured from sphaml's AML options. Run as
// `mpirun -np R sphaml-solve-mpi ...`; rank 0 prints (one JSON object with --json).

#include <mpi.h>

#include <HYPRE_utilities.h>

#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include <sphaml/mpi/boomeramg_solver.hpp>
#include <sphaml/mpi/collective.hpp>
#include <sphaml/mpi/distributed_error.hpp>
#include <sphaml/mpi/hypre_system.hpp>
#include <sphaml/mpi/partitioned_assembly.hpp>
#include <sphaml/mpi/slab_assembly.hpp>
#include <sphaml/sphaml.hpp>
#ifdef SPHAML_HAVE_PARALLEL_HDF5
#include <filesystem>

#include <sphaml/io/xdmf.hpp>
#include <sphaml/mpi/parallel_hdf5.hpp>
#endif

#include "cli_common.hpp" // case_options, peak_rss_mb, the parse_* helpers, --malloc
#include "json_writer.hpp"

namespace {

using namespace sphaml;
using sphaml_tools::case_options;

struct mpi_options {
    case_options c;
    std::string smoother = "hybrid-gs";
    std::string partition = "slab";
    std::string h5; // empty: no field file
    bool json = false;
};

struct mpi_result {
    int ranks = 1, threads = 1;
    std::int64_t particles = 0, unknowns = 0, nnz = 0, max_rank_rows = 0, min_rank_rows = 0;
    std::int64_t halo_layers = 0, halo_particles_max = 0; // built (slab) or received (curve) beside the owned ones
    std::int64_t migrated_max = 0, halo_ranks_max = 0;    // curve: particles sent away, ranks sent halo to
    double particles_s = 0.0, assemble_s = 0.0, neighbours_s = 0.0, matrix_s = 0.0;
    double partition_s = 0.0, halo_s = 0.0; // curve
    solver::solve_report report;
    scene::discretization_error error;
    std::optional<double> psi_center, psi_center_exact;
    double peak_rss_mb_max = 0.0, peak_rss_mb_sum = 0.0;
};

mpi::boomeramg_params amg_params(const mpi_options& o)
{
    mpi::boomeramg_params p;
    p.theta = o.c.theta;
    p.split = sphaml_tools::detail::parse_split(o.c.split);
    p.interpolation = sphaml_tools::detail::parse_interpolation(o.c.interpolation);
    p.p_max = o.c.p_max;
    p.smoother = o.smoother == "l1-gs" ? mpi::boomeramg_smoother::l1_gauss_seidel
                                       : mpi::boomeramg_smoother::hybrid_gauss_seidel;
    p.cycle = sphaml_tools::detail::parse_cycle(o.c.cycle);
    p.nu1 = o.c.nu1;
    p.nu2 = o.c.nu2;
    p.aggressive_levels = o.c.aggressive_levels;
    p.max_levels = o.c.max_levels;
    return p;
}

std::int64_t reduce(MPI_Comm comm, std::int64_t v, MPI_Op op)
{
    long long in = v, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_LONG_LONG, op, comm);
    return out;
}

double reduce(MPI_Comm comm, double v, MPI_Op op)
{
    double out = 0.0;
    MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, op, comm);
    return out;
}

/// This rank's block of whole layers of the lattice, without halo, handed over as a user layout
/// (the ranks' blocks end to end are the lattice in its own order).
template <int Dim>
sph::particle_set<double, Dim> lattice_block(std::int64_t np, int ranks, int rank, sph::canonical_disorder_params disorder)
{
    const std::int64_t layers = np + 1, base = layers / ranks, extra = layers % ranks;
    const std::int64_t first = rank * base + std::min<std::int64_t>(rank, extra);
    const std::int64_t last = first + base + (rank < extra ? 1 : 0) - 1;
    if (last < first)
        throw invalid_parameter("partition curve: ranks = " + std::to_string(ranks) + " for np = " + std::to_string(np) +
                                ", expected at most np + 1 = " + std::to_string(layers) + " (a lattice layer a rank)");
    auto block = sph::make_lattice_layers<double, Dim, std::int32_t>(np, first, last);
    const std::int64_t per_layer = Dim == 3 ? layers * layers : layers;
    sph::apply_canonical_disorder(block, disorder, static_cast<std::uint64_t>(first * per_layer));
    std::vector<bool> boundary(block.size()), sensor(block.size());
    for (std::size_t i = 0; i < block.size(); ++i) boundary[i] = block.is_boundary(i), sensor[i] = block.is_sensor(i);
    return {block.coordinates(), std::move(boundary), block.spacing(), std::move(sensor)};
}

/// This rank's part of the scene with `laplacian`: its slab, or its stretch of the curve.
template <int Dim, class Scene, class Laplacian>
auto assemble_part(MPI_Comm comm, const mpi_options& o, const Scene& sc, Laplacian laplacian)
{
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const sph::canonical_disorder_params disorder{o.c.eta, o.c.seed};
    using slab_t = mpi::slab_system<double, Dim>;
    using curve_t = mpi::partitioned_system<double, Dim>;
    std::pair<std::optional<slab_t>, std::optional<curve_t>> part;
    if (o.partition == "slab") {
        mpi::collectively(comm, [&] { part.first = mpi::assemble_lattice_slab<double, Dim>(o.c.np, ranks, rank, disorder, sc, laplacian); });
    } else {
        sph::particle_set<double, Dim> block;
        stopwatch clock;
        mpi::collectively(comm, [&] {
            disorder.validate();
            block = lattice_block<Dim>(o.c.np, ranks, rank, disorder);
        });
        const double particles_s = clock.seconds();
        part.second = mpi::assemble_partitioned<double, Dim>(comm, block, {}, sc, laplacian);
        part.second->partition_seconds += particles_s; // the block's particles are part of its cost
    }
    return part;
}

#ifdef SPHAML_HAVE_PARALLEL_HDF5
/// The fields of every rank's owned particles in one HDF5 file, in the study's layout:
/// /scenes/<scene>/{x, y, z, boundary, sensor, exact, particle} and /runs/<scene>_<solver>/
/// {psi, error, history} with the scene's datasets linked in, plus an XDMF sidecar (rank 0)
/// that opens the run in ParaView. `particle` is each particle's index in the whole lattice.
template <int Dim, class Scene, class Part, class Owned, class GlobalIndex>
void write_fields(MPI_Comm comm, const mpi_options& o, const Scene& sc, const Part& s,
                  const std::vector<double>& psi_owned, const solver::solve_report& rep, const scene::discretization_error& err,
                  Owned&& owned_particle, GlobalIndex&& global_particle)
{
    std::vector<std::int64_t> row_of_unknown(s.local.particle_of_unknown.size(), -1); // the matrix is gone by now
    for (std::int64_t r = 0; r < s.owned_rows(); ++r) row_of_unknown[static_cast<std::size_t>(s.owned_unknown(r))] = r;
    std::array<std::vector<double>, Dim> x;
    std::vector<std::uint8_t> boundary, sensor;
    std::vector<double> exact, psi, error;
    std::vector<std::int64_t> particle;
    for (std::size_t p = 0; p < s.particles.size(); ++p) {
        if (!owned_particle(p)) continue;
        const auto at = s.particles.point(p);
        for (std::size_t a = 0; a < Dim; ++a) x[a].push_back(at[a]);
        boundary.push_back(s.particles.is_boundary(p));
        sensor.push_back(s.particles.is_sensor(p));
        exact.push_back(scene::exact_at(sc, at));
        const auto k = s.local.unknown_of_particle[p];
        psi.push_back(k >= 0 ? psi_owned[static_cast<std::size_t>(row_of_unknown[static_cast<std::size_t>(k)])]
                             : s.local.boundary_values[p]);
        error.push_back(psi.back() - exact.back());
        particle.push_back(global_particle(p));
    }
    mpi::parallel_file f(comm, o.h5);
    const std::string scene_name = sphaml_tools::scene_group_name(o.c);
    const std::string run_name = scene_name + "_" + (o.c.laplacian == "lsq2" ? "boomeramg-flexgmres" : "boomeramg-pcg");
    { // the groups close before the file does
        const auto g = f.root().create_group("scenes").create_group(scene_name);
        g.attribute("case", o.c.case_name);
        g.attribute("dim", o.c.dim);
        g.attribute("np", o.c.np);
        g.attribute("eta", o.c.eta);
        g.attribute("kappa", o.c.kappa);
        g.attribute("operator", o.c.laplacian);
        const char* axes[] = {"x", "y", "z"};
        for (std::size_t a = 0; a < Dim; ++a) f.write_rows(g, axes[a], x[a]);
        f.write_rows(g, "boundary", boundary);
        f.write_rows(g, "sensor", sensor);
        f.write_rows(g, "exact", exact);
        f.write_rows(g, "particle", particle);
        const auto r = f.root().create_group("runs").create_group(run_name);
        for (const char* d : {"x", "y", "z", "boundary", "sensor", "exact", "particle"})
            if (Dim == 3 || d != std::string("z")) r.link("/scenes/" + scene_name + "/" + d, d);
        f.write_rows(r, "psi", psi);
        f.write_rows(r, "error", error);
        f.write_replicated(r, "history", rep.history);
        int ranks = 1;
        MPI_Comm_size(comm, &ranks);
        r.attribute("ranks", ranks);
        r.attribute("partition", o.partition);
        r.attribute("status", solver::to_string(rep.status));
        r.attribute("iterations", rep.iterations);
        r.attribute("rel_residual", rep.relative_residual);
        r.attribute("linf_error", err.linf);
        r.attribute("l2_error", err.l2);
        r.attribute("sensor_linf_error", err.sensor_linf);
    }
    f.close();
    long long mine = static_cast<long long>(psi.size()), points = 0;
    MPI_Allreduce(&mine, &points, 1, MPI_LONG_LONG, MPI_SUM, comm);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    const std::filesystem::path h5(o.h5);
    mpi::collectively(comm, [&] {
        if (rank == 0)
            io::write_xdmf(std::filesystem::path(h5).replace_extension(".xdmf").string(), h5.filename().string(),
                           {{run_name, "/runs/" + run_name, points, {"psi", "exact", "error"}, "", Dim}});
    });
}
#endif

/// Solves this rank's part (slab or curve) with hypre and reduces the figures.
template <int Dim, class Scene, class Part, class Owned, class GlobalIndex>
mpi_result solve_part(MPI_Comm comm, const mpi_options& o, const Scene& sc, Part& s,
                      [[maybe_unused]] Owned&& owned_particle, [[maybe_unused]] GlobalIndex&& global_particle)
{
    const mpi::boomeramg_params prm = amg_params(o);
    mpi::pcg_stopping stop;
    stop.tolerance = o.c.tol;
    stop.max_iterations = o.c.max_iter;
    mpi::gmres_stopping gstop;
    gstop.tolerance = o.c.tol;
    gstop.max_iterations = o.c.max_iter;
    const bool lsq = o.c.laplacian == "lsq2";
    mpi_result res;
    MPI_Comm_size(comm, &res.ranks);
    res.threads = omp_get_max_threads();
    stopwatch clock;
    mpi::hypre_system hs(comm, s);
    const double matrix_s = clock.seconds();
    const auto& a = s.local.matrix;
    std::int64_t owned_nnz = 0;
    for (std::int64_t r = 0; r < s.owned_rows(); ++r) {
        const auto u = s.owned_unknown(r);
        owned_nnz += a.row_ptr()[u + 1] - a.row_ptr()[u];
    }
    s.local.matrix = {}; // hypre holds its own copy of the rows from here on
    res.report = lsq ? mpi::boomeramg_flexgmres(hs, prm, gstop) : mpi::boomeramg_pcg(hs, prm, stop);
    const std::vector<double> psi = hs.solution_values();
    res.error = mpi::measure_distributed_error(comm, s, sc, psi);
    std::array<double, Dim> centre;
    centre.fill(0.5);
    res.psi_center = mpi::value_at(comm, s, psi, centre);
    if (res.psi_center) res.psi_center_exact = scene::exact_at(sc, centre);
#ifdef SPHAML_HAVE_PARALLEL_HDF5
    if (!o.h5.empty()) write_fields<Dim>(comm, o, sc, s, psi, res.report, res.error, owned_particle, global_particle);
#endif

    const auto owned = s.owned_rows();
    const std::int64_t np1 = o.c.np + 1;
    res.particles = Dim == 3 ? np1 * np1 * np1 : np1 * np1;
    res.unknowns = s.global_rows();
    res.nnz = reduce(comm, owned_nnz, MPI_SUM);
    res.max_rank_rows = reduce(comm, owned, MPI_MAX);
    res.min_rank_rows = reduce(comm, owned, MPI_MIN);
    // The slowest rank's phase times: the others wait for it at the next collective.
    res.neighbours_s = reduce(comm, s.local.neighbour_seconds, MPI_MAX);
    res.assemble_s = reduce(comm, s.local.neighbour_seconds + s.local.weight_seconds, MPI_MAX);
    res.matrix_s = reduce(comm, matrix_s, MPI_MAX);
    const double rss = sphaml_tools::peak_rss_mb();
    res.peak_rss_mb_max = reduce(comm, rss, MPI_MAX);
    res.peak_rss_mb_sum = reduce(comm, rss, MPI_SUM);
    return res;
}

template <int Dim, class Kernel, class Scene>
mpi_result run(MPI_Comm comm, const mpi_options& o, const Scene& sc)
{
    // Every check a rank can fail before the first collective call of hypre.
    sph::conductivity_treatment treatment{};
    mpi::collectively(comm, [&] {
        treatment = sph::parse_conductivity_treatment(o.c.conductivity);
        amg_params(o).validate();
        mpi::gmres_stopping gstop;
        mpi::pcg_stopping stop;
        gstop.tolerance = stop.tolerance = o.c.tol;
        gstop.max_iterations = stop.max_iterations = o.c.max_iter;
        if (o.c.laplacian == "lsq2") gstop.validate();
        else stop.validate();
    });
    auto part = [&] {
        if (o.c.laplacian == "lsq2") {
            typename sph::least_squares_laplacian<Kernel>::params lp;
            lp.kappa = o.c.kappa;
            lp.conductivity = treatment;
            return assemble_part<Dim>(comm, o, sc, sph::least_squares_laplacian<Kernel>(lp));
        }
        typename sph::brookshaw_laplacian<Kernel>::params bp;
        bp.kappa = o.c.kappa;
        bp.conductivity = treatment;
        return assemble_part<Dim>(comm, o, sc, sph::brookshaw_laplacian<Kernel>(bp));
    }();
    if (part.first) {
        auto& s = *part.first;
        // A slab owns its interior layers, and the first and last slabs the walls beside them.
        const auto& sl = s.slab;
        auto owned_particle = [&sl](std::size_t p) {
            const std::int64_t layer = sl.first_layer + static_cast<std::int64_t>(p) / sl.particles_per_layer;
            return (layer >= sl.first_owned_layer && layer <= sl.last_owned_layer) ||
                   (layer == 0 && sl.rank == 0) || (layer == sl.np && sl.rank == sl.ranks - 1);
        };
        auto global_particle = [&sl](std::size_t p) { return sl.first_particle() + static_cast<std::int64_t>(p); };
        mpi_result res = solve_part<Dim>(comm, o, sc, s, owned_particle, global_particle);
        const std::int64_t owned_layers = s.slab.last_owned_layer - s.slab.first_owned_layer + 1;
        const std::int64_t built_layers = s.slab.last_layer - s.slab.first_layer + 1;
        res.halo_layers = reduce(comm, built_layers - owned_layers, MPI_MAX);
        res.halo_particles_max = reduce(comm, (built_layers - owned_layers) * s.slab.particles_per_layer, MPI_MAX);
        res.particles_s = reduce(comm, s.particles_seconds, MPI_MAX);
        return res;
    }
    auto& s = *part.second;
    mpi_result res = solve_part<Dim>(comm, o, sc, s, [&s](std::size_t p) { return s.owned[p] != 0; },
                                     [&s](std::size_t p) { return s.original_index[p]; });
    res.halo_particles_max = reduce(comm, s.halo_particles, MPI_MAX);
    res.migrated_max = reduce(comm, s.migrated_particles, MPI_MAX);
    res.halo_ranks_max = reduce(comm, static_cast<std::int64_t>(s.halo_ranks), MPI_MAX);
    res.partition_s = reduce(comm, s.partition_seconds, MPI_MAX);
    res.halo_s = reduce(comm, s.halo_seconds, MPI_MAX);
    res.particles_s = res.partition_s + res.halo_s;
    return res;
}

template <int Dim, class Kernel>
mpi_result run_kernel(MPI_Comm comm, const mpi_options& o)
{
    if (sphaml_tools::has_neumann_walls(o.c.case_name))
        throw invalid_parameter("case = '" + o.c.case_name +
                                "': scenes with Neumann walls run on one process (sphaml-solve), not over MPI ranks");
    if (o.c.case_name == "C1") return run<Dim, Kernel>(comm, o, scene::c1_polynomial<double, Dim>{});
    if (o.c.case_name == "smooth-k") return run<Dim, Kernel>(comm, o, scene::smooth_conductivity<double, Dim>{});
    if (o.c.case_name == "two-materials") return run<Dim, Kernel>(comm, o, scene::two_materials<double, Dim>(o.c.k2));
    return run<Dim, Kernel>(comm, o, scene::c2_trigonometric<double, Dim>{});
}

template <int Dim>
mpi_result run_dim(MPI_Comm comm, const mpi_options& o)
{
    if (o.c.kernel == "wendland") return run_kernel<Dim, sph::wendland_c2<double, Dim>>(comm, o);
    if (o.c.kernel == "cubic") return run_kernel<Dim, sph::cubic_spline<double, Dim>>(comm, o);
    return run_kernel<Dim, sph::quintic_spline<double, Dim>>(comm, o);
}

std::string to_json(const mpi_options& o, const mpi_result& r)
{
    sphaml_tools::json_object j;
    j.add("case", o.c.case_name).add("operator", o.c.laplacian).add("np", o.c.np).add("eta", o.c.eta)
        .add("kappa", o.c.kappa).add("seed", static_cast<std::int64_t>(o.c.seed)).add("kernel", o.c.kernel)
        .add("dim", o.c.dim).add("particles", r.particles).add("n", r.unknowns).add("nnz", r.nnz);
    if (sphaml_tools::has_conductivity(o.c.case_name)) {
        j.add("conductivity", o.c.conductivity);
        if (o.c.case_name == "two-materials") j.add("k2", o.c.k2);
    }
    j.add("solver", o.c.laplacian == "lsq2" ? "boomeramg-flexgmres" : "boomeramg-pcg").add("ranks", r.ranks).add("threads", r.threads)
        .add("partition", o.partition).add("rank_rows_min", r.min_rank_rows).add("rank_rows_max", r.max_rank_rows);
    if (o.partition == "slab") j.add("halo_layers_max", r.halo_layers);
    else j.add("migrated_particles_max", r.migrated_max).add("halo_ranks_max", r.halo_ranks_max)
             .add("partition_s", r.partition_s).add("halo_s", r.halo_s);
    j.add("halo_particles_max", r.halo_particles_max)
        .add("criterion", "residual").add("tol", o.c.tol)
        .add("status", solver::to_string(r.report.status)).add("iterations", r.report.iterations)
        .add("final_measure", r.report.final_measure).add("particles_s", r.particles_s)
        .add("assemble_s", r.assemble_s).add("neighbours_s", r.neighbours_s).add("hypre_matrix_s", r.matrix_s)
        .add("setup_s", r.report.setup_seconds).add("solve_s", r.report.solve_seconds)
        .add("rel_residual", r.report.relative_residual).add("linf_error", r.error.linf)
        .add("l2_error", r.error.l2).add("sensor_linf_error", r.error.sensor_linf)
        .add("convergence_factor", r.report.convergence_factor).add("theta", o.c.theta).add("cycle", o.c.cycle)
        .add("nu1", o.c.nu1).add("nu2", o.c.nu2).add("smoother", o.smoother).add("interpolation", o.c.interpolation)
        .add("split", o.c.split).add("p_max", o.c.p_max).add("max_levels", o.c.max_levels)
        .add("aggressive_levels", o.c.aggressive_levels).add("history", r.report.history);
    if (r.psi_center) j.add("psi_center", *r.psi_center).add("psi_center_exact", *r.psi_center_exact);
    else j.add_null("psi_center").add_null("psi_center_exact");
    if (!r.report.message.empty()) j.add("message", r.report.message);
    j.add("peak_rss_mb_max_rank", r.peak_rss_mb_max).add("peak_rss_mb_all_ranks", r.peak_rss_mb_sum);
    j.add("malloc", sphaml_tools::malloc_mode());
    return j.str();
}

int body(MPI_Comm comm, int argc, char** argv)
{
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    CLI::App app{"sphaml-solve-mpi: one SPH Poisson scene over MPI ranks, solved by hypre PCG + BoomerAMG"};
    mpi_options o;
    o.c.criterion = "residual";
    o.c.max_iter = 1000;
    auto& c = o.c;
    sphaml_tools::add_scene_options(app, c);
    app.add_option("--kappa", c.kappa, "smoothing length h = kappa*dx (default 1)");
    app.add_option("--operator", c.laplacian,
                   "Laplacian: brookshaw (Eq. 11, symmetric: hypre PCG) or lsq2 (second-order least squares, "
                   "non-symmetric: hypre FlexGMRES)")
        ->check(CLI::IsMember({"brookshaw", "lsq2"}));
    app.add_option("--seed", c.seed, "seed of the canonical disorder (>= 0)")->check(CLI::NonNegativeNumber);
    app.add_option("--kernel", c.kernel, "quintic (default), wendland or cubic")
        ->check(CLI::IsMember({"quintic", "wendland", "cubic"}));
    app.add_option("--threads", c.threads, "OpenMP threads a rank for the assembly (default: OpenMP's)")
        ->check(CLI::Range(0, 4096));
    app.add_option("--tol", c.tol, "the Krylov method stops at |r|/|b| <= tol (default 1e-8)");
    app.add_option("--max-iter", c.max_iter, "iteration limit (default 1000)");
    app.add_option("--theta", c.theta, "strength threshold theta, 0 < theta < 1 (default 0.25)");
    app.add_option("--split", c.split, "C/F splitting: rs (hypre's Falgout: RS inside a rank, default), pmis or hmis")
        ->check(CLI::IsMember({"rs", "pmis", "hmis"}));
    app.add_option("--interpolation", c.interpolation, "standard (classical, Eq. 27; default), direct or extended-i")
        ->check(CLI::IsMember({"standard", "direct", "extended-i"}));
    app.add_option("--p-max", c.p_max, "at most this many interpolation weights a row (default 0: no limit)");
    app.add_option("--smoother", o.smoother,
                   "hybrid-gs (Gauss-Seidel inside a rank, forward down and backward up; default) or l1-gs")
        ->check(CLI::IsMember({"hybrid-gs", "l1-gs"}));
    app.add_option("--cycle", c.cycle, "V (default) or W")->check(CLI::IsMember({"V", "W"}));
    app.add_option("--nu1", c.nu1, "pre-smoothing sweeps (default 2)");
    app.add_option("--nu2", c.nu2, "post-smoothing sweeps (default 2)");
    app.add_option("--max-levels", c.max_levels, "levels including the finest (default 30)");
    app.add_option("--aggressive-levels", c.aggressive_levels,
                   "levels coarsened aggressively (hypre's AggNumLevels, multipass interpolation; default 0)");
    app.add_option("--partition", o.partition,
                   "slab (default: each rank builds its layers of the lattice and their halo) or curve (the "
                   "lattice handed over as a user layout, cut along a Morton curve, halo exchanged between ranks)")
        ->check(CLI::IsMember({"slab", "curve"}));
    app.add_option("--h5", o.h5,
                   "write the particles' fields to this HDF5 file from every rank at once (parallel HDF5), in "
                   "sphaml-study's layout, with an XDMF sidecar beside it for ParaView");
    app.add_flag("--json", o.json, "print one JSON object on stdout (rank 0)");
    std::string malloc_mode = "keep"; // as sphaml-solve's: freed memory reused without page faults
    sphaml_tools::add_malloc_option(app, malloc_mode);
    const std::string tool = "sphaml-solve-mpi";
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        if (rank == 0) std::cout << app.help();
        return 0;
    } catch (const CLI::ParseError& e) { // every rank parses the same arguments and fails alike
        if (rank == 0) std::cerr << tool << ": error: " << e.what() << " (see --help)\n";
        return 2;
    }
    try {
#ifndef SPHAML_HAVE_PARALLEL_HDF5
        if (!o.h5.empty())
            throw invalid_parameter("--h5 " + o.h5 + ": this sphaml-solve-mpi was built without an HDF5 for MPI "
                                    "(install libhdf5-openmpi-dev and configure again)");
#endif
        sphaml_tools::apply_malloc_mode(malloc_mode);
        if (c.threads > 0) omp_set_num_threads(c.threads);
        const mpi_result r = c.dim == 3 ? run_dim<3>(comm, o) : run_dim<2>(comm, o);
        if (rank == 0) {
            if (o.json) {
                std::cout << to_json(o, r) << "\n";
            } else {
                std::printf("%s %dD np=%lld eta=%g kappa=%g: n=%lld nnz=%lld on %d ranks (%lld-%lld rows each)\n",
                            c.case_name.c_str(), c.dim, static_cast<long long>(c.np), c.eta, c.kappa,
                            static_cast<long long>(r.unknowns), static_cast<long long>(r.nnz), r.ranks,
                            static_cast<long long>(r.min_rank_rows), static_cast<long long>(r.max_rank_rows));
                std::printf("hypre %s + BoomerAMG: %s after %d iterations, |b-Ax|/|b| = %.3e\n",
                            c.laplacian == "lsq2" ? "FlexGMRES" : "PCG", solver::to_string(r.report.status), r.report.iterations, r.report.relative_residual);
                std::printf("time: particles %.3fs, assembly %.3fs, hypre matrix %.3fs, setup %.3fs, solve %.3fs\n",
                            r.particles_s, r.assemble_s, r.matrix_s, r.report.setup_seconds, r.report.solve_seconds);
                std::printf("error: Linf %.6e, L2 %.6e, sensors Linf %.6e\n", r.error.linf, r.error.l2,
                            r.error.sensor_linf);
                if (!r.report.message.empty()) std::printf("note: %s\n", r.report.message.c_str());
            }
        }
        return r.report.converged() ? 0 : 3;
    } catch (const invalid_parameter& e) { // collectively(): the same error on every rank
        if (rank == 0) std::cerr << tool << ": error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        if (rank == 0) std::cerr << tool << ": error: " << e.what() << "\n";
        return 1;
    }
}

} // namespace

int main(int argc, char** argv)
{
    MPI_Init(&argc, &argv);
    HYPRE_Init();
    int rc = body(MPI_COMM_WORLD, argc, argv);
    // Every rank returns the same code; the largest, should they ever differ.
    int worst = 0;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    HYPRE_Finalize();
    MPI_Finalize();
    return worst;
}
