/// @file cli_util.hpp
/// What the example programs share on their command lines: "X,Y" pairs, the one-line JSON refusal, gnuplot's presence.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

namespace kickdyn_examples {

/// Parses "X,Y" (nothing else around it) into x and y.
inline bool parsePair(const std::string& text, double& x, double& y) {
  std::istringstream in(text);
  char comma = 0;
  in >> x >> comma >> y;
  return in && comma == ',' && (in >> std::ws).eof();
}

/// Prints the refusal JSON line {"status", "message"} on stdout and returns the exit code 2.
inline int printRefusal(const std::string& status, const std::string& message) {
  std::cout << nlohmann::json{{"status", status}, {"message", message}}.dump() << '\n';
  return 2;
}

inline bool gnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

/// Runs a gnuplot script with its output discarded; says on stderr (as `program`) when gnuplot fails.
inline void runGnuplot(const std::string& script, const std::string& program) {
  const std::string command = "gnuplot '" + script + "' > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::cerr << program << ": gnuplot failed, no plots written\n";
  }
}

}  // namespace kickdyn_examples
