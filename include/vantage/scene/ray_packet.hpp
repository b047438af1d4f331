#pragma once
/// A packet of 16 occlusion rays in the scene's float frame (positions relative to
/// Scene::origin()). Its layout matches Embree's RTCRay16 so the scene traces it without a copy.
#include <cstdint>

namespace vantage::scene {

struct alignas(64) RayPacket16 {
  float org_x[16];
  float org_y[16];
  float org_z[16];
  float tnear[16];
  float dir_x[16];
  float dir_y[16];
  float dir_z[16];
  float time[16];
  float tfar[16];  ///< set to -inf by occluded16 for rays that hit something
  std::uint32_t mask[16];
  std::uint32_t id[16];
  std::uint32_t flags[16];
};

/// Validity mask of a packet: -1 = trace this lane, 0 = skip (Embree's convention).
struct alignas(64) PacketMask16 {
  std::int32_t valid[16];
};

}  // namespace vantage::scene
