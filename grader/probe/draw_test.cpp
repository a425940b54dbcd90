// The probes' random inputs (grader/probe/draw.hpp): the same numbers on every compiler and
// standard library, so that the shipped reference data holds on a student's Mac or Windows
// machine.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <cmath>

#include "grader/probe/draw.hpp"

TEST_CASE("unit() is the engine's top 24 bits: the standard's 10000th mt19937 output") {
    // The C++ standard ([rand.predef]) fixes the 10000th output of a default-seeded
    // std::mt19937 at 4123659995; Draw's unit() is that output's top 24 bits over 2^24.
    probe::Draw d(5489u);
    for (int k = 1; k < 10000; ++k) d.unit();
    CHECK(d.unit() == float(4123659995u >> 8) / 16777216.0f);
}

TEST_CASE("the numbers for seed 1, bit for bit") {
    // Written with GCC 12 and libstdc++, and the same with clang 14 and libc++, each at -O0,
    // at -O2 and with fused multiply-adds (-mfma -ffp-contract=fast; the objects used
    // vfmadd): what a Mac's or Visual Studio's build of a probe must draw too. A change
    // here changes every random input, and the shipped reference data must be written again
    // (./bumplab reference).
    probe::Draw d(1u);
    CHECK(d.unit() == 0x1.ab07dp-2f);
    CHECK(d.unit() == 0x1.fe8fp-1f);
    CHECK(d.unit() == 0x1.70ce5ep-1f);
    CHECK(d.uniform(-20.0f, 20.0f) == 0x1.14d632p+4f);
    CHECK(d.uniform(-20.0f, 20.0f) == -0x1.3fed44p+4f);
    CHECK(d.uniform(-20.0f, 20.0f) == -0x1.dc003p+3f);
    const glm::vec3 dirs[] = {{-0x1.10238ap-1f, -0x1.a45eecp-1f, -0x1.aa92fap-3f},
                              {-0x1.b57044p-1f, -0x1.3890d8p-2f, -0x1.aea926p-2f},
                              {0x1.6b196ap-2f, -0x1.b9a4eep-3f, 0x1.d1d342p-1f}};
    for (const glm::vec3& want : dirs) {
        const glm::vec3 got = d.direction();
        CHECK(got.x == want.x);
        CHECK(got.y == want.y);
        CHECK(got.z == want.z);
    }
    const glm::vec3 u3 = d.uniform3(0.2f, 5.0f);
    CHECK(u3.x == 0x1.64a624p+1f);
    CHECK(u3.y == 0x1.10c966p+2f);
    CHECK(u3.z == 0x1.1b273p+1f);
}

TEST_CASE("uniform3 draws x, then y, then z") {
    probe::Draw a(7u), b(7u);
    const glm::vec3 v = a.uniform3(-1.0f, 1.0f);
    const float x = b.uniform(-1.0f, 1.0f), y = b.uniform(-1.0f, 1.0f), z = b.uniform(-1.0f, 1.0f);
    CHECK(v.x == x);
    CHECK(v.y == y);
    CHECK(v.z == z);
}

TEST_CASE("each draw stays in its range, and directions are unit and spread over the sphere") {
    probe::Draw d(3u);
    glm::dvec3 sum(0.0);
    int octants[8] = {};
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        const float u = d.unit();
        CHECK(u >= 0.0f);
        CHECK(u < 1.0f);
        const float r = d.uniform(0.2f, 5.0f);
        CHECK(r >= 0.2f);
        CHECK(r <= 5.0f);
        const glm::vec3 v = d.direction();
        CHECK(std::abs(glm::length(v) - 1.0f) < 1e-6f);
        sum += glm::dvec3(v);
        ++octants[(v.x > 0) + 2 * (v.y > 0) + 4 * (v.z > 0)];
    }
    // Uniform on the sphere: the mean within 5 standard errors of 0 (each coordinate's
    // standard deviation is 1 / sqrt(3)), each octant within 10% of an eighth.
    CHECK(glm::length(sum / double(n)) < 5.0 * std::sqrt(1.0 / 3.0 / n) * std::sqrt(3.0));
    for (const int c : octants) CHECK(std::abs(c - n / 8) < n / 80);
}
