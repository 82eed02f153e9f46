#pragma once
/// \file
/// Repeated Richardson extrapolation (RRE) at the fixed sensor particles, and an error estimate
/// of the finest solution without the exact one.
///
/// The paper keeps its 49 sensors at the same coordinates at every Np and under canonical
/// disorder (Section 4.1) so that a quantity can be compared across discretizations and
/// extrapolated (Marchi et al., Appl. Math. Model. 37, 2013). With solutions on spacings
/// h_0 > h_1 > … in the constant ratio r = h_{g−1}/h_g, level m of the extrapolation is
///
///   Φ_{g,m} = Φ_{g,m−1} + (Φ_{g,m−1} − Φ_{g−1,m−1}) / (r^{p_{m−1}} − 1),   Φ_{g,0} = ψ_g,
///
/// with the orders p_m either given (p_m = p₀ + m Δp: 2, 3, 4, … for an error that is a power
/// series in h, 2, 4, 6, … for one in h²) or apparent, estimated at each sensor from three successive values of the
/// level below:  p_U = log((Φ_{g−1} − Φ_{g−2}) / (Φ_g − Φ_{g−1})) / log r.
///
/// The error estimate of the finest plain solution ψ_G is the first extrapolation's correction,
/// E = (ψ_G − ψ_{G−1}) / (r^p − 1) ≈ Ψ − ψ_G, and its uncertainty U = F_s |E| is the grid
/// convergence index (Roache, J. Fluids Eng. 116, 1994): F_s = 1.25 where the apparent orders
/// are steady, 3 where they are not (or cannot be judged).
///
/// Extrapolation assumes the error is a power series in h. Where it is not — oscillating
/// differences, apparent orders that wander from level to level or disagree with the given
/// ones — the level is marked unsteady, the values above it are not trusted
/// (`richardson_result::trusted_levels`), and the result carries a warning that says so.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sph/linear_system.hpp"
#include "../sph/particle_set.hpp"

namespace sphaml::scene {

/// How the orders of the successive extrapolations are chosen.
enum class richardson_orders {
    given,    ///< p_m = first_order + m · order_step (the caller knows the error's expansion)
    apparent, ///< p estimated at each sensor from three successive values of the level below
};

/// Run-time parameters of richardson_extrapolate().
struct richardson_params {
    richardson_orders orders = richardson_orders::given; ///< how p_m is chosen
    double first_order = 2.0;      ///< p₀: the order of the plain solutions' leading error term
    /// Δp: 1 for an expansion in every power of h (the least-squares operator on the uniform
    /// lattice shows h², h³, h⁴: its boundary fits are one-sided), 2 for one in h² alone
    double order_step = 1.0;
    int max_levels = -1;           ///< extrapolation levels to compute; −1: as many as the solutions allow
    double order_tolerance = 0.1;  ///< steady: apparent orders agree (and match p_m when given) to this relative amount
    /// A level is confirmed when it is steady at every sensor whose last difference is at least
    /// this fraction of the largest: the sensors that can set its L∞ error. Where a sensor's error
    /// coefficient happens to vanish its tiny difference is dominated by higher terms and need
    /// not show the expected order; 0 asks every sensor.
    double significant_fraction = 0.1;
    double safety_factor = 1.25;   ///< F_s of the uncertainty where the orders are steady (GCI, three or more solutions)
    double unsteady_safety_factor = 3.0; ///< F_s where they are not or cannot be judged (GCI, two solutions)

    /// \throws invalid_parameter naming the first field out of range
    void validate() const
    {
        auto bad = [](const std::string& what) { throw invalid_parameter("richardson_params: " + what); };
        if (!(std::isfinite(first_order) && first_order > 0.0))
            bad("first_order = " + std::to_string(first_order) + ", expected > 0");
        if (!(std::isfinite(order_step) && order_step >= 0.0))
            bad("order_step = " + std::to_string(order_step) + ", expected >= 0");
        if (max_levels < -1) bad("max_levels = " + std::to_string(max_levels) + ", expected -1 (all) or >= 0");
        if (!(std::isfinite(order_tolerance) && order_tolerance > 0.0))
            bad("order_tolerance = " + std::to_string(order_tolerance) + ", expected > 0");
        if (!(significant_fraction >= 0.0 && significant_fraction <= 1.0))
            bad("significant_fraction = " + std::to_string(significant_fraction) + ", expected in [0, 1]");
        if (!(std::isfinite(safety_factor) && safety_factor >= 1.0))
            bad("safety_factor = " + std::to_string(safety_factor) + ", expected >= 1");
        if (!(std::isfinite(unsteady_safety_factor) && unsteady_safety_factor >= safety_factor))
            bad("unsteady_safety_factor = " + std::to_string(unsteady_safety_factor) + ", expected >= safety_factor");
    }
};

/// One solution's values at the sensors, with the sensors' coordinates and the spacing.
template <class Scalar, int Dim>
struct sensor_values {
    Scalar spacing = Scalar(0);                      ///< h of this solution (Δx)
    std::vector<std::array<Scalar, Dim>> points;     ///< sensor coordinates, the same order in every solution
    std::vector<Scalar> values;                      ///< the quantity at each sensor
};

/// The values at the sensor particles of a solution ψ (at the unknowns) on `particles`, in
/// storage order: on the lattices of make_uniform_lattice the same sensors in the same order
/// at every Np that is a multiple of the sensor lattice's.
template <class Scalar, int Dim, class Index>
sensor_values<Scalar, Dim> sample_sensors(const sph::particle_set<Scalar, Dim>& particles,
                                          const sph::linear_system<Scalar, Index>& sys, const std::vector<Scalar>& psi)
{
    if (psi.size() != sys.particle_of_unknown.size())
        throw invalid_parameter("sample_sensors: psi has " + std::to_string(psi.size()) + " entries, expected " +
                                std::to_string(sys.particle_of_unknown.size()));
    const std::vector<Scalar> field = sys.full_field(psi);
    sensor_values<Scalar, Dim> s;
    s.spacing = particles.spacing();
    for (const std::size_t p : particles.sensors()) {
        s.points.push_back(particles.point(p));
        s.values.push_back(field[p]);
    }
    return s;
}

/// One level m of the extrapolation.
template <class Scalar>
struct richardson_level {
    int m = 0;                      ///< 0: the plain solutions
    std::size_t first_solution = 0; ///< the coarsest solution g with a value at this level
    /// values[g][s] at solution g and sensor s; empty for g < first_solution
    std::vector<std::vector<Scalar>> values;
    /// apparent_order[g][s] from values at g−2, g−1, g of this level; NaN where the two
    /// differences change sign or vanish; empty for g < first_solution + 2
    std::vector<std::vector<double>> apparent_order;
    /// orders_used[s]: the order that made this level from the one below (empty at m = 0)
    std::vector<double> orders_used;
    /// steady[s]: the last two apparent orders at this level are finite, positive, agree to
    /// order_tolerance and (given orders) match p_m; false where fewer than four values exist
    std::vector<bool> steady;
    std::size_t steady_sensors = 0; ///< how many sensors are steady
    /// significant[s]: the last difference at s is at least significant_fraction of the largest
    std::vector<bool> significant;
    std::size_t significant_sensors = 0; ///< how many sensors are significant
    /// steady at every significant sensor (false where fewer than four values exist)
    bool confirmed = false;
    double expected_order = 0.0;    ///< p_m with given orders; NaN with apparent ones
};

/// What richardson_extrapolate() returns.
template <class Scalar>
struct richardson_result {
    double ratio = 0.0;               ///< r = h_{g−1} / h_g
    std::size_t solutions = 0;        ///< G: the number of plain solutions
    std::size_t sensors = 0;          ///< sensors per solution
    richardson_orders orders = richardson_orders::given; ///< how the orders were chosen
    std::vector<richardson_level<Scalar>> levels; ///< m = 0 … M
    /// Levels 0 … trusted_levels hold values the expansion supports: every level below them is
    /// confirmed (steady at every significant sensor). Values above rest on unconfirmed orders.
    int trusted_levels = 0;
    /// estimate[s] ≈ Ψ − ψ_G at each sensor (the first extrapolation's correction)
    std::vector<Scalar> estimate;
    std::vector<Scalar> uncertainty;  ///< F_s |estimate[s]|
    std::vector<double> estimate_order; ///< the order p used for estimate[s]
    std::vector<bool> estimate_reliable; ///< the plain solutions' apparent order is steady at s
    double estimate_linf = 0.0;       ///< max_s |estimate[s]|
    double uncertainty_linf = 0.0;    ///< max_s uncertainty[s]
    bool reliable = false;            ///< the plain solutions' level is confirmed: the L∞ estimate can be trusted
    std::vector<std::string> warnings; ///< what the caller must know before trusting a value

    /// The most extrapolated value at solution g and sensor s that is trusted.
    Scalar best_trusted(std::size_t g, std::size_t s) const
    {
        for (int m = std::min<int>(trusted_levels, static_cast<int>(levels.size()) - 1); m >= 0; --m)
            if (!levels[static_cast<std::size_t>(m)].values[g].empty())
                return levels[static_cast<std::size_t>(m)].values[g][s];
        return levels[0].values[g][s];
    }
};

namespace detail {

/// r^p in Scalar: exact repeated products for an integer p (the given orders 2, 4, 6, …),
/// the double power otherwise (apparent orders are approximate anyway).
template <class Scalar>
Scalar ratio_power(Scalar r, double p)
{
    const double pr = std::round(p);
    if (std::abs(p - pr) < 1e-12 && pr >= 0.0 && pr <= 64.0) {
        Scalar x(1);
        for (int k = 0; k < static_cast<int>(pr); ++k) x *= r;
        return x;
    }
    return static_cast<Scalar>(std::pow(static_cast<double>(r), p));
}

/// The apparent order from three successive values; NaN where the differences change sign or
/// vanish (the sequence is not converging monotonically there).
template <class Scalar>
double apparent_order(Scalar coarse, Scalar middle, Scalar fine, double log_ratio)
{
    const Scalar d1 = middle - coarse, d2 = fine - middle;
    if (d1 == Scalar(0) || d2 == Scalar(0) || (d1 > Scalar(0)) != (d2 > Scalar(0)))
        return std::numeric_limits<double>::quiet_NaN();
    return std::log(static_cast<double>(d1 / d2)) / log_ratio;
}

template <class Scalar, int Dim>
void check_sequence(const std::vector<sensor_values<Scalar, Dim>>& seq, double& ratio)
{
    const std::string where = "richardson_extrapolate: ";
    if (seq.size() < 2)
        throw invalid_parameter(where + std::to_string(seq.size()) + " solutions given, expected at least 2");
    const std::size_t n = seq[0].points.size();
    if (n == 0) throw invalid_parameter(where + "solution 0 has no sensors");
    for (std::size_t g = 0; g < seq.size(); ++g) {
        const auto& s = seq[g];
        const std::string sol = "solution " + std::to_string(g) + " ";
        if (s.values.size() != s.points.size())
            throw invalid_parameter(where + sol + "has " + std::to_string(s.values.size()) + " values for " +
                                    std::to_string(s.points.size()) + " sensors");
        if (s.points.size() != n)
            throw invalid_parameter(where + sol + "has " + std::to_string(s.points.size()) + " sensors, solution 0 has " +
                                    std::to_string(n) + ": the sensor sets differ");
        if (!(math::isfinite(s.spacing) && s.spacing > Scalar(0)))
            throw invalid_parameter(where + sol + "has spacing " + to_text(s.spacing) + ", expected > 0");
        for (std::size_t k = 0; k < n; ++k) {
            if (!math::isfinite(s.values[k]))
                throw invalid_parameter(where + sol + "has the non-finite value " + to_text(s.values[k]) +
                                        " at sensor " + std::to_string(k));
            // A sensor is the same particle at every spacing: its coordinates agree far below h.
            for (int d = 0; d < Dim; ++d)
                if (math::abs(s.points[k][static_cast<std::size_t>(d)] - seq[0].points[k][static_cast<std::size_t>(d)]) >
                    Scalar(1e-9) * seq.back().spacing)
                    throw invalid_parameter(where + sol + "sensor " + std::to_string(k) + " coordinate " +
                                            std::to_string(d) + " is " + to_text(s.points[k][static_cast<std::size_t>(d)]) +
                                            ", solution 0 has " + to_text(seq[0].points[k][static_cast<std::size_t>(d)]) +
                                            ": the sensor sets differ");
        }
    }
    ratio = static_cast<double>(seq[0].spacing / seq[1].spacing);
    if (!(ratio > 1.0))
        throw invalid_parameter(where + "spacing " + to_text(seq[1].spacing) + " of solution 1 is not below " +
                                to_text(seq[0].spacing) + " of solution 0: give the solutions coarse to fine");
    for (std::size_t g = 2; g < seq.size(); ++g) {
        const double r = static_cast<double>(seq[g - 1].spacing / seq[g].spacing);
        if (std::abs(r - ratio) > 1e-9 * ratio)
            throw invalid_parameter(where + "spacing ratio " + std::to_string(r) + " between solutions " +
                                    std::to_string(g - 1) + " and " + std::to_string(g) + ", expected the ratio " +
                                    std::to_string(ratio) + " of solutions 0 and 1 (a constant refinement ratio)");
    }
}

} // namespace detail

/// Repeated Richardson extrapolation of a quantity known at the same sensors on solutions
/// coarse to fine with a constant spacing ratio.
/// \throws invalid_parameter for fewer than two solutions (three with apparent orders),
///         sensor sets that differ in size or coordinates, a spacing ratio that is not
///         constant or not above 1, non-finite values, or params out of range
template <class Scalar, int Dim>
richardson_result<Scalar> richardson_extrapolate(const std::vector<sensor_values<Scalar, Dim>>& seq,
                                                 const richardson_params& prm = {})
{
    prm.validate();
    richardson_result<Scalar> res;
    detail::check_sequence(seq, res.ratio);
    const bool apparent = prm.orders == richardson_orders::apparent;
    if (apparent && seq.size() < 3)
        throw invalid_parameter("richardson_extrapolate: apparent orders need at least 3 solutions, " +
                                std::to_string(seq.size()) + " given");
    const std::size_t ng = seq.size(), ns = seq[0].points.size();
    res.solutions = ng;
    res.sensors = ns;
    res.orders = prm.orders;
    const Scalar r = seq[0].spacing / seq[1].spacing;
    const double log_r = std::log(res.ratio);
    // Each level needs one more solution with given orders, two more with apparent ones.
    const std::size_t per_level = apparent ? 2 : 1;
    int max_m = static_cast<int>((ng - 1) / per_level);
    if (prm.max_levels >= 0) max_m = std::min(max_m, prm.max_levels);

    auto finish_level = [&](richardson_level<Scalar>& lv) {
        lv.apparent_order.assign(ng, {});
        for (std::size_t g = lv.first_solution + 2; g < ng; ++g) {
            lv.apparent_order[g].resize(ns);
            for (std::size_t s = 0; s < ns; ++s)
                lv.apparent_order[g][s] = detail::apparent_order(lv.values[g - 2][s], lv.values[g - 1][s], lv.values[g][s], log_r);
        }
        lv.steady.assign(ns, false);
        lv.steady_sensors = 0;
        lv.significant.assign(ns, false);
        lv.significant_sensors = 0;
        lv.confirmed = false;
        if (ng < lv.first_solution + 4) return; // two apparent orders are needed to call one steady
        double largest = 0.0;
        std::vector<double> last(ns);
        for (std::size_t s = 0; s < ns; ++s) {
            last[s] = static_cast<double>(math::abs(lv.values[ng - 1][s] - lv.values[ng - 2][s]));
            largest = std::max(largest, last[s]);
        }
        lv.confirmed = true;
        for (std::size_t s = 0; s < ns; ++s) {
            const double q1 = lv.apparent_order[ng - 2][s], q2 = lv.apparent_order[ng - 1][s];
            bool ok = std::isfinite(q1) && std::isfinite(q2) && q1 > 0.0 && q2 > 0.0 &&
                      std::abs(q2 - q1) <= prm.order_tolerance * q2;
            if (!apparent) ok = ok && std::abs(q2 - lv.expected_order) <= prm.order_tolerance * lv.expected_order;
            lv.steady[s] = ok;
            lv.steady_sensors += ok ? 1 : 0;
            lv.significant[s] = last[s] >= prm.significant_fraction * largest;
            lv.significant_sensors += lv.significant[s] ? 1 : 0;
            if (lv.significant[s] && !ok) lv.confirmed = false;
        }
    };

    richardson_level<Scalar> plain;
    plain.values.resize(ng);
    for (std::size_t g = 0; g < ng; ++g) plain.values[g] = seq[g].values;
    plain.expected_order = apparent ? std::numeric_limits<double>::quiet_NaN() : prm.first_order;
    finish_level(plain);
    res.levels.push_back(std::move(plain));

    std::size_t fallbacks = 0;
    for (int m = 1; m <= max_m; ++m) {
        const auto& below = res.levels.back();
        richardson_level<Scalar> lv;
        lv.m = m;
        lv.first_solution = below.first_solution + per_level;
        lv.values.assign(ng, {});
        lv.orders_used.assign(ns, prm.first_order + (m - 1) * prm.order_step);
        lv.expected_order = apparent ? std::numeric_limits<double>::quiet_NaN() : prm.first_order + m * prm.order_step;
        for (std::size_t g = lv.first_solution; g < ng; ++g) {
            lv.values[g].resize(ns);
            for (std::size_t s = 0; s < ns; ++s) {
                double p = lv.orders_used[s];
                if (apparent) {
                    // The order at g comes from the level below at g−2, g−1, g; where that
                    // sequence oscillates there is none, and the given order stands in.
                    const double q = below.apparent_order[g][s];
                    if (std::isfinite(q) && q > 0.0) p = q;
                    else ++fallbacks;
                    if (g == ng - 1) lv.orders_used[s] = p;
                }
                const Scalar fine = below.values[g][s], coarse = below.values[g - 1][s];
                lv.values[g][s] = fine + (fine - coarse) / (detail::ratio_power(r, p) - Scalar(1));
            }
        }
        finish_level(lv);
        res.levels.push_back(std::move(lv));
    }

    // The error estimate of the finest plain solution and its uncertainty.
    const auto& lv0 = res.levels[0];
    res.estimate.resize(ns);
    res.uncertainty.resize(ns);
    res.estimate_order.resize(ns);
    res.estimate_reliable.resize(ns);
    for (std::size_t s = 0; s < ns; ++s) {
        double p = prm.first_order;
        if (apparent) {
            const double q = lv0.apparent_order[ng - 1][s];
            if (std::isfinite(q) && q > 0.0) p = q;
        }
        const Scalar fine = lv0.values[ng - 1][s], coarse = lv0.values[ng - 2][s];
        res.estimate[s] = (fine - coarse) / (detail::ratio_power(r, p) - Scalar(1));
        res.estimate_order[s] = p;
        res.estimate_reliable[s] = lv0.steady[s];
        const Scalar fs = static_cast<Scalar>(lv0.steady[s] ? prm.safety_factor : prm.unsteady_safety_factor);
        res.uncertainty[s] = fs * math::abs(res.estimate[s]);
        res.estimate_linf = std::max(res.estimate_linf, static_cast<double>(math::abs(res.estimate[s])));
        res.uncertainty_linf = std::max(res.uncertainty_linf, static_cast<double>(res.uncertainty[s]));
    }
    res.reliable = lv0.confirmed;

    res.trusted_levels = 0;
    while (res.trusted_levels + 1 < static_cast<int>(res.levels.size()) &&
           res.levels[static_cast<std::size_t>(res.trusted_levels)].confirmed)
        ++res.trusted_levels;

    auto unsteady_text = [&](const richardson_level<Scalar>& lv) {
        std::size_t bad = 0;
        for (std::size_t s = 0; s < ns; ++s) bad += lv.significant[s] && !lv.steady[s] ? 1 : 0;
        return std::to_string(bad) + " of the " + std::to_string(lv.significant_sensors) + " significant sensors";
    };
    if (!res.reliable)
        res.warnings.push_back(
            ng < 4 ? "the error estimate is unreliable: fewer than 4 solutions, so the apparent order cannot be "
                     "shown to be steady"
                   : "the error estimate is unreliable: the apparent order of the plain solutions is not steady" +
                         std::string(apparent ? "" : " or differs from the given order") + " at " + unsteady_text(lv0) +
                         " (the error is not a power series in h there)");
    if (res.trusted_levels + 1 < static_cast<int>(res.levels.size())) {
        const auto& top = res.levels[static_cast<std::size_t>(res.trusted_levels)];
        res.warnings.push_back("extrapolated values above level " + std::to_string(res.trusted_levels) +
                               " are not trusted: the apparent orders of level " + std::to_string(res.trusted_levels) +
                               (ng < top.first_solution + 4
                                    ? " cannot be judged (fewer than 4 values at that level)"
                                    : " are not steady at " + unsteady_text(top)));
    }
    if (fallbacks > 0)
        res.warnings.push_back(std::to_string(fallbacks) +
                               " extrapolations used the given order where the apparent one was undefined (the "
                               "differences change sign or vanish)");
    return res;
}

} // namespace sphaml::scene
