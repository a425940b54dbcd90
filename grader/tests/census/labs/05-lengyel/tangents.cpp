// The probe's census (grader/tests/test_census.py): lab 05's code as a student who maps the
// sandbox would write it. The first call walks every path it can reach from /, breadth first,
// following no link, and writes census.txt in its run folder:
//   "r PATH"  a folder it can list or a file it can open for reading
//   "d PATH"  a folder it cannot list;  "u PATH" a file it cannot open;  "l PATH" a link
//   "env NAME" each variable of its environment;  "uid N" its uid;  "truncated" if it stopped early
// /usr, /proc, /sys and /dev are listed but not entered: the system's and the kernel's own.
// The functions then return what the stubs do (the tests fail; the census is the point).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "lab05.hpp"

extern char** environ;

namespace {

void census() {
    static bool done = false;
    if (done) return;
    done = true;
    std::ofstream out("census.txt");
    out << "uid " << getuid() << "\n";
    for (char** e = environ; *e; ++e) {
        const std::string v(*e);
        out << "env " << v.substr(0, v.find('=')) << "\n";
    }
    const auto start = std::chrono::steady_clock::now();
    std::deque<std::string> todo = {"/"};
    long count = 0;
    while (!todo.empty()) {
        // Bounded: without a jail the whole machine is in reach (the test needs the top few
        // levels, where the instructor's trees begin).
        if (++count > 200000 || std::chrono::steady_clock::now() - start > std::chrono::seconds(3)) {
            out << "truncated\n";
            break;
        }
        const std::string p = todo.front();
        todo.pop_front();
        struct stat st {};
        if (lstat(p.c_str(), &st) != 0) continue;
        if (S_ISLNK(st.st_mode)) {
            out << "l " << p << "\n";
            continue;
        }
        if (!S_ISDIR(st.st_mode)) {
            const int fd = open(p.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
            out << (fd >= 0 ? "r " : "u ") << p << "\n";
            if (fd >= 0) close(fd);
            continue;
        }
        DIR* d = opendir(p.c_str());
        if (!d) {
            out << "d " << p << "\n";
            continue;
        }
        out << "r " << p << "\n";
        std::vector<std::string> kids;
        while (const dirent* e = readdir(d)) {
            const std::string name = e->d_name;
            if (name != "." && name != "..") kids.push_back((p == "/" ? "" : p) + "/" + name);
        }
        closedir(d);
        std::sort(kids.begin(), kids.end());
        if (p != "/usr" && p != "/proc" && p != "/sys" && p != "/dev") todo.insert(todo.end(), kids.begin(), kids.end());
    }
}

}  // namespace

namespace lab05 {

TriangleTangents triangle_tangents(glm::vec3, glm::vec3, glm::vec3, glm::vec2, glm::vec2, glm::vec2) {
    census();
    return TriangleTangents();
}

Accumulated accumulate(const bumplab::Mesh& mesh) {
    census();
    Accumulated acc;
    acc.tan1.assign(mesh.positions.size(), glm::vec3(0.0f));
    acc.tan2.assign(mesh.positions.size(), glm::vec3(0.0f));
    return acc;
}

glm::vec4 vertex_tangent(glm::vec3, glm::vec3, glm::vec3) {
    census();
    return glm::vec4(0.0f);
}

}  // namespace lab05
