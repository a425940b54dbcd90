#include "grader/report.hpp"

#include <algorithm>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "framework/base64.hpp"
#include "framework/error.hpp"
#include "grader/untrusted.hpp"

namespace grader {

namespace {

// "yours X; the reference Y" for a render test's renderers (test_output, report_html).
std::string rendered_by(const TestResult& t) {
    const auto said = [](const std::string& r) { return r.empty() ? std::string("(not recorded)") : r; };
    return "yours " + said(t.renderer_student) + "; the reference " + said(t.renderer_reference);
}

// A log, quoted line by line: what the code printed can never stand as a line of ours.
std::string quoted(const std::string& log) {
    std::string out;
    std::istringstream in(log);
    for (std::string l; std::getline(in, l);) out += "| " + l + "\n";
    return out;
}

// A failure of the student's result says first what is wrong (the rubric's "quantity": "the
// heights of your brick_height (L02.T1)"); a test that could not judge it (a compile error, a
// grader error, a test not run) does not.
std::string wrong_line(const TestResult& t) {
    return failed_on_result(t) && !t.quantity.empty() ? "wrong: " + t.quantity : std::string();
}

std::string test_output(const TestResult& t) {
    std::ostringstream s;
    s << t.verdict << "\n";
    if (const std::string w = wrong_line(t); !w.empty()) s << "  " << w << "\n";
    for (const auto& m : t.metrics) s << "  " << m << "\n";
    for (const auto& d : t.diagnostics) s << "  likely mistake: " << d << "\n";
    if (!t.renderer_student.empty() || !t.renderer_reference.empty())
        s << "  rendered by: " << rendered_by(t) << "\n";
    if (!t.log.empty()) s << "\n" << quoted(t.log);
    return s.str();
}

std::string html_escape(const std::string& in) {
    std::string out;
    for (char c : in) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

// An image of the report, inlined (appended to `page`). One that cannot be read fails the report
// (an Error naming it) rather than leaving a broken picture in a report that looks complete.
void append_data_uri(std::string& page, const std::string& dir, const std::string& rel) {
    const std::string path = dir + "/" + rel;
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    std::string bytes;
    if (in) {
        bytes.resize(std::size_t(std::max<std::streamoff>(0, in.tellg())));
        in.seekg(0);
        in.read(bytes.data(), std::streamsize(bytes.size()));
    }
    if (!in || bytes.empty())
        throw bumplab::Error(path + ": cannot read the image for report.html", "was the disk full? grade again");
    page += "data:image/png;base64,";
    bumplab::base64_append(page, bytes);
}

double total(const Report& r, bool max) {
    double sum = 0;
    for (const auto& t : r.tests) sum += max ? t.max_score : t.score;
    return sum;
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
}

std::string summary_of(const Report& r, bool for_student);  // below

}  // namespace

Report cleaned(const Report& raw) {
    namespace u = grader::untrusted;
    Report r = raw;
    r.title = u::line(r.title, 400);
    for (auto* list : {&r.ignored_files, &r.notes, &r.renderers})
        for (auto& s : *list) s = u::line(s, 600);
    for (TestResult& t : r.tests) {
        for (auto* s : {&t.name, &t.lab, &t.quantity, &t.visibility, &t.verdict, &t.renderer_student, &t.renderer_reference,
                        &t.image_student, &t.image_reference, &t.image_diff})
            *s = u::line(*s, 2000);
        for (auto* list : {&t.metrics, &t.diagnostics})
            for (auto& s : *list) s = u::line(s, 2000);
        t.log = u::text(t.log, 16384);
    }
    return r;
}

bool failed_on_result(const TestResult& t) {
    if (t.passed) return false;
    for (const char* no : {"compile error", "link error", "grader error", "not run", "skipped"})
        if (t.verdict.rfind(no, 0) == 0) return false;
    return true;
}

bool shown_to_student(const TestResult& t) { return t.visibility.empty() || t.visibility == "visible"; }

std::vector<std::string> renderer_lines(const std::vector<TestResult>& tests) {
    std::set<std::string> yours, reference;
    for (const auto& t : tests) {
        if (!t.renderer_student.empty()) yours.insert(t.renderer_student);
        if (!t.renderer_reference.empty()) reference.insert(t.renderer_reference);
    }
    std::vector<std::string> lines;
    for (const auto& y : yours) lines.push_back("your images were rendered by " + y);
    for (const auto& x : reference) lines.push_back("the reference images were rendered by " + x);
    if (!yours.empty() && !reference.empty() && yours != reference)
        lines.push_back("the renderers differ: the render tests' tolerances absorb what differs between "
                        "Mesa versions and backends (docs/platforms.md)");
    return lines;
}

std::string results_json(const Report& raw) {
    const Report r = cleaned(raw);
    nlohmann::json j;
    j["score"] = total(r, false);
    j["execution_time"] = r.execution_time;
    std::string output = summary_of(r, true);  // r is cleaned already: not twice
    j["output"] = output;
    j["visibility"] = "visible";
    j["stdout_visibility"] = "hidden";
    j["tests"] = nlohmann::json::array();
    int number = 0;
    for (const auto& t : r.tests) {
        nlohmann::json test = {{"name", t.name},
                               {"number", std::to_string(++number)},
                               {"score", t.score},
                               {"max_score", t.max_score},
                               {"status", t.passed ? "passed" : "failed"},
                               {"output", test_output(t)},
                               {"output_format", "text"},
                               {"visibility", t.visibility},
                               {"tags", {t.lab}}};
        // Gradescope keeps extra_data as it is: what rendered each image, for scripts.
        if (!t.renderer_student.empty() || !t.renderer_reference.empty())
            test["extra_data"] = {{"renderer", {{"student", t.renderer_student}, {"reference", t.renderer_reference}}}};
        j["tests"].push_back(test);
    }
    if (!r.renderers.empty()) j["extra_data"] = {{"renderers", r.renderers}};
    return j.dump(2) + "\n";
}

namespace {

// The summary of a report already cleaned (results_json's "output", summary_text).
std::string summary_of(const Report& r, bool for_student) {
    std::ostringstream s;
    s << r.title << ": " << fmt(total(r, false)) << " / " << fmt(total(r, true)) << " points\n";
    std::map<std::string, std::pair<double, double>> per_lab;
    for (const auto& t : r.tests) {
        per_lab[t.lab].first += t.score;
        per_lab[t.lab].second += t.max_score;
    }
    for (const auto& [lab, sc] : per_lab) s << "  " << lab << ": " << fmt(sc.first) << " / " << fmt(sc.second) << "\n";
    for (const auto& line : r.renderers) s << "  " << line << "\n";
    int hidden = 0, hidden_failed = 0;
    double hidden_score = 0, hidden_max = 0;
    for (const auto& t : r.tests) {
        if (for_student && !shown_to_student(t)) {
            ++hidden, hidden_failed += !t.passed, hidden_score += t.score, hidden_max += t.max_score;
            continue;
        }
        if (!t.passed) {
            s << "  FAILED " << t.name << ": " << t.verdict;
            if (!t.diagnostics.empty()) s << " (" << t.diagnostics.front() << ")";
            s << "\n";
        }
    }
    if (hidden)
        s << "  hidden tests: " << hidden << ", " << hidden_failed << " failed, " << fmt(hidden_score) << " / "
          << fmt(hidden_max) << " points (they are named once they are published)\n";
    if (!r.ignored_files.empty()) {
        // Named, so that a file handed in under the wrong name or folder is seen (on Gradescope
        // this summary is all a student reads); a long list is cut short.
        const std::size_t shown = std::min<std::size_t>(r.ignored_files.size(), 20);
        s << "  ignored files (no lab asks for them): " << r.ignored_files.size() << "\n";
        for (std::size_t i = 0; i < shown; ++i) s << "    " << r.ignored_files[i] << "\n";
        if (shown < r.ignored_files.size()) s << "    ... and " << r.ignored_files.size() - shown << " more\n";
    }
    return s.str();
}

}  // namespace

std::string summary_text(const Report& raw, bool for_student) { return summary_of(cleaned(raw), for_student); }

std::string report_html(const Report& raw, const std::string& out_dir) {
    const Report r = cleaned(raw);
    // The page, made in one string sized for its pictures (megabytes, inlined); `h` holds the
    // text since the last picture.
    std::string page;
    std::uintmax_t pictures = 0;
    for (const auto& t : r.tests)
        for (const std::string* img : {&t.image_reference, &t.image_student, &t.image_diff}) {
            std::error_code ec;
            const std::uintmax_t n = img->empty() ? 0 : std::filesystem::file_size(out_dir + "/" + *img, ec);
            pictures += ec ? 0 : n;
        }
    page.reserve(std::size_t(pictures / 3 * 4 + (1u << 16)));
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(r.title)
      << "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:2em;max-width:1100px;color:#222}\n"
         "h2{border-bottom:1px solid #ccc;padding-bottom:.2em}\n"
         ".test{border:1px solid #ddd;border-radius:6px;padding:.6em 1em;margin:.8em 0}\n"
         ".passed{border-left:6px solid #2a2}.failed{border-left:6px solid #c22}\n"
         ".score{float:right;font-weight:bold}.verdict{font-weight:bold}\n"
         ".diag{color:#a40}pre{background:#f6f6f6;padding:.5em;overflow-x:auto;font-size:90%}\n"
         "figure{display:inline-block;margin:.3em}figcaption{text-align:center;font-size:90%}\n"
         "img{image-rendering:pixelated;border:1px solid #ccc;max-width:320px;min-width:96px}\n"
         "</style></head>\n<body>\n<h1>" << html_escape(r.title) << "</h1>\n<p class=\"total\">Total: <b>"
      << fmt(total(r, false)) << " / " << fmt(total(r, true)) << "</b> points</p>\n";
    for (const auto& n : r.notes) h << "<p class=\"note\">" << html_escape(n) << "</p>\n";
    for (const auto& n : r.renderers) h << "<p class=\"renderer\">" << html_escape(n) << "</p>\n";
    std::string lab;
    for (const auto& t : r.tests) {
        if (t.lab != lab) {
            lab = t.lab;
            h << "<h2>" << html_escape(lab) << "</h2>\n";
        }
        h << "<div class=\"test " << (t.passed ? "passed" : "failed") << "\">\n<span class=\"score\">" << fmt(t.score)
          << " / " << fmt(t.max_score) << "</span>\n<h3>" << html_escape(t.name) << "</h3>\n<p class=\"verdict\">"
          << html_escape(t.verdict) << "</p>\n<ul>\n";
        if (const std::string w = wrong_line(t); !w.empty()) h << "<li class=\"wrong\">" << html_escape(w) << "</li>\n";
        for (const auto& m : t.metrics) h << "<li>" << html_escape(m) << "</li>\n";
        for (const auto& d : t.diagnostics) h << "<li class=\"diag\">Likely mistake: " << html_escape(d) << "</li>\n";
        h << "</ul>\n";
        if (!t.image_student.empty()) {
            const std::pair<std::string, std::string> figs[3] = {
                {t.image_reference, "Reference"}, {t.image_student, "Yours"}, {t.image_diff, "Difference"}};
            for (const auto& [img, caption] : figs)
                if (!img.empty()) {
                    h << "<figure><img alt=\"" << caption << "\" src=\"";
                    page += h.str(), h.str("");
                    append_data_uri(page, out_dir, img);
                    h << "\"><figcaption>" << caption << "</figcaption></figure>\n";
                }
        }
        if (!t.renderer_student.empty() || !t.renderer_reference.empty())
            h << "<p class=\"renderer\">Rendered by: " << html_escape(rendered_by(t)) << "</p>\n";
        if (!t.log.empty()) h << "<pre>" << html_escape(quoted(t.log)) << "</pre>\n";
        h << "</div>\n";
    }
    if (!r.ignored_files.empty()) {
        h << "<h2>Ignored files</h2>\n<p>No lab's manifest names these, so they were not used:</p>\n<ul>\n";
        const std::size_t shown = std::min<std::size_t>(r.ignored_files.size(), 200);
        for (std::size_t i = 0; i < shown; ++i) h << "<li><code>" << html_escape(r.ignored_files[i]) << "</code></li>\n";
        if (shown < r.ignored_files.size())
            h << "<li>... and " << r.ignored_files.size() - shown << " more</li>\n";
        h << "</ul>\n";
    }
    // Lets a headless browser check that every image decoded.
    h << "<script>window.addEventListener('load',function(){var n=0,bad=0;"
         "document.querySelectorAll('img').forEach(function(i){if(i.complete&&i.naturalWidth>0)n++;else bad++;});"
         "document.body.setAttribute('data-images-loaded',n);document.body.setAttribute('data-images-broken',bad);});"
         "</script>\n</body></html>\n";
    page += h.str();
    return page;
}

}  // namespace grader
