#pragma once
#include <stdexcept>
#include <string>
// A command line that parses but does not make sense (an identifier out of range for the chosen
// width, two options that must differ): thrown by a subcommand before it does anything, and
// reported like CLI11's own parse errors, with exit status 2.
namespace rths::host {

class UsageError : public std::invalid_argument {
 public:
  explicit UsageError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace rths::host
