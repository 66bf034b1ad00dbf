#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "host-tools/config/test_file.hpp"
#include "host-tools/dashboard/dashboard_run.hpp"

// The page asks for the report's plots as soon as a status carries the outputs, and the server
// answers a plot only when outputs_done() says the files are written. The two must never
// disagree: in CI (2 cores, the suite at -j2) the run thread was once preempted between storing
// the status with the outputs and setting outputs_done(), a plot was asked for in that window
// and answered 409, the page's image stayed broken and dashboard_many_runs_in_one_page waited
// 120 s for it. Here a second thread waits for the run's news as a stream does, reads the status
// at once, and checks at the first status with the outputs that outputs_done() already says so.
namespace {

TEST(DashboardRunReport, AStatusWithTheOutputsIsNeverSeenBeforeTheFilesAreDone) {
  const std::string out = (std::filesystem::temp_directory_path() / "rths-report-files-ready").string();
  int statuses_with_outputs = 0;
  int seen_before_done = 0;
  for (std::uint64_t id = 1; id <= 4; ++id) {
    auto setup = std::make_unique<rths::host::TestSetup>(
        rths::host::read_test_file(std::string(RTHS_SOURCE_DIR) + "/examples/tests/thesis-worst-case-5hz.json"));
    setup->ticks = 512;
    rths::host::DashboardRun run(std::move(setup), out + "/run-" + std::to_string(id), id);
    std::atomic<bool> stop{false};
    std::thread reader([&] {
      // Woken as a stream is: by the run's news (a new status), then straight to the status.
      std::uint64_t version = 0;
      while (!stop.load()) {
        run.wait_for_news(512, version, std::chrono::milliseconds(100));
        version = run.status_version();
        const nlohmann::json status = run.status();
        if (!status.contains("outputs")) continue;
        const bool done = run.outputs_done();
        ++statuses_with_outputs;
        if (!done) ++seen_before_done;
        return;
      }
    });
    run.set_speed(0);
    run.start();
    while (!run.outputs_done()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // The reader may still be copying the last status: give it the chance to see it.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
    reader.join();
  }
  std::filesystem::remove_all(out);
  EXPECT_EQ(statuses_with_outputs, 4) << "the reader saw the outputs of every run";
  EXPECT_EQ(seen_before_done, 0) << "statuses with the outputs seen while outputs_done() was still false";
}

}  // namespace
