// The probe side of grading: what a lab's probe writes, and how.
//
// A probe is a small executable per lab (grader/probe/probe_launcher.cpp, then liblabNN_probe.so: grader/probe/probe_main.cpp + scenes/NN-topic/probe.cpp)
// that loads the lab's code from a shared library (the submission's or the reference's) and,
// for one test case, calls the lab's functions and writes plain data into a folder:
//
//   void lab_probe(const probe::Case& c, probe::Writer& out) {
//       if (c.kind == "directions") out.vec3s("dirs", compute_directions(c.params));
//   }
//
// The grader reads those files as untrusted data (sizes, NaN, truncation) in its own process.
// Files: NAME.f32 (little-endian float32, count x components), NAME.png, and manifest.json
// listing each output with its type, count and components.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "framework/context.hpp"
#include "framework/image.hpp"
#include "framework/mesh.hpp"

namespace probe {

struct Case {
    std::string kind;         // what to compute, lab-specific ("directions", "render", ...)
    nlohmann::json params;    // the case's parameters from the rubric
    std::string lab_dir;      // the tree's folder (its shaders)
    std::map<std::string, std::string> inputs;  // files standing in for the tree's own results
};

class Writer {
public:
    explicit Writer(std::string dir);
    void floats(const std::string& name, const std::vector<float>& data, int components);
    void vec2s(const std::string& name, const std::vector<glm::vec2>& v);
    void vec3s(const std::string& name, const std::vector<glm::vec3>& v);
    void vec4s(const std::string& name, const std::vector<glm::vec4>& v);
    void image(const std::string& name, const bumplab::Image& img);
    // NAME.positions, .normals, .texcoords, .tangents and .indices as float32 arrays, and,
    // when the mesh is complete and valid, NAME as a glTF file (type "gltf") that a render
    // case of another tree can take as its input.
    void mesh(const std::string& name, const bumplab::Mesh& m);
    // What rendered this case's images (manifest.json's "renderer": backend, renderer, version,
    // mesa), which the grader shows beside each render test: the reference's and the student's.
    void renderer(const bumplab::RendererInfo& info);
    void finish();  // writes manifest.json; call once, last
    const std::string& dir() const { return dir_; }

private:
    std::string dir_;
    nlohmann::json outputs_ = nlohmann::json::object();
    nlohmann::json renderer_;  // null until a render case sets it
};

}  // namespace probe

// Implemented by each lab's scenes/NN-topic/probe.cpp. Throws for a case it does not know.
void lab_probe(const probe::Case& c, probe::Writer& out);

namespace probe {
// Renders the lab's scene offscreen (the default backend, context.hpp) for a "render" case:
// params "size" [w, h], "time" (default: the scene's start), "toggles" {name: bool}, "params"
// {name: number}; the case's lab_dir supplies the shaders and its inputs stand in for the lab's
// own results. Writes the image as "render", and what rendered it.
void render_case(const Case& c, Writer& out);
}  // namespace probe
