// The persistent stores: the target's two-slot flash scheme under power cuts at every point of
// a save, and the host board's file store.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "firmware/calibration/flash_coefficient_store.hpp"
#include "bsp/host-emu/file_coefficient_store.hpp"
#include "tests/can/test_images.hpp"

namespace rths {
namespace {

using Flash = RamFlashRegion<2 * kFlashSlotSize>;

TEST(FlashCoefficientStore, SavesAlternateSlotsAndLoadTheNewest) {
  static Flash flash;
  FlashCoefficientStore<Flash> store(flash);
  CoefficientImage loaded{};
  EXPECT_FALSE(store.load(loaded)) << "erased flash holds nothing";
  for (std::uint32_t id = 1; id <= 5; ++id) {
    ASSERT_EQ(store.save(test::linear_inverse(10.0 + id, id)), Status::ok);
    ASSERT_TRUE(store.load(loaded));
    EXPECT_EQ(loaded.design_id, id);
    EXPECT_EQ(store.newest_valid_slot(), int((id + 1) % 2)) << "slot 0, 1, 0, ...";
  }
}

// Cut the power after every k-th byte of the save's writes: the store then holds the previous
// set, or (only when the header was fully written) the new one, never anything else.
TEST(FlashCoefficientStore, PowerCutAnywhereLeavesThePreviousSet) {
  const CoefficientImage previous = test::linear_inverse(11.0, 100);
  const CoefficientImage next = test::linear_inverse(17.0, 200);
  const std::size_t total_bytes = sizeof(CoefficientImage) + sizeof(FlashSlotHeader);
  int saw_previous = 0, saw_next = 0;
  for (std::size_t cut = 0; cut <= total_bytes; cut += (cut < total_bytes - 20 ? 37 : 1)) {
    static Flash flash;
    flash = Flash();
    FlashCoefficientStore<Flash> store(flash);
    ASSERT_EQ(store.save(previous), Status::ok);
    flash.cut_power_after(cut);
    const Status outcome = store.save(next);
    flash.power_restored();
    FlashCoefficientStore<Flash> after_restart(flash);
    CoefficientImage loaded{};
    ASSERT_TRUE(after_restart.load(loaded)) << "cut after " << cut << " bytes";
    if (cut < total_bytes) {
      EXPECT_EQ(outcome, Status::store_failed);
      EXPECT_TRUE(test::same_bytes(loaded, previous)) << "cut after " << cut << " bytes";
      ++saw_previous;
    } else {
      EXPECT_EQ(outcome, Status::ok);
      EXPECT_TRUE(test::same_bytes(loaded, next));
      ++saw_next;
    }
  }
  EXPECT_GT(saw_previous, 70);
  EXPECT_EQ(saw_next, 1);
}

TEST(FlashCoefficientStore, DamagedNewestSlotFallsBackToTheOther) {
  static Flash flash;
  FlashCoefficientStore<Flash> store(flash);
  ASSERT_EQ(store.save(test::linear_inverse(11.0, 1)), Status::ok);
  ASSERT_EQ(store.save(test::linear_inverse(12.0, 2)), Status::ok);
  // Bits cleared in the newest slot's image (d[0], the non-zero alpha), as a worn cell would.
  const std::uint8_t cleared[8] = {};
  flash.write(kFlashSlotSize + sizeof(FlashSlotHeader) + offsetof(CoefficientImage, d), cleared, sizeof(cleared));
  CoefficientImage loaded{};
  ASSERT_TRUE(store.load(loaded));
  EXPECT_EQ(loaded.design_id, 1u);
}

TEST(FileCoefficientStore, RoundTripAndAnInterruptedSaveIsIgnored) {
  const std::string directory = ::testing::TempDir() + "/rths-can-store-" + std::to_string(::getpid());
  std::filesystem::remove_all(directory);
  FileCoefficientStore store(directory);
  CoefficientImage loaded{};
  EXPECT_FALSE(store.load(loaded));
  const CoefficientImage image = test::linear_inverse(15.0, 77);
  ASSERT_EQ(store.save(image), Status::ok);
  // A crash during the next save leaves a partial temporary file; the image is untouched.
  std::ofstream(directory + "/active.img.partial", std::ios::binary) << "half a set";
  ASSERT_TRUE(store.load(loaded));
  EXPECT_TRUE(test::same_bytes(loaded, image));
  EXPECT_EQ(std::filesystem::file_size(store.image_path()), sizeof(CoefficientImage));
  // A truncated active file (not written by this store) is not taken.
  std::ofstream(store.image_path(), std::ios::binary | std::ios::trunc) << "short";
  EXPECT_FALSE(store.load(loaded));
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace rths
