// glTF 2.0 in (meshio.hpp's read_gltf and normal_texture_file): tinygltf parses the file,
// with file callbacks that hold every file it opens to meshio_input.hpp's rules and a cap on the
// JSON's depth; GltfReader checks each accessor against its buffer and merges the triangles
// of the scene's nodes into one mesh.
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <iterator>
#include <type_traits>

#include "framework/error.hpp"
#include "framework/meshio.hpp"
#include "framework/meshio_input.hpp"
#include "framework/platform.hpp"

namespace bumplab {

using namespace meshio;

namespace {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

struct GltfReader {
    const tinygltf::Model& model;
    const std::string& path;

    [[noreturn]] void fail(const std::string& what) const { throw InputError(path + ": " + what); }

    // The bytes of element i of an accessor, after checking that all `count` elements lie
    // inside their buffer.
    struct View {
        const unsigned char* data;
        std::size_t stride;
        std::size_t count;
        int component_type;
        bool normalized;
    };
    View view(int accessor_index, int want_type, const char* name) const {
        if (accessor_index < 0 || std::size_t(accessor_index) >= model.accessors.size())
            fail(std::string(name) + ": accessor " + std::to_string(accessor_index) +
                 " does not exist");
        const tinygltf::Accessor& acc = model.accessors[accessor_index];
        if (acc.sparse.isSparse) fail(std::string(name) + ": sparse accessors are not supported");
        if (acc.type != want_type)
            fail(std::string(name) + ": accessor " + std::to_string(accessor_index) +
                 " has the wrong type");
        if (acc.bufferView < 0 || std::size_t(acc.bufferView) >= model.bufferViews.size())
            fail(std::string(name) + ": accessor " + std::to_string(accessor_index) +
                 " has no buffer view");
        const tinygltf::BufferView& bv = model.bufferViews[acc.bufferView];
        if (bv.buffer < 0 || std::size_t(bv.buffer) >= model.buffers.size())
            fail(std::string(name) + ": buffer view " + std::to_string(acc.bufferView) +
                 " has no buffer");
        const tinygltf::Buffer& buf = model.buffers[bv.buffer];
        const int csize = tinygltf::GetComponentSizeInBytes(acc.componentType);
        const int ncomp = tinygltf::GetNumComponentsInType(acc.type);
        if (csize <= 0 || ncomp <= 0) fail(std::string(name) + ": bad component type");
        const std::size_t elem = std::size_t(csize) * ncomp;
        const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
        if (stride < elem)
            fail(std::string(name) + ": buffer view " + std::to_string(acc.bufferView) + " has a byteStride of " +
                 std::to_string(stride) + ", less than one element (" + std::to_string(elem) + " bytes)");
        // Each sum and product checked before it is formed: the counts and offsets are the
        // file's, and a wrapped sum would pass the check and read anywhere.
        const std::size_t have = buf.data.size();
        const bool view_fits = bv.byteOffset <= have && bv.byteLength <= have - bv.byteOffset;
        const bool accessor_fits =
            acc.count == 0 || (acc.byteOffset <= bv.byteLength && elem <= bv.byteLength - acc.byteOffset &&
                               acc.count - 1 <= (bv.byteLength - acc.byteOffset - elem) / stride);
        if (!view_fits || !accessor_fits)
            fail(std::string(name) + ": accessor " + std::to_string(accessor_index) +
                 " reaches past the end of its buffer");
        return {buf.data.data() + bv.byteOffset + acc.byteOffset, stride, acc.count,
                acc.componentType, acc.normalized};
    }

    template <int N>
    std::vector<glm::vec<N, float>> floats(int accessor_index, const char* name,
                                           bool allow_normalized) const {
        const int type = N == 2   ? TINYGLTF_TYPE_VEC2
                         : N == 3 ? TINYGLTF_TYPE_VEC3
                                  : TINYGLTF_TYPE_VEC4;
        const View v = view(accessor_index, type, name);
        std::vector<glm::vec<N, float>> out(v.count);
        for (std::size_t i = 0; i < v.count; ++i) {
            const unsigned char* e = v.data + i * v.stride;
            for (int k = 0; k < N; ++k) {
                float x = 0;
                if (v.component_type == kFloat)
                    std::memcpy(&x, e + 4 * k, 4);
                else if (allow_normalized && v.normalized &&
                         v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE)
                    x = e[k] / 255.0f;
                else if (allow_normalized && v.normalized &&
                         v.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
                    std::uint16_t s;
                    std::memcpy(&s, e + 2 * k, 2);
                    x = s / 65535.0f;
                } else
                    fail(std::string(name) + ": only float components are supported here");
                out[i][k] = x;
            }
        }
        return out;
    }

    std::vector<std::uint32_t> indices(int accessor_index) const {
        const View v = view(accessor_index, TINYGLTF_TYPE_SCALAR, "indices");
        std::vector<std::uint32_t> out(v.count);
        for (std::size_t i = 0; i < v.count; ++i) {
            const unsigned char* e = v.data + i * v.stride;
            switch (v.component_type) {
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                    out[i] = e[0];
                    break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    std::uint16_t s;
                    std::memcpy(&s, e, 2);
                    out[i] = s;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                    std::memcpy(&out[i], e, 4);
                    break;
                default:
                    fail("indices: component type must be an unsigned byte, short or int");
            }
        }
        return out;
    }

    void add_primitive(const tinygltf::Primitive& prim, const glm::mat4& xf, Mesh& m,
                       const std::string& where) const {
        if (prim.mode == TINYGLTF_MODE_POINTS || prim.mode == TINYGLTF_MODE_LINE ||
            prim.mode == TINYGLTF_MODE_LINE_LOOP || prim.mode == TINYGLTF_MODE_LINE_STRIP)
            return;  // no surface, no tangents
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
            fail(where + ": triangle strips and fans are not supported (mode " +
                 std::to_string(prim.mode) + ")");
        const auto attr = [&](const char* name) {
            const auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        if (attr("POSITION") < 0) fail(where + ": no POSITION");
        if (attr("NORMAL") < 0)
            throw InputError(path + ": " + where + ": the mesh has no normals (NORMAL)",
                        "export the mesh with normals");
        if (attr("TEXCOORD_0") < 0)
            throw InputError(path + ": " + where + ": the mesh has no texture coordinates (TEXCOORD_0)",
                        "tangents follow the texture coordinates: export the mesh with UVs");
        const auto pos = floats<3>(attr("POSITION"), "POSITION", false);
        const auto nrm = floats<3>(attr("NORMAL"), "NORMAL", false);
        const auto uv = floats<2>(attr("TEXCOORD_0"), "TEXCOORD_0", true);
        std::vector<glm::vec4> tan;
        if (attr("TANGENT") >= 0) tan = floats<4>(attr("TANGENT"), "TANGENT", false);
        if (nrm.size() != pos.size() || uv.size() != pos.size() ||
            (!tan.empty() && tan.size() != pos.size()))
            fail(where + ": its attributes have different counts");
        // A primitive without tangents in a file where others have them: the mesh has none.
        const bool keep_tangents =
            tan.size() == pos.size() && (m.positions.empty() || !m.tangents.empty());
        if (!keep_tangents) m.tangents.clear();

        std::vector<std::uint32_t> idx;
        if (prim.indices >= 0)
            idx = indices(prim.indices);
        else
            for (std::uint32_t i = 0; i < pos.size(); ++i) idx.push_back(i);
        if (idx.size() % 3 != 0) fail(where + ": the index count is not a multiple of 3");
        for (std::size_t i = 0; i < idx.size(); ++i)
            if (idx[i] >= pos.size())
                fail(where + ": index " + std::to_string(i) + " is " + std::to_string(idx[i]) +
                     ", out of range for " + std::to_string(pos.size()) + " vertices");

        if (m.positions.size() + pos.size() > kMaxMeshVertices || m.indices.size() + idx.size() > kMaxMeshIndices)
            fail(where + ": the scene has more than " + std::to_string(kMaxMeshVertices) +
                 " vertices or " + std::to_string(kMaxMeshIndices / 3) + " triangles in all");
        const glm::mat3 linear(xf);
        const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
        const bool mirrored = glm::determinant(linear) < 0;
        const auto base = std::uint32_t(m.positions.size());
        for (std::size_t i = 0; i < pos.size(); ++i) {
            m.positions.push_back(glm::vec3(xf * glm::vec4(pos[i], 1.0f)));
            m.normals.push_back(normal_matrix * nrm[i]);
            m.texcoords.emplace_back(uv[i].x, 1.0f - uv[i].y);  // glTF's v down, the lab's t up
            if (keep_tangents)
                m.tangents.emplace_back(linear * glm::vec3(tan[i]),
                                        mirrored ? -tan[i].w : tan[i].w);
        }
        for (std::size_t i = 0; i < idx.size(); i += 3) {
            // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners.
            m.indices.push_back(base + idx[i]);
            m.indices.push_back(base + idx[i + (mirrored ? 2 : 1)]);
            m.indices.push_back(base + idx[i + (mirrored ? 1 : 2)]);
        }
    }

    void add_mesh(int mesh_index, const glm::mat4& xf, Mesh& m) const {
        if (mesh_index < 0 || std::size_t(mesh_index) >= model.meshes.size())
            fail("mesh " + std::to_string(mesh_index) + " does not exist");
        const tinygltf::Mesh& mesh = model.meshes[mesh_index];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
            add_primitive(mesh.primitives[p], xf, m,
                          "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p));
    }

    static glm::mat4 local_transform(const tinygltf::Node& n) {
        if (n.matrix.size() == 16) {
            glm::dmat4 d = glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
            return glm::mat4(d);
        }
        glm::mat4 t(1.0f), r(1.0f), s(1.0f);
        if (n.translation.size() == 3)
            t[3] = glm::vec4(float(n.translation[0]), float(n.translation[1]),
                             float(n.translation[2]), 1);
        if (n.rotation.size() == 4)  // glTF's quaternion is (x, y, z, w)
            r = glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]),
                                         float(n.rotation[1]), float(n.rotation[2])));
        if (n.scale.size() == 3)
            s = glm::mat4(glm::vec4(float(n.scale[0]), 0, 0, 0),
                          glm::vec4(0, float(n.scale[1]), 0, 0),
                          glm::vec4(0, 0, float(n.scale[2]), 0), glm::vec4(0, 0, 0, 1));
        return t * r * s;
    }

    // `visited` holds a flag per node: glTF's nodes form trees (a node has one parent at
    // most), so a node reached twice is an error, which also bounds the walk (children
    // [1, 1] at every level would otherwise visit 2^64 nodes).
    void add_node(int node_index, const glm::mat4& parent, Mesh& m, int depth,
                  std::vector<bool>& visited) const {
        if (node_index < 0 || std::size_t(node_index) >= model.nodes.size())
            fail("node " + std::to_string(node_index) + " does not exist");
        if (depth > 64) fail("the node hierarchy is deeper than 64 (a cycle?)");
        if (visited[node_index])
            fail("node " + std::to_string(node_index) +
                 " is reached twice from the scene (a node may have one parent only)");
        visited[node_index] = true;
        const tinygltf::Node& n = model.nodes[node_index];
        const glm::mat4 xf = parent * local_transform(n);
        if (n.mesh >= 0) add_mesh(n.mesh, xf, m);
        for (int child : n.children) add_node(child, xf, m, depth + 1, visited);
    }
};

// The files a .gltf names (buffers, images) are read through these, so that they get the
// same checks as the file itself: a regular file (a FIFO would block, /dev/zero never end)
// of at most kMaxMeshFileBytes.
bool gltf_file_exists(const std::string& path, void*) { return check_input_file(path).empty(); }
std::string gltf_expand_path(const std::string& path, void*) { return path; }
bool gltf_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
    const std::string why = check_input_file(path);
    if (!why.empty()) {
        if (err) *err += path + ": " + why + "\n";
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad() || out->empty()) {
        if (err) *err += path + (out->empty() ? ": the file is empty\n" : ": read failed\n");
        return false;
    }
    return true;
}
bool gltf_write_file(std::string* err, const std::string& path, const std::vector<unsigned char>&, void*) {
    if (err) *err += path + ": the reader writes no files\n";
    return false;
}

// tinygltf 2.8 and later (Debian 13: 2.9.5, forky: 2.9.7) ask for a file's size first, and
// their SetFsCallbacks refuses a set with that callback missing, keeping the defaults, which
// open anything (a FIFO as a buffer hung the reader there). 2.7 (Debian 12) has no such member.
bool gltf_file_size(std::size_t* size, std::string* err, const std::string& path, void*) {
    const std::string why = check_input_file(path);
    if (!why.empty()) {
        if (err) *err += why;
        return false;
    }
    std::error_code ec;
    *size = std::size_t(std::filesystem::file_size(path_from_utf8(path), ec));
    return !ec;
}

template <class Fs>
auto set_file_size_callback(Fs& fs, int) -> decltype(fs.GetFileSizeInBytes = gltf_file_size, void()) {
    fs.GetFileSizeInBytes = gltf_file_size;
}
template <class Fs>
void set_file_size_callback(Fs&, long) {}  // tinygltf before 2.8

// Installs the checked file callbacks above on `loader`; throws Error if the library refuses
// them (then it would read files with its own unchecked ones). A template, so that only the
// branch for this tinygltf's SetFsCallbacks (void before 2.8, bool after) is compiled.
template <class Loader>
void set_checked_file_callbacks(Loader& loader) {
    tinygltf::FsCallbacks fs{};
    fs.FileExists = gltf_file_exists;
    fs.ExpandFilePath = gltf_expand_path;
    fs.ReadWholeFile = gltf_read_file;
    fs.WriteWholeFile = gltf_write_file;
    set_file_size_callback(fs, 0);
    fs.user_data = nullptr;
    if constexpr (std::is_same_v<decltype(loader.SetFsCallbacks(fs)), bool>) {
        std::string err;
        if (!loader.SetFsCallbacks(fs, &err))
            throw Error("tinygltf refused bumplab's file callbacks: " + err,
                        "this tinygltf is newer than bumplab knows; report it");
    } else {
        loader.SetFsCallbacks(fs);
    }
}



// How deeply the JSON of a .gltf (or of a .glb's JSON chunk) nests arrays and objects,
// counted outside strings, stopping at `limit` + 1. tinygltf (and the JSON parser under it)
// recurse once per level: a 600 KB file of 300000 nested brackets in "extras" overflowed the
// stack (SIGSEGV). 0 for a .glb whose header is malformed (tinygltf then says what is wrong).
std::size_t json_depth(const std::string& path, bool binary, std::size_t limit) {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t begin = 0, end = bytes.size();
    if (binary) {  // header (magic, version, length), then the first chunk: length, "JSON", data
        if (bytes.size() < 20 || bytes.compare(16, 4, "JSON") != 0) return 0;
        std::uint32_t length = 0;
        for (int k = 3; k >= 0; --k) length = length << 8 | static_cast<unsigned char>(bytes[12 + k]);
        begin = 20;
        end = std::min<std::size_t>(bytes.size(), begin + length);
    }
    return json_nesting(std::string_view(bytes).substr(begin, end - begin), limit);
}
constexpr std::size_t kMaxJsonDepth = 64;

// Images are not needed for meshes: accept them without decoding.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
    return true;
}

}  // namespace

// Loads the glTF file's model (its images not decoded); InputError for a file bumplab cannot read.
static tinygltf::Model load_gltf_model(const std::string& path) {
    require_input_file(path);
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    set_checked_file_callbacks(loader);
    tinygltf::Model model;
    std::string err, warn;
    const bool binary = lower_extension(path) == ".glb";
    if (json_depth(path, binary, kMaxJsonDepth) > kMaxJsonDepth)
        throw InputError(path + ": its JSON nests arrays and objects more than " + std::to_string(kMaxJsonDepth) +
                         " levels deep: not a glTF file bumplab reads");
    const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                           : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!ok) {
        std::string why = err.empty() ? warn : err;
        while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
        throw InputError(path + ": not a readable glTF " + (binary ? "binary (.glb)" : "file") + ": " +
                    why);
    }
    return model;
}

Mesh read_gltf(const std::string& path) {
    const tinygltf::Model model = load_gltf_model(path);
    const GltfReader r{model, path};
    Mesh m;
    if (!model.scenes.empty()) {
        const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (std::size_t(s) >= model.scenes.size()) r.fail("the default scene does not exist");
        std::vector<bool> visited(model.nodes.size(), false);
        for (int node : model.scenes[s].nodes) r.add_node(node, glm::mat4(1.0f), m, 0, visited);
    } else {
        for (std::size_t i = 0; i < model.meshes.size(); ++i)
            r.add_mesh(int(i), glm::mat4(1.0f), m);
    }
    check_read_mesh(m, path);
    return m;
}

namespace {

// A URI's %XX escapes decoded (glTF URIs are RFC 3986: "my%20map.png").
std::string decode_uri(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
            const char c = char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            if (c == '\0') return "";  // no file name holds a NUL
            out += c;
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

}  // namespace

std::string normal_texture_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext != ".gltf" && ext != ".glb") return "";  // OBJ: its materials are not read
    const tinygltf::Model model = load_gltf_model(path);
    for (const tinygltf::Mesh& mesh : model.meshes)
        for (const tinygltf::Primitive& prim : mesh.primitives) {
            if (prim.material < 0 || std::size_t(prim.material) >= model.materials.size()) continue;
            const int t = model.materials[prim.material].normalTexture.index;
            if (t < 0 || std::size_t(t) >= model.textures.size()) continue;
            const int img = model.textures[t].source;
            if (img < 0 || std::size_t(img) >= model.images.size()) return "";
            const std::string& uri = model.images[img].uri;
            if (uri.empty() || uri.rfind("data:", 0) == 0) return "";  // in a buffer, or inline
            const std::string file = decode_uri(uri);
            return file.empty() ? "" : utf8_from_path(path_from_utf8(path).parent_path() / path_from_utf8(file));
        }
    return "";
}

}  // namespace bumplab
