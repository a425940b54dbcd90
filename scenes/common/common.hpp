// What several lab scenes share: the brick normal map (and a noise one the grader uses) and
// drawing tangent frames.
//
//   bumplab::Texture bricks = common::brick_normal_map();      // 128x128, trilinear, repeat
//   common::FrameLines frames(mesh, 0.15f);                     // T red, B green, N blue
//   frames.draw(projection * view * model);
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <optional>
#include <string>

#include "framework/build_paths.hpp"
#include "framework/gpu_mesh.hpp"
#include "framework/image.hpp"
#include "framework/mesh.hpp"
#include "framework/shader.hpp"
#include "framework/texture.hpp"

namespace common {

// scenes/common, where the shared files live; in the grader's sandbox, where the grader put
// them ($BUMPLAB_SCENES/common: grader/isolation/isolation.hpp, View).
inline std::string dir() {
    const char* scenes = std::getenv("BUMPLAB_SCENES");
    return scenes && *scenes ? std::string(scenes) + "/common" : std::string(BUMPLAB_COMMON_DIR);
}

// The brick normal map of lab 02's reference, shipped as scenes/common/bricks_normal.png
// (a lab 02 test checks that it is exactly what the reference computes), so that later labs
// do not depend on a student's lab 02.
inline bumplab::Image brick_normal_map_image() { return bumplab::read_png(dir() + "/bricks_normal.png", 3); }
inline bumplab::Texture brick_normal_map() {
    return bumplab::Texture::from_image(brick_normal_map_image());
}

// A flat normal map, a controlled input for the grader's renders: every texel (128, 128, 255),
// the normal (0, 0, 1) once expanded (to within 0.4 degrees), so that a bump-mapped render
// with it is the render with bump mapping off.
inline bumplab::Image flat_normal_map_image(int size) {
    bumplab::Image img(size, size, 3);
    for (std::size_t i = 0; i < img.pixels.size(); i += 3) img.pixels[i] = 128, img.pixels[i + 1] = 128, img.pixels[i + 2] = 255;
    return img;
}

// A normal map of random normals, a controlled input for the grader's renders: size x size
// texels, each normal tilted from +z by up to max_tilt_deg (uniform in cos), at a random
// azimuth, stored as the nearest byte to 127.5 + 127 n. Seen at a grazing angle, such normals
// face the light but away from the eye (N . L > 0, N . H < 0) where smooth ones never do. The
// numbers come from mt19937's raw outputs (the standard fixes them), not a distribution (whose
// results the standard leaves to each library), so every platform makes the same map.
inline bumplab::Image noise_normal_map_image(unsigned seed, int size, float max_tilt_deg) {
    std::mt19937 rng(seed);
    const auto unit = [&] { return float(rng()) / 4294967296.0f; };  // [0, 1)
    const float min_cos = std::cos(glm::radians(max_tilt_deg));
    bumplab::Image img(size, size, 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float z = 1.0f - unit() * (1.0f - min_cos);
            const float phi = unit() * 6.28318531f;
            const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
            const glm::vec3 n(r * std::cos(phi), r * std::sin(phi), z);
            for (int k = 0; k < 3; ++k)
                img.pixels[(std::size_t(y) * size + x) * 3 + k] = std::uint8_t(std::lround(127.5f + 127.0f * n[k]));
        }
    return img;
}

// A mesh's tangent frames as short coloured lines.
class FrameLines {
public:
    FrameLines(const bumplab::Mesh& mesh, float length)
        : shader_(bumplab::Shader::from_files(dir() + "/lines.vert", dir() + "/lines.frag")),
          lines_(bumplab::tangent_frame_lines(mesh, length)) {}
    void draw(const glm::mat4& mvp) {
        shader_.use();
        shader_.set("u_mvp", mvp);
        lines_.draw();
    }

private:
    bumplab::Shader shader_;
    bumplab::GpuLines lines_;
};

}  // namespace common
