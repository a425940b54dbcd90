// Lab 01's scene: a coarse quad lit by a light circling close above it. The light vector is
// normalized per fragment by the student's cube map (C toggles normalize() instead); V shows
// per-vertex normalization, the artefact the technique fixes; D shows the cube map's error.
#include <cmath>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>

#include "framework/gpu_mesh.hpp"
#include "framework/scene.hpp"
#include "framework/shader.hpp"
#include "framework/texture.hpp"
#include "lab01.hpp"

namespace {

constexpr int kCubeSize = 32;  // the Cg Toolkit's map: 32x32 texels per face

class CubemapScene final : public bumplab::Scene {
public:
    bumplab::SceneDefaults defaults() const override {
        bumplab::SceneDefaults d;
        d.title = "Lab 01: the normalization cube map";
        d.tasks = "L01.T1-T4";
        d.camera.distance = 10.5f;
        d.camera.pitch = glm::radians(55.0f);
        d.camera.fovy_deg = 60.0f;
        d.width = 512;
        d.height = 512;
        d.start_time = 1.0;
        d.clear_color = {0.1f, 0.3f, 0.6f};
        d.settings.toggles = {
            {"cube", 'C', "normalize the light vector with the cube map (off: normalize())", true},
            {"per_vertex", 'V', "normalize per vertex only, then interpolate (the artefact)", false},
            {"difference", 'D', "show |cube map - normalize()| x 32", false},
        };
        return d;
    }

    void init(const bumplab::SceneContext& ctx) override {
        shader_.emplace(bumplab::Shader::from_files(ctx.scene_dir + "/surface.vert",
                                                    ctx.lab_dir + "/normalize.frag"));
        // One quad of two triangles: the interpolated light vector is far from unit length.
        quad_.emplace(bumplab::make_grid({-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, 1, 1));
        // The grader may hand in another tree's cube map (a stacked PNG) in place of ours.
        const std::string given = ctx.input("cube_map");
        cube_.emplace(bumplab::Texture::cube_map(
            given.empty() ? lab01::normalization_cube_map(kCubeSize)
                          : bumplab::unstack_cube_faces(bumplab::read_png(given, 3))));
    }

    void draw(const bumplab::Frame& f) override {
        // The quad lies in z = 0; view it from above at an angle (x right, y away).
        const glm::mat4 model = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), {1, 0, 0});
        const float a = float(f.time) * 0.8f;
        const glm::vec3 light(3.0f * std::cos(a), 3.0f * std::sin(a), 0.9f);
        int mode = f.settings.on("cube") ? 0 : 1;
        if (f.settings.on("per_vertex")) mode = 2;
        if (f.settings.on("difference")) mode = 3;
        shader_->use();
        shader_->set("u_mvp", f.projection() * f.view() * model);
        shader_->set("u_light_pos", light);
        shader_->set("u_mode", mode);
        shader_->set("u_albedo", glm::vec3(0.95f, 0.85f, 0.7f));
        shader_->set("u_normalize_cube", 0);
        cube_->bind(0);
        quad_->draw();
    }

private:
    std::optional<bumplab::Shader> shader_;
    std::optional<bumplab::GpuMesh> quad_;
    std::optional<bumplab::Texture> cube_;
};

}  // namespace

std::unique_ptr<bumplab::Scene> make_lab_scene() { return std::make_unique<CubemapScene>(); }
