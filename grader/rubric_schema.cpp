// The rubric's keys (grader/rubric_schema.hpp). Each list is what the grader's code reads:
// the test's keys in grading_config.cpp and grading_grade.cpp, the case's in grading_probes.cpp
// and group_views, the compare keys in metrics.cpp, metrics_tangents.cpp and metrics_geometry.cpp (each metric's
// spec.value/contains/named_output calls), grading_grade.cpp (partial_credit, groups,
// failure_hint, hint_baseline, distinctive_input) and calibrate. A key added to the code must be
// added here, with its default as the code has it; fuzz/full_disk.sh compares the compare keys
// here with the ones the metrics' code names.
#include "grader/rubric_schema.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace grader::rubric_schema {

namespace {

using T = Type;

// Keys are {name, type, default, what} unless they are a threshold (a tolerance: a
// tolerance_note is required beside it), a choice among values, or required.
Key threshold(const char* name, Type type, const char* default_value, const char* what) {
    return {name, type, default_value, what, false, true};
}
Key choice(const char* name, Type type, const char* default_value, const char* what,
           std::vector<std::string> values) {
    return {name, type, default_value, what, false, false, std::move(values)};
}
Key required(const char* name, Type type, const char* what, std::vector<std::string> values = {}) {
    return {name, type, "", what, true, false, std::move(values)};
}

// Keys every metric has.
std::vector<Key> common_compare_keys() {
    return {
        required("output", T::string, "the output compared (a name in the probe's manifest)"),
        required("metric", T::string, "how it is compared: one of the metrics below"),
        {"tolerance_note", T::string, "",
         "what the thresholds absorb and where their numbers came from (required beside a "
         "threshold)"},
        {"failure_hint", T::string, "", "a sentence added to the diagnostics when the test fails"},
        {"hint_baseline", T::string, "",
         "a test of this rubric: failure_hint is given only when that test passed (needs "
         "failure_hint)"},
    };
}

const Key partial_credit = {"partial_credit", T::boolean, "false",
                            "a failed test scores by its groups (compare.groups), each all or nothing; "
                            "otherwise a failed test scores 0 (needs groups and partial_credit_note)"};
const Key partial_credit_note = {"partial_credit_note", T::string, "",
                                 "why this test's groups are scored apart (required beside partial_credit: true)"};
const Key causes = {
    "causes", T::object, "",
    "the likely causes this test's failures name, in place of the metric's general ones (below): "
    "in the words of the task the test checks, so that no cause of another task is named"};
const Key distinctive_input = {
    "distinctive_input", T::object, "",
    "this test renders its baseline's case with one input changed (below)"};
Key pass_fraction(const char* items) { return threshold("pass_fraction", T::number, "1", items); }
const Key groups = {
    "groups", T::string, "",
    "an output of the reference's run labelling each item 0, 1, ... (per-group diagnostics)"};
const Key group_names = {"group_names", T::strings, "[]", "the groups' names, in order"};

// "vectors": directions compared by angle (and length, when unit).
std::vector<Key> vectors_keys() {
    return {
        threshold("angle_deg", T::number, "0.5",
                  "largest angle from the reference's direction, in degrees"),
        {"unit", T::boolean, "false", "the vectors must be unit length"},
        threshold("unit_tolerance", T::number, "1e-3",
                  "largest difference of the length from 1, when unit"),
        pass_fraction("the fraction of vectors that must be within tolerance to pass"),
        {"matrix_rows", T::boolean, "false",
         "the vectors are 3x3 matrices' rows (names a transposed matrix)"},
        groups,
        group_names,
        partial_credit,
        partial_credit_note,
        distinctive_input,
    };
}

// "scalars": numbers compared by absolute difference.
std::vector<Key> scalars_keys() {
    return {
        threshold("tolerance", T::number, "1e-4", "largest absolute difference of each value"),
        pass_fraction("the fraction of values that must be within tolerance to pass"),
        partial_credit,
        partial_credit_note,
        distinctive_input,
    };
}

// "texels": texture bytes compared channel by channel.
std::vector<Key> texels_keys() {
    return {
        threshold("lsb", T::integer, "1",
                  "largest difference of each byte (of red, green and blue)"),
        {"faces", T::boolean, "false",
         "the image is a cube map's six faces stacked (per-face diagnostics)"},
        pass_fraction("the fraction of texels that must be within lsb to pass"),
        partial_credit,
        partial_credit_note,
        distinctive_input,
    };
}

// "image": renders compared pixel by pixel, or by neighbourhood and SSIM.
std::vector<Key> image_keys() {
    return {
        threshold("pixel_tolerance", T::integer, "8",
                  "a pixel differs when a channel is off by more than this (of 255)"),
        threshold("max_fraction", T::number, "0.005",
                  "the largest fraction of pixels that may differ"),
        threshold(
            "neighbourhood", T::integer, "0",
            "0: pixel by pixel; r: a pixel differs only when no pixel within r of it in the other "
            "image matches, both ways"),
        threshold("min_ssim", T::number, "0", "the smallest mean SSIM of the luminance"),
        choice("regions", T::string, "lit",
               "lit: a failure says where the pictures differ by what the reference shows there "
               "(ambient only, highlights, the rest of the lit surface, the silhouette); none: a "
               "view of colours that are no lighting (a vector as a colour, a wireframe)",
               {"lit", "none"}),
        causes,
        distinctive_input,
    };
}

// "tangents": tangent frames: direction, length, handedness, orthogonality.
std::vector<Key> tangents_keys() {
    return {
        threshold("angle_deg", T::number, "0.5",
                  "largest angle from the reference's direction, in degrees"),
        {"unit", T::boolean, "true", "the tangents must be unit length"},
        threshold("unit_tolerance", T::number, "1e-3",
                  "largest difference of the length from 1, when unit"),
        threshold("length_tolerance", T::number, "-1: off",
                  "largest relative difference from the reference's length (raw directions)"),
        {"handedness", T::boolean, "true for vec4", "w must have the reference's sign"},
        {"match_reference", T::boolean, "true",
         "false: only finite, unit, orthogonal and w = +-1 are checked, not the direction"},
        {"fallback_w", T::number, "0: off",
         "with match_reference false, the w every tangent must have"},
        {"normals", T::string, "",
         "the normals output of the same run: orthogonality, and the reference's bitangent "
         "cross(N, T) w"},
        choice("normals_from", T::string, "submission",
               "whose normals orthogonality is judged against", {"submission", "reference"}),
        threshold("orthogonal_tolerance", T::number, "1e-3",
                  "largest cosine of the angle between T and N (its absolute value), when normals "
                  "is given"),
        {"bitangents", T::string, "",
         "an output standing for the reference's bitangents (names T and B swapped)"},
        {"indices", T::string, "",
         "the mesh's indices output (with positions and texcoords: names missing accumulation)"},
        {"positions", T::string, "", "the mesh's positions output"},
        {"texcoords", T::string, "", "the mesh's texture coordinates output"},
        {"tdir", T::boolean, "false",
         "the per-triangle directions to recognise are tdir, not sdir"},
        {"items", T::string, "vertices", "what an item is called in the messages"},
        causes,
        groups,
        group_names,
        pass_fraction("the fraction of items that must be right to pass"),
        partial_credit,
        partial_credit_note,
        distinctive_input,
    };
}

// "mesh": meshes compared part by part: counts, positions, normals, texture coordinates, triangles.
std::vector<Key> mesh_keys() {
    return {
        required("mesh", T::string,
                 "the mesh's prefix: outputs PREFIX.positions, .normals, .texcoords, .indices"),
        choice("check", T::strings, "all five", "the parts compared",
               {"counts", "positions", "normals", "texcoords", "triangles"}),
        threshold("position_tolerance", T::number, "1e-5",
                  "largest difference of a coordinate, relative to the reference's size"),
        threshold("angle_deg", T::number, "0.01",
                  "largest angle of a normal from the reference's, in degrees"),
        threshold("texcoord_tolerance", T::number, "1e-5",
                  "largest difference of a texture coordinate"),
        {"args", T::string, "",
         "an output [radius, slices, stacks, error] of the reference (names a missing seam)"},
        pass_fraction("the fraction of each part that must be right to pass"),
        partial_credit,
        partial_credit_note,
    };
}

std::map<std::string, std::vector<Key>> metric_keys() {
    return {
        {"vectors", vectors_keys()},
        {"scalars", scalars_keys()},
        {"texels", texels_keys()},
        {"image", image_keys()},
        {"tangents", tangents_keys()},
        {"mesh", mesh_keys()},
    };
}

const std::map<std::string, std::vector<Key>>& all_compare_keys() {
    static const std::map<std::string, std::vector<Key>> all = [] {
        std::map<std::string, std::vector<Key>> out;
        for (auto& [metric, own] : metric_keys()) {
            std::vector<Key> keys = common_compare_keys();
            keys.insert(keys.end(), own.begin(), own.end());
            out[metric] = keys;
        }
        return out;
    }();
    return all;
}

const char* type_name(Type t) {
    switch (t) {
        case T::number:
            return "a number";
        case T::integer:
            return "a whole number";
        case T::boolean:
            return "true or false";
        case T::string:
            return "a string";
        case T::strings:
            return "an array of strings";
        case T::object:
            return "an object";
        case T::array:
            return "an array";
    }
    return "?";
}

bool has_type(const nlohmann::json& v, Type t) {
    switch (t) {
        case T::number:
            return v.is_number();
        case T::integer:
            return v.is_number_integer() ||
                   (v.is_number_float() && v.get<double>() == std::floor(v.get<double>()));
        case T::boolean:
            return v.is_boolean();
        case T::string:
            return v.is_string();
        case T::strings:
            return v.is_array() && std::all_of(v.begin(), v.end(), [](const nlohmann::json& e) {
                       return e.is_string();
                   });
        case T::object:
            return v.is_object();
        case T::array:
            return v.is_array();
    }
    return false;
}

std::string joined(const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
    return out;
}

std::string names_of(const std::vector<Key>& keys) {
    std::vector<std::string> names;
    for (const Key& k : keys) names.push_back(k.name);
    return joined(names);
}

}  // namespace

const std::vector<Key>& rubric_keys() {
    static const std::vector<Key> keys = {
        {"lab", T::string, "", "the lab's folder name (NN-topic), as the file's name"},
        {"about", T::string, "", "what the rubric's thresholds rest on, for its readers"},
        required("tests", T::array, "the tests, in the report's order"),
    };
    return keys;
}

const std::vector<Key>& test_keys() {
    static const std::vector<Key> keys = {
        required("name", T::string, "starts with the task ID (L02.T2 ...); unique in the rubric"),
        required("points", T::number, "0 or more"),
        required("quantity", T::string,
                 "what the test's output is and whose code makes it, in the handout's words "
                 "(\"the heights of your brick_height (L02.T1)\"): a failure says it first"),
        choice("visibility", T::string, "visible", "who sees the test when",
               {"visible", "hidden", "after_due_date", "after_published"}),
        choice(
            "run_with", T::string, "submission",
            "whose code the probe runs (reference: the reference's code on the submission's data)",
            {"submission", "reference"}),
        {"about", T::string, "", "a note for the rubric's readers"},
        required("case", T::object, "what the probe computes (below)"),
        required("compare", T::object, "how its output is compared with the reference's (below)"),
    };
    return keys;
}

const std::vector<Key>& case_keys() {
    static const std::vector<Key> keys = {
        required("kind", T::string, "the probe's case (scenes/NN-topic/probe.cpp)"),
        {"params", T::object, "{}", "the case's parameters, as that probe reads them"},
        {"inputs", T::object, "{}",
         "outputs of other tests given to the case, by the name the scene reads (below)"},
        {"student_files", T::array, "[]",
         "with run_with reference: these run-time files of the lab (shaders) are the submission's, "
         "the others the reference's (a test of one shader alone)"},
        {"cpu_seconds", T::number, "10", "the probe's CPU limit"},
        {"wall_seconds", T::number, "20", "the probe's wall-clock limit"},
    };
    return keys;
}

const std::vector<Key>& input_keys() {
    static const std::vector<Key> keys = {
        required("from", T::string, "whose run of that test", {"reference", "submission"}),
        required("test", T::string, "a test of this rubric"),
        required("output", T::string, "that test's output"),
    };
    return keys;
}

const std::vector<Key>* cause_keys(const std::string& metric) {
    static const std::map<std::string, std::vector<Key>> keys = {
        {"tangents",
         {{"nonfinite", T::string, "a degenerate triangle not skipped, or a normalize() of a zero vector",
           "the cause named when tangents are NaN or infinite"},
          {"nonfinite_raw", T::string, "a degenerate triangle not skipped",
           "the cause named when raw directions (unit false) are NaN or infinite"},
          {"zero", T::string, "", "the cause named when tangents are zero where the reference's are not (none: the finding alone)"},
          {"negated", T::string, "a sign flipped: the determinant, the order of the edges, or T along -s",
           "the cause named when the tangents are the reference's negated"},
          {"swapped", T::string, "the tangent is the reference's bitangent (sdir and tdir exchanged?)",
           "the cause named when T and B are swapped"},
          {"not_orthogonal", T::string, "Gram-Schmidt missing, T = t - n (n . t)",
           "the cause named when the tangents are not orthogonal to N"},
          {"normals_differ", T::string, "fix the normals first",
           "the cause named when the tangents are not orthogonal to normals that are not the reference's"},
          {"not_unit", T::string, "normalize missing", "the cause named when the tangents are not unit length"},
          {"wrong_length", T::string, "the 1 / det factor, or each triangle's direction normalized before adding?",
           "the cause named when the directions are right and the lengths are not"},
          {"w_always_plus", T::string, "w = +1 where the reference has -1 (is w computed at all?)",
           "the cause named when w is +1 wherever the handedness is flipped"},
          {"w_reversed", T::string, "w = -1 where the reference has +1 (the sign test reversed?)",
           "the cause named when w is -1 wherever the handedness is flipped"},
          {"w_not_pm1", T::string, "w must be +1 or -1 (the handedness)",
           "the cause named when w is not +1 or -1"}}},
        {"image",
         {{"lit_facing_away", T::string,
           "the diffuse term max(N.L, 0) and the specular term must be 0 where the surface faces away from the light",
           "the cause named when yours is lit where the reference shows the ambient term alone"},
          {"ambient", T::string, "is the ambient term added as given?",
           "the cause named when the pictures differ where the reference shows the ambient term alone"},
          {"unlit", T::string, "N.L is 0 or below there in yours: the normal N or the light vector L points the wrong way (or is zero)",
           "the cause named when yours is unlit where the reference is lit"},
          {"highlights", T::string, "the specular term (the half-angle vector H, max(N.H, 0), its exponent)",
           "the cause named when the pictures differ in the highlights"},
          {"outline", T::string, "its shape (the positions, the triangles, the vertex shader's gl_Position), not its lighting",
           "the cause named when the pictures differ at the object's outline"}}},
    };
    const auto it = keys.find(metric);
    return it == keys.end() ? nullptr : &it->second;
}

const std::vector<Key>& distinctive_input_keys() {
    static const std::vector<Key> keys = {
        required("baseline", T::string,
                 "the test of this rubric rendering the same view with the usual input"),
        required("input", T::string,
                 "the input, in the student's words (\"the normal map (u_normal_map)\")"),
        required("with", T::string, "what it is replaced with (\"a 2x2 cube map\")"),
    };
    return keys;
}

const std::vector<Key>* compare_keys(const std::string& metric) {
    const auto& all = all_compare_keys();
    const auto it = all.find(metric);
    return it == all.end() ? nullptr : &it->second;
}

const std::vector<std::string>& metrics() {
    static const std::vector<std::string> names = {"vectors", "scalars",  "texels",
                                                   "image",   "tangents", "mesh"};
    return names;
}

std::string fault(const nlohmann::json& o, const std::vector<Key>& keys, const std::string& at,
                  const std::string& owner) {
    for (const auto& item : o.items()) {
        const std::string name = item.key();  // a plain variable: clang (C++17) captures no structured binding
        const bool known =
            std::any_of(keys.begin(), keys.end(), [&](const Key& k) { return name == k.name; });
        if (!known)
            return at + " has an unknown key '" + name + "' (" + owner +
                   " knows: " + names_of(keys) + "); fix the spelling or remove it";
    }
    const std::string prefix =
        at.rfind("the ", 0) == 0 ? "" : at + ".";  // "the test": its keys bare
    for (const Key& k : keys) {
        if (!o.contains(k.name)) {
            if (k.required) return prefix + "\"" + k.name + "\" is missing";
            continue;
        }
        const nlohmann::json& v = o.at(k.name);
        if (!has_type(v, k.type))
            return prefix + "\"" + k.name + "\" must be " + type_name(k.type) + ", not " +
                   (v.is_number() ? "a fraction" : v.type_name());
        if (k.values.empty()) continue;
        const std::vector<nlohmann::json> given = k.type == T::strings
                                                      ? v.get<std::vector<nlohmann::json>>()
                                                      : std::vector<nlohmann::json>{v};
        for (const nlohmann::json& g : given)
            if (std::find(k.values.begin(), k.values.end(), g.get<std::string>()) == k.values.end())
                return prefix + k.name + " '" + g.get<std::string>() + "' is not one of " +
                       joined(k.values);
    }
    return "";
}

std::string note_fault(const nlohmann::json& o, const std::vector<Key>& keys) {
    std::vector<std::string> thresholds;
    for (const Key& k : keys)
        if (k.threshold && o.contains(k.name)) thresholds.push_back(k.name);
    if (thresholds.empty()) return "";
    if (o.contains("tolerance_note") && o.at("tolerance_note").is_string() &&
        o.at("tolerance_note").get<std::string>().find_first_not_of(" \t\n") != std::string::npos)
        return "";
    return "compare gives the threshold" + std::string(thresholds.size() > 1 ? "s " : " ") +
           joined(thresholds) + " but no tolerance_note: add a \"tolerance_note\" saying what " +
           (thresholds.size() > 1 ? "they absorb" : "it absorbs") +
           " and where the number came from (a measurement, docs/grader.md \"Calibration\", or "
           "\"inherited; not re-measured\")";
}

std::string markdown() {
    std::ostringstream s;
    s << "| where | key | value (default) | what it is |\n|---|---|---|---|\n";
    auto part = [&](const std::string& where, const std::vector<Key>& keys) {
        for (const Key& k : keys) {
            s << "| " << where << " | `" << k.name << "` | " << type_name(k.type);
            if (k.required)
                s << ", required";
            else if (*k.default_value)
                s << " (" << k.default_value << ")";
            if (!k.values.empty()) {
                s << ": ";
                for (std::size_t i = 0; i < k.values.size(); ++i)
                    s << (i ? ", " : "") << "`" << k.values[i] << "`";
            }
            if (k.threshold) s << "; **threshold**";
            s << " | " << k.what << " |\n";
        }
    };
    part("the rubric", rubric_keys());
    part("a test", test_keys());
    part("`case`", case_keys());
    part("`case.inputs.NAME`", input_keys());
    part("`compare`, every metric", common_compare_keys());
    for (const std::string& metric : metrics()) {
        const auto own = metric_keys().at(metric);
        part("`compare`, `" + metric + "`", own);
    }
    part("`compare.distinctive_input`", distinctive_input_keys());
    part("`compare.causes`, `tangents`", *cause_keys("tangents"));
    part("`compare.causes`, `image`", *cause_keys("image"));
    return s.str();
}

}  // namespace grader::rubric_schema
