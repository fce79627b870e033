#include "swarmtrack/ragdoll_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>

#include "swarmtrack/geometry.h"

namespace swarmtrack {

namespace {
// The partner swarm (7.3): the thesis' swarm, 150 particles hunting 11-pixel windows, as
// measured for the partner, searching up to 4 times wider when uncomfortable (the new swarm's
// settings measured for the partner and not kept: docs/design/ragdoll.md#partner-swarm).
constexpr int kPartnerParticles = 150, kPartnerWindow = 11, kPartnerPyramidLevels = 2;
constexpr double kScaleAgreement = 0.8;  // share of links that must strain the same way
constexpr double kScaleDeadZone = 0.02;  // strain below this is noise
constexpr double kScaleRate = 0.5;       // fraction of the common strain adopted per frame
constexpr double kScaleStep = 0.1;       // at most 10% larger or smaller per frame
// The root's peak-to-sidelobe ratio at which its mass is half: a sharp peak (PSR 20 and more)
// weighs nearly whole, a flat one (below 5) little.
constexpr double kHalfMassSharpness = 10.0;
// With masses by link stress: 1 / (1 + kStressWeight x stress), halved at a stress (strain
// beyond the rest length) of 0.1.
constexpr double kStressWeight = 10.0;
constexpr double kRootWeight = 4.0;      // the root's mass over the sum of the others'
constexpr double kPartnerMargin = 0.3;   // confidence one tracker needs over the other to lead
// Mean link strain the parts of a ragdoll on its object stay within, and the strain beyond it
// that costs a factor e of agreement (docs/design/ragdoll.md#parts-agree).
constexpr double kAgreedStrain = 0.12;
constexpr double kStrainFall = 0.05;

cv::Point2d toCv(const Vec2& v) { return {v.x(), v.y()}; }
}  // namespace

// A correlation peak's sharpness as a confidence: none at a peak-to-sidelobe ratio of 8, full
// at 20 (Bolme et al. 2010 see 20 to 60 on a tracked object and about 7 once it is occluded or
// lost; 8 chosen on the tuning part, docs/design/ragdoll.md#peak-confidence).
double peakConfidence(double sharpness) {
  return std::clamp((sharpness - 8.0) / (20.0 - 8.0), 0.0, 1.0);
}

double partsAgreement(double mean_strain) {
  return mean_strain <= kAgreedStrain ? 1.0 : std::exp(-(mean_strain - kAgreedStrain) / kStrainFall);
}

PartnerMove partnerMove(const Estimate& ragdoll, const Estimate& swarm, double reach) {
  const double apart = cv::norm(swarm.centre - ragdoll.centre);
  if (apart <= reach * std::hypot(ragdoll.box.width, ragdoll.box.height))
    return PartnerMove::None;
  if (swarm.confidence > ragdoll.confidence + kPartnerMargin) return PartnerMove::SwarmMovesRagdoll;
  if (ragdoll.confidence > swarm.confidence + kPartnerMargin) return PartnerMove::RagdollMovesSwarm;
  return PartnerMove::None;
}

bool needsReinit(const RagdollParams& a, const RagdollParams& b) {
  return a.layout != b.layout || a.root != b.root || a.visual != b.visual ||
         a.partner_swarm != b.partner_swarm ||
         a.update != b.update || a.bank_capacity != b.bank_capacity ||
         a.distractors != b.distractors ||
         a.template_size != b.template_size || a.search_factor != b.search_factor ||
         a.layout_params.particle_fraction != b.layout_params.particle_fraction ||
         a.layout_params.min_variance != b.layout_params.min_variance ||
         a.layout_params.max_particles != b.layout_params.max_particles;
}

RagdollTracker::RagdollTracker(const RagdollParams& params) { setParams(params); }

void RagdollTracker::setParams(const RagdollParams& params) {
  params_ = params;
  params_.template_size = std::max(3, params_.template_size | 1);
  params_.search_factor = std::max(1, params_.search_factor);
  params_.iterations = std::max(0, params_.iterations);
  params_.distractors = std::max(0, params_.distractors);
  params_.colour_weight = std::clamp(params_.colour_weight, 0.0, 1.0);
  root_view_.setColourMerge(params_.colour_weight);  // a change while tracking takes effect
  params_.partner_reach = std::max(0.0, params_.partner_reach);
  params_.wait_below = std::clamp(params_.wait_below, 0.0, 1.0);
  params_.drag = std::clamp(params_.drag, 0.0, 1.0);
  params_.root_trust = std::clamp(params_.root_trust, 0.0, 1.0);
}

void RagdollTracker::init(const cv::Mat& frame, const cv::Rect2d& box_in) {
  CV_Assert(frame.type() == CV_8UC3);
  const cv::Rect2d box = box_in & cv::Rect2d(0, 0, frame.cols, frame.rows);
  CV_Assert(box.width > 0 && box.height > 0);
  frame_size_ = frame.size();
  box_size_ = box.size();
  scale_ = 1.0;
  now_ = 0;
  confidence_.reset();
  last_confidence_ = 1.0;
  root_confidence_.reset();

  LayoutResult layout = makeLayout(frame, box, params_.layout, params_.layout_params);
  colours_.build(frame, cv::Rect(box));
  aperture_.learn(frame, box);
  rooted_ = params_.root;
  correlated_ = rooted_ && params_.visual == VisualProcess::Correlation;
  if (correlated_) {
    CorrelationParams cp;
    cp.colour_merge = params_.colour_weight;
    root_view_ = CorrelationVisual(cp);
    root_view_.init(frame, box);
  }
  if (rooted_) {  // particle 0: the whole object, linked to every other one
    const cv::Point2f centre(float(box.x + box.width / 2), float(box.y + box.height / 2));
    const size_t parts = layout.points.size();
    layout.points.insert(layout.points.begin(),
                         LayoutPoint{centre, float(std::min(box.width, box.height))});
    for (auto& [a, b] : layout.links) ++a, ++b;
    for (size_t i = 1; i <= parts; ++i) layout.links.emplace_back(0, int(i));
  }
  body_ = Body();
  visuals_.assign(layout.points.size(), Visual{});
  for (size_t i = 0; i < layout.points.size(); ++i) {
    BodyParticle p;
    p.x = p.x_prev = Vec2(layout.points[i].at.x, layout.points[i].at.y);
    body_.particles.push_back(p);
    Visual& v = visuals_[i];
    v.bank = ViewBank(params_.bank_capacity, params_.update);
    v.side = layout.points[i].side;
    samplePatch(frame, layout.points[i].at, v.side, params_.template_size, v.patch);
    v.bank.start(v.patch, now_);
    // The first threshold comes from the view's own context on the first frame.
    v.window.extract(frame, layout.points[i].at, v.side, params_.template_size,
                     params_.search_factor);
    const Match m = matchTemplate(v.window, v.bank.views()[0].pixels, v.surface);
    v.rule.reset(m.m1, m.m2);
    // The relative search's surfaces, one per view to come, taken now: none while tracking.
    v.surface_pool.resize(size_t(params_.bank_capacity));
    for (auto& pool : v.surface_pool) pool.create(v.surface.size(), CV_32F);
    v.surfaces.reserve(v.surface_pool.size());
    // Only the root: on every particle (2 or 4 each) it cost twice as much and tracked worse.
    v.distractors = Distractors(rooted_ && i == 0 ? params_.distractors : 0);
    v.distractors.add(frame, m, v.side, params_.template_size, v.window.sampler);
  }
  for (const auto& [a, b] : layout.links)
    body_.links.push_back({a, b, (body_.particles[b].x - body_.particles[a].x).norm()});
  body_.index();
  stress_.assign(body_.particles.size(), 0.0);
  initialised_ = true;
  swarm_.reset();
  if (params_.partner_swarm) {
    // The partner is there for what templates lose (fast motion, deformation): when
    // uncomfortable it searches wider (4.7.3; the kPartner constants). The swarm element
    // itself keeps 0 levels.
    SwarmParams wide;
    wide.pyramid_levels = kPartnerPyramidLevels;
    wide.particles = kPartnerParticles;
    wide.window = kPartnerWindow;
    wide.interpolated_objectness = false;  // docs/design/swarm-format.md#objectness
    swarm_ = std::make_unique<SwarmTracker>(wide);
    swarm_->init(frame, box);
  }
}

cv::Rect RagdollTracker::readRegion(const cv::Size& frame_size) const {
  const cv::Rect frame(0, 0, frame_size.width, frame_size.height);
  if (!initialised_) return frame;
  cv::Rect region;
  // Under a root the others search where its motion takes them: up to its reach further.
  const double reach = rooted_ ? 0.5 * visuals_[0].side * scale_ * (params_.search_factor - 1) : 0;
  if (correlated_) {
    const BodyParticle& root = body_.particles[0];
    const Vec2 next = Body::predicted(root, params_.drag);
    region = root_view_.readRegion(toCv(next), scale_);
    if (movesFast(next - root.x))  // its last place, searched too (rootByCorrelation)
      region |= root_view_.readRegion(toCv(root.x), scale_);
  }
  for (size_t i = 0; i < body_.particles.size(); ++i) {
    const BodyParticle& p = body_.particles[i];
    const Vec2 next = Body::predicted(p, params_.drag);  // where the Verlet step will put it
    const double extra = rooted_ && i > 0 ? reach : 0.0;
    const int half =
        int(std::ceil(0.5 * visuals_[i].side * scale_ * params_.search_factor + extra)) + 2;
    const cv::Rect r(int(next.x()) - half, int(next.y()) - half, 2 * half, 2 * half);
    region = region.empty() ? r : (region | r);
  }
  if (swarm_) region |= swarm_->readRegion(frame_size);
  return region & frame;
}

// The particle's visual process: best view in the window around its predicted position,
// context-based bank update, and the quality measures the masses use.
Match RagdollTracker::see(size_t i, const cv::Mat& frame, bool learn) {
  Visual& v = visuals_[i];
  BodyParticle& p = body_.particles[i];
  const double side = v.side * scale_;
  v.window.extract(frame, toCv(p.x), side, params_.template_size, params_.search_factor);
  size_t best_index = 0;
  double worst_m1 = -1.0;
  const Match best = matchViews(v, rooted_ && i == 0, &best_index, &worst_m1);
  const auto& views = v.bank.views();
  v.bank.use(best_index, now_);
  v.quality = matchQuality(best.m1);
  v.worst = matchQuality(worst_m1);
  v.usefulness = utility(views[best_index], now_);
  if (learn) this->learn(i, frame, best);
  p.x = Vec2(best.at.x, best.at.y);  // the external constraint: projected onto its match
  return best;
}

// The best place in the particle's window for its views, and which view matched there. The
// root searches by relative distance (and colour) when it has distractors or a colour weight.
Match RagdollTracker::matchViews(Visual& v, bool root, size_t* best_index, double* worst_m1) {
  const auto& views = v.bank.views();
  const bool colour = params_.colour_weight > 0.0;
  if (!root || (v.distractors.empty() && !colour)) {  // each view's best; the best of those
    // Every view's minimum, but the context (the second minimum) and the sub-pixel place only
    // of the best view's surface, kept aside in `best_surface`.
    double best_m1 = 0.0;
    for (size_t k = 0; k < views.size(); ++k) {
      v.window.ssd(views[k].pixels, v.surface);
      double lo;
      cv::minMaxLoc(v.surface, &lo);
      const double m1 = std::max(0.0, lo);
      if (k == 0 || m1 < best_m1) {
        best_m1 = m1;
        *best_index = k;
        cv::swap(v.surface, v.best_surface);
      }
      if (k == 0) v.first = matchQuality(m1);
      *worst_m1 = std::max(*worst_m1, m1);
    }
    return matchOnSurface(v.window, v.best_surface, views[*best_index].pixels.size());
  }
  while (v.surfaces.size() < views.size()) v.surfaces.push_back(v.surface_pool[v.surfaces.size()]);
  for (size_t k = 0; k < views.size(); ++k) {
    v.window.ssd(views[k].pixels, v.surfaces[k]);
    if (k == 0) {  // the oldest view's best anywhere in the window, as without distractors
      double lo;
      cv::minMaxLoc(v.surfaces[0], &lo);
      v.first = matchQuality(std::max(0.0, lo));
    }
  }
  const cv::Size templ = views[0].pixels.size();
  if (colour)
    colours_.patchObjectness(v.window.pixels, templ, v.colour, v.colour_pixels, v.colour_sums);
  return v.distractors.search(v.window, v.surfaces, templ, best_index, worst_m1,
                              colour ? &v.colour : nullptr, params_.colour_weight);
}

// Context-based updating of particle i's bank from its best match this frame.
void RagdollTracker::learn(size_t i, const cv::Mat& frame, const Match& best) {
  Visual& v = visuals_[i];
  if (v.bank.policy() == UpdatePolicy::None || !v.rule.shouldUpdate(best.m1, best.m2)) return;
  // A look-alike came close (or the match got worse): remember what came second, too.
  v.distractors.add(frame, best, v.side * scale_, params_.template_size, v.window.sampler);
  samplePatch(frame, best.at, v.side * scale_, params_.template_size, v.patch, v.window.sampler);
  v.bank.add(v.patch, now_);
  v.rule.reset(best.m1, best.m2);
}

// The root sees first; the others then start from where its motion carries them.
void RagdollTracker::lead(const cv::Mat& frame, FrameContext& f) {
  const Vec2 predicted = body_.particles[0].x;
  const bool sure = correlated_ ? rootByCorrelation(frame, f) : rootByTemplates(frame, f.learning);
  // A root that sees nothing like the object (it has left, or is hidden): it stays where it
  // was and leaves the others to their own eyes.
  if (!sure) {
    body_.particles[0].x = predicted;
    return;
  }
  const Vec2 shift = body_.particles[0].x - predicted;
  for (size_t i = 1; i < body_.particles.size(); ++i) body_.particles[i].x += shift;
}

// The root's SSD templates: whether its first view still matches the object.
bool RagdollTracker::rootByTemplates(const cv::Mat& frame, bool learn) {
  const Match best = see(0, frame, false);
  if (root_confidence_(visuals_[0].first) < params_.root_trust) return false;
  if (learn) this->learn(0, frame, best);  // only views of what it believes is the object
  return true;
}

bool RagdollTracker::movesFast(const Vec2& step) const {
  return step.norm() > kTurnStep * root_view_.cellPixels(scale_);
}

// The root's correlation filter: its place, the object's scale, and whether the first frame's
// filter (the canonic view) still answers there.
bool RagdollTracker::rootByCorrelation(const cv::Mat& frame, FrameContext& f) {
  Visual& v = visuals_[0];
  BodyParticle& root = body_.particles[0];
  // Moving fast, it may have turned back: its last place is searched too (where the peak at
  // the prediction says the object is not there).
  const cv::Point2d last = toCv(root.x_prev);
  const bool fast = movesFast(root.x - root.x_prev);
  const CorrelationMatch m = root_view_.locate(frame, toCv(root.x), scale_, fast ? &last : nullptr);
  v.first = std::max(0.0, m.canonic);
  // Its mass from the peak's sharpness: 0.5 at kHalfMassSharpness.
  v.quality = v.worst =
      std::max(0.0, m.sharpness) / (std::max(0.0, m.sharpness) + kHalfMassSharpness);
  f.root_sharpness = std::max(0.0, m.sharpness);
  if (root_confidence_(v.first) < params_.root_trust) return false;
  root.x = Vec2(m.at.x, m.at.y);
  if (f.learning) {
    if (params_.adapt_scale) rescale(m.scale);
    f.root_learns = true;  // in seeAll(), beside the others' search
    f.root_learns_at = m.at;
  }
  return true;
}

// The whole ragdoll takes the root's scale: its links' rest lengths and its patches' sides.
void RagdollTracker::rescale(double factor) {
  factor = std::clamp(factor, kLeastScale / scale_, kMostScale / scale_);
  scale_ *= factor;
  for (auto& l : body_.links) l.rest *= factor;
}

void RagdollTracker::weigh() {
  for (size_t i = 0; i < body_.particles.size(); ++i) {
    double stress = 0.0;
    const auto& mine = body_.linksOf(i);
    for (int l : mine) stress += std::abs(body_.strain(size_t(l)));
    stress_[i] = mine.empty() ? 0.0 : stress / mine.size();
  }
  for (size_t i = 0; i < body_.particles.size(); ++i) {
    const Visual& v = visuals_[i];
    const double u = v.usefulness / (1.0 + v.usefulness);  // utility, squashed to 0..1
    double mass = 1.0;
    switch (params_.mass) {
      case MassPolicy::Matching: mass = v.quality; break;
      case MassPolicy::Utility: mass = u; break;
      case MassPolicy::MatchingUtility: mass = v.quality * u; break;
      case MassPolicy::WorstView: mass = v.worst; break;
      case MassPolicy::LinkStress: mass = 1.0 / (1.0 + kStressWeight * stress_[i]); break;
      case MassPolicy::Uniform: mass = 1.0; break;
    }
    body_.particles[i].inv_mass = 1.0 / std::max(1e-3, mass);
  }
  if (rooted_ && body_.particles.size() > 1)  // its own mass, times kRootWeight x the others' count
    body_.particles[0].inv_mass /= kRootWeight * double(body_.particles.size() - 1);
}

void RagdollTracker::adaptScale() {
  // A correlation root measures the scale itself: the links follow it (rescale()).
  if (!params_.adapt_scale || correlated_ || body_.links.size() < 3) return;
  std::vector<double>& strains = strains_;
  strains.resize(body_.links.size());
  for (size_t i = 0; i < strains.size(); ++i) strains[i] = body_.strain(i);
  sorted_ = strains;
  std::nth_element(sorted_.begin(), sorted_.begin() + sorted_.size() / 2, sorted_.end());
  const double median = sorted_[sorted_.size() / 2];
  if (std::abs(median) < kScaleDeadZone) return;
  size_t agree = 0;
  for (double s : strains) agree += (s > kScaleDeadZone && median > 0) ||
                                    (s < -kScaleDeadZone && median < 0);
  if (agree < kScaleAgreement * strains.size()) return;
  const double factor = std::clamp(1.0 + kScaleRate * median, 1.0 - kScaleStep, 1.0 + kScaleStep);
  if (scale_ * factor < kLeastScale || scale_ * factor > kMostScale) return;
  rescale(factor);
}

// One frame of chapter 5: predict (Verlet), see (the root first, then every particle), weigh,
// relax, estimate; then the ragdoll and its partner swarm correct each other (7.3).
Estimate RagdollTracker::update(const cv::Mat& frame) {
  CV_Assert(initialised_ && frame.size() == frame_size_ && frame.type() == CV_8UC3);
  ++now_;
  FrameContext f;
  // Doubtful, it waits where it is and learns nothing of whatever is there instead.
  f.learning = last_confidence_ >= params_.wait_below;
  if (!f.learning) stop();
  body_.integrate(params_.drag);  // 5.3: Verlet carries velocity on, less the drag
  if (rooted_ && body_.particles.size() > 1) lead(frame, f);  // 7.3: the root first
  seeAll(frame, f);    // 5.4.2: every other particle's visual process, in parallel
  if (f.learning) {
    weigh();           // 5.4.5: masses from the match qualities
    adaptScale();      // 5.5: rest lengths follow a common strain
  } else {
    holdStill();       // they looked (their qualities tell when it is back), but stay
  }
  body_.relax(params_.iterations);  // 5.3: the distance constraints
  crossOnly();
  keepInside();
  Estimate e = estimate();          // 6.2
  last_confidence_ = e.confidence;  // the next frame's: wait or not
  if (swarm_) couple(frame, f.partner, e);  // 7.3: the compound tracker
  // What the element reports: both the root's peak and the views' likeness (their geometric
  // mean). The peak ranks frames on and off the target better, the views see the object leave
  // (docs/design/ragdoll.md#reported-confidence). No more than its parts agree: each can match
  // a piece of background, but not all of them in the object's shape. The motion decisions
  // keep the views' likeness alone.
  if (f.root_sharpness >= 0.0)
    e.confidence = std::sqrt(peakConfidence(f.root_sharpness) * e.confidence);
  e.confidence = std::min(e.confidence, partsAgreement(meanStrain()));
  return e;
}

// The whole body, and its partner swarm, jump onto the box; the body keeps its shape and scale.
void RagdollTracker::relocate(const cv::Rect2d& box) {
  const cv::Point2d to = centreOf(box);
  jump(Vec2(to.x, to.y) - centre());
  if (swarm_) swarm_->relocate(box);
}

void RagdollTracker::jump(const Vec2& d) {
  for (auto& p : body_.particles) p.x += d;
  stop();        // a jump, not a speed
  keepInside();  // the move may carry some particles past the edge
}

void RagdollTracker::stop() {
  for (auto& p : body_.particles) p.x_prev = p.x;
}

void RagdollTracker::holdStill() {
  for (auto& p : body_.particles) p.x = p.x_prev;
}

// The others' visual processes; the root's learning needs nothing they find, nor they
// anything it learns, so it runs beside them (as item 0 when the root has looked). The
// partner swarm hunts by its own senses from where it was, so it runs beside them too (the
// last item); couple() then reads what it found.
void RagdollTracker::seeAll(const cv::Mat& frame, FrameContext& f) {
  // A loop body rather than a lambda: std::function would allocate for its three references.
  struct Items : cv::ParallelLoopBody {
    RagdollTracker& self;
    const cv::Mat& frame;
    FrameContext& f;
    Items(RagdollTracker& s, const cv::Mat& m, FrameContext& c) : self(s), frame(m), f(c) {}
    void operator()(const cv::Range& r) const override {
      for (int i = r.start; i < r.end; ++i) {
        if (size_t(i) == self.body_.particles.size())
          f.partner = self.swarm_->update(frame);
        else if (i == 0 && f.root_learns)
          self.root_view_.learn(frame, f.root_learns_at, self.scale_);
        else
          self.see(size_t(i), frame, f.learning);
      }
    }
  };
  const int first = rooted_ && body_.particles.size() > 1 ? 1 : 0;  // the root has looked
  const int items = int(body_.particles.size()) + (swarm_ ? 1 : 0);
  cv::parallel_for_(cv::Range(f.root_learns ? 0 : first, items), Items(*this, frame, f));
}

// Whichever of the ragdoll and the swarm is clearly surer puts the other back on its target.
void RagdollTracker::couple(const cv::Mat& frame, const Estimate& partner, Estimate& e) {
  const Estimate& s = partner;  // seeAll() updated the swarm
  const Vec2 here(e.centre.x, e.centre.y);
  const Vec2 to = aperture_.constrain(here, Vec2(s.centre.x, s.centre.y), frame_size_);
  const Vec2 d = to - here;
  const cv::Point2d there = toCv(to);
  switch (partnerMove(e, s, params_.partner_reach)) {
    case PartnerMove::SwarmMovesRagdoll:
      if (!rootAgrees(frame, there)) break;
      jump(d);
      e.centre = there;
      e.box = boxAt(there);
      break;
    case PartnerMove::RagdollMovesSwarm: swarm_->shift(-d); break;
    case PartnerMove::None: break;
  }
}

// Whether the root's canonic view (the first frame's filter) answers better around `there`
// than where the root found the object this frame: a swarm sure of itself on the background
// (whose colours the object shares) must not carry the ragdoll off the object
// (docs/design/ragdoll.md#root-consent). Without a correlation root that has looked (lead()),
// the swarm's confidence alone decides.
bool RagdollTracker::rootAgrees(const cv::Mat& frame, cv::Point2d there) {
  if (!correlated_ || body_.particles.size() < 2) return true;
  return root_view_.locate(frame, there, scale_).canonic > visuals_[0].first;
}

Vec2 RagdollTracker::centre() const {
  // The root is the whole object: where it is, the object is.
  if (rooted_) return body_.particles[0].x;
  Vec2 sum = Vec2::Zero();
  for (const auto& p : body_.particles) sum += p.x;
  return sum / double(body_.particles.size());
}

Estimate RagdollTracker::estimate() {
  Estimate e;
  Vec2 velocity = Vec2::Zero();
  double quality = 0.0;
  for (size_t i = 0; i < body_.particles.size(); ++i) {
    velocity += body_.particles[i].x - body_.particles[i].x_prev;
    quality += visuals_[i].first;
  }
  const double n = double(body_.particles.size());
  const BodyParticle& root = body_.particles[0];
  const Vec2 centre = this->centre();
  velocity = rooted_ ? Vec2(root.x - root.x_prev) : Vec2(velocity / n);
  double spread = 0.0;
  for (const auto& p : body_.particles) spread += (p.x - centre).squaredNorm();
  // The box keeps the first box's proportions, scaled as the links (5.5), rather than 6.2's
  // furthest particle, which one stray inflates (docs/design/ragdoll.md#box).
  e.centre = toCv(centre);
  e.velocity = toCv(velocity);
  e.dispersion = std::sqrt(spread / n);
  e.box = boxAt(toCv(centre));
  // The motion decisions' confidence (waiting, the partner's moves), from the oldest views
  // (canonic ones by default): an updated view can match a piece of background perfectly,
  // the first frame's view only matches the object. A correlation root reports its own.
  e.confidence = confidence_(quality / n);
  return e;
}

// One more constraint on the step (Jakobsen's projection): along the stripes of a texture of
// one direction nothing is seen, so nothing moves (aperture.h).
void RagdollTracker::crossOnly() {
  if (!aperture_.oneDirection()) return;
  for (auto& p : body_.particles) p.x = aperture_.constrain(p.x_prev, p.x, frame_size_);
}

void RagdollTracker::keepInside() {
  for (auto& p : body_.particles) clampToFrame(p.x, frame_size_.width, frame_size_.height);
}

cv::Rect2d RagdollTracker::boxAt(cv::Point2d centre) const {
  const cv::Size2d size = box_size_ * scale_;
  return cv::Rect2d(centre.x - size.width / 2, centre.y - size.height / 2, size.width,
                    size.height) &
         cv::Rect2d(0, 0, frame_size_.width, frame_size_.height);
}

double RagdollTracker::meanStrain() const {
  if (body_.links.empty()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < body_.links.size(); ++i) sum += std::abs(body_.strain(i));
  return sum / body_.links.size();
}

void RagdollTracker::particles(std::vector<ParticleSample>& out) const {
  out.resize(body_.particles.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const BodyParticle& p = body_.particles[i];
    out[i] = {float(p.x.x()), float(p.x.y()), float(visuals_[i].quality),
              float(1.0 / p.inv_mass)};
  }
}

void RagdollTracker::links(std::vector<LinkSample>& out) const {
  out.resize(body_.links.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = {unsigned(body_.links[i].p), unsigned(body_.links[i].q), float(body_.links[i].rest),
              float(body_.strain(i))};
}

}  // namespace swarmtrack
