#include "files.h"

#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <cctype>
#include <ctime>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <random>
#include <thread>

namespace kaiten {

namespace fs = std::filesystem;

namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }
std::string errno_text(int e) { return std::strerror(e); }
std::string with_article(const std::string& noun) {  // "an image file", "a mesh file"
  return (std::string("aeiou").find(noun.empty() ? 'x' : noun[0]) != std::string::npos ? "an " : "a ") + noun;
}

std::string kind_of(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

std::optional<struct stat> stat_of(const fs::path& p, bool follow = true) {
  struct stat st {};
  if ((follow ? ::stat(p.c_str(), &st) : ::lstat(p.c_str(), &st)) != 0) return std::nullopt;
  return st;
}

FileId id_of(const struct stat& st) { return {st.st_dev, st.st_ino}; }

// ---- The table of live temporaries, and the signal handler that removes them. ----
//
// Slots are claimed with a compare-exchange and published with a release store, so the
// handler (which may run on any thread, at any moment) sees only complete names. Signals
// are blocked in the writing thread while it registers, creates, renames and unregisters a
// temporary, so the handler never runs there mid-way; but the other threads go on while it
// runs. So a slot is claimed before its file is created (kCreating) and goes live once it
// is, and the handler first says it is stopping: a writer that has claimed a slot either
// sees that and creates nothing, or the handler sees its slot and waits out the creation
// (both sides store, then load, sequentially consistent: one of them sees the other).
constexpr int kSlots = 64;
enum SlotState : int { kFree = 0, kFilling = 1, kCreating = 2, kLive = 3 };
std::atomic<bool> stopping{false};  // a handled signal is ending the process: no new temporaries
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
Slot slots[kSlots];
// Every signal whose default action ends the process (SIGKILL and SIGSTOP cannot be caught):
// a file too large for `ulimit -f` (SIGXFSZ) or a closed pipe (SIGPIPE) too.
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF};
struct sigaction previous_action[NSIG];

// What stands when a signal ends the command (set_stop_note), written by the handler: a
// buffer filled before it is published, so the handler reads a whole note or none.
char stop_note[512] = "";
std::atomic<bool> stop_note_ready{false};

// The signal's name, and what usually sends it, for the handler's line.
const char* signal_words(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT (Ctrl-C)";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP (its terminal closed)";
    case SIGQUIT: return "SIGQUIT";
    case SIGPIPE: return "SIGPIPE (a pipe it wrote to was closed)";
    case SIGXFSZ: return "SIGXFSZ (a file passed the size limit, ulimit -f)";
    case SIGXCPU: return "SIGXCPU (it passed its CPU time limit, ulimit -t)";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGALRM: return "SIGALRM";
    case SIGVTALRM: return "SIGVTALRM";
    case SIGPROF: return "SIGPROF";
    default: return "a signal";
  }
}

// write(2) of a C string: async-signal-safe, unlike stdio.
void say(const char* text) {
  std::size_t n = 0;
  while (text[n]) ++n;
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, text, n);
    if (w <= 0) return;
    text += w, n -= std::size_t(w);
  }
}

extern "C" void remove_temporaries_and_reraise(int sig) {
  const int saved_errno = errno;
  const bool first = !stopping.exchange(true, std::memory_order_seq_cst);
  int removed = 0;
  for (Slot& s : slots) {
    int state = s.state.load(std::memory_order_seq_cst);
    while (state == kFilling || state == kCreating) state = s.state.load(std::memory_order_acquire);  // another thread's open(), in flight
    if (state == kLive && ::unlink(s.path) == 0) ++removed;  // async-signal-safe
  }
  if (first) {  // one line, whatever thread the signal came to, and however many came
    char count[24];
    int k = 0;
    char digits[12];
    int d = 0;
    for (int v = removed; v > 0 || d == 0; v /= 10) digits[d++] = char('0' + v % 10);
    while (d > 0) count[k++] = digits[--d];
    count[k] = '\0';
    say("kaiten: stopped by "), say(signal_words(sig));
    if (removed > 0) say("; "), say(count), say(removed == 1 ? " unfinished file removed" : " unfinished files removed");
    if (stop_note_ready.load(std::memory_order_acquire)) say("; "), say(stop_note);
    say("\n");
  }
  ::sigaction(sig, &previous_action[sig], nullptr);
  ::raise(sig);  // pending until this handler returns; then the previous action (by default: terminate)
  errno = saved_errno;
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kSignals) {
      struct sigaction old {};
      ::sigaction(sig, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // e.g. SIGHUP under nohup: keep ignoring it
      previous_action[sig] = old;
      struct sigaction act {};
      act.sa_handler = remove_temporaries_and_reraise;
      sigfillset(&act.sa_mask);
      ::sigaction(sig, &act, nullptr);
    }
  });
}

}  // namespace

void set_stop_note(std::string_view note) {
  install_handlers();  // from now on, not only once a temporary exists
  stop_note_ready.store(false, std::memory_order_release);
  const std::size_t n = std::min(note.size(), sizeof stop_note - 1);
  std::memcpy(stop_note, note.data(), n);
  stop_note[n] = '\0';
  stop_note_ready.store(true, std::memory_order_release);
}

namespace {

// Blocks the cleanup signals in this thread while alive.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kSignals) sigaddset(&set, sig);
    ::pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t old_;
};

int claim_slot(const std::string& path) {
  for (;;) {
    for (int i = 0; i < kSlots; ++i) {
      int expected = kFree;
      if (slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) {
        std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
        slots[i].state.store(kCreating, std::memory_order_seq_cst);  // live once the file exists
        return i;
      }
    }
    std::this_thread::yield();  // 64 writes in flight at once: wait for one to finish
  }
}

std::string random_suffix() {
  thread_local std::mt19937_64 rng{std::random_device{}() ^ (std::uint64_t(::getpid()) << 32) ^
                                   std::hash<std::thread::id>{}(std::this_thread::get_id())};
  static constexpr char kChars[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string s(8, ' ');
  for (char& c : s) c = kChars[rng() % (sizeof kChars - 1)];
  return s;
}

}  // namespace

namespace {

// The folder a target resolved into, opened one component at a time with O_NOFOLLOW: every
// name of it is a real folder now (the path was resolved, links and all, so a link in it is
// one swapped in since). The temporary is made, and renamed into place, through this
// descriptor: a folder replaced by a link a moment after the last check is never written
// through, and a folder moved away takes the file with it, where its frames are.
int open_folder_nofollow(const fs::path& folder, const fs::path& shown) {
  int fd = ::open("/", O_PATH | O_DIRECTORY | O_CLOEXEC);
  for (const fs::path& part : folder.relative_path()) {
    if (fd < 0) break;
    const int next = ::openat(fd, part.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const int e = errno;
    ::close(fd);
    fd = next, errno = e;
  }
  if (fd < 0)
    throw FileError(shown.string() + ": not written: " + quoted(folder) + (errno == ELOOP || errno == ENOTDIR
                                                                               ? " was replaced by a link or a file while kaiten was writing"
                                                                               : " cannot be opened: " + errno_text(errno)));
  return fd;
}

}  // namespace

// A temporary file beside a target, registered for cleanup until committed or destroyed.
class Temporary {
 public:
  Temporary(const fs::path& folder, const fs::path& shown) : shown_(shown), dir_fd_(open_folder_nofollow(folder, shown)) {
    install_handlers();
    std::string ext = shown.extension().string();  // OpenImageIO and people recognise the kind
    if (ext.size() > 16) ext.clear();
    for (int attempt = 0; attempt < 100; ++attempt) {
      name_ = ".kaiten-" + random_suffix() + ext;
      path_ = folder / name_;
      if (path_.native().size() >= PATH_MAX) fail(FileError(shown.string() + ": the folder's path is too long to write in"));
      const SignalsHeld held;
      const int slot = claim_slot(path_.native());  // before the file: a handler on another thread waits for it
      if (stopping.load(std::memory_order_seq_cst)) {
        slots[slot].state.store(kFree, std::memory_order_release);
        fail(FileError(shown.string() + ": not written: a signal is ending kaiten"));
      }
      fd_ = ::openat(dir_fd_, name_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666);
      slots[slot].state.store(fd_ >= 0 ? kLive : kFree, std::memory_order_release);
      if (fd_ >= 0) {
        slot_ = slot;
        // Held until the temporary is renamed or removed, and dropped by the kernel when the
        // process dies, even by SIGKILL: sweep_temporaries() removes only unlocked ones.
        lock_fd_ = ::fcntl(fd_, F_DUPFD_CLOEXEC, 0);
        if (lock_fd_ >= 0) ::flock(lock_fd_, LOCK_EX | LOCK_NB);
        return;
      }
      if (errno != EEXIST) fail(FileError(shown.string() + ": cannot create a file in " + quoted(folder) + ": " + errno_text(errno)));
    }
    fail(FileError(shown.string() + ": cannot find a free temporary name in " + quoted(folder)));
  }
  ~Temporary() {
    if (fd_ >= 0) ::close(fd_);
    if (slot_ >= 0) {
      const SignalsHeld held;
      ::unlinkat(dir_fd_, name_.c_str(), 0);
      slots[slot_].state.store(kFree, std::memory_order_release);
    }
    if (lock_fd_ >= 0) ::close(lock_fd_);  // after the unlink or the rename: never a live temporary unlocked
    ::close(dir_fd_);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;

  int fd() const { return fd_; }
  const fs::path& path() const { return path_; }
  // Refuses a temporary that is no longer the file kaiten made: renamed away, or replaced
  // (by a link, say) while another program wrote it.
  void check_unmoved() const {
    struct stat mine {}, named {};
    if (fd_ < 0 || ::fstat(fd_, &mine) != 0 || ::fstatat(dir_fd_, name_.c_str(), &named, AT_SYMLINK_NOFOLLOW) != 0 || id_of(named) != id_of(mine))
      throw FileError(shown_.string() + ": its temporary " + quoted(path_) + " was moved or replaced while it was written; left alone");
  }
  void write_all(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, std::min<std::size_t>(bytes.size() - done, 1 << 30));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw FileError(shown_.string() + ": cannot write: " + errno_text(n < 0 ? errno : ENOSPC));
      done += std::size_t(n);
    }
  }
  void finish(std::optional<mode_t> mode, Durability durability) {
    if (mode) ::fchmod(fd_, *mode & 07777);  // an overwritten file keeps its permissions
    if (durability == Durability::Synced && ::fsync(fd_) != 0)
      throw FileError(shown_.string() + ": cannot flush to disk: " + errno_text(errno));
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw FileError(shown_.string() + ": cannot write: " + errno_text(errno));
  }
  // Rename over `target`, refusing at the last moment if something not a regular file
  // has appeared there.
  // `target` is a name in the temporary's folder (resolved by Outputs).
  void commit(const fs::path& target) {
    const SignalsHeld held;
    const std::string name = target.filename().string();
    if (struct stat st {}; ::fstatat(dir_fd_, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
      throw FileError(shown_.string() + ": became " + kind_of(st.st_mode) + " while kaiten was writing; left alone");
    if (::renameat(dir_fd_, name_.c_str(), dir_fd_, name.c_str()) != 0)
      throw FileError(shown_.string() + ": cannot move the finished file into place: " + errno_text(errno));
    slots[slot_].state.store(kFree, std::memory_order_release);
    slot_ = -1;
  }

 private:
  [[noreturn]] void fail(const FileError& e) {
    ::close(dir_fd_);  // the destructor does not run for a constructor that throws
    throw e;
  }
  fs::path shown_, path_;
  std::string name_;  // path_'s name in dir_fd_
  int dir_fd_;
  int fd_ = -1, slot_ = -1, lock_fd_ = -1;
};

namespace {

void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool inside(const fs::path& path, const fs::path& folder) {
  const fs::path rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

// Exactly the names Temporary makes: ".kaiten-", 8 of [a-z0-9], and the target's extension
// (a dot and at most 15 more, no dot among them) or none.
bool is_temporary_name(std::string_view name) {
  constexpr std::size_t kPrefix = 8, kRandom = 8;
  if (name.size() < kPrefix + kRandom || name.compare(0, kPrefix, ".kaiten-") != 0) return false;
  for (std::size_t i = kPrefix; i < kPrefix + kRandom; ++i)
    if (!std::islower(static_cast<unsigned char>(name[i])) && !std::isdigit(static_cast<unsigned char>(name[i]))) return false;
  const std::string_view ext = name.substr(kPrefix + kRandom);
  return ext.empty() || (ext[0] == '.' && ext.size() <= 16 && ext.size() >= 2 && ext.find('.', 1) == std::string_view::npos);
}

std::vector<fs::path> sweep_temporaries(const fs::path& folder) {
  std::vector<fs::path> removed;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path p = it->path();
    if (!is_temporary_name(p.filename().native())) continue;  // ".kaiten-notes.txt" is a user's
    const auto named = stat_of(p, false);
    if (!named || !S_ISREG(named->st_mode)) continue;  // a link or a folder of that name is not kaiten's
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) continue;
    struct stat opened {};
    // Unlocked: no living writer holds it. Untouched for 10 s: not one created a moment ago
    // whose writer has yet to lock it. The same file as named: not swapped meanwhile.
    const bool old = std::time(nullptr) - named->st_mtime > 10;
    if (old && ::fstat(fd, &opened) == 0 && id_of(opened) == id_of(*named) && ::flock(fd, LOCK_EX | LOCK_NB) == 0 && ::unlink(p.c_str()) == 0)
      removed.push_back(p);
    ::close(fd);
  }
  return removed;
}

PathKind path_kind(const fs::path& path) {
  if (const auto st = stat_of(path)) {
    const mode_t m = st->st_mode;
    return S_ISREG(m) ? PathKind::RegularFile : S_ISDIR(m) ? PathKind::Folder : S_ISCHR(m) ? PathKind::CharacterDevice
         : S_ISBLK(m) ? PathKind::BlockDevice : S_ISFIFO(m) ? PathKind::Fifo : S_ISSOCK(m) ? PathKind::Socket
                      : PathKind::Unreachable;
  }
  const int e = errno;
  if (const auto l = stat_of(path, false); l && S_ISLNK(l->st_mode)) return PathKind::DanglingLink;
  return e == ENOENT || e == ENOTDIR || path.empty() ? PathKind::Missing : PathKind::Unreachable;
}

std::string describe_path(const fs::path& path) {
  if (path.empty()) return "an empty name";
  switch (path_kind(path)) {
    case PathKind::Missing: return "missing";
    case PathKind::DanglingLink: {
      struct stat st {};
      return ::stat(path.c_str(), &st) != 0 && errno == ELOOP ? "a link that loops" : "a link to a missing file";
    }
    case PathKind::RegularFile: return "a regular file";
    case PathKind::Folder: return "a folder";
    case PathKind::CharacterDevice: return "a character device";
    case PathKind::BlockDevice: return "a block device";
    case PathKind::Fifo: return "a FIFO";
    case PathKind::Socket: return "a socket";
    case PathKind::Unreachable: break;
  }
  return "unreachable (" + errno_text(errno) + ")";
}

FileBytes read_file(const fs::path& path, std::string_view what, std::uint64_t max_bytes) {
  const std::string name = path.string();
  const std::string role(what);
  if (path.empty()) throw FileError("an empty name is not " + with_article(role + " file"));
  // O_NONBLOCK: opening a FIFO with no writer returns at once instead of waiting forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT || e == ENOTDIR) {
      if (path_kind(path) == PathKind::DanglingLink) throw FileError(name + ": is a link to a missing file");
      throw FileError(name + ": no such file");
    }
    throw FileError(name + ": cannot open: " + errno_text(e));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw FileError(name + ": cannot open: " + errno_text(errno));
  if (!S_ISREG(st.st_mode)) throw FileError(name + ": is " + kind_of(st.st_mode) + ", not " + with_article(role + " file"));
  if (std::uint64_t(st.st_size) > max_bytes)
    throw FileError(name + ": is " + std::to_string(st.st_size) + " bytes, more than kaiten reads as " + with_article(role) +
                    " file (" + std::to_string(max_bytes) + ")");
  FileBytes out{path, {}, id_of(st)};
  out.bytes.resize(std::size_t(st.st_size));
  std::size_t done = 0;
  for (;;) {
    if (done == out.bytes.size()) {
      if (done > max_bytes) throw FileError(name + ": grew past " + std::to_string(max_bytes) + " bytes while being read");
      out.bytes.resize(done + std::min<std::size_t>(1 << 16, max_bytes + 1 - done));  // a file still growing
    }
    const ssize_t n = ::read(fd, out.bytes.data() + done, out.bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(name + ": cannot read: " + errno_text(errno));
    if (n == 0) break;
    done += std::size_t(n);
  }
  out.bytes.resize(done);
  return out;
}

void Outputs::add_input(const fs::path& path) {
  if (const auto st = stat_of(path)) inputs_.insert(id_of(*st));
}

namespace {

// Where writing `given` would land, after every check but the one against other outputs.
fs::path resolve(const fs::path& given, const fs::path& root, const std::set<FileId>& inputs) {
  const std::string name = given.string();
  if (given.empty()) throw FileError("an empty name is not a file to write: name the output file");
  const fs::path file = given.filename();
  if (name.back() == '/' || file.empty() || file == "." || file == "..")
    throw FileError(name + ": names a folder; give the name of the file to write");
  if (file.string().size() > NAME_MAX)
    throw FileError(name + ": the name is " + std::to_string(file.string().size()) + " bytes, longer than a file name may be (" +
                    std::to_string(NAME_MAX) + ")");
  const fs::path parent = given.has_parent_path() ? given.parent_path() : fs::path(".");
  // Under a named root, missing folders are allowed (write() creates them): find the
  // deepest folder that exists; the rest must be plain names.
  fs::path existing = parent;
  std::vector<fs::path> missing;  // innermost first
  while (!root.empty() && !stat_of(existing) && existing.has_relative_path()) {
    if (const auto l = stat_of(existing, false); l && S_ISLNK(l->st_mode))
      throw FileError(name + ": " + existing.string() + " is a link to a missing folder; kaiten does not create folders through links");
    missing.push_back(existing.filename());
    existing = existing.has_parent_path() ? existing.parent_path() : fs::path(".");  // "a/b.png": a, in the current folder
  }
  for (const fs::path& part : missing)
    if (part == ".." || part == "." || part.empty())
      throw FileError(name + ": a folder to create is named '" + part.string() + "'");
  const auto pst = stat_of(existing);
  if (!pst) throw FileError(name + ": the folder " + parent.string() + " does not exist");
  if (!S_ISDIR(pst->st_mode)) throw FileError(name + ": " + existing.string() + " is " + kind_of(pst->st_mode) + ", not a folder");
  std::error_code ec;
  fs::path real_parent = fs::canonical(existing, ec);
  for (auto part = missing.rbegin(); part != missing.rend(); ++part) real_parent /= *part;
  if (ec) throw FileError(name + ": cannot resolve the folder " + existing.string() + ": " + ec.message());

  fs::path target = real_parent / file;
  const auto lst = stat_of(given, false);
  const bool is_link = lst && S_ISLNK(lst->st_mode);
  if (is_link) {
    // A link the kernel resolves to no name (/proc/self/fd/1 on a pipe: "pipe:[4711]") names
    // what it is through stat, not a missing file.
    if (const auto followed = stat_of(given); followed && !S_ISREG(followed->st_mode) && !S_ISDIR(followed->st_mode))
      throw FileError(name + ": is a link to " + kind_of(followed->st_mode) +
                      "; kaiten writes only regular files and never replaces or writes into anything else");
    target = fs::canonical(given, ec);
    if (ec) throw FileError(name + ": is a link to a missing file; kaiten does not create files through links");
  }
  const auto st = stat_of(target);
  if (st && S_ISDIR(st->st_mode)) throw FileError(name + ": is a folder; give the name of the file to write");
  if (st && !S_ISREG(st->st_mode))
    throw FileError(name + ": is " + (is_link ? "a link to " : "") + kind_of(st->st_mode) +
                    "; kaiten writes only regular files and never replaces or writes into anything else");

  const fs::path real_root = root.empty() ? real_parent : fs::canonical(root, ec);
  if (ec) throw FileError(name + ": cannot resolve the folder " + root.string() + ": " + ec.message());
  if (!inside(target.parent_path(), real_root))
    throw FileError(name + ": " + (is_link ? "is a link to " + target.string() + ", which is" : "resolves to " + target.string() + ",") +
                    " outside the folder " + real_root.string() + "; kaiten follows no link out of the folder it writes into");
  if (st && inputs.count(id_of(*st)))
    throw FileError(name + ": is an input of this command; kaiten never writes over a file it reads");
  return target;
}

}  // namespace

fs::path Outputs::plan(const fs::path& target, const fs::path& root) {
  const fs::path final_path = resolve(target, root, inputs_);
  const auto st = stat_of(final_path);
  const auto same = [&](const fs::path& other) -> fs::path {
    if (other == target) throw FileError(target.string() + ": named twice as an output of one command");
    throw FileError(other.string() + " and " + target.string() + " are the same file (" + final_path.string() +
                    "): one command cannot write two outputs to one file");
  };
  if (const auto it = by_final_.find(final_path); it != by_final_.end()) same(it->second);
  if (planned_.count(target)) same(target);
  if (st) {
    if (const auto it = by_id_.find(id_of(*st)); it != by_id_.end()) same(it->second);
    by_id_.emplace(id_of(*st), target);
  }
  by_final_.emplace(final_path, target);
  planned_.emplace(target, Planned{root, final_path});
  return final_path;
}

void Outputs::remove(const fs::path& target, const fs::path& folder, const fs::path& root) {
  std::error_code ec;
  const fs::path parent = fs::canonical(target.has_parent_path() ? target.parent_path() : fs::path("."), ec);
  if (ec || parent != fs::canonical(folder, ec) || ec || target.filename().empty() || target.filename() == "." || target.filename() == "..")
    throw FileError(target.string() + ": is not a file directly in " + folder.string() + "; kaiten removes only its own files there");
  // The folder, opened as it is now: from the root (its own links resolved once) down, no
  // name followed if it has become a link since the check above.
  const fs::path anchor = fs::canonical(root.empty() ? folder : root, ec);
  if (ec) throw FileError(target.string() + ": cannot resolve the folder " + (root.empty() ? folder : root).string() + ": " + ec.message());
  int dir = ::open(anchor.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
  const fs::path below = root.empty() ? fs::path() : fs::absolute(folder).lexically_normal().lexically_relative(fs::absolute(root).lexically_normal());
  for (const fs::path& part : below) {
    if (dir < 0 || part == ".") continue;
    if (part == "..") throw FileError(target.string() + ": is not inside " + root.string() + "; kaiten removes only its own files there");
    const int next = ::openat(dir, part.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const int e = errno;
    ::close(dir);
    dir = next, errno = e;
  }
  if (dir < 0)
    throw FileError(target.string() + ": not removed: " + folder.string() + (errno == ELOOP || errno == ENOTDIR ? " became a link or a file while kaiten ran"
                                                                                                     : " cannot be opened: " + errno_text(errno)));
  const std::string name = target.filename().string();
  struct stat st {};
  if (::fstatat(dir, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
    ::close(dir);
    return;  // gone already
  }
  std::string refused;
  if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) refused = ": is " + kind_of(st.st_mode) + ", not a file kaiten wrote; left alone";
  else if (S_ISREG(st.st_mode) && (inputs_.count(id_of(st)) || by_id_.count(id_of(st)))) refused = ": is an input or an output of this command; left alone";
  else if (::unlinkat(dir, name.c_str(), 0) != 0 && errno != ENOENT) refused = ": cannot remove it: " + std::string(std::strerror(errno));
  ::close(dir);
  if (!refused.empty()) throw FileError(target.string() + refused);
}

namespace {

// A folder's name as hold_folder() keys it: absolute, without "." or "..", no trailing '/'.
fs::path folder_key(const fs::path& folder) {
  fs::path p = fs::absolute(folder).lexically_normal();
  return p.has_filename() || p == p.root_path() ? p : p.parent_path();
}

}  // namespace

void Outputs::hold_folder(const fs::path& folder, FileId id) { held_[folder_key(folder)] = id; }

fs::path Outputs::recheck(const fs::path& target) {
  auto it = planned_.find(target);
  if (it == planned_.end()) {
    plan(target);
    it = planned_.find(target);
  }
  const Planned& p = it->second;
  const fs::path final_path = resolve(target, p.root, inputs_);  // checked again: the disk may have changed
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (const auto held = held_.find(folder_key(folder)); held != held_.end()) {  // after resolve: the folder it resolved in
    const auto st = stat_of(folder);
    if (!st || !S_ISDIR(st->st_mode) || id_of(*st) != held->second)
      throw FileError(target.string() + ": not written: " + folder.string() +
                      " is no longer the folder this command writes into (removed, made again, or replaced by a link)");
  }
  if (final_path != p.final_path)
    throw FileError(target.string() + ": now resolves to " + final_path.string() + ", not " + p.final_path.string() +
                    " as when the command started; left alone");
  std::error_code ec;
  fs::create_directories(final_path.parent_path(), ec);  // only under a named root (see resolve)
  if (ec) throw FileError(target.string() + ": cannot create the folder " + final_path.parent_path().string() + ": " + ec.message());
  {  // the first write into a folder removes what a killed kaiten left there
    const std::lock_guard lock(swept_mutex_);
    if (swept_.insert(final_path.parent_path()).second)
      for (const fs::path& p : sweep_temporaries(final_path.parent_path()))
        if (on_swept) on_swept(p);
  }
  return final_path;
}

void Outputs::write(const fs::path& target, std::span<const std::uint8_t> bytes, Durability durability) {
  const fs::path final_path = recheck(target);
  const auto existing = stat_of(final_path);
  Temporary tmp(final_path.parent_path(), target);
  tmp.write_all(bytes);
  tmp.finish(existing ? std::optional<mode_t>(existing->st_mode) : std::nullopt, durability);
  tmp.commit(final_path);
  if (durability == Durability::Synced) sync_folder(final_path.parent_path());  // the rename itself survives
}

void Outputs::write(const fs::path& target, std::string_view text, Durability durability) {
  write(target, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), durability);
}

StagedFile Outputs::stage(const fs::path& target) {
  const fs::path final_path = recheck(target);
  return StagedFile(*this, target, std::make_unique<Temporary>(final_path.parent_path(), target));
}

StagedFile::StagedFile(Outputs& outputs, fs::path target, std::unique_ptr<Temporary> temporary)
    : outputs_(&outputs), target_(std::move(target)), temporary_(std::move(temporary)) {}
StagedFile::StagedFile(StagedFile&&) noexcept = default;
StagedFile::~StagedFile() = default;  // Temporary's destructor removes an uncommitted file
int StagedFile::fd() const { return temporary_->fd(); }
const fs::path& StagedFile::path() const { return temporary_->path(); }
void StagedFile::append(std::string_view bytes) {
  temporary_->write_all(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

void StagedFile::commit(Durability durability) {
  temporary_->check_unmoved();
  const fs::path final_path = outputs_->recheck(target_);  // again: the program may have run for minutes
  const auto existing = stat_of(final_path);
  temporary_->finish(existing ? std::optional<mode_t>(existing->st_mode) : std::nullopt, durability);
  temporary_->commit(final_path);
  if (durability == Durability::Synced) sync_folder(final_path.parent_path());
}

void write_file(const fs::path& target, std::span<const std::uint8_t> bytes, Durability durability) {
  Outputs outputs;
  outputs.write(target, bytes, durability);
}

int live_temporaries() {
  int n = 0;
  for (const Slot& s : slots) n += s.state.load(std::memory_order_acquire) != kFree;
  return n;
}

}  // namespace kaiten
