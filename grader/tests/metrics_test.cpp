// The image metric's shortcut for the same picture (grader/metrics.cpp, compare_image): what it
// skips computing must be exactly what computing it gives, or a report would change.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <random>

#include "grader/metrics.hpp"

namespace {

bumplab::Image noise(int w, int h, unsigned seed) {
    bumplab::Image img(w, h, 3);
    std::mt19937 rng(seed);
    for (auto& p : img.pixels) p = std::uint8_t(rng() & 0xff);
    return img;
}

grader::Output png(const bumplab::Image& img) {
    grader::Output o;
    o.type = "png";
    o.image = img;
    o.count = std::size_t(img.width) * img.height;
    o.components = 3;
    return o;
}

}  // namespace

TEST_CASE("the SSIM of a picture with itself is exactly 1, which the shortcut gives without computing it") {
    for (const auto& [w, h, seed] : {std::tuple{512, 512, 1u}, {97, 61, 2u}, {8, 8, 3u}, {640, 480, 4u}}) {
        const bumplab::Image a = noise(w, h, seed);
        CHECK(grader::mean_ssim(a, a) == 1.0);
        bumplab::Image flat(w, h, 3);  // a constant picture: every window's variance 0
        CHECK(grader::mean_ssim(flat, flat) == 1.0);
    }
}

TEST_CASE("comparing a picture with itself gives what computing every metric gives") {
    const bumplab::Image a = noise(200, 150, 7);
    for (const int radius : {0, 1}) {
        nlohmann::json spec = {{"metric", "image"}, {"pixel_tolerance", 8}, {"max_fraction", 0.005}};
        if (radius) spec["neighbourhood"] = radius;
        const grader::Comparison c = grader::compare(spec, png(a), png(a), nullptr, {});
        CHECK(c.identical);
        CHECK(c.passed);
        CHECK(c.fraction == 1.0);
        CHECK(c.ssim == grader::mean_ssim(a, a));
        CHECK(c.diff.pixels == grader::heat_map(a, a).pixels);
        REQUIRE(c.metrics.size() == 1);
        CHECK(c.metrics[0].find("largest difference 0/255; mean SSIM 1") != std::string::npos);
    }
}

TEST_CASE("one pixel off is not the same picture, and is measured in full") {
    const bumplab::Image a = noise(64, 64, 9);
    bumplab::Image b = a;
    b.at(10, 20)[1] = std::uint8_t(b.at(10, 20)[1] ^ 0x80);
    const nlohmann::json spec = {{"metric", "image"}, {"pixel_tolerance", 8}, {"max_fraction", 0.0}};
    const grader::Comparison c = grader::compare(spec, png(b), png(a), nullptr, {});
    CHECK_FALSE(c.identical);
    CHECK_FALSE(c.passed);
    CHECK(c.ssim < 1.0);
    CHECK(c.ssim == grader::mean_ssim(b, a));
    CHECK(c.diff.pixels == grader::heat_map(b, a).pixels);
    CHECK(c.diff.at(10, 20)[0] > 0);
}
