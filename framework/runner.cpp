#include "framework/runner.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <iostream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "framework/context.hpp"
#include "framework/error.hpp"
#include "framework/framebuffer.hpp"
#include "framework/gl.hpp"
#include "framework/meshio.hpp"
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
    auto gl = create_offscreen_context(backend);
    if (made_by) *made_by = gl->info();
    SceneDefaults defaults = scene.defaults();
    if (camera) defaults.camera = *camera;
    scene.init(ctx);
    return render_frame(scene, defaults, ctx.settings, width, height, time);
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

void run_window(Scene& scene, const SceneDefaults& defaults, SceneContext ctx, int width,
                int height, double start_time, const RunOptions& opt, const std::string& usage) {
    Window window(defaults.title, width, height);
    scene.init(ctx);
    Settings& settings = ctx.settings;
    OrbitCamera camera = defaults.camera;
    double time = start_time;
    bool paused = false;
    auto last = std::chrono::steady_clock::now();
    std::unique_ptr<Framebuffer> target;
    std::cout << defaults.title << ": press H for the keys, Esc to quit\n" << std::flush;
    for (int frames = 0; !window.should_close(); ++frames) {
        const WindowInput in = window.poll();
        for (int key : in.keys_pressed) {
            if (key == GLFW_KEY_ESCAPE) window.close();
            else if (key == GLFW_KEY_H) std::cout << usage << std::flush;
            else if (key == GLFW_KEY_SPACE) paused = !paused;
            for (Toggle& t : settings.toggles)
                if (t.key == key) {
                    t.on = !t.on;
                    std::cout << t.help << ": " << (t.on ? "on" : "off") << "\n" << std::flush;
                }
        }
        camera.drag(in.drag_dx, in.drag_dy);
        camera.zoom(in.scroll);
        const auto now = std::chrono::steady_clock::now();
        // The first frame is drawn at start_time exactly, as the offscreen render is.
        if (frames > 0 && !paused && opt.frames == 0)
            time += std::chrono::duration<double>(now - last).count();
        last = now;
        int w = 0, h = 0;
        window.framebuffer_size(w, h);
        if (w > 0 && h > 0) {
            // The window draws into the same kind of RGBA8 framebuffer as the offscreen path
            // and copies it to the screen, so both give the same pixels (the window's own
            // BGRA buffer rounds differently in llvmpipe: up to 2/255 on a few pixels).
            if (!target || target->width() != w || target->height() != h)
                target = std::make_unique<Framebuffer>(w, h);
            target->bind();
            const Frame frame{w, h, time, camera, settings};
            draw_frame(scene, defaults, frame);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
            glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
            // The frame drawn as the window closes (Esc, or --frames N) is the last one.
            const bool last_frame = (opt.frames > 0 && frames + 1 >= opt.frames) || window.should_close();
            if (last_frame && !opt.screenshot.empty()) {
                // What the window shows: its back buffer, after the copy.
                glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
                glReadBuffer(GL_BACK);
                glFinish();
                write_png(opt.screenshot, read_pixels(w, h));
                std::cout << opt.screenshot << "\n";
            }
            window.swap();
            if (last_frame) window.close();
        }
    }
    int w = 0, h = 0;
    window.framebuffer_size(w, h);
    std::cout << "the last view, offscreen: --out FILE.png "
              << view_options(defaults, settings, camera, w, h, time) << "\n" << std::flush;
}

}  // namespace

int run_lab(int argc, char** argv, const LabProgram& program) {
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
            run_window(*scene, defaults, ctx, width, height, time, opt, usage);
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
