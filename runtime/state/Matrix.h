// Host-side 4x4 transforms in the RISpec convention: points are row vectors and transform as
// p' = p * M, so "apply A then B" is A * B. RiTranslate etc. premultiply the current
// transformation (CTM' = T * CTM): the new transform acts first, in object space.
// Stored row-major; the same 16 numbers read as a GLSL column-major mat4 give the matrix that
// acts on column vectors (M^T), which is exactly what the shading ABI expects.
#pragma once

#include <array>
#include <cmath>

namespace tessera::state {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
};
inline double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
inline Vec3 normalize(const Vec3& a) {
  double l = length(a);
  return l > 0 ? a * (1.0 / l) : a;
}

class Matrix {
 public:
  std::array<double, 16> m{};  // row-major: m[r * 4 + c]

  Matrix() { m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }
  static Matrix identity() { return Matrix(); }
  // From the 16 numbers of a RIB Transform/ConcatTransform (row-major, row-vector convention).
  template <typename T>
  static Matrix fromRib(const T* v) {
    Matrix r;
    for (int i = 0; i < 16; ++i) r.m[i] = v[i];
    return r;
  }
  double operator()(int r, int c) const { return m[r * 4 + c]; }
  double& operator()(int r, int c) { return m[r * 4 + c]; }

  Matrix operator*(const Matrix& b) const {
    Matrix r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double s = 0;
        for (int k = 0; k < 4; ++k) s += (*this)(i, k) * b(k, j);
        r(i, j) = s;
      }
    return r;
  }

  static Matrix translate(double dx, double dy, double dz) {
    Matrix r;
    r(3, 0) = dx;
    r(3, 1) = dy;
    r(3, 2) = dz;
    return r;
  }
  static Matrix scale(double sx, double sy, double sz) {
    Matrix r;
    r(0, 0) = sx;
    r(1, 1) = sy;
    r(2, 2) = sz;
    return r;
  }
  // Rotation by `degrees` about the axis (ax, ay, az): Rotate 90 0 0 1 takes +x to +y.
  static Matrix rotate(double degrees, double ax, double ay, double az) {
    Vec3 a = normalize(Vec3(ax, ay, az));
    double rad = degrees * M_PI / 180.0, c = std::cos(rad), s = std::sin(rad), t = 1 - c;
    // Column-vector Rodrigues matrix R; the row-vector form is its transpose.
    double R[3][3] = {{t * a.x * a.x + c, t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y},
                      {t * a.x * a.y + s * a.z, t * a.y * a.y + c, t * a.y * a.z - s * a.x},
                      {t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, t * a.z * a.z + c}};
    Matrix r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = R[j][i];
    return r;
  }
  // RiPerspective: x' = x / (z tan(fov/2)), y' likewise, as a projective matrix (w = z).
  static Matrix perspective(double fovDegrees) {
    double f = 1.0 / std::tan(fovDegrees * M_PI / 360.0);
    Matrix r;
    r.m = {f, 0, 0, 0, 0, f, 0, 0, 0, 0, 1, 1, 0, 0, -1, 0};
    return r;
  }

  Vec3 transformPoint(const Vec3& p) const {
    double x = p.x * m[0] + p.y * m[4] + p.z * m[8] + m[12];
    double y = p.x * m[1] + p.y * m[5] + p.z * m[9] + m[13];
    double z = p.x * m[2] + p.y * m[6] + p.z * m[10] + m[14];
    double w = p.x * m[3] + p.y * m[7] + p.z * m[11] + m[15];
    if (w != 1.0 && w != 0.0) return {x / w, y / w, z / w};
    return {x, y, z};
  }
  Vec3 transformVector(const Vec3& v) const {
    return {v.x * m[0] + v.y * m[4] + v.z * m[8], v.x * m[1] + v.y * m[5] + v.z * m[9],
            v.x * m[2] + v.y * m[6] + v.z * m[10]};
  }
  // Normals transform with the inverse transpose: n' = n * (M^-1)^T.
  Vec3 transformNormal(const Vec3& n) const {
    Matrix inv = inverse();
    return {n.x * inv.m[0] + n.y * inv.m[1] + n.z * inv.m[2],
            n.x * inv.m[4] + n.y * inv.m[5] + n.z * inv.m[6],
            n.x * inv.m[8] + n.y * inv.m[9] + n.z * inv.m[10]};
  }
  // RenderMan's geometric types: how a value given in one space reaches another.
  enum class Geometric { Point, Vector, Normal };
  // Transforms n consecutive float triples in place (normals by the inverse transpose, which
  // is computed once for all of them).
  void transformTriples(Geometric g, float* xyz, size_t n) const {
    const Matrix normals = g == Geometric::Normal ? inverse().transposed() : Matrix();
    for (size_t i = 0; i < n; ++i) {
      float* f = xyz + 3 * i;
      Vec3 v(f[0], f[1], f[2]);
      Vec3 r = g == Geometric::Point    ? transformPoint(v)
               : g == Geometric::Vector ? transformVector(v)
                                        : normals.transformVector(v);
      f[0] = float(r.x), f[1] = float(r.y), f[2] = float(r.z);
    }
  }
  double determinant3() const {
    return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
           m[2] * (m[4] * m[9] - m[5] * m[8]);
  }
  Matrix transposed() const {
    Matrix r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) r(i, j) = (*this)(j, i);
    return r;
  }
  // General 4x4 inverse (Gauss-Jordan with partial pivoting); singular -> identity-ish zeros.
  Matrix inverse() const {
    double a[4][8];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 8; ++j) a[i][j] = j < 4 ? (*this)(i, j) : (j - 4 == i ? 1.0 : 0.0);
    for (int c = 0; c < 4; ++c) {
      int p = c;
      for (int r = c + 1; r < 4; ++r)
        if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
      if (std::fabs(a[p][c]) < 1e-300) return Matrix();
      if (p != c)
        for (int j = 0; j < 8; ++j) std::swap(a[p][j], a[c][j]);
      double d = a[c][c];
      for (int j = 0; j < 8; ++j) a[c][j] /= d;
      for (int r = 0; r < 4; ++r)
        if (r != c) {
          double f = a[r][c];
          if (f != 0)
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
        }
    }
    Matrix r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) r(i, j) = a[i][j + 4];
    return r;
  }
  std::array<float, 16> toFloats() const {
    std::array<float, 16> f;
    for (int i = 0; i < 16; ++i) f[i] = float(m[i]);
    return f;
  }
};

}  // namespace tessera::state
