#pragma once
#include <string>
// The folder a command writes its results into (rths run, rths sweep: --out DIR).
//
// A folder holding anything already is refused: an earlier run's report.md and plots would sit
// beside the new results and read as theirs. --force clears it first, but only a folder that
// looks like results: the marker file a rths command leaves, or nothing but files of the kinds
// results are (CSV, JSON, Markdown, PNG, gnuplot scripts and logs). A mistyped --force --out
// pointing at a source folder is refused, never emptied.
namespace rths::host {

inline constexpr const char* kResultsMarkerFile = ".rths-results";

// Creates the folder (and its parents) if needed; throws std::runtime_error naming the folder
// and what is in it when it is refused.
void prepare_output_directory(const std::string& directory, bool force);

}  // namespace rths::host
