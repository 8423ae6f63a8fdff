// libFuzzer target: the command line and its output folders. The input is an argument list, one
// argument a line. Whatever it says, castaway must end with exit status 0, 1, 2 or 130 (never a
// crash, a hang or undefined behaviour), and must leave alone everything it did not write: a
// folder of somebody else's files, a file beside the sandbox, a FIFO, a link. No staging folder
// may outlive a command.
//
// It runs in a sandbox made at start: work/ (the current folder) holds small scenarios (one named
// like a path, one named "..", two of one name), somebody's folder mine/, a FIFO, a link to the
// folder beside it, and results/ written by castaway; outside/ beside it holds a canary.
// Build and run: make fuzz (FUZZ_CLI_SECONDS=30 by default).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace fs = std::filesystem;

namespace {

fs::path sandbox, work, outside;
std::set<std::string> prepared;  // the names in work/ before any command

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

//! Every path under `dir` with what it is and holds (links not followed).
std::map<std::string, std::string> listing(const fs::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const auto status = it->symlink_status();
    const std::string key = fs::relative(it->path(), dir).string();
    if (fs::is_symlink(status))
      out[key] = "-> " + fs::read_symlink(it->path()).string();
    else if (fs::is_regular_file(status))
      out[key] = read(it->path());
    else
      out[key] = fs::is_directory(status) ? "<dir>" : "<special>";
  }
  return out;
}

std::map<std::string, std::string> outside_before, mine_before;

void scenario(const std::string& file, const std::string& name) {
  std::ofstream(work / file) << "name: " << name << "\n"
                             << "grid: {center: [0, 0], width: 1000, height: 1000, cell_size: 50}\n"
                                "prior: {sigma: 200}\n"
                                "vehicle: {start: {x: -300, y: -300, heading_deg: 0}}\n"
                                "mission: {duration: 5, report_times: [5], snapshot_times: [5]}\n";
}

int call(std::vector<std::string> args) {
  args.insert(args.begin(), "castaway");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return castaway::cli::run(static_cast<int>(args.size()), argv.data());
}

[[noreturn]] void violated(const std::string& what) {
  std::fprintf(stderr, "fuzz_cli: %s\n", what.c_str());
  std::abort();
}

bool is_number_above(const std::string& text, double limit) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && v > limit;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  char base[] = "/tmp/castaway-fuzz-cli-XXXXXX";
  if (::mkdtemp(base) == nullptr) std::abort();
  sandbox = base;
  std::atexit([] {
    std::error_code ignored;
    fs::remove_all(sandbox, ignored);
  });
  work = sandbox / "work";
  outside = sandbox / "outside";
  fs::create_directories(work);
  fs::create_directories(outside / "folder");
  std::ofstream(outside / "canary") << "must not change";
  std::ofstream(outside / "folder" / "summary.json") << "not castaway's";
  scenario("s.yaml", "s");
  scenario("same.yaml", "s");
  scenario("up.yaml", "\"../outside/x\"");
  scenario("dots.yaml", "\"..\"");
  scenario("abs.yaml", "\"" + outside.string() + "\"");
  fs::create_directories(work / "mine");
  std::ofstream(work / "mine" / "summary.json") << "somebody's";
  ::mkfifo((work / "fifo").c_str(), 0600);
  fs::create_directory_symlink(outside, work / "link");
  fs::current_path(work);
  if (call({"run", "s.yaml", "--out", "results", "--quiet"}) != 0) std::abort();
  for (const auto& e : fs::directory_iterator(work)) prepared.insert(e.path().filename().string());
  outside_before = listing(outside);
  mine_before = listing(work / "mine");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string token;
  for (std::size_t k = 0; k <= size && args.size() < 16; ++k) {
    if (k == size || data[k] == '\n') {
      args.push_back(token.substr(0, 200));
      token.clear();
    } else {
      token += static_cast<char>(data[k]);
    }
  }
  // Keep each command small and inside the sandbox: few trials and variants, no path that leaves
  // the sandbox, no special file read as a scenario (a FIFO would wait for a writer forever).
  // An argument ends at its first NUL, as argv holds it: the checks below see what the CLI sees.
  for (auto& a : args) a.resize(std::strlen(a.c_str()));
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string previous = k > 0 ? args[k - 1] : "";
    std::string& a = args[k];
    const bool count = previous == "--trials" || previous == "-n" || previous == "--random" ||
                       previous == "--threads" || a.starts_with("--trials=") || a.starts_with("--random=");
    if (count && is_number_above(a.substr(a.find('=') + 1), 20)) a = previous.empty() ? "--trials=20" : "20";
    const bool folder = previous == "--out" || previous == "-o" || a.starts_with("--out=");
    const std::string path = folder && a.starts_with("--out=") ? a.substr(6) : a;
    // A folder through the link or into outside/ is one the user asked for, but not one to check.
    const bool leaves = path.starts_with("/") || path.find("../..") != std::string::npos ||
                        path.starts_with("~") || path.find("link") != std::string::npos ||
                        path.find("outside") != std::string::npos;
    if (folder && leaves && path != "/" && path != "/dev/null") a = "out";
    if (!folder && (a.starts_with("/") || a.find("fifo") != std::string::npos || a.starts_with("..") ||
                    a.find("link") != std::string::npos))
      a = "s.yaml";
  }
  // `serve` runs until a signal: the service has its own tests (console.http, console.load).
  for (auto& a : args)
    if (a == "serve") a = "scenario";
  const int status = call(args);
  if (status != 0 && status != 1 && status != 2 && status != 130)
    violated("exit status " + std::to_string(status));
  // What was there stays as it was (a folder asked for may be made inside mine/, but nothing in it
  // is replaced or removed).
  const auto unchanged = [](const std::map<std::string, std::string>& before, const fs::path& dir) {
    const auto now = listing(dir);
    for (const auto& [path, what] : before) {
      const auto it = now.find(path);
      if (it == now.end() || it->second != what) return false;
    }
    return true;
  };
  if (!unchanged(outside_before, outside)) violated("something outside the folder asked for changed");
  if (!unchanged(mine_before, work / "mine")) violated("somebody else's folder changed");
  if (!fs::is_fifo(fs::symlink_status(work / "fifo"))) violated("the FIFO is gone");
  if (!fs::is_symlink(fs::symlink_status(work / "link"))) violated("the link is gone");
  for (const auto& [path, what] : listing(work))
    if (path.find(".castaway-staging-") != std::string::npos) violated("a staging folder was left: " + path);
  // What the command wrote goes, so that the next one starts from the same state.
  for (const auto& e : fs::directory_iterator(work))
    if (!prepared.contains(e.path().filename().string())) fs::remove_all(e.path());
  for (const auto& e : fs::directory_iterator(sandbox))
    if (e.path() != work && e.path() != outside) fs::remove_all(e.path());
  for (const auto& e : fs::directory_iterator(work / "mine"))
    if (!mine_before.contains(e.path().filename().string())) fs::remove_all(e.path());
  return 0;
}
