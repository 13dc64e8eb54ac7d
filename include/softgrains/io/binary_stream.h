#pragma once
// Plain binary serialisation for checkpoints: fixed-size values in the machine's byte order
// (a checkpoint is resumed on the machine, or the cluster, that wrote it), vectors with their
// length first. The reader checks every length against what is left, so a truncated or foreign
// file fails with a message instead of reading garbage.
#include <softgrains/core/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace softgrains
{
class BinaryOut
{
public:
  template <class T>
  void put(const T &x)
  {
    static_assert(std::is_trivially_copyable_v<T>, "put: plain values only");
    const char *p = reinterpret_cast<const char *>(&x);
    buffer_.append(p, sizeof(T));
  }
  void put(const std::string &s)
  {
    put(std::uint64_t(s.size()));
    buffer_.append(s);
  }
  template <class T>
  void put(const std::vector<T> &v)
  {
    put(std::uint64_t(v.size()));
    for (const T &x : v)
      put(x);
  }
  template <int R, int C, int O, int MR, int MC>
  void put(const Eigen::Matrix<double, R, C, O, MR, MC> &m)
  {
    static_assert(R > 0 && C > 0, "fixed-size matrices only");
    buffer_.append(reinterpret_cast<const char *>(m.data()), sizeof(double) * R * C);
  }
  void put(const Eigen::VectorXd &v)
  {
    put(std::uint64_t(v.size()));
    buffer_.append(reinterpret_cast<const char *>(v.data()), sizeof(double) * v.size());
  }
  const std::string &bytes() const { return buffer_; }

private:
  std::string buffer_;
};

class BinaryIn
{
public:
  BinaryIn(std::string bytes, std::string source) : bytes_(std::move(bytes)), source_(std::move(source)) {}

  template <class T>
  void get(T &x)
  {
    static_assert(std::is_trivially_copyable_v<T>, "get: plain values only");
    need(sizeof(T));
    std::memcpy(&x, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
  }
  void get(std::string &s)
  {
    const std::size_t n = count(1);
    s.assign(bytes_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  void get(std::vector<T> &v)
  {
    v.resize(count(1));
    for (T &x : v)
      get(x);
  }
  template <int R, int C, int O, int MR, int MC>
  void get(Eigen::Matrix<double, R, C, O, MR, MC> &m)
  {
    static_assert(R > 0 && C > 0, "fixed-size matrices only");
    need(sizeof(double) * R * C);
    std::memcpy(m.data(), bytes_.data() + pos_, sizeof(double) * R * C);
    pos_ += sizeof(double) * R * C;
  }
  void get(Eigen::VectorXd &v)
  {
    v.resize(count(sizeof(double)));
    std::memcpy(v.data(), bytes_.data() + pos_, sizeof(double) * v.size());
    pos_ += sizeof(double) * v.size();
  }
  template <class T>
  T get()
  {
    T x;
    get(x);
    return x;
  }
  bool               at_end() const { return pos_ == bytes_.size(); }
  /// The format version of what is being read (set by the reader of the header), so that
  /// readers can skip fields older files do not have.
  unsigned           version = 0;
  const std::string &source() const { return source_; }

  /// A stored element count, checked against the bytes left (each element takes at least
  /// min_bytes_each).
  std::size_t count(std::size_t min_bytes_each)
  {
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - pos_) / std::max<std::size_t>(1, min_bytes_each))
      throw InputError(source_ + ": truncated or not a softgrains checkpoint (a length runs past the end)");
    return std::size_t(n);
  }

private:
  void need(std::size_t n) const
  {
    if (bytes_.size() - pos_ < n)
      throw InputError(source_ + ": truncated or not a softgrains checkpoint");
  }
  std::string bytes_;
  std::string source_;
  std::size_t pos_ = 0;
};
} // namespace softgrains
