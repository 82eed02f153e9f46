#pragma once
/// \file
/// Whole files written through a temporary renamed at the end, and read whole: a failed or
/// killed write never leaves a half-written file behind.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include "../core/error.hpp"

namespace sphaml::io {

/// Writes `bytes` to path + ".tmp" and renames it to `path`.
/// \param path   the file
/// \param bytes  its contents
/// \param what   the writer's name, for the message
/// \throws io_error when the file cannot be written or renamed
inline void write_file_atomically(const std::string& path, const std::string& bytes, const std::string& what)
{
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary);
        if (!f) throw io_error(what + ": cannot write " + tmp);
        f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        f.flush();
        if (!f) {
            f.close();
            std::error_code ignored;
            std::filesystem::remove(tmp, ignored);
            throw io_error(what + ": cannot write " + tmp + " (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw io_error(what + ": cannot rename " + tmp + " to " + path + ": " + ec.message());
}

/// The whole file's bytes.
/// \param path  the file
/// \param what  the reader's name, for the message
/// \throws io_error when the file cannot be opened or read
inline std::string read_file(const std::string& path, const std::string& what)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) throw io_error(what + ": cannot open " + path);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (f.bad()) throw io_error(what + ": cannot read " + path);
    return bytes;
}

} // namespace sphaml::io
