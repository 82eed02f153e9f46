// Checks the sanitizer set-up itself (registered by the top-level CMakeLists.txt when
// SPHAML_SANITIZE is set): `clean` is race-free, leak-free OpenMP code that must run without a
// report — an uninstrumented OpenMP runtime (GCC's libgomp under TSan) fails it with false
// positives at the barrier — and every other mode commits the one error its sanitizer must
// report, so a set-up that silently misses reports fails its test.

#include <omp.h>

#include <climits>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

// Written by one loop, read across threads after the implicit barrier, then reduced.
int clean()
{
    std::vector<double> x(4096);
    double sum = 0.0;
#pragma omp parallel
    {
#pragma omp for
        for (int i = 0; i < 4096; ++i) x[static_cast<std::size_t>(i)] = i;
#pragma omp for reduction(+ : sum)
        for (int i = 0; i < 4096; ++i) sum += x[static_cast<std::size_t>(4095 - i)];
    }
    std::printf("clean: sum %g with %d threads\n", sum, omp_get_max_threads());
    return sum == 4095.0 * 4096.0 / 2.0 ? 0 : 1;
}

int race()
{
    double sum = 0.0;
#pragma omp parallel for
    for (int i = 0; i < 4096; ++i) sum += 1.0; // unsynchronised read-modify-write
    std::printf("race: %g\n", sum);
    return 0;
}

int overflow(int n)
{
    std::vector<int> v(static_cast<std::size_t>(n));
    int* p = v.data();
    return p[n]; // one past the end
}

int leak(int n)
{
    auto* p = new int[static_cast<std::size_t>(n)];
    p[0] = n;
    p = nullptr; // the only pointer is gone
    return 0;
}

int signed_overflow(int n)
{
    int big = INT_MAX - 1;
    big += n; // n = 2 at run time: INT_MAX + 1
    std::printf("ub: %d\n", big);
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    const char* mode = argc > 1 ? argv[1] : "clean";
    const int two = argc > 0 ? 2 : 3; // opaque to the optimiser
    if (std::strcmp(mode, "race") == 0) return race();
    if (std::strcmp(mode, "overflow") == 0) return overflow(two);
    if (std::strcmp(mode, "leak") == 0) return leak(two);
    if (std::strcmp(mode, "ub") == 0) return signed_overflow(two);
    return clean();
}
