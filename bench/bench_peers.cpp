// sphaml-bench-peers: the same SPH Poisson system (C1 scene, Brookshaw operator, quintic
// spline, kappa = 1; uniform and disordered particles; unit square, or unit cube with --dim 3)
// solved to ||b - Ax||/||b|| < 1e-8 by
//   sphaml   AML V(2,2) and K(2,2) stand-alone and AML-CG (symmetric Gauss-Seidel), hierarchy
//            defaults; AML-CG V(1,1) with hybrid Gauss-Seidel on the fast hierarchy (HMIS,
//            extended+i) and on the default one (RS, standard interpolation)
//   hypre    (a) BoomerAMG stand-alone with settings matched to sphaml's AML
//            (b) PCG preconditioned by BoomerAMG with hypre's defaults
//            (c) as (b) with one level of aggressive coarsening
//   Eigen    ConjugateGradient with IncompleteCholesky and with the diagonal preconditioner
// For every solver: setup and solve time (medians of the repetitions), iterations, the final
// TRUE relative residual computed here with sphaml's SpMV on sphaml's matrix, the operator
// complexity, and every time as a multiple of one SpMV with the same matrix timed in the same
// run. Markdown on stdout, progress on stderr, optionally JSON (--json FILE, written to a
// temporary name and renamed).
//
// Self-check on every run: the matrix and right-hand side handed to hypre are read back from
// the ParCSR object and compared with sphaml's entry by entry (and Eigen's copy likewise); any
// difference ends the run with a message naming the entry and exit code 1.
//
// hypre is driven through MPI with one rank (MPI_COMM_WORLD). Exit codes: 0 done, 1 self-check
// failure or other error, 2 bad options.

#include <mpi.h>
#include <omp.h>
#include <sched.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_config.h>
#include <HYPRE_parcsr_ls.h>
#include <HYPRE_parcsr_mv.h>
#include <HYPRE_utilities.h>
// Internal header: the hypre_ParAMGData layout, read for the level matrices (operator
// complexity) and to print the BoomerAMG parameters actually in effect.
#include <_hypre_parcsr_ls.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "case_runner.hpp"
#include "cli_common.hpp"
#include "json_writer.hpp"

#include "sphaml_git_revision.h" // SPHAML_GIT_REVISION, written at every build

namespace {

using matrix_t = sphaml::sparse::csr_matrix<double, std::int32_t>;
using sphaml_tools::json_object;

static_assert(sizeof(HYPRE_Int) == sizeof(std::int32_t), "expected hypre with 32-bit HYPRE_Int");
static_assert(sizeof(HYPRE_BigInt) == sizeof(std::int32_t), "expected hypre without HYPRE_BIGINT / MIXEDINT");
static_assert(sizeof(HYPRE_Complex) == sizeof(double) && sizeof(HYPRE_Real) == sizeof(double),
              "expected hypre with real double precision");

#ifdef HYPRE_USING_OPENMP
constexpr bool hypre_openmp = true;
#else
constexpr bool hypre_openmp = false;
#endif

/// The self-check found a difference between sphaml's matrix and a peer's copy.
struct self_check_failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct options {
    int dim = 2; // 2: unit square, 3: unit cube ((np+1)^3 particles)
    std::vector<std::int64_t> nps{256, 512, 1024, 2048}; // --dim 3 without --np: 32 64
    std::vector<double> etas{0.0, 0.499999};
    std::vector<int> threads{1, 2};
    int repetitions = 3;
    double tol = 1e-8;
    std::int64_t diag_max_np = 512;
    std::int64_t ic_max_np = 0; // 0: no limit
    double eigen_budget = 600.0;       // skip an Eigen run predicted to take longer (s)
    double eigen_repeat_budget = 20.0; // do not repeat an Eigen run whose first repetition took longer (s)
    int hypre_coarsen_type = 3;
    double spmv_min_seconds = 1.0;
    int spmv_min_samples = 21;
    std::vector<std::string> only; // run just these configurations (keys); empty: all
    std::string json;
    bool quiet = false;
    bool inject_mismatch = false;
};

// ------------------------------------------------------------------ small utilities

double median(std::vector<double> v)
{
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string fmt(const char* f, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string seconds_text(double s)
{
    if (!std::isfinite(s)) return "—";
    if (s >= 100.0) return fmt("%.0f", s);
    if (s >= 10.0) return fmt("%.1f", s);
    if (s >= 1.0) return fmt("%.2f", s);
    return fmt("%.3g", s);
}

std::string multiple_text(double m)
{
    if (!std::isfinite(m)) return "—";
    return m >= 100.0 ? fmt("%.0f", m) : fmt("%.1f", m);
}

std::string load_average()
{
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

int cpus_allowed()
{
    cpu_set_t s;
    CPU_ZERO(&s);
    if (sched_getaffinity(0, sizeof s, &s) != 0) return -1;
    return CPU_COUNT(&s);
}

double peak_rss_mib()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0; // Linux: KiB
}

double cpu_seconds()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double relative_residual(const matrix_t& a, const std::vector<double>& b, const std::vector<double>& x)
{
    std::vector<double> r;
    sphaml::sparse::residual(a, b, x, r);
    const double bn = sphaml::sparse::norm2(b);
    return bn > 0.0 ? sphaml::sparse::norm2(r) / bn : sphaml::sparse::norm2(r);
}

/// Median time of `op`, repeated at least min_samples times and for at least min_seconds
/// (capped at 1001 samples), after one untimed warm-up call.
double median_time(const std::function<void()>& op, int min_samples, double min_seconds)
{
    op();
    std::vector<double> t;
    sphaml::stopwatch total;
    while (static_cast<int>(t.size()) < min_samples || (total.seconds() < min_seconds && t.size() < 1001)) {
        sphaml::stopwatch c;
        op();
        t.push_back(c.seconds());
    }
    return median(t);
}

void hypre_call(HYPRE_Int err, const char* what)
{
    if (err == 0) return;
    // A solver that stops at its iteration limit flags HYPRE_ERROR_CONV; the run reports that
    // through its iterations and residual, so only other errors are fatal.
    if (HYPRE_CheckError(err, HYPRE_ERROR_CONV) && !(err & ~HYPRE_ERROR_CONV)) {
        HYPRE_ClearAllErrors();
        return;
    }
    char msg[256] = {};
    HYPRE_DescribeError(err, msg);
    HYPRE_ClearAllErrors();
    throw std::runtime_error(std::string("hypre: ") + what + " failed with error " + std::to_string(err) + " (" +
                             msg + ")");
}

// ------------------------------------------------------------------ results

struct solver_result {
    std::string key;   // json id
    std::string name;  // table label
    std::string family; // sphaml, hypre, eigen
    int threads = 1;   // OpenMP threads it ran with (hypre: 1, the serial build)
    bool skipped = false;
    std::string skip_reason;
    std::vector<double> setup_s, solve_s, total_s, cpu_s; // cpu_s: process CPU time of setup + solve
    std::vector<int> iterations;
    std::string status = "converged";
    double true_residual = 0.0;     // worst over the repetitions
    double reported_residual = 0.0; // what the solver itself says (last repetition)
    std::optional<double> operator_complexity;
    std::string complexity_note;
    int levels = 0;
    double spmv_unit_s = 0.0; // the SpMV its times are quoted in
    std::string note;
    int repetitions_skipped = 0; // repetitions left out by --eigen-repeat-budget
    // sphaml: C2's right-hand side solved after C1's with the same hierarchy (same particles, same matrix)
    std::vector<double> second_solve_s;
    std::vector<int> second_iterations;

    double setup() const { return median(setup_s); }
    double solve() const { return median(solve_s); }
    double total() const { return median(total_s); }
    /// Process CPU seconds per wall second over setup + solve: ~threads when the run had its
    /// cores, lower when other jobs took them.
    double cpu_per_wall() const { return median(cpu_s) / total(); }
    bool converged() const { return !skipped && status == "converged"; }
    std::string iterations_text() const
    {
        if (iterations.empty()) return "—";
        const auto [lo, hi] = std::minmax_element(iterations.begin(), iterations.end());
        return *lo == *hi ? std::to_string(*lo) : std::to_string(*lo) + "–" + std::to_string(*hi);
    }
    void add(double setup, double solve, int its, double true_res, double cpu)
    {
        cpu_s.push_back(cpu);
        setup_s.push_back(setup);
        solve_s.push_back(solve);
        total_s.push_back(setup + solve);
        iterations.push_back(its);
        true_residual = std::max(true_residual, true_res);
    }
};

struct case_block {
    std::int64_t np = 0;
    double eta = 0.0;
    std::int64_t n = 0, nnz = 0;
    double assemble_s = 0.0, hypre_ij_s = 0.0, check_s = 0.0, eigen_copy_s = 0.0;
    double hypre_spmv_s = 0.0;                 // HYPRE_ParCSRMatrixMatvec, serial
    double hypre_unit_s = 0.0;                 // sphaml's 1-thread SpMV timed with the hypre runs: their unit
    std::map<int, double> spmv_s;              // sphaml SpMV by thread count
    std::vector<solver_result> results;
    std::string load_before, load_after;
};

// ------------------------------------------------------------------ hypre

struct hypre_settings_seen {
    int coarsen_type = 0, measure_type = 0, interp_type = 0, p_max = 0, relax_order = 0, max_coarse = 0,
        max_levels = 0, agg_levels = 0, agg_interp_type = 0, num_paths = 0, agg_p_max = 0, cycle_type = 0;
    double strong_threshold = 0.0, max_row_sum = 0.0, trunc_factor = 0.0, agg_trunc_factor = 0.0;
    int relax[4] = {0, 0, 0, 0}, sweeps[4] = {0, 0, 0, 0};

    std::string text() const
    {
        std::ostringstream s;
        s << "CoarsenType " << coarsen_type << ", MeasureType " << measure_type << ", StrongThreshold "
          << strong_threshold << ", MaxRowSum " << max_row_sum << ", InterpType " << interp_type
          << ", PMaxElmts " << p_max << ", TruncFactor " << trunc_factor << ", AggNumLevels " << agg_levels;
        if (agg_levels > 0)
            s << " (AggInterpType " << agg_interp_type << ", NumPaths " << num_paths << ", AggPMaxElmts " << agg_p_max
              << ", AggTruncFactor " << agg_trunc_factor << ")";
        s << ", RelaxType down/up/coarsest " << relax[1] << "/" << relax[2] << "/" << relax[3]
          << ", sweeps down/up/coarsest " << sweeps[1] << "/" << sweeps[2] << "/" << sweeps[3] << ", RelaxOrder "
          << relax_order << ", CycleType " << cycle_type << ", MaxCoarseSize " << max_coarse << ", MaxLevels "
          << max_levels;
        return s.str();
    }
    json_object json() const
    {
        json_object j;
        j.add("coarsen_type", coarsen_type).add("measure_type", measure_type).add("strong_threshold", strong_threshold)
            .add("max_row_sum", max_row_sum).add("interp_type", interp_type).add("p_max_elmts", p_max)
            .add("trunc_factor", trunc_factor).add("agg_num_levels", agg_levels).add("agg_interp_type", agg_interp_type)
            .add("num_paths", num_paths).add("agg_p_max_elmts", agg_p_max).add("agg_trunc_factor", agg_trunc_factor)
            .add("relax_down", relax[1])
            .add("relax_up", relax[2]).add("relax_coarsest", relax[3]).add("sweeps_down", sweeps[1])
            .add("sweeps_up", sweeps[2]).add("sweeps_coarsest", sweeps[3]).add("relax_order", relax_order)
            .add("cycle_type", cycle_type).add("max_coarse_size", max_coarse).add("max_levels", max_levels);
        return j;
    }
};

hypre_settings_seen read_settings(HYPRE_Solver amg)
{
    auto* d = reinterpret_cast<hypre_ParAMGData*>(amg);
    hypre_settings_seen s;
    s.coarsen_type = hypre_ParAMGDataCoarsenType(d);
    s.measure_type = hypre_ParAMGDataMeasureType(d);
    s.interp_type = hypre_ParAMGDataInterpType(d);
    s.p_max = hypre_ParAMGDataPMaxElmts(d);
    s.relax_order = hypre_ParAMGDataRelaxOrder(d);
    s.max_coarse = hypre_ParAMGDataMaxCoarseSize(d);
    s.max_levels = hypre_ParAMGDataMaxLevels(d);
    s.agg_levels = hypre_ParAMGDataAggNumLevels(d);
    s.agg_interp_type = hypre_ParAMGDataAggInterpType(d);
    s.num_paths = hypre_ParAMGDataNumPaths(d);
    s.agg_p_max = hypre_ParAMGDataAggPMaxElmts(d);
    s.agg_trunc_factor = hypre_ParAMGDataAggTruncFactor(d);
    s.cycle_type = hypre_ParAMGDataCycleType(d);
    s.strong_threshold = hypre_ParAMGDataStrongThreshold(d);
    s.max_row_sum = hypre_ParAMGDataMaxRowSum(d);
    s.trunc_factor = hypre_ParAMGDataTruncFactor(d);
    const HYPRE_Int* rt = hypre_ParAMGDataGridRelaxType(d);
    const HYPRE_Int* ns = hypre_ParAMGDataNumGridSweeps(d);
    for (int k = 0; k < 4; ++k) {
        s.relax[k] = rt ? rt[k] : -1;
        s.sweeps[k] = ns ? ns[k] : -1;
    }
    return s;
}

/// Σ nnz over the levels / nnz of the finest, from the level matrices of a set-up BoomerAMG.
std::pair<double, int> hypre_operator_complexity(HYPRE_Solver amg)
{
    auto* d = reinterpret_cast<hypre_ParAMGData*>(amg);
    const int levels = hypre_ParAMGDataNumLevels(d);
    hypre_ParCSRMatrix** a = hypre_ParAMGDataAArray(d);
    double total = 0.0, finest = 0.0;
    for (int l = 0; l < levels; ++l) {
        const hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(a[l]);
        const hypre_CSRMatrix* offd = hypre_ParCSRMatrixOffd(a[l]);
        const double nnz = static_cast<double>(hypre_CSRMatrixI(diag)[hypre_CSRMatrixNumRows(diag)]) +
                           (offd && hypre_CSRMatrixI(offd) ? static_cast<double>(hypre_CSRMatrixI(offd)[hypre_CSRMatrixNumRows(offd)]) : 0.0);
        total += nnz;
        if (l == 0) finest = nnz;
    }
    return {finest > 0.0 ? total / finest : 0.0, levels};
}

/// The system in hypre's IJ form (one rank owns every row), with its ParCSR views.
class hypre_system {
public:
    hypre_system(const matrix_t& a, const std::vector<double>& b, bool inject_mismatch)
        : n_(a.rows())
    {
        const HYPRE_BigInt last = n_ - 1;
        std::vector<HYPRE_Int> sizes(static_cast<std::size_t>(n_)), zeros(static_cast<std::size_t>(n_), 0);
        for (std::int32_t i = 0; i < n_; ++i) sizes[i] = static_cast<HYPRE_Int>(a.row_ptr()[i + 1] - a.row_ptr()[i]);
        rows_.resize(static_cast<std::size_t>(n_));
        std::iota(rows_.begin(), rows_.end(), HYPRE_BigInt(0));
        hypre_call(HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, last, 0, last, &ij_a_), "IJMatrixCreate");
        hypre_call(HYPRE_IJMatrixSetObjectType(ij_a_, HYPRE_PARCSR), "IJMatrixSetObjectType");
        hypre_call(HYPRE_IJMatrixSetDiagOffdSizes(ij_a_, sizes.data(), zeros.data()), "IJMatrixSetDiagOffdSizes");
        hypre_call(HYPRE_IJMatrixInitialize(ij_a_), "IJMatrixInitialize");
        static_assert(sizeof(HYPRE_BigInt) == sizeof(std::int32_t));
        const auto* cols = reinterpret_cast<const HYPRE_BigInt*>(a.col_idx().data());
        std::vector<double> values;
        const double* vals = a.values().data();
        if (inject_mismatch) { // --inject-mismatch: hand hypre one wrong entry, to see the check fire
            values = a.values();
            const std::size_t k = static_cast<std::size_t>(a.row_ptr()[n_ / 2]);
            values[k] = std::nextafter(values[k], 0.0);
            vals = values.data();
        }
        hypre_call(HYPRE_IJMatrixSetValues(ij_a_, static_cast<HYPRE_Int>(n_), sizes.data(), rows_.data(), cols, vals),
                   "IJMatrixSetValues");
        hypre_call(HYPRE_IJMatrixAssemble(ij_a_), "IJMatrixAssemble");
        void* obj = nullptr;
        hypre_call(HYPRE_IJMatrixGetObject(ij_a_, &obj), "IJMatrixGetObject");
        a_ = static_cast<HYPRE_ParCSRMatrix>(obj);
        b_ = make_vector(b.data(), ij_b_);
        const std::vector<double> zero(static_cast<std::size_t>(n_), 0.0);
        x_ = make_vector(zero.data(), ij_x_);
        y_ = make_vector(zero.data(), ij_y_);
    }
    hypre_system(const hypre_system&) = delete;
    hypre_system& operator=(const hypre_system&) = delete;
    ~hypre_system()
    {
        HYPRE_IJVectorDestroy(ij_y_);
        HYPRE_IJVectorDestroy(ij_x_);
        HYPRE_IJVectorDestroy(ij_b_);
        HYPRE_IJMatrixDestroy(ij_a_);
    }

    HYPRE_ParCSRMatrix a() const { return a_; }
    HYPRE_ParVector b() const { return b_; }
    HYPRE_ParVector x() const { return x_; }

    void zero_x() { hypre_call(HYPRE_ParVectorSetConstantValues(x_, 0.0), "ParVectorSetConstantValues"); }
    std::vector<double> get_x() const
    {
        std::vector<double> x(static_cast<std::size_t>(n_));
        hypre_call(HYPRE_IJVectorGetValues(ij_x_, static_cast<HYPRE_Int>(n_), rows_.data(), x.data()), "IJVectorGetValues");
        return x;
    }
    /// y = A·1 with hypre's own matvec (timed as hypre's SpMV).
    void matvec()
    {
        hypre_call(HYPRE_ParCSRMatrixMatvec(1.0, a_, b_, 0.0, y_), "ParCSRMatrixMatvec");
    }

    /// Reads the matrix back row by row from the ParCSR object and the right-hand side from the
    /// IJ vector; throws self_check_failure at the first entry that differs from sphaml's.
    void check_against(const matrix_t& a, const std::vector<double>& b) const
    {
        HYPRE_BigInt m = 0, nc = 0;
        hypre_call(HYPRE_ParCSRMatrixGetDims(a_, &m, &nc), "ParCSRMatrixGetDims");
        if (m != n_ || nc != n_)
            throw self_check_failure("hypre holds a " + std::to_string(m) + " x " + std::to_string(nc) +
                                     " matrix, sphaml's is " + std::to_string(n_) + " x " + std::to_string(n_));
        std::vector<std::pair<HYPRE_BigInt, double>> row;
        for (std::int32_t i = 0; i < n_; ++i) {
            HYPRE_Int size = 0;
            HYPRE_BigInt* col = nullptr;
            HYPRE_Complex* val = nullptr;
            hypre_call(HYPRE_ParCSRMatrixGetRow(a_, i, &size, &col, &val), "ParCSRMatrixGetRow");
            row.assign(static_cast<std::size_t>(size), {});
            for (HYPRE_Int k = 0; k < size; ++k) row[static_cast<std::size_t>(k)] = {col[k], val[k]};
            hypre_call(HYPRE_ParCSRMatrixRestoreRow(a_, i, &size, &col, &val), "ParCSRMatrixRestoreRow");
            std::sort(row.begin(), row.end());
            const auto b0 = a.row_ptr()[i], e0 = a.row_ptr()[i + 1];
            if (static_cast<std::int64_t>(row.size()) != e0 - b0)
                throw self_check_failure("row " + std::to_string(i) + ": hypre holds " + std::to_string(row.size()) +
                                         " entries, sphaml " + std::to_string(e0 - b0));
            for (auto k = b0; k < e0; ++k) {
                const auto& [c, v] = row[static_cast<std::size_t>(k - b0)];
                if (c != a.col_idx()[k] || v != a.values()[k])
                    throw self_check_failure("entry " + std::to_string(k - b0) + " of row " + std::to_string(i) +
                                             ": hypre holds a(" + std::to_string(i) + ", " + std::to_string(c) +
                                             ") = " + fmt("%.17g", v) + ", sphaml a(" + std::to_string(i) + ", " +
                                             std::to_string(a.col_idx()[k]) + ") = " + fmt("%.17g", a.values()[k]));
            }
        }
        std::vector<double> hb(static_cast<std::size_t>(n_));
        hypre_call(HYPRE_IJVectorGetValues(ij_b_, static_cast<HYPRE_Int>(n_), rows_.data(), hb.data()), "IJVectorGetValues");
        for (std::int32_t i = 0; i < n_; ++i)
            if (hb[i] != b[i])
                throw self_check_failure("right-hand side entry " + std::to_string(i) + ": hypre holds " +
                                         fmt("%.17g", hb[i]) + ", sphaml " + fmt("%.17g", b[i]));
    }

private:
    HYPRE_ParVector make_vector(const double* values, HYPRE_IJVector& ij)
    {
        hypre_call(HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n_ - 1, &ij), "IJVectorCreate");
        hypre_call(HYPRE_IJVectorSetObjectType(ij, HYPRE_PARCSR), "IJVectorSetObjectType");
        hypre_call(HYPRE_IJVectorInitialize(ij), "IJVectorInitialize");
        hypre_call(HYPRE_IJVectorSetValues(ij, static_cast<HYPRE_Int>(n_), rows_.data(), values), "IJVectorSetValues");
        hypre_call(HYPRE_IJVectorAssemble(ij), "IJVectorAssemble");
        void* obj = nullptr;
        hypre_call(HYPRE_IJVectorGetObject(ij, &obj), "IJVectorGetObject");
        return static_cast<HYPRE_ParVector>(obj);
    }

    std::int32_t n_;
    std::vector<HYPRE_BigInt> rows_;
    HYPRE_IJMatrix ij_a_ = nullptr;
    HYPRE_IJVector ij_b_ = nullptr, ij_x_ = nullptr, ij_y_ = nullptr;
    HYPRE_ParCSRMatrix a_ = nullptr;
    HYPRE_ParVector b_ = nullptr, x_ = nullptr, y_ = nullptr;
};

// The settings of (a), matched to sphaml's AML defaults (see the output header for the reasons).
void set_matched(HYPRE_Solver amg, double tol, int coarsen_type)
{
    hypre_call(HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25), "SetStrongThreshold");      // θ
    hypre_call(HYPRE_BoomerAMGSetMaxRowSum(amg, 1.0), "SetMaxRowSum");                    // off: plain Eq. 24
    hypre_call(HYPRE_BoomerAMGSetCoarsenType(amg, coarsen_type), "SetCoarsenType");       // RS (3 or 1)
    hypre_call(HYPRE_BoomerAMGSetMeasureType(amg, 0), "SetMeasureType");
    hypre_call(HYPRE_BoomerAMGSetInterpType(amg, 0), "SetInterpType");                    // classical
    hypre_call(HYPRE_BoomerAMGSetPMaxElmts(amg, 0), "SetPMaxElmts");                      // no truncation
    hypre_call(HYPRE_BoomerAMGSetTruncFactor(amg, 0.0), "SetTruncFactor");
    hypre_call(HYPRE_BoomerAMGSetAggNumLevels(amg, 0), "SetAggNumLevels");
    hypre_call(HYPRE_BoomerAMGSetRelaxType(amg, 3), "SetRelaxType");                      // forward GS
    hypre_call(HYPRE_BoomerAMGSetCycleRelaxType(amg, 9, 3), "SetCycleRelaxType");         // coarsest: GE
    hypre_call(HYPRE_BoomerAMGSetRelaxOrder(amg, 0), "SetRelaxOrder");                    // lexicographic
    hypre_call(HYPRE_BoomerAMGSetNumSweeps(amg, 2), "SetNumSweeps");                      // V(2,2)
    hypre_call(HYPRE_BoomerAMGSetCycleNumSweeps(amg, 1, 3), "SetCycleNumSweeps");
    hypre_call(HYPRE_BoomerAMGSetCycleType(amg, 1), "SetCycleType");                      // V
    hypre_call(HYPRE_BoomerAMGSetMaxCoarseSize(amg, 32), "SetMaxCoarseSize");             // sphaml coarse_size
    hypre_call(HYPRE_BoomerAMGSetMaxLevels(amg, 30), "SetMaxLevels");                     // sphaml max_levels
    hypre_call(HYPRE_BoomerAMGSetTol(amg, tol), "SetTol");
    hypre_call(HYPRE_BoomerAMGSetConvergeType(amg, 0), "SetConvergeType");                // ||r||/||b||
    hypre_call(HYPRE_BoomerAMGSetMaxIter(amg, 500), "SetMaxIter");
    hypre_call(HYPRE_BoomerAMGSetPrintLevel(amg, 0), "SetPrintLevel");
}

/// Whether --only lets the configuration `key` run; a result left out says so.
bool wanted(const options& o, const std::string& key)
{
    return o.only.empty() || std::find(o.only.begin(), o.only.end(), key) != o.only.end();
}

void mark_left_out(solver_result& r)
{
    r.skipped = true;
    r.skip_reason = "skipped: not in --only";
}

struct hypre_seen {
    std::optional<hypre_settings_seen> matched, defaults, aggressive;
};

void run_hypre(hypre_system& hs, const matrix_t& a, const std::vector<double>& b, const options& o, case_block& cb,
               hypre_seen& seen, double spmv_unit)
{
    solver_result ra, rb, rc;
    ra.key = "hypre-boomeramg-matched";
    ra.name = "hypre BoomerAMG V(2,2), matched (a)";
    rb.key = "hypre-pcg-boomeramg-defaults";
    rb.name = "hypre PCG + BoomerAMG defaults (b)";
    rc.key = "hypre-pcg-boomeramg-agg1";
    rc.name = "hypre PCG + BoomerAMG defaults, AggNumLevels 1 (c)";
    for (auto* r : {&ra, &rb, &rc}) {
        r->family = "hypre";
        r->threads = 1;
        r->spmv_unit_s = spmv_unit;
        r->note = hypre_openmp ? "" : "serial hypre build";
    }
    // (b) and (c): PCG + BoomerAMG with hypre's defaults (one cycle per application: tol 0,
    // 1 iteration); (c) sets one level of aggressive coarsening (AggNumLevels 1) and nothing else,
    // so that level takes hypre's defaults for it (2.26: AggInterpType 4, multipass interpolation;
    // NumPaths 1), read back after setup and printed with the results.
    for (auto* r : {&ra, &rb, &rc})
        if (!wanted(o, r->key)) mark_left_out(*r);
    auto pcg_boomeramg = [&](solver_result& r, int agg_levels, std::optional<hypre_settings_seen>& settings) {
        if (r.skipped) return;
        HYPRE_Solver amg = nullptr, pcg = nullptr;
        hypre_call(HYPRE_BoomerAMGCreate(&amg), "BoomerAMGCreate");
        hypre_call(HYPRE_BoomerAMGSetTol(amg, 0.0), "SetTol");
        hypre_call(HYPRE_BoomerAMGSetMaxIter(amg, 1), "SetMaxIter");
        hypre_call(HYPRE_BoomerAMGSetPrintLevel(amg, 0), "SetPrintLevel");
        if (agg_levels > 0) hypre_call(HYPRE_BoomerAMGSetAggNumLevels(amg, agg_levels), "SetAggNumLevels");
        hypre_call(HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD, &pcg), "ParCSRPCGCreate");
        hypre_call(HYPRE_ParCSRPCGSetTol(pcg, o.tol), "PCGSetTol");
        hypre_call(HYPRE_ParCSRPCGSetTwoNorm(pcg, 1), "PCGSetTwoNorm");
        hypre_call(HYPRE_ParCSRPCGSetMaxIter(pcg, 1000), "PCGSetMaxIter");
        hypre_call(HYPRE_ParCSRPCGSetPrintLevel(pcg, 0), "PCGSetPrintLevel");
        hypre_call(HYPRE_ParCSRPCGSetPrecond(pcg, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, amg), "PCGSetPrecond");
        hs.zero_x();
        const double cpu0 = cpu_seconds();
        sphaml::stopwatch c;
        hypre_call(HYPRE_ParCSRPCGSetup(pcg, hs.a(), hs.b(), hs.x()), "ParCSRPCGSetup");
        const double setup = c.seconds();
        c.restart();
        hypre_call(HYPRE_ParCSRPCGSolve(pcg, hs.a(), hs.b(), hs.x()), "ParCSRPCGSolve");
        const double solve = c.seconds(), cpu = cpu_seconds() - cpu0;
        HYPRE_Int its = 0;
        HYPRE_Real rel = 0.0;
        hypre_call(HYPRE_ParCSRPCGGetNumIterations(pcg, &its), "PCGGetNumIterations");
        hypre_call(HYPRE_ParCSRPCGGetFinalRelativeResidualNorm(pcg, &rel), "PCGGetFinalRelativeResidualNorm");
        const auto [oc, levels] = hypre_operator_complexity(amg);
        if (!settings) settings = read_settings(amg);
        HYPRE_ParCSRPCGDestroy(pcg);
        HYPRE_BoomerAMGDestroy(amg);
        const double true_res = relative_residual(a, b, hs.get_x());
        r.add(setup, solve, its, true_res, cpu);
        r.reported_residual = rel;
        r.operator_complexity = oc;
        r.levels = levels;
        if (!(rel < o.tol)) r.status = "max_iterations";
    };
    for (int rep = 0; rep < o.repetitions; ++rep) {
        if (!ra.skipped) { // (a) stand-alone BoomerAMG
            HYPRE_Solver amg = nullptr;
            hypre_call(HYPRE_BoomerAMGCreate(&amg), "BoomerAMGCreate");
            set_matched(amg, o.tol, o.hypre_coarsen_type);
            hs.zero_x();
            const double cpu0 = cpu_seconds();
            sphaml::stopwatch c;
            hypre_call(HYPRE_BoomerAMGSetup(amg, hs.a(), hs.b(), hs.x()), "BoomerAMGSetup");
            const double setup = c.seconds();
            c.restart();
            hypre_call(HYPRE_BoomerAMGSolve(amg, hs.a(), hs.b(), hs.x()), "BoomerAMGSolve");
            const double solve = c.seconds(), cpu = cpu_seconds() - cpu0;
            HYPRE_Int its = 0;
            HYPRE_Real rel = 0.0;
            hypre_call(HYPRE_BoomerAMGGetNumIterations(amg, &its), "BoomerAMGGetNumIterations");
            hypre_call(HYPRE_BoomerAMGGetFinalRelativeResidualNorm(amg, &rel), "GetFinalRelativeResidualNorm");
            const auto [oc, levels] = hypre_operator_complexity(amg);
            if (!seen.matched) seen.matched = read_settings(amg);
            HYPRE_BoomerAMGDestroy(amg);
            const double true_res = relative_residual(a, b, hs.get_x());
            ra.add(setup, solve, its, true_res, cpu);
            ra.reported_residual = rel;
            ra.operator_complexity = oc;
            ra.levels = levels;
            if (!(rel < o.tol)) ra.status = "max_iterations";
        }
        pcg_boomeramg(rb, 0, seen.defaults);   // (b)
        pcg_boomeramg(rc, 1, seen.aggressive); // (c)
    }
    cb.results.push_back(std::move(ra));
    cb.results.push_back(std::move(rb));
    cb.results.push_back(std::move(rc));
}

// ------------------------------------------------------------------ sphaml

using sgs_policies = sphaml::aml::with_smoother<sphaml::smoother::symmetric_gauss_seidel>;

/// sphaml's fast configuration: HMIS splitting, extended+i interpolation (truncation 0.2,
/// at most 4 weights a row as hypre's default PMaxElmts), hybrid Gauss-Seidel (plain forward
/// GS at one thread), V(1,1) with the post-sweep backward so the cycle is a symmetric
/// preconditioner for CG at the cost of two GS sweeps.
struct fast_policies : sphaml::aml::with_smoother<sphaml::smoother::hybrid_gauss_seidel> {
    using split = sphaml::aml::hmis_split;
    using interpolation = sphaml::aml::extended_i_interpolation;
};

/// The same cycle on the Ruge-Stueben hierarchy (with its second pass) and direct
/// interpolation: on uniform particles 8 CG iterations instead of the fast hierarchy's 10-11,
/// and a cheaper setup (measured at Np 1024 and 2048, 1 and 2 threads). Direct rather than
/// standard interpolation: the same 8 iterations and operator complexity on a lattice, at a
/// third of the interpolation time (commit 45b0105, Np 1024 and 2048); on disordered particles
/// it needs 15 iterations (standard 13), and the fast configuration is better than both.
struct fast_rs_policies : sphaml::aml::with_smoother<sphaml::smoother::hybrid_gauss_seidel> {
    using interpolation = sphaml::aml::direct_interpolation;
};

/// The same cycle on PMIS with extended+i interpolation (P_max 4): the fastest of the 3D survey
/// at Np 128 (bench/reference/three_d/aml_survey_np16_128.md).
struct fast_pmis_policies : sphaml::aml::with_smoother<sphaml::smoother::hybrid_gauss_seidel> {
    using split = sphaml::aml::pmis_split;
    using interpolation = sphaml::aml::extended_i_interpolation;
};

/// fast_pmis_policies with the finest level coarsened aggressively (hierarchy::params::
/// aggressive_levels = 1, multipass interpolation with at most 4 weights a row): sphaml's
/// counterpart of hypre's configuration (c).
struct fast_aggressive_policies : fast_pmis_policies {};

/// The hierarchy parameters of a configuration: the defaults, and for the fast one P_max 4
/// (measured at Np 1024 and 2048, 1 thread: 1-13 % less setup + solve time, same iterations).
/// The two fast ones run inside CG on a matrix checked symmetric, so their smoother takes the
/// residual by scattering along the updated rows (one read of A a sweep).
template <class Policies, class Scalar = double>
typename sphaml::aml::hierarchy<Scalar, std::int32_t, Policies>::params sphaml_params()
{
    typename sphaml::aml::hierarchy<Scalar, std::int32_t, Policies>::params prm;
    if constexpr (std::is_base_of_v<fast_policies, Policies> || std::is_base_of_v<fast_pmis_policies, Policies>)
        prm.interpolation.max_elements = 4;
    if constexpr (std::is_same_v<Policies, fast_aggressive_policies>) prm.aggressive_levels = 1;
    if constexpr (std::is_base_of_v<fast_policies, Policies> || std::is_base_of_v<fast_rs_policies, Policies> ||
                  std::is_base_of_v<fast_pmis_policies, Policies>)
        prm.smoother.symmetric_matrix = true;
    return prm;
}

/// The scalar of a sphaml configuration's hierarchy (the mixed-precision variants).
enum class hierarchy_precision {
    full,         ///< double throughout
    coarse_float, ///< the finest level on the double A, the coarse levels cast to float after the setup
    mixed,        ///< a float copy of A and a float hierarchy (setup in float), inside the double CG
};

/// One sphaml configuration measured `repetitions` times: the hierarchy built from A, then
/// `solve(h, x)` from x = 0, each timed apart; the hierarchy is destroyed between repetitions.
/// With `precision` mixed the setup time includes the float copy of A, with coarse_float the
/// cast of the coarse levels.
template <class Policies, hierarchy_precision Precision = hierarchy_precision::full, class Solve>
solver_result measure_sphaml(const matrix_t& a, const std::vector<double>& b, const std::vector<double>& b2,
                             const options& o, int threads, double spmv_unit, const char* key, const char* name,
                             Solve solve)
{
    solver_result r;
    r.key = key;
    r.name = name;
    r.family = "sphaml";
    r.threads = threads;
    r.spmv_unit_s = spmv_unit;
    if (!wanted(o, key)) {
        mark_left_out(r);
        return r;
    }
    for (int rep = 0; rep < o.repetitions; ++rep) {
        std::vector<double> x(b.size(), 0.0);
        const double cpu0 = cpu_seconds();
        sphaml::stopwatch c;
        auto record = [&](const auto& h, auto&& run) {
            const double setup = c.seconds();
            c.restart();
            const sphaml::solver::solve_report rep_ = run(h, b, x);
            const double solve_s = c.seconds(), cpu = cpu_seconds() - cpu0;
            r.add(setup, solve_s, rep_.iterations, relative_residual(a, b, x), cpu);
            r.reported_residual = rep_.relative_residual;
            r.operator_complexity = h.report().operator_complexity;
            r.levels = static_cast<int>(h.report().levels.size());
            if (!rep_.converged()) r.status = sphaml::solver::to_string(rep_.status);
            // C2 on the same hierarchy: the cost of one more right-hand side (not in total()).
            std::vector<double> x2(b2.size(), 0.0);
            c.restart();
            const sphaml::solver::solve_report rep2 = run(h, b2, x2);
            r.second_solve_s.push_back(c.seconds());
            r.second_iterations.push_back(rep2.iterations);
            r.true_residual = std::max(r.true_residual, relative_residual(a, b2, x2));
            if (!rep2.converged()) r.status = "C2: " + std::string(sphaml::solver::to_string(rep2.status));
        };
        if constexpr (Precision == hierarchy_precision::mixed) {
            const auto single = sphaml::sparse::precision_cast<float>(a);
            const sphaml::aml::hierarchy<float, std::int32_t, Policies> h(single, sphaml_params<Policies, float>());
            record(h, solve);
        } else {
            sphaml::aml::hierarchy<double, std::int32_t, Policies> h(a, sphaml_params<Policies>());
            if constexpr (Precision == hierarchy_precision::coarse_float)
                h.template narrow_coarse_levels<float>(sphaml_params<Policies, float>().smoother);
            record(h, solve);
        }
    }
    return r;
}

void run_sphaml(const matrix_t& a, const std::vector<double>& b, const std::vector<double>& b2, const options& o,
                int threads, double spmv_unit, case_block& cb)
{
    using namespace sphaml;
    auto standalone = [&](aml::cycle_type type) {
        return [&o, type](const auto& h, const std::vector<double>& b, std::vector<double>& x) {
            solver::aml_solve_params sp;
            sp.cycle.type = type;
            sp.stopping.tolerance = o.tol;
            sp.stopping.max_iterations = 500;
            sp.stopping.criterion = solver::stopping_criterion::relative_residual;
            return solver::aml_solve(h, b, x, sp);
        };
    };
    auto cg = [&](aml::cycle_params cycle) {
        return [&a, &o, cycle](const auto& h, const std::vector<double>& b, std::vector<double>& x) {
            using hierarchy_t = std::decay_t<decltype(h)>;
            solver::cg_params cp;
            cp.stopping.tolerance = o.tol;
            cp.stopping.max_iterations = 1000;
            cp.symmetry_tolerance = -1.0; // checked once per matrix before the timed runs
            if constexpr (std::is_same_v<typename hierarchy_t::matrix::scalar_type, double>)
                return solver::conjugate_gradient(a, b, x, solver::aml_preconditioner<hierarchy_t>{h, cycle}, cp);
            else // a float hierarchy: r rounded in, z widened out
                return solver::conjugate_gradient(a, b, x, solver::mixed_precision_preconditioner<hierarchy_t>(h, cycle),
                                                  cp);
        };
    };
    cb.results.push_back(measure_sphaml<aml::paper_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml",
                                                             "sphaml AML V(2,2), GS", standalone(aml::cycle_type::V)));
    cb.results.push_back(measure_sphaml<aml::paper_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml-k",
                                                             "sphaml AML K(2,2), GS", standalone(aml::cycle_type::K)));
    cb.results.push_back(measure_sphaml<sgs_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg",
                                                      "sphaml AML-CG, V(2,2) SGS", cg({})));
    cb.results.push_back(measure_sphaml<fast_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-fast",
                                                       "sphaml AML-CG fast, HMIS ext+i V(1,1) hybrid GS",
                                                       cg({aml::cycle_type::V, 1, 1, true})));
    cb.results.push_back(measure_sphaml<fast_rs_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-fast-rs",
                                                          "sphaml AML-CG fast RS, direct V(1,1) hybrid GS",
                                                          cg({aml::cycle_type::V, 1, 1, true})));
    cb.results.push_back(measure_sphaml<fast_pmis_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-fast-pmis",
                                                            "sphaml AML-CG fast PMIS, ext+i V(1,1) hybrid GS",
                                                            cg({aml::cycle_type::V, 1, 1, true})));
    // The same hierarchy with a W(1,1) cycle: 7-8 CG iterations from Np 16 to 128 in 3D, where V(1,1)
    // grows to 11-12 (bench/reference/three_d/w_cycle).
    cb.results.push_back(measure_sphaml<fast_pmis_policies>(a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-fast-pmis-w",
                                                            "sphaml AML-CG fast PMIS, ext+i W(1,1) hybrid GS",
                                                            cg({aml::cycle_type::W, 1, 1, true})));
    cb.results.push_back(measure_sphaml<fast_aggressive_policies>(
        a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-agg1",
        "sphaml AML-CG fast PMIS, aggressive 1 level (multipass), ext+i V(1,1) hybrid GS",
        cg({aml::cycle_type::V, 1, 1, true})));
    // Mixed precision: the fastest double rows with their coarse levels in float (the finest
    // level, its smoother and CG's fused residual stay double), and the fast and aggressive
    // rows with all of the hierarchy in float (a float copy of A; CG then needs its own double
    // SpMV).
    const aml::cycle_params v11{aml::cycle_type::V, 1, 1, true};
    constexpr auto coarse_float = hierarchy_precision::coarse_float;
    cb.results.push_back(measure_sphaml<fast_policies, coarse_float>(a, b, b2, o, threads, spmv_unit,
                                                                     "sphaml-aml-cg-fast-coarse-float",
                                                                     "sphaml AML-CG fast, float coarse levels", cg(v11)));
    cb.results.push_back(measure_sphaml<fast_rs_policies, coarse_float>(a, b, b2, o, threads, spmv_unit,
                                                                        "sphaml-aml-cg-fast-rs-coarse-float",
                                                                        "sphaml AML-CG fast RS, float coarse levels",
                                                                        cg(v11)));
    cb.results.push_back(measure_sphaml<fast_aggressive_policies, coarse_float>(
        a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-agg1-coarse-float", "sphaml AML-CG aggressive 1, float coarse levels",
        cg(v11)));
    cb.results.push_back(measure_sphaml<fast_policies, hierarchy_precision::mixed>(
        a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-fast-mixed", "sphaml AML-CG fast, float hierarchy and float A",
        cg(v11)));
    cb.results.push_back(measure_sphaml<fast_aggressive_policies, hierarchy_precision::mixed>(
        a, b, b2, o, threads, spmv_unit, "sphaml-aml-cg-agg1-mixed",
        "sphaml AML-CG aggressive 1, float hierarchy and float A", cg(v11)));
}

// ------------------------------------------------------------------ Eigen

using eigen_matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

eigen_matrix to_eigen(const matrix_t& a)
{
    eigen_matrix m(a.rows(), a.cols());
    m.resizeNonZeros(static_cast<Eigen::Index>(a.nonzeros()));
    for (std::int32_t i = 0; i <= a.rows(); ++i) m.outerIndexPtr()[i] = static_cast<int>(a.row_ptr()[i]);
    std::copy(a.col_idx().begin(), a.col_idx().end(), m.innerIndexPtr());
    std::copy(a.values().begin(), a.values().end(), m.valuePtr());
    return m;
}

void check_eigen(const eigen_matrix& m, const matrix_t& a)
{
    if (m.rows() != a.rows() || m.cols() != a.cols() || m.nonZeros() != a.nonzeros())
        throw self_check_failure("Eigen's copy is " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
                                 " with " + std::to_string(m.nonZeros()) + " entries, sphaml's " +
                                 std::to_string(a.rows()) + " x " + std::to_string(a.cols()) + " with " +
                                 std::to_string(a.nonzeros()));
    for (std::int32_t i = 0; i < a.rows(); ++i) {
        auto k = a.row_ptr()[i];
        for (eigen_matrix::InnerIterator it(m, i); it; ++it, ++k)
            if (k >= a.row_ptr()[i + 1] || it.col() != a.col_idx()[k] || it.value() != a.values()[k])
                throw self_check_failure("Eigen's copy differs from sphaml's matrix in row " + std::to_string(i));
        if (k != a.row_ptr()[i + 1]) throw self_check_failure("Eigen's copy has a short row " + std::to_string(i));
    }
}

/// Last measured Eigen time per (solver, η, threads): Np and median setup + solve seconds.
using eigen_history = std::map<std::tuple<std::string, double, int>, std::pair<std::int64_t, double>>;

template <class Preconditioner>
void run_eigen_cg(const eigen_matrix& m, const matrix_t& a, const std::vector<double>& b, const options& o,
                  solver_result& r, bool fill_note)
{
    const Eigen::Map<const Eigen::VectorXd> eb(b.data(), static_cast<Eigen::Index>(b.size()));
    for (int rep = 0; rep < o.repetitions; ++rep) {
        Eigen::ConjugateGradient<eigen_matrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg;
        cg.setTolerance(o.tol);
        cg.setMaxIterations(20000);
        const double cpu0 = cpu_seconds();
        sphaml::stopwatch c;
        cg.compute(m);
        const double setup = c.seconds();
        if (cg.info() != Eigen::Success) {
            r.status = "setup_failed";
            r.add(setup, 0.0, 0, std::numeric_limits<double>::quiet_NaN(), cpu_seconds() - cpu0);
            continue;
        }
        c.restart();
        const Eigen::VectorXd ex = cg.solve(eb);
        const double solve = c.seconds(), cpu = cpu_seconds() - cpu0;
        const std::vector<double> x(ex.data(), ex.data() + ex.size());
        r.add(setup, solve, static_cast<int>(cg.iterations()), relative_residual(a, b, x), cpu);
        r.reported_residual = cg.error();
        if (cg.info() != Eigen::Success) r.status = "max_iterations";
        if (rep == 0 && setup + solve > o.eigen_repeat_budget && o.repetitions > 1) {
            r.repetitions_skipped = o.repetitions - 1;
            r.note = "1 repetition: the first took " + seconds_text(setup + solve) + " s > --eigen-repeat-budget " +
                     seconds_text(o.eigen_repeat_budget) + " s";
            rep = o.repetitions; // after the IC fill note below
        }
        if constexpr (std::is_same_v<Preconditioner, Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>) {
            if (fill_note) {
                const double l = static_cast<double>(cg.preconditioner().matrixL().nonZeros());
                r.complexity_note = "IC factor nnz(L+Lᵀ)/nnz(A) = " + fmt("%.2f", (2.0 * l - static_cast<double>(a.rows())) /
                                                                                      static_cast<double>(a.nonzeros()));
            }
        }
    }
}

void run_eigen(const matrix_t& a, const std::vector<double>& b, const options& o, int threads, double spmv_unit,
               std::int64_t np, double eta, case_block& cb, eigen_history& history)
{
    sphaml::stopwatch c;
    const eigen_matrix m = to_eigen(a);
    cb.eigen_copy_s = c.seconds();
    check_eigen(m, a);
    Eigen::setNbThreads(threads);
    solver_result ric, rd;
    ric.key = "eigen-cg-ic";
    ric.name = "Eigen CG + IncompleteCholesky";
    rd.key = "eigen-cg-diag";
    rd.name = "Eigen CG + diagonal";
    for (auto* r : {&ric, &rd}) {
        r->family = "eigen";
        r->threads = threads;
        r->spmv_unit_s = spmv_unit;
        r->complexity_note = "n/a (not multilevel)";
    }
    // CG iterations grow like Np and the work per iteration like Np^d: a run is predicted to take
    // (Np / Np_prev)^(d+1) times its time at the previous Np measured with the same η and threads.
    auto over_budget = [&](solver_result& r) {
        const auto it = history.find({r.key, eta, threads});
        if (it == history.end()) return false;
        const double ratio = static_cast<double>(np) / static_cast<double>(it->second.first);
        const double predicted = it->second.second * std::pow(ratio, o.dim + 1);
        if (predicted <= o.eigen_budget) return false;
        r.skipped = true;
        r.skip_reason = "skipped: predicted " + seconds_text(predicted) + " s (" + seconds_text(it->second.second) +
                        " s at Np " + std::to_string(it->second.first) + " × (Np ratio)^" + std::to_string(o.dim + 1) + ") > --eigen-budget " +
                        seconds_text(o.eigen_budget) + " s";
        return true;
    };
    auto remember = [&](const solver_result& r) {
        if (!r.skipped && !r.total_s.empty()) history[{r.key, eta, threads}] = {np, r.total()};
    };
    if (!wanted(o, ric.key)) mark_left_out(ric);
    else if (o.ic_max_np > 0 && np > o.ic_max_np) {
        ric.skipped = true;
        ric.skip_reason = "skipped: Np > --ic-max-np " + std::to_string(o.ic_max_np);
    } else if (!over_budget(ric)) {
        run_eigen_cg<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>(m, a, b, o, ric, true);
        remember(ric);
    }
    if (!wanted(o, rd.key)) mark_left_out(rd);
    else if (np > o.diag_max_np) {
        rd.skipped = true;
        rd.skip_reason = "skipped: Np > --diag-max-np " + std::to_string(o.diag_max_np) +
                         " (iterations grow like Np, time like Np^(d+1))";
    } else if (!over_budget(rd)) {
        run_eigen_cg<Eigen::DiagonalPreconditioner<double>>(m, a, b, o, rd, false);
        remember(rd);
    }
    cb.results.push_back(std::move(ric));
    cb.results.push_back(std::move(rd));
}

// ------------------------------------------------------------------ output

const solver_result* best_of(const case_block& cb, const std::string& family, int threads)
{
    const solver_result* best = nullptr;
    for (const auto& r : cb.results) {
        if (r.family != family || !r.converged()) continue;
        if (family != "hypre" && r.threads != threads) continue;
        if (!best || r.total() < best->total()) best = &r;
    }
    return best;
}

std::string eta_text(double eta) { return eta == 0.0 ? "0" : fmt("%g", eta); }

void print_tables(const std::vector<case_block>& blocks, const options& o, const hypre_seen& seen)
{
    std::printf("\n## Results (%dD, unit %s)\n\n", o.dim, o.dim == 3 ? "cube" : "square");
    std::printf("Times are medians of %d repetitions (reps column: fewer for an Eigen run over --eigen-repeat-budget; "
                "setup and solve each; total = median of setup+solve). "
                "SpMV-eq = time / one SpMV y = Ax with the same matrix, timed in the same run "
                "(sphaml's SpMV at the solver's thread count; hypre rows use the 1-thread SpMV). "
                "True residual = ||b - Ax||/||b|| recomputed here with sphaml's SpMV on sphaml's matrix "
                "(worst over the repetitions). Operator complexity = sum of nnz over the levels / nnz(A). CPU/wall = process "
                "CPU time / wall time over setup + solve (about the thread count when the run had its cores; lower "
                "when other jobs on the machine took them).\n\n",
                o.repetitions);
    std::printf("| Np | η | solver | thr | reps | setup s | solve s | total s | iters | true rel. res. | op. compl. | levels | "
                "setup SpMV-eq | solve SpMV-eq | total SpMV-eq | CPU/wall |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& cb : blocks)
        for (const auto& r : cb.results) {
            const std::string thr = r.family == "hypre" ? (hypre_openmp ? "1" : "1 (serial build)") : std::to_string(r.threads);
            if (r.skipped) {
                std::printf("| %lld | %s | %s | %s | 0 | %s |  |  |  |  |  |  |  |  |  |  |\n", static_cast<long long>(cb.np),
                            eta_text(cb.eta).c_str(), r.name.c_str(), thr.c_str(), r.skip_reason.c_str());
                continue;
            }
            const std::string oc = r.operator_complexity ? fmt("%.3f", *r.operator_complexity) : r.complexity_note;
            std::string res = fmt("%.2e", r.true_residual);
            if (!(r.true_residual < o.tol)) res += " (above tol)";
            if (r.status != "converged") res += " " + r.status;
            std::printf("| %lld | %s | %s | %s | %zu | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                        static_cast<long long>(cb.np), eta_text(cb.eta).c_str(), r.name.c_str(), thr.c_str(), r.total_s.size(),
                        seconds_text(r.setup()).c_str(), seconds_text(r.solve()).c_str(), seconds_text(r.total()).c_str(),
                        r.iterations_text().c_str(), res.c_str(), oc.c_str(),
                        r.levels ? std::to_string(r.levels).c_str() : "—",
                        multiple_text(r.setup() / r.spmv_unit_s).c_str(), multiple_text(r.solve() / r.spmv_unit_s).c_str(),
                        multiple_text(r.total() / r.spmv_unit_s).c_str(), fmt("%.2f", r.cpu_per_wall()).c_str());
        }

    std::printf("\n## Ratios (setup + solve)\n\n");
    std::printf("sphaml-best = the faster of AML and AML-CG at that thread count; hypre-best = the fastest of (a), (b) "
                "and (c)%s; ratio < 1: sphaml faster. Only converged runs count. SpMV-eq of each in its own unit: sphaml's SpMV "
                "at that thread count, and for hypre sphaml's 1-thread SpMV timed just before the hypre runs (the two "
                "1-thread SpMV columns differ only by the machine's noise); SpMV s hypre = HYPRE_ParCSRMatrixMatvec. sphaml/hypre CPU s: the same ratio in process CPU seconds "
                "(median over the repetitions), less sensitive to other jobs taking the cores than the wall-time ratio.\n\n",
                hypre_openmp ? "" : ", always one thread (hypre is a serial build)");
    std::printf("| Np | η | thr | n | nnz | SpMV s sphaml | SpMV s sphaml 1 thr, hypre pass | SpMV s hypre | sphaml-best | s | "
                "SpMV-eq | hypre-best | s | SpMV-eq | sphaml/hypre | sphaml/hypre CPU s | Eigen-best | s | sphaml/Eigen |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& cb : blocks)
        for (int t : o.threads) {
            const auto* s = best_of(cb, "sphaml", t);
            const auto* h = best_of(cb, "hypre", t);
            const auto* e = best_of(cb, "eigen", t);
            auto name = [](const solver_result* r) { return r ? r->name : std::string("—"); };
            auto tot = [](const solver_result* r) { return r ? seconds_text(r->total()) : std::string("—"); };
            auto eq = [](const solver_result* r) { return r ? multiple_text(r->total() / r->spmv_unit_s) : std::string("—"); };
            auto ratio = [](const solver_result* x, const solver_result* y) {
                return x && y ? fmt("%.2f", x->total() / y->total()) : std::string("—");
            };
            auto cpu_ratio = [](const solver_result* x, const solver_result* y) {
                return x && y ? fmt("%.2f", median(x->cpu_s) / median(y->cpu_s)) : std::string("—");
            };
            std::printf("| %lld | %s | %d | %lld | %lld | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                        static_cast<long long>(cb.np), eta_text(cb.eta).c_str(), t, static_cast<long long>(cb.n),
                        static_cast<long long>(cb.nnz), fmt("%.3g", cb.spmv_s.at(t)).c_str(),
                        fmt("%.3g", cb.hypre_unit_s).c_str(), fmt("%.3g", cb.hypre_spmv_s).c_str(), name(s).c_str(), tot(s).c_str(), eq(s).c_str(),
                        name(h).c_str(), tot(h).c_str(), eq(h).c_str(), ratio(s, h).c_str(), cpu_ratio(s, h).c_str(), name(e).c_str(),
                        tot(e).c_str(), ratio(s, e).c_str());
        }

    std::printf("\n## One hierarchy, two right-hand sides (sphaml)\n\n"
                "C2 on the same particles has C1's matrix: after C1's setup and solve, each sphaml row solves C2 with "
                "the same hierarchy. C2 s is the median of that extra solve; C2 / C1 = C2 s over C1's setup + solve, "
                "the cost of a further right-hand side against a solve from scratch.\n\n"
                "| Np | η | thr | row | setup s | C1 solve s (its) | C2 solve s (its) | C2 / C1 |\n|---|---|---|---|---|---|---|---|\n");
    for (const auto& cb : blocks)
        for (const auto& r : cb.results)
            if (r.family == "sphaml" && !r.skipped && !r.second_solve_s.empty()) {
                const double c2 = median(r.second_solve_s);
                std::printf("| %lld | %s | %d | %s | %s | %s (%s) | %s (%d) | %s |\n", static_cast<long long>(cb.np),
                            eta_text(cb.eta).c_str(), r.threads, r.key.c_str(), seconds_text(r.setup()).c_str(),
                            seconds_text(r.solve()).c_str(), r.iterations_text().c_str(), seconds_text(c2).c_str(),
                            r.second_iterations.front(), fmt("%.2f", c2 / r.total()).c_str());
            }

    std::printf("\n## Run conditions\n\n");
    std::printf("| Np | η | assembly s | hypre IJ build s | self-check s | Eigen copy s | load avg before | load avg after |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const auto& cb : blocks)
        std::printf("| %lld | %s | %s | %s | %s | %s | %s | %s |\n", static_cast<long long>(cb.np), eta_text(cb.eta).c_str(),
                    seconds_text(cb.assemble_s).c_str(), seconds_text(cb.hypre_ij_s).c_str(),
                    seconds_text(cb.check_s).c_str(), seconds_text(cb.eigen_copy_s).c_str(), cb.load_before.c_str(),
                    cb.load_after.c_str());
    if (seen.matched) std::printf("\nhypre (a) parameters read back after setup: %s\n", seen.matched->text().c_str());
    if (seen.defaults) std::printf("\nhypre (b) parameters read back after setup (defaults): %s\n", seen.defaults->text().c_str());
    if (seen.aggressive)
        std::printf("\nhypre (c) parameters read back after setup (defaults + AggNumLevels 1): %s\n",
                    seen.aggressive->text().c_str());
    std::printf("\nPeak RSS of this process: %.0f MiB\n", peak_rss_mib());
}

std::string json_text(const std::vector<case_block>& blocks, const options& o, const hypre_seen& seen)
{
    json_object meta;
    meta.add("tool", "sphaml-bench-peers").add("git_revision", SPHAML_GIT_REVISION).add("malloc", sphaml_tools::malloc_mode())
        .add("hypre_version", HYPRE_RELEASE_VERSION).add("hypre_openmp", hypre_openmp).add("mpi_ranks", 1)
        .add("tol", o.tol).add("repetitions", o.repetitions).add("diag_max_np", o.diag_max_np).add("ic_max_np", o.ic_max_np)
        .add("eigen_budget_s", o.eigen_budget).add("eigen_repeat_budget_s", o.eigen_repeat_budget)
        .add("cpus_allowed", cpus_allowed()).add("peak_rss_mib", peak_rss_mib())
        .add("dim", o.dim).add("case", "C1").add("operator", "brookshaw").add("kernel", "quintic").add("kappa", 1.0).add("seed", 1);
    std::string s = "{\"meta\":" + meta.str();
    if (seen.matched) s += ",\"hypre_matched\":" + seen.matched->json().str();
    if (seen.defaults) s += ",\"hypre_defaults\":" + seen.defaults->json().str();
    if (seen.aggressive) s += ",\"hypre_aggressive\":" + seen.aggressive->json().str();
    s += ",\"runs\":[";
    bool first = true;
    for (const auto& cb : blocks)
        for (const auto& r : cb.results) {
            json_object j;
            j.add("dim", o.dim).add("np", cb.np).add("eta", cb.eta).add("n", cb.n).add("nnz", cb.nnz).add("solver", r.key)
                .add("label", r.name).add("family", r.family).add("threads", r.threads).add("skipped", r.skipped);
            if (r.skipped) j.add("skip_reason", r.skip_reason);
            else {
                std::vector<double> its(r.iterations.begin(), r.iterations.end());
                if (!r.second_solve_s.empty()) {
                    std::vector<double> its2(r.second_iterations.begin(), r.second_iterations.end());
                    j.add("c2_solve_s", median(r.second_solve_s)).add("c2_solve_s_all", r.second_solve_s)
                        .add("c2_iterations_all", its2);
                }
                j.add("status", r.status).add("setup_s", r.setup()).add("solve_s", r.solve()).add("total_s", r.total())
                    .add("setup_s_all", r.setup_s).add("solve_s_all", r.solve_s).add("iterations_all", its)
                    .add("true_relative_residual", r.true_residual).add("reported_relative_residual", r.reported_residual)
                    .add("spmv_unit_s", r.spmv_unit_s).add("setup_spmv", r.setup() / r.spmv_unit_s)
                    .add("solve_spmv", r.solve() / r.spmv_unit_s).add("total_spmv", r.total() / r.spmv_unit_s)
                    .add("cpu_s_all", r.cpu_s).add("cpu_per_wall", r.cpu_per_wall())
                    .add("repetitions", static_cast<int>(r.total_s.size()));
                if (!r.note.empty()) j.add("note", r.note);
                if (r.operator_complexity) j.add("operator_complexity", *r.operator_complexity).add("levels", r.levels);
                else j.add_null("operator_complexity").add("operator_complexity_note", r.complexity_note);
            }
            s += (first ? "" : ",") + j.str();
            first = false;
        }
    s += "],\"blocks\":[";
    first = true;
    for (const auto& cb : blocks) {
        json_object j;
        j.add("dim", o.dim).add("np", cb.np).add("eta", cb.eta).add("n", cb.n).add("nnz", cb.nnz).add("assemble_s", cb.assemble_s)
            .add("hypre_ij_s", cb.hypre_ij_s).add("self_check_s", cb.check_s).add("hypre_spmv_s", cb.hypre_spmv_s)
            .add("hypre_unit_spmv_s", cb.hypre_unit_s)
            .add("load_before", cb.load_before).add("load_after", cb.load_after);
        for (const auto& [t, v] : cb.spmv_s) j.add("spmv_s_threads_" + std::to_string(t), v);
        for (int t : o.threads) {
            const auto* sb = best_of(cb, "sphaml", t);
            const auto* hb = best_of(cb, "hypre", t);
            if (sb && hb) j.add("ratio_sphaml_hypre_threads_" + std::to_string(t), sb->total() / hb->total());
        }
        s += (first ? "" : ",") + j.str();
        first = false;
    }
    return s + "]}\n";
}

void write_json(const std::string& path, const std::string& text)
{
    const std::string tmp = path + ".tmp." + std::to_string(getpid());
    {
        std::ofstream f(tmp, std::ios::binary);
        f << text;
        f.close();
        if (!f) throw std::runtime_error("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, path);
}

// ------------------------------------------------------------------ driver

/// The linear system of a scene (its particles dropped) and the time of its two phases.
struct assembled_system {
    sphaml::sph::linear_system<double, std::int32_t> sys;
    double particles_s = 0.0, assemble_s = 0.0;
};

assembled_system assemble(const sphaml_tools::case_options& co)
{
    auto take = [](auto&& ps) { return assembled_system{std::move(ps.sys), ps.particles_s, ps.assemble_s}; };
    return co.dim == 3 ? take(sphaml_tools::prepare_scene<3>(co)) : take(sphaml_tools::prepare_scene<2>(co));
}

int run(const options& o)
{
    auto log = [&](const std::string& s) {
        if (!o.quiet) std::fprintf(stderr, "[peers] %s\n", s.c_str());
    };
    const int max_threads = omp_get_max_threads();
    std::printf("# sphaml-bench-peers\n\n");
    std::printf("%dD: C1 scene on the unit %s ((Np+1)^%d particles, dx = 1/Np), Brookshaw operator, quintic spline, "
                "κ = 1, seed 1; tolerance %g on ||b - Ax||/||b||; git %s; %d CPUs allowed to this process, OpenMP "
                "default %d threads; load average at start %s.\n\n",
                o.dim, o.dim == 3 ? "cube" : "square", o.dim, o.tol, SPHAML_GIT_REVISION, cpus_allowed(), max_threads,
                load_average().c_str());
    std::printf("- hypre %s (Debian libhypre-dev), one MPI rank on MPI_COMM_WORLD, IJ interface → ParCSR. "
                "HYPRE_USING_OPENMP is %s in HYPRE_config.h: %s\n",
                HYPRE_RELEASE_VERSION, hypre_openmp ? "defined" : "not defined",
                hypre_openmp ? "hypre follows the OpenMP thread count."
                             : "this hypre is a serial (MPI-only) build, so it always runs on one thread; its rows "
                               "are measured once per matrix, and the ratios at 2 threads compare 2-thread sphaml "
                               "with 1-thread hypre.");
    std::printf("- (a) matched: BoomerAMG stand-alone, StrongThreshold 0.25, MaxRowSum 1.0 (off, as sphaml's Eq. 24), "
                "CoarsenType %d (%s; CoarsenType 0 is CLJP in hypre's numbering), InterpType 0 (classical), PMaxElmts 0 / "
                "TruncFactor 0 (no truncation), RelaxType 3 (hybrid forward GS = forward GS on one rank, as sphaml's "
                "smoother on both legs), lexicographic order, NumSweeps 2 (V(2,2)), coarsest level Gaussian "
                "elimination (9), MaxCoarseSize 32, MaxLevels 30, Tol %g, ConvergeType 0 (||r||/||b||). sphaml's "
                "ε-test of Eq. 28 (ε = 0.35) has no hypre counterpart.\n",
                o.hypre_coarsen_type,
                o.hypre_coarsen_type == 3 ? "Ruge–Stüben with its second pass, plus a third pass over processor "
                                            "boundaries, which one rank does not have"
                                          : "Ruge–Stüben with its second pass, no boundary pass",
                o.tol);
    std::printf("- (b) hypre defaults: BoomerAMG with no parameter set except Tol 0 / MaxIter 1 (one V-cycle per "
                "application, as a preconditioner must), inside HYPRE_ParCSRPCG with Tol %g, TwoNorm 1 (relative "
                "two-norm of the residual), MaxIter 1000.\n",
                o.tol);
    std::printf("- (c) = (b) plus AggNumLevels 1 (aggressive coarsening on the finest level); every other parameter, "
                "the interpolation of the aggressive level among them, left at hypre's default (read back below).\n");
    std::printf("- sphaml: aml::hierarchy defaults (θ 0.25, ε 0.35, standard interpolation, RS with second pass, "
                "coarse size 32, dense LU ≤ 3000 rows); AML = aml_solve V(2,2) or K(2,2) (Krylov cycle) forward GS, "
                "stopping on ||b - Ax||/||b||; AML-CG = conjugate_gradient with aml_preconditioner, V(2,2) of "
                "symmetric GS (each sweep forward + backward). AML-CG fast = θ 0.25, HMIS, extended+i "
                "(truncation 0.2, at most 4 weights a row as hypre's PMaxElmts default), hybrid GS (GS in each thread's block, plain GS at one thread), V(1,1) with the "
                "pre-sweep forward and the post-sweep backward (a symmetric cycle, as hypre's relax types 13/14). "
                "AML-CG fast RS = the same cycle and smoother on RS with its second pass and direct interpolation.\n");
    std::printf("- Eigen %d.%d.%d: ConjugateGradient<RowMajor, Lower|Upper> with IncompleteCholesky<AMD> and with "
                "DiagonalPreconditioner (the latter only up to Np = %lld); tolerance %g, at most 20000 iterations. "
                "An Eigen run predicted from the previous Np (time × (Np ratio)^(d+1): iterations grow like Np, work per "
                "iteration like Np^d) to exceed %s s is skipped and listed; one whose first repetition exceeds %s s "
                "is measured once. The IC triangular solves are serial in Eigen; only its SpMV uses the threads.\n",
                EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, static_cast<long long>(o.diag_max_np), o.tol,
                seconds_text(o.eigen_budget).c_str(), seconds_text(o.eigen_repeat_budget).c_str());
    std::fflush(stdout);

    std::vector<case_block> blocks;
    hypre_seen seen;
    eigen_history eigen_hist;
    for (std::int64_t np : o.nps)
        for (double eta : o.etas) {
            case_block cb;
            cb.np = np;
            cb.eta = eta;
            cb.load_before = load_average();
            sphaml_tools::case_options co;
            co.case_name = "C1";
            co.np = np;
            co.eta = eta;
            co.kappa = 1.0;
            co.seed = 1;
            co.kernel = "quintic";
            co.laplacian = "brookshaw";
            co.threads = max_threads;
            co.dim = o.dim;
            log(std::to_string(o.dim) + "D Np " + std::to_string(np) + " eta " + eta_text(eta) + ": assembling");
            // C2 on the same particles: the same matrix (checked), another right-hand side, which
            // sphaml solves after C1 with the same hierarchy.
            auto c2 = co;
            c2.case_name = "C2";
            auto ps2 = std::make_unique<assembled_system>(assemble(c2));
            const assembled_system ps = assemble(co);
            if (!sphaml_tools::same_matrix(ps.sys.matrix, ps2->sys.matrix))
                throw self_check_failure("C1 and C2 on the same particles assembled different matrices");
            const std::vector<double> b2 = std::move(ps2->sys.rhs);
            ps2.reset(); // C2's matrix: C1's is the one solved
            const matrix_t& a = ps.sys.matrix;
            const std::vector<double>& b = ps.sys.rhs;
            cb.assemble_s = ps.particles_s + ps.assemble_s;
            cb.n = a.rows();
            cb.nnz = a.nonzeros();
            sphaml::solver::require_symmetric(a, 1e-12, "sphaml-bench-peers"); // CG (ours, hypre's, Eigen's) needs it
            std::vector<double> ones(b.size(), 1.0), y;

            // hypre: serial, so measured once per matrix (with sphaml's 1-thread SpMV as unit).
            {
                log("  hypre: IJ build and self-check");
                sphaml::stopwatch c;
                hypre_system hs(a, b, o.inject_mismatch);
                cb.hypre_ij_s = c.seconds();
                c.restart();
                hs.check_against(a, b);
                cb.check_s = c.seconds();
                omp_set_num_threads(1);
                const double unit = median_time([&] { sphaml::sparse::spmv(a, ones, y); }, o.spmv_min_samples, o.spmv_min_seconds);
                cb.hypre_unit_s = unit;
                cb.hypre_spmv_s = median_time([&] { hs.matvec(); }, o.spmv_min_samples, o.spmv_min_seconds);
                log("  hypre: (a), (b) and (c)");
                run_hypre(hs, a, b, o, cb, seen, unit);
            }
            for (int t : o.threads) {
                omp_set_num_threads(t);
                const double unit = median_time([&] { sphaml::sparse::spmv(a, ones, y); }, o.spmv_min_samples, o.spmv_min_seconds);
                cb.spmv_s[t] = unit;
                log("  sphaml, " + std::to_string(t) + " thread(s)");
                run_sphaml(a, b, b2, o, t, unit, cb);
                log("  Eigen, " + std::to_string(t) + " thread(s)");
                run_eigen(a, b, o, t, unit, np, eta, cb, eigen_hist);
            }
            cb.load_after = load_average();
            blocks.push_back(std::move(cb));
            if (!o.json.empty()) write_json(o.json, json_text(blocks, o, seen)); // partial results survive a kill
        }
    omp_set_num_threads(max_threads);
    print_tables(blocks, o, seen);
    if (!o.json.empty()) write_json(o.json, json_text(blocks, o, seen));
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sphaml-bench-peers: sphaml's AML and AML-CG against hypre BoomerAMG and Eigen CG on the same SPH matrix"};
    options o;
    app.add_option("--dim", o.dim, "dimension: 2 (unit square, default) or 3 (unit cube)")->check(CLI::IsMember({2, 3}));
    const CLI::Option* np_option =
        app.add_option("--np", o.nps,
                       "particle spacings per side, (Np+1)^dim particles (default 256 512 1024 2048; with --dim 3: "
                       "32 64)")
            ->check(CLI::PositiveNumber);
    app.add_option("--eta", o.etas, "disorders (default 0 0.499999)");
    app.add_option("--threads", o.threads, "OpenMP thread counts for sphaml and Eigen (default 1 2)")->check(CLI::Range(1, 4096));
    app.add_option("--repetitions", o.repetitions, "repetitions of every setup + solve; medians reported (default 3)")
        ->check(CLI::PositiveNumber);
    app.add_option("--tol", o.tol, "tolerance on ||b - Ax||/||b|| (default 1e-8)")->check(CLI::PositiveNumber);
    app.add_option("--diag-max-np", o.diag_max_np, "largest Np for Eigen CG with the diagonal preconditioner (default 512)");
    app.add_option("--ic-max-np", o.ic_max_np, "largest Np for Eigen CG with IncompleteCholesky (default 0: all)");
    app.add_option("--eigen-budget", o.eigen_budget,
                   "skip an Eigen run predicted, from the previous Np, to take more seconds than this (default 600)");
    app.add_option("--eigen-repeat-budget", o.eigen_repeat_budget,
                   "measure an Eigen run once when its first repetition took more seconds than this (default 20)");
    app.add_option("--hypre-coarsen-type", o.hypre_coarsen_type,
                   "CoarsenType of the matched hypre run (a): 3 (default) or 1, both Ruge-Stueben")
        ->check(CLI::IsMember({1, 3}));
    app.add_option("--spmv-seconds", o.spmv_min_seconds, "least total time of the SpMV samples (default 1)");
    app.add_option("--only", o.only,
                   "run only these configurations, by their JSON key (e.g. hypre-pcg-boomeramg-agg1 "
                   "sphaml-aml-cg-agg1); the others are listed as skipped (default: all)")
        ->check(CLI::IsMember({"hypre-boomeramg-matched", "hypre-pcg-boomeramg-defaults", "hypre-pcg-boomeramg-agg1",
                               "sphaml-aml", "sphaml-aml-k", "sphaml-aml-cg", "sphaml-aml-cg-fast",
                               "sphaml-aml-cg-fast-rs", "sphaml-aml-cg-fast-pmis", "sphaml-aml-cg-fast-pmis-w",
                               "sphaml-aml-cg-agg1", "sphaml-aml-cg-fast-coarse-float",
                               "sphaml-aml-cg-fast-rs-coarse-float", "sphaml-aml-cg-agg1-coarse-float",
                               "sphaml-aml-cg-fast-mixed", "sphaml-aml-cg-agg1-mixed", "eigen-cg-ic",
                               "eigen-cg-diag"}));
    app.add_option("--json", o.json, "also write the results as JSON to this file (temporary name, then renamed)");
    app.add_flag("--quiet", o.quiet, "no progress lines on stderr");
    app.add_flag("--inject-mismatch", o.inject_mismatch,
                 "hand hypre one entry off by one ulp, to see the self-check fail (exit 1)");
    std::string malloc = "keep"; // for sphaml, hypre and Eigen alike: one process
    sphaml_tools::add_malloc_option(app, malloc);
    try {
        app.parse(argc, argv);
        sphaml_tools::apply_malloc_mode(malloc);
        if (o.dim == 3 && np_option->count() == 0) o.nps = {32, 64}; // the 2D default would be 2D's sizes cubed
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return 0;
    } catch (const CLI::ParseError& e) {
        std::cerr << "sphaml-bench-peers: error: " << e.what() << " (see --help)\n";
        return 2;
    }

    MPI_Init(&argc, &argv);
    int ranks = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    int rc = 0;
    if (ranks != 1) {
        std::cerr << "sphaml-bench-peers: error: runs on one MPI rank, started with " << ranks << "\n";
        rc = 2;
    } else {
        HYPRE_Init();
        try {
            rc = run(o);
        } catch (const self_check_failure& e) {
            std::fflush(stdout);
            std::cerr << "sphaml-bench-peers: SELF-CHECK FAILED: the matrix handed to a peer differs from sphaml's: "
                      << e.what() << "\n";
            rc = 1;
        } catch (const sphaml::invalid_parameter& e) {
            std::cerr << "sphaml-bench-peers: error: " << e.what() << "\n";
            rc = 2;
        } catch (const std::exception& e) {
            std::cerr << "sphaml-bench-peers: error: " << e.what() << "\n";
            rc = 1;
        }
        HYPRE_Finalize();
    }
    MPI_Finalize();
    return rc;
}
