#pragma once
// The exit status of every `rths` subcommand, one list for all (README, "Exit status").
namespace rths::host {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;            // bad input file, refused configuration, I/O error
inline constexpr int kExitUsage = 2;             // the command line itself is wrong: nothing was done
inline constexpr int kExitBelowThreshold = 3;    // `arithmetic`: the Q31 set is below the SNR threshold
inline constexpr int kExitRefused = 3;           // `upload`/`status`: the node refused (check, lock, running test)
inline constexpr int kExitNoResponse = 4;        // `upload`/`status`: no or garbled answer after the retries
inline constexpr int kExitVerifyFailed = 5;      // `upload`: checksum or read-back differ
inline constexpr int kExitAnotherMaster = 6;     // `upload`: another master connected or activated meanwhile

}  // namespace rths::host
