#include "grader/given_code.hpp"

#include <cctype>
#include <map>

namespace grader {

namespace {

// One top-level function: its name, its tokens (head and body), whether it is the student's.
struct Function {
    std::string name;
    std::string tokens;
    bool todo = false;
};

// The index of the quote that closes the string or character literal opened at s[i].
std::size_t literal_end(const std::string& s, std::size_t i) {
    const char q = s[i];
    for (++i; i < s.size() && s[i] != q; ++i)
        if (s[i] == '\\') ++i;
    return i;
}

// The text with comments and preprocessor lines blanked (newlines kept: the positions are the
// text's) and string and character literals kept.
std::string without_comments(const std::string& s) {
    std::string out = s;
    bool line_start = true;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '\n') {
            line_start = true;
            continue;
        }
        if (line_start && s[i] == '#') {  // #version, #include, #define: not a function's tokens
            for (; i < s.size() && s[i] != '\n'; ++i) out[i] = ' ';
            --i;
            continue;
        }
        if (!std::isspace((unsigned char)s[i])) line_start = false;
        if (s[i] == '"' || s[i] == '\'') {  // a literal: skipped whole
            i = literal_end(s, i);
        } else if (s.compare(i, 2, "//") == 0) {
            for (; i < s.size() && s[i] != '\n'; ++i) out[i] = ' ';
        } else if (s.compare(i, 2, "/*") == 0) {
            const std::size_t end = s.find("*/", i + 2);
            const std::size_t stop = end == std::string::npos ? s.size() : end + 2;
            for (; i < stop; ++i)
                if (out[i] != '\n') out[i] = ' ';
            --i;
        }
    }
    return out;
}

// Tokens joined by one space: identifiers and numbers whole, every other character alone.
std::string tokens_of(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = s[i];
        if (std::isspace(c)) {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        if (std::isalnum(c) || c == '_' || c == '.')
            while (j < s.size() && (std::isalnum((unsigned char)s[j]) || s[j] == '_' || s[j] == '.')) ++j;
        out += (out.empty() ? "" : " ") + s.substr(i, j - i);
        i = j;
    }
    return out;
}

// The name before the head's first '(' ("vec3 expand(vec3 c)" -> "expand"), or "" when the
// head is no function's (a namespace, a struct, an initializer).
std::string function_name(const std::string& head) {
    const std::size_t paren = head.find('(');
    if (paren == std::string::npos || head.find('=') < paren) return "";
    std::size_t end = paren;
    while (end > 0 && std::isspace((unsigned char)head[end - 1])) --end;
    std::size_t begin = end;
    while (begin > 0 && (std::isalnum((unsigned char)head[begin - 1]) || head[begin - 1] == '_' || head[begin - 1] == ':')) --begin;
    const std::string name = head.substr(begin, end - begin);
    for (const char* word : {"if", "for", "while", "switch", "return"})
        if (name == word) return "";
    return name;
}

std::vector<Function> functions_of(const std::string& raw) {
    const std::string s = without_comments(raw);
    std::vector<Function> out;
    std::size_t item = 0;  // where the current top-level item starts (after the last ; or })
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == ';' || s[i] == '}') {
            item = i + 1;
            continue;
        }
        if (s[i] != '{') continue;
        const std::string head = s.substr(item, i - item);
        if (tokens_of(head).rfind("namespace", 0) == 0 || tokens_of(head).rfind("extern", 0) == 0) {
            item = i + 1;  // a namespace's braces: its functions are top-level ones
            continue;
        }
        // The block's end: braces counted, literals skipped.
        std::size_t end = i, depth = 0;
        for (; end < s.size(); ++end) {
            if (s[end] == '"' || s[end] == '\'') {
                end = literal_end(s, end);
            } else if (s[end] == '{') {
                ++depth;
            } else if (s[end] == '}' && --depth == 0) {
                break;
            }
        }
        const std::string name = function_name(head);
        if (!name.empty()) {
            Function f;
            f.name = name + "()";
            f.tokens = tokens_of(s.substr(item, end + 1 - item));
            // The student's: a TODO in it or in the comments between the last item and it.
            f.todo = raw.substr(item, end + 1 - item).find("TODO") != std::string::npos;
            out.push_back(f);
        }
        i = end;
        item = end + 1;
    }
    return out;
}

}  // namespace

std::vector<std::string> changed_given_functions(const std::string& stub, const std::string& submitted) {
    std::multimap<std::string, std::string> theirs;  // name -> tokens (overloads: several)
    for (const Function& f : functions_of(submitted)) theirs.emplace(f.name, f.tokens);
    std::vector<std::string> changed;
    for (const Function& f : functions_of(stub)) {
        if (f.todo) continue;
        bool same = false;
        const auto [from, to] = theirs.equal_range(f.name);
        for (auto it = from; it != to; ++it) same = same || it->second == f.tokens;
        if (!same) changed.push_back(f.name);
    }
    return changed;
}

void attribute_given_code(std::vector<TestResult>& lab_results, const std::vector<std::string>& changed,
                          const std::string& lab_folder) {
    if (changed.empty()) return;
    std::string which;
    for (std::size_t k = 0; k < changed.size(); ++k)
        which += (k == 0 ? "" : k + 1 == changed.size() ? " and " : ", ") + changed[k];
    for (TestResult& t : lab_results) {
        if (!failed_on_result(t)) continue;
        for (const std::string& d : t.diagnostics) t.metrics.push_back("seen here: " + d);
        t.diagnostics = {"you changed given code (" + which + "), which the tests run as shipped: restore it from the stub (labs/" +
                         lab_folder + "/) first; this failure may be only its consequence"};
    }
}

}  // namespace grader
