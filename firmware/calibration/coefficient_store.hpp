#pragma once
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/status.hpp"
// Where the active coefficient set survives a restart: a file on the host-emulation board
// (bsp/host-emu/file_coefficient_store.hpp), a flash region on the target
// (flash_coefficient_store.hpp). Called at configuration time only (activation, boot), never
// from the tick, so the one virtual call is not on the tick path.
namespace rths {

class CoefficientStore {
 public:
  // Replaces the stored set. Atomic: after a power cut at any instant, load() returns either
  // the previous set or this one, never a mixture. Status::ok or the reason it failed.
  virtual Status save(const CoefficientImage& image) = 0;

  // The stored set; false when nothing valid is stored.
  virtual bool load(CoefficientImage& image) = 0;

 protected:
  ~CoefficientStore() = default;
};

}  // namespace rths
