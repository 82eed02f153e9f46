// sphaml-bench-reuse: what a hierarchy costs when it is reused.
//   right-hand sides  C1 and C2 on the same particles give the same matrix: one setup, both
//                     solves, against a setup per scene
//   refresh           the same particles with values changed by a symmetric perturbation of
//                     1 %, 10 % and 50 % (kept an M-matrix with the original row sums):
//                     hierarchy::refresh (P recomputed on the kept splitting, or P kept)
//                     against a fresh setup — seconds and AML-CG iterations to 1e-8
// Brookshaw operator, quintic kernel, kappa = 1, the fast hierarchy (HMIS + extended+i P_max 4,
// V(1,1) hybrid Gauss-Seidel with backward post-sweep), medians of --repetitions. Markdown on
// stdout, optionally JSON (--json FILE, written to a temporary name and renamed).

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "text_format.hpp"

#include "sphaml_git_revision.h" // SPHAML_GIT_REVISION, written at every build

namespace {

using namespace sphaml;
using namespace sphaml_tools;
using matrix_t = sparse::csr_matrix<double, std::int32_t>;
using hierarchy_t = aml::hierarchy<double, std::int32_t, aml::selectable_policies<smoother::hybrid_gauss_seidel>>;

const aml::cycle_params v11{aml::cycle_type::V, 1, 1, true};

hierarchy_t::params fast_params()
{
    hierarchy_t::params p;
    p.split.kind = aml::split_kind::hmis;
    p.interpolation.kind = aml::interpolation_kind::extended_i;
    p.interpolation.extended_i.max_elements = 4;
    p.smoother.symmetric_matrix = true;
    return p;
}


struct cg_run {
    int iterations = 0;
    double seconds = 0.0;
};

cg_run solve_cg(const matrix_t& a, const hierarchy_t& h, const std::vector<double>& b)
{
    solver::cg_params cp;
    cp.stopping.tolerance = 1e-8;
    cp.stopping.max_iterations = 500;
    std::vector<double> x;
    const auto rep = solver::conjugate_gradient(a, b, x, solver::aml_preconditioner<hierarchy_t>{h, v11}, cp);
    if (!rep.converged())
        throw sphaml::error("AML-CG ended " + std::string(solver::to_string(rep.status)) + ": " + rep.message);
    return {rep.iterations, rep.solve_seconds};
}

/// a with each off-diagonal pair scaled by 1 + delta·u_ij (u_ij = u_ji in [−1, 1], a fixed
/// hash of the pair) and each diagonal set so that the row sums stay the original ones: still
/// symmetric with a positive diagonal and non-positive off-diagonal entries for delta < 1.
matrix_t perturbed(const matrix_t& a, double delta)
{
    matrix_t p = a;
    std::vector<double> row_sum(static_cast<std::size_t>(a.rows()), 0.0);
    for (std::int32_t i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) row_sum[i] += a.values()[k];
    for (std::int32_t i = 0; i < p.rows(); ++i) {
        double off = 0.0;
        for (auto k = p.row_ptr()[i]; k < p.row_ptr()[i + 1]; ++k) {
            const auto j = p.col_idx()[k];
            if (j == i) continue;
            const std::uint64_t lo = static_cast<std::uint64_t>(std::min(i, j)), hi = static_cast<std::uint64_t>(std::max(i, j));
            std::uint64_t z = lo * 0x9E3779B97F4A7C15ull ^ (hi + 0xD1B54A32D192ED03ull);
            z ^= z >> 31;
            z *= 0xBF58476D1CE4E5B9ull;
            z ^= z >> 29;
            const double u = static_cast<double>(z >> 11) / 9007199254740992.0 * 2.0 - 1.0;
            p.values()[k] *= 1.0 + delta * u;
            off += p.values()[k];
        }
        p.values()[p.diagonal()[i]] = row_sum[i] - off;
    }
    return p;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sphaml-bench-reuse: one setup for many right-hand sides, and hierarchy::refresh on new values"};
    std::int64_t np = 512;
    double eta = 0.0;
    int repetitions = 3, threads = 0;
    std::string json_path;
    app.add_option("--np", np, "particle spacings per side (default 512)")->check(CLI::Range(std::int64_t{4}, std::int64_t{8192}));
    app.add_option("--eta", eta, "canonical disorder (default 0)")->check(CLI::Range(0.0, 0.4999999));
    app.add_option("--repetitions", repetitions, "repetitions, medians reported (default 3)")->check(CLI::Range(1, 100));
    app.add_option("--threads", threads, "OpenMP threads (default: all)")->check(CLI::Range(0, 4096));
    app.add_option("--json", json_path, "also write the figures as JSON to this file");
    return run_tool("sphaml-bench-reuse", app, argc, argv, [&] {
        if (threads > 0) omp_set_num_threads(threads);
        auto particles = sph::make_uniform_lattice<double>(np);
        sph::apply_canonical_disorder(particles, {eta, 1});
        const auto c1 = sph::assemble_poisson(particles, scene::c1_polynomial<double>{}, sph::brookshaw_laplacian<>{});
        const auto c2 = sph::assemble_poisson(particles, scene::c2_trigonometric<double>{}, sph::brookshaw_laplacian<>{});
        if (c1.matrix.values() != c2.matrix.values() || c1.matrix.col_idx() != c2.matrix.col_idx())
            throw sphaml::error("C1 and C2 on the same particles gave different matrices");
        const matrix_t& a = c1.matrix;
        json_object j;
        j.add("revision", SPHAML_GIT_REVISION).add("np", np).add("eta", eta).add("threads", omp_get_max_threads())
            .add("repetitions", repetitions).add("unknowns", static_cast<std::int64_t>(a.rows()));
        std::ostringstream md;
        md << "# Reusing a hierarchy: Np " << np << ", eta " << eta << ", " << a.rows() << " unknowns, "
           << omp_get_max_threads() << " threads\n\nRevision " << SPHAML_GIT_REVISION
           << "; Brookshaw, HMIS + extended+i (P_max 4), AML-CG V(1,1) hybrid GS to 1e-8; medians of " << repetitions
           << ".\n\n";

        // One setup, two right-hand sides.
        std::vector<double> setup_s, c1_s, c2_s;
        int c1_its = 0, c2_its = 0;
        for (int rep = 0; rep < repetitions; ++rep) {
            const hierarchy_t h(a, fast_params());
            setup_s.push_back(h.report().seconds);
            const auto r1 = solve_cg(a, h, c1.rhs), r2 = solve_cg(a, h, c2.rhs);
            c1_s.push_back(r1.seconds);
            c2_s.push_back(r2.seconds);
            c1_its = r1.iterations;
            c2_its = r2.iterations;
        }
        const double su = median(setup_s), s1 = median(c1_s), s2 = median(c2_s);
        md << "## One setup, C1 and C2\n\n| | seconds | iterations |\n|---|---|---|\n| setup (once) | " << fmt("%.3f", su)
           << " | |\n| solve C1 | " << fmt("%.3f", s1) << " | " << c1_its << " |\n| solve C2 | " << fmt("%.3f", s2) << " | "
           << c2_its << " |\n\nBoth scenes with one setup: " << fmt("%.3f", su + s1 + s2) << " s; with a setup each: "
           << fmt("%.3f", 2 * su + s1 + s2) << " s (" << fmt("%.2f", (su + s1 + s2) / (2 * su + s1 + s2))
           << " of it). The extra right-hand side costs its solve alone, " << fmt("%.2f", s2 / (su + s1))
           << " of the first scene's setup + solve.\n\n";
        j.add("setup_s", su).add("solve_c1_s", s1).add("solve_c2_s", s2).add("iterations_c1", c1_its)
            .add("iterations_c2", c2_its);

        // Refresh against a fresh setup.
        md << "## refresh() on perturbed values\n\n| change | fresh setup s | its | refresh (new P) s | its | "
              "refresh (P kept) s | its |\n|---|---|---|---|---|---|---|\n";
        std::string rows = "[";
        for (const double delta : {0.01, 0.10, 0.50}) {
            const matrix_t ap = perturbed(a, delta);
            std::vector<double> fresh_s, new_p_s, kept_p_s;
            int fresh_its = 0, new_p_its = 0, kept_p_its = 0;
            for (int rep = 0; rep < repetitions; ++rep) {
                const hierarchy_t fresh(ap, fast_params());
                fresh_s.push_back(fresh.report().seconds);
                fresh_its = solve_cg(ap, fresh, c1.rhs).iterations;
                hierarchy_t h(a, fast_params());
                h.refresh(ap, true);
                new_p_s.push_back(h.report().seconds);
                new_p_its = solve_cg(ap, h, c1.rhs).iterations;
                hierarchy_t k(a, fast_params());
                k.refresh(ap, false);
                kept_p_s.push_back(k.report().seconds);
                kept_p_its = solve_cg(ap, k, c1.rhs).iterations;
            }
            const double f = median(fresh_s), n = median(new_p_s), kp = median(kept_p_s);
            md << "| " << fmt("%g", 100 * delta) << " % | " << fmt("%.3f", f) << " | " << fresh_its << " | "
               << fmt("%.3f", n) << " (" << fmt("%.2f", n / f) << ") | " << new_p_its << " | " << fmt("%.3f", kp) << " ("
               << fmt("%.2f", kp / f) << ") | " << kept_p_its << " |\n";
            json_object row;
            row.add("delta", delta).add("fresh_setup_s", f).add("fresh_iterations", fresh_its).add("refresh_new_p_s", n)
                .add("refresh_new_p_iterations", new_p_its).add("refresh_kept_p_s", kp)
                .add("refresh_kept_p_iterations", kept_p_its);
            if (rows.size() > 1) rows += ','; // appended apart: GCC 12's -Wrestrict misfires on "," + std::string&&
            rows += row.str();
        }
        j.add_json("refresh", rows + "]");
        md << "\nThe refresh seconds are the hierarchy's own setup report (Galerkin products, smoothers, coarsest "
              "factorisation; with a new P also strength and interpolation); in brackets, their ratio to the fresh "
              "setup. The values change by a symmetric factor 1 + delta u_ij, u_ij in [-1, 1], with each diagonal "
              "keeping its row sum.\n";
        std::cout << md.str();
        if (!json_path.empty()) write_atomically(json_path, j.str() + "\n");
        return 0;
    });
}
