#include <doctest/doctest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "framework/camera.hpp"
#include "framework/pick.hpp"

namespace {

// A 4 x 4 grid of quads over [-2, 2]^2 in z = 0, seen from z = 10 through a 256 x 256 window.
struct View {
    bumplab::OrbitCamera camera;
    glm::mat4 model{1.0f};
    int w = 256, h = 256;
    View() { camera.distance = 10.0f; }
    glm::mat4 mvp() const { return camera.projection(float(w) / float(h)) * camera.view() * model; }
};

}  // namespace

TEST_CASE("pixel_to_ndc and project_to_pixel are each other's inverse, y down in pixels") {
    CHECK(bumplab::pixel_to_ndc({0, 0}, 100, 50).x == doctest::Approx(-0.99f));
    CHECK(bumplab::pixel_to_ndc({0, 0}, 100, 50).y == doctest::Approx(0.98f));  // the top row is +y
    CHECK(bumplab::pixel_to_ndc({99, 49}, 100, 50).y == doctest::Approx(-0.98f));
    const View v;
    const auto px = bumplab::project_to_pixel(v.mvp(), {1.0f, -1.5f, 0.0f}, v.w, v.h);
    REQUIRE(px);
    CHECK(px->x > 128.0f);  // right of the centre
    CHECK(px->y > 128.0f);  // below it
    const glm::vec2 ndc = bumplab::pixel_to_ndc(*px, v.w, v.h);
    const glm::vec4 clip = v.mvp() * glm::vec4(1.0f, -1.5f, 0.0f, 1.0f);
    CHECK(ndc.x == doctest::Approx(clip.x / clip.w).epsilon(1e-4));
    CHECK(ndc.y == doctest::Approx(clip.y / clip.w).epsilon(1e-4));
    // Behind the eye: no pixel.
    CHECK_FALSE(bumplab::project_to_pixel(v.mvp(), {0.0f, 0.0f, 20.0f}, v.w, v.h));
}

TEST_CASE("pick_vertex: a click near a vertex picks it, with the model transform") {
    const bumplab::Mesh grid = bumplab::make_grid({-2, -2, 0}, {4, 0, 0}, {0, 4, 0}, 4, 4);
    View v;
    for (const glm::mat4& model : {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), {0.7f, -0.4f, 0.0f}) *
                                                        glm::rotate(glm::mat4(1.0f), 0.5f, {0, 0, 1})}) {
        v.model = model;
        for (std::uint32_t k : {6u, 12u, 18u}) {  // interior vertices of the 5 x 5
            // Two pixels off the vertex's own pixel: still nearest to it.
            const auto px = bumplab::project_to_pixel(v.mvp(), grid.positions[k], v.w, v.h);
            REQUIRE(px);
            const auto pick = bumplab::pick_vertex(grid, v.mvp(), bumplab::pixel_to_ndc(*px + glm::vec2(2, -2), v.w, v.h));
            REQUIRE(pick);
            CHECK(pick->vertex == k);
            CHECK(pick->hit.z == doctest::Approx(0.0f).epsilon(1e-4));
        }
    }
    // Beside the grid: nothing.
    CHECK_FALSE(bumplab::pick_vertex(grid, v.mvp(), {0.95f, 0.95f}));
    CHECK_FALSE(bumplab::pick_vertex(bumplab::Mesh{}, v.mvp(), {0.0f, 0.0f}));
}

TEST_CASE("pick_vertex: the nearest of two overlapping triangles, from either side") {
    // Two quads facing +z, at z = 0 and z = 1 (vertices 4..7, nearer the eye at z = 10).
    bumplab::Mesh m = bumplab::make_grid({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 1, 1);
    const bumplab::Mesh front = bumplab::make_grid({-1, -1, 1}, {2, 0, 0}, {0, 2, 0}, 1, 1);
    for (std::uint32_t i : front.indices) m.indices.push_back(i + 4);
    m.positions.insert(m.positions.end(), front.positions.begin(), front.positions.end());
    View v;
    auto pick = bumplab::pick_vertex(m, v.mvp(), {0.05f, 0.05f});
    REQUIRE(pick);
    CHECK(pick->vertex >= 4);
    CHECK(pick->hit.z == doctest::Approx(1.0f));
    // From behind (the eye at z = -10): the back faces count, and z = 0 is now the nearer.
    v.camera.yaw = glm::radians(180.0f);
    pick = bumplab::pick_vertex(m, v.mvp(), {0.05f, 0.05f});
    REQUIRE(pick);
    CHECK(pick->vertex < 4);
}

TEST_CASE("vertex_frame: glTF's bitangent, and what a mesh lacks") {
    bumplab::Mesh m = bumplab::make_grid({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1, {2, 3});
    m.tangents[3].w = -1.0f;
    const bumplab::VertexFrame f = bumplab::vertex_frame(m, 3);
    CHECK(f.position == glm::vec3(1, 1, 0));
    CHECK(f.texcoord == glm::vec2(2, 3));
    CHECK(f.bitangent == glm::vec3(0, -1, 0));  // cross(N, T) * w with w = -1
    m.tangents.clear();
    m.texcoords.clear();
    const bumplab::VertexFrame bare = bumplab::vertex_frame(m, 3);
    CHECK(bare.has_normal);
    CHECK_FALSE(bare.has_tangent);
    CHECK_FALSE(bare.has_texcoord);
    CHECK(bare.bitangent == glm::vec3(0.0f));
}

TEST_CASE("angle_degrees: exact at small angles, NaN without a direction") {
    CHECK(bumplab::angle_degrees({1, 0, 0}, {0, 2, 0}) == doctest::Approx(90.0f));
    CHECK(bumplab::angle_degrees({1, 0, 0}, {-1, 0, 0}) == doctest::Approx(180.0f));
    const float small = bumplab::angle_degrees({1, 0, 0}, {1, 1e-4f, 0});
    CHECK(small == doctest::Approx(glm::degrees(1e-4f)).epsilon(1e-3));
    CHECK(std::isnan(bumplab::angle_degrees({0, 0, 0}, {1, 0, 0})));
}
