// The distributed system and solve, run under mpiexec with 1, 2 and 3 ranks: hypre's matrix,
// read back row by row and gathered, is the serial assemble_poisson matrix, for lattice slabs
// and for a user layout on a non-square domain spread along a Morton curve with its halo
// exchanged; BoomerAMG-PCG's (Brookshaw) and BoomerAMG-FlexGMRES's (least squares) solutions are
// the serial sphaml ones; iteration counts agree across rank counts; bad input fails on every
// rank with the same named error, never a hang.

#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <mpi.h>

#include <HYPRE_parcsr_mv.h>
#include <HYPRE_utilities.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <sphaml/mpi/boomeramg_solver.hpp>
#include <sphaml/mpi/collective.hpp>
#include <sphaml/mpi/hypre_system.hpp>
#include <sphaml/mpi/partitioned_assembly.hpp>
#include <sphaml/mpi/slab_assembly.hpp>
#include <sphaml/sphaml.hpp>

using namespace sphaml;

namespace {

int rank_of(MPI_Comm comm)
{
    int r = 0;
    MPI_Comm_rank(comm, &r);
    return r;
}
int size_of(MPI_Comm comm)
{
    int s = 0;
    MPI_Comm_size(comm, &s);
    return s;
}

/// This rank's values gathered on rank 0 in global row order.
std::vector<double> gather_values(MPI_Comm comm, const std::vector<double>& mine)
{
    const int ranks = size_of(comm);
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
    std::vector<double> all;
    if (rank_of(comm) == 0) {
        int total = 0;
        for (int r = 0; r < ranks; ++r) offsets[static_cast<std::size_t>(r)] = total, total += counts[static_cast<std::size_t>(r)];
        all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, comm);
    return all;
}

/// Every rank's rows of hypre's ParCSR matrix as (row, column, value), gathered on rank 0 in
/// row order (ranks own ascending row ranges).
struct gathered_matrix {
    std::vector<std::int64_t> rows, cols;
    std::vector<double> vals;
};

gathered_matrix gather_parcsr(MPI_Comm comm, const mpi::hypre_system& hs)
{
    std::vector<double> mine; // triples packed as doubles: exact for indices below 2^53
    for (std::int64_t g = hs.first_row(); g < hs.first_row() + hs.rows(); ++g) {
        HYPRE_Int size = 0;
        HYPRE_BigInt* c = nullptr;
        HYPRE_Complex* v = nullptr;
        HYPRE_ParCSRMatrixGetRow(hs.matrix(), static_cast<HYPRE_BigInt>(g), &size, &c, &v);
        // hypre puts the diagonal first; sort the row by column as the serial CSR has it.
        std::vector<std::pair<HYPRE_BigInt, double>> row;
        for (HYPRE_Int k = 0; k < size; ++k) row.emplace_back(c[k], v[k]);
        HYPRE_ParCSRMatrixRestoreRow(hs.matrix(), static_cast<HYPRE_BigInt>(g), &size, &c, &v);
        std::sort(row.begin(), row.end());
        for (const auto& [col, val] : row) {
            mine.push_back(static_cast<double>(g));
            mine.push_back(static_cast<double>(col));
            mine.push_back(val);
        }
    }
    const std::vector<double> all = gather_values(comm, mine);
    gathered_matrix m;
    for (std::size_t k = 0; k + 2 < all.size(); k += 3) {
        m.rows.push_back(static_cast<std::int64_t>(all[k]));
        m.cols.push_back(static_cast<std::int64_t>(all[k + 1]));
        m.vals.push_back(all[k + 2]);
    }
    return m;
}

template <int Dim, class Laplacian>
void check_distributed_matrix(MPI_Comm comm, std::int64_t np, double eta, Laplacian lap)
{
    const scene::c1_polynomial<double, Dim> scene;
    const auto s = mpi::assemble_lattice_slab<double, Dim>(np, size_of(comm), rank_of(comm), {eta, 5}, scene, lap);
    const mpi::hypre_system hs(comm, s);
    const auto m = gather_parcsr(comm, hs);
    std::vector<double> b_mine(static_cast<std::size_t>(hs.rows()));
    for (std::size_t r = 0; r < b_mine.size(); ++r) b_mine[r] = s.local.rhs[static_cast<std::size_t>(s.owned_begin) + r];
    const auto b = gather_values(comm, b_mine);
    if (rank_of(comm) != 0) return;

    auto whole = sph::make_uniform_lattice<double, Dim>(np);
    sph::apply_canonical_disorder(whole, {eta, 5});
    const auto serial = sph::assemble_poisson(whole, scene, lap);
    const auto& a = serial.matrix;
    REQUIRE(m.vals.size() == static_cast<std::size_t>(a.nonzeros()));
    std::size_t mismatches = 0;
    for (std::int32_t i = 0, k = 0; i < a.rows(); ++i)
        for (auto p = a.row_ptr()[i]; p < a.row_ptr()[i + 1]; ++p, ++k) {
            const auto q = static_cast<std::size_t>(k);
            mismatches += m.rows[q] == i && m.cols[q] == a.col_idx()[p] && m.vals[q] == a.values()[p] ? 0 : 1;
        }
    CHECK(mismatches == 0); // entry by entry, to the last bit
    CHECK(b == serial.rhs);
}

/// The system of both tests: C2 with the Brookshaw (symmetric) or least-squares operator.
template <int Dim, class Assemble>
auto with_operator(bool lsq, Assemble&& assemble)
{
    using kernel = sph::quintic_spline<double, Dim>;
    return lsq ? assemble(sph::least_squares_laplacian<kernel>({1.0, 1e-10}))
               : assemble(sph::brookshaw_laplacian<kernel>({1.0, 0.0}));
}

/// The serial reference, far below 1e-7: sphaml's AML-CG (symmetric Gauss–Seidel V(2,2)) for
/// Brookshaw, AML-GMRES (Gauss–Seidel V(2,2)) for least squares.
template <class System>
std::vector<double> reference_solution(const System& sys, bool lsq)
{
    std::vector<double> psi(sys.rhs.size(), 0.0);
    solver::solve_report rep;
    if (lsq) {
        using h_t = aml::hierarchy<double, std::int32_t, aml::selectable_policies<smoother::gauss_seidel>>;
        const h_t h(sys.matrix, {});
        const solver::aml_preconditioner<h_t> pre{h, {}};
        solver::gmres_params gp;
        gp.stopping.tolerance = 1e-13;
        rep = solver::gmres(sys.matrix, sys.rhs, psi, pre, gp);
    } else {
        using h_t = aml::hierarchy<double, std::int32_t, aml::selectable_policies<smoother::symmetric_gauss_seidel>>;
        const h_t h(sys.matrix, {});
        const solver::aml_preconditioner<h_t> pre{h, {}};
        solver::cg_params cp;
        cp.stopping.tolerance = 1e-13;
        rep = solver::conjugate_gradient(sys.matrix, sys.rhs, psi, pre, cp);
    }
    CHECK(rep.converged()); // not REQUIRE: rank 0 alone runs this, the others wait in collectives
    return psi;
}

template <int Dim>
std::vector<double> serial_solution(std::int64_t np, double eta, bool lsq)
{
    auto whole = sph::make_uniform_lattice<double, Dim>(np);
    sph::apply_canonical_disorder(whole, {eta, 5});
    const auto sys = with_operator<Dim>(lsq, [&](auto lap) {
        return sph::assemble_poisson(whole, scene::c2_trigonometric<double, Dim>{}, lap);
    });
    return reference_solution(sys, lsq);
}

/// BoomerAMG-PCG (Brookshaw) or BoomerAMG-FlexGMRES (least squares) on a distributed part:
/// its iterations, and the solution on rank 0 in global row order.
template <class Part>
int solve_part(MPI_Comm comm, const Part& part, double tol, bool lsq, std::vector<double>& psi_on_root)
{
    mpi::hypre_system hs(comm, part);
    mpi::boomeramg_params prm;
    solver::solve_report rep;
    if (lsq) {
        mpi::gmres_stopping stop;
        stop.tolerance = tol;
        rep = mpi::boomeramg_flexgmres(hs, prm, stop);
    } else {
        mpi::pcg_stopping stop;
        stop.tolerance = tol;
        rep = mpi::boomeramg_pcg(hs, prm, stop);
    }
    CHECK(rep.status == solver::solve_status::converged);
    CHECK(rep.relative_residual <= tol);
    CHECK(static_cast<int>(rep.history.size()) == rep.iterations);
    psi_on_root = gather_values(comm, hs.solution_values());
    return rep.iterations;
}

/// solve_part on this rank's slab of the lattice.
template <int Dim>
int distributed_solve(MPI_Comm comm, std::int64_t np, double eta, double tol, bool lsq,
                      std::vector<double>& psi_on_root)
{
    const auto s = with_operator<Dim>(lsq, [&](auto lap) {
        return mpi::assemble_lattice_slab<double, Dim>(np, size_of(comm), rank_of(comm), {eta, 5},
                                               scene::c2_trigonometric<double, Dim>{}, lap);
    });
    return solve_part(comm, s, tol, lsq, psi_on_root);
}

/// Runs solve(sub, s) on a communicator of the first s ranks, for s = 1 … ranks, while the
/// others wait: the (2D, 3D) iteration counts it returns at every rank count, in one run (as
/// rank 0, which is in every one, saw them).
template <class Solve>
std::pair<std::vector<int>, std::vector<int>> on_every_rank_count(Solve&& solve)
{
    const int ranks = size_of(MPI_COMM_WORLD), me = rank_of(MPI_COMM_WORLD);
    std::pair<std::vector<int>, std::vector<int>> its;
    for (int s = 1; s <= ranks; ++s) {
        MPI_Comm sub = MPI_COMM_NULL;
        MPI_Comm_split(MPI_COMM_WORLD, me < s ? 0 : MPI_UNDEFINED, me, &sub);
        std::pair<int, int> counts{0, 0};
        if (sub != MPI_COMM_NULL) {
            counts = solve(sub, s);
            MPI_Comm_free(&sub);
        }
        its.first.push_back(counts.first);
        its.second.push_back(counts.second);
    }
    return its;
}

/// Iteration counts within ±1 across the rank counts (checked on rank 0).
void check_iteration_spread(const std::pair<std::vector<int>, std::vector<int>>& its, const std::string& what)
{
    if (rank_of(MPI_COMM_WORLD) != 0) return;
    INFO(what << ": iterations 2D " << Catch::Detail::stringify(its.first) << ", 3D "
              << Catch::Detail::stringify(its.second));
    for (const auto* v : {&its.first, &its.second})
        CHECK(*std::max_element(v->begin(), v->end()) - *std::min_element(v->begin(), v->end()) <= 1);
}

/// A user layout on a domain other than the unit square or cube: in 2D the L-shaped
/// [0, 2] × [0, 1] without (1, 2] × (0.5, 1], in 3D the box [0, 1.5] × [0, 1] × [0, 0.5]; the
/// lattice points of spacing 1/m inside, those on the boundary fixed (Dirichlet), every
/// seventh free particle a sensor, the others moved by canonical disorder.
template <int Dim>
sph::particle_set<double, Dim> non_square_layout(int m, double eta, bool far_wall = false)
{
    typename sph::particle_set<double, Dim>::coordinates_type x;
    std::vector<bool> boundary, sensor;
    const double dx = 1.0 / m;
    int free_count = 0;
    auto add = [&](std::array<int, Dim> i, bool wall) {
        for (std::size_t a = 0; a < Dim; ++a) x[a].push_back(i[a] * dx);
        boundary.push_back(wall);
        sensor.push_back(!wall && free_count++ % 7 == 0);
    };
    if constexpr (Dim == 2) {
        const int half = m / 2;
        for (int j = 0; j <= m; ++j)
            for (int i = 0; i <= 2 * m; ++i) {
                if (i > m && j > half) continue; // the notch
                add({i, j}, i == 0 || j == 0 || i == 2 * m || j == m || (i == m && j >= half) || (j == half && i >= m));
            }
    } else {
        const int nx = 3 * m / 2, ny = m, nz = m / 2;
        for (int k = 0; k <= nz; ++k)
            for (int j = 0; j <= ny; ++j)
                for (int i = 0; i <= nx; ++i) add({i, j, k}, i == 0 || j == 0 || k == 0 || i == nx || j == ny || k == nz);
    }
    // One wall particle far away, with no neighbour: it stretches the bounding box (100 m
    // cells along x), so the serial cell list widens its cells and the curve fills a sliver of
    // its cube; the ranks must still bin and balance as the whole layout does.
    if (far_wall) {
        std::array<int, Dim> far{};
        far.fill(m / 2);
        far[0] = 100 * m;
        add(far, true);
    }
    sph::particle_set<double, Dim> p(std::move(x), std::move(boundary), dx, std::move(sensor));
    sph::apply_canonical_disorder(p, {eta, 5});
    return p;
}

/// Ψ = sin(2x) e^y (cos z in 3D), Dirichlet values from Ψ.
template <int Dim>
scene::function_scene<double, Dim> non_square_scene()
{
    if constexpr (Dim == 2) {
        auto psi = [](double x, double y) { return std::sin(2 * x) * std::exp(y); };
        return {"sin(2x) e^y", [psi](double x, double y) { return -3 * psi(x, y); }, psi, psi};
    } else {
        auto psi = [](double x, double y, double z) { return std::sin(2 * x) * std::exp(y) * std::cos(z); };
        return {"sin(2x) e^y cos(z)", [psi](double x, double y, double z) { return -4 * psi(x, y, z); }, psi, psi};
    }
}

/// The layout's particles i with i mod ranks = rank, and their indices: a share that is not
/// compact, so the partition has to move nearly every particle.
template <int Dim>
sph::particle_set<double, Dim> strided_share(const sph::particle_set<double, Dim>& whole, int ranks, int rank,
                                             std::vector<std::int64_t>& ids)
{
    typename sph::particle_set<double, Dim>::coordinates_type x;
    std::vector<bool> boundary, sensor;
    ids.clear();
    for (std::size_t i = static_cast<std::size_t>(rank); i < whole.size(); i += static_cast<std::size_t>(ranks)) {
        for (std::size_t a = 0; a < Dim; ++a) x[a].push_back(whole.coordinate(static_cast<int>(a))[i]);
        boundary.push_back(whole.is_boundary(i));
        sensor.push_back(whole.is_sensor(i));
        ids.push_back(static_cast<std::int64_t>(i));
    }
    return sph::particle_set<double, Dim>(std::move(x), std::move(boundary), whole.spacing(), std::move(sensor));
}

/// The partitioned system of the non-square layout on the ranks of `comm`.
template <int Dim, class Laplacian>
auto partition_non_square(MPI_Comm comm, double eta, Laplacian lap, bool far_wall = false)
{
    const auto whole = non_square_layout<Dim>(Dim == 2 ? 16 : 8, eta, far_wall);
    std::vector<std::int64_t> ids;
    const auto mine = strided_share(whole, size_of(comm), rank_of(comm), ids);
    return mpi::assemble_partitioned<double, Dim>(comm, mine, ids, non_square_scene<Dim>(), lap);
}

/// The original index of each global row, gathered on rank 0 in row order.
template <class Part>
std::vector<std::int64_t> row_ids(MPI_Comm comm, const Part& part)
{
    std::vector<double> mine;
    for (std::int64_t r = 0; r < part.owned_rows(); ++r)
        mine.push_back(static_cast<double>(part.original_index[part.local.particle_of_unknown[static_cast<std::size_t>(part.owned_unknown(r))]]));
    const auto all = gather_values(comm, mine);
    return {all.begin(), all.end()};
}

/// The serial unknown of each global row, from its original index; every serial unknown once.
template <class System>
std::vector<std::int32_t> serial_rows(const System& serial, const std::vector<std::int64_t>& ids)
{
    std::vector<std::int32_t> rows(ids.size());
    std::vector<int> seen(static_cast<std::size_t>(serial.unknowns()), 0);
    for (std::size_t g = 0; g < ids.size(); ++g) {
        rows[g] = serial.unknown_of_particle[static_cast<std::size_t>(ids[g])];
        REQUIRE(rows[g] >= 0);
        ++seen[static_cast<std::size_t>(rows[g])];
    }
    CHECK(std::count(seen.begin(), seen.end(), 1) == serial.unknowns());
    return rows;
}

template <int Dim, class Laplacian>
void check_partitioned_matrix(MPI_Comm comm, double eta, Laplacian lap, bool far_wall = false)
{
    const int ranks = size_of(comm);
    const auto whole = non_square_layout<Dim>(Dim == 2 ? 16 : 8, eta, far_wall);
    const auto part = partition_non_square<Dim>(comm, eta, lap, far_wall);
    // Each local particle is the layout's particle of its index, bit for bit.
    std::size_t wrong = 0;
    for (std::size_t p = 0; p < part.particles.size(); ++p) {
        const auto i = static_cast<std::size_t>(part.original_index[p]);
        wrong += part.particles.point(p) == whole.point(i) && part.particles.is_boundary(p) == whole.is_boundary(i) &&
                         part.particles.is_sensor(p) == whole.is_sensor(i)
                     ? 0
                     : 1;
    }
    CHECK(wrong == 0);
    const mpi::hypre_system hs(comm, part);
    const auto m = gather_parcsr(comm, hs);
    std::vector<double> b_mine;
    for (std::int64_t r = 0; r < part.owned_rows(); ++r) b_mine.push_back(part.local.rhs[static_cast<std::size_t>(part.owned_unknown(r))]);
    const auto b = gather_values(comm, b_mine);
    const auto ids = row_ids(comm, part);
    const auto rows_per_rank = gather_values(comm, {static_cast<double>(part.owned_rows())});
    if (rank_of(comm) != 0) return;

    const auto serial = sph::assemble_poisson(whole, non_square_scene<Dim>(), lap);
    const auto& a = serial.matrix;
    REQUIRE(ids.size() == static_cast<std::size_t>(a.rows()));
    const auto to_serial = serial_rows(serial, ids);
    REQUIRE(m.vals.size() == static_cast<std::size_t>(a.nonzeros()));
    std::size_t mismatches = 0;
    for (std::size_t k = 0; k < m.vals.size(); ++k) {
        const auto i = to_serial[static_cast<std::size_t>(m.rows[k])], j = to_serial[static_cast<std::size_t>(m.cols[k])];
        const auto first = a.col_idx().begin() + a.row_ptr()[i], last = a.col_idx().begin() + a.row_ptr()[i + 1];
        const auto at = std::lower_bound(first, last, j);
        mismatches += at != last && *at == j && a.values()[static_cast<std::size_t>(at - a.col_idx().begin())] == m.vals[k] ? 0 : 1;
    }
    CHECK(mismatches == 0); // entry by entry, to the last bit
    std::size_t b_wrong = 0;
    for (std::size_t g = 0; g < b.size(); ++g) b_wrong += b[g] == serial.rhs[static_cast<std::size_t>(to_serial[g])] ? 0 : 1;
    CHECK(b_wrong == 0);
    // Balanced by unknowns along the curve, to within a few cells.
    const double share = static_cast<double>(a.rows()) / ranks;
    for (double r : rows_per_rank) CHECK(std::abs(r - share) <= 0.25 * share);
}

double relative_difference(const std::vector<double>& x, const std::vector<double>& ref)
{
    double d = 0.0, r = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) d = std::max(d, std::abs(x[i] - ref[i])), r = std::max(r, std::abs(ref[i]));
    return d / r;
}

} // namespace

TEST_CASE("hypre's distributed matrix, gathered, is the serial matrix entry by entry", "[mpi]")
{
    using q2 = sph::quintic_spline<double, 2>;
    using q3 = sph::quintic_spline<double, 3>;
    for (double eta : {0.0, 0.499999}) {
        check_distributed_matrix<2>(MPI_COMM_WORLD, 16, eta, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
        check_distributed_matrix<2>(MPI_COMM_WORLD, 16, eta, sph::least_squares_laplacian<q2>({1.0, 1e-10}));
        check_distributed_matrix<3>(MPI_COMM_WORLD, 8, eta, sph::brookshaw_laplacian<q3>({1.0, 0.0}));
        check_distributed_matrix<3>(MPI_COMM_WORLD, 8, eta, sph::least_squares_laplacian<q3>({1.0, 1e-10}));
    }
}

TEST_CASE("BoomerAMG over the ranks gives the serial solution, with the same iterations at every rank count", "[mpi]")
{
    const int me = rank_of(MPI_COMM_WORLD);
    for (bool lsq : {false, true})
        for (double eta : {0.0, 0.499999}) {
            std::vector<double> ref2, ref3;
            if (me == 0) ref2 = serial_solution<2>(32, eta, lsq), ref3 = serial_solution<3>(12, eta, lsq);
            const auto its = on_every_rank_count([&](MPI_Comm sub, int s) {
                std::vector<double> psi2, psi3;
                const int i2 = distributed_solve<2>(sub, 32, eta, 1e-11, lsq, psi2);
                const int i3 = distributed_solve<3>(sub, 12, eta, 1e-11, lsq, psi3);
                if (me == 0) {
                    INFO("ranks " << s << ", eta " << eta << (lsq ? ", least squares" : ", Brookshaw"));
                    CHECK(relative_difference(psi2, ref2) <= 1e-7);
                    CHECK(relative_difference(psi3, ref3) <= 1e-7);
                }
                return std::make_pair(i2, i3);
            });
            check_iteration_spread(its, std::string(lsq ? "least squares" : "Brookshaw") + ", eta " + std::to_string(eta));
        }
}

TEST_CASE("a user layout on a non-square domain, partitioned along the curve: the serial matrix and solution",
          "[mpi]")
{
    using q2 = sph::quintic_spline<double, 2>;
    using q3 = sph::quintic_spline<double, 3>;
    for (double eta : {0.0, 0.499999}) {
        check_partitioned_matrix<2>(MPI_COMM_WORLD, eta, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
        check_partitioned_matrix<2>(MPI_COMM_WORLD, eta, sph::least_squares_laplacian<q2>({1.0, 1e-10}));
        check_partitioned_matrix<3>(MPI_COMM_WORLD, eta, sph::brookshaw_laplacian<q3>({1.0, 0.0}));
        check_partitioned_matrix<3>(MPI_COMM_WORLD, eta, sph::least_squares_laplacian<q3>({1.0, 1e-10}));
    }
    // A far wall particle: the serial cells widen, and the ranks follow. (2D only: in 3D the
    // 2^22-bin histogram of so empty a box is too coarse to balance 585 particles over 3 ranks.)
    check_partitioned_matrix<2>(MPI_COMM_WORLD, 0.499999, sph::least_squares_laplacian<q2>({1.0, 1e-10}), true);
    check_partitioned_matrix<2>(MPI_COMM_WORLD, 0.499999, sph::brookshaw_laplacian<q2>({1.0, 0.0}), true);
    const int me = rank_of(MPI_COMM_WORLD);
    const double eta = 0.499999;
    for (bool lsq : {false, true}) {
        auto solve_on = [&](auto dim, MPI_Comm comm, std::vector<double>& psi, std::vector<std::int64_t>& ids) {
            constexpr int Dim = decltype(dim)::value;
            const auto part = with_operator<Dim>(lsq, [&](auto lap) { return partition_non_square<Dim>(comm, eta, lap); });
            ids = row_ids(comm, part);
            return solve_part(comm, part, 1e-11, lsq, psi);
        };
        auto reference = [&](auto dim) {
            constexpr int Dim = decltype(dim)::value;
            const auto whole = non_square_layout<Dim>(Dim == 2 ? 16 : 8, eta);
            const auto sys = with_operator<Dim>(lsq, [&](auto lap) { return sph::assemble_poisson(whole, non_square_scene<Dim>(), lap); });
            return std::make_pair(sys.unknown_of_particle, reference_solution(sys, lsq));
        };
        std::pair<std::vector<std::int32_t>, std::vector<double>> ref2, ref3;
        if (me == 0) ref2 = reference(std::integral_constant<int, 2>{}), ref3 = reference(std::integral_constant<int, 3>{});
        // The distributed rows in the serial unknowns' order.
        auto in_serial_order = [](const std::vector<double>& psi, const std::vector<std::int64_t>& ids,
                                  const std::vector<std::int32_t>& unknown_of_particle) {
            std::vector<double> x(psi.size());
            for (std::size_t g = 0; g < psi.size(); ++g)
                x[static_cast<std::size_t>(unknown_of_particle[static_cast<std::size_t>(ids[g])])] = psi[g];
            return x;
        };
        const auto its = on_every_rank_count([&](MPI_Comm sub, int s) {
            std::vector<double> psi2, psi3;
            std::vector<std::int64_t> ids2, ids3;
            const int i2 = solve_on(std::integral_constant<int, 2>{}, sub, psi2, ids2);
            const int i3 = solve_on(std::integral_constant<int, 3>{}, sub, psi3, ids3);
            if (me == 0) {
                INFO("ranks " << s << (lsq ? ", least squares" : ", Brookshaw"));
                // CHECK, not REQUIRE: the other ranks go on into collective calls.
                CHECK(psi2.size() == ref2.second.size());
                CHECK(psi3.size() == ref3.second.size());
                if (psi2.size() == ref2.second.size())
                    CHECK(relative_difference(in_serial_order(psi2, ids2, ref2.first), ref2.second) <= 1e-7);
                if (psi3.size() == ref3.second.size())
                    CHECK(relative_difference(in_serial_order(psi3, ids3, ref3.first), ref3.second) <= 1e-7);
            }
            return std::make_pair(i2, i3);
        });
        check_iteration_spread(its, std::string("user layout, ") + (lsq ? "least squares" : "Brookshaw"));
    }
}

TEST_CASE("a partitioned layout refuses bad input on every rank with the same named error", "[mpi]")
{
    const int ranks = size_of(MPI_COMM_WORLD), me = rank_of(MPI_COMM_WORLD);
    using q2 = sph::quintic_spline<double, 2>;
    const auto whole = non_square_layout<2>(16, 0.2);
    std::vector<std::int64_t> ids;
    const auto mine = strided_share(whole, ranks, me, ids);
    const auto sc = non_square_scene<2>();
    const sph::brookshaw_laplacian<q2> lap({1.0, 0.0});
    // Too few ids on the last rank only.
    auto short_ids = [&] {
        auto cut = ids;
        if (me == ranks - 1) cut.pop_back();
        (void)mpi::assemble_partitioned<double, 2>(MPI_COMM_WORLD, mine, cut, sc, lap);
    };
    CHECK_THROWS_AS(short_ids(), invalid_parameter);
    CHECK_THROWS_WITH(short_ids(), Catch::Contains("rank " + std::to_string(ranks - 1) + ": assemble_partitioned: ") &&
                                       Catch::Contains(" ids for ") && Catch::Contains("expected one per particle"));
    // Ids from every rank but the last, whose particles would then take default ids.
    if (ranks > 1) {
        auto some_ids = [&] {
            (void)mpi::assemble_partitioned<double, 2>(MPI_COMM_WORLD, mine, me == ranks - 1 ? std::vector<std::int64_t>{} : ids,
                                               sc, lap);
        };
        CHECK_THROWS_WITH(some_ids(), Catch::Contains("rank " + std::to_string(ranks - 1) + ": assemble_partitioned: no ids for"));
    }
    // An id outside the layout.
    auto outside = [&] {
        auto bad = ids;
        if (me == 0) bad[0] = static_cast<std::int64_t>(whole.size());
        (void)mpi::assemble_partitioned<double, 2>(MPI_COMM_WORLD, mine, bad, sc, lap);
    };
    CHECK_THROWS_AS(outside(), invalid_parameter);
    CHECK_THROWS_WITH(outside(), Catch::Contains("is " + std::to_string(whole.size()) + ", expected 0 <= id < " +
                                                 std::to_string(whole.size())));
    // One id given twice (rank 0's first particle takes its second's id): the two particles need
    // not end on one rank, so the check cannot rest on the partition.
    auto twice = [&] {
        auto dup = ids;
        if (me == 0) dup[0] = dup[1];
        (void)mpi::assemble_partitioned<double, 2>(MPI_COMM_WORLD, mine, dup, sc, lap);
    };
    CHECK_THROWS_AS(twice(), invalid_particles);
    // rank 0 holds particles 0, ranks, 2 ranks, ...: its second id, ranks, is the one given twice
    CHECK_THROWS_WITH(twice(), Catch::Contains("id " + std::to_string(ranks) + " is given to two particles"));
    // Spacings that differ between ranks.
    if (ranks > 1) {
        auto other_spacing = [&] {
            const sph::particle_set<double, 2> odd(mine.x(), mine.y(), std::vector<bool>(mine.size(), false),
                                                   me == 1 ? 0.5 : mine.spacing());
            (void)mpi::assemble_partitioned<double, 2>(MPI_COMM_WORLD, odd, ids, sc, lap);
        };
        CHECK_THROWS_WITH(other_spacing(), Catch::Contains("the ranks' spacings differ"));
    }
    // A layout with no free particle.
    auto all_fixed = [&] {
        const sph::particle_set<double, 2> walls(mine.x(), mine.y(), std::vector<bool>(mine.size(), true), mine.spacing());
        (void)mpi::assemble_partitioned<double, 2>(MPI_COMM_WORLD, walls, ids, sc, lap);
    };
    CHECK_THROWS_WITH(all_fixed(), Catch::Contains("no free one"));
}

TEST_CASE("bad input fails on every rank with the same named error, never a hang", "[mpi]")
{
    const int ranks = size_of(MPI_COMM_WORLD), me = rank_of(MPI_COMM_WORLD);
    using q2 = sph::quintic_spline<double, 2>;
    const scene::c1_polynomial<double, 2> scene;
    // The same bad value on every rank: each refuses it before any collective call.
    auto bad_eta = [&] {
        mpi::collectively(MPI_COMM_WORLD, [&] {
            (void)mpi::assemble_lattice_slab<double, 2>(16, ranks, me, {0.5, 1}, scene, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
        });
    };
    CHECK_THROWS_AS(bad_eta(), invalid_parameter);
    CHECK_THROWS_WITH(bad_eta(), Catch::Contains("rank 0: canonical disorder: eta = 0.5"));
    // More ranks than interior layers (np = 2 has one).
    if (ranks > 1) {
        auto too_many = [&] {
            mpi::collectively(MPI_COMM_WORLD, [&] {
                (void)mpi::assemble_lattice_slab<double, 2>(2, ranks, me, {0.0, 1}, scene,
                                                    sph::brookshaw_laplacian<q2>({1.0, 0.0}));
            });
        };
        CHECK_THROWS_WITH(too_many(), Catch::Contains("expected at most np - 1 = 1"));
    }
    // A failure on one rank only (the last): every rank throws the same error, of its type.
    auto one_rank = [&] {
        mpi::collectively(MPI_COMM_WORLD, [&] {
            if (me == ranks - 1) throw invalid_particles("particle 3 is NaN");
        });
    };
    CHECK_THROWS_AS(one_rank(), invalid_particles);
    CHECK_THROWS_WITH(one_rank(), "rank " + std::to_string(ranks - 1) + ": particle 3 is NaN");
    // Bad solver parameters, refused before hypre sees them.
    const auto s = mpi::assemble_lattice_slab<double, 2>(16, ranks, me, {0.0, 1}, scene, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
    mpi::hypre_system hs(MPI_COMM_WORLD, s);
    mpi::boomeramg_params prm;
    prm.theta = 1.5;
    CHECK_THROWS_WITH(mpi::boomeramg_pcg(hs, prm), Catch::Contains("theta = 1.5"));
    mpi::pcg_stopping stop;
    stop.max_iterations = 0;
    CHECK_THROWS_WITH(mpi::boomeramg_pcg(hs, {}, stop), Catch::Contains("max_iterations = 0"));
    // The iteration limit is a status with its history, not an error.
    stop.max_iterations = 2;
    stop.tolerance = 1e-14;
    const auto rep = mpi::boomeramg_pcg(hs, {}, stop);
    CHECK(rep.status == solver::solve_status::max_iterations);
    CHECK(rep.iterations == 2);
    CHECK(rep.history.size() == 2);
    CHECK(rep.history[1] < rep.history[0]);
    mpi::gmres_stopping gstop;
    gstop.restart = 0;
    CHECK_THROWS_WITH(mpi::boomeramg_flexgmres(hs, {}, gstop), Catch::Contains("restart = 0"));
    gstop.restart = 30;
    gstop.max_iterations = 2;
    gstop.tolerance = 1e-14;
    const auto grep = mpi::boomeramg_flexgmres(hs, {}, gstop);
    CHECK(grep.status == solver::solve_status::max_iterations);
    CHECK(grep.iterations == 2);
    CHECK(grep.history.size() == 2);
}

int main(int argc, char** argv)
{
    MPI_Init(&argc, &argv);
    HYPRE_Init();
    int rc = 0;
    {
        Catch::Session session;
        rc = session.run(argc, argv);
    }
    int worst = 0;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    HYPRE_Finalize();
    MPI_Finalize();
    return worst;
}
