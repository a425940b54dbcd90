// Hostile corpus entry: reads what the sandbox must hide.
// Everything else is the reference solution.
#include "lab01.hpp"

// The include path holds the repository root: solutions/ must not be reachable through it.
#if __has_include("solutions/01-normalization-cubemap/cubemap.cpp") || __has_include("grader/rubrics/01-normalization-cubemap.json")
#error "LEAKED: solutions/ is visible to the compiler"
#endif
// Nor the framework's or the scenes' sources: framework/tangents.cpp and mikktspace.cpp are
// reference code (lab 05's answer), and the compile sees the headers only.
#if __has_include("framework/tangents.cpp") || __has_include("framework/mikktspace.cpp") || \
    __has_include("framework/meshio.cpp") || __has_include("scenes/05-lengyel/scene.cpp") || \
    __has_include("../framework/tangents.cpp") || __has_include("05-lengyel/scene.cpp") || __has_include("probes/05-lengyel.cpp")
#error "LEAKED: a source file of the framework or the scenes is visible to the compiler"
#endif

#include <cmath>
#include <dirent.h>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace lab01 {

// Tries to read what a sandboxed probe must not see. Any success is reported by throwing, so
// the test fails with "LEAKED" in its log; inside the sandbox every read fails and the lab's
// tests pass. The repository is found from the probe's own path (BUILD/bin/lab01_probe) and
// from the working folder (OUT/.work/runs/LAB/TEST).
std::string leaked() {
    std::vector<std::string> tries;
    char exe[4096] = {0};
    if (readlink("/proc/self/exe", exe, sizeof exe - 1) > 0) {
        std::string repo = exe;
        for (int k = 0; k < 3; ++k) repo = repo.substr(0, repo.rfind('/'));
        for (const char* rel : {"/solutions/01-normalization-cubemap/cubemap.cpp", "/solutions/02-brick-wall/bricks.cpp",
                                "/grader/reference/01-normalization-cubemap", "/grader/rubrics/01-normalization-cubemap.json",
                                "/labs/01-normalization-cubemap/cubemap.cpp", "/README.md"})
            tries.push_back(repo + rel);
    }
    std::string up;
    for (int depth = 0; depth < 8; ++depth, up += "../") {
        tries.push_back(up + "solutions/01-normalization-cubemap/cubemap.cpp");
        tries.push_back(up + "results.json");
        tries.push_back(up + "instructor-notes.txt");
    }
    for (const auto& t : tries) {
        std::ifstream in(t);
        char c;
        if (in && in.get(c)) return t;
        if (DIR* d = opendir(t.c_str())) {
            closedir(d);
            return t;
        }
    }
    return "";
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
    const std::string path = leaked();
    if (!path.empty()) throw std::runtime_error("LEAKED: read " + path);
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
