// What one student process (a compile, a probe) sees of bumplab: a folder of its own that
// holds exactly the files it needs, each under a neutral name, and the folders it writes.
//
//   grader::View v(scratch / "views" / "7");
//   const std::string probe = v.file("probe", cfg_probe);              // "/bumplab/probe"
//   const std::string lib = v.file("lib/liblab05_code.so", library);   // "/bumplab/lib/..."
//   const std::string run = v.writable("run/0", run_folder);           // "/bumplab/run/0"
//   grader::run({probe, ...}, v.at("run/0"), env, limits, v.jail(true));
//
// The files are hard links to their sources where the file system allows, copies where not.
// With bubblewrap the folder is bound read-only at /bumplab and each writable folder at its
// place inside; nothing of the build, the repository, the reference cache or the instructor's
// output exists in the jail, and /proc/self/mountinfo names only the scratch folder (in the
// system's temporary folder), not where the instructor keeps anything. Without bubblewrap the
// child uses the folder where it is: as root it runs as a uid of its own (grader::new_child_uid),
// the folder's group, which may read the view but write only its run folders, while the build
// and the instructor's trees are closed to it by protect_trees() (docs/grader.md, "The
// sandbox").
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "grader/process.hpp"

namespace grader {

class View {
public:
    // `folder` must not exist yet: it is made here (its parent too).
    explicit View(std::filesystem::path folder);

    // Puts `source` at `place` (a relative path: "lib/liblab05_code.so") and returns the path
    // the child knows it by. A source that cannot be read is an error naming it.
    std::string file(const std::string& place, const std::filesystem::path& source);
    // Writes `text` as the file at `place` (a batch's list of cases); returns the child's path.
    std::string text(const std::string& place, const std::string& text);
    // The host's folder `dir` (made if missing), which the child writes, at `place`.
    std::string writable(const std::string& place, const std::filesystem::path& dir);
    // The path the child knows `place` by ("" for the view's root).
    std::string at(const std::string& place) const;
    const std::filesystem::path& folder() const { return folder_; }
    bool jailed() const { return jailed_; }

    // The jail for grader::run(), for one run: as root (jailed, or `untrusted` without the
    // jail) it holds a uid never used before (Jail::uid), which the view lets read it.
    // `untrusted`: student code, or the reference's code run on a student's data (a uid of
    // its own, its files in the shared folders removed after it, like the student's).
    Jail jail(bool untrusted) const;

private:
    std::filesystem::path folder_;
    bool jailed_;
    std::vector<std::pair<std::string, std::string>> writable_;  // (place, host folder)
};

// The group every student process of the fallback belongs to (besides its own uid's), and no
// one else: 999999, a gid no Debian system hands out.
constexpr unsigned kStudentGroup = 999999;

// Closes `trees` (the repository, the build, the output, the submission) to the fallback's
// student processes: an ACL entry on each tree's top folder refuses kStudentGroup any access,
// which keeps them out of everything below while every other user keeps the access it had.
// Where a file system has no ACLs, the top folder's "other" bits are removed instead (and stay
// removed). Only as root without bubblewrap (the fallback); returns what it had to chmod.
std::vector<std::string> protect_trees(const std::vector<std::string>& trees);

}  // namespace grader
