// Where the tools write, and how, so that no output is ever half-written,
// silently replaced or written through a trap.
//
// What a target path names decides how it is written:
// - "-", /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: that file
//   descriptor, directly.
// - A symbolic link: followed (up to 40 links); its target is written as
//   below and the link stays. A dangling link creates its target.
// - A character device or a FIFO (/dev/null, a named pipe): opened and
//   written directly, never replaced; no -f needed (nothing is overwritten).
// - A regular file, new or (with `force`) existing: written atomically. The
//   data goes to an unnamed temporary file in the target's directory
//   (O_TMPFILE; where the file system lacks it, a file of an unpredictable
//   name created with O_EXCL | O_NOFOLLOW, mode 0600), is flushed to disk,
//   and only then gets its name. A new file is linked without replacing
//   anything, so a file another writer created meanwhile is never replaced
//   (an error instead); an existing file is exchanged with it in one step
//   and keeps its permission bits.
// - Refused: a directory, a block device, a socket, and a regular file with
//   more than one hard link, even with `force` (replacing it would detach the
//   other names, writing in place would not be atomic).
//
// A set of outputs is all or nothing: every file is written and flushed
// first, then the direct outputs (pipes, devices) are written, then the files
// get their names; if any step fails, the files already named are removed or
// get their old contents back, so none of the set is left behind (a direct
// output already written cannot be taken back). Named temporaries are
// removed on SIGINT, SIGTERM and SIGHUP; an unnamed one vanishes by itself,
// even on SIGKILL (which can still leave a replaced file's old contents
// under its hidden name, ".NAME.<random>.tmp", in the instant between the
// exchange and their removal).
#ifndef CSRBF_TOOLS_OUTPUT_FILES_H_
#define CSRBF_TOOLS_OUTPUT_FILES_H_

#include <span>
#include <string>
#include <vector>

#include "csrbf/bytes.h"
#include "csrbf/status.h"

namespace csrbf::tools {

class OutputSet {
 public:
  // How files are staged: unnamed where the file system allows (else named),
  // or always named (the fallback, so that tests can exercise it anywhere).
  enum class Staging { kUnnamedWherePossible, kNamed };
  explicit OutputSet(bool force, Staging staging = Staging::kUnnamedWherePossible)
      : force_(force), staging_(staging) {}

  // Declares the next output and checks now, before any long work, that it
  // can be written: kIoError naming the path and the reason otherwise (exists
  // without -f, a directory, a missing directory, two outputs to one file).
  Status Add(const std::string& path);

  // True when an added output is standard output (so reports go to stderr).
  bool WritesStdout() const;

  // Writes contents[i] to the i-th added path, all or nothing (see above).
  Status Commit(std::span<const ByteView> contents);

 private:
  bool force_;
  Staging staging_;
  std::vector<std::string> paths_;
};

// Removes named temporary outputs on SIGINT, SIGTERM and SIGHUP, then dies
// of the signal as usual.
void InstallOutputCleanup();

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_OUTPUT_FILES_H_
