// sphaml-richardson: repeated Richardson extrapolation (RRE) at the fixed sensor particles.
//
//   one scene    sphaml-richardson --case C1 --operator lsq2 --eta 0 --max-np 512 [--precision quad]
//                solves Np = min-np, 2 min-np, ... max-np, extrapolates the 49 sensor values
//                and prints, per Np, the sensor error at each level (when the scene has an exact
//                solution), the apparent orders and the error estimate; --case unit-source
//                (∇²Ψ = 1, Ψ = 0 on the walls: no closed form) reports the estimates only.
//   the section  sphaml-richardson --all --out DIR
//                C1 and C2 × Brookshaw and least squares × uniform and disordered, in double to
//                --max-np, and the least-squares uniform cases again in __float128 to
//                --quad-max-np: richardson.md (tables) and richardson.json (for the chart
//                bench/scripts/plot_richardson.py).
// Every solve runs sphaml::poisson_solver far below the discretization error (relative residual
// 1e-14 or backward error 1e-15 in double; 1e-30 / 1e-32 in quadruple precision).

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

#include "cli_common.hpp"

#include "sphaml_git_revision.h" // SPHAML_GIT_REVISION, written at every build

namespace {

using namespace sphaml;
using namespace sphaml_tools;

struct settings {
    std::string case_name = "C1";
    std::string op = "lsq2";
    double eta = 0.0;
    std::uint64_t seed = 1;
    std::int64_t min_np = 8, max_np = 512;
    std::string precision = "double";
    std::string orders = "given";
    // NaN: the operator's measured orders (least squares 2, 3, 4, …; Brookshaw 1, 2, 3, …)
    double first_order = NAN, order_step = NAN;
};

/// The given orders of the operator, unless the command line set them.
settings with_operator_orders(settings s)
{
    if (std::isnan(s.first_order)) s.first_order = s.op == "lsq2" ? 2.0 : 1.0;
    if (std::isnan(s.order_step)) s.order_step = 1.0;
    return s;
}

std::string fmt(const char* f, double v)
{
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

/// One solution of a sequence: how its solve ended and what it cost.
struct solution_record {
    std::int64_t np = 0;
    std::int64_t unknowns = 0;
    std::string status, configuration;
    int iterations = 0;
    double seconds = 0.0; // assembly + setup + solve
};

/// The sensor values of Np = min_np … max_np, and the exact values when the scene has them.
template <class Scalar>
struct sequence {
    std::vector<scene::sensor_values<Scalar, 2>> samples;
    std::vector<Scalar> exact; // at each sensor; empty without an exact solution
    std::vector<solution_record> runs;
    std::string scene_name;
};

template <class Scalar, class Scene>
sequence<Scalar> solve_sequence(const Scene& sc, const settings& s, bool quiet)
{
    constexpr bool quad = !std::is_same_v<Scalar, double>;
    sequence<Scalar> out;
    out.scene_name = sc.name();
    for (std::int64_t np = s.min_np; np <= s.max_np; np *= 2) {
        stopwatch clock;
        auto particles = sph::make_uniform_lattice<Scalar>(np);
        sph::apply_canonical_disorder(particles, {s.eta, s.seed});
        using kernel = sph::quintic_spline<Scalar, 2>;
        const auto sys = s.op == "lsq2" ? sph::assemble_poisson(particles, sc, sph::least_squares_laplacian<kernel>{})
                                        : sph::assemble_poisson(particles, sc, sph::brookshaw_laplacian<kernel>{});
        solver::poisson_solver_options po;
        po.tolerance = quad ? 1e-30 : 1e-14;
        po.backward_tolerance = quad ? 1e-32 : 1e-15;
        po.max_iterations = 400;
        const solver::poisson_solver<Scalar, std::int32_t> ps(sys.matrix, po);
        std::vector<Scalar> psi(sys.rhs.size(), Scalar(0));
        const auto rep = ps.solve(sys.rhs, psi);
        solution_record r;
        r.np = np;
        r.unknowns = static_cast<std::int64_t>(sys.unknowns());
        r.status = solver::to_string(rep.status);
        r.configuration = rep.configuration;
        r.iterations = rep.iterations;
        r.seconds = clock.seconds();
        if (!quiet)
            std::fprintf(stderr, "[richardson] %s %s eta=%g Np=%lld %s: %s in %d iterations, %.2f s\n", sc.name().c_str(),
                         s.op.c_str(), s.eta, static_cast<long long>(np), quad ? "quad" : "double", r.status.c_str(),
                         r.iterations, r.seconds);
        // An extrapolation of values that carry an iteration error would measure the solver.
        if (!rep.converged())
            throw sphaml::error("Np = " + std::to_string(np) + ": the solve ended " + r.status + " (" + rep.message +
                                "), so its sensor values cannot be extrapolated");
        out.runs.push_back(r);
        out.samples.push_back(scene::sample_sensors(particles, sys, psi));
        if (out.exact.empty() && sc.has_exact())
            for (const auto& p : out.samples.back().points) out.exact.push_back(scene::exact_at(sc, p));
    }
    return out;
}

/// The analysis of one sequence with one choice of orders, ready for the tables and the JSON.
struct analysis {
    std::string label; // case / operator / eta / precision
    std::string case_name, op, precision, orders;
    double eta = 0.0, first_order = 0.0, order_step = 0.0;
    bool has_exact = false;
    std::vector<std::int64_t> np;
    std::vector<solution_record> runs;
    int levels = 0, trusted_levels = 0;
    /// error[m][g]: sensor L∞ error of level m at solution g (NaN where the level has no value)
    std::vector<std::vector<double>> error;
    /// order_median/min/max[m][g]: apparent order over the sensors (NaN where undefined)
    std::vector<std::vector<double>> order_median, order_min, order_max;
    std::vector<std::size_t> steady_sensors, significant_sensors; // per level
    std::size_t sensors = 0;
    /// The estimate of the error of plain solution g from the sequence that ends there.
    std::vector<double> estimate_linf, uncertainty_linf, true_linf;
    std::vector<bool> estimate_reliable;
    std::vector<std::string> warnings; // of the whole sequence
    double centre_value = NAN;         // the most extrapolated trusted value at (½, ½), finest solution
    double centre_plain = NAN;         // the finest plain value there
};

template <class Scalar>
analysis analyse(const sequence<Scalar>& seq, const settings& s)
{
    analysis a;
    a.case_name = s.case_name;
    a.op = s.op;
    a.eta = s.eta;
    a.precision = s.precision;
    a.orders = s.orders;
    a.first_order = s.first_order;
    a.order_step = s.order_step;
    a.has_exact = !seq.exact.empty();
    a.runs = seq.runs;
    for (const auto& r : seq.runs) a.np.push_back(r.np);
    scene::richardson_params prm;
    prm.orders = s.orders == "apparent" ? scene::richardson_orders::apparent : scene::richardson_orders::given;
    prm.first_order = s.first_order;
    prm.order_step = s.order_step;
    const auto res = scene::richardson_extrapolate(seq.samples, prm);
    const std::size_t ng = seq.samples.size(), ns = res.sensors;
    a.sensors = ns;
    a.levels = static_cast<int>(res.levels.size());
    a.trusted_levels = res.trusted_levels;
    a.warnings = res.warnings;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const auto& lv : res.levels) {
        std::vector<double> err(ng, nan), med(ng, nan), lo(ng, nan), hi(ng, nan);
        for (std::size_t g = 0; g < ng; ++g) {
            if (!lv.values[g].empty() && a.has_exact) {
                double e = 0.0;
                for (std::size_t k = 0; k < ns; ++k)
                    e = std::max(e, static_cast<double>(math::abs(lv.values[g][k] - seq.exact[k])));
                err[g] = e;
            }
            if (!lv.apparent_order[g].empty()) {
                std::vector<double> q;
                for (const double v : lv.apparent_order[g])
                    if (std::isfinite(v)) q.push_back(v);
                if (!q.empty()) {
                    std::sort(q.begin(), q.end());
                    med[g] = q[q.size() / 2];
                    lo[g] = q.front();
                    hi[g] = q.back();
                }
            }
        }
        a.error.push_back(err);
        a.order_median.push_back(med);
        a.order_min.push_back(lo);
        a.order_max.push_back(hi);
        a.steady_sensors.push_back(lv.steady_sensors);
        a.significant_sensors.push_back(lv.significant_sensors);
    }
    // The estimate as a user would have it after each solution: from the sequence ending there.
    const std::size_t first = prm.orders == scene::richardson_orders::apparent ? 3 : 2;
    for (std::size_t g = 0; g < ng; ++g) {
        double est = nan, unc = nan, truth = nan;
        bool reliable = false;
        if (g + 1 >= first) {
            const std::vector<scene::sensor_values<Scalar, 2>> prefix(seq.samples.begin(), seq.samples.begin() + g + 1);
            const auto pr = scene::richardson_extrapolate(prefix, prm);
            est = pr.estimate_linf;
            unc = pr.uncertainty_linf;
            reliable = pr.reliable;
        }
        if (a.has_exact) {
            truth = 0.0;
            for (std::size_t k = 0; k < ns; ++k)
                truth = std::max(truth, static_cast<double>(math::abs(seq.samples[g].values[k] - seq.exact[k])));
        }
        a.estimate_linf.push_back(est);
        a.uncertainty_linf.push_back(unc);
        a.true_linf.push_back(truth);
        a.estimate_reliable.push_back(reliable);
    }
    if (s.op == "brookshaw") {
        // Measured (docs/benchmarks.md): on uniform particles its sensor values form a clean
        // power series (apparent orders 1, 2, 3, 4) whose limit is not Ψ, so a steady order
        // bounds only the distance to that limit.
        a.warnings.push_back("the Brookshaw operator's sensor values converge to a limit that is not the exact "
                             "solution (measured at kappa = 1 on uniform particles), an error no sequence of "
                             "solutions can see: its error estimates are marked unreliable even where the apparent "
                             "orders are steady");
        std::fill(a.estimate_reliable.begin(), a.estimate_reliable.end(), false);
    }
    for (std::size_t k = 0; k < ns; ++k) {
        const auto& p = seq.samples.back().points[k];
        if (p[0] == Scalar(0.5) && p[1] == Scalar(0.5)) {
            a.centre_value = static_cast<double>(res.best_trusted(ng - 1, k));
            a.centre_plain = static_cast<double>(seq.samples.back().values[k]);
        }
    }
    return a;
}

std::string num(double v, const char* f = "%.3e") { return std::isfinite(v) ? fmt(f, v) : std::string("-"); }

/// The three tables of one analysis: error per level, apparent orders, estimate against truth.
std::string markdown(const analysis& a)
{
    std::ostringstream md;
    auto level_columns = [&] { // "| Np |" is written: one column per level, then the separator row
        for (int m = 0; m < a.levels; ++m) md << " m = " << m << " |";
        md << "\n|---|";
        for (int m = 0; m < a.levels; ++m) md << "---|";
        md << "\n";
    };
    md << "### " << a.case_name << ", " << (a.op == "lsq2" ? "least squares" : "Brookshaw") << ", eta = " << a.eta << ", "
       << a.precision << ", "
       << (a.orders == "given" ? "given orders p_m = " + fmt("%g", a.first_order) + " + " + fmt("%g", a.order_step) + " m"
                               : std::string("apparent orders"))
       << "\n\n";
    md << "Solutions: ";
    for (std::size_t g = 0; g < a.runs.size(); ++g)
        md << (g ? ", " : "") << "Np " << a.runs[g].np << " " << a.runs[g].configuration << " " << a.runs[g].iterations
           << " it " << fmt("%.2f", a.runs[g].seconds) << " s";
    md << ". Levels trusted: 0 ... " << a.trusted_levels << " of " << a.levels - 1 << ".\n\n";
    if (a.has_exact) {
        md << "Sensor Linf error at extrapolation level m (`~` marks a level above the trusted ones)\n\n| Np |";
        level_columns();
        for (std::size_t g = 0; g < a.np.size(); ++g) {
            md << "| " << a.np[g] << " |";
            for (int m = 0; m < a.levels; ++m) {
                const double e = a.error[static_cast<std::size_t>(m)][g];
                md << " " << num(e) << (std::isfinite(e) && m > a.trusted_levels ? " ~" : "") << " |";
            }
            md << "\n";
        }
        md << "\n";
    }
    md << "Apparent order at level m: median over the " << a.sensors
       << " sensors [min, max]; the last row counts the sensors where it is steady, and those whose last difference is at "
          "least 0.1 of the largest (significant: a level is confirmed when every significant sensor is steady)\n\n| Np |";
    level_columns();
    for (std::size_t g = 2; g < a.np.size(); ++g) {
        md << "| " << a.np[g] << " |";
        for (int m = 0; m < a.levels; ++m) {
            const auto mm = static_cast<std::size_t>(m);
            md << " " << (std::isfinite(a.order_median[mm][g])
                              ? fmt("%.2f", a.order_median[mm][g]) + " [" + fmt("%.2f", a.order_min[mm][g]) + ", " +
                                    fmt("%.2f", a.order_max[mm][g]) + "]"
                              : std::string("-"))
               << " |";
        }
        md << "\n";
    }
    md << "| steady / significant |";
    for (int m = 0; m < a.levels; ++m)
        md << " " << a.steady_sensors[static_cast<std::size_t>(m)] << " / " << a.significant_sensors[static_cast<std::size_t>(m)]
           << " |";
    md << "\n\nError estimate of the finest plain solution, from the solutions up to each Np\n\n"
          "| Np | estimate | uncertainty (GCI) | true sensor Linf | uncertainty / true | reliable |\n"
          "|---|---|---|---|---|---|\n";
    for (std::size_t g = 0; g < a.np.size(); ++g) {
        if (!std::isfinite(a.estimate_linf[g])) continue;
        md << "| " << a.np[g] << " | " << num(a.estimate_linf[g]) << " | " << num(a.uncertainty_linf[g]) << " | "
           << num(a.true_linf[g]) << " | " << num(a.uncertainty_linf[g] / a.true_linf[g], "%.2f") << " | "
           << (a.estimate_reliable[g] ? "yes" : "no (unreliable)") << " |\n";
    }
    if (std::isfinite(a.centre_value))
        md << "\nAt the centre sensor (0.5, 0.5): finest plain value " << fmt("%.15e", a.centre_plain)
           << ", most extrapolated trusted value " << fmt("%.15e", a.centre_value) << ".\n";
    for (const auto& w : a.warnings) md << "\n**Warning:** " << w << ".\n";
    md << "\n";
    return md.str();
}

std::string to_json(const analysis& a)
{
    json_object j;
    j.add("case", a.case_name).add("operator", a.op).add("eta", a.eta).add("precision", a.precision)
        .add("orders", a.orders).add("first_order", a.first_order).add("order_step", a.order_step).add("has_exact", a.has_exact).add("sensors", static_cast<std::int64_t>(a.sensors))
        .add("levels", a.levels).add("trusted_levels", a.trusted_levels);
    std::vector<double> np(a.np.begin(), a.np.end()), its, secs;
    for (const auto& r : a.runs) {
        its.push_back(r.iterations);
        secs.push_back(r.seconds);
    }
    j.add("np", np).add("iterations", its).add("seconds", secs);
    auto rows = [](const std::vector<std::vector<double>>& v) {
        std::string s = "[";
        for (std::size_t m = 0; m < v.size(); ++m) {
            s += m ? ",[" : "[";
            for (std::size_t g = 0; g < v[m].size(); ++g) {
                if (g) s += ','; // appended apart: GCC 12's -Wrestrict misfires on "," + std::string&&
                s += json_object::number(v[m][g]);
            }
            s += "]";
        }
        return s + "]";
    };
    j.add_json("sensor_linf", rows(a.error)).add_json("order_median", rows(a.order_median));
    std::vector<double> steady(a.steady_sensors.begin(), a.steady_sensors.end()),
        reliable(a.estimate_reliable.begin(), a.estimate_reliable.end());
    j.add("steady_sensors", steady).add("estimate_linf", a.estimate_linf).add("uncertainty_linf", a.uncertainty_linf)
        .add("true_linf", a.true_linf).add("estimate_reliable", reliable).add("centre_value", a.centre_value)
        .add("centre_plain", a.centre_plain);
    std::string w = "[";
    for (std::size_t k = 0; k < a.warnings.size(); ++k) {
        if (k) w += ',';
        w += json_object::quote(a.warnings[k]);
    }
    j.add_json("warnings", w + "]");
    return j.str();
}

template <class Scalar>
sequence<Scalar> solve_case(const settings& s, bool quiet)
{
    if (s.case_name == "C1") return solve_sequence<Scalar>(scene::c1_polynomial<Scalar>{}, s, quiet);
    if (s.case_name == "C2") return solve_sequence<Scalar>(scene::c2_trigonometric<Scalar>{}, s, quiet);
    // ∇²Ψ = 1 with Ψ = 0 on the walls: Ψ(½, ½) = −0.0736713532814… by its Fourier series, no closed form.
    const scene::function_scene<Scalar, 2> unit("unit-source", [](Scalar, Scalar) { return Scalar(1); },
                                                [](Scalar, Scalar) { return Scalar(0); });
    return solve_sequence<Scalar>(unit, s, quiet);
}

analysis run(settings s, bool quiet)
{
    s = with_operator_orders(s);
#ifdef SPHAML_HAS_FLOAT128
    if (s.precision == "quad") return analyse(solve_case<float128>(s, quiet), s);
#endif
    return analyse(solve_case<double>(s, quiet), s);
}

void validate(const settings& s)
{
    if (s.case_name != "C1" && s.case_name != "C2" && s.case_name != "unit-source")
        throw invalid_parameter("--case = '" + s.case_name + "', expected C1, C2 or unit-source");
    if (s.op != "lsq2" && s.op != "brookshaw")
        throw invalid_parameter("--operator = '" + s.op + "', expected lsq2 or brookshaw");
    if (!(s.eta >= 0.0 && s.eta < 0.5)) throw invalid_parameter("--eta = " + fmt("%g", s.eta) + ", expected 0 <= eta < 0.5");
    // The sensors sit on the Np = 8 lattice: every Np must be a multiple of 8.
    if (s.min_np < 8 || s.min_np % 8 != 0)
        throw invalid_parameter("--min-np = " + std::to_string(s.min_np) + ", expected a multiple of 8 (the sensors' lattice)");
    if (s.max_np < 4 * s.min_np)
        throw invalid_parameter("--max-np = " + std::to_string(s.max_np) + ", expected >= 4 x --min-np = " +
                                std::to_string(4 * s.min_np) + " (three solutions at least)");
    if (s.max_np > 8192) throw invalid_parameter("--max-np = " + std::to_string(s.max_np) + ", expected <= 8192");
#ifndef SPHAML_HAS_FLOAT128
    if (s.precision == "quad") throw invalid_parameter("--precision quad: this compiler has no __float128");
#endif
    const settings o = with_operator_orders(s);
    scene::richardson_params prm;
    prm.first_order = o.first_order;
    prm.order_step = o.order_step;
    prm.validate();
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sphaml-richardson: repeated Richardson extrapolation at the fixed sensors"};
    settings s;
    bool all = false, quiet = false;
    std::string out_dir = "results", json_path;
    std::int64_t quad_max_np = 512;
    app.add_option("--case", s.case_name, "scene: C1, C2 or unit-source (no exact solution; default C1)");
    app.add_option("--operator", s.op, "lsq2 (default) or brookshaw");
    app.add_option("--eta", s.eta, "canonical disorder (default 0: uniform)");
    app.add_option("--seed", s.seed, "disorder seed (default 1)");
    app.add_option("--min-np", s.min_np, "coarsest Np, a multiple of 8 (default 8)");
    std::int64_t max_np = 0;
    app.add_option("--max-np", max_np, "finest Np (default 512; --all: 1024)");
    app.add_option("--precision", s.precision, "double (default) or quad (__float128)")
        ->check(CLI::IsMember({"double", "quad"}));
    app.add_option("--orders", s.orders, "given (p_m = first-order + m order-step, default) or apparent")
        ->check(CLI::IsMember({"given", "apparent"}));
    app.add_option("--first-order", s.first_order,
                   "p0 of the given orders (default: the operator's measured leading order, lsq2 2, brookshaw 1)");
    app.add_option("--order-step", s.order_step, "step of the given orders (default 1: an expansion in every power of h)");
    app.add_option("--json", json_path, "one scene: also write its analysis as JSON to this file");
    app.add_flag("--all", all, "the whole section: C1, C2 x both operators x uniform and --section-eta, to --out");
    app.add_option("--out", out_dir, "--all: output directory for richardson.md and richardson.json (default results)");
    double section_eta = 0.499999;
    app.add_option("--section-eta", section_eta, "--all: disorder of the non-uniform cases (default 0.499999)");
    app.add_option("--quad-max-np", quad_max_np,
                   "--all: finest Np of the quadruple-precision least-squares uniform cases (default 512; 0: none)");
    app.add_flag("--quiet", quiet, "no progress lines on stderr");

    std::string command = "sphaml-richardson"; // as given, for the report's header
    for (int k = 1; k < argc; ++k) command += std::string(" ") + argv[k];
    return run_tool("sphaml-richardson", app, argc, argv, [&] {
        s.max_np = max_np != 0 ? max_np : all ? 1024 : 512;
        validate(s);
        if (!all) {
            const analysis a = run(s, quiet);
            std::cout << markdown(a);
            if (!json_path.empty()) write_atomically(json_path, to_json(a) + "\n");
            return 0;
        }
        if (!(section_eta > 0.0 && section_eta < 0.5))
            throw invalid_parameter("--section-eta = " + fmt("%g", section_eta) + ", expected 0 < eta < 0.5");
        if (quad_max_np != 0) {
            settings q = s;
            q.max_np = quad_max_np;
            validate(q);
        }
        std::error_code ec;
        std::filesystem::create_directories(out_dir, ec);
        if (ec) throw io_error("cannot create output directory " + out_dir + ": " + ec.message());
        std::vector<analysis> results;
        for (const std::string op : {"lsq2", "brookshaw"})
            for (const double eta : {0.0, section_eta})
                for (const std::string c : {"C1", "C2"}) {
                    settings k = s;
                    k.case_name = c;
                    k.op = op;
                    k.eta = eta;
                    k.orders = "given";
                    k.precision = "double";
                    results.push_back(run(k, quiet));
                    if (op == "lsq2" && eta == 0.0) {
                        k.orders = "apparent";
                        results.push_back(run(k, quiet));
                        if (quad_max_np != 0) {
                            k.orders = "given";
                            k.precision = "quad";
                            k.max_np = quad_max_np;
                            results.push_back(run(k, quiet));
                        }
                    }
                }
        std::ostringstream md, js;
        md << "# Repeated Richardson extrapolation at the sensors\n\nRevision " << SPHAML_GIT_REVISION << "; "
           << omp_get_num_procs() << " threads; GCC " __VERSION__ << ". Command: `" << command << "`. Np = " << s.min_np << " ... " << s.max_np
           << " (quad: to " << quad_max_np << "), 49 sensors, quintic kernel, kappa = 1; each solve by "
              "sphaml::poisson_solver to a relative residual of 1e-14 or a backward error of 1e-15 (quad: 1e-30 / "
              "1e-32). Given orders p_m = p0 + m: p0 = 2 for least squares, 1 for Brookshaw (their measured leading "
              "orders). Disordered cases use seed " << s.seed << "; their particles differ at every Np, the sensors do not.\n\n";
        js << "{\"revision\":\"" << SPHAML_GIT_REVISION << "\",\"threads\":" << omp_get_num_procs() << ",\"cases\":[";
        for (std::size_t k = 0; k < results.size(); ++k) {
            md << markdown(results[k]);
            js << (k ? "," : "") << to_json(results[k]);
        }
        js << "]}\n";
        write_atomically(out_dir + "/richardson.md", md.str());
        write_atomically(out_dir + "/richardson.json", js.str());
        if (!quiet)
            std::fprintf(stderr, "sphaml-richardson: wrote %s/richardson.md and richardson.json\n", out_dir.c_str());
        return 0;
    });
}
