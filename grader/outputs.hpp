// Reading what a probe wrote, as untrusted data (grader/untrusted.hpp): the manifest's shape,
// file names, types, sizes, counts and image dimensions are all checked, and every file is
// opened through untrusted::read, before anything is believed.
//
//   grader::ProbeOutputs out = grader::read_outputs(run_dir + "/out");
//   if (!out.error.empty()) ... "bad output: <error>"
//   const grader::Output& dirs = out.items.at("directions");   // dirs.data, count, components
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framework/image.hpp"
#include "framework/mesh.hpp"
#include "grader/untrusted.hpp"

namespace grader {

struct Output {
    std::string type;  // "f32", "png" or "gltf"
    std::size_t count = 0;
    int components = 0;
    std::vector<float> data;  // f32
    bumplab::Image image;     // png
    std::string path;         // png: the file it was read from (copied only from trusted runs)
    // gltf: the mesh, built from the arrays NAME.positions, .normals, .texcoords, .tangents and
    // .indices of the same manifest; the .gltf file itself is never read (its URIs could name
    // any file), and another tree gets the mesh re-encoded (write_input).
    std::optional<bumplab::Mesh> mesh;
    std::string encoded;  // gltf: that mesh as bumplab::encode_gltf writes it
};

struct ProbeOutputs {
    std::map<std::string, Output> items;
    std::string error;  // empty when the manifest and every file are well-formed
    // What rendered the case's images, from the manifest's "renderer" (probe::Writer::renderer):
    // "backend, GL_RENDERER, GL GL_VERSION", printable ASCII only and capped; "" when the case
    // rendered nothing or the manifest does not say (reference data made before it did).
    std::string renderer;
};

// `dir` is a run folder's out/ (the run folder itself is the grader's). Caps: untrusted::Caps.
ProbeOutputs read_outputs(const std::string& dir, const untrusted::Caps& caps = {});

// Writes `o` as the file another tree's probe reads as its input (f32: the floats; png: the
// pixels, encoded here; gltf: the mesh through bumplab::write_gltf, one self-contained file):
// what a submission's run wrote reaches the reference's code only re-encoded from validated
// values, never as the file the submission's process left.
void write_input(const Output& o, const std::string& path);

// Why a run that wrote the arrays of the mesh `name` (NAME.positions ...) has no glTF of it
// (the probe's writer leaves it out when glTF cannot hold the mesh): "tangents[3].w is 0, glTF
// needs +1 or -1", ...; "" when it has no such arrays or they would make a mesh.
std::string why_no_mesh(const std::string& name, const std::map<std::string, Output>& items);

// Whether two outputs hold the same values (type, shape and every number or pixel).
bool same_values(const Output& a, const Output& b);

}  // namespace grader
