#pragma once
/// \file
/// Exception types of sphaml. Every message names the offending field or index and
/// the value that was given, and says what was expected.

#include <stdexcept>
#include <string>

namespace sphaml {

/// Base of every exception sphaml throws.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A run-time parameter (θ, ε, η, κ, Np, ...) outside its valid range.
class invalid_parameter : public error {
public:
    using error::error;
};

/// Particle data that cannot be discretized (coincident or isolated particles,
/// non-finite coordinates or field values).
class invalid_particles : public error {
public:
    using error::error;
};

/// A sparse matrix that breaks the CSR contract (shape, row pointers, column order,
/// missing or zero diagonal) or cannot be solved (singular coarsest level).
class invalid_matrix : public error {
public:
    using error::error;
};

/// Reading or writing a file failed.
class io_error : public error {
public:
    using error::error;
};

} // namespace sphaml
