// Lab 01's probe: what the grader asks of the lab's code (see grader/probe/probe.hpp).
#include <cmath>

#include "framework/error.hpp"
#include "grader/probe/probe.hpp"
#include "lab01.hpp"

void lab_probe(const probe::Case& c, probe::Writer& out) {
    if (c.kind == "directions") {  // L01.T1: every texel centre of every face, per size
        std::vector<glm::vec3> dirs;
        std::vector<float> faces;  // each direction's face, for per-face diagnostics
        for (int size : c.params.at("sizes").get<std::vector<int>>())
            for (int f = 0; f < 6; ++f)
                for (int j = 0; j < size; ++j)
                    for (int i = 0; i < size; ++i) {
                        dirs.push_back(lab01::texel_direction(f, i, j, size));
                        faces.push_back(float(f));
                    }
        out.vec3s("directions", dirs);
        out.floats("faces", faces, 1);
    } else if (c.kind == "compression") {  // L01.T2: compress, expand, bytes
        std::vector<glm::vec3> units, colors;
        const int n = c.params.value("count", 500);
        for (int k = 0; k < n; ++k) {  // a spiral of unit vectors over the sphere
            const float z = 1.0f - 2.0f * (k + 0.5f) / n, r = std::sqrt(1.0f - z * z);
            const float phi = 2.39996323f * k;
            units.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
            colors.emplace_back(std::fmod(k * 0.618034f, 1.0f), std::fmod(k * 0.414214f, 1.0f),
                                std::fmod(k * 0.732051f, 1.0f));
        }
        units.push_back(glm::normalize(glm::vec3(3.0f, 1.5f, 0.9f)));  // the slide's example
        if (c.params.value("agreeing", false)) {
            // Only the vectors whose every component gets the same byte from floor(128 + 127 n),
            // round(255 (n + 1) / 2) and floor(255 (n + 1) / 2), each at least 1e-3 from a
            // byte's edge (in double, from the vector alone): where the conventions the grader
            // accepts agree, a byte one off is a mistake, not a convention.
            const auto agrees = [](double v) {
                const double a = 128.0 + 127.0 * v, r = 127.5 * (v + 1.0) + 0.5, f = 127.5 * (v + 1.0);
                const auto clear = [](double x) { return x - std::floor(x) > 1e-3 && std::ceil(x) - x > 1e-3; };
                return clear(a) && clear(r) && clear(f) && std::floor(a) == std::floor(r) &&
                       std::floor(a) == std::floor(f);
            };
            std::vector<glm::vec3> kept;
            for (glm::vec3 u : units)
                if (agrees(u.x) && agrees(u.y) && agrees(u.z)) kept.push_back(u);
            units = kept;
            // And components past [-1, 1], where every convention clamps to the same 0 or 255
            // (1.0118: floor(128 + 127 n) is 256, one past the last byte).
            units.emplace_back(1.5f, -1.5f, 1.0118f);
            units.emplace_back(-1.0118f, 2.0f, -3.0f);
            units.emplace_back(1.2f, 1.0118f, -1.2f);
        }
        std::vector<glm::vec3> compressed, expanded, bytes;
        for (glm::vec3 u : units) {
            compressed.push_back(lab01::range_compress(u));
            bytes.push_back(glm::vec3(lab01::encode_rgb8(u)));
        }
        for (glm::vec3 col : colors) expanded.push_back(lab01::range_expand(col));
        out.vec3s("compressed", compressed);
        out.vec3s("expanded", expanded);
        out.vec3s("bytes", bytes);
    } else if (c.kind == "cubemap") {  // L01.T3: the faces, stacked
        std::array<bumplab::Image, 6> faces = lab01::normalization_cube_map(c.params.at("size"));
        if (c.params.value("negate_z", false))  // every texel's z stored negated (byte 255 - b):
            for (bumplab::Image& face : faces)  // a lookup then says the light is behind the surface
                for (std::size_t k = 2; face.channels >= 3 && k < face.pixels.size(); k += std::size_t(face.channels))
                    face.pixels[k] = std::uint8_t(255 - face.pixels[k]);
        out.image("cubemap", bumplab::stack_cube_faces(faces));
    } else if (c.kind == "render") {  // L01.T4 and the whole lab
        probe::render_case(c, out);
    } else {
        throw bumplab::Error("lab 01 probe: unknown case kind '" + c.kind + "'");
    }
}
