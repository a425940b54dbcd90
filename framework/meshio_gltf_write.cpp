// glTF 2.0 out (meshio.hpp's encode_gltf and write_gltf): the mesh as a tinygltf model, written
// by tinygltf as one .gltf file with its buffer inside.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "framework/error.hpp"
#include "framework/image.hpp"
#include "framework/meshio.hpp"
#include "framework/meshio_input.hpp"

namespace bumplab {

namespace {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// A unit vector, or an Error: glTF requires unit NORMAL and TANGENT.xyz.
glm::vec3 unit(glm::vec3 v, const char* name, std::size_t i, const std::string& path) {
    const float len = glm::length(v);
    if (!(len > 0.0f) || !std::isfinite(len))
        throw InputError(
            path + ": " + name + "[" + std::to_string(i) + "] has zero or non-finite length",
            std::string(name) == "tangents" ? "did the tangents get computed?" : "");
    return v / len;
}

// The mesh as a tinygltf model: one buffer, one bufferView per accessor (each 4-byte aligned,
// with its target), one mesh of one primitive, one node, one scene.
tinygltf::Model gltf_model(const Mesh& mesh, const std::string& path) {
    const std::size_t n = mesh.positions.size();
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "bumplab";
    std::vector<unsigned char>& buffer = model.buffers.emplace_back().data;
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;

    const auto append = [&](const void* data, std::size_t bytes, int target) {
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buffer.size();
        view.byteLength = bytes;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        buffer.insert(buffer.end(), p, p + bytes);
        while (buffer.size() % 4) buffer.push_back(0);  // keep every view 4-byte aligned
        model.bufferViews.push_back(view);
        return int(model.bufferViews.size() - 1);
    };
    const auto accessor = [&](int view, int component, std::size_t count, int type,
                              std::vector<double> min = {}, std::vector<double> max = {}) {
        tinygltf::Accessor acc;
        acc.bufferView = view;
        acc.componentType = component;
        acc.count = count;
        acc.type = type;
        acc.minValues = std::move(min);
        acc.maxValues = std::move(max);
        model.accessors.push_back(acc);
        return int(model.accessors.size() - 1);
    };
    const auto attribute = [&](const char* name, const std::vector<float>& data, int type,
                               std::vector<double> min = {}, std::vector<double> max = {}) {
        const int view = append(data.data(), data.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
        primitive.attributes[name] = accessor(view, kFloat, n, type, std::move(min), std::move(max));
    };

    std::vector<float> data;
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : mesh.positions) {
        data.insert(data.end(), {p.x, p.y, p.z});
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    attribute("POSITION", data, TINYGLTF_TYPE_VEC3, {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});
    if (!mesh.normals.empty()) {
        data.clear();
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec3 v = unit(mesh.normals[i], "normals", i, path);
            data.insert(data.end(), {v.x, v.y, v.z});
        }
        attribute("NORMAL", data, TINYGLTF_TYPE_VEC3);
    }
    if (!mesh.texcoords.empty()) {
        data.clear();
        for (const glm::vec2& st : mesh.texcoords) data.insert(data.end(), {st.x, 1.0f - st.y});
        attribute("TEXCOORD_0", data, TINYGLTF_TYPE_VEC2);
    }
    if (!mesh.tangents.empty()) {
        data.clear();
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec4 t = mesh.tangents[i];
            if (t.w != 1.0f && t.w != -1.0f)
                throw InputError(path + ": tangents[" + std::to_string(i) + "].w is " +
                                std::to_string(t.w) + ", glTF needs +1 or -1",
                            "did the tangents get computed?");
            const glm::vec3 v = unit(glm::vec3(t), "tangents", i, path);
            data.insert(data.end(), {v.x, v.y, v.z, t.w});
        }
        attribute("TANGENT", data, TINYGLTF_TYPE_VEC4);
    }
    const auto [min_index, max_index] =
        std::minmax_element(mesh.indices.begin(), mesh.indices.end());
    const int view = append(mesh.indices.data(), mesh.indices.size() * 4,
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    primitive.indices = accessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, mesh.indices.size(),
                                 TINYGLTF_TYPE_SCALAR, {double(*min_index)}, {double(*max_index)});

    model.meshes.emplace_back().primitives.push_back(std::move(primitive));
    model.nodes.emplace_back().mesh = 0;
    model.scenes.emplace_back().nodes = {0};
    model.defaultScene = 0;
    return model;
}

}  // namespace

std::string encode_gltf(const Mesh& mesh, const std::string& path) {
    check_mesh(mesh, path);
    if (mesh.indices.empty()) throw InputError(path + ": the mesh has no triangles to write");
    if (!mesh.tangents.empty() && mesh.normals.empty())
        throw InputError(path + ": glTF's TANGENT needs NORMAL, and the mesh has no normals");
    const tinygltf::Model model = gltf_model(mesh, path);
    // tinygltf's base64 encoder takes a 32-bit length (and writes an UNSIGNED_INT index's
    // min and max as int): a bigger buffer would be cut short without a word.
    const std::size_t bytes = model.buffers[0].data.size();
    if (bytes > std::numeric_limits<unsigned int>::max())
        throw InputError(path + ": " + std::to_string(bytes) +
                             " bytes of vertex and index data, more than one .gltf file holds here (4 GiB)",
                         "split the mesh, or simplify it");
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    // Pretty-printed (two spaces an indent), the buffer as a base64 data URI, a final newline.
    if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/true, /*writeBinary=*/false) || !out)
        throw Error(path + ": tinygltf could not write the glTF text");
    return out.str();
}

void write_gltf(const std::string& path, const Mesh& mesh) {
    if (meshio::lower_extension(path) != ".gltf")
        throw InputError(path + ": write_gltf writes .gltf files (JSON with the buffer inside)",
                    "name the output FILE.gltf");
    const std::string text = encode_gltf(mesh, path);
    write_file_atomic(path, text.data(), text.size());
}

}  // namespace bumplab
