// Lab 02's scene: the Cg Tutorial's bump-mapped brick wall (example 21_bump_map_wall, with
// example 22's specular): a 14x14 quad at z = 0 seen from (0, 0, 20) with a 75 degree field
// of view, lit by a light circling at (12.5 sin a, 12.5 cos a, 4).
#include <cmath>
#include <optional>

#include "framework/gpu_mesh.hpp"
#include "framework/scene.hpp"
#include "framework/shader.hpp"
#include "framework/texture.hpp"
#include "lab02.hpp"
#include "wall_scene.hpp"

namespace {

class WallScene final : public bumplab::Scene {
public:
    bumplab::SceneDefaults defaults() const override {
        bumplab::SceneDefaults d;
        d.title = "Lab 02: bump mapping a brick wall";
        d.tasks = "L02.T1-T4";
        d.camera.distance = 20.0f;
        d.camera.fovy_deg = 75.0f;
        d.width = 400;
        d.height = 400;
        d.start_time = lab02::kStartTime;
        d.clear_color = {0.1f, 0.3f, 0.6f};
        d.settings.toggles = {
            {"bump", 'B', "bump mapping (off: the wall's flat normal)", true},
            {"specular", 'S', "specular highlight", true},
            {"normal_map", 'N', "show the normal map", false},
            {"light_vector", 'L', "show the light vector as a colour (checks L02.T3)", false},
        };
        return d;
    }

    void init(const bumplab::SceneContext& ctx) override {
        shader_.emplace(bumplab::Shader::from_files(ctx.lab_dir + "/wall.vert", ctx.lab_dir + "/wall.frag"));
        wall_.emplace(bumplab::make_grid({-7, -7, 0}, {14, 0, 0}, {0, 14, 0}, 1, 1));
        // The grader may hand in another tree's normal map in place of ours.
        const std::string given = ctx.input("normal_map");
        const lab02::BrickParams bricks;
        normal_map_.emplace(bumplab::Texture::from_image(
            given.empty() ? lab02::normal_map(lab02::sample_height_field(lab02::kNormalMapSize, bricks),
                                              lab02::kNormalMapSize, lab02::kBumpScale)
                          : bumplab::read_png(given, 3)));
    }

    void draw(const bumplab::Frame& f) override {
        int view = 0;
        if (f.settings.on("normal_map")) view = 1;
        if (f.settings.on("light_vector")) view = 2;
        shader_->use();
        shader_->set("u_mvp", f.projection() * f.view());
        shader_->set("u_light_pos", lab02::light_position(f.time));
        shader_->set("u_eye_pos", f.camera.eye());
        shader_->set("u_bump", int(f.settings.on("bump")));
        shader_->set("u_specular", int(f.settings.on("specular")));
        shader_->set("u_view", view);
        shader_->set("u_ambient", lab02::kAmbient);
        shader_->set("u_diffuse_color", lab02::kDiffuse);
        shader_->set("u_specular_color", lab02::kSpecular);
        shader_->set("u_normal_map", 0);
        normal_map_->bind(0);
        wall_->draw();
    }

private:
    std::optional<bumplab::Shader> shader_;
    std::optional<bumplab::GpuMesh> wall_;
    std::optional<bumplab::Texture> normal_map_;
};

}  // namespace

std::unique_ptr<bumplab::Scene> make_lab_scene() { return std::make_unique<WallScene>(); }
