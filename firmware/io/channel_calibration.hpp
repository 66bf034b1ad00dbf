#pragma once
// A sensor's or an output's calibration as the rig file gives it: engineering units per volt
// and the units at 0 V. Calibration arithmetic (firmware/io/) turns it into per-count factors;
// the drivers below it only ever see counts.
namespace rths {

struct ChannelCalibration {
  double units_per_volt;  // e.g. in/V for the LVDT, lb/V for the load cell
  double offset;          // engineering units at 0 V
};

// A gain that is finite and not zero (the DAC scaling divides by it; an infinite or NaN gain
// would turn every reading into NaN) and a finite offset. The sign is the wiring's: negative
// gains are allowed.
inline bool calibration_usable(const ChannelCalibration& calibration) {
  const double gain = calibration.units_per_volt, offset = calibration.offset;
  return gain != 0.0 && gain - gain == 0.0 && offset - offset == 0.0;
}

}  // namespace rths
