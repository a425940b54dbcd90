// Given code a submission changed: the functions of a lab's stub that are not the student's
// (no TODO in them or in the comment above them), compared with the submission's.
//
//   for (const auto& f : grader::changed_given_functions(stub_text, submitted_text))
//       ...  // "main()": changed or missing in the submission
//
// The stubs say "edit only the functions marked TODO"; the tests run the rest as shipped, so a
// change there (a constant, a removed line) makes failures whose likely mistakes would blame a
// task that is right. Compared token by token: whitespace and comments are not changes.
// C++ and GLSL alike: top-level functions, also inside namespaces; a class, struct or other
// braced block at the top level is not looked into.
#pragma once
#include <string>
#include <vector>

#include "grader/report.hpp"

namespace grader {

// The given functions of `stub` (as "name()") whose tokens differ in `submitted` or that it
// lacks, in the stub's order.
std::vector<std::string> changed_given_functions(const std::string& stub, const std::string& submitted);

// Each failing test of a lab whose submission changed given code (`changed`: "main() in
// normalize.frag", ...) says so as its likely mistake; what its metric recognised moves to its
// measurements as "seen here: ..." (grader/attribution.hpp does the same for an earlier task).
void attribute_given_code(std::vector<TestResult>& lab_results, const std::vector<std::string>& changed,
                          const std::string& lab_folder);

}  // namespace grader
