#include "tools/common/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

namespace csrbf::tools {
namespace {

// ---- Named temporaries, removed by the signal handler. Fixed buffers: the
// handler may only call async-signal-safe functions. Slots are changed with
// the signals blocked, so the handler never sees half a name.

constexpr int kPendingSlots = 16;
char g_pending[kPendingSlots][4096];

sigset_t CleanupSignals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGHUP);
  return s;
}

class SignalsBlocked {
 public:
  SignalsBlocked() {
    const sigset_t s = CleanupSignals();
    sigprocmask(SIG_BLOCK, &s, &old_);
  }
  ~SignalsBlocked() { sigprocmask(SIG_SETMASK, &old_, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t old_;
};

void OnSignal(int sig) {
  for (char* name : g_pending)
    if (name[0]) unlink(name);
  signal(sig, SIG_DFL);
  raise(sig);
}

// Returns the slot holding `name`, or -1 when none is free.
int RegisterPending(const std::string& name) {
  if (name.size() >= sizeof g_pending[0]) return -1;
  SignalsBlocked blocked;
  for (int i = 0; i < kPendingSlots; ++i) {
    if (g_pending[i][0]) continue;
    std::memcpy(g_pending[i], name.c_str(), name.size() + 1);
    return i;
  }
  return -1;
}

void ReleasePending(int* slot) {
  if (*slot < 0) return;
  SignalsBlocked blocked;
  g_pending[*slot][0] = 0;
  *slot = -1;
}

// ---- Errors

Status IoError(const std::string& path, const std::string& what) {
  return Status(ErrorCode::kIoError, path + ": " + what + ": " + std::strerror(errno));
}
Status Refused(const std::string& path, const std::string& why) {
  return Status(ErrorCode::kIoError, path + ": " + why);
}

Status WriteAll(int fd, ByteView data, const std::string& name) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EPIPE) return IoError(name, "write failed (the reader closed the pipe)");
      return IoError(name, "write failed");
    }
    done += size_t(n);
  }
  return Status::Ok();
}

// ---- What a path names

enum class Kind {
  kDescriptor,   // an open file descriptor: -, /dev/stdout, /dev/fd/N
  kDirect,       // a character device or FIFO, opened and written as is
  kNewFile,      // a regular file to create
  kReplaceFile,  // an existing regular file to replace (-f)
};

struct Target {
  Kind kind = Kind::kNewFile;
  int fd = -1;       // kDescriptor
  std::string path;  // the path written after following links
  mode_t mode = 0;   // kReplaceFile: the permission bits it keeps
  // Identity, to find two outputs to one file: the file's (kDirect,
  // kReplaceFile) or its directory's with its name (kNewFile).
  dev_t dev = 0;
  ino_t ino = 0;
};

std::string DirName(const std::string& p) {
  const size_t s = p.rfind('/');
  if (s == std::string::npos) return ".";
  return s == 0 ? "/" : p.substr(0, s);
}

std::string BaseName(const std::string& p) {
  const size_t s = p.rfind('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

// The descriptor a path names by itself, or -1.
int DescriptorOf(const std::string& p) {
  if (p == "-" || p == "/dev/stdout") return STDOUT_FILENO;
  if (p == "/dev/stderr") return STDERR_FILENO;
  for (const char* prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    const size_t n = std::strlen(prefix);
    if (p.compare(0, n, prefix) != 0 || p.size() == n || p.size() > n + 9) continue;
    int fd = 0;
    for (size_t i = n; i < p.size(); ++i) {
      if (p[i] < '0' || p[i] > '9') return -1;
      fd = fd * 10 + (p[i] - '0');
    }
    return fd;
  }
  return -1;
}

// Checks that a file can be created in `dir`; `t` gets the directory's identity.
Status CheckCreatableIn(const std::string& given, const std::string& dir, Target* t) {
  struct stat ds;
  if (stat(dir.c_str(), &ds) != 0) return IoError(given, "cannot create a file in " + dir);
  if (!S_ISDIR(ds.st_mode)) return Refused(given, dir + " is not a directory");
  if (access(dir.c_str(), W_OK | X_OK) != 0) return IoError(given, "cannot create a file in " + dir);
  t->dev = ds.st_dev;
  t->ino = ds.st_ino;
  return Status::Ok();
}

Result<Target> Resolve(const std::string& given, bool force) {
  std::string path = given;
  for (int links = 0; links <= 40; ++links) {
    Target t;
    if ((t.fd = DescriptorOf(path)) >= 0) {
      t.kind = Kind::kDescriptor;
      return t;
    }
    t.path = path;
    struct stat st;
    if (lstat(path.c_str(), &st) != 0) {
      if (errno != ENOENT) return IoError(given, "cannot look it up");
      CSRBF_RETURN_IF_ERROR(CheckCreatableIn(given, DirName(path), &t));
      t.kind = Kind::kNewFile;
      return t;
    }
    if (S_ISLNK(st.st_mode)) {
      char buf[4096];
      const ssize_t n = readlink(path.c_str(), buf, sizeof buf);
      if (n < 0) return IoError(given, "cannot read the symbolic link " + path);
      if (n == ssize_t(sizeof buf)) return Refused(given, "symbolic link target too long");
      const std::string link(buf, size_t(n));
      path = link[0] == '/' ? link : DirName(path) + "/" + link;
      continue;
    }
    // Name where a link led, so the message says what was found there.
    const std::string what = path == given ? given : given + " (-> " + path + ")";
    t.dev = st.st_dev;
    t.ino = st.st_ino;
    if (S_ISREG(st.st_mode)) {
      if (st.st_nlink > 1)
        return Refused(what, "has " + std::to_string(st.st_nlink) +
                                 " hard links; not replaced, even with -f (that would detach the "
                                 "other names); remove it or write elsewhere");
      if (!force) return Refused(what, "already exists (use -f to overwrite)");
      Target dir;
      CSRBF_RETURN_IF_ERROR(CheckCreatableIn(what, DirName(path), &dir));
      t.kind = Kind::kReplaceFile;
      t.mode = st.st_mode & 0777;
      return t;
    }
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      t.kind = Kind::kDirect;
      return t;
    }
    if (S_ISDIR(st.st_mode)) return Refused(what, "is a directory");
    if (S_ISBLK(st.st_mode)) return Refused(what, "is a block device; not written");
    return Refused(what, "is a socket or another special file; not written");
  }
  return Refused(given, "too many levels of symbolic links");
}

bool SameTarget(const Target& a, const Target& b) {
  if (a.kind == Kind::kDescriptor || b.kind == Kind::kDescriptor)
    return a.kind == b.kind && a.fd == b.fd;
  if (a.kind == Kind::kDirect || b.kind == Kind::kDirect) return false;  // /dev/null twice is fine
  if ((a.kind == Kind::kNewFile) != (b.kind == Kind::kNewFile)) return false;
  return a.dev == b.dev && a.ino == b.ino &&
         (a.kind != Kind::kNewFile || BaseName(a.path) == BaseName(b.path));
}

// ---- Staging and naming files

// A temporary holding one output's data until it gets its name.
struct Staged {
  int fd = -1;
  std::string temp;  // its name, when it has one (named fallback, or linked for an exchange)
  int slot = -1;     // signal-cleanup slot of `temp`
  bool named = false;      // the target name refers to the new file
  bool exchanged = false;  // `temp` now holds the target's old file
};

mode_t CurrentUmask() {
  const mode_t m = umask(0);
  umask(m);
  return m;
}

// Linking an unnamed file goes through /proc/self/fd (linkat's AT_EMPTY_PATH
// needs a capability); without /proc, named temporaries are used.
bool CanNameUnnamedFiles() { return access("/proc/self/fd", X_OK) == 0; }

std::string ProcFd(int fd) { return "/proc/self/fd/" + std::to_string(fd); }

// ".<base>.<12 random hex digits>.tmp" in `dir`: unpredictable, so nobody can
// plant a link at it in advance (and O_EXCL refuses one planted anyway).
std::string UniqueName(const std::string& dir, const std::string& base) {
  static unsigned counter = 0;
  unsigned char r[6];
  if (getrandom(r, sizeof r, 0) != ssize_t(sizeof r)) {
    const unsigned long x = (unsigned long)getpid() * 2654435761u ^ (unsigned long)time(nullptr) ^
                            ++counter * 40503u;
    for (size_t i = 0; i < sizeof r; ++i) r[i] = (unsigned char)(x >> (8 * i % 64));
  }
  char hex[13];
  for (size_t i = 0; i < sizeof r; ++i) std::snprintf(hex + 2 * i, 3, "%02x", r[i]);
  return dir + "/." + base + "." + hex + ".tmp";
}

// Creates a named temporary next to `target` (O_EXCL | O_NOFOLLOW).
Status CreateNamedTemp(const std::string& given, const std::string& target, Staged* s) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = UniqueName(DirName(target), BaseName(target));
    s->slot = RegisterPending(name);
    if (s->slot < 0) return Refused(given, "too many temporary files");
    s->fd = open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (s->fd >= 0) {
      s->temp = name;
      return Status::Ok();
    }
    const int err = errno;
    ReleasePending(&s->slot);
    errno = err;
    if (err != EEXIST) return IoError(given, "cannot create a temporary file in " + DirName(target));
  }
  return Refused(given, "cannot find a free temporary name");
}

// Gives the unnamed temporary a unique name beside `target` (for an exchange).
Status NameTemp(const std::string& given, const std::string& target, Staged* s) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = UniqueName(DirName(target), BaseName(target));
    s->slot = RegisterPending(name);
    if (s->slot < 0) return Refused(given, "too many temporary files");
    if (linkat(AT_FDCWD, ProcFd(s->fd).c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0) {
      s->temp = name;
      return Status::Ok();
    }
    const int err = errno;
    ReleasePending(&s->slot);
    errno = err;
    if (err != EEXIST) return IoError(given, "cannot link the temporary file");
  }
  return Refused(given, "cannot find a free temporary name");
}

Status Stage(const std::string& given, const Target& t, ByteView data, bool unnamed, Staged* s) {
  if (unnamed && CanNameUnnamedFiles())
    s->fd = open(DirName(t.path).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
  if (s->fd < 0) CSRBF_RETURN_IF_ERROR(CreateNamedTemp(given, t.path, s));
  const mode_t mode = t.kind == Kind::kReplaceFile ? t.mode : (0666 & ~CurrentUmask());
  if (fchmod(s->fd, mode) != 0) return IoError(given, "cannot set the permissions");
  CSRBF_RETURN_IF_ERROR(WriteAll(s->fd, data, given));
  if (fsync(s->fd) != 0) return IoError(given, "fsync failed");
  return Status::Ok();
}

// Gives the staged file the target's name (see the header for the rules).
Status Name(const std::string& given, const Target& t, Staged* s) {
  if (t.kind == Kind::kNewFile) {
    int rc;
    if (s->temp.empty()) {
      rc = linkat(AT_FDCWD, ProcFd(s->fd).c_str(), AT_FDCWD, t.path.c_str(), AT_SYMLINK_FOLLOW);
    } else {
      rc = renameat2(AT_FDCWD, s->temp.c_str(), AT_FDCWD, t.path.c_str(), RENAME_NOREPLACE);
      if (rc != 0 && (errno == EINVAL || errno == ENOSYS)) {  // no renameat2 here: link + unlink
        rc = link(s->temp.c_str(), t.path.c_str());
        if (rc == 0) unlink(s->temp.c_str());
      }
      if (rc == 0) {
        s->temp.clear();
        ReleasePending(&s->slot);
      }
    }
    if (rc != 0 && errno == EEXIST)
      return Refused(given, "was created by someone else while this was written; not replaced "
                            "(use -f to overwrite)");
    if (rc != 0) return IoError(given, "cannot create");
    s->named = true;
    return Status::Ok();
  }
  if (s->temp.empty()) CSRBF_RETURN_IF_ERROR(NameTemp(given, t.path, s));
  if (renameat2(AT_FDCWD, s->temp.c_str(), AT_FDCWD, t.path.c_str(), RENAME_EXCHANGE) == 0) {
    s->exchanged = true;  // the old file now sits at temp, until the set is complete
    return Status::Ok();
  }
  // No atomic exchange here (or the target went away): replace, irreversibly.
  if (std::rename(s->temp.c_str(), t.path.c_str()) != 0) return IoError(given, "cannot replace");
  s->temp.clear();
  ReleasePending(&s->slot);
  s->named = true;
  return Status::Ok();
}

// Takes a named file back: the old contents return, or the new file goes.
void Unname(const Target& t, Staged* s) {
  if (s->exchanged) {
    if (renameat2(AT_FDCWD, s->temp.c_str(), AT_FDCWD, t.path.c_str(), RENAME_EXCHANGE) != 0) {
      // Keep the old file under the temporary name rather than lose it.
      s->temp.clear();
      ReleasePending(&s->slot);
    }
    s->exchanged = false;  // temp, if any, holds the new file again and is removed with it
    return;
  }
  if (!s->named || t.kind != Kind::kNewFile) return;
  struct stat mine, there;
  // Only if the name still refers to this file.
  if (fstat(s->fd, &mine) == 0 && lstat(t.path.c_str(), &there) == 0 && mine.st_dev == there.st_dev &&
      mine.st_ino == there.st_ino)
    unlink(t.path.c_str());
  s->named = false;
}

// Closes a staged file and removes its temporary name (after an exchange,
// that is the old file).
void Release(Staged* s) {
  if (s->fd >= 0) close(s->fd);
  s->fd = -1;
  if (!s->temp.empty()) unlink(s->temp.c_str());
  s->temp.clear();
  ReleasePending(&s->slot);
}

Status WriteDirect(const std::string& given, const Target& t, ByteView data) {
  if (t.kind == Kind::kDescriptor) {
    const std::string name = t.fd == STDOUT_FILENO ? "standard output" : given;
    return WriteAll(t.fd, data, name);
  }
  const int fd = open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return IoError(given, "cannot open");
  Status s = WriteAll(fd, data, given);
  if (close(fd) != 0 && s.ok()) s = IoError(given, "close failed");
  return s;
}

bool IsFile(Kind k) { return k == Kind::kNewFile || k == Kind::kReplaceFile; }

}  // namespace

void InstallOutputCleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) signal(sig, OnSignal);
}

Status OutputSet::Add(const std::string& path) {
  CSRBF_ASSIGN_OR_RETURN(Target t, Resolve(path, force_));
  for (const std::string& earlier : paths_) {
    auto e = Resolve(earlier, true);
    if (e.ok() && SameTarget(*e, t))
      return Status(ErrorCode::kIoError, path + ": is also the output " + earlier);
  }
  paths_.push_back(path);
  return Status::Ok();
}

bool OutputSet::WritesStdout() const {
  struct stat out;
  const bool have_out = fstat(STDOUT_FILENO, &out) == 0;
  for (const std::string& p : paths_) {
    auto t = Resolve(p, true);
    if (!t.ok()) continue;
    if (t->kind == Kind::kDescriptor && t->fd == STDOUT_FILENO) return true;
    if (have_out && t->kind != Kind::kNewFile && t->kind != Kind::kDescriptor && t->dev == out.st_dev &&
        t->ino == out.st_ino)
      return true;
  }
  return false;
}

Status OutputSet::Commit(std::span<const ByteView> contents) {
  if (contents.size() != paths_.size())
    return Status(ErrorCode::kInvalidArgument, "OutputSet: one content per output");
  const size_t n = paths_.size();
  // Resolved again: the file system may have changed during the long work.
  std::vector<Target> targets;
  for (const std::string& p : paths_) {
    CSRBF_ASSIGN_OR_RETURN(Target t, Resolve(p, force_));
    targets.push_back(std::move(t));
  }
  std::vector<Staged> staged(n);
  auto release_all = [&] {
    for (Staged& s : staged) Release(&s);
  };
  for (size_t i = 0; i < n; ++i) {
    if (!IsFile(targets[i].kind)) continue;
    if (Status s = Stage(paths_[i], targets[i], contents[i],
                         staging_ == Staging::kUnnamedWherePossible, &staged[i]);
        !s.ok()) {
      release_all();
      return s;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (IsFile(targets[i].kind)) continue;
    if (Status s = WriteDirect(paths_[i], targets[i], contents[i]); !s.ok()) {
      release_all();
      return s;
    }
  }
  // Naming is not interrupted halfway: a signal waits until the set is
  // complete or taken back.
  SignalsBlocked blocked;
  for (size_t i = 0; i < n; ++i) {
    if (!IsFile(targets[i].kind)) continue;
    if (Status s = Name(paths_[i], targets[i], &staged[i]); !s.ok()) {
      for (size_t j = i; j-- > 0;)
        if (IsFile(targets[j].kind)) Unname(targets[j], &staged[j]);
      release_all();
      return s;
    }
  }
  release_all();
  return Status::Ok();
}

}  // namespace csrbf::tools
