#pragma once
#include <string>
// Which code made a result: the project version and the git commit the build was configured
// from (host-tools/command_line/build_identity.cmake bakes both in at configure time, and
// re-runs the configuration when HEAD moves). Printed by `rths --version` and written into
// every summary, report and coefficient image so that a number can be traced to its code.
namespace rths::host {

const char* rths_version();  // the CMake project version, e.g. "0.1.0"
const char* rths_commit();   // 12 hex digits, "-dirty" appended when the tree had changes; "unknown" outside git
std::string rths_version_line();  // "rths 0.1.0 (commit 0123456789ab)"

}  // namespace rths::host
