#pragma once
/// \file
/// Particle tables as VTK XML files: UnstructuredGrid (`.vtu`) and PolyData (`.vtp`), as
/// ParaView, SPHinXsys and DualSPHysics write them — one piece, its Points and PointData, the
/// arrays in ASCII, inline base64 ("binary") or appended (raw or base64), either byte order,
/// 32- or 64-bit block headers. The XML is read and written by pugixml (sphaml::io); the
/// arrays are decoded here, every count and offset checked against the file's size before
/// anything is allocated for it.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <pugixml.hpp>

#include "../core/error.hpp"
#include "atomic_file.hpp"
#include "csv.hpp"
#include "particle_table.hpp"
#include "vtk_legacy.hpp"

namespace sphaml::io {

/// The dataset of a VTK XML file.
enum class vtk_xml_kind {
    unstructured_grid, ///< `.vtu`, VTKFile type="UnstructuredGrid": one VTK_VERTEX cell per particle
    poly_data          ///< `.vtp`, VTKFile type="PolyData": one vertex (Verts) per particle
};

/// How a written VTK XML file stores its arrays.
enum class vtk_xml_encoding {
    ascii,           ///< format="ascii": the numbers as text, in their shortest exact form
    binary,          ///< format="binary": inline base64 of a UInt64 byte count and the values
    appended_raw,    ///< format="appended", AppendedData encoding="raw" (ParaView's default; the smallest file)
    appended_base64  ///< format="appended", AppendedData encoding="base64"
};

namespace detail {
/// A VTK XML data type: its name, its size in bytes and whether it is a floating-point ('f'),
/// signed ('i') or unsigned ('u') type; size 0 for an unknown name.
struct vtk_xml_type {
    std::string_view name;
    std::size_t size = 0;
    char kind = 0;
};

inline vtk_xml_type vtk_xml_type_of(std::string_view name)
{
    static constexpr vtk_xml_type types[] = {{"Float32", 4, 'f'}, {"Float64", 8, 'f'}, {"Int8", 1, 'i'},
                                             {"Int16", 2, 'i'},   {"Int32", 4, 'i'},   {"Int64", 8, 'i'},
                                             {"UInt8", 1, 'u'},   {"UInt16", 2, 'u'},  {"UInt32", 4, 'u'},
                                             {"UInt64", 8, 'u'}};
    for (const auto& t : types)
        if (t.name == name) return t;
    return {name, 0, 0};
}

/// A value of type T stored at b, its bytes reversed when the file's byte order is not the machine's.
template <class T>
T vtk_xml_load(const char* b, bool swap)
{
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, b, sizeof(T));
    if (swap) std::reverse(raw, raw + sizeof(T));
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
}

inline double vtk_xml_value(const vtk_xml_type& t, const char* b, bool swap)
{
    switch (t.kind == 'f' ? 10 * t.size : t.kind == 'i' ? t.size : 100 + t.size) {
    case 40: return static_cast<double>(vtk_xml_load<float>(b, swap));
    case 80: return vtk_xml_load<double>(b, swap);
    case 1: return static_cast<double>(vtk_xml_load<std::int8_t>(b, swap));
    case 2: return static_cast<double>(vtk_xml_load<std::int16_t>(b, swap));
    case 4: return static_cast<double>(vtk_xml_load<std::int32_t>(b, swap));
    case 8: return static_cast<double>(vtk_xml_load<std::int64_t>(b, swap));
    case 101: return static_cast<double>(vtk_xml_load<std::uint8_t>(b, swap));
    case 102: return static_cast<double>(vtk_xml_load<std::uint16_t>(b, swap));
    case 104: return static_cast<double>(vtk_xml_load<std::uint32_t>(b, swap));
    default: return static_cast<double>(vtk_xml_load<std::uint64_t>(b, swap));
    }
}

/// Base64 of the bytes (RFC 4648, padded with '=').
inline std::string base64_encode(std::string_view bytes)
{
    static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t w = 0;
        for (std::size_t k = 0; k < 3; ++k)
            w = (w << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? alphabet[(w >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

/// Reads one VTK XML file into a particle_table; see parse_vtk_xml.
class vtk_xml_reader {
public:
    vtk_xml_reader(std::string_view bytes, std::string where) : bytes_(bytes), where_(std::move(where)) {}

    particle_table read()
    {
        const std::string xml = split_appended();
        pugi::xml_document doc;
        const auto parsed = doc.load_buffer(xml.data(), xml.size());
        if (!parsed)
            fail(std::string("not XML (") + parsed.description() + " at byte " + std::to_string(parsed.offset) + ")");
        const auto root = doc.document_element();
        if (std::string_view(root.name()) != "VTKFile")
            fail(std::string("not a VTKFile (the root element is <") + root.name() + ">)");
        const std::string_view type = root.attribute("type").value();
        if (type != "UnstructuredGrid" && type != "PolyData")
            fail("type '" + std::string(type) + "', expected UnstructuredGrid (.vtu) or PolyData (.vtp)");
        if (const std::string_view c = root.attribute("compressor").value(); !c.empty())
            fail("compressed data (compressor '" + std::string(c) +
                 "') is not supported, write uncompressed (ParaView: Save Data, Compressor Type None)");
        const std::string_view order = root.attribute("byte_order").as_string("LittleEndian");
        if (order != "LittleEndian" && order != "BigEndian")
            fail("byte_order '" + std::string(order) + "', expected LittleEndian or BigEndian");
        swap_ = (order == "BigEndian") != (std::endian::native == std::endian::big);
        const std::string_view header = root.attribute("header_type").as_string("UInt32");
        if (header != "UInt32" && header != "UInt64")
            fail("header_type '" + std::string(header) + "', expected UInt32 or UInt64");
        header_size_ = header == "UInt64" ? 8 : 4;
        if (const auto appended = root.child("AppendedData")) {
            const std::string_view e = appended.attribute("encoding").value();
            if (e != "raw" && e != "base64") fail("AppendedData encoding '" + std::string(e) + "', expected raw or base64");
            appended_base64_ = e == "base64";
            has_appended_ = true;
        }

        const auto dataset = root.child(root.attribute("type").value());
        if (!dataset) fail("no <" + std::string(type) + "> element");
        std::size_t pieces = 0;
        for (auto p = dataset.child("Piece"); p; p = p.next_sibling("Piece")) ++pieces;
        if (pieces != 1)
            fail(std::to_string(pieces) + " Pieces, expected one (merge them into one, e.g. ParaView's Merge Blocks, "
                                          "or write one file per piece)");
        const auto piece = dataset.child("Piece");
        const std::size_t n = count(piece, "NumberOfPoints");

        const auto points = piece.child("Points").child("DataArray");
        if (!points) fail("no Points (a Piece without <Points><DataArray>)");
        if (const std::size_t c = components(points, "Points"); c != 3)
            fail("Points DataArray has " + std::to_string(c) + " components, expected 3");
        const auto xyz = values(points, "Points", n, 3);
        particle_table table;
        static const char* axes[] = {"x", "y", "z"};
        for (std::size_t a = 0; a < 3; ++a) {
            std::vector<double> v(n);
            for (std::size_t i = 0; i < n; ++i) v[i] = xyz[3 * i + a];
            table.add(axes[a], std::move(v));
        }
        for (const auto& array : piece.child("PointData").children("DataArray")) {
            const std::string name = array.attribute("Name").value();
            if (name.empty()) fail("a PointData DataArray without a Name");
            const std::size_t c = components(array, name);
            const auto v = values(array, name, n, c);
            for (std::size_t k = 0; k < c; ++k) {
                std::string column = vtk_component_name(name, k, c);
                if (table.has(column))
                    fail("array '" + column + "' given twice (point data '" + name + "' and an earlier array)");
                std::vector<double> part(n);
                for (std::size_t i = 0; i < n; ++i) part[i] = v[i * c + k];
                table.add(std::move(column), std::move(part));
            }
        }
        return table;
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw io_error(where_ + ": " + what); }
    static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

    /// Cuts the appended data out of the file, where it may hold any byte (raw encoding), and
    /// returns the XML around it: the file up to AppendedData's '_' and from its end tag on.
    std::string split_appended()
    {
        const std::size_t tag = bytes_.find("<AppendedData");
        if (tag == std::string_view::npos) return std::string(bytes_);
        const std::size_t close = bytes_.find('>', tag);
        if (close == std::string_view::npos) fail("truncated (the AppendedData tag is not closed)");
        if (bytes_[close - 1] == '/') return std::string(bytes_);
        std::size_t mark = close + 1;
        while (mark < bytes_.size() && is_blank(bytes_[mark])) ++mark;
        if (mark >= bytes_.size()) fail("truncated appended data (nothing after the AppendedData tag)");
        if (bytes_[mark] != '_') fail("AppendedData does not start with '_'");
        const std::size_t end = bytes_.rfind("</AppendedData>");
        if (end == std::string_view::npos || end < mark)
            fail("truncated appended data (no </AppendedData> after its " + std::to_string(bytes_.size() - mark - 1) +
                 " bytes)");
        appended_ = bytes_.substr(mark + 1, end - mark - 1);
        return std::string(bytes_.substr(0, mark)) + std::string(bytes_.substr(end));
    }

    /// A non-negative integer attribute, required.
    std::size_t count(const pugi::xml_node& node, const char* name) const
    {
        const auto attr = node.attribute(name);
        if (!attr) fail(std::string("<") + node.name() + "> without " + name);
        return parse_count(attr.value(), name);
    }
    std::size_t parse_count(std::string_view text, const std::string& what) const
    {
        while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
        while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
        std::uint64_t v = 0;
        const auto [e, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || e != text.data() + text.size() || text.empty() ||
            v > std::numeric_limits<std::size_t>::max())
            fail(what + " '" + std::string(text) + "' is not a count");
        return static_cast<std::size_t>(v);
    }
    std::size_t components(const pugi::xml_node& array, const std::string& name) const
    {
        const auto attr = array.attribute("NumberOfComponents");
        const std::size_t c = attr ? parse_count(attr.value(), "array '" + name + "': NumberOfComponents") : 1;
        if (c == 0) fail("array '" + name + "' has NumberOfComponents 0");
        return c;
    }

    /// The n × c values of an array as doubles, read in its format.
    std::vector<double> values(const pugi::xml_node& array, const std::string& name, std::size_t n, std::size_t c) const
    {
        const std::string_view type_name = array.attribute("type").value();
        const auto type = vtk_xml_type_of(type_name);
        if (type.size == 0)
            fail("array '" + name + "': data type '" + std::string(type_name) +
                 "' is not one of Float32, Float64, Int8, Int16, Int32, Int64, UInt8, UInt16, UInt32, UInt64");
        if (const auto tuples = array.attribute("NumberOfTuples"))
            if (parse_count(tuples.value(), "array '" + name + "': NumberOfTuples") != n)
                fail("array '" + name + "' has NumberOfTuples " + std::string(tuples.value()) + ", expected " +
                     std::to_string(n) + " (one per point)");
        const std::string_view format = array.attribute("format").as_string("ascii"); // VTK: absent is ascii
        // every value takes a byte of the file at least (a character, or its bytes): a count no
        // file of this size can hold is truncated data, refused before anything is allocated
        const std::size_t per_value = format == "ascii" ? 1 : type.size;
        if (n != 0 && (c > bytes_.size() / n || n * c > bytes_.size() / per_value))
            fail("truncated: array '" + name + "' of " + std::to_string(n) + " points × " + std::to_string(c) +
                 " components announced in a file of " + std::to_string(bytes_.size()) + " bytes");
        const std::size_t m = n * c;
        const std::string expected = std::to_string(m) + " (" + std::to_string(n) + " points × " + std::to_string(c) +
                                     (c == 1 ? " component)" : " components)");
        if (format == "ascii") {
            const std::string text = text_of(array);
            std::vector<double> out;
            out.reserve(m);
            std::size_t p = 0;
            while (true) {
                while (p < text.size() && is_blank(text[p])) ++p;
                if (p == text.size()) break;
                std::size_t e = p;
                while (e < text.size() && !is_blank(text[e])) ++e;
                const std::string_view word(text.data() + p, e - p);
                if (out.size() == m)
                    fail("array '" + name + "' has more than " + expected + " values");
                double v = 0.0;
                if (!parse_number(word, v)) fail("array '" + name + "': '" + std::string(word) + "' is not a number");
                out.push_back(v);
                p = e;
            }
            if (out.size() != m)
                fail("array '" + name + "' has " + std::to_string(out.size()) + " values, expected " + expected);
            return out;
        }
        std::string decoded; // binary, appended base64
        std::string_view data;
        if (format == "binary") {
            const std::string text = text_of(array);
            std::size_t p = 0;
            data = block(text, p, decoded, name);
        } else if (format == "appended") {
            if (!has_appended_) fail("array '" + name + "' is appended, and the file has no AppendedData");
            const auto offset_attr = array.attribute("offset");
            if (!offset_attr) fail("appended array '" + name + "' without an offset");
            std::size_t p = parse_count(offset_attr.value(), "array '" + name + "': offset");
            if (p > appended_.size())
                fail("truncated appended data: array '" + name + "' at offset " + std::to_string(p) + " of " +
                     std::to_string(appended_.size()) + " bytes");
            if (appended_base64_) {
                data = block(appended_, p, decoded, name);
            } else {
                if (appended_.size() - p < header_size_)
                    fail("truncated appended data: array '" + name + "' at offset " + std::to_string(p) + " of " +
                         std::to_string(appended_.size()) + " bytes");
                const std::uint64_t bytes = header_value(appended_.data() + p);
                if (bytes > appended_.size() - p - header_size_)
                    fail("truncated appended data: array '" + name + "' of " + std::to_string(bytes) + " bytes at offset " +
                         std::to_string(p) + ", " + std::to_string(appended_.size() - p - header_size_) + " left");
                data = appended_.substr(p + header_size_, static_cast<std::size_t>(bytes));
            }
        } else {
            fail("array '" + name + "': format '" + std::string(format) + "', expected ascii, binary or appended");
        }
        if (data.size() != m * type.size)
            fail("array '" + name + "' holds " + std::to_string(data.size()) + " bytes (" +
                 std::to_string(data.size() / type.size) + " values of " + std::string(type.name) + "), expected " +
                 expected);
        std::vector<double> out(m);
        for (std::size_t i = 0; i < m; ++i) out[i] = vtk_xml_value(type, data.data() + i * type.size, swap_);
        return out;
    }

    /// The text of an element (its character data, without child elements such as ParaView's InformationKey).
    static std::string text_of(const pugi::xml_node& node)
    {
        std::string text;
        for (const auto& child : node.children())
            if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) (text += child.value()) += ' ';
        return text;
    }

    std::uint64_t header_value(const char* b) const
    {
        return header_size_ == 8 ? vtk_xml_load<std::uint64_t>(b, swap_) : vtk_xml_load<std::uint32_t>(b, swap_);
    }

    /// One base64 block from text[p…]: the byte count (header_type), then that many bytes; the
    /// bytes, decoded into `decoded`.
    std::string_view block(std::string_view text, std::size_t& p, std::string& decoded, const std::string& name) const
    {
        decode(text, p, header_size_, decoded, name);
        if (decoded.size() < header_size_) fail("truncated: array '" + name + "' ends inside its base64 byte count");
        const std::uint64_t bytes = header_value(decoded.data());
        // 3 bytes for every 4 characters left: the announced count must fit before it is decoded
        if (bytes > (text.size() - p) / 4 * 3 + decoded.size() - header_size_)
            fail("truncated: array '" + name + "' announces " + std::to_string(bytes) + " bytes in " +
                 std::to_string(text.size() - p) + " base64 characters");
        decode(text, p, header_size_ + static_cast<std::size_t>(bytes), decoded, name);
        if (decoded.size() < header_size_ + bytes)
            fail("truncated: array '" + name + "' holds " + std::to_string(decoded.size() - header_size_) +
                 " of the " + std::to_string(bytes) + " bytes it announces");
        return std::string_view(decoded).substr(header_size_, static_cast<std::size_t>(bytes));
    }

    /// Decodes base64 groups from text[p…] until `out` holds `want` bytes or the text ends
    /// (blanks skipped). A group padded with '=' may be followed by more: VTK encodes a block's
    /// header and data apart when it compresses, together when it does not.
    void decode(std::string_view text, std::size_t& p, std::size_t want, std::string& out, const std::string& name) const
    {
        auto sextet = [](char ch) -> int {
            if (ch >= 'A' && ch <= 'Z') return ch - 'A';
            if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
            if (ch >= '0' && ch <= '9') return ch - '0' + 52;
            if (ch == '+') return 62;
            if (ch == '/') return 63;
            return ch == '=' ? 64 : -1;
        };
        while (out.size() < want) {
            int s[4];
            std::size_t k = 0;
            while (k < 4 && p < text.size()) {
                const char ch = text[p++];
                if (is_blank(ch)) continue;
                s[k] = sextet(ch);
                if (s[k] < 0) fail("array '" + name + "': bad base64 (character '" + std::string(1, ch) + "')");
                ++k;
            }
            if (k == 0) return;
            if (k < 4) fail("array '" + name + "': bad base64 (the text ends inside a group of four characters)");
            if (s[0] == 64 || s[1] == 64 || (s[2] == 64 && s[3] != 64))
                fail("array '" + name + "': bad base64 (a misplaced '=')");
            const std::uint32_t w = (static_cast<std::uint32_t>(s[0]) << 18) | (static_cast<std::uint32_t>(s[1]) << 12) |
                                    (static_cast<std::uint32_t>(s[2] & 63) << 6) | static_cast<std::uint32_t>(s[3] & 63);
            out += static_cast<char>((w >> 16) & 0xFF);
            if (s[2] != 64) out += static_cast<char>((w >> 8) & 0xFF);
            if (s[3] != 64) out += static_cast<char>(w & 0xFF);
        }
    }

    std::string_view bytes_;
    std::string where_;
    std::string_view appended_; // the bytes after AppendedData's '_'
    bool has_appended_ = false;
    bool appended_base64_ = false;
    bool swap_ = false;
    std::size_t header_size_ = 4;
};
} // namespace detail

/// Parses a VTK XML file, UnstructuredGrid (`.vtu`) or PolyData (`.vtp`): the Points become x,
/// y, z; each PointData array one column (one component keeps its name, c components become
/// name_x, name_y, name_z or name_0 … name_{c−1}, as parse_vtk_legacy names them). Cells,
/// Verts, CellData and FieldData are skipped. Arrays may be ascii, binary (inline base64) or
/// appended (raw or base64) with a UInt32 (the default) or UInt64 byte-count header, in either
/// byte_order, of types Float32, Float64, Int8 … Int64 and UInt8 … UInt64. A file of one Piece
/// only (a file of several is refused: merge them, or write one file per piece). A NaN is read
/// as such, as the other readers do; particle_table::require_finite (called by
/// particles_from_table) names it.
/// \param bytes   the file's contents
/// \param source  the file's name, for messages
/// \throws io_error naming the problem: not XML, not a VTKFile, another dataset type, no Points,
///         an array of another length than the points', a data type, format, byte order or
///         header type it does not know, bad base64, truncated appended data, compressed data
inline particle_table parse_vtk_xml(std::string_view bytes, const std::string& source = "vtk_xml")
{
    return detail::vtk_xml_reader(bytes, "vtk xml " + source).read();
}

/// Reads a VTK XML particle file, `.vtu` or `.vtp` (parse_vtk_xml).
/// \throws io_error when the file cannot be read, or as parse_vtk_xml
inline particle_table read_vtk_xml(const std::string& path) { return parse_vtk_xml(read_file(path, "vtk xml"), path); }

/// The table as a VTK XML file that ParaView, VisIt and VTK read: x, y (and z, 0 when absent)
/// as the Points, one vertex per particle (a VTK_VERTEX cell in an UnstructuredGrid, Verts in
/// a PolyData) so that they are drawn, every other column a one-component Float64 PointData
/// array. Binary and appended data read back bit for bit; ASCII in the shortest exact form,
/// bit for bit too. Written in the machine's byte order with UInt64 headers, uncompressed.
/// \param table     the particles
/// \param kind      UnstructuredGrid (`.vtu`) or PolyData (`.vtp`)
/// \param encoding  how the arrays are stored
/// \throws io_error when the table has no x or y
inline std::string format_vtk_xml(const particle_table& table, vtk_xml_kind kind = vtk_xml_kind::unstructured_grid,
                                  vtk_xml_encoding encoding = vtk_xml_encoding::appended_raw)
{
    const auto& x = table.column("x", "vtk xml");
    const auto& y = table.column("y", "vtk xml");
    const std::vector<double> zeros(table.has("z") ? 0 : x.size(), 0.0);
    const auto& z = table.has("z") ? table.column("z") : zeros;
    const std::size_t n = x.size();
    const bool grid = kind == vtk_xml_kind::unstructured_grid;
    const char* type = grid ? "UnstructuredGrid" : "PolyData";

    pugi::xml_document doc;
    auto declaration = doc.append_child(pugi::node_declaration);
    declaration.append_attribute("version") = "1.0";
    auto root = doc.append_child("VTKFile");
    root.append_attribute("type") = type;
    root.append_attribute("version") = "1.0";
    root.append_attribute("byte_order") = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
    root.append_attribute("header_type") = "UInt64";
    auto piece = root.append_child(type).append_child("Piece");
    piece.append_attribute("NumberOfPoints") = static_cast<unsigned long long>(n);
    if (grid) {
        piece.append_attribute("NumberOfCells") = static_cast<unsigned long long>(n);
    } else {
        piece.append_attribute("NumberOfVerts") = static_cast<unsigned long long>(n);
        for (const char* none : {"NumberOfLines", "NumberOfStrips", "NumberOfPolys"}) piece.append_attribute(none) = 0;
    }
    const bool appended = encoding == vtk_xml_encoding::appended_raw || encoding == vtk_xml_encoding::appended_base64;
    std::string appendix; // the AppendedData after its '_'
    // one DataArray: a block (UInt64 byte count, then the values in the machine's order), or text
    auto put = [&](pugi::xml_node parent, const char* name, const char* data_type, int components, const auto& values) {
        auto a = parent.append_child("DataArray");
        a.append_attribute("type") = data_type;
        a.append_attribute("Name") = name;
        if (components != 1) a.append_attribute("NumberOfComponents") = components;
        a.append_attribute("format") = encoding == vtk_xml_encoding::ascii ? "ascii" : appended ? "appended" : "binary";
        if (encoding == vtk_xml_encoding::ascii) {
            std::string text;
            for (const auto v : values) {
                if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>) detail::append_number(text, v);
                else text += std::to_string(v);
                text += ' ';
            }
            if (!text.empty()) text.pop_back();
            a.append_child(pugi::node_pcdata).set_value(text.data(), text.size());
            return;
        }
        const std::uint64_t size = values.size() * sizeof(values[0]);
        std::string block(reinterpret_cast<const char*>(&size), sizeof size);
        block.append(reinterpret_cast<const char*>(values.data()), size);
        if (encoding == vtk_xml_encoding::binary) {
            const std::string text = detail::base64_encode(block);
            a.append_child(pugi::node_pcdata).set_value(text.data(), text.size());
            return;
        }
        a.append_attribute("offset") = static_cast<unsigned long long>(appendix.size());
        appendix += encoding == vtk_xml_encoding::appended_raw ? block : detail::base64_encode(block);
    };
    auto point_data = piece.append_child("PointData");
    for (const auto& name : table.names())
        if (name != "x" && name != "y" && name != "z") put(point_data, name.c_str(), "Float64", 1, table.column(name));
    std::vector<double> xyz(3 * n);
    for (std::size_t i = 0; i < n; ++i) xyz[3 * i] = x[i], xyz[3 * i + 1] = y[i], xyz[3 * i + 2] = z[i];
    put(piece.append_child("Points"), "Points", "Float64", 3, xyz);
    std::vector<std::int64_t> connectivity(n), offsets(n);
    for (std::size_t i = 0; i < n; ++i)
        connectivity[i] = static_cast<std::int64_t>(i), offsets[i] = static_cast<std::int64_t>(i + 1);
    auto cells = piece.append_child(grid ? "Cells" : "Verts");
    put(cells, "connectivity", "Int64", 1, connectivity);
    put(cells, "offsets", "Int64", 1, offsets);
    if (grid) put(cells, "types", "UInt8", 1, std::vector<std::uint8_t>(n, 1)); // VTK_VERTEX
    if (appended) {
        auto data = root.append_child("AppendedData");
        data.append_attribute("encoding") = encoding == vtk_xml_encoding::appended_raw ? "raw" : "base64";
        data.append_child(pugi::node_pcdata).set_value("_");
    }

    struct string_writer : pugi::xml_writer {
        std::string out;
        void write(const void* data, std::size_t size) override { out.append(static_cast<const char*>(data), size); }
    } writer;
    doc.save(writer, "  ", pugi::format_default, pugi::encoding_utf8);
    if (appended) writer.out.insert(writer.out.rfind("_</AppendedData>") + 1, appendix);
    return std::move(writer.out);
}

/// Writes the table as a VTK XML file (format_vtk_xml), through a temporary renamed at the end.
/// \param path      the file (`.vtu` for an UnstructuredGrid, `.vtp` for a PolyData, by convention)
/// \param table     the particles
/// \param kind      UnstructuredGrid or PolyData
/// \param encoding  how the arrays are stored
/// \throws io_error when the file cannot be written or the table has no x or y
inline void write_vtk_xml(const std::string& path, const particle_table& table,
                          vtk_xml_kind kind = vtk_xml_kind::unstructured_grid,
                          vtk_xml_encoding encoding = vtk_xml_encoding::appended_raw)
{
    write_file_atomically(path, format_vtk_xml(table, kind, encoding), "vtk xml");
}

} // namespace sphaml::io
