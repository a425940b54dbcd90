#include "grader/outputs.hpp"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <stb_image.h>

#include "framework/error.hpp"

namespace grader {

namespace fs = std::filesystem;

static bool safe_name(const std::string& f) {
    if (f.empty() || f.size() > 200 || f[0] == '.') return false;
    for (char c : f)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
    return true;
}

// One field of the manifest's "renderer", as text safe to show: printable ASCII, at most 160
// bytes. The probe ran the student's code, which could have written anything there.
static std::string renderer_field(const nlohmann::json& r, const char* key) {
    if (!r.contains(key) || !r[key].is_string()) return "?";
    std::string out;
    for (char c : r[key].get<std::string>()) {
        if (out.size() >= 160) break;
        out += (c >= 32 && c < 127) ? c : '?';
    }
    return out;
}

ProbeOutputs read_outputs(const std::string& dir) {
    ProbeOutputs out;
    const fs::path manifest = fs::path(dir) / "manifest.json";
    std::error_code ec;
    if (!fs::is_regular_file(fs::symlink_status(manifest, ec))) {
        out.error = "the probe wrote no manifest.json (did the code exit early?)";
        return out;
    }
    if (fs::file_size(manifest, ec) > (1u << 20)) {
        out.error = "manifest.json is larger than 1 MiB";
        return out;
    }
    nlohmann::json j;
    try {
        std::ifstream in(manifest);
        j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
        out.error = std::string("manifest.json is not valid JSON: ") + e.what();
        return out;
    }
    if (!j.is_object() || !j.contains("outputs") || !j["outputs"].is_object()) {
        out.error = "manifest.json has no \"outputs\" object";
        return out;
    }
    if (j.contains("renderer") && j["renderer"].is_object()) {
        const nlohmann::json& r = j["renderer"];
        out.renderer = renderer_field(r, "backend") + ", " + renderer_field(r, "renderer") + ", GL " +
                       renderer_field(r, "version");
    }
    for (const auto& [name, e] : j["outputs"].items()) {
        try {
            Output o;
            const std::string file = e.at("file").get<std::string>();
            if (!safe_name(file)) throw bumplab::Error("file name '" + file + "' is not allowed");
            const fs::path path = fs::path(dir) / file;
            if (!fs::is_regular_file(fs::symlink_status(path)))
                throw bumplab::Error(file + " is missing or not a regular file");
            o.type = e.at("type").get<std::string>();
            if (o.type == "f32") {
                o.count = e.at("count").get<std::size_t>();
                o.components = e.at("components").get<int>();
                if (o.components < 1 || o.components > 16) throw bumplab::Error("bad component count");
                const std::uintmax_t want = std::uintmax_t(o.count) * o.components * sizeof(float);
                const std::uintmax_t have = fs::file_size(path);
                if (want > (256u << 20)) throw bumplab::Error(file + " is larger than 256 MiB");
                if (have != want)
                    throw bumplab::Error(file + " has " + std::to_string(have) + " bytes, the manifest says " +
                                         std::to_string(want) + " (truncated?)");
                o.data.resize(o.count * o.components);
                std::ifstream in(path, std::ios::binary);
                in.read(reinterpret_cast<char*>(o.data.data()), std::streamsize(want));
                if (!in) throw bumplab::Error(file + ": read failed");
            } else if (o.type == "png") {
                int w = 0, h = 0, c = 0;
                if (!stbi_info(path.c_str(), &w, &h, &c)) throw bumplab::Error(file + " is not a PNG");
                if (w > 8192 || h > 8192) throw bumplab::Error(file + " is larger than 8192 x 8192");
                o.image = bumplab::read_png(path.string(), 3);
                o.path = path.string();
                o.count = std::size_t(w) * h;
                o.components = 3;
            } else if (o.type == "gltf") {
                // Passed on as a file to another probe (which parses it in its own sandbox).
                if (fs::file_size(path) > (256u << 20)) throw bumplab::Error(file + " is larger than 256 MiB");
            } else {
                throw bumplab::Error("unknown type '" + o.type + "'");
            }
            out.items.emplace(name, std::move(o));
        } catch (const std::exception& ex) {
            out.error = "output '" + name + "': " + ex.what();
            return out;
        }
    }
    return out;
}

}  // namespace grader
