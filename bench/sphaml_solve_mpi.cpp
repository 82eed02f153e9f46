// sphaml-solve-mpi: one scene of the paper decomposed over MPI ranks, each rank assembling
// its slab of the lattice, solved by hypre's PCG (Brookshaw) or FlexGMRES (least squares) with
// BoomerAMG configured from sphaml's AML options. Run as `mpirun -np R sphaml-solve-mpi ...`; rank 0 prints (one JSON object with --json).

#include <mpi.h>

#include <HYPRE_utilities.h>

#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include <sphaml/mpi/boomeramg_solver.hpp>
#include <sphaml/mpi/collective.hpp>
#include <sphaml/mpi/distributed_error.hpp>
#include <sphaml/mpi/hypre_system.hpp>
#include <sphaml/mpi/slab_assembly.hpp>
#include <sphaml/sphaml.hpp>

#include "cli_common.hpp" // case_options, peak_rss_mb, the parse_* helpers, --malloc
#include "json_writer.hpp"

namespace {

using namespace sphaml;
using sphaml_tools::case_options;

struct mpi_options {
    case_options c;
    std::string smoother = "hybrid-gs";
    bool json = false;
};

struct mpi_result {
    int ranks = 1, threads = 1;
    std::int64_t particles = 0, unknowns = 0, nnz = 0, max_rank_rows = 0, min_rank_rows = 0;
    std::int64_t halo_layers = 0, halo_particles_max = 0; // built beside the owned layers
    double particles_s = 0.0, assemble_s = 0.0, neighbours_s = 0.0, matrix_s = 0.0;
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

template <int Dim, class Kernel, class Scene>
mpi_result run(MPI_Comm comm, const mpi_options& o, const Scene& sc)
{
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const mpi::boomeramg_params prm = amg_params(o);
    mpi::pcg_stopping stop;
    stop.tolerance = o.c.tol;
    stop.max_iterations = o.c.max_iter;
    // Every check a rank can fail before the first collective call of hypre.
    mpi::gmres_stopping gstop;
    gstop.tolerance = o.c.tol;
    gstop.max_iterations = o.c.max_iter;
    const bool lsq = o.c.laplacian == "lsq2";
    std::optional<mpi::slab_system<Dim>> slab;
    mpi::collectively(comm, [&] {
        prm.validate();
        if (lsq) gstop.validate();
        else stop.validate();
        const sph::canonical_disorder_params disorder{o.c.eta, o.c.seed};
        const auto treatment = sph::parse_conductivity_treatment(o.c.conductivity);
        if (lsq) {
            typename sph::least_squares_laplacian<Kernel>::params lp;
            lp.kappa = o.c.kappa;
            lp.conductivity = treatment;
            slab = mpi::assemble_lattice_slab<Dim>(o.c.np, ranks, rank, disorder, sc, sph::least_squares_laplacian<Kernel>(lp));
        } else {
            typename sph::brookshaw_laplacian<Kernel>::params bp;
            bp.kappa = o.c.kappa;
            bp.conductivity = treatment;
            slab = mpi::assemble_lattice_slab<Dim>(o.c.np, ranks, rank, disorder, sc, sph::brookshaw_laplacian<Kernel>(bp));
        }
    });
    auto& s = *slab;
    mpi_result res;
    res.ranks = ranks;
    res.threads = omp_get_max_threads();
    stopwatch clock;
    mpi::hypre_system hs(comm, s);
    const double matrix_s = clock.seconds();
    const auto& a = s.local.matrix;
    const std::int64_t owned_nnz = a.row_ptr()[s.owned_end] - a.row_ptr()[s.owned_begin];
    s.local.matrix = {}; // hypre holds its own copy of the rows from here on
    res.report = lsq ? mpi::boomeramg_flexgmres(hs, prm, gstop) : mpi::boomeramg_pcg(hs, prm, stop);
    const std::vector<double> psi = hs.solution_values();
    res.error = mpi::measure_distributed_error(comm, s, sc, psi);
    std::array<double, Dim> centre;
    centre.fill(0.5);
    res.psi_center = mpi::value_at(comm, s, psi, centre);
    if (res.psi_center) res.psi_center_exact = scene::exact_at(sc, centre);

    const auto owned = s.slab.owned_rows();
    const std::int64_t np1 = o.c.np + 1;
    res.particles = Dim == 3 ? np1 * np1 * np1 : np1 * np1;
    res.unknowns = s.slab.global_rows;
    res.nnz = reduce(comm, owned_nnz, MPI_SUM);
    res.max_rank_rows = reduce(comm, owned, MPI_MAX);
    const std::int64_t owned_layers = s.slab.last_owned_layer - s.slab.first_owned_layer + 1;
    const std::int64_t built_layers = s.slab.last_layer - s.slab.first_layer + 1;
    res.halo_layers = reduce(comm, built_layers - owned_layers, MPI_MAX);
    res.halo_particles_max = reduce(comm, (built_layers - owned_layers) * s.slab.particles_per_layer, MPI_MAX);
    res.min_rank_rows = reduce(comm, owned, MPI_MIN);
    // The slowest rank's phase times: the others wait for it at the next collective.
    res.particles_s = reduce(comm, s.particles_seconds, MPI_MAX);
    res.neighbours_s = reduce(comm, s.local.neighbour_seconds, MPI_MAX);
    res.assemble_s = reduce(comm, s.local.neighbour_seconds + s.local.weight_seconds, MPI_MAX);
    res.matrix_s = reduce(comm, matrix_s, MPI_MAX);
    const double rss = sphaml_tools::peak_rss_mb();
    res.peak_rss_mb_max = reduce(comm, rss, MPI_MAX);
    res.peak_rss_mb_sum = reduce(comm, rss, MPI_SUM);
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
    if (o.c.kernel == "wendland") return run_kernel<Dim, sph::wendland_c2<Dim, double>>(comm, o);
    if (o.c.kernel == "cubic") return run_kernel<Dim, sph::cubic_spline<Dim, double>>(comm, o);
    return run_kernel<Dim, sph::quintic_spline<Dim, double>>(comm, o);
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
        .add("rank_rows_min", r.min_rank_rows).add("rank_rows_max", r.max_rank_rows)
        .add("halo_layers_max", r.halo_layers).add("halo_particles_max", r.halo_particles_max)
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
