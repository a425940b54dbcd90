// Lab 02's probe: what the grader asks of the lab's code (see grader/probe.hpp).
#include <cmath>
#include <random>
#include <string>

#include "framework/error.hpp"
#include "grader/probe.hpp"
#include "lab02.hpp"

static lab02::BrickParams brick_params(const nlohmann::json& p) {
    lab02::BrickParams b;
    b.rows = p.value("rows", b.rows);
    b.bricks_per_row = p.value("bricks_per_row", b.bricks_per_row);
    b.mortar = p.value("mortar", b.mortar);
    b.bevel = p.value("bevel", b.bevel);
    return b;
}

void lab_probe(const probe::Case& c, probe::Writer& out) {
    if (c.kind == "heights") {  // L02.T1: the height field at a grid of points
        const int n = c.params.value("grid", 96);
        std::vector<float> h;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                h.push_back(lab02::brick_height({(x + 0.25f) / n, (y + 0.25f) / n}, brick_params(c.params)));
        out.floats("heights", h, 1);
    } else if (c.kind == "normal_map") {  // L02.T2: from the bricks, or from noise
        const int size = c.params.value("size", lab02::kNormalMapSize);
        std::vector<float> heights;
        if (c.params.value("source", "bricks") == "bricks") {
            heights = lab02::sample_height_field(size, brick_params(c.params));
        } else {
            std::mt19937 rng(c.params.value("seed", 1u));
            std::uniform_real_distribution<float> u(0.0f, 1.0f);
            heights.resize(std::size_t(size) * size);
            for (float& h : heights) h = u(rng);
            if (c.params.value("source", "bricks") == "half_noise")  // the right half flat
                for (int y = 0; y < size; ++y)
                    for (int x = size / 2; x < size; ++x) heights[std::size_t(y) * size + x] = 0.5f;
        }
        const float scale = c.params.value("scale", lab02::kBumpScale);
        const bumplab::Image img = lab02::normal_map(heights, size, scale);
        if (img.width != size || img.height != size || img.channels != 3)
            throw bumplab::Error("normal_map returned a " + std::to_string(img.width) + "x" +
                                 std::to_string(img.height) + " image of " + std::to_string(img.channels) +
                                 " channels: lab02.hpp asks for size x size RGB bytes (3 channels)");
        if (!c.params.value("agreeing", false)) {
            out.image("normal_map", img);
        } else {
            // Only the bytes on which floor(128 + 127 n), round(255 (n + 1) / 2) and
            // floor(255 (n + 1) / 2) agree, each at least 1e-3 from a byte's edge, n from the
            // heights in double (the handout's formula): where the conventions the grader
            // accepts agree, a byte one off is a mistake, not a convention.
            const auto agrees = [](double v) {
                const double a = 128.0 + 127.0 * v, r = 127.5 * (v + 1.0) + 0.5, f = 127.5 * (v + 1.0);
                const auto clear = [](double x) { return x - std::floor(x) > 1e-3 && std::ceil(x) - x > 1e-3; };
                return (v == 1.0 || (clear(a) && clear(r) && clear(f))) && std::floor(a) == std::floor(r) &&
                       std::floor(a) == std::floor(f);
            };
            const auto h = [&](int x, int y) {
                return double(heights[std::size_t((y + size) % size) * size + (x + size) % size]);
            };
            std::vector<float> bytes;
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) {
                    const double dx = (h(x + 1, y) - h(x - 1, y)) * 0.5, dy = (h(x, y + 1) - h(x, y - 1)) * 0.5;
                    const glm::dvec3 n = glm::normalize(glm::dvec3(-scale * dx, -scale * dy, 1.0));
                    for (int k = 0; k < 3; ++k)
                        if (agrees(n[k])) bytes.push_back(float(img.at(x, y)[k]));
                }
            out.floats("bytes", bytes, 1);
        }
    } else if (c.kind == "render") {
        probe::render_case(c, out);
    } else {
        throw bumplab::Error("lab 02 probe: unknown case kind '" + c.kind + "'");
    }
}
