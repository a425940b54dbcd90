// Comparing a submission's outputs with the reference's, and naming the likely mistake.
//
//   grader::Comparison c = grader::compare(spec, student_output, reference_output, groups);
//   c.fraction   // of items (vectors, values, texels, pixels) within tolerance
//   c.passed     // the rubric's pass rule
//   c.diagnostics // "the negation of the reference on 98% of items", "face NEGATIVE_Y ..."
//
// spec is the rubric test's "compare" object: "metric" is one of
//   vectors  angle_deg (0.5), unit (false), unit_tolerance (1e-3), pass_fraction (1.0)
//   scalars  tolerance (1e-4), pass_fraction: each component of each item on its own
//   texels   lsb (1), faces (false: a stacked cube map), pass_fraction
//   image    pixel_tolerance (8), max_fraction (0.005), neighbourhood (0), min_ssim (0), a render
//   tangents per-vertex tangents (vec4, or vec3 for raw per-triangle or summed directions):
//            angle_deg (0.5), unit (true), unit_tolerance (1e-3), length_tolerance (off:
//            relative, for raw directions), handedness (true for vec4), match_reference
//            (true; false checks only finite, unit, orthogonal, w = +1), normals (the name of
//            the normals output of the same run: orthogonality, orthogonal_tolerance 1e-3, and
//            the reference's bitangent cross(N, T) w), bitangents (an output standing for the
//            reference's bitangents instead), indices + positions + texcoords (per-triangle
//            directions, to recognise missing accumulation), groups, pass_fraction (1.0)
//   mesh     a mesh of several outputs named PREFIX.positions, .normals, .texcoords, .indices:
//            mesh (PREFIX), check (["counts", "positions", "normals", "texcoords",
//            "triangles"]), position_tolerance (1e-5, relative to the reference's size),
//            angle_deg (0.01), texcoord_tolerance (1e-5), args (an output [radius, slices,
//            stacks, error] of the reference: names a missing seam), pass_fraction (1.0)
// Every number a rubric gives is documented beside it there, with where it came from.
// The keys each metric accepts, their defaults and which are thresholds (each needing a
// tolerance_note) are listed in grader/rubric_schema.cpp: a key read here must be added there,
// or load_rubric refuses the rubrics that use it.
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/image.hpp"
#include "grader/outputs.hpp"

namespace grader {

struct Comparison {
    double fraction = 0.0;
    bool passed = false;
    std::vector<std::string> metrics;      // what was measured, for the report
    std::vector<std::string> diagnostics;  // the likely mistakes, in a student's words
    bumplab::Image diff;                   // image metric: a heat map of the differences
    double ssim = -1.0;                    // image metric: mean SSIM of the luminance
    bool stub_like = false;                // the output is what the stubs give (all zero, all
                                           // black, nothing): work not done, no partial credit
    bool identical = false;                // image metric: the two pictures, pixel for pixel
    // With groups (compare.groups): each group's name and whether all of its items are within
    // tolerance (at the test's pass_fraction), filled when the test fails; what a rubric's
    // "partial_credit": true scores by.
    std::vector<std::pair<std::string, bool>> group_results;
};

// The other outputs of the same two probe runs, for metrics that read more than one array
// (tangents need the normals they must be orthogonal to; a mesh is several arrays).
struct Context {
    const std::map<std::string, Output>* student = nullptr;
    const std::map<std::string, Output>* reference = nullptr;
};

// `groups` (optional) labels each item (0, 1, ...) for per-group diagnostics; `group_names`
// in the spec names them (e.g. the cube map faces).
Comparison compare(const nlohmann::json& spec, const Output& student, const Output& reference,
                   const Output* groups = nullptr, const Context& context = {});

// The names of the reference run's outputs that compare() reads for this spec: "output" and
// the outputs other keys name (normals, bitangents, groups, a mesh's parts, its arguments).
// The shipped reference data keeps these only (make_reference); the student's run may be read
// for more (the indices, positions and texture coordinates its tangents were made from).
std::set<std::string> reference_outputs_read(const nlohmann::json& spec);

// Mean SSIM of two images' luminance over 8x8 windows (Wang et al. 2004, C1 = (0.01 L)^2,
// C2 = (0.03 L)^2, L = 255). Exposed for tests.
double mean_ssim(const bumplab::Image& a, const bumplab::Image& b);

// A heat map of |a - b|: black where equal, through red to yellow at `full_scale` levels.
bumplab::Image heat_map(const bumplab::Image& a, const bumplab::Image& b, int full_scale = 64);

}  // namespace grader
