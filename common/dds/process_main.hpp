// The outer main of every process (simulator, robot, monitor, replay, launcher): installs
// the process-wide shutdown on SIGINT/SIGTERM before any thread starts, runs the program,
// and turns an exception that escapes it into one line "<name>: <what>" and exit 1 (exit 2
// for bad security input: a missing folder or identity).
#pragma once

#include <exception>
#include <iostream>

#include "common/dds/dds.hpp"
#include "common/dds/security.hpp"

namespace qs::dds {

inline int run_process(const char* name, int argc, char** argv, int (*program)(int, char**)) {
  Shutdown::install();
  try {
    return program(argc, argv);
  } catch (const SecurityConfigError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace qs::dds
