#pragma once
/// \file
/// Particles as a file holds them: named arrays of one value per particle, the form every
/// particle-file reader returns and every writer takes.

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"

namespace sphaml::io {

/// Named arrays of equal length, one value per particle, in the file's order. A vector
/// quantity is stored as its components: "x", "y", "z" for the positions, "<name>_x", … for
/// the others (a VTK vector array "normal" becomes normal_x, normal_y, normal_z).
class particle_table {
public:
    /// Number of particles (0 for a table without arrays).
    std::size_t size() const { return columns_.empty() ? 0 : columns_.front().size(); }
    /// The arrays' names, in the order they were added.
    const std::vector<std::string>& names() const { return names_; }
    /// Whether an array of that name is present.
    bool has(const std::string& name) const { return find(name) < names_.size(); }

    /// The array of that name.
    /// \param name  the array
    /// \param what  who asks, for the message (a reader's or tool's name)
    /// \throws io_error naming the missing array and the ones present
    const std::vector<double>& column(const std::string& name, const std::string& what = "particle_table") const
    {
        const std::size_t k = find(name);
        if (k == names_.size()) {
            std::string present;
            for (const auto& n : names_) present += (present.empty() ? "" : ", ") + n;
            throw io_error(what + ": no array '" + name + "' (present: " + (present.empty() ? "none" : present) + ")");
        }
        return columns_[k];
    }

    /// Adds an array.
    /// \throws io_error when the name is empty or taken, or the length differs from the others'
    void add(std::string name, std::vector<double> values)
    {
        if (name.empty()) throw io_error("particle_table: an array without a name");
        if (has(name)) throw io_error("particle_table: array '" + name + "' given twice");
        if (!columns_.empty() && values.size() != size())
            throw io_error("particle_table: array '" + name + "' has " + std::to_string(values.size()) +
                           " values, expected " + std::to_string(size()) + " (one per particle)");
        names_.push_back(std::move(name));
        columns_.push_back(std::move(values));
    }

    /// Checks that the array holds only 0 and 1 (a flag array).
    /// \throws io_error naming the first other value and its particle
    void require_flags(const std::string& name, const std::string& what = "particle_table") const
    {
        const auto& v = column(name, what);
        for (std::size_t i = 0; i < v.size(); ++i)
            if (v[i] != 0.0 && v[i] != 1.0)
                throw io_error(what + ": flag array '" + name + "' has " + std::to_string(v[i]) + " at particle " +
                               std::to_string(i) + ", expected 0 or 1");
    }

    /// Checks that every value of every array is finite.
    /// \throws io_error naming the array and particle of the first value that is not
    void require_finite(const std::string& what = "particle_table") const
    {
        for (std::size_t k = 0; k < names_.size(); ++k)
            for (std::size_t i = 0; i < columns_[k].size(); ++i)
                if (!std::isfinite(columns_[k][i]))
                    throw io_error(what + ": array '" + names_[k] + "' has " + std::to_string(columns_[k][i]) +
                                   " at particle " + std::to_string(i) + ", expected a finite value");
    }

private:
    std::size_t find(const std::string& name) const
    {
        std::size_t k = 0;
        while (k < names_.size() && names_[k] != name) ++k;
        return k;
    }

    std::vector<std::string> names_;
    std::vector<std::vector<double>> columns_;
};

} // namespace sphaml::io
