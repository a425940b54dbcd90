// A probe's random inputs, drawn alike by every compiler and standard library.
//
// The shipped reference data (grader/reference/) holds the reference solution's outputs for
// inputs that a probe draws from a seed, and the student's self-check draws them again on the
// student's machine. The engine, std::mt19937, is fixed by the standard output for output; the
// distributions (std::uniform_real_distribution, std::normal_distribution) are not: libstdc++,
// libc++ (macOS) and Microsoft's STL each make other numbers of the same engine outputs, and a
// correct lab built with clang on a Mac would fail the tests whose inputs are random.
//
// So a probe draws through Draw, which uses the engine's raw outputs and IEEE 754 arithmetic
// alone, each step exact or rounded once (no transcendental function, whose last bit is each
// C library's own; no product that a fused multiply-add would round otherwise), so any IEEE 754
// compiler draws the same bits. Checked with GCC 12 and libstdc++ and with clang 14 and libc++,
// with and without fused multiply-adds, on x86-64 (grader/probe/draw_test.cpp pins the numbers);
// not with MSVC, nor on arm64, where that test is the check.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

#include <glm/glm.hpp>

namespace probe {

class Draw {
public:
    explicit Draw(std::uint32_t seed) : engine_(seed) {}

    // Uniform in [0, 1): the engine's top 24 bits over 2^24, a float exactly.
    float unit() { return float(engine_() >> 8) * (1.0f / 16777216.0f); }

    // Uniform in [lo, hi] (hi itself once in 2^24 draws at most, by rounding): lo + (hi - lo) u
    // in double, where hi - lo is exact for the ranges the probes use and its product with u's
    // 24 bits is exact, so that only the sum rounds, then the float.
    float uniform(float lo, float hi) { return float(double(lo) + (double(hi) - double(lo)) * double(unit())); }

    // Three of uniform(lo, hi), x first. (Not glm::vec3(uniform(), uniform(), uniform()): the
    // order in which a call's arguments are evaluated is each compiler's own; GCC's is not
    // clang's.)
    glm::vec3 uniform3(float lo, float hi) {
        const float x = uniform(lo, hi), y = uniform(lo, hi);
        return glm::vec3(x, y, uniform(lo, hi));
    }

    // A unit vector uniform on the sphere: a point uniform in the unit ball (by rejection from
    // the cube [-1, 1)^3, none within 10^-3 of the centre), divided by its length. Each
    // coordinate has 25 bits, so its square is exact in double and the sum rounds alike with
    // or without fused multiply-adds; sqrt and / are correctly rounded.
    glm::vec3 direction() {
        for (;;) {
            const double x = 2.0 * unit() - 1.0, y = 2.0 * unit() - 1.0, z = 2.0 * unit() - 1.0;
            const double r2 = x * x + y * y + z * z;
            if (r2 > 1.0 || r2 < 1e-6) continue;
            const double r = std::sqrt(r2);
            return glm::vec3(float(x / r), float(y / r), float(z / r));
        }
    }

private:
    std::mt19937 engine_;
};

}  // namespace probe
