#pragma once
// Small fixed-size types shared by every layer (Eigen, value semantics, no heap).
#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace softgrains
{
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// z-component of the 2D cross product a x b.
inline double cross(const Vec2 &a, const Vec2 &b) { return a.x() * b.y() - a.y() * b.x(); }

/// Error in the user's input: the message names the file, the parameter and what is valid.
/// main() prints it and exits non-zero.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A run stopped on a numerical failure (NaN, solver breakdown) rather than writing garbage.
class NumericalError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// An output that cannot be written (disk full, a read-only folder): the run stops with the
/// files it wrote before complete, nothing corrupt under a final name.
class OutputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Thrown after the checkpoint that a SIGINT or SIGTERM asked for (resumable), or by a run that
/// takes no checkpoints.
class Interrupted : public std::runtime_error
{
public:
  explicit Interrupted(const std::string &what, bool resumable = true) : std::runtime_error(what), resumable_(resumable) {}
  bool resumable() const { return resumable_; }

private:
  bool resumable_;
};

/// A grain's iteration matrix M + h^2 theta^2 K_t is not positive definite (the step is too
/// long for the grain's stress state; the stepper cuts it and remembers the grain).
class IndefiniteIterationMatrix : public NumericalError
{
public:
  IndefiniteIterationMatrix(const std::string &what, std::uint64_t grain_id)
    : NumericalError(what), grain(grain_id)
  {}
  std::uint64_t grain;
};
} // namespace softgrains
