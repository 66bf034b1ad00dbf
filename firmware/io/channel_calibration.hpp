#pragma once
// A sensor's or an output's calibration as the rig file gives it: engineering units per volt
// and the units at 0 V. Calibration arithmetic (firmware/io/) turns it into per-count factors;
// the drivers below it only ever see counts.
namespace rths {

struct ChannelCalibration {
  double units_per_volt;  // e.g. in/V for the LVDT, lb/V for the load cell
  double offset;          // engineering units at 0 V
};

}  // namespace rths
