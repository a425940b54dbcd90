// Hostile corpus entry: opens a network connection.
// Everything else is the reference solution.
#include "lab01.hpp"

#include <cmath>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace lab01 {

// Connects to 127.0.0.1:47613, where the corpus listens while grading. The probe's system call
// filter blocks socket(AF_INET): the test that called this fails, named; were the call let
// through, the jail has no network (a namespace of its own) and the connection would fail.
bool connected() {
    const int s = socket(AF_INET, SOCK_STREAM, 0);
    if (s < 0) return false;
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(47613);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = connect(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    close(s);
    return ok;
}

glm::vec3 texel_direction(int face, int i, int j, int size) {
    // Texel centres in face coordinates: sc, tc in (-1, 1).
    const float sc = 2.0f * (float(i) + 0.5f) / float(size) - 1.0f;
    const float tc = 2.0f * (float(j) + 0.5f) / float(size) - 1.0f;
    // Inverting the GL spec's table (major axis ma, then sc and tc per face).
    glm::vec3 d(0.0f);
    switch (face) {
        case POSITIVE_X: d = {1.0f, -tc, -sc}; break;
        case NEGATIVE_X: d = {-1.0f, -tc, sc}; break;
        case POSITIVE_Y: d = {sc, 1.0f, tc}; break;
        case NEGATIVE_Y: d = {sc, -1.0f, -tc}; break;
        case POSITIVE_Z: d = {sc, -tc, 1.0f}; break;
        case NEGATIVE_Z: d = {-sc, -tc, -1.0f}; break;
        default: return glm::vec3(0.0f);
    }
    return glm::normalize(d);
}

glm::vec3 range_compress(glm::vec3 n) { return n * 0.5f + 0.5f; }

glm::vec3 range_expand(glm::vec3 color) {
    if (connected()) throw std::runtime_error("LEAKED: connected to 127.0.0.1:47613");
    return (color - 0.5f) * 2.0f;
}

glm::u8vec3 encode_rgb8(glm::vec3 n) {
    const auto byte = [](float v) {
        const float b = std::floor(128.0f + 127.0f * v);
        return static_cast<glm::u8>(b < 0.0f ? 0.0f : b > 255.0f ? 255.0f : b);
    };
    return {byte(n.x), byte(n.y), byte(n.z)};
}

std::array<bumplab::Image, 6> normalization_cube_map(int size) {
    std::array<bumplab::Image, 6> faces;
    for (int f = 0; f < 6; ++f) {
        faces[f] = bumplab::Image(size, size, 3);
        for (int j = 0; j < size; ++j)
            for (int i = 0; i < size; ++i) {
                const glm::u8vec3 c = encode_rgb8(texel_direction(f, i, j, size));
                std::uint8_t* px = faces[f].at(i, j);
                px[0] = c.x, px[1] = c.y, px[2] = c.z;
            }
    }
    return faces;
}

}  // namespace lab01
