// Lab 01 tests on OSMesa: the student's cube map sampled by GL, and the lit surface.
#include <doctest/doctest.h>

#include <cmath>

#include "framework/context.hpp"
#include "framework/framebuffer.hpp"
#include "framework/gpu_mesh.hpp"
#include "framework/shader.hpp"
#include "framework/texture.hpp"
#include "lab01.hpp"
#include "lab_test.hpp"

TEST_CASE("L01.T3 GL samples the uploaded map as normalize(d) in every direction") {
    auto gl = bumplab::create_offscreen_context();
    bumplab::Texture cube = bumplab::Texture::cube_map(lab01::normalization_cube_map(32));
    // Each pixel of a 128x64 target looks up one direction of a longitude-latitude grid.
    const char* vs = R"(#version 330 core
        in vec3 a_position;
        void main() { gl_Position = vec4(a_position, 1.0); })";
    const char* fs = R"(#version 330 core
        uniform samplerCube u_cube;
        out vec4 frag_color;
        vec3 dir(vec2 p) {
            float lon = p.x / 128.0 * 6.2831853, lat = (p.y / 64.0 - 0.5) * 3.1415926;
            return vec3(cos(lat) * cos(lon), sin(lat), cos(lat) * sin(lon));
        }
        void main() { frag_color = vec4(textureLod(u_cube, dir(gl_FragCoord.xy), 0.0).rgb, 1.0); })";
    bumplab::Shader shader = bumplab::Shader::from_sources(vs, "test.vert", fs, "test.frag");
    bumplab::GpuMesh quad(bumplab::make_grid({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 1, 1));
    bumplab::Framebuffer fb(128, 64);
    fb.bind();
    shader.use();
    shader.set("u_cube", 0);
    cube.bind(0);
    quad.draw();
    const bumplab::Image img = bumplab::read_pixels(128, 64);
    double worst = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 128; ++x) {
            // read_pixels returns rows top-down: row y is gl_FragCoord.y = 63 - y + 0.5.
            const float lon = (x + 0.5f) / 128 * 6.2831853f, lat = ((63 - y + 0.5f) / 64 - 0.5f) * 3.1415926f;
            const glm::vec3 d(std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon));
            const std::uint8_t* px = img.at(x, y);
            const glm::vec3 got = (glm::vec3(px[0], px[1], px[2]) / 255.0f - 0.5f) * 2.0f;
            worst = std::max(worst, double(glm::length(got - glm::normalize(d))));
        }
    // Linear filtering between texel centres 1/16 apart on the face, plus the 8-bit steps
    // (1/127), give the reference 0.0182 at worst (llvmpipe, Mesa 22.3); 0.05 leaves room for
    // another GPU's filtering precision. A face in the wrong place or flipped errs by > 0.5.
    MESSAGE("largest error " << worst);
    CHECK(worst < 0.05);
}

TEST_CASE("L01.T4 lighting with the cube map matches normalize() within the map's precision") {
    const bumplab::Image by_cube = labtest::render(128, 128, 1.0, {{"cube", true}});
    const bumplab::Image by_math = labtest::render(128, 128, 1.0, {{"cube", false}});
    const bumplab::ImageDiff d = bumplab::compare_images(by_cube, by_math, 0);
    MESSAGE("max difference " << d.max_abs << ", mean " << d.mean_abs);
    // The normalize() path is the lab's given code, so it is right; the cube map path may
    // differ by the map's filtering error: the reference gives max 4/255, mean 0.20/255
    // (llvmpipe, Mesa 22.3); 10 and 2.0 leave room for other rasterizers' filtering.
    CHECK(d.max_abs <= 10);
    CHECK(d.mean_abs < 2.0);
    // And just as bright on average (a stub's dark surface is far below).
    CHECK(labtest::mean_channel(by_cube, 0) > 0.98 * labtest::mean_channel(by_math, 0));
}
