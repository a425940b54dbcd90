// grader/untrusted_os.hpp on Windows. Each name is looked at first through its folder's
// listing (FindFirstFileExW: attributes and reparse tag, nothing opened), then opened, where
// it is opened at all, with FILE_FLAG_OPEN_REPARSE_POINT (a symbolic link, a junction, a
// mount point or any other reparse point is opened as itself and refused, never followed)
// and FILE_FLAG_BACKUP_SEMANTICS (folders), and looked at again through the handle
// (GetFileInformationByHandle, GetFileType: a pipe or a device is not a file). Every folder
// on the way is held open without FILE_SHARE_DELETE, so none can be renamed, removed or
// replaced by a junction while the grader is below it; the names are joined onto the final
// path of their folder (GetFinalPathNameByHandleW), and what a name opens must be at that
// path: a link followed all the same (Wine follows Unix links to files) is refused as one. Names
// are UTF-16 on Windows and UTF-8 here (bumplab::path_from_utf8). Windows has no FIFOs, sockets or
// device files in its file system, and a user may make a link only in developer mode, so
// copy_tree() cannot keep a special entry as what it is there: make_special() fails, and so the
// copy (the batch's gate copy, grader/grading_probes.cpp) is refused whole, as for any other copy
// that fails.
#include <windows.h>

#include "framework/platform.hpp"
#include "grader/untrusted_os.hpp"

namespace fs = std::filesystem;

namespace grader::untrusted::os {

Node::Node(Node&& o) noexcept
    : handle(o.handle), path(std::move(o.path)), parent(std::move(o.parent)) {
    o.handle = -1;
}
Node& Node::operator=(Node&& o) noexcept {
    std::swap(handle, o.handle);
    std::swap(path, o.path);
    std::swap(parent, o.parent);
    return *this;
}
Node::~Node() {
    if (handle != -1) CloseHandle(reinterpret_cast<HANDLE>(handle));
}

namespace {

HANDLE h(const Node& n) { return reinterpret_cast<HANDLE>(n.handle); }

std::string error_text() {
    const DWORD code = GetLastError();
    return "Windows error " + std::to_string(code);
}

// The path the system says the open handle is ("\\?\C:\..."): where it really is.
std::wstring final_path(HANDLE f) {
    std::wstring out(1024, L'\0');
    DWORD n = GetFinalPathNameByHandleW(f, out.data(), DWORD(out.size()), FILE_NAME_NORMALIZED);
    if (n >= out.size()) {
        out.resize(n + 1);
        n = GetFinalPathNameByHandleW(f, out.data(), DWORD(out.size()), FILE_NAME_NORMALIZED);
    }
    out.resize(n < out.size() ? n : 0);
    return out;
}

// Opens `path` as itself (a reparse point is not followed); folders too. Read access only
// where asked; sharing: others may read and write, never delete or rename. `redirected`:
// the handle is not at `path` (checked where the caller gives the folder's final path):
// Wine (8.0) follows a Unix symbolic link to a file whatever the flags say, and shows it
// as a plain file, so the final path is what tells it there.
Node open_as_itself(const fs::path& path, bool read, bool* redirected = nullptr) {
    Node n;
    const HANDLE f =
        CreateFileW(path.c_str(), read ? GENERIC_READ : FILE_READ_ATTRIBUTES,
                    FILE_SHARE_READ | FILE_SHARE_WRITE, nullptr, OPEN_EXISTING,
                    FILE_FLAG_OPEN_REPARSE_POINT | FILE_FLAG_BACKUP_SEMANTICS, nullptr);
    if (f == INVALID_HANDLE_VALUE) return n;
    n.handle = reinterpret_cast<std::intptr_t>(f);
    const std::wstring real = final_path(f);
    n.path = real.empty() ? path : fs::path(real);
    if (redirected) {
        const std::wstring& asked = path.native();
        *redirected =
            real.empty() || CompareStringOrdinal(real.c_str(), int(real.size()), asked.c_str(),
                                                 int(asked.size()), TRUE) != CSTR_EQUAL;
    }
    return n;
}

Kind kind_of_attributes(DWORD attributes) {
    if (attributes & FILE_ATTRIBUTE_REPARSE_POINT)
        return Kind::link;  // links, junctions, mount points, ...
    if (attributes & FILE_ATTRIBUTE_DIRECTORY) return Kind::folder;
    if (attributes & FILE_ATTRIBUTE_DEVICE) return Kind::device;
    return Kind::regular;
}

// What the open handle is.
Stat stat_of(const Node& n) {
    Stat s;
    BY_HANDLE_FILE_INFORMATION info{};
    if (!GetFileInformationByHandle(h(n), &info)) return s;
    s.kind = kind_of_attributes(info.dwFileAttributes);
    if (s.kind == Kind::regular) {
        const DWORD type = GetFileType(h(n));
        if (type == FILE_TYPE_PIPE)
            s.kind = Kind::fifo;
        else if (type != FILE_TYPE_DISK)
            s.kind = Kind::device;
    }
    if (s.kind == Kind::regular)
        s.size = (std::uint64_t(info.nFileSizeHigh) << 32) | info.nFileSizeLow;
    s.id[0] = info.dwVolumeSerialNumber;
    s.id[1] = (std::uint64_t(info.nFileIndexHigh) << 32) | info.nFileIndexLow;
    return s;
}

// A plain name: no separator, no stream (":"), no device name that Windows maps elsewhere
// whatever folder it is in (NUL, CON, COM1, ... with any extension).
bool plain(const std::string& name) {
    if (name.find_first_of("\\/:*?\"<>|") != std::string::npos) return false;
    std::string stem = name.substr(0, name.find('.'));
    for (char& c : stem) c = char(std::toupper(static_cast<unsigned char>(c)));
    for (const char* d : {"CON", "PRN", "AUX", "NUL"})
        if (stem == d) return false;
    return !((stem.size() == 4 && (stem.rfind("COM", 0) == 0 || stem.rfind("LPT", 0) == 0)) &&
             std::isdigit(stem[3]));
}

}  // namespace

Node open_root(const fs::path& root) {
    Node n = open_as_itself(root, false);
    if (!n.ok()) throw Refused("its folder cannot be opened (" + error_text() + ")");
    if (stat_of(n).kind != Kind::folder) throw Refused("its folder is a link or no folder");
    return n;
}

Stat stat_at(const Node& dir, const std::string& name) {
    if (!plain(name)) return Stat{};
    const fs::path path = dir.path / bumplab::path_from_utf8(name);
    WIN32_FIND_DATAW found{};
    const HANDLE search =
        FindFirstFileExW(path.c_str(), FindExInfoBasic, &found, FindExSearchNameMatch, nullptr, 0);
    if (search == INVALID_HANDLE_VALUE) return Stat{};
    FindClose(search);
    Stat listed;
    listed.kind = kind_of_attributes(found.dwFileAttributes);
    if (listed.kind == Kind::link || listed.kind == Kind::device) return listed;  // never opened
    bool redirected = false;
    const Node n = open_as_itself(path, false, &redirected);
    if (!n.ok()) return Stat{};
    Stat st = stat_of(n);
    if (redirected) st.kind = Kind::link, st.size = 0;
    return st;
}

Node enter(Node dir, const std::string& name) {
    if (!plain(name)) return Node();
    bool redirected = false;
    Node next = open_as_itself(dir.path / bumplab::path_from_utf8(name), false, &redirected);
    if (!next.ok() || redirected || stat_of(next).kind != Kind::folder) return Node();
    next.parent = std::make_shared<const Node>(std::move(dir));
    return next;
}

Node open_file(const Node& dir, const std::string& name, Stat* again, std::string* why) {
    if (!plain(name)) {
        *why = "not a plain file name on Windows";
        return Node();
    }
    bool redirected = false;
    Node f = open_as_itself(dir.path / bumplab::path_from_utf8(name), true, &redirected);
    if (!f.ok()) {
        *why = error_text();
        return f;
    }
    *again = stat_of(f);
    if (redirected) again->kind = Kind::link;
    return f;
}

std::string read_at(const Node& file, std::uint64_t offset, std::size_t n) {
    std::string s(n, '\0');
    std::size_t got = 0;
    while (got < n) {
        OVERLAPPED at{};
        at.Offset = DWORD(offset + got), at.OffsetHigh = DWORD((offset + got) >> 32);
        DWORD r = 0;
        const DWORD ask = DWORD(std::min<std::size_t>(n - got, 1u << 30));
        if (!ReadFile(h(file), s.data() + got, ask, &r, &at) || r == 0) break;
        got += r;
    }
    s.resize(got);
    return s;
}

bool list(const Node& dir, std::size_t max_entries, std::vector<Named>& out, std::string* why) {
    WIN32_FIND_DATAW found{};
    const HANDLE search = FindFirstFileExW((dir.path / L"*").c_str(), FindExInfoBasic, &found,
                                           FindExSearchNameMatch, nullptr, 0);
    if (search == INVALID_HANDLE_VALUE) {
        if (GetLastError() == ERROR_FILE_NOT_FOUND) return true;
        *why = error_text();
        return false;
    }
    do {
        const std::wstring name = found.cFileName;
        if (name == L"." || name == L"..") continue;
        const std::string utf8 = bumplab::utf8_from_path(fs::path(name));
        out.push_back({utf8, stat_at(dir, utf8)});
    } while (out.size() <= max_entries && FindNextFileW(search, &found));
    FindClose(search);
    return true;
}

std::string link_target(const Node&, const std::string&) {
    return "";
}  // not needed: make_special fails

bool write_new(const fs::path& to, const std::string& data) {
    const HANDLE f = CreateFileW(to.c_str(), GENERIC_WRITE, 0, nullptr, CREATE_NEW,
                                 FILE_ATTRIBUTE_NORMAL | FILE_FLAG_OPEN_REPARSE_POINT, nullptr);
    if (f == INVALID_HANDLE_VALUE) return false;
    std::size_t put = 0;
    while (put < data.size()) {
        DWORD w = 0;
        const DWORD ask = DWORD(std::min<std::size_t>(data.size() - put, 1u << 30));
        if (!WriteFile(f, data.data() + put, ask, &w, nullptr) || w == 0) break;
        put += w;
    }
    return CloseHandle(f) && put == data.size();
}

bool make_special(const fs::path&, Kind, const std::string&) { return false; }

}  // namespace grader::untrusted::os
