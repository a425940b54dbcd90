// The keys a rubric may have (scenes/NN-topic/rubric.json), part by part, as the grader reads
// them: the rubric's own, a test's, its case's, each case input's, and its compare object's,
// which the metric decides (the tolerances of `vectors` are not those of `image`).
//
//   const auto* keys = grader::rubric_schema::compare_keys("vectors");   // nullptr: no metric
//   std::string f = grader::rubric_schema::fault(cmp, *keys, "compare", "the metric 'vectors'");
//   // "compare has an unknown key 'tolerence' (the metric 'vectors' knows: ...); fix the
//   //  spelling or remove it", or a key missing, of the wrong type, or a value not allowed
//   f = grader::rubric_schema::note_fault(cmp, *keys);   // a threshold without tolerance_note
//   std::cout << grader::rubric_schema::markdown();      // docs/grader.md's table of keys
//
// A key that the grader reads must be listed here (load_rubric refuses every other, so a typo
// cannot grade silently with the default); a threshold (a number a metric compares against)
// needs a "tolerance_note" beside it saying what it absorbs and where the number came from.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace grader::rubric_schema {

enum class Type { number, integer, boolean, string, strings, object, array };

struct Key {
    const char* name;
    Type type;
    const char* default_value;  // as docs/grader.md shows it; "" when there is none (required)
    const char* what;           // one line for docs/grader.md
    bool required = false;
    bool threshold = false;                // a tolerance: needs a tolerance_note beside it
    std::vector<std::string> values = {};  // the values allowed (a string, or each of strings)
};

const std::vector<Key>& rubric_keys();             // the file's top level
const std::vector<Key>& test_keys();               // each entry of "tests"
const std::vector<Key>& case_keys();               // a test's "case"
const std::vector<Key>& input_keys();              // each entry of case.inputs
// The keys of compare.causes for a metric (tangents, image), or nullptr where it has none.
const std::vector<Key>* cause_keys(const std::string& metric);
const std::vector<Key>& distinctive_input_keys();  // compare.distinctive_input
// A test's compare object under `metric`: the keys every metric has and the metric's own;
// nullptr for a metric the grader does not have.
const std::vector<Key>* compare_keys(const std::string& metric);
const std::vector<std::string>& metrics();

// The first fault of object `o` against `keys`, "" if none: an unknown key (named, with the
// keys `owner` knows), a required key missing, a key of the wrong type, a value not allowed.
// `at` names the object in the message ("compare", "case", "case.inputs.cube_map").
std::string fault(const nlohmann::json& o, const std::vector<Key>& keys, const std::string& at,
                  const std::string& owner);

// "" if every threshold key present in the compare object `o` has its tolerance_note (a
// string that is not empty), else what is wrong.
std::string note_fault(const nlohmann::json& o, const std::vector<Key>& keys);

// Every part's keys as the Markdown table of docs/grader.md ("Rubrics"); `bumplab_grader
// rubric-keys` prints it and fuzz/full_disk.sh checks that the doc holds it as printed.
std::string markdown();

}  // namespace grader::rubric_schema
