#include "kfloc/scenario/rotation.hpp"

#include <cmath>

namespace kfloc::scenario {

Eigen::Matrix3d rotation_zyx(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 euler_rates(const Vec3& rpy, const Vec3& w) {
  const double sphi = std::sin(rpy.x()), cphi = std::cos(rpy.x());
  const double ctheta = std::cos(rpy.y()), ttheta = std::tan(rpy.y());
  return {w.x() + (w.y() * sphi + w.z() * cphi) * ttheta,  //
          w.y() * cphi - w.z() * sphi,                     //
          (w.y() * sphi + w.z() * cphi) / ctheta};
}

Vec3 body_rates(const Vec3& rpy, const Vec3& e) {
  const double sphi = std::sin(rpy.x()), cphi = std::cos(rpy.x());
  const double stheta = std::sin(rpy.y()), ctheta = std::cos(rpy.y());
  return {e.x() - e.z() * stheta,                  //
          e.y() * cphi + e.z() * sphi * ctheta,    //
          -e.y() * sphi + e.z() * cphi * ctheta};
}

}  // namespace kfloc::scenario
