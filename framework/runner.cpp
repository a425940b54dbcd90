#include "framework/runner.hpp"

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#ifndef _WIN32
// The reference's mesh beside the student's (an instructors' build: POSIX only, below).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "framework/context.hpp"
#include "framework/error.hpp"
#include "framework/framebuffer.hpp"
#include "framework/gl.hpp"
#include "framework/meshio.hpp"
#include "framework/panel.hpp"
#include "framework/pick.hpp"
#include "framework/platform.hpp"
#include "framework/window.hpp"
#if BUMPLAB_HAVE_MIKKTSPACE
#include "framework/mikktspace.hpp"
#endif

namespace bumplab {

void draw_frame(Scene& scene, const SceneDefaults& defaults, const Frame& frame) {
    glViewport(0, 0, frame.width, frame.height);
    glClearColor(defaults.clear_color.r, defaults.clear_color.g, defaults.clear_color.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    scene.draw(frame);
}

static Image render_frame(Scene& scene, const SceneDefaults& defaults, const Settings& settings,
                          int width, int height, double time) {
    Framebuffer fb(width, height);
    fb.bind();
    const Frame frame{width, height, time, defaults.camera, settings};
    draw_frame(scene, defaults, frame);
    glFinish();
    Image img = read_pixels(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return img;
}

Image render_offscreen(Scene& scene, const SceneContext& ctx, int width, int height, double time,
                       const std::string& backend, const std::optional<OrbitCamera>& camera,
                       RendererInfo* made_by) {
    const View view{width, height, time, camera.value_or(scene.defaults().camera), ctx.settings};
    return render_offscreen_views(scene, ctx, {view}, backend, made_by).front();
}

std::vector<Image> render_offscreen_views(Scene& scene, const SceneContext& ctx, const std::vector<View>& views, const std::string& backend,
                                          RendererInfo* made_by) {
    auto gl = create_offscreen_context(backend);
    if (made_by) *made_by = gl->info();
    SceneDefaults defaults = scene.defaults();
    scene.init(ctx);
    std::vector<Image> images;
    for (const View& v : views) {
        defaults.camera = v.camera;
        images.push_back(render_frame(scene, defaults, v.settings, v.width, v.height, v.time));
    }
    return images;
}

namespace {

// --camera YAW,PITCH,DISTANCE onto the scene's camera. Ten significant digits of degrees give
// back the float radians exactly, so a printed view renders the same pixels.
void apply_camera(OrbitCamera& camera, const std::array<double, 3>& c) {
    const double to_radians = 3.14159265358979323846 / 180.0;
    camera.yaw = float(c[0] * to_radians);
    camera.pitch = float(c[1] * to_radians);
    camera.distance = float(c[2]);
}

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

// The options that render what the window shows now: its size, the time, the camera, and
// every toggle and parameter that differs from the scene's defaults.
std::string view_options(const SceneDefaults& defaults, const Settings& settings, const OrbitCamera& c,
                         int width, int height, double time) {
    const double to_degrees = 180.0 / 3.14159265358979323846;
    std::string s = "--size " + std::to_string(width) + "x" + std::to_string(height) + " --time " +
                    number_text(time) + " --camera " + number_text(c.yaw * to_degrees) + "," +
                    number_text(c.pitch * to_degrees) + "," + number_text(c.distance);
    for (std::size_t i = 0; i < settings.toggles.size() && i < defaults.settings.toggles.size(); ++i)
        if (settings.toggles[i].on != defaults.settings.toggles[i].on)
            s += " --set " + settings.toggles[i].name + (settings.toggles[i].on ? "=on" : "=off");
    for (std::size_t i = 0; i < settings.params.size() && i < defaults.settings.params.size(); ++i)
        if (settings.params[i].value != defaults.settings.params[i].value)
            s += " --" + settings.params[i].name + " " + number_text(settings.params[i].value);
    for (const TextParam& t : settings.texts)
        if (!t.value.empty()) s += " --" + t.name + " '" + t.value + "'";
    return s;
}

// The reference program beside this one (lab04 -> lab04_solution, in the same folder, where
// the build has the solutions): the panel's reference column. "" for the reference itself and
// where there is none (a student's copy, and Windows: the column is an instructors' tool of
// their Linux build, so it is built with POSIX's calls only).
std::string reference_program(const std::string& name) {
#ifdef _WIN32
    (void)name;
    return "";
#else
    const std::string suffix = "_solution";
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        return "";
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return "";
    const std::filesystem::path ref = self.parent_path() / (name + suffix);
    return std::filesystem::exists(ref, ec) ? ref.string() : "";
#endif
}

// The reference's mesh for these settings: `REFERENCE --export DIR/reference.gltf` with every
// toggle, parameter and text, read back. Another process, since both trees define the same
// functions. Throws Error with the first line the reference printed.
Mesh reference_mesh(const std::string& exe, const Settings& settings, const std::filesystem::path& dir) {
#ifdef _WIN32
    (void)exe, (void)settings, (void)dir;
    throw Error("the reference's mesh beside yours is not built on Windows");
#else
    const std::string out = (dir / "reference.gltf").string(), err = (dir / "reference.err").string();
    std::vector<std::string> args = {exe, "--export", out};
    for (const Toggle& t : settings.toggles) args.insert(args.end(), {"--set", t.name + (t.on ? "=on" : "=off")});
    for (const Param& p : settings.params) args.insert(args.end(), {"--" + p.name, number_text(p.value)});
    for (const TextParam& t : settings.texts)
        if (!t.value.empty()) args.insert(args.end(), {"--" + t.name, t.value});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, exe.c_str(), &files, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    if (spawned != 0) throw Error("cannot start the reference " + exe + ": " + std::strerror(spawned));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::ifstream in(err);
        std::string line;
        std::getline(in, line);
        throw Error("the reference's --export failed: " + line);
    }
    return read_mesh(out);
#endif
}

// What a click picks: export_mesh() with the current settings, through mesh_model(); the
// reference's mesh beside it, remade when the settings change and a vertex is shown.
struct Picking {
    std::optional<Mesh> mesh;
    std::string note;                      // why nothing can be picked, or what a click does
    float radius = 1.0f;                   // of the mesh's bounding box, for the frame's length
    std::optional<std::uint32_t> vertex;   // the picked one
    std::string reference_exe;             // "" without one
    std::filesystem::path reference_dir;   // a temporary folder for its export
    std::optional<Mesh> reference;
    std::string reference_note;
    bool reference_stale = true;

    ~Picking() {
        std::error_code ec;
        if (!reference_dir.empty()) std::filesystem::remove_all(reference_dir, ec);
    }

    void refresh(Scene& scene, const SceneContext& ctx) {
        mesh.reset();
        reference_stale = true;
        try {
            mesh = scene.export_mesh(ctx);
        } catch (const Error& e) {
            note = std::string("nothing to pick: ") + e.what();
            vertex.reset();
            return;
        }
        if (!mesh) note = "this lab's scene has no mesh of its own to pick";
        else if (mesh->triangle_count() == 0) note = "the mesh has no triangles yet: nothing to pick";
        else note = "click the mesh to pick a vertex";
        if (!mesh || (vertex && *vertex >= mesh->positions.size())) vertex.reset();
        if (mesh && !mesh->positions.empty()) {
            glm::vec3 lo = mesh->positions[0], hi = lo;
            for (const glm::vec3& p : mesh->positions) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
            radius = std::max(0.5f * glm::length(hi - lo), 1e-6f);
        }
    }

    void fetch_reference(const Settings& settings) {
        if (!reference_stale) return;
        reference_stale = false;
        reference.reset();
        if (reference_exe.empty()) {
            reference_note = "no reference beside this program (it is the reference, or this copy has no solutions)";
            return;
        }
        try {
            if (reference_dir.empty()) {
#ifdef _WIN32
                throw Error("the reference's mesh beside yours is not built on Windows");
#else
                std::string templ = (std::filesystem::temp_directory_path() / "bumplab-panel-XXXXXX").string();
                if (!mkdtemp(templ.data())) throw Error("cannot make a temporary folder for the reference's mesh");
                reference_dir = templ;
#endif
            }
            reference = reference_mesh(reference_exe, settings, reference_dir);
            if (mesh && reference->positions.size() != mesh->positions.size()) {
                reference_note = "the reference has " + std::to_string(reference->positions.size()) +
                                 " vertices, yours " + std::to_string(mesh->positions.size()) +
                                 ": no vertex to set beside yours";
                reference.reset();
            }
        } catch (const Error& e) {
            reference_note = e.what();
            reference.reset();
        }
    }

    // The panel's rows and the frame's lines on screen, for this frame's view.
    std::optional<PanelPick> shown(const glm::mat4& mvp, int width, int height) const {
        if (!vertex || !mesh) return std::nullopt;
        PanelPick p;
        p.vertex = *vertex;
        p.mine = vertex_frame(*mesh, *vertex);
        if (reference) p.reference = vertex_frame(*reference, *vertex);
        else p.reference_note = reference_note;
        // The frame's axes a quarter of the mesh's size long: larger than the scenes' own lines.
        const float length = 0.25f * radius;
        auto end = [&](glm::vec3 dir) -> std::optional<glm::vec2> {
            if (!(glm::length(dir) > 0.0f)) return std::nullopt;
            return project_to_pixel(mvp, p.mine.position + length * glm::normalize(dir), width, height);
        };
        p.at = project_to_pixel(mvp, p.mine.position, width, height);
        if (p.mine.has_tangent) {
            p.t_end = end(glm::vec3(p.mine.tangent));
            p.b_end = end(p.mine.bitangent);
        }
        if (p.mine.has_normal) p.n_end = end(p.mine.normal);
        if (p.reference) {
            p.ref_t_end = end(glm::vec3(p.reference->tangent));
            p.ref_b_end = end(p.reference->bitangent);
            p.ref_n_end = end(p.reference->normal);
        }
        return p;
    }
};

// "./bumplab render 04 --solution --out FILE.png": the command a lab executable's name stands for.
std::string render_command(const std::string& program) {
    const std::string suffix = "_solution";
    const bool solution =
        program.size() > suffix.size() && program.compare(program.size() - suffix.size(), suffix.size(), suffix) == 0;
    const std::string nn = program.size() >= 5 && program.compare(0, 3, "lab") == 0 ? program.substr(3, 2) : program;
    return "./bumplab render " + nn + (solution ? " --solution" : "") + " --out FILE.png ";
}

// A lab's window from its first frame to Esc: the state a frame reads and changes, and one
// method per part of a frame (keys, clicks, the panel, the picture on screen).
struct WindowRun {
    Scene& scene;
    const SceneDefaults& defaults;
    SceneContext& ctx;
    const RunOptions& opt;
    const std::string& usage;
    const std::string& program;
    Window& window;
    Settings& settings = ctx.settings;
    std::unique_ptr<Panel> panel;  // after the window (it chains the window's callbacks), destroyed before it
    PanelModel model;
    Picking picking;
    Settings last_good = settings;  // what init last accepted
    OrbitCamera camera = defaults.camera;
    double time = 0.0;
    bool paused = false;
    int panel_frames = 0;  // frames drawn with the panel since it was last shown
    std::unique_ptr<Framebuffer> target;

    WindowRun(Scene& scene, const SceneDefaults& defaults, SceneContext& ctx, const RunOptions& opt,
              const std::string& usage, const std::string& program, Window& window)
        : scene(scene), defaults(defaults), ctx(ctx), opt(opt), usage(usage), program(program), window(window) {}

    static void say_toggle(const Toggle& t) { std::cout << t.help << ": " << (t.on ? "on" : "off") << "\n" << std::flush; }

    void open_panel() {
        try {
            panel = std::make_unique<Panel>(window);
            panel->set_visible(!opt.no_panel);
            window.set_panel_area([this](double x, double y) { return panel->covers(x, y); });
        } catch (const Error& e) {
            std::cerr << program << ": " << e.what() << "\n";
        }
        model.title = defaults.title;
        model.tasks = defaults.tasks;
        model.renderer = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
                         reinterpret_cast<const char*>(glGetString(GL_VERSION));
    }

    // The keys pressed since the last frame; true when a toggle changed.
    bool keys(const WindowInput& in) {
        bool changed = false;
        for (int key : in.keys_pressed) {
            if (panel && panel->typing()) continue;  // the keys are the text field's
            if (key == GLFW_KEY_ESCAPE) window.close();
            else if (key == GLFW_KEY_H) std::cout << usage << std::flush;
            else if (key == GLFW_KEY_SPACE) paused = !paused;
            else if ((key == GLFW_KEY_F1 || key == GLFW_KEY_TAB) && panel) {
                panel->set_visible(!panel->visible());
                panel_frames = 0;
                if (!panel->visible()) std::cout << "panel hidden (F1 or Tab shows it)\n" << std::flush;
            }
            for (Toggle& t : settings.toggles)
                if (t.key == key) {
                    t.on = !t.on;
                    say_toggle(t);
                    changed = true;
                }
        }
        return changed;
    }

    void clicks(const WindowInput& in, const glm::mat4& mvp, int w, int h) {
        for (const glm::vec2& click : in.clicks) {
            if (!picking.mesh) continue;
            const auto pick = pick_vertex(*picking.mesh, mvp, pixel_to_ndc(click, w, h));
            if (pick) picking.vertex = pick->vertex;
            std::cout << (pick ? "picked vertex " + std::to_string(pick->vertex) : std::string("the click met no triangle"))
                      << "\n" << std::flush;
        }
    }

    // The panel's widgets for this frame; true when a toggle or a parameter changed there.
    bool panel_widgets(const glm::mat4& mvp, int w, int h) {
        if (!panel) return false;
        panel->begin_frame();
        if (picking.vertex) picking.fetch_reference(settings);
        model.render_command = render_command(program) + view_options(defaults, settings, camera, w, h, time);
        model.mesh_info = picking.mesh ? std::to_string(picking.mesh->vertex_count()) + " vertices, " +
                                             std::to_string(picking.mesh->triangle_count()) + " triangles"
                                       : "";
        model.pick_note = picking.note;
        model.pick = picking.shown(mvp, w, h);
        const PanelChange c = panel->draw(model, settings);
        for (std::size_t i : c.toggled) say_toggle(settings.toggles[i]);
        bool changed = !c.toggled.empty();
        if (c.params) {
            // A parameter changed: the scene builds its meshes and textures again.
            try {
                scene.init(ctx);
                model.error.clear();
            } catch (const Error& e) {
                model.error = e.what();
                std::cerr << program << ": " << e.what() << "\n";
                settings.params = last_good.params;
                settings.texts = last_good.texts;
                scene.init(ctx);
            }
            changed = true;
            for (const Param& p : settings.params) std::cout << p.name << " " << number_text(p.value) << " ";
            std::cout << "\n" << std::flush;
        }
        return changed;
    }

    // The window draws into the same kind of RGBA8 framebuffer as the offscreen path and
    // copies it to the screen, so both give the same pixels (the window's own BGRA buffer
    // rounds differently in llvmpipe: up to 2/255 on a few pixels). The panel comes after
    // the copy, on the screen only.
    void show(const Frame& frame, int w, int h, bool last_frame) {
        if (!target || target->width() != w || target->height() != h) target = std::make_unique<Framebuffer>(w, h);
        target->bind();
        draw_frame(scene, defaults, frame);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        if (panel && panel->visible()) {
            panel->render();
            // Dear ImGui sizes a new panel in its first frame and shows it in the second: from
            // then on it takes clicks where it is drawn.
            if (++panel_frames == 2) std::cout << "panel shown (F1 or Tab hides it)\n" << std::flush;
        }
        if (last_frame && !opt.screenshot.empty()) screenshot(w, h);
    }

    // What the window shows: its back buffer, after the copy and the panel.
    void screenshot(int w, int h) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        glReadBuffer(GL_BACK);
        glFinish();
        write_png(opt.screenshot, read_pixels(w, h));
        if (panel && panel->visible()) {
            std::ofstream txt(opt.screenshot + ".txt");
            txt << panel->describe();
            if (!txt) throw Error("cannot write " + opt.screenshot + ".txt");
        }
        std::cout << opt.screenshot << "\n";
    }

    void run() {
        auto last = std::chrono::steady_clock::now();
        for (int frames = 0; !window.should_close(); ++frames) {
            const WindowInput in = window.poll();
            bool changed = keys(in);
            camera.drag(in.drag_dx, in.drag_dy);
            camera.zoom(in.scroll);
            const auto now = std::chrono::steady_clock::now();
            // The first frame is drawn at start_time exactly, as the offscreen render is.
            if (frames > 0 && !paused && opt.frames == 0)
                time += std::chrono::duration<double>(now - last).count();
            last = now;
            int w = 0, h = 0;
            window.framebuffer_size(w, h);
            if (w <= 0 || h <= 0) continue;  // minimised
            const Frame frame{w, h, time, camera, settings};
            const glm::mat4 mvp = frame.projection() * frame.view() * scene.mesh_model(frame);
            clicks(in, mvp, w, h);
            changed = panel_widgets(mvp, w, h) || changed;
            if (changed) {
                last_good = settings;
                picking.refresh(scene, ctx);
            }
            // The frame drawn as the window closes (Esc, or --frames N) is the last one.
            const bool last_frame = (opt.frames > 0 && frames + 1 >= opt.frames) || window.should_close();
            show(frame, w, h, last_frame);
            window.swap();
            if (last_frame) window.close();
        }
    }
};

void run_window(Scene& scene, const SceneDefaults& defaults, SceneContext ctx, int width,
                int height, double start_time, const RunOptions& opt, const std::string& usage,
                const std::string& program) {
    Window window(defaults.title, width, height);
    scene.init(ctx);
    WindowRun run(scene, defaults, ctx, opt, usage, program, window);
    run.time = start_time;
    run.open_panel();
    run.picking.reference_exe = reference_program(program);
    run.picking.refresh(scene, ctx);
    std::cout << defaults.title << ": press H for the keys, F1 or Tab for the panel, Esc to quit\n" << std::flush;
    run.run();
    int w = 0, h = 0;
    window.framebuffer_size(w, h);
    std::cout << "the last view, offscreen: --out FILE.png "
              << view_options(defaults, run.settings, run.camera, w, h, run.time) << "\n" << std::flush;
}

}  // namespace

int run_lab(int argc, char** argv, const LabProgram& program) {
    init_console();
    std::unique_ptr<Scene> scene;
    SceneDefaults defaults;
    RunOptions opt;
    SceneContext ctx;
    try {
        scene = program.make_scene();
        defaults = scene->defaults();
        opt = parse_run_options(std::vector<std::string>(argv + 1, argv + argc));
        ctx = {opt.lab_dir.empty() ? program.lab_dir : opt.lab_dir, program.scene_dir,
               defaults.settings, {}};
        apply_overrides(ctx.settings, opt);
        if (opt.camera) apply_camera(defaults.camera, *opt.camera);
    } catch (const Error& e) {
        std::cerr << program.name << ": " << e.what() << "\n";
        return 2;
    }
    const std::string usage = usage_text(program.name, defaults.title, ctx.settings);
    if (opt.help) {
        std::cout << usage;
        return 0;
    }
    const int width = opt.width ? opt.width : defaults.width;
    const int height = opt.height ? opt.height : defaults.height;
    const double time = opt.time.value_or(defaults.start_time);
    try {
        if (opt.info) {
            auto gl = create_offscreen_context(opt.backend);
            const RendererInfo r = gl->info();
            std::cout << "backend:  " << r.backend << "\nrenderer: " << r.renderer
                      << "\nversion:  " << r.version << "\nmesa:     " << (r.mesa().empty() ? "(not Mesa)" : r.mesa())
                      << "\nosmesa:   " << (osmesa_built_in() ? "built in" : "not in this build") << "\n";
            return 0;
        }
        RunOptions::Mode mode = opt.mode;
        if (mode == RunOptions::Mode::automatic)
            mode = display_available() ? RunOptions::Mode::window : RunOptions::Mode::offscreen;
        if (mode == RunOptions::Mode::window) {
            run_window(*scene, defaults, ctx, width, height, time, opt, usage, program.name);
            return 0;
        }
        if (mode == RunOptions::Mode::export_mesh) {
            // The lab's mesh with the tree's tangents, computed without a GL context.
            std::optional<Mesh> mesh = scene->export_mesh(ctx);
            if (!mesh) {
                std::cerr << program.name << ": this lab has no mesh to export (--export)\n";
                return 2;
            }
            if (opt.tangent_method == "mikktspace") {
#if BUMPLAB_HAVE_MIKKTSPACE
                generate_mikktspace(*mesh);
#else
                std::cerr << program.name << ": --method mikktspace: this copy has no MikkTSpace "
                          << "generator (framework/mikktspace.cpp is instructors' code)\n";
                return 2;
#endif
            }
            write_gltf(opt.out, *mesh);
            std::cout << opt.out << "\n";
            return 0;
        }
        if (opt.out.empty()) throw Error("no display here and no --out FILE.png given", "see --help");
        if (opt.frames > 1) {
            // The frame rate offscreen (./bumplab bench): N frames into one framebuffer, the
            // clock advancing 1/60 s each, glFinish after each; the first frame (shader
            // compiles, uploads) is timed on its own. The last frame is written.
            auto gl = create_offscreen_context(opt.backend);
            scene->init(ctx);
            Framebuffer fb(width, height);
            fb.bind();
            using clock = std::chrono::steady_clock;
            const auto t0 = clock::now();
            auto t1 = t0;
            for (int f = 0; f < opt.frames; ++f) {
                const Frame frame{width, height, time + f / 60.0, defaults.camera, ctx.settings};
                draw_frame(*scene, defaults, frame);
                glFinish();
                if (f == 0) t1 = clock::now();
            }
            const double first = std::chrono::duration<double>(t1 - t0).count();
            const double rest = std::chrono::duration<double>(clock::now() - t1).count() / (opt.frames - 1);
            std::fprintf(stderr, "%s: %d frames at %dx%d: first %.1f ms, then %.2f ms per frame (%.1f fps)\n",
                         program.name.c_str(), opt.frames, width, height, first * 1e3, rest * 1e3, 1.0 / rest);
            write_png(opt.out, read_pixels(width, height));
            std::cout << opt.out << "\n";
            return 0;
        }
        const Image img = render_offscreen(*scene, ctx, width, height, time, opt.backend, defaults.camera);
        write_png(opt.out, img);
        std::cout << opt.out << "\n";
        return 0;
    } catch (const InputError& e) {
        std::cerr << program.name << ": " << e.what() << "\n";
        return 2;  // a bad file given by the user
    } catch (const Error& e) {
        std::cerr << program.name << ": " << e.what() << "\n";
        return 1;
    }
}

}  // namespace bumplab
