#include "swarmtrack/swarm_tracker.h"

#include "swarmtrack/colour_contrast.h"
#include "swarmtrack/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmtrack {

namespace {
constexpr int kRules = 4;              // hunt, cohesion, alignment, separation
constexpr double kTiringJump = 0.5;    // a jump longer than n * this tires the particle
constexpr double kTiring = 0.25, kRecovery = 0.1;
constexpr double kWindowPerSide = 0.75;  // window side over the box's mean side
constexpr int kMinWindow = 11, kMaxWindow = 61;
}  // namespace

int windowFor(const cv::Size2d& box) {
  const int n = int(std::lround(kWindowPerSide * std::sqrt(std::max(0.0, box.area()))));
  return std::clamp(n, kMinWindow, kMaxWindow) | 1;
}

void AttractionTable::setBandwidth(double delta) {
  if (delta == delta_) return;
  delta_ = delta;
  // Even the faintest attraction counts: rule 1 normalises by the sum of interests, so a
  // particle far from any good prey still heads for the least bad ones.
  table_.resize(kMaxDistance + 1);
  for (size_t i = 0; i < table_.size(); ++i) table_[i] = std::exp(-double(i) / delta);
}

bool needsReinit(const SwarmParams& a, const SwarmParams& b) {
  return a.particles != b.particles || a.scent != b.scent ||
         a.scent_list_size != b.scent_list_size || a.weighting != b.weighting ||
         a.seed != b.seed || a.min_objectness != b.min_objectness || a.window != b.window ||
         a.interpolated_objectness != b.interpolated_objectness ||
         a.wave_min_step != b.wave_min_step ||
         a.wave_max_step != b.wave_max_step || (a.intensity != b.intensity);
}

SwarmTracker::SwarmTracker(const SwarmParams& params) : params_(params), rng_(params.seed) {}

void SwarmTracker::setParams(const SwarmParams& params) {
  params_ = params;
  if (params_.window > 0) params_.window = std::max(3, params_.window | 1);
  attraction_.setBandwidth(params_.delta);
  pheromones_.setEvaporation(params_.evaporation);
  setWindow(params_.window > 0 ? params_.window
                               : box_size_.area() > 0 ? windowFor(box_size_) : kMinWindow);
}

void SwarmTracker::setWindow(int n) {
  window_ = n;
  const int half = n / 2;
  window_weights_.assign(size_t(n) * n, 1.0f);
  const double sigma = n / 4.0;
  for (int j = -half; j <= half; ++j)
    for (int i = -half; i <= half; ++i)
      window_weights_[size_t(j + half) * n + (i + half)] =
          float(std::exp(-(i * i + j * j) / (2 * sigma * sigma)));
}

FeatureSet SwarmTracker::requiredFeatures() const {
  FeatureSet set;
  const unsigned s = params_.scent, i = params_.intensity;
  set.gradient = (s & kScentGradient) || (i & (kIntensityGradient | kIntensityInvertedGradient));
  set.laplacian = s & kScentLaplacian;
  set.lbp = s & kScentLbp;
  set.motion = i & kIntensityMotion;
  set.salient = i & kIntensitySalient;
  return set;
}

int SwarmTracker::margin() const {
  return (window_ / 2) * (1 << levels()) + 2;
}

cv::Rect SwarmTracker::swarmBounds() const {
  if (swarm_.empty()) return {};
  Vec2 lo = swarm_[0].x, hi = swarm_[0].x;
  for (const Particle& p : swarm_) {
    lo = lo.cwiseMin(p.x);
    hi = hi.cwiseMax(p.x);
  }
  return cv::Rect(cv::Point(int(std::floor(lo.x())), int(std::floor(lo.y()))),
                  cv::Point(int(std::ceil(hi.x())) + 1, int(std::ceil(hi.y())) + 1));
}

cv::Rect SwarmTracker::readRegion(const cv::Size& frame_size) const {
  const cv::Rect frame(0, 0, frame_size.width, frame_size.height);
  if (!initialised_) return frame;
  const int m = margin();
  // The box too: the first look is checked there, and the centre held by it (look_hold.h).
  const cv::Rect b = swarmBounds() | cv::Rect(cv::Rect2d(centre_.x() - box_size_.width / 2,
                                                         centre_.y() - box_size_.height / 2,
                                                         box_size_.width, box_size_.height));
  return cv::Rect(b.x - m, b.y - m, b.width + 2 * m, b.height + 2 * m) & frame;
}

SwarmTracker::Scent SwarmTracker::scentAt(int x, int y) const {
  Scent s;
  s.colour = maps_.colour(x, y);
  if (params_.scent & kScentGradient) s.gradient = maps_.gradient(x, y);
  if (params_.scent & kScentLaplacian) s.zero_crossing = maps_.zeroCrossing(x, y);
  if (params_.scent & kScentLbp) s.lbp = maps_.lbp(x, y);
  return s;
}

double SwarmTracker::attraction(const Particle& p, int x, int y) const {
  const unsigned flags = params_.scent;
  const cv::Vec3b& c = maps_.colour(x, y);
  if (flags == kScentColour) return colourAttraction(p, c);
  // The other features of this prey, read once for the whole scent list.
  const float g = (flags & kScentGradient) ? maps_.gradient(x, y) : 0.f;
  const int z = (flags & kScentLaplacian) ? maps_.zeroCrossing(x, y) : 0;
  const unsigned l = (flags & kScentLbp) ? maps_.lbp(x, y) : 0u;
  double nearest = HUGE_VAL;
  for (const Scent& s : p.scents) {
    // L1 distance in RGB units: every feature is scaled to 0..255 before summing.
    double d = (flags & kScentColour) ? colourDistance(c, s.colour) : 0.0;
    if (flags & kScentGradient) d += 255.0 * std::abs(g - s.gradient);
    if (flags & kScentLaplacian) d += 255.0 * std::abs(z - s.zero_crossing);
    if (flags & kScentLbp) d += 255.0 / 8.0 * __builtin_popcount(l ^ s.lbp);
    nearest = std::min(nearest, d);
  }
  return std::exp(-nearest / params_.delta);
}

double SwarmTracker::intensity(int x, int y) const {
  const unsigned f = params_.intensity;
  if (!f) return 1.0;
  double product = 1.0, sum = 0.0;
  int m = 0;
  auto add = [&](double g) {
    product *= g;
    sum += g;
    ++m;
  };
  if (f & kIntensityGradient) add(maps_.gradient(x, y));
  if (f & kIntensityInvertedGradient) add(1.0 - maps_.gradient(x, y));
  if (f & kIntensityMotion) add(1.0 + maps_.motion(x, y));
  if (f & kIntensitySalient) add(maps_.salient(x, y) ? 1.0 : 0.5);
  if (f & kIntensityPheromone) add(1.0 + pheromones_.at(x, y));
  // 4.12 prints sum / (m + 1); a constant factor changes neither the hunt vector nor the
  // relative comfort, so the plain mean keeps beta on the same scale as the product.
  return params_.combination == IntensityCombination::Product ? product : sum / m;
}

double SwarmTracker::interest(const Particle& p, int qx, int qy, int stride) const {
  double beta = attraction(p, qx, qy) * intensity(qx, qy);
  if (params_.weighted_windows) {
    const int n = window_, half = n / 2;
    const int i = (qx - int(std::lround(p.x.x()))) / stride + half;
    const int j = (qy - int(std::lround(p.x.y()))) / stride + half;
    beta *= window_weights_[size_t(j) * n + i];
  }
  return beta;
}

HuntResult SwarmTracker::huntAt(const Particle& p, int stride) const {
  const cv::Rect& readable = maps_.region();
  if (params_.scent == kScentColour && !params_.intensity && !params_.weighted_windows) {
    // The default, one colour scent at stride 1: each window row's distances at once.
    if (p.scents.size() == 1 && stride == 1 && window_ <= int(row_distances_.size()))
      return hunt(p.x, window_, stride, readable,
                  [&, own = p.scents[0].colour](int qy, int first, int count) {
                    colourDistances(maps_.colourRow(qy) + (first - readable.x), count, own,
                                    row_distances_.data());
                    return [this, first](int qx) {
                      return attraction_.whole(row_distances_[qx - first]);
                    };
                  });
    return hunt(p.x, window_, stride, readable, [&](int qy, int, int) {  // colour alone
      const cv::Vec3b* row = maps_.colourRow(qy);  // [0] is column readable.x
      return [this, &p, row, x0 = readable.x](int qx) { return colourAttraction(p, row[qx - x0]); };
    });
  }
  const auto interest = [&](int qx, int qy) { return this->interest(p, qx, qy, stride); };
  return hunt(p.x, window_, stride, readable, perPixel(interest));
}

double SwarmTracker::leadership(const Particle& p) const {
  return params_.tiredness ? p.comfort * (1.0 - p.tiredness) : p.comfort;
}

void SwarmTracker::computeMaps(const cv::Mat& frame) {
  maps_.compute(frame, readRegion(frame.size()), requiredFeatures(), params_.preprocess,
                window_, params_.salient_radius);
}

void SwarmTracker::init(const cv::Mat& frame, const cv::Rect2d& box_in) {
  CV_Assert(frame.type() == CV_8UC3);
  rng_.seed(params_.seed);
  frame_size_ = frame.size();
  const cv::Rect2d box = box_in & cv::Rect2d(0, 0, frame.cols, frame.rows);
  CV_Assert(box.width > 0 && box.height > 0);
  box_size_ = box.size();
  centre_ = Vec2(box.x + box.width / 2, box.y + box.height / 2);
  aperture_.learn(frame, box);
  setParams(params_);  // an automatic window follows this box

  // Lay the swarm out as a regular grid over the box, about `particles` of them.
  const int wanted = std::max(1, params_.particles);
  const int cols = std::max(1, int(std::lround(std::sqrt(wanted * box.width / box.height))));
  const int rows = std::max(1, int(std::lround(double(wanted) / cols)));
  swarm_.assign(size_t(cols) * rows, Particle{});
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      Particle& p = swarm_[size_t(r) * cols + c];
      p.x = Vec2(box.x + (c + 0.5) * box.width / cols, box.y + (r + 0.5) * box.height / rows);
    }

  initialised_ = true;
  maps_.resetMotion();
  if (params_.intensity & kIntensityPheromone) pheromones_.reset(frame.size(), params_.evaporation);
  computeMaps(frame);

  // Scents: the prey under the particle, plus (for longer lists) preys of its window that
  // lie on the target.
  const int half = window_ / 2;
  std::uniform_int_distribution<int> offset(-half, half);
  const cv::Rect inside = cv::Rect(box) & maps_.region();
  // (A box under a pixel wide can round to an empty `inside`: nothing to weigh there.)
  const double least = inside.empty() ? 0.0 : params_.min_objectness;
  ColourContrast contrast;
  cv::Mat known;  // the objectness of the pixels of `inside` asked so far
  if (least > 0) {
    contrast.build(frame, cv::Rect(box));
    known = objectness_.view(inside.size(), CV_64F, inside.size());  // no more than the box
    known.setTo(std::numeric_limits<double>::quiet_NaN());
  }
  const auto objectness = [&](int x, int y) {
    double& o = known.at<double>(y - inside.y, x - inside.x);
    if (std::isnan(o)) {
      const cv::Vec3b& c = maps_.colour(x, y);
      o = params_.interpolated_objectness ? contrast.smoothObjectness(c) : contrast.objectness(c);
    }
    return o;
  };
  for (Particle& p : swarm_) {
    int px = std::clamp(int(p.x.x()), inside.x, inside.x + inside.width - 1);
    int py = std::clamp(int(p.x.y()), inside.y, inside.y + inside.height - 1);
    const double own = least > 0 ? objectness(px, py) : 1.0;
    if (own < least) {
      // A colour its surroundings have as well: the most telling prey of its window instead.
      const cv::Rect w = cv::Rect(px - half, py - half, 2 * half + 1, 2 * half + 1) & inside;
      double best = own;
      for (int y = w.y; y < w.y + w.height; ++y)
        for (int x = w.x; x < w.x + w.width; ++x) {
          const double o = objectness(x, y);
          if (o > best) best = o, px = x, py = y;
        }
      p.x = Vec2(px, py);
    }
    p.scents.assign(1, scentAt(px, py));
    p.comfort = 1.0;  // it sits on its prey
    for (int k = 1; k < params_.scent_list_size; ++k) {
      const int qx = std::clamp(px + offset(rng_), inside.x, inside.x + inside.width - 1);
      const int qy = std::clamp(py + offset(rng_), inside.y, inside.y + inside.height - 1);
      p.scents.push_back(scentAt(qx, qy));
    }
    p.waves.clear();
    if (params_.weighting == Weighting::NoiseWave)
      for (int k = 0; k < kRules; ++k)
        p.waves.emplace_back(rng_, params_.wave_min_step, params_.wave_max_step);
  }

  // Confidence is the mean comfort against the level of the first tracked frames: the init
  // frame, with every particle exactly on its prey, does not show the video's noise.
  confidence_.reset();
}

// One frame of chapter 4, as box2d-lite's World::Step: every step below is a named method.
Estimate SwarmTracker::update(const cv::Mat& frame) {
  CV_Assert(initialised_ && frame.size() == frame_size_ && frame.type() == CV_8UC3);
  computeMaps(frame);                 // 4.3: scents and intensities around the swarm
  const bool pheromones = params_.intensity & kIntensityPheromone;
  if (pheromones) pheromones_.tick();  // 4.6: evaporation
  huntAll();                          // rule 1 (4.3, 4.4): hunt vectors and this frame's comfort
  const SwarmSums sums = flockSums();  // rules 2-4: the comfort-weighted sums, the separations
  for (size_t i = 0; i < swarm_.size(); ++i) {
    Particle& p = swarm_[i];
    const double speed = move(p, steer(p, i, sums));  // eq. 4.8, then the step
    if (params_.tiredness) tire(p, speed);
    if (pheromones) deposit(p);
  }
  return estimate();                  // 4.1, 4.2
}

// Rule 1 first for every particle: it also gives this frame's comfort, which weighs the
// flocking rules of everyone else. Lower comfort searches a coarser, wider window (4.7.3).
void SwarmTracker::huntAll() {
  const int levels = this->levels();
  hunt_vectors_.resize(swarm_.size());
  for (size_t i = 0; i < swarm_.size(); ++i) {
    Particle& p = swarm_[i];
    const int level = std::min(levels, int((1.0 - std::min(1.0, p.comfort)) * (levels + 1)));
    const HuntResult h = huntAt(p, 1 << level);
    hunt_vectors_[i] = h.vector;
    p.comfort = h.comfort;
  }
}

// The sums every particle's cohesion and alignment derive from, and every separation vector
// (one sweep for the whole swarm).
SwarmSums SwarmTracker::flockSums() {
  SwarmSums sums;
  positions_.resize(swarm_.size());
  for (size_t i = 0; i < swarm_.size(); ++i) {
    const Particle& p = swarm_[i];
    const double c = leadership(p);
    sums.weighted_position += c * p.x;
    sums.weighted_velocity += c * p.v;
    sums.weight += c;
    positions_[i] = p.x;
  }
  sweep_.compute(positions_, window_, separations_);
  return sums;
}

// Equation 4.8: momentum plus the weighted rules (static weights, or noise waves with the set
// weights as means), and a random step for particles without comfort (exploration).
Vec2 SwarmTracker::steer(Particle& p, size_t i, const SwarmSums& sums) {
  double w[kRules] = {params_.hunt, params_.cohesion, params_.alignment, params_.separation};
  if (params_.weighting == Weighting::NoiseWave)
    for (int k = 0; k < kRules; ++k) w[k] *= 2.0 * p.waves[k].next(rng_);  // mean w_k
  const double c = leadership(p);
  Vec2 v = params_.momentum * p.v + w[0] * hunt_vectors_[i] + w[1] * cohesion(p.x, p.v, c, sums) +
           w[2] * alignment(p.x, p.v, c, sums) + w[3] * separations_[i];
  if (params_.exploration > 0.0) {
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
    const double a = angle(rng_);
    v += params_.exploration * (1.0 - std::min(1.0, p.comfort)) * (window_ * 0.5) *
         Vec2(std::cos(a), std::sin(a));
  }
  return v;
}

// The step: no further than the particle can see (its widest window), kept on the frame.
// Returns the speed asked for.
double SwarmTracker::move(Particle& p, Vec2 v) {
  const double max_speed = double(window_) * (1 << levels());
  const double speed = v.norm();
  if (speed > max_speed) v *= max_speed / speed;
  p.v = v = aperture_.constrain(v);
  p.x += v;
  clampToFrame(p.x, frame_size_.width, frame_size_.height);
  return speed;
}

// Long jumps tire a particle; it leads less until it recovers.
void SwarmTracker::tire(Particle& p, double speed) const {
  p.tiredness = speed > window_ * kTiringJump ? std::min(1.0, p.tiredness + kTiring)
                                              : std::max(0.0, p.tiredness - kRecovery);
}

// A comfortable particle marks where it is (4.6).
void SwarmTracker::deposit(const Particle& p) {
  pheromones_.deposit(int(std::lround(p.x.x())), int(std::lround(p.x.y())),
                      std::min(1.0, p.comfort));
}

Estimate SwarmTracker::estimate() {
  Estimate e;
  positions_.resize(swarm_.size());
  velocities_.resize(swarm_.size());
  weights_.resize(swarm_.size());
  double comfort = 0.0;
  for (size_t i = 0; i < swarm_.size(); ++i) {
    positions_[i] = swarm_[i].x;
    velocities_[i] = swarm_[i].v;
    weights_[i] = leadership(swarm_[i]);
    comfort += swarm_[i].comfort;
  }
  const SwarmCentre c = weightedCentre(positions_, velocities_, weights_);
  // (Along stripes the particles do not move, but their comforts, which weigh the centroid,
  // do.)
  const Vec2 centre = aperture_.constrain(centre_, c.position, frame_size_);
  centre_ = centre;
  e.centre = {centre.x(), centre.y()};
  e.velocity = {c.velocity.x(), c.velocity.y()};
  e.dispersion = c.dispersion;
  e.confidence = confidence_(comfort / swarm_.size());
  // The swarm wanders over the object instead of outlining it, so the box keeps its size and
  // follows the centroid; the first look sizes it (resize, LookHold).
  const cv::Rect2d frame(0, 0, frame_size_.width, frame_size_.height);
  e.box = cv::Rect2d(centre.x() - box_size_.width / 2, centre.y() - box_size_.height / 2,
                     box_size_.width, box_size_.height) & frame;
  return e;
}

void SwarmTracker::shift(const Vec2& d) {
  for (Particle& p : swarm_) {
    p.x += d;
    clampToFrame(p.x, frame_size_.width, frame_size_.height);
  }
}

void SwarmTracker::relocate(const cv::Rect2d& box) {
  const cv::Point2d to = centreOf(box);
  shift(Vec2(to.x - centre_.x(), to.y - centre_.y()));
  centre_ = Vec2(to.x, to.y);
  for (Particle& p : swarm_) p.v = Vec2::Zero();  // a jump, not a speed
}

void SwarmTracker::particles(std::vector<ParticleSample>& out) const {
  out.resize(swarm_.size());
  for (size_t i = 0; i < swarm_.size(); ++i)
    out[i] = {float(swarm_[i].x.x()), float(swarm_[i].x.y()),
              float(std::clamp(swarm_[i].comfort, 0.0, 1.0))};
}

}  // namespace swarmtrack
