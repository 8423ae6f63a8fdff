#pragma once
// The choice among a vectorised loop family's code paths (portable C++, AVX2, AVX-512), made once
// from what the CPU supports: the window loops' (WindowPath, sensor.hpp) and the convolution's
// (ConvolutionPath, convolution.hpp) choose alike.

#include <atomic>
#include <cstdlib>
#include <string>
#include <vector>

namespace castaway::detail {

//! `Path` has the enumerators generic, avx2 and avx512 and a to_string(Path) naming them;
//! `supports` says whether this CPU runs a path (generic: always).
template <class Path>
class CodePathChoice {
 public:
  CodePathChoice(const char* variable, bool (*supports)(Path))
      : variable_(variable), supports_(supports), path_(static_cast<int>(best())) {}

  //! The path in use (other threads follow a change from their next call).
  [[nodiscard]] Path current() const { return static_cast<Path>(path_.load(std::memory_order_relaxed)); }
  [[nodiscard]] bool supported(Path path) const { return supports_(path); }
  //! The paths this CPU runs, generic first.
  [[nodiscard]] std::vector<Path> supported_paths() const {
    std::vector<Path> paths;
    for (Path p : kAll)
      if (supports_(p)) paths.push_back(p);
    return paths;
  }
  //! False, and nothing changed, where the CPU cannot run `path`.
  bool set(Path path) {
    if (!supports_(path)) return false;
    path_.store(static_cast<int>(path), std::memory_order_relaxed);
    return true;
  }
  //! Back to the path chosen at start.
  void reset() { path_.store(static_cast<int>(best()), std::memory_order_relaxed); }

 private:
  static constexpr Path kAll[] = {Path::generic, Path::avx2, Path::avx512};

  //! The path the environment variable names (generic, avx2, avx512) where the CPU runs it, else
  //! the fastest the CPU runs.
  [[nodiscard]] Path best() const {
    if (const char* wanted = std::getenv(variable_); wanted != nullptr)
      for (Path p : kAll)
        if (to_string(p) == wanted && supports_(p)) return p;
    for (Path p : {Path::avx512, Path::avx2})
      if (supports_(p)) return p;
    return Path::generic;
  }

  const char* variable_;
  bool (*supports_)(Path);
  std::atomic<int> path_;
};

}  // namespace castaway::detail
