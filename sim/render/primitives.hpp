// Internal to qs_render: the analytic primitives the renderer casts rays against, in
// single precision (the field spans a few metres: float keeps ~1 um there).
//
// A ray is o + t d, d not normalised; intersect() returns the first entry t in
// (tmin, tmax) or kMiss. Rays that start inside a primitive do not hit it (solids are
// seen from outside only).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

namespace qs::render::detail {

struct V3 {
  float x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 normalized(V3 a) { return (1.0f / std::sqrt(dot(a, a))) * a; }
inline V3 v3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

constexpr float kMiss = std::numeric_limits<float>::infinity();

enum class Shape : uint8_t {
  kBox,       // c centre, ax/ay/az unit axes, h half extents
  kSphere,    // c centre, h.x radius
  kCapsule,   // c segment start, az unit axis, h.x radius, h.z segment length
  kCylinder,  // vertical: c base centre, h.x radius, h.z height (no bottom cap)
};

struct Prim {
  Shape shape = Shape::kBox;
  uint16_t material = 0;  // the renderer's material index (cylinders: beacon index)
  uint16_t group = 0;     // shadow-culling group
  V3 c, ax{1, 0, 0}, ay{0, 1, 0}, az{0, 0, 1}, h;
};

// Entry of the sphere (centre c, radius r) along o + t d. The closest-approach form keeps
// precision for small spheres seen from afar.
inline float hit_sphere(V3 c, float r, V3 o, V3 d, float tmin, float tmax) {
  const V3 q = o - c;
  const float a = dot(d, d);
  const float tc = -dot(q, d) / a;
  const V3 m = q + tc * d;
  const float h = r * r - dot(m, m);
  if (h < 0) return kMiss;
  const float t = tc - std::sqrt(h / a);
  return t > tmin && t < tmax ? t : kMiss;
}

inline float hit_box(const Prim& p, V3 o, V3 d, float tmin, float tmax) {
  const V3 q = o - p.c;
  const float o3[3] = {dot(q, p.ax), dot(q, p.ay), dot(q, p.az)};
  const float d3[3] = {dot(d, p.ax), dot(d, p.ay), dot(d, p.az)};
  const float h3[3] = {p.h.x, p.h.y, p.h.z};
  float enter = -kMiss, leave = kMiss;
  for (int i = 0; i < 3; ++i) {
    const float inv = 1.0f / d3[i];
    float ta = (-h3[i] - o3[i]) * inv, tb = (h3[i] - o3[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    // comparisons keep the old bound when a product is NaN (ray in a face's plane)
    if (ta > enter) enter = ta;
    if (tb < leave) leave = tb;
  }
  return enter <= leave && enter > tmin && enter < tmax ? enter : kMiss;
}

inline float hit_capsule(const Prim& p, V3 o, V3 d, float tmin, float tmax) {
  const float r = p.h.x, len = p.h.z;
  const V3 q = o - p.c;
  const float qu = dot(q, p.az), du = dot(d, p.az);
  const V3 qp = q - qu * p.az, dp = d - du * p.az;
  const float a = dot(dp, dp);
  if (a > 1e-12f * dot(d, d)) {
    const float tc = -dot(qp, dp) / a;
    const V3 m = qp + tc * dp;
    const float h = r * r - dot(m, m);
    if (h < 0) return kMiss;  // misses the infinite cylinder, so the capsule too
    const float t = tc - std::sqrt(h / a);
    const float y = qu + t * du;
    if (y >= 0 && y <= len) return t > tmin && t < tmax ? t : kMiss;
    // the entry lies beyond one end: the first hit is on that end's cap
    return hit_sphere(y < 0 ? p.c : p.c + len * p.az, r, o, d, tmin, tmax);
  }
  const float t0 = hit_sphere(p.c, r, o, d, tmin, tmax);
  const float t1 = hit_sphere(p.c + len * p.az, r, o, d, tmin, tmax);
  return t0 < t1 ? t0 : t1;
}

inline float hit_cylinder(const Prim& p, V3 o, V3 d, float tmin, float tmax) {
  const float r = p.h.x, height = p.h.z;
  const V3 q = o - p.c;
  const float a = d.x * d.x + d.y * d.y;
  if (a > 1e-12f * dot(d, d)) {
    const float tc = -(q.x * d.x + q.y * d.y) / a;
    const float mx = q.x + tc * d.x, my = q.y + tc * d.y;
    const float h = r * r - (mx * mx + my * my);
    if (h < 0) return kMiss;
    const float t = tc - std::sqrt(h / a);
    const float z = q.z + t * d.z;
    if (z >= 0 && z <= height) return t > tmin && t < tmax ? t : kMiss;
    if (z < height || d.z >= 0) return kMiss;
  } else if (q.z <= height || d.z >= 0) {
    return kMiss;
  }
  // from above: the top cap
  const float t = (height - q.z) / d.z;
  const float x = q.x + t * d.x, y = q.y + t * d.y;
  return x * x + y * y <= r * r && t > tmin && t < tmax ? t : kMiss;
}

inline float intersect(const Prim& p, V3 o, V3 d, float tmin, float tmax) {
  switch (p.shape) {
    case Shape::kBox:
      return hit_box(p, o, d, tmin, tmax);
    case Shape::kSphere:
      return hit_sphere(p.c, p.h.x, o, d, tmin, tmax);
    case Shape::kCapsule:
      return hit_capsule(p, o, d, tmin, tmax);
    case Shape::kCylinder:
      return hit_cylinder(p, o, d, tmin, tmax);
  }
  return kMiss;
}

// Does the segment o..o+d meet the box? Separating axes (the box's three and their cross
// products with the segment): no division, for shadow rays.
inline bool segment_hits_box(const Prim& p, V3 o, V3 d) {
  const V3 e = 0.5f * d;
  const V3 m = o + e - p.c;
  const float mx = dot(m, p.ax), my = dot(m, p.ay), mz = dot(m, p.az);
  const float ex = dot(e, p.ax), ey = dot(e, p.ay), ez = dot(e, p.az);
  const float ax = std::abs(ex), ay = std::abs(ey), az = std::abs(ez);
  if (std::abs(mx) > p.h.x + ax || std::abs(my) > p.h.y + ay || std::abs(mz) > p.h.z + az)
    return false;
  if (std::abs(my * ez - mz * ey) > p.h.y * az + p.h.z * ay) return false;
  if (std::abs(mz * ex - mx * ez) > p.h.x * az + p.h.z * ax) return false;
  if (std::abs(mx * ey - my * ex) > p.h.x * ay + p.h.y * ax) return false;
  return true;
}

// Does the segment o..o+d (t in (0, 1]) meet p? For shadow rays.
inline bool segment_hits(const Prim& p, V3 o, V3 d) {
  switch (p.shape) {
    case Shape::kBox:
      return segment_hits_box(p, o, d);
    case Shape::kSphere: {
      const V3 q = p.c - o;
      const float s = std::fmin(std::fmax(dot(q, d) / dot(d, d), 0.0f), 1.0f);
      const V3 m = q - s * d;
      return dot(m, m) <= p.h.x * p.h.x;
    }
    case Shape::kCapsule:
      return hit_capsule(p, o, d, 0.0f, 1.0f) < kMiss;
    case Shape::kCylinder:
      return hit_cylinder(p, o, d, 0.0f, 1.0f) < kMiss;
  }
  return false;
}

constexpr int kRing = 12;  // sides of the polygons that stand in for circles in outlines
constexpr int kMaxOutline = 2 * kRing;

// Points whose convex hull holds p's silhouette seen from `light`, so that their central
// projection from the light onto a plane holds p's shadow there: a box's corners; for a
// sphere a kRing-gon circumscribing its silhouette circle (for a capsule both end
// spheres'); for a vertical cylinder kRing-gons circumscribing its top and bottom discs.
// Returns the number of points written (0 if the light is inside p).
inline int outline_points(const Prim& p, V3 light, V3* out) {
  static const struct Ring {
    float c[kRing], s[kRing];
    Ring() {
      const double k = 1.0 / std::cos(3.14159265358979323846 / kRing);  // circumscribed
      for (int i = 0; i < kRing; ++i) {
        c[i] = static_cast<float>(k * std::cos(2 * 3.14159265358979323846 * i / kRing));
        s[i] = static_cast<float>(k * std::sin(2 * 3.14159265358979323846 * i / kRing));
      }
    }
  } ring;
  const auto silhouette = [&](V3 c, float r, V3* o) {
    const V3 d = c - light;
    const float d2 = dot(d, d);
    if (d2 <= r * r) return 0;
    const V3 centre = c - (r * r / d2) * d;
    const float rho = r * std::sqrt((d2 - r * r) / d2);
    // a basis of the silhouette's plane (perpendicular to d)
    const V3 n = (1.0f / std::sqrt(d2)) * d;
    V3 u = std::abs(n.z) < 0.9f ? V3{n.y, -n.x, 0} : V3{0, n.z, -n.y};
    u = normalized(u);
    const V3 w{n.y * u.z - n.z * u.y, n.z * u.x - n.x * u.z, n.x * u.y - n.y * u.x};
    for (int i = 0; i < kRing; ++i) o[i] = centre + (rho * ring.c[i]) * u + (rho * ring.s[i]) * w;
    return kRing;
  };
  switch (p.shape) {
    case Shape::kBox:
      for (int k = 0; k < 8; ++k)
        out[k] = p.c + ((k & 1) ? p.h.x : -p.h.x) * p.ax + ((k & 2) ? p.h.y : -p.h.y) * p.ay +
                 ((k & 4) ? p.h.z : -p.h.z) * p.az;
      return 8;
    case Shape::kSphere:
      return silhouette(p.c, p.h.x, out);
    case Shape::kCapsule: {
      const int a = silhouette(p.c, p.h.x, out);
      if (a == 0) return 0;
      const int b = silhouette(p.c + p.h.z * p.az, p.h.x, out + a);
      return b == 0 ? 0 : a + b;
    }
    case Shape::kCylinder:
      for (int i = 0; i < kRing; ++i) {
        const V3 e{p.h.x * ring.c[i], p.h.x * ring.s[i], 0};
        out[i] = p.c + e;
        out[kRing + i] = p.c + e + V3{0, 0, p.h.z};
      }
      return 2 * kRing;
  }
  return 0;
}

// Outward unit normal at a surface point x of p.
inline V3 normal_at(const Prim& p, V3 x) {
  const V3 q = x - p.c;
  switch (p.shape) {
    case Shape::kBox: {
      const float l[3] = {dot(q, p.ax) / p.h.x, dot(q, p.ay) / p.h.y, dot(q, p.az) / p.h.z};
      const V3 axes[3] = {p.ax, p.ay, p.az};
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(l[i]) > std::abs(l[k])) k = i;
      return l[k] < 0 ? -1.0f * axes[k] : axes[k];
    }
    case Shape::kSphere:
      return normalized(q);
    case Shape::kCapsule: {
      const float s = std::fmin(std::fmax(dot(q, p.az), 0.0f), p.h.z);
      return normalized(q - s * p.az);
    }
    case Shape::kCylinder:
      if (q.z > p.h.z - 1e-5f) return {0, 0, 1};
      return normalized(V3{q.x, q.y, 0});
  }
  return {0, 0, 1};
}

// Axis-aligned bounds of p in the field frame.
inline void bounds(const Prim& p, V3* lo, V3* hi) {
  V3 c, e;
  switch (p.shape) {
    case Shape::kBox:
      c = p.c;
      e = {std::abs(p.ax.x) * p.h.x + std::abs(p.ay.x) * p.h.y + std::abs(p.az.x) * p.h.z,
           std::abs(p.ax.y) * p.h.x + std::abs(p.ay.y) * p.h.y + std::abs(p.az.y) * p.h.z,
           std::abs(p.ax.z) * p.h.x + std::abs(p.ay.z) * p.h.y + std::abs(p.az.z) * p.h.z};
      break;
    case Shape::kSphere:
      c = p.c;
      e = {p.h.x, p.h.x, p.h.x};
      break;
    case Shape::kCapsule: {
      const V3 half = (0.5f * p.h.z) * p.az;
      c = p.c + half;
      e = {std::abs(half.x) + p.h.x, std::abs(half.y) + p.h.x, std::abs(half.z) + p.h.x};
      break;
    }
    case Shape::kCylinder:
      c = p.c + V3{0, 0, 0.5f * p.h.z};
      e = {p.h.x, p.h.x, 0.5f * p.h.z};
      break;
  }
  *lo = c - e;
  *hi = c + e;
}

}  // namespace qs::render::detail
