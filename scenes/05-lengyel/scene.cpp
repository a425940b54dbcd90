// Lab 05's scene: a mesh with Lengyel's per-vertex tangents (the student's lab05 code),
// bump-mapped with the brick normal map, or with a glTF file's own normal map, its tangent
// frames drawn on request. The mesh is the scene's own vase, or any .obj/.gltf/.glb given with
// --mesh FILE; `--export FILE.gltf` writes it with the tangents of the tree under test.
#include "framework/scene.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>
#include <optional>

#include "common/common.hpp"
#include "framework/gpu_mesh.hpp"
#include "framework/image.hpp"
#include "framework/meshio.hpp"
#include "framework/shader.hpp"
#include "framework/texture.hpp"
#include "lab05.hpp"
#include "lengyel_scene.hpp"

namespace {

// The model matrix that puts the mesh's bounding box centre at the origin and its farthest
// vertex on the unit sphere, so any file fills the view.
glm::mat4 fit_unit_sphere(const bumplab::Mesh& m) {
    glm::vec3 lo(m.positions[0]), hi(m.positions[0]);
    for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const glm::vec3 centre = 0.5f * (lo + hi);
    float radius = 0.0f;
    for (const glm::vec3& p : m.positions) radius = std::max(radius, glm::length(p - centre));
    const float scale = radius > 0.0f ? 1.0f / radius : 1.0f;
    return glm::translate(glm::scale(glm::mat4(1.0f), glm::vec3(scale)), -centre);
}

// The mesh file to load: one the grader hands in (another tree's mesh, a glTF file), else
// --mesh FILE, else none (the vase).
std::string mesh_file(const bumplab::SceneContext& ctx) {
    const std::string given = ctx.input("mesh");
    return given.empty() ? ctx.settings.text("mesh") : given;
}

// A glTF file's normal map as the lab's textures want it: glTF puts v = 0 on the image's top
// row and the lab reads t = 1 - v, so the top row goes to t = 1, the end of the rows uploaded:
// the rows reversed (what image_from_bottom_up does).
bumplab::Image gltf_normal_map(const std::string& image_path) {
    const bumplab::Image img = bumplab::read_png(image_path, 3);
    return bumplab::image_from_bottom_up(img.width, img.height, img.channels, img.pixels.data());
}

class LengyelScene final : public bumplab::Scene {
  public:
    bumplab::SceneDefaults defaults() const override {
        bumplab::SceneDefaults d;
        d.title = "Lab 05: Lengyel's tangents for an arbitrary mesh";
        d.camera.distance = 3.0f;
        d.camera.pitch = glm::radians(15.0f);
        d.camera.fovy_deg = 45.0f;
        d.width = 512;
        d.height = 512;
        d.start_time = lab05::kStartTime;
        d.clear_color = {0.1f, 0.3f, 0.6f};
        d.settings.toggles = {
            {"bump", 'B', "bump mapping with the brick normal map", true},
            {"frames", 'F', "tangent frames: T red, B green, N blue", false},
            {"show_tangents", 'T', "show the tangents as colours (T * 0.5 + 0.5)", false},
            {"own_tangents", 'O',
             "the mesh's own tangents (the vase's exact ones, a glTF file's TANGENT)", false},
            {"file_normal_map", 'M',
             "a glTF file's own normal map (its material's normalTexture) instead of the bricks", true},
        };
        d.settings.texts = {
            {"mesh", "a mesh file to load (.obj, .gltf, .glb; default: the vase)", ""}};
        return d;
    }

    // The mesh with the tree's tangents, no GL needed: for --export and for init.
    std::optional<bumplab::Mesh> export_mesh(const bumplab::SceneContext& ctx) override {
        bumplab::Mesh m = lab05::scene_mesh(mesh_file(ctx));
        lab05::compute_tangents(m);
        return m;
    }

    void init(const bumplab::SceneContext& ctx) override {
        bumplab::Mesh own = lab05::scene_mesh(mesh_file(ctx));
        bumplab::Mesh lab = own;
        lab05::compute_tangents(lab);
        if (own.tangents.empty()) {
            if (ctx.settings.on("own_tangents"))
                std::cerr << "lab05: the mesh has no tangents of its own; showing the lab's\n";
            own = lab;
        }
        model_ = fit_unit_sphere(lab);
        // Frame lines of 4% of the model's size (before fitting: 0.04 / scale).
        const float length = 0.04f / model_[0][0];
        shader_.emplace(bumplab::Shader::from_files(ctx.scene_dir + "/bump.vert",
                                                    ctx.scene_dir + "/bump.frag"));
        lab_mesh_.emplace(lab);
        own_mesh_.emplace(own);
        lab_frames_.emplace(lab, length);
        own_frames_.emplace(own, length);
        normal_map_.emplace(common::brick_normal_map());
        const std::string file = mesh_file(ctx);
        const std::string image = file.empty() ? "" : bumplab::normal_texture_file(file);
        if (!image.empty()) file_normal_map_.emplace(bumplab::Texture::from_image(gltf_normal_map(image)));
    }

    void draw(const bumplab::Frame& f) override {
        const bool own = f.settings.on("own_tangents");
        const glm::mat4 inverse_model = glm::inverse(model_);
        const glm::mat4 mvp = f.projection() * f.view() * model_;
        shader_->use();
        shader_->set("u_mvp", mvp);
        shader_->set("u_light_pos",
                     glm::vec3(inverse_model * glm::vec4(lab05::light_position(f.time), 1)));
        shader_->set("u_eye_pos", glm::vec3(inverse_model * glm::vec4(f.camera.eye(), 1)));
        shader_->set("u_bump", int(f.settings.on("bump")));
        shader_->set("u_show_tangents", int(f.settings.on("show_tangents")));
        shader_->set("u_ambient", lab05::kAmbient);
        shader_->set("u_diffuse_color", lab05::kDiffuse);
        shader_->set("u_specular_color", lab05::kSpecular);
        shader_->set("u_normal_map", 0);
        (file_normal_map_ && f.settings.on("file_normal_map") ? file_normal_map_ : normal_map_)->bind(0);
        (own ? own_mesh_ : lab_mesh_)->draw();
        if (f.settings.on("frames")) (own ? own_frames_ : lab_frames_)->draw(mvp);
    }

  private:
    glm::mat4 model_{1.0f};
    std::optional<bumplab::Shader> shader_;
    std::optional<bumplab::GpuMesh> lab_mesh_, own_mesh_;
    std::optional<common::FrameLines> lab_frames_, own_frames_;
    std::optional<bumplab::Texture> normal_map_, file_normal_map_;
};

}  // namespace

std::unique_ptr<bumplab::Scene> make_lab_scene() { return std::make_unique<LengyelScene>(); }
