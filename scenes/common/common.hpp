// What several lab scenes share: the brick normal map and drawing tangent frames.
//
//   bumplab::Texture bricks = common::brick_normal_map();      // 128x128, trilinear, repeat
//   common::FrameLines frames(mesh, 0.15f);                     // T red, B green, N blue
//   frames.draw(projection * view * model);
#pragma once
#include <cstdlib>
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
// them ($BUMPLAB_SCENES/common: grader/view.hpp).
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
