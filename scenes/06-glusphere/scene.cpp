// Lab 06's scene: gluSphere's mesh, bump-mapped with the brick normal map (lab 02's diffuse and
// specular lighting, in tangent space). F shows the tangent frames, L swaps the analytic
// tangents for Lengyel's (lab 05), W the wireframe, P turns the north pole and the seam to the
// camera. --radius, --slices and --stacks are gluSphere's arguments, GLU's bad ones included.
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "common/common.hpp"
#include "framework/error.hpp"
#include "framework/gl.hpp"
#include "framework/meshio.hpp"
#include "framework/scene.hpp"
#include "lab06.hpp"
#include "sphere_scene.hpp"

namespace {

lab06::SphereArgs args_of(const bumplab::Settings& s) {
    return lab06::sphere_args(s.param("radius"), int(s.param("slices")), int(s.param("stacks")));
}

// "gluSphere(1, 1, 16)": the call as the user gave it.
std::string call_text(const bumplab::Settings& s) {
    std::ostringstream out;
    out << "gluSphere(" << s.param("radius") << ", " << s.param("slices") << ", " << s.param("stacks") << ")";
    return out.str();
}

class SphereScene final : public bumplab::Scene {
public:
    bumplab::SceneDefaults defaults() const override {
        bumplab::SceneDefaults d;
        d.title = "Lab 06: gluSphere with tangent frames";
        d.tasks = "L06.T1-T5";
        d.camera.distance = 4.5f;
        d.camera.fovy_deg = 45.0f;
        d.width = 512;
        d.height = 512;
        d.start_time = lab06::kStartTime;
        d.clear_color = {0.1f, 0.3f, 0.6f};
        d.settings.toggles = {
            {"bump", 'B', "bump mapping (off: the smooth normal)", true},
            {"specular", 'S', "specular highlight", true},
            {"frames", 'F', "show the tangent frames (T red, B green, N blue)", false},
            {"lengyel", 'L', "Lengyel's tangents from lab 05 (off: the analytic ones)", false},
            {"wireframe", 'W', "draw the triangles' edges", false},
            {"poles", 'P', "turn the north pole and the seam to the camera", false},
            {"normals", 'N', "show the normals as colours (checks L06.T2)", false},
            {"tangents", 'T', "show the tangents as colours (checks L06.T4)", false},
        };
        // Wide ranges on purpose: gluSphere's own answer to bad arguments is part of the lab.
        d.settings.params = {
            {"radius", "gluSphere's radius (< 0: GLU_INVALID_VALUE)", 1.0, -10.0, 10.0},
            {"slices", "gluSphere's slices (< 2: GLU_INVALID_VALUE; above 239: 239)", 32, 0, 1000, true},
            {"stacks", "gluSphere's stacks (< 1: GLU_INVALID_VALUE; above 239: 239)", 16, 0, 1000, true},
        };
        return d;
    }

    void init(const bumplab::SceneContext& ctx) override {
        const lab06::SphereArgs args = args_of(ctx.settings);
        if (args.error != 0) std::cerr << call_text(ctx.settings) << ": GLU_INVALID_VALUE, nothing to draw\n";
        // The grader may hand in another tree's sphere (a glTF file) in place of ours.
        const std::string given = ctx.input("mesh");
        const bumplab::Mesh analytic = given.empty() ? lab06::glu_sphere(args.radius, args.slices, args.stacks)
                                                     : bumplab::read_mesh(given);
        const bumplab::Mesh lengyel = lab06::with_lengyel_tangents(analytic);
        shader_.emplace(bumplab::Shader::from_files(ctx.scene_dir + "/sphere.vert", ctx.scene_dir + "/sphere.frag"));
        normal_map_.emplace(common::brick_normal_map());
        const float length = 0.2f * float(std::max(args.radius, 0.0));
        for (int k = 0; k < 2; ++k) {
            const bumplab::Mesh& m = k == 0 ? analytic : lengyel;
            sphere_[k].emplace(m);
            frames_[k].emplace(m, length);
        }
    }

    void draw(const bumplab::Frame& f) override {
        const glm::mat4 model = lab06::model_matrix(f.settings.on("poles"));
        const glm::mat4 to_object = glm::inverse(model);
        const int k = f.settings.on("lengyel") ? 1 : 0;
        int view = 0;
        if (f.settings.on("normals")) view = 1;
        if (f.settings.on("tangents")) view = 2;
        const glm::mat4 mvp = f.projection() * f.view() * model;
        shader_->use();
        shader_->set("u_mvp", mvp);
        shader_->set("u_light_pos", glm::vec3(to_object * glm::vec4(lab06::light_position(f.time), 1.0f)));
        shader_->set("u_eye_pos", glm::vec3(to_object * glm::vec4(f.camera.eye(), 1.0f)));
        shader_->set("u_tiles", lab06::kBrickTiles);
        shader_->set("u_bump", int(f.settings.on("bump")));
        shader_->set("u_specular", int(f.settings.on("specular")));
        shader_->set("u_ambient", lab06::kAmbient);
        shader_->set("u_diffuse_color", lab06::kDiffuse);
        shader_->set("u_specular_color", lab06::kSpecular);
        shader_->set("u_normal_map", 0);
        normal_map_->bind(0);
        // Back faces culled: a triangle wound clockwise seen from outside leaves a hole.
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        const bool wire = f.settings.on("wireframe");
        if (wire) {
            glEnable(GL_POLYGON_OFFSET_FILL);  // the edges drawn next stay in front
            glPolygonOffset(1.0f, 1.0f);
        }
        shader_->set("u_view", view);
        sphere_[k]->draw();
        glDisable(GL_POLYGON_OFFSET_FILL);
        if (wire) {
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
            shader_->set("u_view", 3);
            sphere_[k]->draw();
            glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        }
        glDisable(GL_CULL_FACE);
        if (f.settings.on("frames")) frames_[k]->draw(mvp);
    }

    // The mesh with the analytic tangents for the current --radius, --slices, --stacks.
    std::optional<bumplab::Mesh> export_mesh(const bumplab::SceneContext& ctx) override {
        const lab06::SphereArgs args = args_of(ctx.settings);
        if (args.error != 0)
            throw bumplab::Error(call_text(ctx.settings) + ": GLU_INVALID_VALUE, no mesh to export",
                                 "slices must be at least 2, stacks at least 1, the radius not negative");
        return lab06::glu_sphere(args.radius, args.slices, args.stacks);
    }

    glm::mat4 mesh_model(const bumplab::Frame& f) const override {
        return lab06::model_matrix(f.settings.on("poles"));
    }

private:
    std::optional<bumplab::Shader> shader_;
    std::optional<bumplab::Texture> normal_map_;
    std::optional<bumplab::GpuMesh> sphere_[2];  // analytic tangents, Lengyel's
    std::optional<common::FrameLines> frames_[2];
};

}  // namespace

std::unique_ptr<bumplab::Scene> make_lab_scene() { return std::make_unique<SphereScene>(); }
