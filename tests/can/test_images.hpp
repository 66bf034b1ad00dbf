#pragma once
#include <cstring>

#include "firmware/calibration/coefficient_store.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"
// Images and a store for the CAN tests.
namespace rths::test {

inline CoefficientImage linear_inverse(double alpha, std::uint32_t design_id, std::uint32_t flags = 0) {
  CoefficientImage image = host::make_linear_inverse_image(alpha, kThesisTickRateHz);
  image.design_id = design_id;
  image.flags = flags;
  seal_coefficient_image(image);
  return image;
}

inline bool same_bytes(const CoefficientImage& a, const CoefficientImage& b) {
  return std::memcmp(&a, &b, sizeof(a)) == 0;
}

// A store in memory that counts saves and can be told to fail.
class MemoryStore final : public CoefficientStore {
 public:
  Status save(const CoefficientImage& image) override {
    if (fail) return Status::store_failed;
    stored = image;
    has_image = true;
    ++saves;
    return Status::ok;
  }
  bool load(CoefficientImage& image) override {
    if (!has_image) return false;
    image = stored;
    return true;
  }
  CoefficientImage stored{};
  bool has_image = false;
  bool fail = false;
  int saves = 0;
};

}  // namespace rths::test
