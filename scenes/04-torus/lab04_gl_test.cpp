// Lab 04 tests on OSMesa: the torus drawn with the tree's mesh and shaders, held pixel by pixel
// against the exact torus's lighting, which the test computes by tracing each pixel's ray to
// the surface (no mesh: the torus's distance function).
#include <doctest/doctest.h>

#include <cmath>
#include <optional>

#include "common/common.hpp"
#include "framework/context.hpp"
#include "framework/framebuffer.hpp"
#include "framework/gpu_mesh.hpp"
#include "framework/shader.hpp"
#include "lab04.hpp"
#include "lab_test.hpp"

namespace {

constexpr int kSize = 200;
constexpr double kPi2 = 6.283185307179586;
// A fine grid, so that the flat triangles stay close to the exact torus the test traces.
const std::vector<std::pair<std::string, double>> kFine = {{"sides", 64}, {"rings", 128}};

// The exact torus seen through the centre of pixel (px, py) (rows top-down) by the scene's
// default camera: the surface point, its (s, t), and its frame.
struct Hit {
    glm::dvec3 p, n, t, b;  // position, outward normal, T = unit dP/ds, B = N x T
    double s, tt;
};
std::optional<Hit> hit_torus(int px, int py) {
    static const bumplab::OrbitCamera cam = make_lab_scene()->defaults().camera;
    static const glm::dmat4 inv = glm::inverse(glm::dmat4(cam.projection(1.0f) * cam.view()));
    const double M = 6, N = 2;
    const double nx = 2.0 * (px + 0.5) / kSize - 1.0, ny = 1.0 - 2.0 * (py + 0.5) / kSize;
    const glm::dvec4 a = inv * glm::dvec4(nx, ny, -1, 1), b = inv * glm::dvec4(nx, ny, 1, 1);
    const glm::dvec3 o = glm::dvec3(a) / a.w, d = glm::normalize(glm::dvec3(b) / b.w - o);
    // Sphere tracing: the distance to the torus is |(|p.xy| - M, p.z)| - N.
    const auto dist = [&](glm::dvec3 p) { return std::hypot(std::hypot(p.x, p.y) - M, p.z) - N; };
    double t = 0;
    for (int i = 0; i < 200 && t < 100; ++i) {
        const double e = dist(o + t * d);
        if (e < 1e-9) break;
        t += e;
    }
    if (t >= 100 || dist(o + t * d) > 1e-6) return std::nullopt;
    Hit h;
    h.p = o + t * d;
    const double s = std::atan2(h.p.y, h.p.x), tt = std::atan2(h.p.z, std::hypot(h.p.x, h.p.y) - M);
    h.n = {std::cos(s) * std::cos(tt), std::sin(s) * std::cos(tt), std::sin(tt)};
    // Near the silhouette the flat triangles and the exact surface part ways: skip it.
    if (-glm::dot(d, h.n) < 0.3) return std::nullopt;
    h.t = {-std::sin(s), std::cos(s), 0};
    h.b = glm::cross(h.n, h.t);
    h.s = s / kPi2 + (s < 0 ? 1 : 0);
    h.tt = tt / kPi2 + (tt < 0 ? 1 : 0);
    return h;
}

// The smooth (unbumped) torus's colour at a hit, with the lab's light, in object space.
glm::dvec3 flat_color(const Hit& h, bool specular) {
    static const glm::dvec3 eye = make_lab_scene()->defaults().camera.eye();
    const glm::dvec3 L = glm::normalize(glm::dvec3(lab04::kLightPosition) - h.p);
    const glm::dvec3 E = glm::normalize(eye - h.p), H = glm::normalize(L + E);
    const double diffuse = std::max(glm::dot(h.n, L), 0.0);
    const double spec = diffuse > 0 ? std::pow(std::max(glm::dot(h.n, H), 0.0), 8.0) : 0.0;
    return glm::dvec3(lab04::kAmbient) + glm::dvec3(lab04::kDiffuse) * diffuse +
           (specular ? glm::dvec3(lab04::kSpecular) * spec : glm::dvec3(0));
}

// The largest and the mean byte difference between the render and `expected` over the
// torus's pixels, and how many pixels were compared.
struct Diff {
    int worst = 0;
    double mean = 0;
    int count = 0;
};
template <class Expected>
Diff compare(const bumplab::Image& img, Expected expected) {
    Diff r;
    double sum = 0;
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
            const auto hit = hit_torus(px, py);
            if (!hit) continue;
            const glm::dvec3 c = glm::clamp(expected(*hit), 0.0, 1.0) * 255.0;
            int d = 0;
            for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(img.at(px, py)[k]) - int(std::lround(c[k]))));
            r.worst = std::max(r.worst, d);
            sum += d;
            ++r.count;
        }
    r.mean = r.count ? sum / r.count : 0;
    MESSAGE("largest difference " << r.worst << "/255, mean " << r.mean << " over " << r.count << " pixels");
    return r;
}

// The exact torus against the 64 x 128 grid's flat triangles (their positions and the
// interpolated per-vertex frames), plus float rounding: measured with the reference on
// llvmpipe (Mesa 22.3) at most 1/255 (light vector) and 2/255 (lit), mean 0.19 and 0.40. The
// transposed rotation (measured) is off by 240/255, mean 88, in the light-vector view.
constexpr int kWorst = 3;
constexpr double kMean = 1.0;

}  // namespace

TEST_CASE("L04.T6 the light vector reaches the fragments in the torus's tangent space") {
    const bumplab::Image img = labtest::render(kSize, kSize, 0.0, {{"light_vector", true}}, kFine);
    const Diff d = compare(img, [](const Hit& h) {
        const glm::dvec3 l = glm::dvec3(lab04::kLightPosition) - h.p;
        return glm::normalize(glm::dvec3(glm::dot(h.t, l), glm::dot(h.b, l), glm::dot(h.n, l))) * 0.5 + 0.5;
    });
    REQUIRE(d.count > 10000);
    CHECK(d.worst <= kWorst);
    CHECK(d.mean <= kMean);
}

TEST_CASE("L04.T6 the vertex shader takes the bitangent's sign from the tangent's w") {
    // A square facing the camera whose vertices carry a tilted frame, N = (0, 0.6, 0.8) and
    // T = (1, 0, 0), with w = +1 and then w = -1 (a mirrored texture, as lab 05's meshes have).
    auto gl = bumplab::create_offscreen_context();
    bumplab::Shader shader = bumplab::Shader::from_files(labtest::lab_dir() + "/torus.vert",
                                                         labtest::lab_dir() + "/torus.frag");
    const glm::vec3 n(0, 0.6f, 0.8f), t(1, 0, 0), light(0.3f, 0.8f, 1.5f);
    for (const float w : {1.0f, -1.0f}) {
        CAPTURE(w);
        bumplab::Mesh quad = bumplab::make_grid({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 1, 1);
        for (auto& v : quad.normals) v = n;
        for (auto& v : quad.tangents) v = glm::vec4(t, w);
        bumplab::GpuMesh mesh(quad);
        const int size = 64;
        bumplab::Framebuffer fb(size, size);
        fb.bind();
        shader.use();
        shader.set("u_mvp", glm::mat4(1.0f));  // the square fills the viewport
        shader.set("u_light_pos", light);
        shader.set("u_eye_pos", glm::vec3(0, 0, 5));
        shader.set("u_view", 2);
        mesh.draw();
        const bumplab::Image img = bumplab::read_pixels(size, size);
        const glm::vec3 b = glm::cross(n, t) * w;
        int worst = 0;
        for (int py = 0; py < size; ++py)
            for (int px = 0; px < size; ++px) {
                const glm::vec3 p(2.0f * (px + 0.5f) / size - 1, 1 - 2.0f * (py + 0.5f) / size, 0);
                const glm::vec3 l = light - p;
                const glm::vec3 c = (glm::normalize(glm::vec3(glm::dot(t, l), glm::dot(b, l), glm::dot(n, l))) * 0.5f + 0.5f) * 255.0f;
                for (int k = 0; k < 3; ++k)
                    worst = std::max(worst, std::abs(int(img.at(px, py)[k]) - int(std::lround(c[k]))));
            }
        MESSAGE("w = " << w << ": largest difference " << worst << "/255");
        // Float rounding only (one flat square): measured 0/255 with the reference on
        // llvmpipe, 2 leaves room for another driver's rounding. A bitangent without w
        // is off by 177/255 at w = -1 (measured), the transposed rotation by 153/255.
        CHECK(worst <= 2);
    }
}

TEST_CASE("L04.T7 the smooth torus's diffuse and specular match the exact torus's") {
    const bumplab::Image img = labtest::render(kSize, kSize, 0.0, {{"bump", false}}, kFine);
    const Diff d = compare(img, [](const Hit& h) { return flat_color(h, true); });
    REQUIRE(d.count > 10000);
    CHECK(d.worst <= kWorst);
    CHECK(d.mean <= kMean);
}

TEST_CASE("L04.T7 bump mapping shades the mortar, not the brick faces") {
    const bumplab::Image flat = labtest::render(kSize, kSize, 0.0, {{"bump", false}}, kFine);
    const bumplab::Image bumped = labtest::render(kSize, kSize, 0.0, {{"bump", true}}, kFine);
    const bumplab::Image map = common::brick_normal_map_image();
    // A brick face: the texel at (u, v) = (6 s, 2 t) and its 8 neighbours hold the flat
    // normal (128, 128, 255).
    const auto on_face = [&](double u, double v) {
        const int x0 = int(std::floor(u * map.width)), y0 = int(std::floor(v * map.height));
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const std::uint8_t* t = map.at(((x0 + dx) % map.width + map.width) % map.width,
                                               ((y0 + dy) % map.height + map.height) % map.height);
                if (t[0] != 128 || t[1] != 128 || t[2] != 255) return false;
            }
        return true;
    };
    int faces = 0, faces_same = 0, total = 0, changed = 0;
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
            const auto hit = hit_torus(px, py);
            if (!hit) continue;
            int d = 0;
            for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(flat.at(px, py)[k]) - int(bumped.at(px, py)[k])));
            ++total;
            changed += d > 20;
            if (on_face(hit->s * lab04::kTexScale.x, hit->tt * lab04::kTexScale.y)) {
                ++faces;
                faces_same += d <= 3;
            }
        }
    MESSAGE(changed << " of " << total << " pixels changed by bumps; " << faces_same << " of " << faces
                    << " brick-face pixels unchanged");
    // Measured with the reference: 95% of face pixels within 3/255 (trilinear filtering at
    // this distance blurs the faces' edges), 44% of the torus changed by more than 20/255.
    REQUIRE(faces > 100);
    CHECK(faces_same >= 0.9 * faces);  // the flat faces light as the smooth torus does
    CHECK(changed >= 0.2 * total);     // and the bevels and mortar do not
}
