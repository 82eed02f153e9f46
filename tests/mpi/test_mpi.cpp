// The distributed system and solve, run under mpiexec with 1, 2 and 3 ranks: hypre's matrix,
// read back row by row and gathered, is the serial assemble_poisson matrix; BoomerAMG-PCG's
// (Brookshaw) and BoomerAMG-FlexGMRES's (least squares) solutions are the serial sphaml ones; iteration counts agree across rank counts; bad input
// fails on every rank with the same named error, never a hang.

#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <mpi.h>

#include <HYPRE_parcsr_mv.h>
#include <HYPRE_utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <sphaml/mpi/boomeramg_solver.hpp>
#include <sphaml/mpi/collective.hpp>
#include <sphaml/mpi/hypre_system.hpp>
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
    const auto s = mpi::assemble_lattice_slab<Dim>(np, size_of(comm), rank_of(comm), {eta, 5}, scene, lap);
    const mpi::hypre_system hs(comm, s);
    const auto m = gather_parcsr(comm, hs);
    std::vector<double> b_mine(static_cast<std::size_t>(hs.rows()));
    for (std::size_t r = 0; r < b_mine.size(); ++r) b_mine[r] = s.local.rhs[static_cast<std::size_t>(s.owned_begin) + r];
    const auto b = gather_values(comm, b_mine);
    if (rank_of(comm) != 0) return;

    auto whole = sph::make_uniform_lattice<Dim, double>(np);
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
    using kernel = sph::quintic_spline<Dim, double>;
    return lsq ? assemble(sph::least_squares_laplacian<kernel>({1.0, 1e-10}))
               : assemble(sph::brookshaw_laplacian<kernel>({1.0, 0.0}));
}

/// The serial reference, far below 1e-7: sphaml's AML-CG (symmetric Gauss–Seidel V(2,2)) for
/// Brookshaw, AML-GMRES (Gauss–Seidel V(2,2)) for least squares.
template <int Dim>
std::vector<double> serial_solution(std::int64_t np, double eta, bool lsq)
{
    auto whole = sph::make_uniform_lattice<Dim, double>(np);
    sph::apply_canonical_disorder(whole, {eta, 5});
    const auto sys = with_operator<Dim>(lsq, [&](auto lap) {
        return sph::assemble_poisson(whole, scene::c2_trigonometric<double, Dim>{}, lap);
    });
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
    REQUIRE(rep.converged());
    return psi;
}

/// BoomerAMG-PCG (Brookshaw) or BoomerAMG-FlexGMRES (least squares) on the ranks of `comm`:
/// its iterations, and the solution on rank 0.
template <int Dim>
int distributed_solve(MPI_Comm comm, std::int64_t np, double eta, double tol, bool lsq,
                      std::vector<double>& psi_on_root)
{
    const auto s = with_operator<Dim>(lsq, [&](auto lap) {
        return mpi::assemble_lattice_slab<Dim>(np, size_of(comm), rank_of(comm), {eta, 5},
                                               scene::c2_trigonometric<double, Dim>{}, lap);
    });
    mpi::hypre_system hs(comm, s);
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

double relative_difference(const std::vector<double>& x, const std::vector<double>& ref)
{
    double d = 0.0, r = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) d = std::max(d, std::abs(x[i] - ref[i])), r = std::max(r, std::abs(ref[i]));
    return d / r;
}

} // namespace

TEST_CASE("hypre's distributed matrix, gathered, is the serial matrix entry by entry", "[mpi]")
{
    using q2 = sph::quintic_spline<2, double>;
    using q3 = sph::quintic_spline<3, double>;
    for (double eta : {0.0, 0.499999}) {
        check_distributed_matrix<2>(MPI_COMM_WORLD, 16, eta, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
        check_distributed_matrix<2>(MPI_COMM_WORLD, 16, eta, sph::least_squares_laplacian<q2>({1.0, 1e-10}));
        check_distributed_matrix<3>(MPI_COMM_WORLD, 8, eta, sph::brookshaw_laplacian<q3>({1.0, 0.0}));
        check_distributed_matrix<3>(MPI_COMM_WORLD, 8, eta, sph::least_squares_laplacian<q3>({1.0, 1e-10}));
    }
}

TEST_CASE("BoomerAMG over the ranks gives the serial solution, with the same iterations at every rank count", "[mpi]")
{
    const int ranks = size_of(MPI_COMM_WORLD), me = rank_of(MPI_COMM_WORLD);
    for (bool lsq : {false, true})
        for (double eta : {0.0, 0.499999}) {
            std::vector<double> ref2, ref3;
            if (me == 0) ref2 = serial_solution<2>(32, eta, lsq), ref3 = serial_solution<3>(12, eta, lsq);
            // The first s ranks solve alone, for s = 1 … ranks: the iteration counts of every
            // rank count, in one run.
            std::vector<int> its2, its3;
            for (int s = 1; s <= ranks; ++s) {
                MPI_Comm sub = MPI_COMM_NULL;
                MPI_Comm_split(MPI_COMM_WORLD, me < s ? 0 : MPI_UNDEFINED, me, &sub);
                int i2 = 0, i3 = 0;
                if (sub != MPI_COMM_NULL) {
                    std::vector<double> psi2, psi3;
                    i2 = distributed_solve<2>(sub, 32, eta, 1e-11, lsq, psi2);
                    i3 = distributed_solve<3>(sub, 12, eta, 1e-11, lsq, psi3);
                    if (me == 0) {
                        INFO("ranks " << s << ", eta " << eta << (lsq ? ", least squares" : ", Brookshaw"));
                        CHECK(relative_difference(psi2, ref2) <= 1e-7);
                        CHECK(relative_difference(psi3, ref3) <= 1e-7);
                    }
                    MPI_Comm_free(&sub);
                }
                its2.push_back(i2);
                its3.push_back(i3);
            }
            if (me == 0) {
                INFO((lsq ? "least squares" : "Brookshaw") << ", eta " << eta << ": iterations 2D "
                     << Catch::Detail::stringify(its2) << ", 3D " << Catch::Detail::stringify(its3));
                CHECK(*std::max_element(its2.begin(), its2.end()) - *std::min_element(its2.begin(), its2.end()) <= 1);
                CHECK(*std::max_element(its3.begin(), its3.end()) - *std::min_element(its3.begin(), its3.end()) <= 1);
            }
        }
}

TEST_CASE("bad input fails on every rank with the same named error, never a hang", "[mpi]")
{
    const int ranks = size_of(MPI_COMM_WORLD), me = rank_of(MPI_COMM_WORLD);
    using q2 = sph::quintic_spline<2, double>;
    const scene::c1_polynomial<double, 2> scene;
    // The same bad value on every rank: each refuses it before any collective call.
    auto bad_eta = [&] {
        mpi::collectively(MPI_COMM_WORLD, [&] {
            (void)mpi::assemble_lattice_slab<2>(16, ranks, me, {0.5, 1}, scene, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
        });
    };
    CHECK_THROWS_AS(bad_eta(), invalid_parameter);
    CHECK_THROWS_WITH(bad_eta(), Catch::Contains("rank 0: canonical disorder: eta = 0.5"));
    // More ranks than interior layers (np = 2 has one).
    if (ranks > 1) {
        auto too_many = [&] {
            mpi::collectively(MPI_COMM_WORLD, [&] {
                (void)mpi::assemble_lattice_slab<2>(2, ranks, me, {0.0, 1}, scene,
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
    const auto s = mpi::assemble_lattice_slab<2>(16, ranks, me, {0.0, 1}, scene, sph::brookshaw_laplacian<q2>({1.0, 0.0}));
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
