#pragma once
/// \file
/// Wall-clock stopwatch (OpenMP runs make CPU time meaningless as a speed measure).

#include <chrono>

namespace sphaml {

/// Measures wall-clock seconds from its construction or its last restart.
class stopwatch {
public:
    /// Starts now.
    stopwatch() : start_(clock::now()) {}
    /// Starts again from now.
    void restart() { start_ = clock::now(); }
    /// Seconds since the start.
    double seconds() const { return std::chrono::duration<double>(clock::now() - start_).count(); }
    /// Seconds since the start or the previous lap, and restart: consecutive phases timed apart.
    double lap()
    {
        const auto now = clock::now();
        const double s = std::chrono::duration<double>(now - start_).count();
        start_ = now;
        return s;
    }

private:
    using clock = std::chrono::steady_clock;
    clock::time_point start_;
};

} // namespace sphaml
