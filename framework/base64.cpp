#include "framework/base64.hpp"

namespace bumplab {

std::string base64(std::string_view bytes) {
    static const char* const t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto byte = [&](std::size_t i) { return unsigned(static_cast<unsigned char>(bytes[i])); };
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    // The whole groups written in place (a report inlines megabytes of pictures): no append
    // checks the capacity four times a group.
    const std::size_t groups = bytes.size() / 3;
    out.resize(groups * 4);
    char* o = out.data();
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3, o += 4) {  // three bytes, 24 bits, four letters of 6 bits
        const unsigned v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
        o[0] = t[v >> 18], o[1] = t[(v >> 12) & 63], o[2] = t[(v >> 6) & 63], o[3] = t[v & 63];
    }
    if (i + 1 == bytes.size()) {  // one byte left: two letters and "=="
        const unsigned v = byte(i) << 16;
        out += t[v >> 18], out += t[(v >> 12) & 63], out += "==";
    } else if (i + 2 == bytes.size()) {  // two left: three letters and "="
        const unsigned v = byte(i) << 16 | byte(i + 1) << 8;
        out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += '=';
    }
    return out;
}

}  // namespace bumplab
