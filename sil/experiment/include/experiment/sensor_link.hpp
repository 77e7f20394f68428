#pragma once
// Plant outputs y (double, SI) to the firmware's sensor sample (Real, SI): the in-process
// stand-in for sensors → CAN → HAL.
#include "control/controller.hpp"
#include "plant/plant.hpp"

namespace sftc::sil {

inline fw::SensorSample to_sensor_sample(const plant::Outputs& y) {
  fw::SensorSample s;
  s.pressure_pa = y.head<4>().cast<fw::Real>();
  s.pose = fw::Vec3(static_cast<fw::Real>(y[4]), static_cast<fw::Real>(y[6]),
                    static_cast<fw::Real>(y[8]));
  s.rate = fw::Vec3(static_cast<fw::Real>(y[5]), static_cast<fw::Real>(y[7]),
                    static_cast<fw::Real>(y[9]));
  return s;
}

}  // namespace sftc::sil
