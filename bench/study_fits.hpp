#pragma once
// Fits of the study: complexity order t = c N^p (Eq. 29) by least squares in log-log, and
// the parallel fraction f_p of Amdahl's law (Eq. 19) from measured speed-ups.

#include <cmath>
#include <stdexcept>
#include <vector>

namespace sphaml_tools {

struct power_fit {
    double c = 0.0, p = 0.0;
    int points = 0;
};

/// Least squares of log t = log c + p log N.
inline power_fit fit_power_law(const std::vector<double>& n, const std::vector<double>& t)
{
    power_fit f;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (std::size_t i = 0; i < n.size() && i < t.size(); ++i) {
        if (!(n[i] > 0) || !(t[i] > 0)) continue;
        const double x = std::log(n[i]), y = std::log(t[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        ++m;
    }
    f.points = m;
    if (m < 2) return f;
    const double den = m * sxx - sx * sx;
    if (den == 0.0) return f;
    f.p = (m * sxy - sx * sy) / den;
    f.c = std::exp((sy - f.p * sx) / m);
    return f;
}

/// f_p minimising Σ (1/S_τ − (1 − f_p + f_p/τ))², i.e. 1/S = 1 − f_p (1 − 1/τ), a line
/// through (0, 1) in u = 1 − 1/τ. Points with τ = 1 carry no information.
inline double fit_amdahl(const std::vector<double>& threads, const std::vector<double>& speedup)
{
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < threads.size() && i < speedup.size(); ++i) {
        const double u = 1.0 - 1.0 / threads[i];
        num += u * (1.0 - 1.0 / speedup[i]);
        den += u * u;
    }
    return den > 0.0 ? num / den : 0.0;
}

/// Eq. (19)
inline double amdahl_speedup(double fp, double threads) { return 1.0 / ((1.0 - fp) + fp / threads); }

} // namespace sphaml_tools
