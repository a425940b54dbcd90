// meshio.hpp's entry points that are not one format's (read_mesh, json_nesting) and the checks
// every reader shares (meshio_input.hpp). The formats: meshio_obj.cpp (OBJ in),
// meshio_gltf_read.cpp (glTF in), meshio_gltf_write.cpp (glTF out).
#include "framework/meshio.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "framework/error.hpp"
#include "framework/meshio_input.hpp"
#include "framework/platform.hpp"

namespace bumplab {

namespace meshio {

std::string lower_extension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string check_input_file(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return "cannot open the file (" + std::string(std::strerror(errno)) + ")";
    if (!S_ISREG(st.st_mode)) return "not a regular file";
    if (std::uintmax_t(st.st_size) > kMaxMeshFileBytes)
        return std::to_string(st.st_size) + " bytes, more than a mesh file may have here (" +
               std::to_string(kMaxMeshFileBytes >> 20) + " MiB)";
    if (!std::ifstream(path, std::ios::binary).good())
        return "cannot open the file (" + std::string(std::strerror(errno)) + ")";
    return {};
}
void require_input_file(const std::string& path) {
    const std::string why = check_input_file(path);
    if (!why.empty()) throw InputError(path + ": " + why, "check the path: a .obj, .gltf or .glb file");
}

void check_read_mesh(const Mesh& m, const std::string& path) {
    if (m.indices.empty()) throw InputError(path + ": no triangles in the file");
    if (m.normals.empty())
        throw InputError(path + ": the mesh has no normals",
                    "export it with normals (OBJ vn, glTF NORMAL)");
    if (m.texcoords.empty())
        throw InputError(path + ": the mesh has no texture coordinates",
                    "tangents follow the texture coordinates: export it with UVs (OBJ vt, glTF "
                    "TEXCOORD_0)");
    const std::string bad = validate_mesh(m, path);  // non-finite values, indices out of range
    if (!bad.empty()) throw InputError(bad, "check the exporter's settings, or export the mesh again");
}

}  // namespace meshio

Mesh read_mesh(const std::string& path) {
    const std::string ext = meshio::lower_extension(path);
    if (ext == ".obj") return read_obj(path);
    if (ext == ".gltf" || ext == ".glb") return read_gltf(path);
    throw InputError(path + ": unknown mesh format '" + ext + "'", "expected .obj, .gltf or .glb");
}

std::size_t json_nesting(std::string_view text, std::size_t limit) {
    std::size_t depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size() && deepest <= limit; ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

}  // namespace bumplab
