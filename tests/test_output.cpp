// Output folders: names are labels, never paths; outputs go only under the folder asked for;
// castaway replaces or removes only what it wrote; a failed write leaves the previous state; one
// writer at a time.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "castaway/report/output.hpp"

namespace castaway {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("castaway_output_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void put(const fs::path& file, const std::string& text) { std::ofstream(file, std::ios::binary) << text; }

//! Every path under `dir` (links not followed) with its content, "<dir>" for folders, "-> target"
//! for links: two listings are equal when nothing in the tree changed.
std::map<std::string, std::string> listing(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(fs::symlink_status(dir))) return out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    const auto status = it->symlink_status();
    const std::string key = fs::relative(it->path(), dir).string();
    if (fs::is_symlink(status))
      out[key] = "-> " + fs::read_symlink(it->path()).string();
    else if (fs::is_directory(status))
      out[key] = "<dir>";
    else if (fs::is_regular_file(status))
      out[key] = read(it->path());
    else
      out[key] = "<special>";
  }
  return out;
}

void write_results(const fs::path& dir, const std::vector<std::string>& files, const std::string& content,
                   bool replace) {
  OutputFolder folder(dir, files, replace);
  for (const auto& f : files) folder.write(f, content + " " + f);
  folder.commit();
}

TEST(OutputName, IsOnePlainFileNameWhateverTheLabel) {
  EXPECT_EQ(output_name("paper-static-greedy"), "paper-static-greedy");
  EXPECT_EQ(output_name("raft_2h.v2"), "raft_2h.v2");
  EXPECT_EQ(output_name("../x"), "_._x");
  EXPECT_EQ(output_name("/etc/passwd"), "_etc_passwd");
  EXPECT_EQ(output_name(".."), "_.");
  EXPECT_EQ(output_name("."), "_");
  EXPECT_EQ(output_name(""), "_");
  EXPECT_EQ(output_name(".hidden"), "_hidden");
  EXPECT_EQ(output_name("two words"), "two_words");
  EXPECT_EQ(output_name(std::string("a\0b", 3)), "a_b");
  EXPECT_EQ(output_name("\x1b[31mred"), "__31mred");
  EXPECT_EQ(output_name(std::string(300, 'x')).size(), kMaxOutputName);
  for (const std::string label : {"a/b/c", "..", "/", "~", "$HOME", "a\nb", "\xc3\xa9t\xc3\xa9", "C:\\x"}) {
    const std::string name = output_name(label);
    EXPECT_FALSE(name.empty());
    EXPECT_NE(name.front(), '.');
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_."),
              std::string::npos)
        << name;
  }
}

TEST(OutputName, LabelsThatWouldShareAFolderAreRefused) {
  EXPECT_NO_THROW(check_distinct_output_names({"a", "b", "a-b"}, "scenarios"));
  EXPECT_THROW(check_distinct_output_names({"a", "a"}, "scenarios"), OutputRefused);
  try {
    check_distinct_output_names({"x/y", "x_y"}, "scenarios");
    FAIL();
  } catch (const OutputRefused& e) {
    EXPECT_NE(std::string(e.what()).find("'x/y' and 'x_y'"), std::string::npos) << e.what();
  }
}

TEST(Printable, EscapesControlCharacters) {
  EXPECT_EQ(printable("plain name"), "plain name");
  EXPECT_EQ(printable("\x1b[2Jgone"), "\\x1b[2Jgone");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("a\nb\x7f"), "a\\x0ab\\x7f");
  EXPECT_EQ(printable("\xc2\x9b"
                      "31m"),
            "\\x9b31m");  // C1 control sequence introducer
  EXPECT_EQ(printable("\xc3\xa9t\xc3\xa9"), "\xc3\xa9t\xc3\xa9");
}

TEST(OutputFolder, CreatesTheFolderAndItsParentsAndMarksItAtCommit) {
  const fs::path root = fresh("create");
  const fs::path dir = root / "a" / "b" / "results";
  {
    OutputFolder folder(dir, {"summary.json", "run"}, false);
    folder.write("summary.json", "{}");
    folder.write("run/detection.png", "png");
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    folder.commit();
  }
  EXPECT_EQ(read(dir / "summary.json"), "{}");
  EXPECT_EQ(read(dir / "run" / "detection.png"), "png");
  EXPECT_NE(read(dir / ".castaway").find("\"summary.json\""), std::string::npos);
  EXPECT_NE(read(dir / "run" / ".castaway").find("\"detection.png\""), std::string::npos);
  // Nothing else: no staging folder, no temporary file.
  EXPECT_EQ(listing(dir).size(), 5u);
}

TEST(OutputFolder, APathIsFollowedAsWrittenWithDotsAndATrailingSlash) {
  const fs::path root = fresh("path_forms");
  for (const std::string form : {"a/b/", "./c/./d", "e/../f"}) {
    write_results(root / form, {"summary.json"}, form, false);
    EXPECT_EQ(read((root / form).lexically_normal() / "summary.json"), form + " summary.json") << form;
  }
}

TEST(OutputFolder, WithoutCommitNothingIsLeftNotEvenTheFoldersItMade) {
  const fs::path root = fresh("abandon");
  {
    OutputFolder folder(root / "new" / "results", {"summary.json"}, false);
    folder.write("summary.json", "{}");
  }
  EXPECT_TRUE(listing(root).empty());
  // An existing folder with results: an abandoned replacement leaves it as it was.
  write_results(root / "kept", {"summary.json"}, "first", false);
  const auto before = listing(root);
  {
    OutputFolder folder(root / "kept", {"summary.json"}, true);
    folder.write("summary.json", "second");
  }
  EXPECT_EQ(listing(root), before);
}

TEST(OutputFolder, EarlierResultsAreKeptUnlessReplacedAndThenReplacedWhole) {
  const fs::path dir = fresh("replace") / "results";
  write_results(dir, {"summary.json", "belief_t0025s.png"}, "first", false);
  put(dir / "notes.txt", "the user's own");
  const auto before = listing(dir);
  try {
    OutputFolder again(dir, {"summary.json"}, false);
    FAIL() << "replaced without being asked";
  } catch (const OutputRefused& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  // A new run that writes none of the same files still replaces the earlier results.
  EXPECT_THROW(OutputFolder(dir, {"other.json"}, false), OutputRefused);
  EXPECT_EQ(listing(dir), before);
  write_results(dir, {"summary.json"}, "second", true);
  EXPECT_EQ(read(dir / "summary.json"), "second summary.json");
  EXPECT_FALSE(fs::exists(dir / "belief_t0025s.png")) << "a result of the earlier run survived";
  EXPECT_EQ(read(dir / "notes.txt"), "the user's own") << "castaway removed a file it did not write";
}

TEST(OutputFolder, NeverReplacesWhatCastawayDidNotWrite) {
  const fs::path root = fresh("foreign");
  // A folder of the user's, with a file where a result would go.
  const fs::path mine = root / "mine";
  fs::create_directories(mine);
  put(mine / "summary.json", "precious");
  const auto before = listing(root);
  for (bool replace : {false, true})
    EXPECT_THROW(OutputFolder(mine, {"summary.json"}, replace), OutputRefused);
  // Not empty and not castaway's: refused whatever would be written.
  EXPECT_THROW(OutputFolder(mine, {"other.json"}, true), OutputRefused);
  // A castaway folder in which the user put a file of their own is no longer castaway's to replace.
  write_results(root / "out" / "run", {"summary.json"}, "first", false);
  put(root / "out" / "run" / "notes.txt", "mine");
  try {
    OutputFolder folder(root / "out", {"run"}, true);
    FAIL() << "would replace a folder holding a file castaway did not write";
  } catch (const OutputRefused& e) {
    EXPECT_NE(std::string(e.what()).find("run/notes.txt"), std::string::npos) << e.what();
  }
  fs::remove(root / "out" / "run" / "notes.txt");
  EXPECT_NO_THROW(write_results(root / "out", {"run"}, "second", true));
  EXPECT_EQ(read(root / "out" / "run"), "second run");
  EXPECT_EQ(read(mine / "summary.json"), "precious");
  EXPECT_EQ(listing(mine), (std::map<std::string, std::string>{{"summary.json", "precious"}}));
  (void)before;
}

TEST(OutputFolder, RefusesWhatIsNotAFolderOrIsALink) {
  const fs::path root = fresh("not_a_folder");
  put(root / "file", "data");
  ASSERT_EQ(::mkfifo((root / "fifo").c_str(), 0600), 0);
  fs::create_directories(root / "elsewhere");
  fs::create_directory_symlink(root / "elsewhere", root / "link");
  const auto before = listing(root);
  for (const char* name : {"file", "fifo", "link"})
    for (bool replace : {false, true})
      EXPECT_THROW(OutputFolder(root / name, {"summary.json"}, replace), OutputRefused) << name;
  EXPECT_THROW(OutputFolder("/dev/null", {"summary.json"}, true), OutputRefused);
  EXPECT_THROW(OutputFolder("", {"summary.json"}, true), OutputRefused);
  EXPECT_EQ(listing(root), before);
}

TEST(OutputFolder, TheCurrentFolderWorksWhenEmptyAndIsRefusedWhenNot) {
  const fs::path root = fresh("dot");
  const fs::path cwd = fs::current_path();
  fs::current_path(root);
  EXPECT_NO_THROW(write_results(".", {"summary.json"}, "here", false));
  EXPECT_EQ(read(root / "summary.json"), "here summary.json");
  EXPECT_NO_THROW(write_results(".", {"summary.json"}, "again", true));
  put(root / "notes.txt", "mine");
  EXPECT_NO_THROW(write_results(".", {"summary.json"}, "third", true));  // notes.txt is left alone
  EXPECT_EQ(read(root / "notes.txt"), "mine");
  fs::current_path(cwd);
  const fs::path other = fresh("dot_foreign");
  put(other / "notes.txt", "mine");
  fs::current_path(other);
  EXPECT_THROW(OutputFolder(".", {"summary.json"}, true), OutputRefused);
  fs::current_path(cwd);
}

TEST(OutputFolder, AFolderOfCastawayFoldersIsAdopted) {
  const fs::path out = fresh("adopt") / "out";
  write_results(out / "one", {"summary.json"}, "one", false);
  ASSERT_FALSE(fs::exists(out / ".castaway"));
  EXPECT_NO_THROW(write_results(out, {"two", "pod_comparison.png"}, "two", false));
  EXPECT_EQ(read(out / "one" / "summary.json"), "one summary.json");
  EXPECT_TRUE(fs::exists(out / "pod_comparison.png"));
}

TEST(OutputFolder, APlantedLinkIsReplacedNeverFollowed) {
  const fs::path root = fresh("links");
  put(root / "victim", "untouched");
  const fs::path dir = root / "results";
  write_results(dir, {"summary.json", "trajectory.csv"}, "first", false);
  // The results castaway wrote are swapped for links to a file outside.
  fs::remove(dir / "summary.json");
  fs::create_symlink(root / "victim", dir / "summary.json");
  fs::remove(dir / "trajectory.csv");
  fs::create_symlink(root / "victim", dir / "trajectory.csv");
  write_results(dir, {"summary.json"}, "second", true);
  EXPECT_EQ(read(root / "victim"), "untouched");
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(dir / "summary.json")));
  EXPECT_EQ(read(dir / "summary.json"), "second summary.json");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "trajectory.csv")))
      << "the stale link is removed, not followed";
  // A link castaway did not write is not replaced.
  fs::create_symlink(root / "victim", dir / "detection.png");
  EXPECT_THROW(OutputFolder(dir, {"detection.png"}, true), OutputRefused);
  EXPECT_EQ(read(root / "victim"), "untouched");
}

TEST(OutputFolder, OneWriterAtATime) {
  const fs::path dir = fresh("lock") / "results";
  {
    OutputFolder first(dir, {"summary.json"}, false);
    try {
      OutputFolder second(dir, {"summary.json"}, true);
      FAIL() << "two writers held one folder";
    } catch (const OutputRefused& e) {
      EXPECT_NE(std::string(e.what()).find("another castaway run"), std::string::npos) << e.what();
    }
    first.write("summary.json", "first");
    first.commit();
  }
  EXPECT_EQ(read(dir / "summary.json"), "first");
  EXPECT_NO_THROW(write_results(dir, {"summary.json"}, "later", true));
}

TEST(OutputFolder, LeftoversOfARunThatDiedAreCleared) {
  const fs::path dir = fresh("leftovers") / "results";
  write_results(dir, {"summary.json"}, "first", false);
  fs::create_directories(dir / ".castaway-staging-0123456789abcdef" / "half");
  put(dir / ".castaway-staging-0123456789abcdef" / "half" / "summary.json", "partial");
  write_results(dir, {"summary.json"}, "second", true);
  EXPECT_FALSE(fs::exists(dir / ".castaway-staging-0123456789abcdef"));
}

TEST(OutputFolder, PathsOutsideThePlannedEntriesAreProgrammingErrors) {
  const fs::path dir = fresh("paths") / "results";
  OutputFolder folder(dir, {"summary.json", "run"}, false);
  for (const char* bad : {"../escape", "/tmp/escape", "run/../../escape", "", "run/", "other.json",
                          ".castaway", "run/.castaway", "a\nb"})
    EXPECT_THROW(folder.write(bad, "x"), std::logic_error) << bad;
  EXPECT_THROW(OutputFolder(fresh("paths2") / "r", {"../x"}, false), std::logic_error);
  EXPECT_FALSE(fs::exists(fresh("paths").parent_path() / "escape"));
}

TEST(OutputFolder, AFailedWriteLeavesThePreviousResults) {
  const fs::path dir = fresh("full") / "results";
  write_results(dir, {"summary.json", "figure.png"}, "first", false);
  const auto before = listing(dir);
  // A file-size limit makes the disk "full" for this process: write() fails with EFBIG.
  const auto replace_on_a_full_disk = [&] {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      OutputFolder folder(dir, {"summary.json", "figure.png"}, true);
      folder.write("summary.json", "small");
      folder.write("figure.png", std::string(1 << 20, 'x'));
      folder.commit();
    } catch (const std::runtime_error& e) {
      std::cerr << e.what() << '\n';
      std::_Exit(3);
    }
    std::_Exit(0);
  };
  EXPECT_EXIT(replace_on_a_full_disk(), ::testing::ExitedWithCode(3),
              "results/figure.png: cannot write: File too large");
  EXPECT_EQ(listing(dir), before);
}

}  // namespace
}  // namespace castaway
