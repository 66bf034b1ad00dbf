#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>

#include "host-tools/identify/transfer_function_fit.hpp"
// `rths identify LOG.csv [--poles N | --orders MIN MAX] [--zeros M] [--band LOW HIGH]
//                        [--frequencies F] [--rate HZ] [--command COLUMN] [--displacement COLUMN]
//                        [--out FIT.json]`
// Without --poles the order is chosen from MIN..MAX (default 2..8) by validation error
// (select_model_order); without --band the band is where the command has energy
// (band_with_energy). An unstable fit is refused: printed, exit 3, nothing written.
// LOG.csv: a header row naming the columns, then one row per tick. The command column
// (default "command") is what the DAC sent, the displacement column (default "displacement",
// or "measured_displacement") what the LVDT read. The sample rate is taken from a "time"
// column (s) when present, else --rate (default 1024). Prints the fitted G(s) and writes it as
// {"numerator": [...], "denominator": [...]} (the plant format of design files) with --out.
namespace rths::host {

struct CommandLog {
  std::vector<double> command, displacement;
  double sample_rate_hz = 0;
};

// Throws std::runtime_error naming the file, row and column for malformed input.
CommandLog read_command_log(const std::string& path, const std::string& command_column,
                            const std::string& displacement_column, double fallback_rate_hz);

SubcommandAction add_identify_subcommand(CLI::App& rths);
int identify_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
