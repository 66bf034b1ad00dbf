#pragma once
#include <cstddef>
#include <cstdint>

#include "bsp/qemu-virt-a53/virt_memory_map.hpp"
#include "firmware/calibration/flash_coefficient_store.hpp"
// The coefficient store's flash region (the `Flash` of FlashCoefficientStore) on the virt
// machine's second parallel flash, a CFI flash with the Intel command set (QEMU's pflash_cfi01,
// 32 bits wide, 256 KiB erase sectors), backed by a file when QEMU is started with
// `-drive if=pflash,unit=1,format=raw,file=STORE` (64 MiB): a set written here survives QEMU
// being killed and restarted, as flash survives a power cut.
//
// The store's two slots are kFlashSlotSize (4 KiB) apart in its offsets; each is mapped to its
// own erase sector, so erasing one slot never touches the other. Commands (CFI / Intel
// "basic command set"): 0x20 + 0xD0 erase the sector, 0x40 + word program one word (bits
// only go from 1 to 0), 0x70 read status (bit 7: ready; bits 4, 5: program / erase failed),
// 0xFF back to reading the array; 0xE8 + count + words + 0xD0 program through the write buffer. Configuration-time only (the tick never waits on flash).
namespace rths::target {

class CfiFlashRegion {
 public:
  static constexpr std::uintptr_t kSectorSize = 256 * 1024;
  static constexpr std::size_t kSlots = 2;

  explicit CfiFlashRegion(std::uintptr_t base = virt::kFlash1Base) : base_(base) {}

  std::size_t size() const { return kSlots * kFlashSlotSize; }

  bool erase(std::size_t offset, std::size_t length) {
    if (offset % kFlashSlotSize != 0 || length != kFlashSlotSize || offset + length > size()) return false;
    const std::uintptr_t sector = address_of(offset);
    word(sector) = kClearStatus;
    word(sector) = kBlockErase;
    word(sector) = kConfirm;
    return finish(sector, kEraseFailed);
  }

  // Buffered programming (0xE8 at the block, the count of words less one, the words, 0xD0):
  // up to kWriteBuffer bytes in one operation of the flash's state machine, a whole image in
  // one, where word by word (0x40) it would take 670 (QEMU writes the file once per operation).
  bool write(std::size_t offset, const void* data, std::size_t length) {
    if (!inside(offset, length)) return false;
    const auto* bytes = static_cast<const std::uint8_t*>(data);
    std::size_t at = offset;
    const std::size_t end = offset + length;
    while (at < end) {
      const std::size_t first_word = at & ~std::size_t(3);
      const std::size_t buffer_end = (first_word & ~(kWriteBuffer - 1)) + kWriteBuffer;  // one write-buffer block
      const std::size_t stop = end < buffer_end ? end : buffer_end;
      const std::size_t words = (stop - first_word + 3) / 4;
      const std::uintptr_t block = address_of(first_word);
      // One word: the single-word program (QEMU's buffer sequence needs two words or more).
      if (words > 1) {
        word(block) = kWriteToBuffer;
        word(block) = std::uint32_t(words - 1);
      }
      for (std::size_t w = 0; w < words; ++w) {
        if (words == 1) word(block) = kProgram;
        // Bytes outside [offset, end) stay 0xFF, which programming leaves as they are.
        std::uint32_t value = 0xFFFFFFFFu;
        for (std::size_t b = 0; b < 4; ++b) {
          const std::size_t byte_at = first_word + 4 * w + b;
          if (byte_at >= at && byte_at < stop) value &= ~(std::uint32_t(0xFFu) << (8 * b)) | (std::uint32_t(bytes[byte_at - offset]) << (8 * b));
        }
        word(address_of(first_word + 4 * w)) = value;
      }
      if (words > 1) word(block) = kConfirm;
      if (!finish(block, kProgramFailed)) return false;
      at = stop;
    }
    return true;
  }

  void read(std::size_t offset, void* data, std::size_t length) const {
    auto* bytes = static_cast<std::uint8_t*>(data);
    if (!inside(offset, length)) {
      for (std::size_t i = 0; i < length; ++i) bytes[i] = 0xFF;
      return;
    }
    for (std::size_t i = 0; i < length; ++i) bytes[i] = virt::mmio<std::uint8_t>(address_of(offset + i));
  }

 private:
  bool inside(std::size_t offset, std::size_t length) const {
    // Within one slot: the store never writes across its slots.
    return offset + length <= size() && (length == 0 || offset / kFlashSlotSize == (offset + length - 1) / kFlashSlotSize);
  }
  std::uintptr_t address_of(std::size_t offset) const {
    return base_ + (offset / kFlashSlotSize) * kSectorSize + offset % kFlashSlotSize;
  }
  static volatile std::uint32_t& word(std::uintptr_t address) { return virt::mmio(address & ~std::uintptr_t(3)); }

  // Waits for the state machine, checks the error bits, and returns to read-array mode.
  static bool finish(std::uintptr_t address, std::uint32_t error_bits) {
    word(address) = kReadStatus;
    std::uint32_t status = 0;
    for (int polls = 0; polls < 1000000; ++polls) {
      status = word(address);
      if (status & kReady) break;
    }
    word(address) = kClearStatus;
    word(address) = kReadArray;
    return (status & kReady) && !(status & error_bits);
  }

  static constexpr std::size_t kWriteBuffer = 2048;  // bytes: the CFI query's maximum, per 16-bit device, x2 devices; kept at one device's
  static constexpr std::uint32_t kBlockErase = 0x20, kConfirm = 0xD0, kWriteToBuffer = 0xE8, kProgram = 0x40, kReadStatus = 0x70,
                                 kClearStatus = 0x50, kReadArray = 0xFF;
  static constexpr std::uint32_t kReady = 0x80, kEraseFailed = 0x20, kProgramFailed = 0x10;
  std::uintptr_t base_;
};

}  // namespace rths::target
