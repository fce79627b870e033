// A particle's short-term visual memory (thesis 5.4.2-5.4.3): a bank of views with utility-based
// eviction, a canonic view, and the context-based rule that decides when to add a view.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace swarmtrack {

enum class UpdatePolicy { None, Full, Canonic };

struct View {
  cv::Mat pixels;      // template, normalised size, 8-bit BGR
  int tp = 0;          // persistence: frames it was the best view
  int to = 0;          // obsolescence: the last frame it was the best view
  bool canonic = false;
};

// Equation 5.4.
inline double utility(const View& v, int now) { return v.tp / (1.0 + now - v.to); }

class ViewBank {
 public:
  ViewBank(int capacity = 3, UpdatePolicy policy = UpdatePolicy::Canonic)
      : capacity_(std::max(1, capacity)), policy_(policy) {}
  // The first view (from the first frame): canonic under the canonic policy.
  void start(const cv::Mat& pixels, int now);
  // Adds a view; when full it takes the slot of the least useful one (never the canonic view).
  void add(const cv::Mat& pixels, int now);
  // The view was the best match on frame `now`.
  void use(size_t i, int now);
  const std::vector<View>& views() const { return views_; }
  UpdatePolicy policy() const { return policy_; }

 private:
  int capacity_;
  UpdatePolicy policy_;
  std::vector<View> views_;
  std::vector<cv::Mat> spare_;  // buffers for the views still to come
};

// Context-based updating (Guerra et al. 2005): update when the best match got worse than the
// threshold or a look-alike came closer than it; the threshold follows the context.
class ContextRule {
 public:
  void reset(double m1, double m2) { tau_ = (m2 - m1) * 0.5; }
  bool shouldUpdate(double m1, double m2) const { return m1 > tau_ || m2 < tau_; }
  double tau() const { return tau_; }

 private:
  double tau_ = 0.0;
};

}  // namespace swarmtrack
