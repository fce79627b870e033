// The sentient ragdoll of thesis chapter 5: template-matching particles held together by
// distance constraints.
#pragma once

#include <memory>
#include <vector>

#include "swarmtrack/aperture.h"
#include "swarmtrack/colour_contrast.h"
#include "swarmtrack/correlation_visual.h"
#include "swarmtrack/distractors.h"
#include "swarmtrack/layout.h"
#include "swarmtrack/patch_matcher.h"
#include "swarmtrack/ragdoll.h"
#include "swarmtrack/swarm_tracker.h"
#include "swarmtrack/tracker.h"
#include "swarmtrack/view_bank.h"

namespace swarmtrack {

// How a particle's mass follows its tracking quality (5.4.5).
enum class MassPolicy { Matching, Utility, MatchingUtility, WorstView, LinkStress, Uniform };

// How the root sees (5.4.2): the thesis' SSD templates, or a correlation filter that learns
// what sets the object apart from its context (7.3 item 2) and follows its scale.
enum class VisualProcess { Ssd, Correlation };

struct RagdollParams {
  Layout layout = Layout::Salient;  // best and cheapest layout over the development sequences
  UpdatePolicy update = UpdatePolicy::Canonic;
  MassPolicy mass = MassPolicy::WorstView;  // 6.2
  int iterations = 5;                       // 6.2
  int bank_capacity = 3;                    // 6.2
  int template_size = 11;                   // 6.2
  int search_factor = 3;                    // search window side / template side
  bool adapt_scale = true;                  // 5.5: rest lengths follow uniform link strain
  // Jakobsen's drag: the share of its velocity a particle loses each frame (x' = x + (1 -
  // drag)(x - x*)). 0 is the thesis' plain Verlet step (5.1). 0.4 keeps a wrong jump of the
  // root from being carried on as speed and gains one-pass in colour, but loses on fast
  // objects, over 10 starts and on gray validation frames (docs/design/ragdoll.md#drag): not
  // the default.
  double drag = 0.0;
  // Below this confidence the ragdoll waits where it is: no inertia, no move, no scale
  // change, no new views, so it does not wander off over the background. (A motion decision
  // on the views' likeness alone, apart from the `lost` the element reports, which reads the
  // reported confidence: the views' likeness with the root's peak, no more than its parts
  // agree.)
  double wait_below = 0.25;
  // A root whose canonic view answers below this (against its first frames' level) stays
  // where it was, leads nobody and learns nothing.
  double root_trust = 0.25;
  // A compound ragdoll (7.3): particle 0 sees the whole object, is linked to every other
  // particle, searches first, and its motion carries the others before they search. It
  // weighs 4 times all the others together and its place is the ragdoll's centre; the others
  // give the scale and the shape.
  bool root = true;
  // The root's visual process; the other particles keep their SSD templates.
  VisualProcess visual = VisualProcess::Correlation;
  // A compound tracker (7.3): a tracking swarm (chapter 4) runs beside the ragdoll; when one
  // is clearly more confident than the other, it moves the other onto its target.
  bool partner_swarm = true;
  // ... but only when the two are more than this many of the ragdoll's box diagonals apart.
  // Nearer, both are on the same object, and there the templates place it better than the
  // swarm's centroid does. 0: whenever one is clearly surer (measured in
  // docs/design/ragdoll.md#partner-reach).
  double partner_reach = 0.5;
  // Look-alikes the root remembers and searches against (7.3, features chosen against the
  // context): 0 searches by likeness to its views alone, as in chapter 5.
  int distractors = 4;
  // How much the root's choice of place weighs the object-likeness of the colours there
  // beside its own answer: Staple's merge (Bertinetto et al. 2016). A correlation root weighs
  // its filter's answer against its window's colour histograms, learnt as it goes
  // (ColourResponse); an SSD root its templates against the ring around the first box, as the
  // swarm's prey. 0: the filter or the templates alone.
  double colour_weight = 0.3;
  LayoutParams layout_params;
};

bool needsReinit(const RagdollParams& a, const RagdollParams& b);

// Which of a ragdoll and its partner swarm puts the other onto its own target this frame:
// the one more confident by a clear margin (0.3), and only when the two are more than
// `reach` of the ragdoll's box diagonals apart. The box is the one reported, clipped to the
// frame, so near an edge the reach shrinks with what is seen of the object.
enum class PartnerMove { None, SwarmMovesRagdoll, RagdollMovesSwarm };
PartnerMove partnerMove(const Estimate& ragdoll, const Estimate& swarm, double reach);

// The confidence a correlation root's peak-to-sidelobe ratio gives (0..1).
double peakConfidence(double sharpness);
// How far the ragdoll's parts agree, from the links' mean |strain| after relaxation (0..1):
// full up to 12%, then falling by e every 5% more. Parts that each found their own patch
// pull the body apart where they disagree; a body on its object keeps its shape.
double partsAgreement(double mean_strain);

class RagdollTracker : public Tracker {
 public:
  explicit RagdollTracker(const RagdollParams& params = {});
  void setParams(const RagdollParams& params);
  const RagdollParams& params() const { return params_; }

  void init(const cv::Mat& frame, const cv::Rect2d& box) override;
  Estimate update(const cv::Mat& frame) override;
  cv::Rect readRegion(const cv::Size& frame_size) const override;
  void relocate(const cv::Rect2d& box) override;
  void particles(std::vector<ParticleSample>& out) const override;
  void links(std::vector<LinkSample>& out) const override;

  const Body& body() const { return body_; }
  double scale() const { return scale_; }
  // Mean |strain| of the links: 0 when the ragdoll has its rest shape.
  double meanStrain() const;

  struct Visual {
    ViewBank bank;
    ContextRule rule;
    double side = 0.0;      // patch side at scale 1, frame pixels
    double quality = 1.0;   // matching quality of the best view, 0..1
    double worst = 1.0;     // matching quality of the worst view
    double first = 1.0;     // matching quality of the oldest view (the canonic one)
    double usefulness = 0;  // utility of the best view
    Distractors distractors;
    SearchWindow window;    // scratch, reused every frame
    cv::Mat surface, patch;
    cv::Mat best_surface;  // the best view's surface so far (matchViews)
    std::vector<cv::Mat> surfaces;  // one per view, for the relative search
    std::vector<cv::Mat> surface_pool;  // their memory, one per slot of the bank
    cv::Mat colour, colour_pixels, colour_sums;  // object-likeness per place, and its scratch
  };
  const std::vector<Visual>& visuals() const { return visuals_; }

 private:
  // What one update()'s steps hand each other, made afresh every frame.
  struct FrameContext {
    bool learning = true;          // views may be added this frame
    bool root_learns = false;      // the root learns at root_learns_at, while the others
    cv::Point2d root_learns_at;    // search (seeAll)
    double root_sharpness = -1.0;  // the root's peak-to-sidelobe ratio (-1: none)
    Estimate partner;              // the partner swarm's estimate (seeAll)
  };
  Match see(size_t i, const cv::Mat& frame, bool learn);
  void learn(size_t i, const cv::Mat& frame, const Match& best);
  Match matchViews(Visual& v, bool root, size_t* best_index, double* worst_m1);
  void lead(const cv::Mat& frame, FrameContext& f);
  void seeAll(const cv::Mat& frame, FrameContext& f);
  void couple(const cv::Mat& frame, const Estimate& partner, Estimate& e);
  bool rootAgrees(const cv::Mat& frame, cv::Point2d there);
  void stop();       // no particle keeps its velocity
  void jump(const Vec2& d);  // every particle moved by d, without velocity, inside the frame
  void holdStill();  // every particle back where it was before this frame
  bool rootByTemplates(const cv::Mat& frame, bool learn);
  bool rootByCorrelation(const cv::Mat& frame, FrameContext& f);
  // Whether the root's predicted `step` (frame pixels) is long enough that the object may
  // have turned back: more than kTurnStep of its window's cells (1 measured alike,
  // docs/design/ragdoll.md#turning-back).
  bool movesFast(const Vec2& step) const;
  static constexpr double kTurnStep = 2.0;
  void rescale(double factor);
  void weigh();
  void adaptScale();
  Estimate estimate();
  void keepInside();  // every particle inside the frame
  void crossOnly();   // every particle's step this frame across the first box's stripes only
  // The first box's proportions at the ragdoll's scale, centred there (inside the frame).
  cv::Rect2d boxAt(cv::Point2d centre) const;
  // Where the object is: the root, or without one the particles' mean (6.2).
  Vec2 centre() const;

  RagdollParams params_;
  Body body_;
  std::vector<Visual> visuals_;
  std::vector<double> stress_;  // per particle, mean |strain| after the visual projection
  std::vector<double> strains_, sorted_;  // scratch of adaptScale()
  cv::Size frame_size_;
  cv::Size2d box_size_;
  double scale_ = 1.0;
  int now_ = 0;
  bool initialised_ = false;
  bool rooted_ = false;  // particle 0 is a root (set at init)
  bool correlated_ = false;  // ... that sees by correlation filter (set at init)
  CorrelationVisual root_view_;
  double last_confidence_ = 1.0;     // the last estimate's: below wait_below the ragdoll waits
  ConfidenceScale root_confidence_;  // the root's first view against its first frames
  ConfidenceScale confidence_;
  std::unique_ptr<SwarmTracker> swarm_;
  ColourContrast colours_;  // the first box's colours against the ring around it
  Aperture aperture_;       // the first box's: a texture of one direction, crossed only
};

}  // namespace swarmtrack
