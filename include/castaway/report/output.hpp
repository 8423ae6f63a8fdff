#pragma once
//! Output folders: where castaway writes its results, and the rules it keeps there.
//!
//! - Names are labels, never paths: a scenario's name becomes a folder name only through
//!   output_name(), which maps it to one plain file name.
//! - Outputs go only under the folder asked for; nothing outside it is created, replaced or removed
//!   (the folder's missing parents are created).
//! - Only what castaway wrote is replaced or removed, and only when asked to (`replace`, the CLI's
//!   --force). A folder castaway writes holds a marker file, `.castaway`, listing what it wrote there.
//! - Results are written into a private staging folder inside the output folder and moved into place
//!   at the end: a failed write leaves the previous results as they were.
//! - One writer at a time: the folder is locked (flock) from opening to the end; a second run is
//!   refused.
//! - No symbolic link is followed inside the output folder, nor at the folder itself.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace castaway {

//! An output folder that may not be written or replaced: it holds results and replacing was not
//! asked for, it holds files castaway did not write, it is not a folder, or another run holds it.
class OutputRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! The marker file castaway writes in every folder of results.
inline constexpr std::string_view kOutputMarker = ".castaway";

//! A label as one plain file name: ASCII letters, digits, '-', '_' and dots are kept, any other
//! byte becomes '_', a leading dot becomes '_' (so no ".", ".." or hidden name), at most
//! kMaxOutputName bytes; an empty label gives "_". Distinct labels may give the same name:
//! check_distinct_output_names() refuses that.
[[nodiscard]] std::string output_name(std::string_view label);
inline constexpr std::size_t kMaxOutputName = 100;

//! Throws OutputRefused naming both labels if two of them give the same output_name().
void check_distinct_output_names(const std::vector<std::string>& labels, std::string_view what);

//! A label safe to print on a terminal: control characters (C0, DEL, C1) written as `\xNN`.
[[nodiscard]] std::string printable(std::string_view text);

class OutputFolder {
 public:
  //! Opens `dir` for results whose top-level entries will be `entries` (plain names, see
  //! output_name()). Creates `dir` and its missing parents, or checks that an existing `dir` is a
  //! folder and not a symbolic link; locks it; and refuses (OutputRefused), before anything is
  //! written, if an entry exists or earlier results are listed in its marker and `replace` is false,
  //! or if anything that would be replaced or removed was not written by castaway.
  OutputFolder(const std::filesystem::path& dir, std::vector<std::string> entries, bool replace);
  //! Without commit(): removes the staging folder, and the folders this object created.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  OutputFolder(OutputFolder&&) noexcept;
  OutputFolder& operator=(OutputFolder&&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const;
  //! Stages a file at `relative` ("summary.json", or "name/summary.json" inside one of the
  //! entries); every component a plain name, its first one of `entries`. Created exclusively, every
  //! write checked: a failure throws std::runtime_error naming the file's final path.
  void write(std::string_view relative, std::string_view content);
  //! Moves the staged entries into place, replacing earlier ones written by castaway, removes the
  //! entries of earlier results that this one does not have, and rewrites the marker.
  void commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace castaway
