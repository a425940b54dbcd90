// Lab 05 tests on OSMesa: the vase drawn with the lab's tangents against the same vase drawn
// with its exact tangents (the scene's own_tangents toggle), as colours and bump-mapped; and
// Khronos' NormalTangentMirrorTest with the lab's tangents against its shipped ones.
#include <doctest/doctest.h>

#include <filesystem>

#include "lab05.hpp"
#include "lab_test.hpp"
#include "lengyel_scene.hpp"

namespace {

constexpr int kSize = 256;
constexpr double kTime = lab05::kStartTime;
// Measured with the reference on llvmpipe (Mesa 22.3.6), both renders on the same driver:
// max 2/255 and mean 0.10 (tangent colours), max 1/255 and mean 0.0023 (lit), from the rims
// where Lengyel's tangent is off by up to 0.53 degrees (lab05_test.cpp; the seam, 1.6
// degrees, faces away): 0.5 sin 1.6 deg = 3.5/255 bounds any pixel. A pixel counts as wrong
// past 8/255, over twice that; the mean bound is 5x the larger measured mean; 0.5% of the
// image may be wrong (measured: none). The shipped stubs give means of 16 and 22.
constexpr int kPixelTolerance = 8;
constexpr double kMeanTolerance = 0.5;
constexpr double kFractionTolerance = 0.005;

bumplab::ImageDiff lab_against_exact(std::vector<std::pair<std::string, bool>> toggles) {
    toggles.emplace_back("own_tangents", false);
    const bumplab::Image lab = labtest::render(kSize, kSize, kTime, toggles);
    toggles.back().second = true;
    const bumplab::Image exact = labtest::render(kSize, kSize, kTime, toggles);
    return bumplab::compare_images(lab, exact, kPixelTolerance);
}

}  // namespace

TEST_CASE("L05.T3 the vase's tangents as colours match its exact tangents") {
    const bumplab::ImageDiff d = lab_against_exact({{"show_tangents", true}, {"bump", false}});
    MESSAGE("max " << d.max_abs << "/255, mean " << d.mean_abs << ", " << d.pixels_over
                   << " pixels over " << kPixelTolerance);
    CHECK(d.mean_abs < kMeanTolerance);
    CHECK(d.fraction_over < kFractionTolerance);
}

TEST_CASE("L05.T4 the bump-mapped vase lit with the lab's tangents as with its exact ones") {
    const bumplab::ImageDiff d = lab_against_exact({{"bump", true}});
    MESSAGE("max " << d.max_abs << "/255, mean " << d.mean_abs << ", " << d.pixels_over
                   << " pixels over " << kPixelTolerance);
    CHECK(d.mean_abs < kMeanTolerance);
    CHECK(d.fraction_over < kFractionTolerance);
}

// The Khronos model lit through its own normal map (the scene's file_normal_map) with the lab's
// tangents against the same with the tangents the file ships (MikkTSpace's, w = -1 on the mirrored
// half). Same tolerances as above. Measured with the reference: max 4/255, mean 0.00078, no pixel
// over 8/255; w reversed (the corpus entry 05-handedness-reversed) 3,292 pixels over
// (5.0%, mean 3.2), the UV determinant's sign flipped 3,860 (mean 5.4): the mirrored cells then
// light from below.
TEST_CASE("L05.T4 Khronos NormalTangentMirrorTest with its own normal map: lit as with the shipped tangents") {
    const std::string path = labtest::khronos_model("NormalTangentMirrorTest");
    if (!std::filesystem::exists(path)) {
        // Fails on the stubs first (every task test must); with a lab's code, skipped.
        REQUIRE(lab05::vertex_tangent({0, 0, 1}, {1, 0, 0}, {0, -1, 0}).w == -1.0f);
        MESSAGE("bumplab-skip: " << path << " is absent (the Khronos assets live outside the repository)");
        return;
    }
    const auto render = [&](bool own) {
        return labtest::render(kSize, kSize, kTime, {{"own_tangents", own}, {"file_normal_map", true}}, {},
                               {{"mesh", path}});
    };
    const bumplab::ImageDiff d = bumplab::compare_images(render(false), render(true), kPixelTolerance);
    MESSAGE("max " << d.max_abs << "/255, mean " << d.mean_abs << ", " << d.pixels_over << " pixels over "
                   << kPixelTolerance);
    CHECK(d.mean_abs < kMeanTolerance);
    CHECK(d.fraction_over < kFractionTolerance);
}
