#pragma once
//! castaway serve: one search run live on the operator's machine, with a web page (the search
//! console) that watches it and sends the coordinator's inputs (docs/console.md; the interface:
//! docs/console-api.md).

#include <filesystem>
#include <string>

namespace castaway::cli {

struct ServeOptions {
  static constexpr double kMaxSpeed = 1000.0;  //!< times real time
  std::string scenario;                        //!< a scenario file; empty: the paper's search
  std::string host = "127.0.0.1";              //!< where to listen: the loopback interface unless allowed
  bool allow_remote = false;                   //!< --allow-remote: listen on another interface
  int port = 8080;                             //!< 0: any free port (printed)
  double speed = 1.0;                          //!< the mission clock, times real time (0: step on request)
  std::filesystem::path out;                   //!< the output folder: the input log (empty: out/<name>-live)
  bool resume = false;                         //!< go on with the search the log in `out` holds
  std::filesystem::path console;               //!< the page's folder; empty: where it was built or installed
  bool quiet = false;
};

//! Runs the service until SIGINT or SIGTERM (exit 0) or a failure; 2 for what cannot be done as
//! given (a bad scenario, a log of another search, a port in use, a remote host not allowed).
int serve(const ServeOptions& options);

}  // namespace castaway::cli
