#include "host-tools/upload/upload_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "firmware/core/crc32.hpp"
#include "firmware/core/status.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/upload/can_options.hpp"
#include "host-tools/upload/node_status.hpp"
#include "host-tools/upload/xcp_master.hpp"

namespace rths::host {
namespace {

using namespace rths::xcp;

// The checksum step. CRC-32 over a sealed image's data, its own CRC field and the zero tail is
// one constant for every sealed image (the CRC residue), so a whole-page checksum cannot tell
// the image sent from another valid one. Instead: XCP_CRC_32 over the bytes the image's CRC
// covers must equal the same CRC computed here over the bytes sent (for a sealed image: its CRC
// field, which identifies the set), and XCP_CRC_32 over the last 8 bytes (CRC field and tail)
// must equal theirs. An image sent unsealed on purpose (--no-local-check) passes when the staged
// page holds exactly its bytes, so that the node's own refusal can be seen.
constexpr std::uint32_t kCoveredBytes = offsetof(CoefficientImage, crc32);

struct StagedCheck {
  std::uint32_t covered_crc = 0;  // node's XCP_CRC_32 over the covered bytes
  std::uint32_t tail_crc = 0;     // node's XCP_CRC_32 over the CRC field and the tail

  static const std::uint8_t* bytes(const CoefficientImage& image) { return reinterpret_cast<const std::uint8_t*>(&image); }
  static std::uint32_t covered(const CoefficientImage& image) { return crc32(bytes(image), kCoveredBytes); }
  static std::uint32_t tail(const CoefficientImage& image) {
    return crc32(bytes(image) + kCoveredBytes, sizeof(image) - kCoveredBytes);
  }
  bool matches(const CoefficientImage& image) const { return covered_crc == covered(image) && tail_crc == tail(image); }
  std::string describe(const CoefficientImage& image) const {
    return "XCP_CRC_32 of bytes 0.." + std::to_string(kCoveredBytes - 1) + " is " + hex32(covered_crc) + ", the image's " +
           hex32(covered(image)) + (tail_crc == tail(image) ? "" : "; CRC field or tail differ");
  }
};

StagedCheck check_staged_page(XcpMaster& master, const CoefficientImage& image) {
  StagedCheck check;
  check.covered_crc = master.build_checksum_crc32(kCalibrationSegmentAddress, kCoveredBytes);
  check.tail_crc = master.build_checksum_crc32(kCalibrationSegmentAddress + kCoveredBytes, sizeof(image) - kCoveredBytes);
  return check;
}

int exit_code_for(const XcpFailure& failure) {
  if (failure.kind == XcpFailure::Kind::session_lost) return kExitAnotherMaster;
  return failure.kind == XcpFailure::Kind::refused ? kExitRefused : kExitNoResponse;
}

// Whether the node's active set is still the one this upload activated (its CRC, and no
// activation since: the node counts them).
bool still_ours(const NodeStatus& status, const CoefficientImage& image, std::uint32_t activations_after_ours) {
  return status.block.active_crc32 == image.crc32 && status.block.activations == activations_after_ours;
}

void report_other_activation(std::ostream& errors, const NodeStatus& status, const CoefficientImage& image,
                             std::uint32_t activations_after_ours) {
  errors << "rths upload: verify: another master activated a set after this one (the node counts "
         << status.block.activations << " activations since it started, " << activations_after_ours
         << " just after this one); the active set is now crc " << hex32(status.block.active_crc32)
         << (status.block.active_crc32 == image.crc32 ? " (the same image, activated again)" : ", not this image") << "\n";
}

struct UploadArguments {
  CanArguments can;
  std::string path;
  bool no_local_check = false, quiet = false;
};

int upload(const UploadArguments& arguments) {
  const CanOptions options = resolve_can_options(arguments.can);
  const std::string& path = arguments.path;
  const CoefficientImage image = arguments.no_local_check ? read_coefficient_image_bytes(path) : read_coefficient_image(path);
  if (!arguments.quiet) std::cerr << "image: " << path << ", made by " << image_producer(image) << "\n";
  auto port = open_socketcan_port(options.interface, options.identifiers.response_id, options.identifiers.extended,
                                  options.format.fd);
  return upload_image(*port, master_options_for(options), image, options.secret, arguments.quiet ? nullptr : &std::cerr, std::cout,
                      std::cerr);
}

struct StatusArguments {
  CanArguments can;
  bool json = false;
};

int status(const StatusArguments& arguments);

}  // namespace

SubcommandAction add_upload_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<UploadArguments>();
  CLI::App* upload_app = rths.add_subcommand(
      "upload", "coefficient image -> node over XCP on CAN (verify, activate, read back); exit 3 refused, 4 no answer, 5 verify failed");
  upload_app->add_option("IMAGE", arguments->path, "the coefficient image (from rths design)")->required();
  add_can_options(*upload_app, arguments->can);
  upload_app->add_flag("--no-local-check", arguments->no_local_check,
                       "send the image without validating it here (the node still checks)");
  upload_app->add_flag("--quiet", arguments->quiet, "no progress lines");
  return [arguments] { return upload(*arguments); };
}

int upload_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_upload_subcommand, arguments); }

SubcommandAction add_status_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<StatusArguments>();
  CLI::App* status_app =
      rths.add_subcommand("status", "the CAN calibration node's state and active coefficient set; exit 4 no answer");
  add_can_options(*status_app, arguments->can);
  status_app->add_flag("--json", arguments->json, "print the node's state as JSON (for scripts) instead of text");
  return [arguments] { return status(*arguments); };
}

int status_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_status_subcommand, arguments); }

int upload_image(CanPort& port, const XcpMasterOptions& master_options, const CoefficientImage& image,
                 const std::uint8_t* secret, std::ostream* progress, std::ostream& out, std::ostream& errors) {
  XcpMaster master(port, master_options);
  const auto* image_bytes = reinterpret_cast<const std::uint8_t*>(&image);
  const std::vector<std::uint8_t> bytes(image_bytes, image_bytes + sizeof(image));
  const int retries = master_options.retries;

  const char* step = "connect";
  try {
    const XcpConnection connection = master.connect();
    if (progress)
      *progress << "connect: ok (MAX_CTO " << int(connection.max_cto) << ", block mode "
                << (connection.max_block_size ? "MAX_BS " + std::to_string(connection.max_block_size) : std::string("off"))
                << ")\n";
    step = "unlock";
    if (connection.protection & kResourceCalibrationPaging) {
      master.unlock_calibration(secret);
      if (progress) *progress << "unlock: ok\n";
    }
    step = "select the staged page";
    master.set_cal_page(kPageModeXcp, kStagedPage);

    // Download, then verify the whole staged page with BUILD_CHECKSUM. When it differs (a data
    // frame damaged on the way), repair: checksum the page piece by piece and send again only
    // the pieces that differ, each until its own checksum matches.
    step = "download";
    master.download(kCalibrationSegmentAddress, bytes, [&](std::size_t done, std::size_t total) {
      if (progress) *progress << "download: " << done << "/" << total << " bytes\n";
    });
    step = "checksum";
    StagedCheck staged = check_staged_page(master, image);
    for (int pass = 0; !staged.matches(image); ++pass) {
      if (pass >= retries) {
        errors << "rths upload: checksum: the staged page differs from the image after " << pass + 1 << " passes ("
               << staged.describe(image) << "); nothing was activated\n";
        return kExitVerifyFailed;
      }
      if (progress) *progress << "checksum: staged page differs (" << staged.describe(image) << "), repairing\n";
      constexpr std::size_t kPiece = 252;
      for (std::size_t offset = 0; offset < bytes.size(); offset += kPiece) {
        const std::size_t count = std::min(kPiece, bytes.size() - offset);
        const std::uint32_t address = kCalibrationSegmentAddress + std::uint32_t(offset);
        const std::uint32_t wanted = crc32(bytes.data() + offset, count);
        for (int attempt = 0; master.build_checksum_crc32(address, std::uint32_t(count)) != wanted; ++attempt) {
          if (attempt >= 2) break;  // the whole-page check below counts the passes and reports
          step = "download";
          master.download(address, std::vector<std::uint8_t>(bytes.begin() + long(offset), bytes.begin() + long(offset + count)));
          step = "checksum";
        }
      }
      staged = check_staged_page(master, image);
    }
    if (progress)
      *progress << "checksum: ok (XCP_CRC_32 of bytes 0.." << kCoveredBytes - 1 << " is " << hex32(staged.covered_crc)
                << (staged.covered_crc == image.crc32 ? ", the image's CRC field" : ", as sent (the image's CRC field differs)")
                << "; CRC field and tail match)\n";

    step = "activate";
    // The answer to SET_CAL_PAGE alone is not proof (XCP on CAN has no sequence numbers, so a
    // late duplicate RES can pose as it): the node's status block must show the image's CRC.
    std::uint32_t activations_after_ours = 0;
    for (int attempt = 0;; ++attempt) {
      try {
        master.set_cal_page(kPageModeEcu, kStagedPage);
      } catch (const XcpFailure& failure) {
        if (failure.kind != XcpFailure::Kind::refused) throw;
        errors << "rths upload: activate: the node refused the coefficient set: "
               << describe(static_cast<Status>(failure.detail)) << " (" << describe_error(failure.error_code)
               << "); the previous set stays active\n";
        return kExitRefused;
      }
      const NodeStatus status = read_node_status(master, retries + 1);
      activations_after_ours = status.block.activations;
      if (status.block.active_crc32 == image.crc32) break;
      if (attempt >= retries) {
        errors << "rths upload: activate: the node acknowledged, but its active set is still crc "
               << hex32(status.block.active_crc32) << " (after " << attempt + 1 << " activations)\n";
        return kExitVerifyFailed;
      }
    }
    if (progress) *progress << "activate: ok\n";

    step = "read back";
    master.set_cal_page(kPageModeXcp, kActivePage);
    // Compared piece by piece, and a piece that differs is read again: a damaged response
    // frame should cost one re-read, not the whole page.
    constexpr std::size_t kPiece = 252;
    for (std::size_t offset = 0; offset < bytes.size(); offset += kPiece) {
      const std::size_t count = std::min(kPiece, bytes.size() - offset);
      for (int attempt = 0;; ++attempt) {
        const std::vector<std::uint8_t> active = master.upload(kCalibrationSegmentAddress + std::uint32_t(offset), count);
        std::size_t difference = count;
        for (std::size_t i = 0; i < count; ++i)
          if (active[i] != bytes[offset + i]) {
            difference = i;
            break;
          }
        if (difference == count) break;
        // The bytes may have been damaged on the way back: the node's own CRC over the piece
        // of its active page settles whether its memory holds the image.
        const std::uint32_t address = kCalibrationSegmentAddress + std::uint32_t(offset);
        if (master.build_checksum_crc32(address, std::uint32_t(count)) == crc32(bytes.data() + offset, count)) {
          if (progress) *progress << "read back: bytes " << offset << ".." << offset + count - 1
                                  << " arrived damaged; the node's checksum of them matches\n";
          break;
        }
        if (attempt >= retries) {
          const NodeStatus status = read_node_status(master, retries + 1);
          if (!still_ours(status, image, activations_after_ours)) {
            report_other_activation(errors, status, image, activations_after_ours);
            return kExitAnotherMaster;
          }
          char detail[96];
          std::snprintf(detail, sizeof(detail), " (read 0x%02X, image 0x%02X; after %d reads)", active[difference],
                        bytes[offset + difference], attempt + 1);
          errors << "rths upload: read back: the active page differs from the image at byte " << offset + difference
                 << detail << "\n";
          return kExitVerifyFailed;
        }
      }
    }
    if (progress) *progress << "read back: ok (" << bytes.size() << " bytes match)\n";
    // Last: the active set is still the one sent, and nobody activated another since.
    step = "verify";
    NodeStatus status = read_node_status(master, retries + 1);
    for (int attempt = 0; !still_ours(status, image, activations_after_ours) && attempt < retries; ++attempt)
      status = read_node_status(master, retries + 1);  // a damaged answer: read again
    if (!still_ours(status, image, activations_after_ours)) {
      report_other_activation(errors, status, image, activations_after_ours);
      return kExitAnotherMaster;
    }
    if (progress)
      *progress << "verify: the active set is the one sent (crc " << hex32(image.crc32) << ", activation "
                << activations_after_ours << " since the node started, none after it)\n";
    master.disconnect();
    out << "activated: crc " << hex32(image.crc32) << ", strategy "
              << strategy_name(static_cast<TrackingStrategy>(image.strategy)) << ", design_id " << hex32(image.design_id)
              << (image.flags & kFlagBumpless ? ", bumpless" : "") << "\n";
    out << "retries: " << master.retries_used() << "\n";
    return 0;
  } catch (const XcpFailure& failure) {
    errors << "rths upload: " << step << ": " << failure.what() << "\n";
    return exit_code_for(failure);
  }
}

namespace {

int status(const StatusArguments& arguments) {
  const CanOptions options = resolve_can_options(arguments.can);
  try {
    const NodeState state = read_node_state(options);
    if (arguments.json) {
      std::cout << node_state_json(state).dump(2) << "\n";
      return 0;
    }
    std::cout << "node: " << state.name << " (A2L " << state.a2l << ") on " << state.interface << "\n";
    std::cout << "calibration: " << (state.calibration_locked ? "locked" : "unlocked") << "\n";
    print_node_status(std::cout, state.status);
    return 0;
  } catch (const XcpFailure& failure) {
    std::cerr << "rths status: " << failure.what() << "\n";
    return exit_code_for(failure);
  }
}

}  // namespace
}  // namespace rths::host
