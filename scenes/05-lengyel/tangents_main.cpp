// tangents IN.(obj|gltf|glb) --out OUT.gltf [--method lengyel|mikktspace]: reads any mesh,
// computes its tangents and writes glTF with POSITION, NORMAL, TEXCOORD_0 and TANGENT. Bad
// input: exit status 2.
// --method lengyel (the default, the lab's method), in two builds (scenes/CMakeLists.txt):
// `tangents` runs the student's lab 05 code, as the handout promises ("your tangents on any
// mesh file"); `tangents_solution`, the reference, runs bumplab::generate_tangents
// (tangents/tangents.hpp), lab 05's method on threads for meshes of millions of triangles,
// equal to lab 05's reference within 1e-5 (tangents/tangents_test.cpp), with --threads N.
// Without tangents/tangents.cpp it runs lab 05's reference.
// --method mikktspace: MikkTSpace, glTF's default (framework/mikktspace.hpp), in both builds
// where the framework has it (not in a student kit), on --threads N; it may add vertices
// where one vertex's corners get two frames (a mirror seam), and says how many.
#include <iostream>
#include <string>

#include "framework/error.hpp"
#include "framework/meshio.hpp"
#include "lab05.hpp"
#if BUMPLAB_FAST_TANGENTS
#include "tangents/tangents.hpp"
#endif
#if BUMPLAB_MIKKTSPACE
#include "framework/mikktspace.hpp"
#endif

int main(int argc, char** argv) {
    const std::string program = BUMPLAB_PROGRAM;
    std::string in, out, method = "lengyel";
    unsigned threads = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) {
            out = argv[++i];
        } else if (a == "--method" && i + 1 < argc) {
            method = argv[++i];
            if (method != "lengyel" && method != "mikktspace") {
                std::cerr << program << ": --method is lengyel or mikktspace, not '" << method << "'\n";
                return 2;
            }
#if !BUMPLAB_MIKKTSPACE
            if (method == "mikktspace") {
                std::cerr << program << ": --method mikktspace: this copy has no MikkTSpace "
                          << "generator (framework/mikktspace.cpp is instructors' code)\n";
                return 2;
            }
#endif
#if BUMPLAB_FAST_TANGENTS || BUMPLAB_MIKKTSPACE
        } else if (a == "--threads" && i + 1 < argc) {
            const std::string n = argv[++i];
            if (n.empty() || n.size() > 4 ||
                n.find_first_not_of("0123456789") != std::string::npos) {
                std::cerr << program << ": --threads needs a count (0: every core), not '" << n
                          << "'\n";
                return 2;
            }
            threads = static_cast<unsigned>(std::stoul(n));
#endif
        } else if (a == "--help" || a == "-h") {
            std::cout << "usage: " << program << " IN.(obj|gltf|glb) --out OUT.gltf"
                      << " [--method lengyel|mikktspace]"
#if BUMPLAB_FAST_TANGENTS || BUMPLAB_MIKKTSPACE
                      << " [--threads N]"
#endif
                      << "\n  computes tangents and writes glTF 2.0. --method lengyel (the default): "
#if BUMPLAB_FAST_TANGENTS
                      << "Lengyel's,\n  the reference's generator on N threads (0, the default: every core);"
#else
                      << "Lengyel's,\n  with lab 05's code;"
#endif
#if BUMPLAB_MIKKTSPACE
                      << " --method mikktspace: MikkTSpace (glTF's default),\n"
                      << "  vertices split where one vertex's corners get two frames\n";
#else
                      << " --method mikktspace: not in this copy\n";
#endif
            return 0;
        } else if (in.empty() && a.rfind("--", 0) != 0)
            in = a;
        else {
            std::cerr << program << ": unexpected argument '" << a << "' (see --help)\n";
            return 2;
        }
    }
    if (in.empty() || out.empty()) {
        std::cerr << program << ": needs IN.(obj|gltf|glb) and --out OUT.gltf (see --help)\n";
        return 2;
    }
    bumplab::Mesh mesh;
    try {
        mesh = bumplab::read_mesh(in);
    } catch (const bumplab::Error& e) {
        std::cerr << program << ": " << e.what() << "\n";
        return 2;
    }
    const std::size_t read_vertices = mesh.vertex_count();
    try {
        if (method == "mikktspace") {
#if BUMPLAB_MIKKTSPACE
            bumplab::MikkTSpaceOptions options;
            options.threads = threads;
            bumplab::generate_mikktspace(mesh, options);
#endif
        } else {
#if BUMPLAB_FAST_TANGENTS
            bumplab::TangentOptions options;
            options.threads = threads;
            bumplab::generate_tangents(mesh, options);
#else
            (void)threads;
            lab05::compute_tangents(mesh);
#endif
        }
        bumplab::write_gltf(out, mesh);
    } catch (const bumplab::Error& e) {
        std::cerr << program << ": " << e.what() << "\n";
        return 1;
    }
    std::cout << out << ": " << mesh.vertex_count() << " vertices";
    if (mesh.vertex_count() != read_vertices)
        std::cout << " (" << mesh.vertex_count() - read_vertices << " added by splits)";
    std::cout << ", " << mesh.triangle_count() << " triangles (" << method << ")\n";
    return 0;
}
