// libFuzzer target for the VTK XML reader (.vtu, .vtp): the bytes are the file. Every input must
// parse or raise sphaml::io_error; anything else (a crash, a sanitizer report, another exception,
// an allocation beyond -rss_limit_mb) is a finding. What parses is written back in every kind and
// encoding and must read back to the same values (NaN as NaN: ASCII keeps no payload), so the
// writer is fuzzed through the reader too.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include <sphaml/io/vtk_xml.hpp>

namespace {
bool same(const std::vector<double>& a, const std::vector<double>& b)
{
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!(std::isnan(a[i]) && std::isnan(b[i])) && std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
    return true;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace sphaml::io;
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    particle_table table;
    try {
        table = parse_vtk_xml(bytes, "fuzz.vtu");
    } catch (const sphaml::io_error&) {
        return 0;
    }
    for (const auto kind : {vtk_xml_kind::unstructured_grid, vtk_xml_kind::poly_data})
        for (const auto encoding : {vtk_xml_encoding::ascii, vtk_xml_encoding::binary, vtk_xml_encoding::appended_raw,
                                    vtk_xml_encoding::appended_base64}) {
            const auto back = parse_vtk_xml(format_vtk_xml(table, kind, encoding), "round trip");
            if (back.names() != table.names()) std::abort();
            for (const auto& name : table.names())
                if (!same(table.column(name), back.column(name))) std::abort();
        }
    return 0;
}
