#include <doctest/doctest.h>

#include "framework/error.hpp"
#include "framework/options.hpp"

TEST_CASE("parse_size accepts WxH and rejects the rest") {
    CHECK(bumplab::parse_size("800x600") == std::pair<int, int>(800, 600));
    for (const char* bad : {"800", "x600", "800x", "0x10", "10x-1", "8x8x8", "99999x1", "axb"})
        CHECK_THROWS_AS(bumplab::parse_size(bad), bumplab::Error);
}

TEST_CASE("run options: --out implies offscreen, --set and parameters are collected") {
    const auto o = bumplab::parse_run_options(
        {"--out", "a.png", "--size", "64x32", "--set", "bump=off", "--slices", "16", "--time", "2.5"});
    CHECK(o.mode == bumplab::RunOptions::Mode::offscreen);
    CHECK(o.width == 64);
    CHECK(o.sets.at(0) == std::pair<std::string, std::string>("bump", "off"));
    CHECK(o.params.at(0) == std::pair<std::string, std::string>("slices", "16"));
    CHECK(*o.time == doctest::Approx(2.5));
    CHECK_THROWS_AS(bumplab::parse_run_options({"--backend", "vulkan"}), bumplab::Error);
    CHECK_THROWS_AS(bumplab::parse_run_options({"--out"}), bumplab::Error);
    CHECK_THROWS_AS(bumplab::parse_run_options({"stray"}), bumplab::Error);
    CHECK_THROWS_AS(bumplab::parse_run_options({"--time", "soon"}), bumplab::Error);
}

TEST_CASE("--camera takes yaw and pitch in degrees and a distance, and rejects the rest") {
    const auto o = bumplab::parse_run_options({"--camera", "-20,30.5,13.77"});
    REQUIRE(o.camera);
    CHECK((*o.camera)[0] == -20.0);
    CHECK((*o.camera)[1] == 30.5);
    CHECK((*o.camera)[2] == 13.77);
    for (const char* bad : {"20,30", "20,30,10,1", "20,,10", "a,b,c", "20,95,10", "20,-90,10", "20,30,0",
                            "20,30,-1", "20,30,inf", ""})
        CHECK_THROWS_AS(bumplab::parse_run_options({"--camera", bad}), bumplab::Error);
}

TEST_CASE("overrides change declared settings and reject unknown or out-of-range ones") {
    bumplab::Settings s{{{"bump", 'B', "bump mapping", true}},
                        {{"slices", "slices", 8, 2, 239, true}}};
    bumplab::apply_overrides(s, bumplab::parse_run_options({"--set", "bump=off", "--slices", "16"}));
    CHECK_FALSE(s.on("bump"));
    CHECK(s.param("slices") == 16);
    CHECK_THROWS_AS(bumplab::apply_overrides(s, bumplab::parse_run_options({"--set", "fog=on"})),
                    bumplab::Error);
    CHECK_THROWS_AS(bumplab::apply_overrides(s, bumplab::parse_run_options({"--set", "bump=maybe"})),
                    bumplab::Error);
    CHECK_THROWS_AS(bumplab::apply_overrides(s, bumplab::parse_run_options({"--slices", "1"})),
                    bumplab::Error);
    CHECK_THROWS_AS(bumplab::apply_overrides(s, bumplab::parse_run_options({"--slices", "2.5"})),
                    bumplab::Error);
    CHECK_THROWS_AS(bumplab::apply_overrides(s, bumplab::parse_run_options({"--stacks", "4"})),
                    bumplab::Error);
    CHECK_THROWS_AS(s.on("fog"), bumplab::Error);
}

TEST_CASE("usage text lists every toggle with its key and every parameter") {
    bumplab::Settings s{{{"bump", 'B', "bump mapping", true}},
                        {{"slices", "number of slices", 8, 2, 239, true}}};
    const std::string u = bumplab::usage_text("lab06", "Lab 06", s);
    CHECK(u.find("B           bump mapping (--set bump=on|off, default on)") != std::string::npos);
    CHECK(u.find("--slices V") != std::string::npos);
    CHECK(u.find("Esc") != std::string::npos);
}

TEST_CASE("text parameters take any value with --NAME VALUE and show in the usage") {
    bumplab::Settings s{{}, {{"slices", "number of slices", 8, 2, 239, true}},
                        {{"mesh", "a mesh file (.obj, .gltf, .glb)", ""}}};
    CHECK(s.text("mesh").empty());
    bumplab::apply_overrides(s, bumplab::parse_run_options({"--mesh", "a b/model.obj", "--slices", "9"}));
    CHECK(s.text("mesh") == "a b/model.obj");
    CHECK(s.param("slices") == 9);
    CHECK_THROWS_AS(s.text("texture"), bumplab::Error);
    CHECK(bumplab::usage_text("lab05", "Lab 05", s).find("--mesh S") != std::string::npos);
}

TEST_CASE("--method picks the export's tangents: lengyel or mikktspace, nothing else") {
    CHECK(bumplab::parse_run_options({"--export", "a.gltf"}).tangent_method.empty());
    const bumplab::RunOptions o = bumplab::parse_run_options({"--export", "a.gltf", "--method", "mikktspace"});
    CHECK(o.mode == bumplab::RunOptions::Mode::export_mesh);
    CHECK(o.tangent_method == "mikktspace");
    CHECK(bumplab::parse_run_options({"--method", "lengyel"}).tangent_method == "lengyel");
    CHECK(o.params.empty());  // not taken for a scene parameter
    CHECK_THROWS_AS(bumplab::parse_run_options({"--method", "mikk"}), bumplab::Error);
    CHECK_THROWS_AS(bumplab::parse_run_options({"--method"}), bumplab::Error);
}
