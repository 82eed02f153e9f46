#pragma once
/// \file
/// Particle tables as legacy VTK files (`.vtk`, DataFile Version 2.0 – 5.1): POLYDATA or
/// UNSTRUCTURED_GRID with POINTS and POINT_DATA (SCALARS, VECTORS, NORMALS, FIELD), ASCII or
/// BINARY (big-endian), as DualSPHysics' PartVTK and SPHinXsys write them. Written by hand: the
/// format is a short header and raw arrays, and the VTK library would add a large dependency to
/// every user for it.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "../core/error.hpp"
#include "atomic_file.hpp"
#include "csv.hpp"
#include "particle_table.hpp"

namespace sphaml::io {

/// The encoding of a legacy VTK file's arrays.
enum class vtk_encoding { ascii, binary };

namespace detail {
/// The column of component k of a c-component VTK array (legacy and XML files alike): the name
/// itself for one component, name_x, name_y, name_z for two or three, name_0 … name_{c−1} for more.
inline std::string vtk_component_name(const std::string& name, std::size_t k, std::size_t c)
{
    static const char* xyz[] = {"_x", "_y", "_z"};
    return c == 1 ? name : name + (c <= 3 ? xyz[k] : "_" + std::to_string(k));
}

/// A cursor over a legacy VTK file: whitespace-separated words in the header lines and ASCII
/// arrays, big-endian raw values in BINARY arrays.
class vtk_cursor {
public:
    vtk_cursor(std::string_view bytes, std::string where) : s_(bytes), where_(std::move(where)) {}

    [[noreturn]] void fail(const std::string& what) const { throw io_error(where_ + ": " + what); }
    bool at_end()
    {
        skip_space();
        return p_ >= s_.size();
    }
    /// The next line, whole (the header's title).
    std::string_view line()
    {
        const std::size_t e = s_.find('\n', p_);
        const std::string_view l = s_.substr(p_, e == std::string_view::npos ? std::string_view::npos : e - p_);
        p_ = e == std::string_view::npos ? s_.size() : e + 1;
        return trimmed(l);
    }
    std::string_view word()
    {
        skip_space();
        const std::size_t b = p_;
        while (p_ < s_.size() && !is_space(s_[p_])) ++p_;
        if (b == p_) fail("truncated (a keyword or value expected at the end of the file)");
        return s_.substr(b, p_ - b);
    }
    /// The next word, left in place.
    std::string_view peek_word()
    {
        const std::size_t keep = p_;
        skip_space();
        std::size_t e = p_;
        while (e < s_.size() && !is_space(s_[e])) ++e;
        const auto w = s_.substr(p_, e - p_);
        p_ = keep;
        return w;
    }
    /// Skips the rest of the line and the lines up to the next empty one (a METADATA block).
    void skip_block()
    {
        line();
        while (p_ < s_.size() && !line().empty()) {
        }
    }
    std::int64_t count(const char* what)
    {
        const auto w = word();
        std::int64_t v = -1;
        const auto [e, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
        if (ec != std::errc() || e != w.data() + w.size() || v < 0)
            fail(std::string(what) + " '" + std::string(w) + "' is not a count");
        return v;
    }
    /// a × b values: a count no file of this size can hold (every value takes a byte at least,
    /// and the product must not wrap) is truncated data.
    std::size_t times(std::size_t a, std::size_t b) const
    {
        if (b != 0 && a > s_.size() / b)
            fail("truncated: " + std::to_string(a) + " × " + std::to_string(b) + " values announced in a file of " +
                 std::to_string(s_.size()) + " bytes");
        return a * b;
    }
    /// n values of the given VTK type as doubles.
    std::vector<double> values(std::size_t n, std::string_view type, vtk_encoding encoding)
    {
        (void)times(n, 1); // before any allocation
        std::vector<double> out(n);
        if (encoding == vtk_encoding::ascii) {
            for (auto& v : out) {
                const auto w = word();
                if (!parse_number(w, v)) fail("'" + std::string(w) + "' is not a number");
            }
            return out;
        }
        // binary: the values start after the keyword line's newline
        const std::size_t e = s_.find('\n', p_);
        if (e == std::string_view::npos) fail("truncated (binary data expected)");
        p_ = e + 1;
        const std::size_t size = type_size(type);
        if (n > (s_.size() - std::min(p_, s_.size())) / size)
            fail("truncated: " + std::to_string(n) + " values of " + std::string(type) + " expected, " +
                 std::to_string((s_.size() - p_) / size) + " present");
        for (std::size_t i = 0; i < n; ++i, p_ += size) out[i] = big_endian_value(type, s_.data() + p_);
        return out;
    }
    /// Skips n values (a section this reader does not keep: cells, cell data).
    void skip(std::size_t n, std::string_view type, vtk_encoding encoding) { (void)values(n, type, encoding); }

    static std::size_t type_size(std::string_view t)
    {
        if (t == "double" || t == "long" || t == "unsigned_long" || t == "vtkIdType" || t == "vtktypeint64") return 8;
        if (t == "float" || t == "int" || t == "unsigned_int") return 4;
        if (t == "short" || t == "unsigned_short") return 2;
        if (t == "char" || t == "unsigned_char" || t == "bit") return 1;
        return 0;
    }
    void require_type(std::string_view t) const
    {
        if (type_size(t) == 0 || t == "bit")
            fail("data type '" + std::string(t) + "' is not one of double, float, long, int, short, char (signed or not)");
    }

private:
    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    void skip_space()
    {
        while (p_ < s_.size() && is_space(s_[p_])) ++p_;
    }
    template <class T>
    static T load(const char* b)
    {
        unsigned char raw[sizeof(T)];
        std::memcpy(raw, b, sizeof(T));
        if constexpr (std::endian::native == std::endian::little) std::reverse(raw, raw + sizeof(T));
        T v;
        std::memcpy(&v, raw, sizeof(T));
        return v;
    }
    static double big_endian_value(std::string_view t, const char* b)
    {
        if (t == "double") return load<double>(b);
        if (t == "float") return static_cast<double>(load<float>(b));
        if (t == "long" || t == "vtkIdType" || t == "vtktypeint64") return static_cast<double>(load<std::int64_t>(b));
        if (t == "unsigned_long") return static_cast<double>(load<std::uint64_t>(b));
        if (t == "int") return static_cast<double>(load<std::int32_t>(b));
        if (t == "unsigned_int") return static_cast<double>(load<std::uint32_t>(b));
        if (t == "short") return static_cast<double>(load<std::int16_t>(b));
        if (t == "unsigned_short") return static_cast<double>(load<std::uint16_t>(b));
        if (t == "char") return static_cast<double>(static_cast<signed char>(b[0]));
        return static_cast<double>(static_cast<unsigned char>(b[0]));
    }

    std::string_view s_;
    std::string where_;
    std::size_t p_ = 0;
};
} // namespace detail

/// Parses a legacy VTK file: POINTS become x, y, z; each POINT_DATA array one column (a
/// SCALARS array of one component keeps its name, one of c components and VECTORS / NORMALS
/// become name_x, name_y, name_z or name_0 … name_{c−1}). Cells, CELL_DATA and lookup tables are
/// skipped.
/// \param bytes   the file's contents
/// \param source  the file's name, for messages
/// \throws io_error naming the problem: not a legacy VTK file, an unknown dataset or data type,
///         a point-data array whose length differs from the points', truncated data
inline particle_table parse_vtk_legacy(std::string_view bytes, const std::string& source = "vtk")
{
    detail::vtk_cursor in(bytes, "vtk " + source);
    const auto magic = in.line();
    if (magic.substr(0, 22) != "# vtk DataFile Version")
        in.fail("not a legacy VTK file (its first line is not '# vtk DataFile Version ...')");
    in.line(); // the title
    const auto format = in.word();
    if (format != "ASCII" && format != "BINARY") in.fail("format '" + std::string(format) + "', expected ASCII or BINARY");
    const auto encoding = format == "ASCII" ? vtk_encoding::ascii : vtk_encoding::binary;
    if (in.word() != "DATASET") in.fail("no DATASET line");
    const auto dataset = in.word();
    if (dataset != "POLYDATA" && dataset != "UNSTRUCTURED_GRID")
        in.fail("dataset '" + std::string(dataset) + "', expected POLYDATA or UNSTRUCTURED_GRID");

    particle_table table;
    std::int64_t points = -1, cells = 0;
    std::int64_t* data_count = nullptr; // the section being read: POINT_DATA or CELL_DATA
    std::int64_t point_data = -1, cell_data = -1;
    auto add = [&](std::string name, std::vector<double> v, bool keep) {
        if (!keep) return;
        if (static_cast<std::int64_t>(v.size()) != points)
            in.fail("array '" + name + "' has " + std::to_string(v.size()) + " values, expected " +
                    std::to_string(points) + " (one per point)");
        table.add(std::move(name), std::move(v));
    };
    auto components = [&](const std::string& name, std::size_t c, std::vector<double> v, bool keep) {
        const std::size_t n = c == 0 ? 0 : v.size() / c;
        for (std::size_t k = 0; k < c; ++k) {
            std::vector<double> part(n);
            for (std::size_t i = 0; i < n; ++i) part[i] = v[i * c + k];
            add(detail::vtk_component_name(name, k, c), std::move(part), keep);
        }
    };
    while (!in.at_end()) {
        const auto key = in.word();
        if (key == "POINTS") {
            points = in.count("POINTS");
            const auto type = in.word();
            in.require_type(type);
            const auto v = in.values(in.times(static_cast<std::size_t>(points), 3), type, encoding);
            std::vector<double> x(static_cast<std::size_t>(points)), y(x.size()), z(x.size());
            for (std::size_t i = 0; i < x.size(); ++i) x[i] = v[3 * i], y[i] = v[3 * i + 1], z[i] = v[3 * i + 2];
            table.add("x", std::move(x));
            table.add("y", std::move(y));
            table.add("z", std::move(z));
        } else if (key == "VERTICES" || key == "LINES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS" ||
                   key == "CELLS") {
            cells = in.count("cells");
            const auto size = in.count("cell list size");
            if (in.peek_word() == "OFFSETS") { // DataFile Version 5.1: offsets, then connectivity
                in.word();
                const auto offsets_type = in.word();
                in.require_type(offsets_type);
                in.skip(static_cast<std::size_t>(cells), offsets_type, encoding);
                if (in.word() != "CONNECTIVITY") in.fail("OFFSETS without CONNECTIVITY");
                const auto connectivity_type = in.word();
                in.require_type(connectivity_type);
                in.skip(static_cast<std::size_t>(size), connectivity_type, encoding);
            } else {
                in.skip(static_cast<std::size_t>(size), "int", encoding);
            }
        } else if (key == "CELL_TYPES") {
            in.skip(static_cast<std::size_t>(in.count("CELL_TYPES")), "int", encoding);
        } else if (key == "POINT_DATA" || key == "CELL_DATA") {
            auto& n = key == "POINT_DATA" ? point_data : cell_data;
            n = in.count(key == "POINT_DATA" ? "POINT_DATA" : "CELL_DATA");
            data_count = &n;
            if (key == "POINT_DATA" && n != points)
                in.fail("POINT_DATA " + std::to_string(n) + " for " + std::to_string(points) + " points");
        } else if (key == "SCALARS" || key == "VECTORS" || key == "NORMALS" || key == "FIELD") {
            if (!data_count && key != "FIELD") in.fail(std::string(key) + " outside POINT_DATA or CELL_DATA");
            const bool keep = data_count == &point_data; // dataset FIELD data and CELL_DATA: skipped
            const auto n = data_count ? static_cast<std::size_t>(*data_count) : std::size_t(0);
            if (key == "FIELD") {
                in.word(); // the field's name
                const auto arrays = in.count("FIELD arrays");
                for (std::int64_t a = 0; a < arrays; ++a) {
                    const std::string name(in.word());
                    const auto c = static_cast<std::size_t>(in.count("components"));
                    const auto tuples = static_cast<std::size_t>(in.count("tuples"));
                    const auto type = in.word();
                    in.require_type(type);
                    if (keep && tuples != n)
                        in.fail("FIELD array '" + name + "' has " + std::to_string(tuples) + " tuples, expected " +
                                std::to_string(n));
                    components(name, c, in.values(in.times(c, tuples), type, encoding), keep);
                }
                continue;
            }
            const std::string name(in.word());
            const auto type = in.word();
            in.require_type(type);
            std::size_t c = key == "SCALARS" ? 1 : 3;
            if (key == "SCALARS") {
                // optional component count, then LOOKUP_TABLE name
                auto next = in.word();
                if (next != "LOOKUP_TABLE") {
                    std::int64_t k = 0;
                    const auto [e, ec] = std::from_chars(next.data(), next.data() + next.size(), k);
                    if (ec != std::errc() || e != next.data() + next.size() || k < 1 || k > 4)
                        in.fail("SCALARS '" + name + "': component count '" + std::string(next) + "', expected 1 to 4");
                    c = static_cast<std::size_t>(k);
                    next = in.word();
                }
                if (next != "LOOKUP_TABLE") in.fail("SCALARS '" + name + "' without LOOKUP_TABLE");
                in.word(); // the table's name
            }
            components(name, c, in.values(in.times(c, n), type, encoding), keep);
        } else if (key == "LOOKUP_TABLE") {
            in.word();
            const auto n = in.times(static_cast<std::size_t>(in.count("LOOKUP_TABLE size")), 4);
            in.skip(n, encoding == vtk_encoding::binary ? "unsigned_char" : "float", encoding);
        } else if (key == "METADATA") {
            in.skip_block(); // VTK 9's metadata: lines up to an empty one
        } else {
            in.fail("unknown keyword '" + std::string(key) + "'");
        }
    }
    (void)cells;
    if (points < 0) in.fail("no POINTS");
    return table;
}

/// Reads a legacy VTK particle file (parse_vtk_legacy).
/// \throws io_error when the file cannot be read, or as parse_vtk_legacy
inline particle_table read_vtk_legacy(const std::string& path)
{
    return parse_vtk_legacy(read_file(path, "vtk"), path);
}

/// The table as a legacy VTK POLYDATA file: x, y (and z, 0 when absent) as POINTS, one vertex
/// per particle (so that ParaView draws them), every other column a one-component SCALARS
/// array of doubles. BINARY data read back bit for bit; ASCII in the shortest exact form.
/// \throws io_error when the table has no x or y
inline std::string format_vtk_legacy(const particle_table& table, vtk_encoding encoding = vtk_encoding::binary,
                                     const std::string& title = "sphaml particles")
{
    const auto& x = table.column("x", "vtk");
    const auto& y = table.column("y", "vtk");
    const std::vector<double> zeros(table.has("z") ? 0 : x.size(), 0.0);
    const auto& z = table.has("z") ? table.column("z") : zeros;
    const bool binary = encoding == vtk_encoding::binary;
    std::string out = "# vtk DataFile Version 3.0\n" + title + "\n" + (binary ? "BINARY" : "ASCII") + "\nDATASET POLYDATA\n";
    auto put_double = [&](double v) {
        if (!binary) {
            detail::append_number(out, v);
            out += ' ';
            return;
        }
        unsigned char raw[8];
        std::memcpy(raw, &v, 8);
        if constexpr (std::endian::native == std::endian::little) std::reverse(raw, raw + 8);
        out.append(reinterpret_cast<const char*>(raw), 8);
    };
    auto put_int = [&](std::int32_t v) {
        if (!binary) {
            out += std::to_string(v) + ' ';
            return;
        }
        unsigned char raw[4];
        std::memcpy(raw, &v, 4);
        if constexpr (std::endian::native == std::endian::little) std::reverse(raw, raw + 4);
        out.append(reinterpret_cast<const char*>(raw), 4);
    };
    const std::size_t n = x.size();
    out += "POINTS " + std::to_string(n) + " double\n";
    for (std::size_t i = 0; i < n; ++i) put_double(x[i]), put_double(y[i]), put_double(z[i]);
    out += "\nVERTICES " + std::to_string(n) + " " + std::to_string(2 * n) + "\n";
    for (std::size_t i = 0; i < n; ++i) put_int(1), put_int(static_cast<std::int32_t>(i));
    out += "\nPOINT_DATA " + std::to_string(n) + "\n";
    for (const auto& name : table.names()) {
        if (name == "x" || name == "y" || name == "z") continue;
        out += "SCALARS " + name + " double 1\nLOOKUP_TABLE default\n";
        for (const double v : table.column(name)) put_double(v);
        out += '\n';
    }
    return out;
}

/// Writes the table as a legacy VTK file (format_vtk_legacy), through a temporary renamed at
/// the end.
/// \throws io_error when the file cannot be written or the table has no x or y
inline void write_vtk_legacy(const std::string& path, const particle_table& table,
                             vtk_encoding encoding = vtk_encoding::binary)
{
    write_file_atomically(path, format_vtk_legacy(table, encoding), "vtk");
}

} // namespace sphaml::io
