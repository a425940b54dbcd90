// Lab 02's probe: what the grader asks of the lab's code (see grader/probe/probe.hpp).
#include <cmath>
#include <string>

#include "framework/error.hpp"
#include "grader/probe/draw.hpp"
#include "grader/probe/probe.hpp"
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
            probe::Draw draw(c.params.value("seed", 1u));
            heights.resize(std::size_t(size) * size);
            for (float& h : heights) h = draw.unit();
        }
        const float scale = c.params.value("scale", lab02::kBumpScale);
        const bumplab::Image img = lab02::normal_map(heights, size, scale);
        if (img.width != size || img.height != size || img.channels != 3)
            throw bumplab::Error("normal_map returned a " + std::to_string(img.width) + "x" +
                                 std::to_string(img.height) + " image of " + std::to_string(img.channels) +
                                 " channels: lab02.hpp asks for size x size RGB bytes (3 channels)");
        out.image("normal_map", img);
    } else if (c.kind == "render") {
        probe::render_case(c, out);
    } else {
        throw bumplab::Error("lab 02 probe: unknown case kind '" + c.kind + "'");
    }
}
