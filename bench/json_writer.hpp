#pragma once
// A flat JSON object writer for the command-line tools (keys in insertion order,
// non-finite numbers written as null, strings escaped).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace sphaml_tools {

class json_object {
public:
    json_object& add(const std::string& key, const std::string& value) { return raw(key, quote(value)); }
    json_object& add(const std::string& key, const char* value) { return raw(key, quote(value)); }
    json_object& add(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
    json_object& add(const std::string& key, double value) { return raw(key, number(value)); }
    json_object& add(const std::string& key, std::int64_t value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, int value) { return raw(key, std::to_string(value)); }
    json_object& add(const std::string& key, const std::vector<double>& values)
    {
        std::string s = "[";
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (i) s += ','; // appended apart: GCC 12's -Wrestrict misfires on "," + std::string&&
            s += number(values[i]);
        }
        return raw(key, s + "]");
    }
    json_object& add(const std::string& key, const std::vector<std::string>& values)
    {
        std::string s = "[";
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (i) s += ',';
            s += quote(values[i]);
        }
        return raw(key, s + "]");
    }
    json_object& add_null(const std::string& key) { return raw(key, "null"); }
    /// A value that is already JSON text (an array of objects, a nested object).
    json_object& add_json(const std::string& key, const std::string& json) { return raw(key, json); }
    std::string str() const { return "{" + body_ + "}"; }

    static std::string number(double v)
    {
        if (!std::isfinite(v)) return "null";
        char buf[32];
        for (int digits = 15; digits <= 17; ++digits) { // the shortest text that reads back exactly
            std::snprintf(buf, sizeof buf, "%.*g", digits, v);
            if (std::strtod(buf, nullptr) == v) break;
        }
        return buf;
    }
    static std::string quote(const std::string& s)
    {
        std::string out = "\"";
        for (char c : s) {
            if (c == '"' || c == '\\') { out += '\\'; out += c; }
            else if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else out += c;
        }
        return out + "\"";
    }

private:
    json_object& raw(const std::string& key, const std::string& value)
    {
        if (!body_.empty()) body_ += ",";
        body_ += quote(key) + ":" + value;
        return *this;
    }
    std::string body_;
};

} // namespace sphaml_tools
