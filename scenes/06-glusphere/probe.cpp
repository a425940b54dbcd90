// Lab 06's probe: what the grader asks of the lab's code (see grader/probe/probe.hpp). The sphere
// cases build SphereArgs themselves from valid arguments, so L06.T2-T4 do not hang on L06.T1.
#include <cmath>
#include <limits>

#include "framework/error.hpp"
#include "framework/meshio.hpp"
#include "grader/probe/draw.hpp"
#include "grader/probe/probe.hpp"
#include "lab06.hpp"

namespace {

lab06::SphereArgs valid_args(const nlohmann::json& p) {
    lab06::SphereArgs a;
    a.radius = p.value("radius", 1.0);
    a.slices = p.value("slices", 32);
    a.stacks = p.value("stacks", 16);
    if (a.slices < 2 || a.stacks < 1 || a.radius < 0 || a.slices > lab06::kGluMaxCount || a.stacks > lab06::kGluMaxCount)
        throw bumplab::Error("lab 06 probe: a sphere case needs valid gluSphere arguments");
    return a;
}

// Per vertex: 0 north pole (j = 0), 1 south pole (j = stacks), 2 seam (i = 0 or slices), 3 the rest.
std::vector<float> vertex_groups(const lab06::SphereArgs& a) {
    std::vector<float> g;
    for (int j = 0; j <= a.stacks; ++j)
        for (int i = 0; i <= a.slices; ++i)
            g.push_back(j == 0 ? 0.0f : j == a.stacks ? 1.0f : i == 0 || i == a.slices ? 2.0f : 3.0f);
    return g;
}

// A mesh of `n` frames with known tangents: random unit normals, tangents perpendicular to them.
bumplab::Mesh random_frames(probe::Draw& draw, int n) {
    bumplab::Mesh m;
    for (int k = 0; k < n; ++k) {
        glm::vec3 nv, t;
        do nv = draw.direction(), t = draw.direction();
        while (glm::length(glm::cross(nv, t)) < 0.1f);
        t = glm::normalize(t - nv * glm::dot(nv, t));
        m.positions.emplace_back(float(k), 0.0f, 0.0f);
        m.normals.push_back(nv);
        m.tangents.emplace_back(t, k % 3 == 0 ? -1.0f : 1.0f);
    }
    return m;
}

}  // namespace

void lab_probe(const probe::Case& c, probe::Writer& out) {
    const auto& p = c.params;
    if (c.kind == "args") {  // L06.T1: GLU's answer to each (radius, slices, stacks)
        std::vector<float> got;
        for (const auto& call : p.at("calls")) {
            const lab06::SphereArgs a = lab06::sphere_args(call.at(0).get<double>(), call.at(1).get<int>(), call.at(2).get<int>());
            got.insert(got.end(), {float(a.radius), float(a.slices), float(a.stacks), float(a.error)});
        }
        out.floats("args", got, 4);
    } else if (c.kind == "sphere") {  // L06.T2-T4: the whole mesh, analytic tangents
        const lab06::SphereArgs a = valid_args(p);
        const bumplab::Mesh m = lab06::sphere_mesh(a);
        out.mesh("sphere", m);
        out.floats("sphere.args", {float(a.radius), float(a.slices), float(a.stacks), float(a.error)}, 4);
        out.floats("sphere.groups", vertex_groups(a), 1);
    } else if (c.kind == "differences") {  // L06.T5 on frames of known angles
        probe::Draw draw(p.value("seed", 1u));
        const bumplab::Mesh a = random_frames(draw, 60);
        bumplab::Mesh b = a;
        for (std::size_t k = 0; k < b.tangents.size(); ++k) {
            const glm::vec3 n = b.normals[k], t(b.tangents[k]);
            const glm::vec3 bt = glm::cross(n, t);
            // Tangent k turned about n by k * 3 degrees (0 to 177); every 7th has w flipped,
            // every 11th is zero, every 13th NaN; the normal of every 5th tilted by 20 degrees.
            const float ang = glm::radians(3.0f * float(k));
            glm::vec3 t2 = std::cos(ang) * t + std::sin(ang) * bt;
            float w = b.tangents[k].w;
            if (k % 7 == 3) w = -w;
            if (k % 11 == 5) t2 = glm::vec3(0.0f);
            if (k % 13 == 6) t2 = glm::vec3(std::nanf(""));
            // "one_component": the 13th ones are non-finite in one component only (x, y, z in
            // turn; NaN, then infinity), so a finiteness test must look at all three.
            if (k % 13 == 6 && p.value("one_component", false)) {
                t2 = std::cos(ang) * t + std::sin(ang) * bt;
                t2[int(k / 13) % 3] = k < 40 ? std::nanf("") : std::numeric_limits<float>::infinity();
            }
            if (k % 5 == 4) {
                const float tilt = glm::radians(20.0f);
                b.normals[k] = std::cos(tilt) * n + std::sin(tilt) * t;
            }
            b.tangents[k] = glm::vec4(t2, w);
        }
        // "incomplete": only meshes without a normal or a tangent for every vertex (below), so
        // that code indexing past them fails that test alone.
        if (p.value("incomplete", false)) {
            const auto without = [](bumplab::Mesh m, bool normals) {
                if (normals) m.normals.pop_back();
                else m.tangents.pop_back();
                return m;
            };
            // lab06.hpp: an empty result; one normal or one tangent short, in either mesh. First
            // the complete pair's size, so that code returning nothing at all (the stub) fails.
            out.floats("sizes", {float(lab06::frame_angle_differences(a, b).size()),
                                 float(lab06::frame_angle_differences(a, without(b, true)).size()),
                                 float(lab06::frame_angle_differences(a, without(b, false)).size()),
                                 float(lab06::frame_angle_differences(without(a, true), b).size()),
                                 float(lab06::frame_angle_differences(without(a, false), b).size())}, 1);
            return;
        }
        // "reversed": the two meshes the other way round, so that the zero and non-finite
        // tangents are the first mesh's ("in either mesh", lab06.hpp).
        const bool reversed = p.value("reversed", false);
        const std::vector<float> d = reversed ? lab06::frame_angle_differences(b, a) : lab06::frame_angle_differences(a, b);
        out.floats("differences", d, 1);
        bumplab::Mesh shorter = b;
        shorter.positions.pop_back(), shorter.normals.pop_back(), shorter.tangents.pop_back();
        // The result's sizes: one per vertex for equal meshes, none for mismatched ones.
        out.floats("sizes", {float(d.size()), float(lab06::frame_angle_differences(a, shorter).size()),
                             float(lab06::frame_angle_differences(a, bumplab::Mesh{}).size())}, 1);
    } else if (c.kind == "lengyel") {
        // L06.T5 on a sphere: Lengyel's tangents (lab 05) against the analytic ones. The
        // sphere is the case's, or another tree's (input "mesh", a glTF file).
        const std::string given = c.inputs.count("mesh") ? c.inputs.at("mesh") : "";
        const bumplab::Mesh m = given.empty() ? lab06::sphere_mesh(valid_args(p)) : bumplab::read_mesh(given);
        const bumplab::Mesh l = lab06::with_lengyel_tangents(m);
        out.mesh("lengyel", l);
        out.floats("differences", lab06::frame_angle_differences(m, l), 1);
        out.floats("lengyel.groups", vertex_groups(valid_args(p)), 1);
    } else if (c.kind == "render") {
        probe::render_case(c, out);
    } else {
        throw bumplab::Error("lab 06 probe: unknown case kind '" + c.kind + "'");
    }
}
