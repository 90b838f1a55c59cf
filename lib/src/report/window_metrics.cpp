// Peak and RMS of the history columns over a window of the run (output.window,
// docs/scene-format.md; output.hpp).

#include <cmath>

#include "flextrack/report/output.hpp"

namespace flextrack {

std::vector<WindowMetric> windowMetrics(const RunResult& r, double t_from) {
  std::vector<WindowMetric> out;
  std::size_t first = 0;
  while (first < r.rows.size() && r.rows[first](0) < t_from) ++first;
  if (r.rows.size() < first + 2) return out;
  const double T = r.rows.back()(0) - r.rows[first](0);
  for (std::size_t c = 1; c < r.columns.size(); ++c) {
    WindowMetric m{r.columns[c], 0.0, 0.0};
    double integral = 0;  // int x^2 dt, trapezoidal between the rows
    for (std::size_t i = first; i < r.rows.size(); ++i) {
      const double x = r.rows[i](c);
      m.peak = std::max(m.peak, std::abs(x));
      if (i > first) {
        const double xp = r.rows[i - 1](c);
        integral += 0.5 * (r.rows[i](0) - r.rows[i - 1](0)) * (x * x + xp * xp);
      }
    }
    m.rms = std::sqrt(integral / T);
    out.push_back(m);
  }
  return out;
}

}  // namespace flextrack
