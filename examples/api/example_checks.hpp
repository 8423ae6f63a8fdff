#pragma once
// What the examples share: their key numbers, printed as `name = value` for the Python twins' test
// (17 significant digits: each reads back as the same double), and checks that set the exit status.
#include <iomanip>
#include <iostream>
#include <string>

namespace example {

//! A key number, as the Python twin parses it: `name = value`, 17 significant digits.
inline void print_value(const std::string& name, double value) {
  std::cout << name << " = " << std::setprecision(17) << value << "\n";
}

inline int failures = 0;
//! A check of the example's result: printed, and counted when it fails.
inline void check(bool ok, const std::string& what) {
  std::cout << (ok ? "check passed: " : "CHECK FAILED: ") << what << "\n";
  if (!ok) ++failures;
}

//! 0 when every check passed, 1 otherwise.
inline int exit_status() { return failures == 0 ? 0 : 1; }

}  // namespace example
