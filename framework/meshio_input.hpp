// What every reader of meshio.hpp checks of its input, shared by the files that implement
// it (meshio.cpp, meshio_obj.cpp, meshio_gltf_read.cpp, meshio_gltf_write.cpp); not a public
// header: nothing outside framework/meshio*.cpp includes it.
//
//   meshio::require_input_file(path);        // a regular file, openable, of at most 512 MiB
//   ... read it into m ...
//   meshio::check_read_mesh(m, path);        // triangles, normals, UVs, finite, indices in range
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/mesh.hpp"

namespace bumplab::meshio {

// The file name's extension, lower-cased, with its dot (".glb"); "" when it has none.
std::string lower_extension(const std::string& path);

// A mesh file must be a regular file (a FIFO or a device would block or never end) that can
// be opened, of at most kMaxMeshFileBytes: "" when it is, else why not. Also the rule for the
// files a .gltf refers to (its buffers and images).
constexpr std::uintmax_t kMaxMeshFileBytes = 512u << 20;
std::string check_input_file(const std::string& path);
// check_input_file's rule, as an InputError naming the file.
void require_input_file(const std::string& path);

// The merged mesh's size cap: instancing one large mesh from many nodes multiplies it.
constexpr std::size_t kMaxMeshVertices = std::size_t(1) << 25, kMaxMeshIndices = std::size_t(3) << 25;

// Readers' common ending: a mesh the labs can use, or an InputError naming the file.
void check_read_mesh(const Mesh& m, const std::string& path);

}  // namespace bumplab::meshio
