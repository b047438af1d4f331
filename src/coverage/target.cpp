#include "vantage/coverage/target.hpp"

namespace vantage::coverage {

double Target::total_area_m2() const {
  double a = 0.0;
  for (float w : area_m2) a += w;
  return a;
}

void Target::add_sample(const Vec3& p, const Vec3& normal, double area) {
  const Vec3 n = normal.normalized();
  x.push_back(p.x());
  y.push_back(p.y());
  z.push_back(p.z());
  nx_.push_back(static_cast<float>(n.x()));
  ny_.push_back(static_cast<float>(n.y()));
  nz_.push_back(static_cast<float>(n.z()));
  area_m2.push_back(static_cast<float>(area));
  cell.push_back(-1);
}

}  // namespace vantage::coverage
