#include "grader/probe/probe.hpp"

#include <cstring>
#include <filesystem>

#include "framework/error.hpp"
#include "framework/meshio.hpp"

namespace probe {

Writer::Writer(std::string dir) : dir_(std::move(dir)) { std::filesystem::create_directories(dir_); }

void Writer::floats(const std::string& name, const std::vector<float>& data, int components) {
    const std::string file = name + ".f32";
    bumplab::write_file_atomic(dir_ + "/" + file, data.data(), data.size() * sizeof(float));
    outputs_[name] = {{"type", "f32"}, {"file", file},
                      {"count", data.size() / std::size_t(components)}, {"components", components}};
}

template <int N, class V>
static std::vector<float> flatten(const std::vector<V>& v) {
    std::vector<float> out(v.size() * N);
    for (std::size_t i = 0; i < v.size(); ++i)
        for (int k = 0; k < N; ++k) out[i * N + k] = v[i][k];
    return out;
}

void Writer::vec2s(const std::string& n, const std::vector<glm::vec2>& v) { floats(n, flatten<2>(v), 2); }
void Writer::vec3s(const std::string& n, const std::vector<glm::vec3>& v) { floats(n, flatten<3>(v), 3); }
void Writer::vec4s(const std::string& n, const std::vector<glm::vec4>& v) { floats(n, flatten<4>(v), 4); }

void Writer::image(const std::string& name, const bumplab::Image& img) {
    const std::string file = name + ".png";
    bumplab::write_png(dir_ + "/" + file, img, bumplab::PngSpeed::fast);  // read once, by the grader
    outputs_[name] = {{"type", "png"}, {"file", file}, {"width", img.width},
                      {"height", img.height}, {"channels", img.channels}};
}

void Writer::mesh(const std::string& name, const bumplab::Mesh& m) {
    vec3s(name + ".positions", m.positions);
    vec3s(name + ".normals", m.normals);
    vec2s(name + ".texcoords", m.texcoords);
    vec4s(name + ".tangents", m.tangents);
    std::vector<float> idx(m.indices.begin(), m.indices.end());
    floats(name + ".indices", idx, 3);
    // The same mesh as glTF, for another tree's scene to render (a render case's input).
    if (bumplab::validate_mesh(m, name).empty() && m.normals.size() == m.positions.size() &&
        m.texcoords.size() == m.positions.size() && m.tangents.size() == m.positions.size() &&
        !m.indices.empty()) {
        try {
            const std::string file = name + ".gltf";
            bumplab::write_gltf(dir_ + "/" + file, m);
            outputs_[name] = {{"type", "gltf"}, {"file", file}};
        } catch (const bumplab::Error&) {
            // Not representable in glTF (a zero tangent, w not +-1): the arrays still say why.
        }
    }
}

void Writer::renderer(const bumplab::RendererInfo& info) {
    renderer_ = {{"backend", info.backend}, {"renderer", info.renderer}, {"version", info.version},
                 {"mesa", info.mesa()}};
}

void Writer::finish() {
    nlohmann::json manifest{{"outputs", outputs_}};
    if (!renderer_.is_null()) manifest["renderer"] = renderer_;
    const std::string text = manifest.dump(1);
    bumplab::write_file_atomic(dir_ + "/manifest.json", text.data(), text.size());
}

}  // namespace probe
