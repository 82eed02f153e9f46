// libFuzzer target: arbitrary bytes become a CSR matrix (well-formed, mutated or raw) and the
// AML parameters, fed to csr_matrix validation, the hierarchy setup, one cycle, aml_solve and
// one smoother sweep. The contract under test: every input ends in a result or a
// sphaml::error. A crash, a sanitizer report, any other exception, a hang, a matrix that
// passed validation but breaks the CSR contract, or a non-finite result that no status
// reports is a bug (the target aborts, so libFuzzer keeps the input).
//
// Byte layout (read front to back; a missing byte reads as 0, so every input is valid):
//   [0] mode: bits 0-1 structure (0 rows of sorted columns, 1 the same then mutated,
//       2 raw arrays, 3 dense), bit 2 construct without require_diagonal, bit 3 symmetrise
//   [1] theta  [2] epsilon  [3] nu1  [4] nu2  [5] max_levels  [6] coarse_size
//   [7] cycle % 3, interpolation /3 % 3, smoother /9 % 4, second pass /36 % 2, criterion /72 % 3
//   [8] size  [9] truncation  [10] Jacobi omega
//   then the structure (read_structured + mutate, read_raw, or the dense case of run), then the right-hand side.
// make_corpus.py writes seeds in this layout.
//
// Build and run (preset fuzz, clang 14); new inputs go to the first directory, crashes to
// crash-<sha1> files, which belong in tests/fuzz/corpus once fixed:
//   cmake --preset fuzz && cmake --build --preset fuzz
//   mkdir -p /tmp/fuzz-new
//   build/fuzz/tests/fuzz/fuzz_aml -max_total_time=600 -timeout=10 /tmp/fuzz-new tests/fuzz/corpus

#include <omp.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <sphaml/aml/hierarchy.hpp>
#include <sphaml/aml/interpolation/direct_interpolation.hpp>
#include <sphaml/aml/interpolation/extended_i_interpolation.hpp>
#include <sphaml/aml/interpolation/standard_interpolation.hpp>
#include <sphaml/aml/policies.hpp>
#include <sphaml/core/error.hpp>
#include <sphaml/smoother/damped_jacobi.hpp>
#include <sphaml/smoother/gauss_seidel.hpp>
#include <sphaml/smoother/gauss_seidel_silva.hpp>
#include <sphaml/smoother/symmetric_gauss_seidel.hpp>
#include <sphaml/solver/aml_solver.hpp>
#include <sphaml/sparse/csr_matrix.hpp>

namespace {

using matrix = sphaml::sparse::csr_matrix<double, std::int32_t>;
using offset = matrix::offset_type;

// Sizes stay small so one execution takes well under a millisecond.
constexpr int max_rows = 64;
constexpr int max_entries_per_row = 8;

[[noreturn]] void bug(const std::string& what)
{
    std::fprintf(stderr, "fuzz_aml: contract broken: %s\n", what.c_str());
    std::fflush(stderr);
    std::abort();
}

class byte_reader {
public:
    byte_reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
    std::uint8_t u8() { return p_ < end_ ? *p_++ : 0; }
    std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
    bool empty() const { return p_ >= end_; }

private:
    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

// Edge values: zero, signed zero, tiny, huge, subnormal, non-finite, near-cancelling.
double special(unsigned k)
{
    constexpr double inf = std::numeric_limits<double>::infinity();
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    constexpr double dmax = std::numeric_limits<double>::max();
    constexpr double dmin = std::numeric_limits<double>::denorm_min();
    constexpr double eps = std::numeric_limits<double>::epsilon();
    static const double table[32] = {0.0,   -0.0,  1e-300, -1e-300, 1e300, -1e300, dmin,  -dmin,
                                     dmax,  -dmax, nan,    -nan,    inf,   -inf,   1e-8,  -1e-8,
                                     1e8,   -1e8,  0.1,    -0.1,    1. / 3, -1. / 3, 2.0,  -2.0,
                                     1e-16, -1e-16, 1e16,  -1e16,   eps,   -eps,   0.5,   -0.5};
    return table[k % 32];
}

// A matrix entry: mostly moderate negative couplings (as in M-matrices), some positive,
// a quarter of -1 (Laplacian stencils), and the edge values.
double entry_value(std::uint8_t b)
{
    if (b < 96) return -(b + 1) / 16.0;
    if (b < 160) return (b - 95) / 16.0;
    if (b < 224) return -1.0;
    return special(b - 224u);
}

// A diagonal: a multiple 0.5 ... 2.5 of the row's absolute off-diagonal sum (exactly 1, a
// zero row sum, for one code in eight), or an edge value.
double diagonal_value(std::uint8_t b, double off_sum)
{
    if (b >= 224) return special(b - 224u);
    const double base = off_sum > 0.0 ? off_sum : 1.0;
    if (b % 8 == 0) return base;
    return base * (0.5 + 2.0 * b / 223.0);
}

double theta_of(std::uint8_t b)
{
    static const double bad[8] = {0.0, 1.0, -0.25, std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::infinity(), 1.5, 1e-300, std::nextafter(1.0, 0.0)};
    if (b < 8) return bad[b];
    return 0.01 + 0.98 * (b - 8) / 247.0;
}

double epsilon_of(std::uint8_t b)
{
    static const double bad[6] = {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                  -0.0, 1e300, -std::numeric_limits<double>::infinity()};
    if (b < 6) return bad[b];
    return (b - 6) / 50.0;
}

double truncation_of(std::uint8_t b, double fallback)
{
    static const double bad[4] = {-0.1, 1.0, std::numeric_limits<double>::quiet_NaN(), 0.999};
    if (b < 4) return bad[b];
    if (b >= 128) return fallback; // the policy's default half of the time
    return 0.9 * (b - 4) / 123.0;
}

double omega_of(std::uint8_t b)
{
    static const double bad[4] = {0.0, -1.0, 2.5, std::numeric_limits<double>::quiet_NaN()};
    if (b < 4) return bad[b];
    return 2.0 * (b - 3) / 252.0;
}

std::int64_t coarse_size_of(std::uint8_t b)
{
    static const std::int64_t bad[4] = {-1, 0, std::numeric_limits<std::int64_t>::min(),
                                        std::numeric_limits<std::int64_t>::max()};
    if (b < 4) return bad[b];
    return (b - 4) % 70 + 1;
}

struct arrays {
    std::int32_t rows = 0, cols = 0;
    std::vector<offset> row_ptr{0};
    std::vector<std::int32_t> col;
    std::vector<double> val;
};

// Rows of up to 8 off-diagonal entries at columns i+1+offset (mod n) plus the diagonal;
// symmetrise mirrors every entry (the SPH matrices are symmetric in structure).
arrays read_structured(byte_reader& in, int n, bool symmetrise)
{
    std::vector<std::map<std::int32_t, double>> rows(static_cast<std::size_t>(n));
    std::vector<std::uint8_t> diag_code(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const int count = in.u8() % (max_entries_per_row + 1);
        for (int k = 0; k < count; ++k) {
            const int j = (i + 1 + in.u8()) % n;
            const double v = entry_value(in.u8());
            if (j == i) continue;
            rows[static_cast<std::size_t>(i)].emplace(j, v);
            if (symmetrise) rows[static_cast<std::size_t>(j)].emplace(i, v);
        }
        diag_code[static_cast<std::size_t>(i)] = in.u8();
    }
    arrays a;
    a.rows = a.cols = n;
    for (int i = 0; i < n; ++i) {
        auto& r = rows[static_cast<std::size_t>(i)];
        double off_sum = 0.0;
        for (const auto& [j, v] : r) off_sum += std::fabs(v);
        r[i] = diagonal_value(diag_code[static_cast<std::size_t>(i)], off_sum);
        for (const auto& [j, v] : r) {
            a.col.push_back(j);
            a.val.push_back(v);
        }
        a.row_ptr.push_back(static_cast<offset>(a.col.size()));
    }
    return a;
}

// Up to 8 edits that break the CSR contract in the ways a caller's arrays can.
void mutate(byte_reader& in, arrays& a)
{
    const int edits = 1 + in.u8() % 8;
    for (int e = 0; e < edits && !in.empty(); ++e) {
        const std::uint8_t op = in.u8(), where = in.u8(), what = in.u8();
        switch (op % 8) {
        case 0: a.row_ptr[where % a.row_ptr.size()] = static_cast<std::int8_t>(what); break;
        case 1: a.row_ptr[where % a.row_ptr.size()] += static_cast<std::int8_t>(what); break;
        case 2:
            if (!a.col.empty()) a.col[where % a.col.size()] = static_cast<std::int8_t>(what);
            break;
        case 3:
            if (a.col.size() >= 2) std::swap(a.col[where % (a.col.size() - 1)], a.col[where % (a.col.size() - 1) + 1]);
            break;
        case 4:
            if (!a.val.empty()) a.val[where % a.val.size()] = special(what);
            break;
        case 5:
            if (what % 2 && !a.col.empty()) a.col.pop_back();
            else if (!a.val.empty()) a.val.pop_back();
            break;
        case 6:
            if (what % 2) a.rows = static_cast<std::int32_t>(a.rows + static_cast<std::int8_t>(where) % 3);
            else a.cols = static_cast<std::int32_t>(a.cols + static_cast<std::int8_t>(where) % 3);
            break;
        case 7: // remove one entry consistently (may remove a diagonal)
            if (!a.col.empty() && where % a.col.size() < a.val.size()) { // val may be short (case 5)
                const std::size_t k = where % a.col.size();
                a.col.erase(a.col.begin() + static_cast<std::ptrdiff_t>(k));
                a.val.erase(a.val.begin() + static_cast<std::ptrdiff_t>(k));
                for (auto& p : a.row_ptr)
                    if (p > static_cast<offset>(k)) --p;
            }
            break;
        }
    }
}

// Arrays straight from bytes: any shape from -128 to 127, row pointers absolute or cumulative.
arrays read_raw(byte_reader& in)
{
    arrays a;
    const std::uint8_t flags = in.u8();
    a.rows = in.i8();
    a.cols = flags & 1 ? a.rows : in.i8();
    const int rp_len = in.u8() % (max_rows + 3);
    a.row_ptr.clear();
    offset sum = 0;
    for (int k = 0; k < rp_len; ++k) {
        const offset v = in.i8();
        sum += v;
        a.row_ptr.push_back(flags & 2 ? sum : v);
    }
    const int nnz = in.u8() % (max_rows * 2 + 1);
    for (int k = 0; k < nnz; ++k) a.col.push_back(in.i8());
    const int nval = flags & 4 ? nnz : in.u8() % (max_rows * 2 + 1);
    for (int k = 0; k < nval; ++k) a.val.push_back(entry_value(in.u8()));
    return a;
}

struct setup {
    int interpolation = 0, smoother = 0, criterion = 0;
    bool second_pass = true;
    sphaml::aml::cycle_params cycle;
    double theta = 0.25, epsilon = 0.35, omega = 0.8;
    std::uint8_t truncation_code = 255;
    int max_levels = 30;
    std::int64_t coarse_size = 32;
};

bool all_finite(const std::vector<double>& v)
{
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

// The CSR contract csr_matrix promises once its constructor has returned.
void check_valid(const matrix& m, bool require_diagonal, const char* what)
{
    const auto fail = [&](const std::string& why) { bug(std::string(what) + " passed validation but " + why); };
    const auto& rp = m.row_ptr();
    if (m.rows() < 0 || m.cols() < 0) fail("has a negative shape");
    if (rp.size() != static_cast<std::size_t>(m.rows()) + 1 || rp.front() != 0) fail("has bad row pointers");
    if (static_cast<std::size_t>(rp.back()) != m.col_idx().size() || m.col_idx().size() != m.values().size())
        fail("has inconsistent array sizes");
    for (std::int32_t i = 0; i < m.rows(); ++i) {
        if (rp[static_cast<std::size_t>(i) + 1] < rp[static_cast<std::size_t>(i)]) fail("has decreasing row pointers");
        for (auto k = rp[static_cast<std::size_t>(i)]; k < rp[static_cast<std::size_t>(i) + 1]; ++k) {
            const auto c = m.col_idx()[static_cast<std::size_t>(k)];
            if (c < 0 || c >= m.cols()) fail("has a column out of range");
            if (k > rp[static_cast<std::size_t>(i)] && c <= m.col_idx()[static_cast<std::size_t>(k) - 1])
                fail("has unsorted columns");
            if (!std::isfinite(m.values()[static_cast<std::size_t>(k)])) fail("has a non-finite value");
        }
    }
    if (require_diagonal && (m.rows() != m.cols() || !m.has_diagonal_index())) fail("has no diagonal index");
    if (m.has_diagonal_index() && m.rows() == m.cols())
        for (std::int32_t i = 0; i < m.rows(); ++i) {
            const auto d = m.diagonal()[static_cast<std::size_t>(i)];
            if (d < rp[static_cast<std::size_t>(i)] || d >= rp[static_cast<std::size_t>(i) + 1] ||
                m.col_idx()[static_cast<std::size_t>(d)] != i)
                fail("has a wrong diagonal index at row " + std::to_string(i));
            if (require_diagonal && m.values()[static_cast<std::size_t>(d)] == 0.0) fail("has a zero diagonal");
        }
}

template <class Policies>
void run_aml(const matrix& a, const std::vector<double>& b, const setup& s)
{
    using hierarchy = sphaml::aml::hierarchy<double, std::int32_t, Policies>;
    typename hierarchy::params prm;
    prm.strength.theta = s.theta;
    prm.split.second_pass = s.second_pass;
    prm.interpolation.truncation = truncation_of(s.truncation_code, prm.interpolation.truncation);
    if constexpr (requires { prm.interpolation.epsilon; }) prm.interpolation.epsilon = s.epsilon;
    if constexpr (requires { prm.smoother.omega; }) prm.smoother.omega = s.omega;
    prm.max_levels = s.max_levels;
    prm.coarse_size = s.coarse_size;

    const hierarchy h(a, prm);
    if (h.levels() < 1 || &h.level_matrix(0) != &a || h.report().levels.size() != h.levels())
        bug("hierarchy reports inconsistent levels");
    for (std::size_t l = 0; l < h.levels(); ++l) {
        const auto& al = h.level_matrix(l);
        if (al.rows() != al.cols() || !al.has_diagonal_index()) bug("level " + std::to_string(l) + " not square with a diagonal");
        if (l + 1 < h.levels()) {
            const auto& p = h.prolongation(l);
            const auto& r = h.restriction(l);
            if (p.rows() != al.rows() || p.cols() != h.level_matrix(l + 1).rows() || r.rows() != p.cols() ||
                r.cols() != p.rows())
                bug("prolongation / restriction of level " + std::to_string(l) + " have the wrong shape");
            if (h.level_matrix(l + 1).rows() >= al.rows()) bug("level " + std::to_string(l + 1) + " does not coarsen");
        }
    }

    // One cycle from zero. It reports nothing itself, so a non-finite x is only a bug when
    // aml_solve, whose first iteration is this very cycle (one thread: deterministic), then
    // claims success.
    std::vector<double> x(b.size(), 0.0);
    h.cycle(s.cycle, b, x);
    const bool cycle_finite = all_finite(x);

    sphaml::solver::aml_solve_params sp;
    sp.cycle = s.cycle;
    sp.stopping.max_iterations = 3;
    sp.stopping.criterion = static_cast<sphaml::solver::stopping_criterion>(s.criterion);
    std::vector<double> y(b.size(), 0.0);
    const auto rep = sphaml::solver::aml_solve(h, b, y, sp);
    using sphaml::solver::solve_status;
    if (!all_finite(y)) bug(std::string("aml_solve returned a non-finite iterate with status ") + to_string(rep.status));
    if (!cycle_finite && (rep.status == solve_status::converged || rep.status == solve_status::max_iterations))
        bug(std::string("the first cycle is non-finite but aml_solve says ") + to_string(rep.status));
    if (rep.status == solve_status::converged && !std::isfinite(rep.relative_residual))
        bug("aml_solve converged with a non-finite residual");

    // One sweep of the level's smoother on the finest matrix (its preconditions hold here).
    typename hierarchy::smoother_type smoother(a, prm.smoother);
    std::vector<double> z(b.size(), 0.0);
    (void)smoother.sweep(a, b, z);
}

template <template <class, class> class Smoother>
void run_with_smoother(const matrix& a, const std::vector<double>& b, const setup& s)
{
    using base = sphaml::aml::with_smoother<Smoother>;
    struct direct : base { using interpolation = sphaml::aml::direct_interpolation; };
    struct extended : base { using interpolation = sphaml::aml::extended_i_interpolation; };
    switch (s.interpolation) {
    case 0: run_aml<base>(a, b, s); break;
    case 1: run_aml<direct>(a, b, s); break;
    default: run_aml<extended>(a, b, s); break;
    }
}

void run(const std::uint8_t* data, std::size_t size)
{
    byte_reader in(data, size);
    const std::uint8_t mode = in.u8();
    setup s;
    s.theta = theta_of(in.u8());
    s.epsilon = epsilon_of(in.u8());
    s.cycle.nu1 = in.u8() % 8 - 1;
    s.cycle.nu2 = in.u8() % 8 - 1;
    s.max_levels = in.u8() % 34 - 1;
    s.coarse_size = coarse_size_of(in.u8());
    const std::uint8_t shape = in.u8();
    s.cycle.type = static_cast<sphaml::aml::cycle_type>(shape % 3);
    s.interpolation = shape / 3 % 3;
    s.smoother = shape / 9 % 4;
    s.second_pass = shape / 36 % 2 == 0;
    s.criterion = shape / 72 % 3;
    const std::uint8_t size_code = in.u8();
    s.truncation_code = in.u8();
    s.omega = omega_of(in.u8());

    const bool require_diagonal = (mode & 4) == 0;
    matrix a;
    switch (mode % 4) {
    case 0:
    case 1: {
        arrays r = read_structured(in, size_code % (max_rows + 1), (mode & 8) != 0);
        if (mode % 4 == 1) mutate(in, r);
        a = matrix(r.rows, r.cols, std::move(r.row_ptr), std::move(r.col), std::move(r.val), require_diagonal);
        break;
    }
    case 2: {
        arrays r = read_raw(in);
        a = matrix(r.rows, r.cols, std::move(r.row_ptr), std::move(r.col), std::move(r.val), require_diagonal);
        break;
    }
    default: { // dense, up to 16 x 16, sometimes with the wrong number of values
        const int n = size_code % 17;
        const bool short_by_one = (mode & 8) != 0;
        std::vector<double> dense(static_cast<std::size_t>(n * n) - (short_by_one && n > 0 ? 1 : 0));
        for (auto& v : dense) v = in.u8() < 128 ? 0.0 : entry_value(in.u8());
        for (int i = 0; i < n && !short_by_one; ++i) // a diagonal unless its byte says otherwise
            if (in.u8() < 224) dense[static_cast<std::size_t>(i * n + i)] = diagonal_value(in.u8() % 224, 4.0);
        a = sphaml::sparse::from_dense<double, std::int32_t>(n, n, dense, require_diagonal);
        break;
    }
    }
    check_valid(a, require_diagonal, "the input matrix");

    // Right-hand side: finite moderate values (or 1 once the bytes run out).
    std::vector<double> b(static_cast<std::size_t>(a.rows()));
    for (auto& v : b) v = in.empty() ? 1.0 : entry_value(in.u8() % 224);

    switch (s.smoother) {
    case 0: run_with_smoother<sphaml::smoother::gauss_seidel>(a, b, s); break;
    case 1: run_with_smoother<sphaml::smoother::gauss_seidel_silva>(a, b, s); break;
    case 2: run_with_smoother<sphaml::smoother::symmetric_gauss_seidel>(a, b, s); break;
    default: run_with_smoother<sphaml::smoother::damped_jacobi>(a, b, s); break;
    }
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    // One thread: executions are deterministic (G-S-S is then plain Gauss-Seidel), so every
    // crash reproduces; races are ThreadSanitizer's job (preset tsan).
    omp_set_num_threads(1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    try {
        run(data, size);
    } catch (const sphaml::error&) {
        // The documented way to refuse an input.
    } catch (const std::exception& e) {
        bug(std::string("exception that is not a sphaml::error: ") + e.what());
    }
    return 0;
}
