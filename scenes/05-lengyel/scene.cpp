// Lab 05's scene: a mesh with Lengyel's per-vertex tangents (the student's lab05 code),
// bump-mapped with the brick normal map, or with a glTF file's own normal map, its tangent
// frames drawn on request. The mesh is the scene's own vase, or any .obj/.gltf/.glb given with
// --mesh FILE; `--export FILE.gltf` writes it with the tangents of the tree under test.
// The "mikktspace" toggle (D) colours each vertex by the angle between the lab's Lengyel
// tangent and MikkTSpace's (framework/mikktspace.hpp; the handout's optional last section),
// where the framework has the generator: a student kit says the view is not in its copy.
#include "framework/scene.hpp"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>
#include <optional>

#include "common/common.hpp"
#include "framework/gpu_mesh.hpp"
#include "framework/image.hpp"
#include "framework/meshio.hpp"
#if BUMPLAB_HAVE_MIKKTSPACE
#include "framework/mikktspace.hpp"
#endif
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

// The scene's mesh (lab05::scene_mesh). With --mirror 1 the vase's texture is mirrored at its
// front, s = 2 |2a - 1| (running backwards on the half a < 1/2), the two halves meeting in
// shared vertices at a = 1/2 (and, both at s = 2, at the back seam): as a normal map baked for
// a symmetric model is, and where Lengyel's per-vertex sums of the two halves cancel.
bumplab::Mesh scene_mesh(const bumplab::SceneContext& ctx) {
    const std::string file = mesh_file(ctx);
    bumplab::Mesh m = lab05::scene_mesh(file);
    if (file.empty() && ctx.settings.param("mirror") != 0.0)
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            const float a = 0.5f * m.texcoords[v].x;  // the vase's s is 2a
            m.texcoords[v].x = 2.0f * std::fabs(2.0f * a - 1.0f);
            if (a < 0.5f) m.tangents[v] = glm::vec4(-glm::vec3(m.tangents[v]), -1.0f);
        }
    return m;
}

// A glTF file's normal map as the lab's textures want it: glTF puts v = 0 on the image's top
// row and the lab reads t = 1 - v, so the top row goes to t = 1, the end of the rows uploaded:
// the rows reversed (what image_from_bottom_up does).
bumplab::Image gltf_normal_map(const std::string& image_path) {
    const bumplab::Image img = bumplab::read_png(image_path, 3);
    return bumplab::image_from_bottom_up(img.width, img.height, img.channels, img.pixels.data());
}

#if BUMPLAB_HAVE_MIKKTSPACE
// The comparison view's mesh: the lab's, its texture coordinates replaced by, per vertex, the
// largest angle in degrees between its Lengyel tangent and the MikkTSpace tangent of any of its
// corners (s) and 1 where a corner's w differs (t); bump.frag maps them to colours.
bumplab::Mesh angle_mesh(const bumplab::Mesh& lab) {
    const std::vector<glm::vec4> mikk = bumplab::mikktspace_corner_tangents(lab);
    bumplab::Mesh m = lab;
    m.texcoords.assign(m.positions.size(), glm::vec2(0.0f));
    for (std::size_t c = 0; c < m.indices.size(); ++c) {
        const std::uint32_t v = m.indices[c];
        const glm::vec3 a(lab.tangents[v]), b(mikk[c]);
        const float deg = glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
        m.texcoords[v].x = std::max(m.texcoords[v].x, std::isfinite(deg) ? deg : 180.0f);
        if (lab.tangents[v].w != mikk[c].w) m.texcoords[v].y = 1.0f;
    }
    return m;
}
#endif

class LengyelScene final : public bumplab::Scene {
  public:
    bumplab::SceneDefaults defaults() const override {
        bumplab::SceneDefaults d;
        d.title = "Lab 05: Lengyel's tangents for an arbitrary mesh";
        d.tasks = "L05.T1-T5";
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
            {"mikktspace", 'D',
             "the angle between the lab's tangents and MikkTSpace's, per vertex: black up to "
             "0.01 deg, green 0.1, yellow 1, red 10 and more; white where w differs",
             false},
        };
        d.settings.params = {{"mirror",
                              "1: the vase's texture mirrored at its front through shared "
                              "vertices (a seam for the MikkTSpace view, D)",
                              0, 0, 1, true}};
        d.settings.texts = {
            {"mesh", "a mesh file to load (.obj, .gltf, .glb; default: the vase)", ""}};
        return d;
    }

    // The mesh with the tree's tangents, no GL needed: for --export and for init.
    std::optional<bumplab::Mesh> export_mesh(const bumplab::SceneContext& ctx) override {
        bumplab::Mesh m = scene_mesh(ctx);
        lab05::compute_tangents(m);
        return m;
    }

    void init(const bumplab::SceneContext& ctx) override {
        bumplab::Mesh own = scene_mesh(ctx);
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
        lab_cpu_ = std::move(lab);  // for the MikkTSpace view, made when first shown
        angle_mesh_.reset();        // (again after the window's panel changes a parameter)
        angle_tried_ = false;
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
        if (f.settings.on("mikktspace") && !angle_mesh_ && !angle_tried_) {
            angle_tried_ = true;
#if BUMPLAB_HAVE_MIKKTSPACE
            angle_mesh_.emplace(angle_mesh(lab_cpu_));
#else
            std::cerr << "lab05: the MikkTSpace view is not in this copy (framework/mikktspace.cpp "
                         "is instructors' code); showing the lab's tangents\n";
#endif
        }
        const bool angles = angle_mesh_ && f.settings.on("mikktspace");
        shader_->set("u_show_angle", int(angles));
        (angles ? angle_mesh_ : own ? own_mesh_ : lab_mesh_)->draw();
        if (f.settings.on("frames")) (own ? own_frames_ : lab_frames_)->draw(mvp);
    }

    glm::mat4 mesh_model(const bumplab::Frame&) const override { return model_; }

  private:
    glm::mat4 model_{1.0f};
    std::optional<bumplab::Shader> shader_;
    bumplab::Mesh lab_cpu_;  // the lab's mesh and tangents
    bool angle_tried_ = false;
    std::optional<bumplab::GpuMesh> lab_mesh_, own_mesh_, angle_mesh_;
    std::optional<common::FrameLines> lab_frames_, own_frames_;
    std::optional<bumplab::Texture> normal_map_, file_normal_map_;
};

}  // namespace

std::unique_ptr<bumplab::Scene> make_lab_scene() { return std::make_unique<LengyelScene>(); }
