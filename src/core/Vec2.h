#pragma once
// A 2D vector for the hot loops: a plain aggregate the compiler keeps in registers.
#include <cmath>

namespace granula {

struct Vec2 {
    double x = 0.0, y = 0.0;

    constexpr Vec2& operator+=(Vec2 o) {
        x += o.x;
        y += o.y;
        return *this;
    }
    constexpr Vec2& operator-=(Vec2 o) {
        x -= o.x;
        y -= o.y;
        return *this;
    }
    constexpr Vec2& operator*=(double s) {
        x *= s;
        y *= s;
        return *this;
    }
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) {
    return {a.x + b.x, a.y + b.y};
}
constexpr Vec2 operator-(Vec2 a, Vec2 b) {
    return {a.x - b.x, a.y - b.y};
}
constexpr Vec2 operator-(Vec2 a) {
    return {-a.x, -a.y};
}
constexpr Vec2 operator*(double s, Vec2 a) {
    return {s * a.x, s * a.y};
}
constexpr Vec2 operator*(Vec2 a, double s) {
    return {s * a.x, s * a.y};
}
constexpr double dot(Vec2 a, Vec2 b) {
    return a.x * b.x + a.y * b.y;
}
/// z-component of the 3D cross product: the 2D "torque" of b about a.
constexpr double cross(Vec2 a, Vec2 b) {
    return a.x * b.y - a.y * b.x;
}
/// Counter-clockwise perpendicular: the tangent t = perp(n).
constexpr Vec2 perp(Vec2 a) {
    return {-a.y, a.x};
}
/// omega x r for a rotation about z.
constexpr Vec2 cross(double w, Vec2 r) {
    return {-w * r.y, w * r.x};
}
inline double norm(Vec2 a) {
    return std::sqrt(dot(a, a));
}
constexpr double norm2(Vec2 a) {
    return dot(a, a);
}
/// Rotation of a body-frame vector by an angle given as (cos, sin).
constexpr Vec2 rotate(Vec2 a, double c, double s) {
    return {c * a.x - s * a.y, s * a.x + c * a.y};
}

} // namespace granula
