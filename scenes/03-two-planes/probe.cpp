// Lab 03's probe: what the grader asks of the lab's code (see grader/probe/probe.hpp).
//
// Case kinds:
//   frames       L03.T1: bitangent(N, T) of the four planes and of random orthonormal frames
//   rotations    L03.T2: object_to_tangent(T, B, N) of exact frames, as its rows and applied to
//                vectors; the floor's light L' = (Lx, -Lz, Ly) on its own
//   planes       the scene's four rotations, built as the scene builds them (the student's B
//                and matrix): "rotations", 4 x 9 floats in GLM's column order, which a render
//                case of another tree takes as its input "rotations" (scene.cpp)
//   render       the scene (probe::render_case); "flat_normal_map": true, a flat normal map
//                in place of the bricks'
#include <cmath>

#include "common/common.hpp"
#include "framework/error.hpp"
#include "grader/probe/draw.hpp"
#include "grader/probe/probe.hpp"
#include "lab03.hpp"

namespace {

struct Frame {
    glm::vec3 t, b, n;
};

// Orthonormal right-handed frames turned every way: N uniform on the sphere, T uniform in
// the plane perpendicular to N, B = N x T computed here in double precision.
std::vector<Frame> random_frames(unsigned seed, int count) {
    probe::Draw draw(seed);
    std::vector<Frame> out;
    while (int(out.size()) < count) {
        const glm::dvec3 nn(draw.direction());
        const glm::dvec3 a(draw.direction());
        const glm::dvec3 ta = a - nn * glm::dot(nn, a);
        if (glm::length(ta) < 1e-3) continue;
        const glm::dvec3 t = glm::normalize(ta);
        out.push_back({glm::vec3(t), glm::vec3(glm::cross(nn, t)), glm::vec3(nn)});
    }
    return out;
}

std::vector<glm::vec3> random_vectors(unsigned seed, int count, double scale) {
    probe::Draw draw(seed);
    std::vector<glm::vec3> v(count);
    for (auto& x : v) x = draw.uniform3(float(-scale), float(scale));
    return v;
}

// The four planes' frames, exactly.
std::vector<Frame> plane_frames() {
    std::vector<Frame> out;
    for (const lab03::Plane& p : lab03::kPlanes) out.push_back({p.tangent, glm::cross(p.normal, p.tangent), p.normal});
    return out;
}

}  // namespace

void lab_probe(const probe::Case& c, probe::Writer& out) {
    const unsigned seed = c.params.value("seed", 1u);
    const int count = c.params.value("count", 200);
    if (c.kind == "frames") {  // L03.T1
        std::vector<Frame> frames = plane_frames();
        for (const Frame& f : random_frames(seed, count)) frames.push_back(f);
        std::vector<glm::vec3> b;
        for (const Frame& f : frames) b.push_back(lab03::bitangent(f.n, f.t));
        out.vec3s("bitangents", b);
    } else if (c.kind == "rotations") {  // L03.T2, on exact frames (the probe's own B)
        std::vector<Frame> frames = plane_frames();
        for (const Frame& f : random_frames(seed, count)) frames.push_back(f);
        const std::vector<glm::vec3> vs = random_vectors(seed + 1000, int(frames.size()), 10.0);
        std::vector<glm::vec3> rows, applied;
        for (std::size_t i = 0; i < frames.size(); ++i) {
            const glm::mat3 r = lab03::object_to_tangent(frames[i].t, frames[i].b, frames[i].n);
            for (int k = 0; k < 3; ++k) rows.emplace_back(r[0][k], r[1][k], r[2][k]);  // row k
            applied.push_back(r * vs[i]);
        }
        out.vec3s("rows", rows);
        out.vec3s("applied", applied);
        // The slide's floor: lights all around it, rotated by the floor's matrix.
        const Frame floor = plane_frames()[0];
        const glm::mat3 rf = lab03::object_to_tangent(floor.t, floor.b, floor.n);
        std::vector<glm::vec3> lights;
        for (const glm::vec3& l : random_vectors(seed + 2000, count, 10.0)) lights.push_back(rf * l);
        out.vec3s("floor_light", lights);
    } else if (c.kind == "planes") {  // the scene's rotations: the student's B and matrix
        // turn_deg: each plane's tangent turned about its normal first (a render input whose
        // frames differ from the planes' own, so that a shader must use the ones it is given).
        const float turn = glm::radians(float(c.params.value("turn_deg", 0.0)));
        std::vector<float> m;
        for (const lab03::Plane& p : lab03::kPlanes) {
            const glm::vec3 t = std::cos(turn) * p.tangent + std::sin(turn) * glm::cross(p.normal, p.tangent);
            const glm::mat3 r = lab03::object_to_tangent(t, lab03::bitangent(p.normal, t), p.normal);
            for (int col = 0; col < 3; ++col)
                for (int row = 0; row < 3; ++row) m.push_back(r[col][row]);
        }
        out.floats("rotations", m, 9);
    } else if (c.kind == "render") {
        // "flat_normal_map": true: the render uses a flat normal map (scenes/common, every
        // texel (128, 128, 255)) in place of the bricks', written beside the outputs.
        if (!c.params.value("flat_normal_map", false)) return probe::render_case(c, out);
        probe::Case with_map = c;
        with_map.inputs["normal_map"] = out.dir() + "/given-normal-map.png";
        bumplab::write_png(with_map.inputs["normal_map"], common::flat_normal_map_image(64));
        probe::render_case(with_map, out);
    } else {
        throw bumplab::Error("lab 03 probe: unknown case kind '" + c.kind + "'");
    }
}
