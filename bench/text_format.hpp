#pragma once
// Small helpers of the tools' Markdown tables: a number printed with a printf format, and the
// median of a run's figures.

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace sphaml_tools {

/// v printed with the printf format f ("%.3g").
inline std::string fmt(const char* f, double v)
{
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

/// The upper median of v (0 when v is empty).
inline double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace sphaml_tools
