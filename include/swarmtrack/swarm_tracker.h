// The tracking swarm of thesis chapter 4: predator particles hunting prey pixels by scent.
#pragma once

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "swarmtrack/aperture.h"
#include "swarmtrack/colour_distances.h"
#include "swarmtrack/feature_maps.h"
#include "swarmtrack/kept_buffer.h"
#include "swarmtrack/noise_wave.h"
#include "swarmtrack/pheromone_map.h"
#include "swarmtrack/steering.h"
#include "swarmtrack/tracker.h"

namespace swarmtrack {

// Which features make a particle's scent (4.6, 6.1.2).
enum ScentFlags : unsigned {
  kScentColour = 1u << 0,
  kScentLbp = 1u << 1,
  kScentGradient = 1u << 2,
  kScentLaplacian = 1u << 3,
};

// Which intensities modulate the attraction (4.6, 6.1.1).
enum IntensityFlags : unsigned {
  kIntensityGradient = 1u << 0,
  kIntensityInvertedGradient = 1u << 1,
  kIntensityMotion = 1u << 2,
  kIntensitySalient = 1u << 3,
  kIntensityPheromone = 1u << 4,
};

enum class IntensityCombination { Product, Average };  // equations 4.11, 4.12
enum class Weighting { Static, NoiseWave };            // 4.5.1, 4.5.2

struct SwarmParams {
  // Fewer particles seeing further than the thesis' 150 with n = 11 (6.1.1): measured in
  // docs/design/swarm.md#prey-that-survive.
  int particles = 15;
  // n, hunt window side (4.5); 0: from the first box, windowFor() (the thesis used 11).
  int window = 0;
  double delta = 5.0;                   // scent bandwidth on the RGB scale (4.6)
  unsigned scent = kScentColour;
  int scent_list_size = 1;              // ||sl_p|| (4.5)
  unsigned intensity = 0;
  IntensityCombination combination = IntensityCombination::Product;
  double salient_radius = 3.0;          // lambda (4.6)
  double momentum = 0.1;                // w0
  double hunt = 1.0;                    // w1
  double cohesion = 0.3;                // w2
  double alignment = 0.5;               // w3
  double separation = 0.01;             // w4
  Weighting weighting = Weighting::NoiseWave;        // best in 6.1.2 and here (see README)
  double wave_min_step = 0.02;          // noise wave section lengths: 5..50 frames
  double wave_max_step = 0.2;
  Preprocess preprocess = Preprocess::None;      // 4.7.1
  bool weighted_windows = false;                 // 4.7.2
  bool tiredness = false;                        // 4.7.2
  double exploration = 0.0;                      // 4.7.3, random steps in units of n/2
  int pyramid_levels = 0;                        // 4.7.3, wider strides for low comfort
  // Strides up to 2^4 = 16: a 61-pixel window then spans 976 pixels, the width of a frame.
  static constexpr int kMostPyramidLevels = 4;
  double evaporation = 0.1;                      // 4.7.4, fraction lost per frame
  // 7.3, features chosen against the context: a particle whose prey colour is not at least
  // this object-like (P(object | colour) against the ring around the first box, interpolated
  // between colour bins: ColourContrast::smoothObjectness) hunts the most object-like colour
  // of its window instead. 0 keeps the prey under every particle.
  double min_objectness = 0.8;
  // Whether that objectness is interpolated between the bins (continuous in the colour) or
  // read from its bin. The ragdoll's partner swarm keeps the bins: there the interpolation
  // gained nothing (docs/design/swarm-format.md#objectness).
  bool interpolated_objectness = true;
  // The box held on the place and size near it where the target's first look answers best
  // (issue 20; swarmtrack/look_hold.h): the centroid wanders over the object otherwise, and
  // the swarm has no sense of the object's size.
  bool hold_look = true;
  unsigned seed = 0;
};

// The hunt window side for `box` when `window` is 0: three quarters of the box's mean side,
// odd, between the thesis' 11 and 61 (the cost of rule 1 grows with its square).
int windowFor(const cv::Size2d& box);

// Changes to these need a new init(): the particles and their scents are built from them.
bool needsReinit(const SwarmParams& a, const SwarmParams& b);

// exp(-d / delta) for the whole scent distances of colour-only scents (0..765 in RGB units),
// from a table: equation 4.10 exactly, without an exp() per prey.
class AttractionTable {
 public:
  static constexpr int kMaxDistance = 3 * 255;
  void setBandwidth(double delta);
  double whole(int d) const { return table_[size_t(d)]; }

 private:
  double delta_ = 0.0;
  std::vector<double> table_;
};

class SwarmTracker : public Tracker {
 public:
  explicit SwarmTracker(const SwarmParams& params = {});

  // Takes new settings; structural ones (see needsReinit) apply at the next init().
  void setParams(const SwarmParams& params);
  const SwarmParams& params() const { return params_; }

  void init(const cv::Mat& frame, const cv::Rect2d& box) override;
  Estimate update(const cv::Mat& frame) override;
  cv::Rect readRegion(const cv::Size& frame_size) const override;
  void particles(std::vector<ParticleSample>& out) const override;
  // Moves every particle by `d` (a partner tracker knows better where the target is).
  void shift(const Vec2& d);
  void relocate(const cv::Rect2d& box) override;
  // The box has the size it started with until LookHold sizes it on the first look.
  void resize(const cv::Size2d& size) override { box_size_ = size; }

  struct Scent {
    cv::Vec3b colour;
    float gradient = 0.f;
    uint8_t zero_crossing = 0;
    uint8_t lbp = 0;
  };
  struct Particle {
    Vec2 x = Vec2::Zero();
    Vec2 v = Vec2::Zero();
    double comfort = 0.0;
    double tiredness = 0.0;
    std::vector<Scent> scents;
    std::vector<NoiseWave> waves;  // one per rule (hunt, cohesion, alignment, separation)
  };
  const std::vector<Particle>& swarm() const { return swarm_; }
  int window() const { return window_; }  // n, the hunt window's side

  // Attraction alpha_qp (4.10) of the prey at (x, y) for particle p; maps must cover (x, y).
  double attraction(const Particle& p, int x, int y) const;
  // The same for colour scents alone, of a prey of colour c (inline: rule 1 calls it per prey).
  // The most attractive scent is the nearest one, since exp(-d / delta) falls as d grows.
  double colourAttraction(const Particle& p, const cv::Vec3b& c) const {
    int d = AttractionTable::kMaxDistance;
    for (const Scent& s : p.scents) d = std::min(d, colourDistance(c, s.colour));
    return attraction_.whole(d);
  }
  // Product (4.11) or mean (4.12) of the active intensities at (x, y).
  double intensity(int x, int y) const;
  // Rule 1 for particle p at the given stride.
  HuntResult huntAt(const Particle& p, int stride) const;

 private:
  FeatureSet requiredFeatures() const;
  int margin() const;
  int levels() const {  // the pyramid levels in use
    return std::clamp(params_.pyramid_levels, 0, SwarmParams::kMostPyramidLevels);
  }
  void setWindow(int n);  // the window in use, and its weights
  cv::Rect swarmBounds() const;
  Scent scentAt(int x, int y) const;
  double leadership(const Particle& p) const;
  double interest(const Particle& p, int qx, int qy, int stride) const;
  // The steps of update(), in order.
  void computeMaps(const cv::Mat& frame);
  void huntAll();
  SwarmSums flockSums();
  Vec2 steer(Particle& p, size_t i, const SwarmSums& sums);
  double move(Particle& p, Vec2 v);
  void tire(Particle& p, double speed) const;
  void deposit(const Particle& p);
  Estimate estimate();

  SwarmParams params_;
  AttractionTable attraction_;
  std::mt19937 rng_;
  std::vector<Particle> swarm_;
  FeatureMaps maps_;
  PheromoneMap pheromones_;
  SeparationSweep sweep_;
  std::vector<Vec2> separations_;  // rule 4 of every particle this frame
  std::vector<Vec2> positions_, velocities_, hunt_vectors_;
  std::vector<double> weights_;
  int window_ = 11;  // the side in use: params_.window, or windowFor() the first box
  std::vector<float> window_weights_;
  // Rule 1's scratch: the colour distances of one window row (the widest window is 101), so
  // one tracker's huntAt() must not run on two threads at once (huntAll() runs it in turn).
  mutable std::array<uint16_t, 128> row_distances_;
  cv::Size frame_size_;
  cv::Size2d box_size_;
  Vec2 centre_ = Vec2::Zero();  // the last estimate's
  Aperture aperture_;  // the first box's: a texture of one direction, crossed only
  ConfidenceScale confidence_;
  // init()'s objectness of each pixel of the box, worked out once where a particle first asks
  // (NaN until then): the windows of neighbouring particles overlap, and a detector's restarts
  // run init() on every round.
  KeptBuffer objectness_;
  bool initialised_ = false;
};

}  // namespace swarmtrack
