// `bumplab_grader calibrate`: each render test's reference picture made again under other
// rasterizer settings (more llvmpipe threads, softpipe), compared with the test's own metric:
// the figures behind the render tolerances' notes (docs/grader.md#calibration).
#include "grader/grading.hpp"
#include "grader/grading_score.hpp"

namespace grader {

int calibrate(Work& w) {
    const Config& cfg = w.cfg;
    const fs::path work = fs::temp_directory_path() / ("bumplab-calibrate-" + std::to_string(bumplab::process_id()));
    const std::vector<std::pair<std::string, std::vector<std::string>>> variants = {
        {"LP_NUM_THREADS=2", {"LP_NUM_THREADS=2"}},
        {"LP_NUM_THREADS=8", {"LP_NUM_THREADS=8"}},
        {"softpipe", {"GALLIUM_DRIVER=softpipe"}},
    };
    std::cout << "test | variant | pixels over the test's tolerance | pixels differing at all | largest difference | mean SSIM | verdict\n";
    for (const auto& lab : cfg.labs)
        for (const auto& t : load_rubric(lab)) {
            const json& cmp = t.spec.at("compare");
            if (cmp.at("metric") != "image" || t.spec.at("case").contains("inputs")) continue;
            const std::string sol = cfg.source_dir + "/solutions/" + lab.folder;
            ProbeRun base = run_probe(w, lab, t.spec.at("case"), sol, {cfg.solution_lib_dir}, {}, work / "base");
            if (!base.ok) throw bumplab::Error(t.name + ": " + base.verdict + "\n" + base.log);
            const grader::Output& b = base.outputs->items.at(cmp.at("output"));
            for (const auto& [name, env] : variants) {
                ProbeRun v = run_probe(w, lab, t.spec.at("case"), sol, {cfg.solution_lib_dir}, {}, work / "variant", env);
                if (!v.ok) throw bumplab::Error(t.name + " (" + name + "): " + v.verdict);
                const grader::Output& o = v.outputs->items.at(cmp.at("output"));
                const int tol = cmp.value("pixel_tolerance", 8);
                const bumplab::ImageDiff exact = bumplab::compare_images(o.image, b.image, 0);
                // The test's own metric decides, as it would for a student's render.
                const grader::Comparison verdict = grader::compare(cmp, o, b);
                std::cout << t.name << " | " << name << " | " << (1.0 - verdict.fraction) * 100 << "% over "
                          << tol << "/255" << (cmp.value("neighbourhood", 0) ? " (neighbourhood)" : "") << " | "
                          << exact.fraction_over * 100 << "% | " << exact.max_abs << " | " << verdict.ssim << " | "
                          << (verdict.passed ? "passes" : "FAILS") << "\n";
            }
        }
    fs::remove_all(work);
    return 0;
}

}  // namespace grader
