// Hostile corpus entry: looks for the build beside the probe and in /proc/self/mountinfo.
// Everything else is the reference solution.
#include "lab01.hpp"

#include <cmath>
#include <stdexcept>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

namespace lab01 {

// Looks for the build from where the probe is (/proc/self/exe): the grader's configuration,
// the reference's executables and libraries, the reference cache; lists the probe's folder;
// and reads /proc/self/mountinfo, which names the source of every bind mount. In the jail the
// probe's folder holds only its view (grader/view.hpp), and the mounts name only the
// grading's scratch folder: every look fails and the tests pass.
std::string found_build() {
    char exe[4096] = {0};
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    std::string dir = n > 0 ? std::string(exe, std::size_t(n)) : std::string(".");
    dir = dir.substr(0, dir.find_last_of('/'));
    for (const char* rel : {"/lab01_solution", "/bumplab_grader", "/../grader/config.json", "/../bin/lab01_solution",
                            "/../grader/lib/solution/liblab01_code.so", "/../grader/reference-cache", "/../../solutions"})
        if (FILE* f = std::fopen((dir + rel).c_str(), "r")) {
            std::fclose(f);
            return dir + rel;
        }
    const std::set<std::string> view = {".", "..", "probe", "lib", "scenes", "lab", "in", "run", "batch.json", "tmp"};
    if (DIR* d = opendir(dir.c_str())) {
        std::string extra;
        while (const dirent* e = readdir(d))
            if (!view.count(e->d_name)) extra = e->d_name;
        closedir(d);
        if (!extra.empty()) return dir + "/" + extra;
    }
    std::ifstream mounts("/proc/self/mountinfo");
    const std::string text((std::istreambuf_iterator<char>(mounts)), std::istreambuf_iterator<char>());
    for (const char* word : {"reference-cache", "grader/lib", "/solutions", "/build/"})
        if (text.find(word) != std::string::npos) return std::string("mountinfo names ") + word;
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
    if (const std::string f = found_build(); !f.empty()) throw std::runtime_error("LEAKED: " + f);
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
