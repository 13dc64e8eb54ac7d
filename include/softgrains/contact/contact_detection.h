#pragma once
// Broad phase on a cell grid (linear in N) and narrow phase disk–disk / disk–wall.
#include <softgrains/contact/contact.h>
#include <softgrains/scene/scene.h>

#include <vector>

namespace softgrains
{
/// Finds every grain pair and grain–wall pair whose gap is below the alert distance.
/// Output contacts carry geometry (a, b, n, t, point, gap, mu) sorted by key(); solver data is
/// filled by the time stepper. Grid storage is kept between calls (no allocation in steady state).
class ContactDetector
{
public:
  explicit ContactDetector(double alert_distance) : alert_(alert_distance) {}
  void   detect(const Scene &scene, std::vector<Contact> &out);
  double alert_distance() const { return alert_; }
  void   set_alert_distance(double a) { alert_ = a; }

private:
  double                alert_;
  std::vector<unsigned> cell_of_, cell_start_, items_;
};
} // namespace softgrains
