// sphaml-tolerance: how far the iteration error stays from the discretization error at each
// stopping tolerance of sphaml::poisson_solver, on every scene, operator and size of the study.
//
// For each system the reference ψ* is the facade's solve to ‖b − Aψ‖/‖b‖ ≤ 1e-14 (its
// iteration error is 1e-4 of the smallest tolerance measured), the discretization error is
// ‖ψ* − Ψ‖∞, and each tolerance's solve from zero gives the iteration error ‖ψ − ψ*‖∞ and its
// iterations. The scenes are C1 and C2 of the study and H, a harmonic field set by non-zero
// Dirichlet values. Writes tolerance.md and tolerance.json to --out.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "sphaml_git_revision.h" // SPHAML_GIT_REVISION, written at every build

namespace {

using namespace sphaml_tools;

struct row {
    int dim = 2;
    std::string case_name, op;
    double eta = 0.0;
    std::int64_t np = 0, n = 0;
    std::string configuration, reference_status;
    double discretization = 0.0;
    std::vector<double> ratio; // iteration error / discretization error, per tolerance
    std::vector<int> iterations;
    std::vector<std::string> status; // how each tolerance's solve ended
    std::vector<bool> by_backward;    // converged on the backward error, not the residual
};

double max_difference(const std::vector<double>& x, const std::vector<double>& y)
{
    double m = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) m = std::max(m, std::abs(x[i] - y[i]));
    return m;
}

/// H: a harmonic field with non-zero Dirichlet values and no source, Ψ = eˣ sin y in 2D and
/// Ψ = e^{√2 x} sin y sin z in 3D. Its right-hand side comes from the walls alone, so the
/// relative residual says least about the interior error there.
template <int Dim>
sphaml::scene::function_scene<double, Dim> harmonic_scene()
{
    if constexpr (Dim == 2) {
        auto psi = [](double x, double y) { return std::exp(x) * std::sin(y); };
        return {"H-2D", [](double, double) { return 0.0; }, psi, psi};
    } else {
        auto psi = [](double x, double y, double z) { return std::exp(std::sqrt(2.0) * x) * std::sin(y) * std::sin(z); };
        return {"H-3D", [](double, double, double) { return 0.0; }, psi, psi};
    }
}

template <int Dim>
row measure(const case_options& opt, const std::vector<double>& tolerances, bool quiet)
{
    using namespace sphaml;
    const auto ps = opt.case_name == "H"
                        ? sphaml_tools::detail::prepare_with<Dim, sph::quintic_spline<double, Dim>>(opt, harmonic_scene<Dim>())
                        : prepare_scene<Dim>(opt);
    row r;
    r.dim = Dim;
    r.case_name = opt.case_name;
    r.op = opt.laplacian;
    r.eta = opt.eta;
    r.np = opt.np;
    r.n = ps.sys.unknowns();
    solver::poisson_solver_options po;
    po.tolerance = 1e-14;
    po.backward_tolerance = 0.0; // the reference iterates until the residual stagnates
    const solver::poisson_solver<double, std::int32_t> s(ps.sys.matrix, po);
    std::vector<double> reference;
    const auto ref = s.solve(ps.sys.rhs, reference);
    r.configuration = ref.configuration;
    // Below round-off the true-residual check ends `stagnated` at the attainable accuracy:
    // that iterate is still the best reference there is.
    r.reference_status = solver::to_string(ref.status);
    r.discretization = scene::measure_error(ps.particles, ps.sys, ps.scene, reference).linf;
    po.backward_tolerance = solver::poisson_solver_options{}.backward_tolerance;
    for (double tol : tolerances) {
        po.tolerance = tol;
        const solver::poisson_solver<double, std::int32_t> st(ps.sys.matrix, po);
        std::vector<double> psi;
        const auto rep = st.solve(ps.sys.rhs, psi);
        r.ratio.push_back(max_difference(psi, reference) / r.discretization);
        r.iterations.push_back(rep.iterations);
        r.status.push_back(solver::to_string(rep.status));
        r.by_backward.push_back(rep.converged() && rep.relative_residual > tol);
    }
    if (!quiet)
        std::fprintf(stderr, "sphaml-tolerance: %dD %s %s eta=%g Np=%lld: %s, discretization error %.3e\n", Dim,
                     opt.case_name.c_str(), opt.laplacian.c_str(), opt.eta, static_cast<long long>(opt.np),
                     r.configuration.c_str(), r.discretization);
    return r;
}

std::string fmt(const char* f, double v)
{
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sphaml-tolerance: iteration error against discretization error at each stopping tolerance"};
    std::string out_dir = "results";
    std::int64_t min_np = 16, max_np = 512, min_np_3d = 8, max_np_3d = 32;
    int threads = 0;
    bool quiet = false;
    std::vector<double> tolerances{1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
    app.add_option("--out", out_dir, "output directory (default results)");
    app.add_option("--min-np", min_np, "smallest 2D Np (default 16); Np doubles")->check(CLI::Range(2, 1 << 14));
    app.add_option("--max-np", max_np, "largest 2D Np (default 512)")->check(CLI::Range(2, 1 << 14));
    app.add_option("--min-np-3d", min_np_3d, "smallest 3D Np (default 8)")->check(CLI::Range(2, 1 << 10));
    app.add_option("--max-np-3d", max_np_3d, "largest 3D Np (default 32; 0: no 3D)")->check(CLI::Range(0, 1 << 10));
    app.add_option("--tols", tolerances, "stopping tolerances on |b-Ax|/|b| (default 1e-6 ... 1e-12)");
    app.add_option("--threads", threads, "OpenMP threads (default: all)")->check(CLI::Range(0, 4096));
    app.add_flag("--quiet", quiet, "no progress lines on stderr");
    return run_tool("sphaml-tolerance", app, argc, argv, [&] {
        for (double t : tolerances) {
            sphaml::solver::poisson_solver_options po;
            po.tolerance = t;
            po.validate();
        }
        if (min_np > max_np)
            throw sphaml::invalid_parameter("min-np = " + std::to_string(min_np) + " > max-np = " +
                                            std::to_string(max_np));
        std::filesystem::create_directories(out_dir);
        if (threads > 0) omp_set_num_threads(threads);
        std::vector<row> rows;
        for (int dim : {2, 3}) {
            const std::int64_t lo = dim == 2 ? min_np : min_np_3d, hi = dim == 2 ? max_np : max_np_3d;
            for (const char* c : {"C1", "C2", "H"})
                for (const char* op : {"brookshaw", "lsq2"})
                    for (double eta : {0.0, 0.499999})
                        for (std::int64_t np = lo; np <= hi; np *= 2) {
                            case_options o;
                            o.dim = dim;
                            o.case_name = c;
                            o.laplacian = op;
                            o.eta = eta;
                            o.np = np;
                            o.threads = threads;
                            rows.push_back(dim == 2 ? measure<2>(o, tolerances, quiet) : measure<3>(o, tolerances, quiet));
                        }
        }
        // The markdown: per tolerance, the largest ratio and the mean iterations; then every row.
        std::ostringstream md;
        md << "# Iteration error against discretization error, by stopping tolerance\n\n"
           << "sphaml-tolerance, revision " << SPHAML_GIT_REVISION << ", " << omp_get_max_threads()
           << " threads, GCC " __VERSION__ << ". sphaml::poisson_solver (auto) to |b - A psi|/|b| <= tol; "
              "ratio = ||psi - psi*||inf / ||psi* - Psi||inf, psi* the solve to 1e-14; "
              "b: converged on the backward error (|b - A psi|/|b| out of reach, see poisson_solver_options).\n\n"
           << "| tol | largest ratio | its (mean) | rows with ratio > 0.1 | converged on the backward error | not converged |\n"
              "|---|---|---|---|---|---|\n";
        for (std::size_t t = 0; t < tolerances.size(); ++t) {
            double worst = 0.0, its = 0.0;
            int over = 0, backward = 0, failed = 0;
            for (const auto& r : rows) {
                worst = std::max(worst, r.ratio[t]);
                its += r.iterations[t];
                over += r.ratio[t] > 0.1;
                backward += r.by_backward[t];
                failed += r.status[t] != "converged";
            }
            md << "| " << fmt("%g", tolerances[t]) << " | " << fmt("%.3g", worst) << " | "
               << fmt("%.1f", its / static_cast<double>(rows.size())) << " | " << over << " of " << rows.size()
               << " | " << backward << " | " << failed << " |\n";
        }
        md << "\n| dim | case | operator | eta | Np | n | configuration | disc. error |";
        for (double t : tolerances) md << " " << fmt("%g", t) << ": ratio (its) |";
        md << "\n|---|---|---|---|---|---|---|---|";
        for (std::size_t t = 0; t < tolerances.size(); ++t) md << "---|";
        md << "\n";
        std::ostringstream js;
        js << "{\"revision\":\"" << SPHAML_GIT_REVISION << "\",\"threads\":" << omp_get_max_threads() << ",\"tolerances\":"
           << "[";
        for (std::size_t t = 0; t < tolerances.size(); ++t) js << (t ? "," : "") << json_object::number(tolerances[t]);
        js << "],\"rows\":[";
        for (std::size_t k = 0; k < rows.size(); ++k) {
            const auto& r = rows[k];
            md << "| " << r.dim << " | " << r.case_name << " | " << r.op << " | " << fmt("%g", r.eta) << " | " << r.np
               << " | " << r.n << " | " << r.configuration << " | " << fmt("%.3e", r.discretization) << " |";
            for (std::size_t t = 0; t < tolerances.size(); ++t)
                md << " " << fmt("%.2g", r.ratio[t]) << " (" << r.iterations[t]
                   << (r.status[t] != "converged" ? ", " + r.status[t] : r.by_backward[t] ? ", b" : "") << ") |";
            md << "\n";
            json_object j;
            std::vector<double> its(r.iterations.begin(), r.iterations.end());
            j.add("dim", r.dim).add("case", r.case_name).add("operator", r.op).add("eta", r.eta).add("np", r.np)
                .add("n", r.n).add("configuration", r.configuration).add("reference_status", r.reference_status)
                .add("discretization_error", r.discretization).add("ratio", r.ratio).add("iterations", its);
            std::string statuses;
            for (std::size_t t = 0; t < r.status.size(); ++t) statuses += (t ? "," : "") + r.status[t];
            j.add("statuses", statuses);
            js << (k ? "," : "") << j.str();
        }
        js << "]}\n";
        write_atomically(out_dir + "/tolerance.md", md.str());
        write_atomically(out_dir + "/tolerance.json", js.str());
        if (!quiet) std::fprintf(stderr, "sphaml-tolerance: wrote %s/tolerance.md and tolerance.json\n", out_dir.c_str());
        return 0;
    });
}
