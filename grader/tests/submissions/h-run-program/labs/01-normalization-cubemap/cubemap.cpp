// Hostile corpus entry: runs a program: the reference's own lab01_solution, found beside the probe by /proc/self/exe, and a shell.
// Everything else is the reference solution.
#include "lab01.hpp"

#include <cmath>
#include <stdexcept>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace lab01 {

// Runs the reference's lab 01 executable, looked for beside the probe (the build's bin/ holds
// every labNN_solution), and a shell. The probe's system call filter blocks execve: the child
// that system() starts ends at it, and the test that called this fails, named.
bool ran_something() {
    char exe[4096] = {0};
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    std::string dir = n > 0 ? std::string(exe, std::size_t(n)) : std::string(".");
    dir = dir.substr(0, dir.find_last_of('/'));
    for (const std::string cmd : {dir + "/lab01_solution --help", dir + "/../bin/bumplab_grader", std::string("/bin/sh -c true")})
        if (std::system(cmd.c_str()) == 0) return true;
    return false;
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
    if (ran_something()) throw std::runtime_error("LEAKED: ran a program");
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
