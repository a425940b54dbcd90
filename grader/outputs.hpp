// Reading what a probe wrote, as untrusted data: the manifest's shape, file names, sizes,
// truncation and image dimensions are all checked before anything is believed.
//
//   grader::ProbeOutputs out = grader::read_outputs(dir);
//   if (!out.error.empty()) ... "bad output: <error>"
//   const grader::Output& dirs = out.items.at("directions");   // dirs.data, count, components
#pragma once
#include <map>
#include <string>
#include <vector>

#include "framework/image.hpp"

namespace grader {

struct Output {
    std::string type;  // "f32" or "png"
    std::size_t count = 0;
    int components = 0;
    std::vector<float> data;  // f32
    bumplab::Image image;     // png
    std::string path;         // png: the file it was read from
};

struct ProbeOutputs {
    std::map<std::string, Output> items;
    std::string error;  // empty when the manifest and every file are well-formed
    // What rendered the case's images, from the manifest's "renderer" (probe::Writer::renderer):
    // "backend, GL_RENDERER, GL GL_VERSION", printable ASCII only and capped; "" when the case
    // rendered nothing or the manifest does not say (reference data made before it did).
    std::string renderer;
};

// Caps: manifest 1 MiB, each f32 file 256 MiB, images 8192 x 8192, renderer strings 160 bytes.
ProbeOutputs read_outputs(const std::string& dir);

}  // namespace grader
