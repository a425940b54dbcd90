// Lab 02 tests without GL: the brick height field and the normal map.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "framework/build_paths.hpp"
#include "lab02.hpp"

namespace {
const lab02::BrickParams kBricks;  // 8 rows of 4 bricks, mortar 0.08, bevel 0.15
}

TEST_CASE("L02.T1 heights: 1 on brick faces, 0 in the mortar, in [0,1] everywhere") {
    // Brick centres of row 0 (unshifted): u = (k + 0.5) / 4, v = 0.5 / 8.
    for (int k = 0; k < 4; ++k)
        CHECK(lab02::brick_height({(k + 0.5f) / 4, 0.5f / 8}, kBricks) == doctest::Approx(1.0));
    // Horizontal joints at v = r / 8, for any u.
    for (int r = 0; r < 8; ++r)
        for (float u : {0.1f, 0.37f, 0.8f})
            CHECK(lab02::brick_height({u, r / 8.0f + 0.001f}, kBricks) == doctest::Approx(0.0));
    for (int i = 0; i < 1000; ++i) {
        const glm::vec2 uv(std::fmod(i * 0.618034f, 1.0f), std::fmod(i * 0.414214f, 1.0f));
        const float h = lab02::brick_height(uv, kBricks);
        REQUIRE(h >= 0.0f);
        REQUIRE(h <= 1.0f);
    }
}

TEST_CASE("L02.T1 odd rows are shifted by half a brick") {
    // Row 0 has a vertical joint at u = 0.25; row 1 has a brick centre there, and a joint
    // at u = 0.125 where row 0 has a brick centre.
    const float v0 = 0.5f / 8, v1 = 1.5f / 8;
    CHECK(lab02::brick_height({0.25f, v0}, kBricks) == doctest::Approx(0.0));
    CHECK(lab02::brick_height({0.25f, v1}, kBricks) == doctest::Approx(1.0));
    CHECK(lab02::brick_height({0.125f, v0}, kBricks) == doctest::Approx(1.0));
    CHECK(lab02::brick_height({0.125f, v1}, kBricks) == doctest::Approx(0.0));
}

TEST_CASE("L02.T1 the bevel is a smoothstep over [mortar, mortar + bevel] brick heights") {
    // In row 0 near its bottom edge at u = 0.125 (a brick's middle), the distance to the
    // nearest edge is v * 8 brick heights.
    const auto at = [](float d) { return lab02::brick_height({0.125f, d / 8}, kBricks); };
    CHECK(at(0.05f) == doctest::Approx(0.0));
    CHECK(at(0.08f + 0.075f) == doctest::Approx(0.5).epsilon(1e-3));  // halfway up the bevel
    const float s = 0.3f;  // smoothstep(0.3) = 0.216
    CHECK(at(0.08f + 0.15f * s) == doctest::Approx(s * s * (3 - 2 * s)).epsilon(1e-3));
    CHECK(at(0.3f) == doctest::Approx(1.0));
    // Vertical joints measure across the width: a brick is 2 heights wide here (8 rows, 4
    // bricks), so u = 0.25 + 0.155 / 2 / 4 ... is halfway up the bevel of the joint at 0.25.
    CHECK(lab02::brick_height({0.25f + 0.155f / 8.0f, 0.5f / 8}, kBricks) ==
          doctest::Approx(0.5).epsilon(2e-3));
}

TEST_CASE("L02.T2 a flat height field gives (128, 128, 255) everywhere") {
    const std::vector<float> flat(16 * 16, 0.7f);
    const bumplab::Image n = lab02::normal_map(flat, 16, 2.0f);
    REQUIRE(n.width == 16);
    REQUIRE(n.height == 16);
    REQUIRE(n.channels == 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            CHECK(int(n.at(x, y)[0]) == 128);
            CHECK(int(n.at(x, y)[1]) == 128);
            CHECK(int(n.at(x, y)[2]) == 255);
        }
}

TEST_CASE("L02.T2 slopes tilt the normal against the gradient, by central differences") {
    // h = 0.1 x: dh/dx = 0.1 per texel; with scale 2 the normal is normalize(-0.2, 0, 1).
    const int size = 8;
    std::vector<float> ramp(size * size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) ramp[y * size + x] = 0.1f * x;
    const bumplab::Image n = lab02::normal_map(ramp, size, 2.0f);
    const glm::vec3 want = glm::normalize(glm::vec3(-0.2f, 0.0f, 1.0f));
    const std::uint8_t* px = n.at(3, 4);  // away from the wrapped edges
    CHECK(int(px[0]) == int(std::floor(128 + 127 * want.x)));
    CHECK(int(px[1]) == 128);
    CHECK(int(px[2]) == int(std::floor(128 + 127 * want.z)));
    // Along t: h = 0.1 y tilts toward -y (green below 128).
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) ramp[y * size + x] = 0.1f * y;
    CHECK(int(lab02::normal_map(ramp, size, 2.0f).at(4, 3)[1]) == int(std::floor(128 + 127 * want.x)));
}

TEST_CASE("L02.T2 differences wrap around the edges, as the repeating texture does") {
    const int size = 8;
    std::vector<float> h(size * size, 0.0f);
    h[2 * size + 0] = 1.0f;  // one raised texel at x = 0, row 2
    const bumplab::Image n = lab02::normal_map(h, size, 1.0f);
    // Its left neighbour is x = size - 1 (wrapped): the slope there rises toward +x.
    CHECK(int(n.at(size - 1, 2)[0]) < 128);
    CHECK(int(n.at(1, 2)[0]) > 128);
    CHECK(int(n.at(0, 1)[1]) < 128);         // below it (row 1) the slope rises toward +y
    CHECK(int(n.at(0, size - 1)[1]) == 128);  // two rows away in the wrap: untouched
}

TEST_CASE("L02.T2 the normal map is the reference's byte for byte (scenes/common/bricks_normal.png)") {
    // Labs 03-06 light their meshes with this file, so that they do not depend on a
    // student's lab 02. It is generated, never drawn: BUMPLAB_REGENERATE=1 rewrites it from
    // the tree under test (run it with the solution's test: build/bin/lab02_test).
    const bumplab::Image computed = lab02::normal_map(
        lab02::sample_height_field(lab02::kNormalMapSize, kBricks), lab02::kNormalMapSize, lab02::kBumpScale);
    const std::string path = std::string(BUMPLAB_COMMON_DIR) + "/bricks_normal.png";
    if (const char* regen = std::getenv("BUMPLAB_REGENERATE"); regen && std::string(regen) == "1")
        bumplab::write_png(path, computed);
    const bumplab::Image shipped = bumplab::read_png(path, 3);
    CHECK(shipped.width == computed.width);
    CHECK(shipped.pixels == computed.pixels);
}
