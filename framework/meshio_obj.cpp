// Wavefront OBJ in (meshio.hpp's read_obj): the text checked line by line, then read by
// tinyobjloader, each distinct v/vt/vn corner one vertex.
#include <tiny_obj_loader.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "framework/error.hpp"
#include "framework/meshio.hpp"
#include "framework/meshio_input.hpp"

namespace bumplab {

using meshio::check_read_mesh;
using meshio::require_input_file;

namespace {

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// The OBJ text tinyobjloader gets: only the lines the reader uses (v, vt, vn, f, and o and
// g for the shapes' names); every other line is passed on empty, so that line numbers stay.
// tinyobjloader parses other statements unsafely (a `vw` joint id of 1e13 is cast to int:
// undefined behaviour, found by fuzz_obj) and reads a number it cannot parse ("nan", "inf",
// "1.0x") as 0. So every v, vt and vn line is checked first (finite numbers only, enough of
// them) and faces must have 3 or more corners; an InputError names file:line.
std::string checked_obj_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line, text;
    for (int number = 1; std::getline(in, line); ++number) {
        std::istringstream words(line);
        std::string key;
        words >> key;
        const bool used = key == "v" || key == "vt" || key == "vn" || key == "f" || key == "o" || key == "g";
        text += used ? line + "\n" : "\n";
        if (key == "f") {
            std::size_t corners = 0;
            for (std::string w; words >> w;) ++corners;
            if (corners < 3)
                throw InputError(path + ":" + std::to_string(number) +
                            ": a face needs at least 3 corners");
            continue;
        }
        const std::size_t want = key == "v" ? 3 : key == "vn" ? 3 : key == "vt" ? 1 : 0;
        if (want == 0) continue;
        std::size_t count = 0;
        for (std::string w; words >> w; ++count) {
            char* end = nullptr;
            const double d = std::strtod(w.c_str(), &end);
            if (*end != '\0' || !std::isfinite(d))
                throw InputError(path + ":" + std::to_string(number) + ": " + key + " value '" + w +
                            "' is not a finite number");
        }
        if (count < want)
            throw InputError(path + ":" + std::to_string(number) + ": " + key + " needs " +
                        std::to_string(want) + " numbers");
    }
    if (in.bad()) throw InputError(path + ": read failed (" + std::strerror(errno) + ")");
    return text;
}

// Materials are not used, and their files are never opened: an `mtllib` line may name any
// path (a FIFO, /dev/zero, a file outside the model's folder). (checked_obj_text drops those
// lines already; this reader makes sure.)
struct NoMaterials : tinyobj::MaterialReader {
    bool operator()(const std::string&, std::vector<tinyobj::material_t>*, std::map<std::string, int>*,
                    std::string*, std::string*) override {
        return true;
    }
};
}  // namespace

Mesh read_obj(const std::string& path) {
    require_input_file(path);
    std::istringstream in(checked_obj_text(path));
    tinyobj::attrib_t a;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    NoMaterials no_materials;
    if (!tinyobj::LoadObj(&a, &shapes, &materials, &warn, &err, &in, &no_materials, /*triangulate=*/true,
                          /*default_vcols_fallback=*/false))
        throw InputError(path + ": not a readable OBJ file: " + first_line(err));

    const auto nv = a.vertices.size() / 3, nn = a.normals.size() / 3, nt = a.texcoords.size() / 2;

    Mesh m;
    std::map<std::tuple<int, int, int>, std::uint32_t> vertex_of;  // (v, vt, vn) -> vertex
    for (const tinyobj::shape_t& shape : shapes) {
        std::size_t offset = 0;
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            const std::size_t corners = shape.mesh.num_face_vertices[f];
            const std::string face = "face " + std::to_string(f + 1) +
                                     (shape.name.empty() ? "" : " of '" + shape.name + "'");
            if (corners != 3)  // triangulation leaves only triangles; anything else is broken
                throw InputError(path + ": " + face + " has " + std::to_string(corners) + " corners");
            for (std::size_t k = 0; k < corners; ++k) {
                const tinyobj::index_t ix = shape.mesh.indices[offset + k];
                if (ix.vertex_index < 0 || std::size_t(ix.vertex_index) >= nv)
                    throw InputError(path + ": " + face + " refers to vertex " +
                                std::to_string(ix.vertex_index + 1) + " of " + std::to_string(nv));
                if (ix.normal_index < 0)
                    throw InputError(path + ": " + face + " has no normal (v/vt/vn)",
                                "export the mesh with normals");
                if (std::size_t(ix.normal_index) >= nn)
                    throw InputError(path + ": " + face + " refers to normal " +
                                std::to_string(ix.normal_index + 1) + " of " + std::to_string(nn));
                if (ix.texcoord_index < 0)
                    throw InputError(
                        path + ": " + face + " has no texture coordinate (v/vt/vn)",
                        "tangents follow the texture coordinates: export the mesh with UVs");
                if (std::size_t(ix.texcoord_index) >= nt)
                    throw InputError(path + ": " + face + " refers to texture coordinate " +
                                std::to_string(ix.texcoord_index + 1) + " of " +
                                std::to_string(nt));
                const auto key =
                    std::make_tuple(ix.vertex_index, ix.texcoord_index, ix.normal_index);
                auto [it, inserted] = vertex_of.emplace(key, std::uint32_t(m.positions.size()));
                if (inserted) {
                    const float* p = &a.vertices[3 * std::size_t(ix.vertex_index)];
                    const float* n = &a.normals[3 * std::size_t(ix.normal_index)];
                    const float* t = &a.texcoords[2 * std::size_t(ix.texcoord_index)];
                    m.positions.emplace_back(p[0], p[1], p[2]);
                    m.normals.emplace_back(n[0], n[1], n[2]);
                    m.texcoords.emplace_back(t[0], t[1]);  // OBJ's vt is already (s, t)
                }
                m.indices.push_back(it->second);
            }
            offset += corners;
        }
    }
    check_read_mesh(m, path);
    return m;
}

}  // namespace bumplab
