#include "grader/outputs.hpp"

#include <cstring>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>
#include <stb_image.h>

#include "framework/error.hpp"
#include "framework/meshio.hpp"

namespace grader {

namespace fs = std::filesystem;

namespace {

bool safe_name(const std::string& f) {
    if (f.empty() || f.size() > 200 || f[0] == '.') return false;
    for (char c : f)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
    return true;
}

// One field of the manifest's "renderer", as text safe to show: printable ASCII, at most 160
// bytes. The probe ran the student's code, which could have written anything there.
std::string renderer_field(const nlohmann::json& r, const char* key) {
    if (!r.contains(key) || !r[key].is_string()) return "?";
    std::string out;
    for (char c : r[key].get<std::string>()) {
        if (out.size() >= 160) break;
        out += (c >= 32 && c < 127) ? c : '?';
    }
    return out;
}

const nlohmann::json& field(const nlohmann::json& e, const char* key) {
    if (!e.contains(key)) throw bumplab::Error(std::string("has no \"") + key + "\"");
    return e.at(key);
}

std::uint64_t whole_number(const nlohmann::json& e, const char* key, std::uint64_t max) {
    const nlohmann::json& v = field(e, key);
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > max)
        throw bumplab::Error(std::string("\"") + key + "\" is not a whole number from 0 to " + std::to_string(max));
    return v.get<std::uint64_t>();
}

// The mesh of a "gltf" output NAME from its arrays NAME.positions ... NAME.indices (the same
// manifest's f32 outputs, already read and checked).
bumplab::Mesh mesh_from_arrays(const std::string& name, const std::map<std::string, Output>& items) {
    auto array = [&](const char* part, int components) -> const Output& {
        const auto it = items.find(name + "." + part);
        if (it == items.end() || it->second.type != "f32" || it->second.components != components)
            throw bumplab::Error(std::string("its array '") + name + "." + part + "' (" + std::to_string(components) +
                                 " components) is missing");
        return it->second;
    };
    bumplab::Mesh m;
    const Output& p = array("positions", 3);
    const Output& n = array("normals", 3);
    const Output& uv = array("texcoords", 2);
    const Output& t = array("tangents", 4);
    const Output& ix = array("indices", 3);
    for (std::size_t i = 0; i < p.count; ++i) m.positions.emplace_back(p.data[3 * i], p.data[3 * i + 1], p.data[3 * i + 2]);
    for (std::size_t i = 0; i < n.count; ++i) m.normals.emplace_back(n.data[3 * i], n.data[3 * i + 1], n.data[3 * i + 2]);
    for (std::size_t i = 0; i < uv.count; ++i) m.texcoords.emplace_back(uv.data[2 * i], uv.data[2 * i + 1]);
    for (std::size_t i = 0; i < t.count; ++i)
        m.tangents.emplace_back(t.data[4 * i], t.data[4 * i + 1], t.data[4 * i + 2], t.data[4 * i + 3]);
    for (float v : ix.data) {
        if (!(v >= 0.0f && v < float(p.count) && v == std::floor(v)))
            throw bumplab::Error("an index is not a vertex number (" + std::to_string(v) + ")");
        m.indices.push_back(std::uint32_t(v));
    }
    const std::string bad = bumplab::validate_mesh(m, "the mesh");
    if (!bad.empty()) throw bumplab::Error(bad);
    // What it lacks, by name: a list of every part a mesh needs would name parts that are there.
    std::string lacks;
    const auto lack = [&](bool missing, const char* what) {
        if (missing) lacks += (lacks.empty() ? "" : ", ") + std::string(what);
    };
    lack(m.normals.size() != m.positions.size(), "a normal per vertex");
    lack(m.texcoords.size() != m.positions.size(), "a texture coordinate per vertex");
    lack(m.tangents.size() != m.positions.size(), "a tangent per vertex");
    lack(m.indices.empty(), "triangles");
    if (!lacks.empty()) throw bumplab::Error("the mesh lacks " + lacks);
    return m;
}

// The probe's manifest.json, parsed: present, at most 16 levels deep, JSON, with an "outputs"
// object of at most caps.outputs entries; else null, with out.error saying why.
std::optional<nlohmann::json> read_manifest(const fs::path& root, const std::string& sub, const untrusted::Caps& caps,
                                            ProbeOutputs& out) {
    std::optional<std::string> text;
    try {
        text = untrusted::read_if_present(root, sub + "/manifest.json", caps.manifest_bytes);
    } catch (const untrusted::Refused& e) {
        out.error = e.what();
        return std::nullopt;
    }
    if (!text) {
        out.error = "the probe wrote no manifest.json (did the code exit early?)";
        return std::nullopt;
    }
    // The parser keeps a stack of that depth: a megabyte of '[' is refused before it is parsed.
    if (bumplab::json_nesting(*text, 16) > 16) {
        out.error = "manifest.json nests its values more than 16 deep";
        return std::nullopt;
    }
    nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (j.is_discarded()) {
        out.error = "manifest.json is not valid JSON";
        return std::nullopt;
    }
    if (!j.is_object() || !j.contains("outputs") || !j["outputs"].is_object()) {
        out.error = "manifest.json has no \"outputs\" object";
        return std::nullopt;
    }
    if (j["outputs"].size() > caps.outputs) {
        out.error = "manifest.json lists " + std::to_string(j["outputs"].size()) + " outputs, more than the " +
                    std::to_string(caps.outputs) + " the grader reads";
        return std::nullopt;
    }
    return j;
}

// One case's outputs read one by one, each within the case's caps and the grading's; an
// output that breaks a rule throws Error, which read_outputs makes the case's error.
struct OutputReader {
    const fs::path& root;
    const std::string& sub;  // the run folder's out/, under root
    const untrusted::Caps& caps;
    std::set<std::string> files;  // each file once: one small PNG listed a thousand times is one image
    std::uint64_t data_bytes = 0, pixels = 0;

    // The grading's cap: what this case reads is added before it is read.
    void spend(std::uint64_t bytes) const {
        if (!caps.spent) return;
        if (caps.spent->fetch_add(bytes) + bytes > caps.grading_bytes)
            throw bumplab::Error("your code's outputs in this grading hold more than " +
                                 std::to_string(caps.grading_bytes >> 20) + " MiB together");
    }

    // The manifest's entry `e` of output `name`; a "gltf" output is only named (its mesh is
    // built from its arrays once all are read): `is_mesh` says so.
    Output read(const std::string& name, const nlohmann::json& e, bool& is_mesh) {
        if (!untrusted::is_clean_line(name) || name.size() > 200) throw bumplab::Error("the name is not plain text");
        if (!e.is_object()) throw bumplab::Error("is not an object");
        Output o;
        if (!field(e, "file").is_string() || !field(e, "type").is_string())
            throw bumplab::Error("\"file\" and \"type\" must be strings");
        const std::string file = e.at("file").get<std::string>();
        if (!safe_name(file)) throw bumplab::Error("file name '" + untrusted::line(file, 200) + "' is not allowed");
        if (!files.insert(file).second) throw bumplab::Error(file + " is listed twice");
        const std::string rel = sub + "/" + file;
        o.type = e.at("type").get<std::string>();
        is_mesh = false;
        if (o.type == "f32") {
            read_f32(o, e, file, rel);
        } else if (o.type == "png") {
            read_png(o, file, rel);
        } else if (o.type == "gltf") {
            is_mesh = true;  // built from its arrays; the file is not read
        } else {
            throw bumplab::Error("unknown type '" + untrusted::line(o.type, 40) + "'");
        }
        return o;
    }

    // An array of `count` elements of `components` floats, exactly as many bytes as that.
    void read_f32(Output& o, const nlohmann::json& e, const std::string& file, const std::string& rel) {
        o.components = int(whole_number(e, "components", 16));
        if (o.components < 1) throw bumplab::Error("bad component count");
        o.count = std::size_t(whole_number(e, "count", caps.data_bytes));
        const std::uint64_t want = std::uint64_t(o.count) * std::uint64_t(o.components) * sizeof(float);
        data_bytes += want;
        if (data_bytes > caps.data_bytes)
            throw bumplab::Error("the case's arrays hold more than " + std::to_string(caps.data_bytes >> 20) +
                                 " MiB together");
        spend(want);
        const std::string bytes = untrusted::read(root, rel, std::size_t(want));
        if (bytes.size() != want)
            throw bumplab::Error(file + " has " + std::to_string(bytes.size()) + " bytes, the manifest says " +
                                 std::to_string(want) + " (truncated?)");
        o.data.resize(o.count * std::size_t(o.components));
        if (want) std::memcpy(o.data.data(), bytes.data(), bytes.size());
    }

    // A PNG, its size read from its header before it is decoded (as RGB).
    void read_png(Output& o, const std::string& file, const std::string& rel) {
        const std::string bytes = untrusted::read(root, rel, std::size_t(caps.png_bytes));
        int w = 0, h = 0, c = 0;
        const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
        if (!stbi_info_from_memory(b, int(bytes.size()), &w, &h, &c)) throw bumplab::Error(file + " is not a PNG");
        if (w > caps.image_side || h > caps.image_side)
            throw bumplab::Error(file + " is larger than " + std::to_string(caps.image_side) + " pixels a side");
        pixels += std::uint64_t(w) * std::uint64_t(h);
        if (pixels > caps.pixels)
            throw bumplab::Error("the case's images hold more than " + std::to_string(caps.pixels >> 20) +
                                 " Mpixels together");
        spend(std::uint64_t(w) * std::uint64_t(h) * 3);
        o.image = bumplab::decode_png(b, bytes.size(), file, 3);
        o.path = (root / rel).string();
        o.count = std::size_t(w) * std::size_t(h);
        o.components = 3;
    }
};

}  // namespace

ProbeOutputs read_outputs(const std::string& dir, const untrusted::Caps& caps) {
    ProbeOutputs out;
    const fs::path root = fs::path(dir).parent_path();
    const std::string sub = fs::path(dir).filename().string();
    const std::optional<nlohmann::json> j = read_manifest(root, sub, caps, out);
    if (!j) return out;
    if (j->contains("renderer") && (*j)["renderer"].is_object()) {
        const nlohmann::json& r = (*j)["renderer"];
        out.renderer = renderer_field(r, "backend") + ", " + renderer_field(r, "renderer") + ", GL " +
                       renderer_field(r, "version");
    }
    OutputReader reader{root, sub, caps, {}, 0, 0};
    std::vector<std::string> meshes;
    for (const auto& [name, e] : (*j)["outputs"].items()) {
        try {
            bool is_mesh = false;
            Output o = reader.read(name, e, is_mesh);
            if (is_mesh) meshes.push_back(name);
            out.items.emplace(name, std::move(o));
        } catch (const std::exception& ex) {
            // The decoder's words may quote the file's bytes (a PNG chunk's type): cleaned.
            out.error = "output '" + untrusted::line(name, 200) + "': " + untrusted::line(ex.what(), 600);
            out.items.clear();
            return out;
        }
    }
    for (const std::string& name : meshes) {
        if (!out.items.count(name + ".positions")) continue;  // data that kept no arrays (shipped): no mesh
        try {
            Output& o = out.items.at(name);
            o.mesh = mesh_from_arrays(name, out.items);
            o.encoded = bumplab::encode_gltf(*o.mesh, name);  // refuses what glTF cannot hold (w not +-1)
        } catch (const std::exception& ex) {
            out.error = "output '" + name + "': " + untrusted::line(ex.what(), 600);
            out.items.clear();
            return out;
        }
    }
    return out;
}

std::string why_no_mesh(const std::string& name, const std::map<std::string, Output>& items) {
    if (!items.count(name + ".positions")) return "";
    try {
        bumplab::encode_gltf(mesh_from_arrays(name, items), name);
        return "";
    } catch (const std::exception& e) {
        return untrusted::line(e.what(), 300);
    }
}

void write_input(const Output& o, const std::string& path) {
    if (o.type == "f32") bumplab::write_file_atomic(path, o.data.data(), o.data.size() * sizeof(float));
    else if (o.type == "png") bumplab::write_png(path, o.image, bumplab::PngSpeed::fast);
    else if (o.type == "gltf" && o.mesh) bumplab::write_file_atomic(path, o.encoded.data(), o.encoded.size());
    else throw bumplab::Error("output of type '" + o.type + "' cannot be given to another run");
}

bool same_values(const Output& a, const Output& b) {
    if (a.type != b.type) return false;
    auto same = [](const auto& x, const auto& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    if (a.type == "f32") return a.count == b.count && a.components == b.components && same(a.data, b.data);
    if (a.type == "png")
        return a.image.width == b.image.width && a.image.height == b.image.height &&
               a.image.channels == b.image.channels && same(a.image.pixels, b.image.pixels);
    if (a.type == "gltf") {
        if (!a.mesh || !b.mesh) return false;
        const bumplab::Mesh &m = *a.mesh, &n = *b.mesh;
        return same(m.positions, n.positions) && same(m.normals, n.normals) && same(m.texcoords, n.texcoords) &&
               same(m.tangents, n.tangents) && same(m.indices, n.indices);
    }
    return false;
}

}  // namespace grader
