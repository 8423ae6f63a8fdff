#include "castaway/report/output.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <utility>

namespace castaway {

namespace fs = std::filesystem;

std::string output_name(std::string_view label) {
  std::string name;
  for (const char c : label.substr(0, kMaxOutputName)) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || c == '.';
    name += plain ? c : '_';
  }
  if (name.empty()) name = "_";
  if (name.front() == '.') name.front() = '_';
  return name;
}

void check_distinct_output_names(const std::vector<std::string>& labels, std::string_view what) {
  std::map<std::string, std::string> seen;
  for (const auto& label : labels) {
    const auto [it, fresh] = seen.emplace(output_name(label), label);
    if (fresh) continue;
    throw OutputRefused(
        std::string(what) + " '" + printable(it->second) + "' and '" + printable(label) +
        "' would write to the same folder, " + it->first +
        (it->second == label ? ": their names must differ" : ": make their names differ more"));
  }
}

std::string printable(std::string_view text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const auto byte = static_cast<unsigned char>(text[k]);
    // C1 controls are U+0080–U+009F, in UTF-8 the pairs C2 80 … C2 9F.
    const bool c1 = byte == 0xc2 && k + 1 < text.size() && static_cast<unsigned char>(text[k + 1]) >= 0x80 &&
                    static_cast<unsigned char>(text[k + 1]) <= 0x9f;
    if (byte < 0x20 || byte == 0x7f || c1) {
      const unsigned code = c1 ? static_cast<unsigned char>(text[++k]) : byte;
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", code);
      out += escaped;
    } else {
      out += text[k];
    }
  }
  return out;
}

namespace {

constexpr std::string_view kStagingPrefix = ".castaway-staging-";

std::string error_text(int code) { return std::strerror(code); }

[[noreturn]] void fail(const fs::path& where, const std::string& what, int code) {
  throw std::runtime_error(printable(where.string()) + ": " + what + ": " + error_text(code));
}

}  // namespace

// Named, not anonymous: OutputFolder::State holds Descriptors, and a unity build would otherwise
// give a class with linkage a member of a type without (-Wsubobject-linkage).
namespace output_files {

//! A file descriptor closed on destruction.
class Descriptor {
 public:
  Descriptor() = default;
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(Descriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Descriptor& operator=(Descriptor&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() { reset(); }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  [[nodiscard]] int get() const { return fd_; }
  [[nodiscard]] bool valid() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace output_files
using output_files::Descriptor;

namespace {

//! A plain name: one path component that is not ".", "..", hidden, or a control character.
bool is_plain_name(std::string_view name) {
  if (name.empty() || name.size() > 255 || name.front() == '.') return false;
  return std::none_of(name.begin(), name.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return c == '/' || byte < 0x20 || byte == 0x7f;
  });
}

enum class Kind { absent, folder, other };

Kind kind_at(int dirfd, const std::string& name) {
  struct stat st {};
  if (::fstatat(dirfd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return Kind::absent;
  return S_ISDIR(st.st_mode) ? Kind::folder : Kind::other;
}

Descriptor open_folder_at(int dirfd, const std::string& name) {
  return Descriptor(::openat(dirfd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

//! The names in a folder, but "." and "..".
std::vector<std::string> names_in(int dirfd) {
  std::vector<std::string> names;
  const int copy = ::dup(dirfd);
  if (copy < 0) return names;
  DIR* d = ::fdopendir(copy);
  if (d == nullptr) {
    ::close(copy);
    return names;
  }
  ::rewinddir(d);
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n != "." && n != "..") names.emplace_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

//! Reads a whole small file at `name` without following a link; nullopt if it cannot.
std::optional<std::string> read_small_file_at(int dirfd, const std::string& name) {
  const Descriptor fd(::openat(dirfd, name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC));
  if (!fd.valid()) return std::nullopt;
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > (1 << 20)) return std::nullopt;
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::nullopt;
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

//! The entries the marker in `dirfd` lists; nullopt when there is no valid marker.
std::optional<std::set<std::string>> marker_entries(int dirfd) {
  const auto text = read_small_file_at(dirfd, std::string(kOutputMarker));
  if (!text) return std::nullopt;
  const auto json = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!json.is_object() || !json.contains("written") || !json["written"].is_array()) return std::nullopt;
  std::set<std::string> entries;
  for (const auto& e : json["written"]) {
    if (!e.is_string() || !is_plain_name(e.get<std::string>())) return std::nullopt;
    entries.insert(e.get<std::string>());
  }
  return entries;
}

std::string marker_text(const std::set<std::string>& entries) {
  nlohmann::json json;
  json["castaway"] = CASTAWAY_VERSION;
  json["about"] = "castaway wrote this folder; it replaces or removes only the entries listed here";
  json["written"] = entries;
  return json.dump(1) + "\n";
}

bool is_staging_leftover(std::string_view name) { return name.starts_with(kStagingPrefix); }

//! Whether `name` in `dirfd` is castaway's to replace: a file listed in the folder's marker, or a
//! folder with a marker of its own in which everything is castaway's (recursively). The first entry
//! that is not, as a path relative to `dirfd`, is left in `foreign`.
bool is_ours(int dirfd, const std::string& name, const std::set<std::string>& listed, std::string& foreign) {
  switch (kind_at(dirfd, name)) {
    case Kind::absent:
      return true;
    case Kind::other:
      if (listed.contains(name)) return true;
      foreign = name;
      return false;
    case Kind::folder:
      break;
  }
  const Descriptor sub = open_folder_at(dirfd, name);
  const auto inner = sub.valid() ? marker_entries(sub.get()) : std::nullopt;
  if (!inner) {
    foreign = name;
    return false;
  }
  for (const auto& entry : names_in(sub.get())) {
    if (entry == kOutputMarker || is_staging_leftover(entry)) continue;
    std::string inner_foreign;
    if (!is_ours(sub.get(), entry, *inner, inner_foreign)) {
      foreign = name + "/" + inner_foreign;
      return false;
    }
  }
  return true;
}

//! Removes `name` in `dirfd` and, for a folder, all it holds, never following a link.
void remove_tree_at(int dirfd, const std::string& name) {
  if (kind_at(dirfd, name) == Kind::folder) {
    const Descriptor sub = open_folder_at(dirfd, name);
    if (sub.valid())
      for (const auto& entry : names_in(sub.get())) remove_tree_at(sub.get(), entry);
    ::unlinkat(dirfd, name.c_str(), AT_REMOVEDIR);
  } else {
    ::unlinkat(dirfd, name.c_str(), 0);
  }
}

//! Writes all of `content` to `fd`, then flushes it to the disk.
bool write_all(int fd, std::string_view content, int& code) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      code = n < 0 ? errno : EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    code = errno;
    return false;
  }
  return true;
}

//! Creates `name` in `dirfd` exclusively (no file, link or anything else may be there) with
//! `content`; returns 0 or the error.
int create_file_at(int dirfd, const std::string& name, std::string_view content) {
  const int fd = ::openat(dirfd, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  int code = 0;
  const bool written = write_all(fd, content, code);
  if (::close(fd) != 0 && written) code = errno;
  if (!written || code != 0) {
    ::unlinkat(dirfd, name.c_str(), 0);
    return code != 0 ? code : EIO;
  }
  return 0;
}

}  // namespace

struct OutputFolder::State {
  fs::path dir;
  Descriptor folder;   //!< the output folder, locked
  Descriptor staging;  //!< the private staging folder inside it
  std::string staging_name;
  std::vector<std::string> entries;  //!< planned top-level entries
  std::set<std::string> previous;    //!< entries the marker listed when opened
  bool replace = false;
  bool committed = false;
  std::vector<fs::path> created;                        //!< folders created on the way, outermost first
  std::map<std::string, std::set<std::string>> staged;  //!< folder in staging ("" = top) → names

  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  //! Not committed (or not even opened whole, when the constructor throws): the staging folder
  //! goes, then the folders made on the way, innermost first (rmdir leaves any that is not empty).
  ~State() {
    if (committed) return;
    staging.reset();
    if (folder.valid() && !staging_name.empty()) remove_tree_at(folder.get(), staging_name);
    folder.reset();
    for (auto it = created.rbegin(); it != created.rend(); ++it) ::rmdir(it->c_str());
  }

  [[nodiscard]] fs::path final_path(std::string_view relative) const { return dir / fs::path(relative); }

  //! Refuses to replace or remove `name` unless allowed and castaway's.
  void check_replaceable(const std::string& name) const {
    if (kind_at(folder.get(), name) == Kind::absent) return;
    std::string foreign;
    if (!is_ours(folder.get(), name, previous, foreign)) {
      throw OutputRefused(
          printable(final_path(foreign).string()) +
          ": was not written by castaway, and castaway replaces or removes only what it wrote "
          "(move it away, or choose another output folder)");
    }
    if (!replace) {
      throw OutputRefused(printable(dir.string()) +
                          ": holds earlier results; choose another output folder, or pass --force to replace "
                          "them");
    }
  }

  void write_marker(const std::set<std::string>& listed) const {
    const std::string scratch = std::string(kOutputMarker) + ".new";
    ::unlinkat(staging.get(), scratch.c_str(), 0);
    if (const int code = create_file_at(staging.get(), scratch, marker_text(listed)); code != 0)
      fail(final_path(kOutputMarker), "cannot write", code);
    if (::renameat(staging.get(), scratch.c_str(), folder.get(), std::string(kOutputMarker).c_str()) != 0)
      fail(final_path(kOutputMarker), "cannot move into place", errno);
  }
};

OutputFolder::OutputFolder(const fs::path& dir, std::vector<std::string> entries, bool replace)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.dir = dir;
  s.entries = std::move(entries);
  s.replace = replace;
  if (dir.empty()) throw OutputRefused("the output folder must be named (got an empty path)");
  for (const auto& e : s.entries)
    if (!is_plain_name(e)) throw std::logic_error("output entry '" + printable(e) + "' is not a plain name");

  // The missing parents, then the folder itself, along the path as given (not normalised: "a/.."
  // means a's parent, whatever a is): mkdir is the test, so a race cannot slip between.
  fs::path prefix;
  for (const auto& part : dir) {
    prefix /= part;
    if (part.empty() || part == "." || part == ".." || part == part.root_path()) continue;
    if (::mkdir(prefix.c_str(), 0777) == 0) {
      s.created.push_back(prefix);
    } else if (errno != EEXIST) {
      fail(prefix, "cannot create the output folder", errno);
    }
  }
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) fail(dir, "cannot open the output folder", errno);
  if (S_ISLNK(st.st_mode))
    throw OutputRefused(printable(dir.string()) +
                        ": is a symbolic link; castaway does not follow links at its output folder: give the "
                        "folder itself");
  if (!S_ISDIR(st.st_mode))
    throw OutputRefused(printable(dir.string()) +
                        ": exists and is not a folder; castaway writes only into "
                        "a folder of its own");
  s.folder = Descriptor(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
  if (!s.folder.valid()) fail(dir, "cannot open the output folder", errno);
  if (::flock(s.folder.get(), LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK)
      throw OutputRefused(printable(dir.string()) +
                          ": another castaway run is writing to this folder; wait for it to end, or choose "
                          "another output folder");
    fail(dir, "cannot lock the output folder", errno);
  }

  // Holding the lock, any staging folder here was left by a run that died: castaway's to remove.
  const auto names = names_in(s.folder.get());
  for (const auto& name : names)
    if (is_staging_leftover(name)) remove_tree_at(s.folder.get(), name);

  if (const auto listed = marker_entries(s.folder.get())) {
    for (const auto& e : *listed)
      if (kind_at(s.folder.get(), e) != Kind::absent) s.previous.insert(e);
  } else {
    if (kind_at(s.folder.get(), std::string(kOutputMarker)) != Kind::absent)
      throw OutputRefused(printable((dir / kOutputMarker).string()) +
                          ": is not a castaway marker file; refusing to write here");
    // A folder castaway did not mark may hold only castaway's own result folders (out/, say).
    for (const auto& name : names) {
      std::string foreign;
      if (is_staging_leftover(name)) continue;
      if (kind_at(s.folder.get(), name) != Kind::folder) foreign = name;
      if (!foreign.empty() || !is_ours(s.folder.get(), name, {}, foreign)) {
        throw OutputRefused(printable(dir.string()) +
                            ": is not empty and was not written by castaway (it holds " + printable(foreign) +
                            "); choose an empty or new output folder");
      }
    }
  }
  for (const auto& e : s.entries) s.check_replaceable(e);
  for (const auto& e : s.previous) s.check_replaceable(e);

  // The staging folder: a fresh name, made with mkdir (exclusive), readable by this user only.
  std::random_device random;
  for (int attempt = 0;; ++attempt) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%08x%08x", random(), random());
    const std::string name = std::string(kStagingPrefix) + suffix;
    if (::mkdirat(s.folder.get(), name.c_str(), 0700) == 0) {
      s.staging_name = name;
      break;
    }
    if (errno != EEXIST || attempt > 100) fail(dir / name, "cannot create a staging folder", errno);
  }
  s.staging = open_folder_at(s.folder.get(), s.staging_name);
  if (!s.staging.valid()) fail(dir / s.staging_name, "cannot open the staging folder", errno);
}

OutputFolder::OutputFolder(OutputFolder&&) noexcept = default;

OutputFolder::~OutputFolder() = default;

const fs::path& OutputFolder::path() const { return state_->dir; }

void OutputFolder::write(std::string_view relative, std::string_view content) {
  State& s = *state_;
  if (s.committed) throw std::logic_error("output folder already committed");
  std::vector<std::string> parts;
  for (std::size_t begin = 0; begin <= relative.size();) {
    const std::size_t end = std::min(relative.find('/', begin), relative.size());
    parts.emplace_back(relative.substr(begin, end - begin));
    begin = end + 1;
  }
  for (const auto& p : parts)
    if (!is_plain_name(p))
      throw std::logic_error("output path '" + printable(relative) +
                             "' has a component that is not a plain name");
  if (std::find(s.entries.begin(), s.entries.end(), parts.front()) == s.entries.end())
    throw std::logic_error("output path '" + printable(relative) + "' is not under a planned entry");

  Descriptor parent(::dup(s.staging.get()));
  std::string folder;  // relative path of `parent` in staging
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    auto& names = s.staged[folder];
    if (!names.contains(parts[k])) {
      if (::mkdirat(parent.get(), parts[k].c_str(), 0755) != 0)
        fail(s.final_path(relative).parent_path(), "cannot create folder", errno);
      names.insert(parts[k]);
    }
    parent = open_folder_at(parent.get(), parts[k]);
    if (!parent.valid()) fail(s.final_path(relative).parent_path(), "cannot open folder", errno);
    folder += (folder.empty() ? "" : "/") + parts[k];
  }
  auto& names = s.staged[folder];
  if (names.contains(parts.back()))
    throw std::logic_error("output file '" + printable(relative) + "' written twice");
  if (const int code = create_file_at(parent.get(), parts.back(), content); code != 0)
    fail(s.final_path(relative), "cannot write", code);
  names.insert(parts.back());
}

void OutputFolder::commit() {
  State& s = *state_;
  if (s.committed) return;
  // Every staged sub-folder gets its own marker.
  for (const auto& [folder, names] : s.staged) {
    if (folder.empty()) continue;
    const Descriptor sub(
        ::openat(s.staging.get(), folder.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (!sub.valid()) fail(s.final_path(folder), "cannot open folder", errno);
    if (const int code = create_file_at(sub.get(), std::string(kOutputMarker), marker_text(names)); code != 0)
      fail(s.final_path(folder) / kOutputMarker, "cannot write", code);
  }
  const std::set<std::string> fresh = s.staged[""];
  for (const auto& e : fresh) s.check_replaceable(e);
  for (const auto& e : s.previous) s.check_replaceable(e);

  // The marker lists old and new while they change places, so that whatever happens in between,
  // castaway knows both as its own.
  std::set<std::string> both = s.previous;
  both.insert(fresh.begin(), fresh.end());
  s.write_marker(both);
  for (const auto& e : fresh) {
    const char* name = e.c_str();
    if (kind_at(s.folder.get(), e) == Kind::absent) {
      if (::renameat2(s.staging.get(), name, s.folder.get(), name, RENAME_NOREPLACE) != 0)
        fail(s.final_path(e), "cannot move into place", errno);
      continue;
    }
    // Swap the new entry with the old one in a single step; the old then leaves with the staging
    // folder. Where the file system cannot swap, the old one is moved aside first.
    if (::renameat2(s.staging.get(), name, s.folder.get(), name, RENAME_EXCHANGE) == 0) continue;
    if (errno != EINVAL && errno != ENOSYS) fail(s.final_path(e), "cannot replace", errno);
    const std::string aside = ".replaced-" + e;
    if (::renameat(s.folder.get(), name, s.staging.get(), aside.c_str()) != 0 ||
        ::renameat(s.staging.get(), name, s.folder.get(), name) != 0)
      fail(s.final_path(e), "cannot replace", errno);
  }
  for (const auto& e : s.previous) {
    if (fresh.contains(e) || kind_at(s.folder.get(), e) == Kind::absent) continue;
    if (::renameat(s.folder.get(), e.c_str(), s.staging.get(), e.c_str()) != 0)
      fail(s.final_path(e), "cannot remove the earlier result", errno);
  }
  s.write_marker(fresh);
  ::fsync(s.folder.get());
  s.staging.reset();
  remove_tree_at(s.folder.get(), s.staging_name);
  s.committed = true;
}

}  // namespace castaway
