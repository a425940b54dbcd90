// Lab 03's scene: a room after the Cg Tutorial's example 23_bump_map_floor. A floor (normal
// +y) and a back wall (normal +z), optionally the left and right walls, share lab 02's brick
// normal map; each plane is drawn with its own object-to-tangent rotation (L03.T1, L03.T2),
// which the student's vertex shader applies to the light and eye vectors (L03.T3).
#include <fstream>
#include <optional>
#include <vector>

#include "common/common.hpp"
#include "framework/error.hpp"
#include "framework/gpu_mesh.hpp"
#include "framework/scene.hpp"
#include "framework/shader.hpp"
#include "framework/texture.hpp"
#include "lab03.hpp"

namespace {

constexpr int kCells = 4;  // grid cells per plane: only the tangent frames (F) show them

// A plane of the room as a mesh: 14 x 14, s along T, t along B = N x T, tangent (T, +1).
bumplab::Mesh plane_mesh(const lab03::Plane& p) {
    const glm::vec3 b = glm::cross(p.normal, p.tangent);
    const float h = lab03::kHalfSize;
    return bumplab::make_grid(p.center - h * p.tangent - h * b, 2 * h * p.tangent, 2 * h * b,
                              kCells, kCells);
}

// The planes shown with these settings: the floor and the back wall, and the side walls.
std::vector<lab03::Plane> shown_planes(const bumplab::Settings& s) {
    std::vector<lab03::Plane> planes(lab03::kPlanes.begin(), lab03::kPlanes.begin() + 2);
    if (s.on("side_walls")) planes.insert(planes.end(), lab03::kPlanes.begin() + 2, lab03::kPlanes.end());
    return planes;
}

// The four planes' rotations handed in by the grader (its input "rotations": 4 x 9 float32,
// each matrix in GLM's column order), so that one tree's shaders can be judged with another
// tree's rotations.
std::vector<glm::mat3> read_rotations(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<float> v(lab03::kPlanes.size() * 9);
    in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
    if (!in || in.peek() != std::char_traits<char>::eof())
        throw bumplab::Error(path + ": expected " + std::to_string(v.size()) + " float32 values (4 rotations)");
    std::vector<glm::mat3> out(lab03::kPlanes.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int col = 0; col < 3; ++col)
            for (int row = 0; row < 3; ++row) out[i][col][row] = v[i * 9 + col * 3 + row];
    return out;
}

// A small yellow cross where the light is.
bumplab::Lines light_marker(glm::vec3 at) {
    bumplab::Lines l;
    for (glm::vec3 axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)}) {
        l.positions.push_back(at - 0.3f * axis);
        l.positions.push_back(at + 0.3f * axis);
        l.colors.insert(l.colors.end(), 2, glm::vec3(1.0f, 0.95f, 0.3f));
    }
    return l;
}

class TwoPlanesScene final : public bumplab::Scene {
public:
    bumplab::SceneDefaults defaults() const override {
        bumplab::SceneDefaults d;
        d.title = "Lab 03: tangent space on a floor and walls";
        d.tasks = "L03.T1-T4";
        d.camera.target = {0.0f, 4.5f, -1.0f};
        d.camera.distance = 21.0f;
        d.camera.pitch = glm::radians(22.0f);
        d.camera.fovy_deg = 60.0f;
        d.width = 512;
        d.height = 512;
        d.start_time = lab03::kStartTime;
        d.clear_color = {0.1f, 0.3f, 0.6f};
        d.settings.toggles = {
            {"bump", 'B', "bump mapping (off: the planes' flat normals)", true},
            {"specular", 'S', "specular highlight", true},
            {"side_walls", 'W', "the left and right walls of the Cg example", true},
            {"frames", 'F', "tangent frames: T red, B green, N blue", false},
            {"light_vector", 'L', "show the tangent-space light vector as a colour (checks L03.T3)", false},
            {"transposed", 'X', "use the transposed rotation: the column-major mistake", false},
        };
        return d;
    }

    void init(const bumplab::SceneContext& ctx) override {
        shader_.emplace(bumplab::Shader::from_files(ctx.lab_dir + "/planes.vert", ctx.lab_dir + "/planes.frag"));
        lines_shader_.emplace(bumplab::Shader::from_files(common::dir() + "/lines.vert",
                                                          common::dir() + "/lines.frag"));
        meshes_.clear();  // init runs again when the window's panel changes a parameter
        frames_.clear();
        for (const lab03::Plane& p : lab03::kPlanes) {
            const bumplab::Mesh m = plane_mesh(p);
            meshes_.emplace_back(m);
            frames_.emplace_back(m, 1.2f);
        }
        // The grader may hand in a normal map (a PNG) in place of the bricks': a flat one, whose
        // bump-mapped picture is the flat planes' (its expansion and N alone are seen).
        const std::string map = ctx.input("normal_map");
        normal_map_.emplace(map.empty() ? common::brick_normal_map()
                                        : bumplab::Texture::from_image(bumplab::read_png(map, 3)));
        // The student's frame and rotation (L03.T1, L03.T2), one per plane, made here and not
        // in draw(): the lab's code runs in init() only, so that every frame of one init
        // shows the same (the grader renders several views after one init).
        rotations_.clear();
        for (const lab03::Plane& p : lab03::kPlanes)
            rotations_.push_back(lab03::object_to_tangent(p.tangent, lab03::bitangent(p.normal, p.tangent), p.normal));
        if (const std::string given = ctx.input("rotations"); !given.empty()) given_rotations_ = read_rotations(given);
    }

    void draw(const bumplab::Frame& f) override {
        const glm::mat4 mvp = f.projection() * f.view();
        const glm::vec3 light = lab03::light_position(f.time);
        shader_->use();
        shader_->set("u_mvp", mvp);
        shader_->set("u_light_pos", light);
        shader_->set("u_eye_pos", f.camera.eye());
        shader_->set("u_bump", int(f.settings.on("bump")));
        shader_->set("u_specular", int(f.settings.on("specular")));
        shader_->set("u_view", f.settings.on("light_vector") ? 2 : 0);
        shader_->set("u_ambient", lab03::kAmbient);
        shader_->set("u_diffuse_color", lab03::kDiffuse);
        shader_->set("u_specular_color", lab03::kSpecular);
        shader_->set("u_normal_map", 0);
        normal_map_->bind(0);
        const int shown = f.settings.on("side_walls") ? 4 : 2;
        for (int i = 0; i < shown; ++i) {
            glm::mat3 rotation = rotations_[i];
            if (f.settings.on("transposed")) rotation = glm::transpose(rotation);
            shader_->use();
            shader_->set("u_object_to_tangent", rotation);
            if (!given_rotations_.empty())  // the grader's, from another tree, in place of these
                shader_->set("u_object_to_tangent", f.settings.on("transposed") ? glm::transpose(given_rotations_[i])
                                                                                : given_rotations_[i]);
            meshes_[i].draw();
        }
        if (f.settings.on("frames"))
            for (int i = 0; i < shown; ++i) frames_[i].draw(mvp);
        bumplab::GpuLines marker(light_marker(light));
        lines_shader_->use();
        lines_shader_->set("u_mvp", mvp);
        marker.draw();
    }

    // The room's planes as one mesh, as the settings show them.
    std::optional<bumplab::Mesh> export_mesh(const bumplab::SceneContext& ctx) override {
        bumplab::Mesh room;
        for (const lab03::Plane& p : shown_planes(ctx.settings)) {
            const bumplab::Mesh m = plane_mesh(p);
            const auto base = std::uint32_t(room.positions.size());
            room.positions.insert(room.positions.end(), m.positions.begin(), m.positions.end());
            room.normals.insert(room.normals.end(), m.normals.begin(), m.normals.end());
            room.texcoords.insert(room.texcoords.end(), m.texcoords.begin(), m.texcoords.end());
            room.tangents.insert(room.tangents.end(), m.tangents.begin(), m.tangents.end());
            for (std::uint32_t i : m.indices) room.indices.push_back(base + i);
        }
        return room;
    }

private:
    std::optional<bumplab::Shader> shader_, lines_shader_;
    std::vector<bumplab::GpuMesh> meshes_;
    std::vector<common::FrameLines> frames_;
    std::optional<bumplab::Texture> normal_map_;
    std::vector<glm::mat3> rotations_;        // the student's, one per plane (init)
    std::vector<glm::mat3> given_rotations_;  // empty: the student's own
};

}  // namespace

std::unique_ptr<bumplab::Scene> make_lab_scene() { return std::make_unique<TwoPlanesScene>(); }
