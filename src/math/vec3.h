// Vec3: three doubles, used for directions; Point3 for positions; Color for linear RGB.
//
// Products are named: dot, cross and hadamard (component-wise). operator* is only
// scalar x vector.
#pragma once

#include <cmath>
#include <ostream>

namespace rt {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3& operator+=(const Vec3& v) {
    x += v.x;
    y += v.y;
    z += v.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& v) {
    x -= v.x;
    y -= v.y;
    z -= v.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr Vec3& operator/=(double s) { return *this *= 1.0 / s; }

  constexpr bool operator==(const Vec3&) const = default;
};

// A position in space. The same representation as Vec3; the name says what is meant.
using Point3 = Vec3;
// Linear RGB, nominally in 0..1 (values above 1 are allowed before tone mapping).
using Color = Vec3;

constexpr Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator*(double s, const Vec3& v) { return {s * v.x, s * v.y, s * v.z}; }
constexpr Vec3 operator*(const Vec3& v, double s) { return s * v; }
constexpr Vec3 operator/(const Vec3& v, double s) { return (1.0 / s) * v; }

constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr Vec3 hadamard(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

constexpr double length_squared(const Vec3& v) { return dot(v, v); }
inline double length(const Vec3& v) { return std::sqrt(dot(v, v)); }
// The unit vector along v; v must not be zero.
inline Vec3 normalize(const Vec3& v) { return v / length(v); }

inline Vec3 abs(const Vec3& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }
// std::fmin / std::fmax as inline comparisons (without -ffast-math they are library calls,
// and the offset rule calls them for every secondary ray): a NaN operand gives the other
// one; the order of +0 and -0 is unspecified, as it is for std::fmax.
constexpr double nan_skipping_min(double a, double b) { return (a < b || b != b) ? a : b; }
constexpr double nan_skipping_max(double a, double b) { return (a > b || b != b) ? a : b; }

inline Vec3 min(const Vec3& a, const Vec3& b) {
  return {nan_skipping_min(a.x, b.x), nan_skipping_min(a.y, b.y), nan_skipping_min(a.z, b.z)};
}
inline Vec3 max(const Vec3& a, const Vec3& b) {
  return {nan_skipping_max(a.x, b.x), nan_skipping_max(a.y, b.y), nan_skipping_max(a.z, b.z)};
}
inline double max_component(const Vec3& v) {
  return nan_skipping_max(v.x, nan_skipping_max(v.y, v.z));
}
inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// ---- Directions ------------------------------------------------------------------------
//
// One rule for every vector an input gives as a direction (a normal, an axis, an edge, a
// view): it is finite and its largest component magnitude m is at least
// kMinDirectionComponent. Then (1/m)·v neither overflows nor loses the direction (its largest
// component is ±1, its length in [1, √3]); and as no number of a scene exceeds 1e30, v · v
// and the cross product of two such vectors stay far inside the doubles' range, so
// normalize(v) is exact to rounding. Below the floor (a subnormal m such as 1e-311) 1/m
// overflows and the direction becomes NaN. The floor is the inverse of the largest number a
// scene may hold, the same one the scale factors keep to.
inline constexpr double kMinDirectionComponent = 1e-30;

inline double largest_magnitude(const Vec3& v) { return max_component(abs(v)); }

inline bool is_direction(const Vec3& v) {
  return is_finite(v) && largest_magnitude(v) >= kMinDirectionComponent;
}

// v multiplied by the inverse of its largest component magnitude, so that the largest
// component becomes ±1; v must be a direction (is_direction), or 1/m may overflow.
inline Vec3 rescaled(const Vec3& v) {
  const double m = largest_magnitude(v);
  return m > 0 ? v / m : v;
}

// The unit vector along any finite non-zero v, or the zero vector for a zero or non-finite
// one: for internal sums and interpolations, not for what an input gives. Where v · v is
// safely representable (m in [1e-150, 1e150]) it is normalize(v) itself; elsewhere v is
// first divided by m component by component (not multiplied by 1/m, which overflows for a
// subnormal m).
inline Vec3 unit_or_zero(const Vec3& v) {
  const double m = largest_magnitude(v);
  if (!(m > 0) || !is_finite(v)) return {};
  if (m >= 1e-150 && m <= 1e150) return normalize(v);
  return normalize(Vec3{v.x / m, v.y / m, v.z / m});
}

inline std::ostream& operator<<(std::ostream& out, const Vec3& v) {
  return out << '(' << v.x << ", " << v.y << ", " << v.z << ')';
}

}  // namespace rt
