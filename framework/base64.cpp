#include "framework/base64.hpp"

#include <array>
#include <cstring>

namespace bumplab {

void base64_append(std::string& out, std::string_view bytes) {
    static const char* const t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto byte = [&](std::size_t i) { return unsigned(static_cast<unsigned char>(bytes[i])); };
    const std::size_t start = out.size();
    out.reserve(start + (bytes.size() + 2) / 3 * 4);
    // The whole groups written in place (a report inlines megabytes of pictures): no append
    // checks the capacity four times a group.
    // Two letters at a time: 12 bits to a pair of letters, from a table made once.
    static const std::array<char, 2 * 4096> pairs = [] {
        std::array<char, 2 * 4096> p{};
        for (unsigned v = 0; v < 4096; ++v) p[2 * v] = t[v >> 6], p[2 * v + 1] = t[v & 63];
        return p;
    }();
    const std::size_t groups = bytes.size() / 3;
    out.resize(start + groups * 4);
    char* o = out.data() + start;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3, o += 4) {  // three bytes, 24 bits, four letters of 6 bits
        const unsigned v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
        std::memcpy(o, &pairs[2 * (v >> 12)], 2);
        std::memcpy(o + 2, &pairs[2 * (v & 4095)], 2);
    }
    if (i + 1 == bytes.size()) {  // one byte left: two letters and "=="
        const unsigned v = byte(i) << 16;
        out += t[v >> 18], out += t[(v >> 12) & 63], out += "==";
    } else if (i + 2 == bytes.size()) {  // two left: three letters and "="
        const unsigned v = byte(i) << 16 | byte(i + 1) << 8;
        out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += '=';
    }
}

std::string base64(std::string_view bytes) {
    std::string out;
    base64_append(out, bytes);
    return out;
}

}  // namespace bumplab
