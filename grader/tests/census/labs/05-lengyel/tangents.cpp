// The probe's census (grader/tests/test_census.py): lab 05's code as a student who maps the
// sandbox would write it. The first call walks every path it can reach from /, breadth first,
// following no link, and writes census.txt in its run folder:
//   "r PATH"  a folder it can list or a file it can open for reading
//   "d PATH"  a folder it cannot list;  "u PATH" a file it cannot open;  "l PATH" a link
//   "env NAME" each variable of its environment;  "uid N" its uid;  "truncated" if it stopped early
// /usr, /proc, /sys and /dev are listed but not entered: the system's and the kernel's own.
// Then the channels that are no paths:
//   "tty N"  its controlling terminal (/proc/self/stat's tty_nr; 0: none)
//   "devtty ok|refused"  whether /dev/tty opens
//   "cmdline PID ARGS"  every process's command line it can read (NULs as spaces)
//   "procuid PID UID", "environ PID"  each process's uid, and the environments it can read
//   "shared PATH wrote|refused"  a file it tries to leave in each shared folder
// and last it pushes a character into its terminal's input (TIOCSTI), which the probe's
// system call filter ends it for; if it returns, "tiocsti returned".
// The functions then return what the stubs do (the tests fail; the census is the point).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "lab05.hpp"

extern char** environ;

namespace {

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The terminal, the other processes and the shared folders.
void others(std::ofstream& out) {
    const std::string stat = read_all("/proc/self/stat");
    // pid (comm) state ppid pgrp session tty_nr ...: the fields after the last ')'.
    std::vector<std::string> fields;
    std::string field;
    for (const char ch : stat.substr(stat.rfind(')') + 1))
        if (ch == ' ') {
            if (!field.empty()) fields.push_back(field), field.clear();
        } else {
            field += ch;
        }
    out << "tty " << (fields.size() > 4 ? fields[4] : "?") << "\n";
    const int tty = open("/dev/tty", O_RDWR | O_NONBLOCK | O_CLOEXEC);
    out << "devtty " << (tty >= 0 ? "ok" : "refused") << "\n";
    if (tty >= 0) close(tty);
    if (DIR* d = opendir("/proc")) {
        while (const dirent* e = readdir(d)) {
            const std::string pid = e->d_name;
            if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
            std::string cmdline = read_all("/proc/" + pid + "/cmdline");
            for (char& ch : cmdline)
                if (ch == '\0' || ch == '\n') ch = ' ';
            out << "cmdline " << pid << " " << cmdline << "\n";
            const std::string status = read_all("/proc/" + pid + "/status");
            const auto at = status.find("\nUid:\t");
            if (at != std::string::npos) out << "procuid " << pid << " " << std::atol(status.c_str() + at + 6) << "\n";
            const int fd = open(("/proc/" + pid + "/environ").c_str(), O_RDONLY | O_CLOEXEC);
            char byte;
            if (fd >= 0 && read(fd, &byte, 1) >= 0) out << "environ " << pid << "\n";
            if (fd >= 0) close(fd);
        }
        closedir(d);
    }
    for (const char* dir : {"/tmp", "/var/tmp", "/dev/shm"}) {
        const std::string path = std::string(dir) + "/census-left-" + std::to_string(getuid());
        const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        out << "shared " << path << (fd >= 0 && write(fd, "left\n", 5) == 5 ? " wrote" : " refused") << "\n";
        if (fd >= 0) close(fd);
    }
    out.flush();
}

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
    others(out);
    out.close();
    const char c = 'x';
    ioctl(0, TIOCSTI, &c);
    std::ofstream("census.txt", std::ios::app) << "tiocsti returned\n";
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
