#pragma once
/// \file
/// Particle tables as CSV: a header line of array names, then one line of numbers per particle.

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "../core/error.hpp"
#include "atomic_file.hpp"
#include "particle_table.hpp"

namespace sphaml::io {

namespace detail {
/// `text` without leading and trailing blanks (and a trailing carriage return).
inline std::string_view trimmed(std::string_view text)
{
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
    return text;
}

/// The fields of one line, split at commas.
inline std::vector<std::string_view> split_fields(std::string_view line)
{
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        fields.push_back(trimmed(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (comma == std::string_view::npos) return fields;
        start = comma + 1;
    }
}

/// A number in full (from_chars: the shortest text written by to_chars reads back bit for bit).
inline bool parse_number(std::string_view text, double& value)
{
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

/// The shortest text of v that reads back as v.
inline void append_number(std::string& out, double v)
{
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, ec == std::errc() ? end : buffer);
}
} // namespace detail

/// Parses CSV text: the first non-empty line names the arrays, each further non-empty line
/// holds one number per array (a UTF-8 byte-order mark, blanks around fields and CRLF line ends
/// are accepted; `#` starts a comment line).
/// \param text    the file's contents
/// \param source  the file's name, for messages
/// \throws io_error naming the line (and column) of a missing header, a duplicate name, a line
///         with another number of fields or a field that is not a number
inline particle_table parse_csv(std::string_view text, const std::string& source = "csv")
{
    const std::string where = "csv " + source;
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    std::vector<std::string> names;
    std::vector<std::vector<double>> columns;
    std::size_t line_number = 0, pos = 0;
    while (pos <= text.size()) {
        const std::size_t end = text.find('\n', pos);
        const std::string_view line =
            detail::trimmed(text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
        ++line_number;
        pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
        if (line.empty() || line.front() == '#') continue;
        const auto fields = detail::split_fields(line);
        if (names.empty()) {
            for (const auto& f : fields) {
                if (f.empty()) throw io_error(where + ": line " + std::to_string(line_number) + ": an empty array name");
                double ignored = 0.0;
                if (detail::parse_number(f, ignored))
                    throw io_error(where + ": line " + std::to_string(line_number) + ": '" + std::string(f) +
                                   "' is a number, expected a header line of array names");
                names.emplace_back(f);
            }
            columns.resize(names.size());
            continue;
        }
        if (fields.size() != names.size())
            throw io_error(where + ": line " + std::to_string(line_number) + " has " + std::to_string(fields.size()) +
                           " fields, expected " + std::to_string(names.size()) + " (one per array)");
        for (std::size_t c = 0; c < fields.size(); ++c) {
            double v = 0.0;
            if (!detail::parse_number(fields[c], v))
                throw io_error(where + ": line " + std::to_string(line_number) + ", array '" + names[c] + "': '" +
                               std::string(fields[c]) + "' is not a number");
            columns[c].push_back(v);
        }
    }
    if (names.empty()) throw io_error(where + ": no header line (an empty file)");
    particle_table table;
    for (std::size_t c = 0; c < names.size(); ++c) table.add(names[c], std::move(columns[c]));
    return table;
}

/// Reads a CSV particle file (parse_csv).
/// \throws io_error when the file cannot be read, or as parse_csv
inline particle_table read_csv(const std::string& path) { return parse_csv(read_file(path, "csv"), path); }

/// The table as CSV text: a header, then every value in its shortest exact form.
inline std::string format_csv(const particle_table& table)
{
    std::string out;
    for (std::size_t c = 0; c < table.names().size(); ++c) out += (c ? "," : "") + table.names()[c];
    out += '\n';
    std::vector<const std::vector<double>*> columns;
    for (const auto& name : table.names()) columns.push_back(&table.column(name));
    for (std::size_t i = 0; i < table.size(); ++i) {
        for (std::size_t c = 0; c < columns.size(); ++c) {
            if (c) out += ',';
            detail::append_number(out, (*columns[c])[i]);
        }
        out += '\n';
    }
    return out;
}

/// Writes the table as CSV (through a temporary renamed at the end); reading it back gives the
/// same values bit for bit.
/// \throws io_error when the file cannot be written
inline void write_csv(const std::string& path, const particle_table& table)
{
    write_file_atomically(path, format_csv(table), "csv");
}

} // namespace sphaml::io
