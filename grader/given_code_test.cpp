// Unit tests of grader/given_code.hpp: which given functions a submission changed.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "grader/given_code.hpp"

namespace {

// A stub shaped like lab 01's shader: two TODO functions and a given main().
const char* kStub = R"(#version 330 core
// Edit only the two functions marked TODO.
uniform int u_mode;  // 0 cube map

// TODO(L01.T4): expand a range-compressed colour back to a vector in [-1, 1].
vec3 expand(vec3 c) {
    return vec3(0.0);
}

vec3 helper(vec3 v) { return v * 0.5; }

void main() {
    float d = u_mode == 0 ? 1.0 : 0.5;  // a { in a comment
    frag_color = vec4(vec3(0.1 + 0.9 * d), 1.0);
}
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the student's functions may change; whitespace, comments and #lines are no change") {
    std::string mine = replaced(kStub, "return vec3(0.0);", "return c * 3.0;");
    mine = replaced(mine, "void main() {", "// my note\nvoid   main()\n{");
    mine = replaced(mine, "#version 330 core", "#version 330 core\n#define ANSWER 42");
    CHECK(grader::changed_given_functions(kStub, mine).empty());
    CHECK(grader::changed_given_functions(kStub, kStub).empty());
}

TEST_CASE("a changed constant, a removed line or a missing given function is named") {
    CHECK(grader::changed_given_functions(kStub, replaced(kStub, "0.1 + 0.9", "0.2 + 0.9")) ==
          std::vector<std::string>{"main()"});
    CHECK(grader::changed_given_functions(kStub, replaced(kStub, "return v * 0.5;", "")) ==
          std::vector<std::string>{"helper()"});
    CHECK(grader::changed_given_functions(kStub, replaced(kStub, "vec3 helper(vec3 v) { return v * 0.5; }", "")) ==
          std::vector<std::string>{"helper()"});
    // A string's braces are no block's.
    const std::string cpp = "namespace lab { int given() { const char* s = \"{\"; return 1; } }\n";
    CHECK(grader::changed_given_functions(cpp, cpp).empty());
    CHECK(grader::changed_given_functions(cpp, replaced(cpp, "return 1;", "return 2;")) ==
          std::vector<std::string>{"given()"});
}

TEST_CASE("failing tests say the given code first; passing ones are untouched") {
    grader::TestResult failed, passed;
    failed.name = "L01.T4 render", failed.verdict = "failed", failed.max_score = 2;
    failed.diagnostics = {"your shader does not use the normalization cube map"};
    passed.name = "L01.T1 directions", passed.verdict = "passed", passed.passed = true, passed.score = 1, passed.max_score = 1;
    std::vector<grader::TestResult> results = {failed, passed};
    grader::attribute_given_code(results, {"main() in normalize.frag"}, "01-normalization-cubemap");
    REQUIRE(results[0].diagnostics.size() == 1);
    CHECK(results[0].diagnostics[0].find("you changed given code (main() in normalize.frag)") == 0);
    CHECK(results[0].metrics.back() == "seen here: your shader does not use the normalization cube map");
    CHECK(results[1].diagnostics.empty());
    std::vector<grader::TestResult> untouched = {failed};
    grader::attribute_given_code(untouched, {}, "01-normalization-cubemap");
    CHECK(untouched[0].diagnostics == failed.diagnostics);
}

// The real labs: a solution is a stub with its TODO functions done, so it changes no given
// function of any lab file (else every correct submission's failures would blame given code).
TEST_CASE("the solutions change no given function of the stubs") {
    namespace fs = std::filesystem;
    const fs::path root = BUMPLAB_SOURCE_DIR;
    std::size_t files = 0, given = 0;
    const auto text = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (const auto& lab : fs::directory_iterator(root / "labs")) {
        if (!lab.is_directory()) continue;
        for (const auto& f : fs::directory_iterator(lab.path())) {
            const fs::path solution = root / "solutions" / lab.path().filename() / f.path().filename();
            if (!fs::is_regular_file(solution)) continue;
            ++files;
            const std::string stub = text(f.path());
            INFO(f.path().filename().string());
            CHECK(grader::changed_given_functions(stub, text(solution)).empty());
            // How many given functions there are to compare: the stub against an empty file.
            given += grader::changed_given_functions(stub, "").size();
        }
    }
    CHECK(files >= 12);  // the six labs' C++ files and shaders: found, not skipped
    CHECK(given >= 2);   // lab 01's main() at least
    MESSAGE(files << " lab files, " << given << " given functions compared");
}
