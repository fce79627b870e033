/* The per-frame step of both elements: snapshot the settings and sync the tracks (before the
 * transform, so a buffer with nothing to track passes through untouched), then map, convert,
 * step every core tracker, publish (meta and messages) and draw. */
#include <algorithm>
#include <optional>

#include <opencv2/core/utility.hpp>

#include "base_private.h"
#include "entry_guard.h"
#include "swarmtrack/geometry.h"
#include "track_output.h"

#define GST_CAT_DEFAULT (GST_SWARMTRACK_BASE_GET_CLASS (self)->debug_category)

namespace swarmtrack::base {

namespace {

const char* elementName(GstSwarmtrackBase* self) {
  GstElementFactory* factory = gst_element_get_factory(GST_ELEMENT(self));
  return factory ? GST_OBJECT_NAME(factory) : G_OBJECT_TYPE_NAME(self);
}

// The frame mapped for as long as it is in scope (an exception unmaps it too).
class MappedFrame {
 public:
  MappedFrame(GstVideoInfo* info, GstBuffer* buf, bool writable)
      : mapped_(gst_video_frame_map(&frame_, info, buf,
                                    GstMapFlags((writable ? GST_MAP_READWRITE : GST_MAP_READ) |
                                                GST_VIDEO_FRAME_MAP_FLAG_NO_REF))) {}
  ~MappedFrame() {
    if (mapped_) gst_video_frame_unmap(&frame_);
  }
  MappedFrame(const MappedFrame&) = delete;
  MappedFrame& operator=(const MappedFrame&) = delete;
  bool mapped() const { return mapped_; }
  GstVideoFrame* get() { return &frame_; }

 private:
  GstVideoFrame frame_;
  bool mapped_;
};

// Object lock held. Takes the user's requests, this buffer's detections and this frame's
// snapshot of the settings.
void syncTracks(GstSwarmtrackBase* self, GstBuffer* buf) {
  Settings& s = priv(self)->settings;
  State& st = priv(self)->state;
  if (st.new_stream) {
    st.tracks.restart();
    st.tracks.resetRounds();
    st.pace.restart();
    st.warned_max = false;
    st.new_stream = false;
  }
  if (s.requests.takeChanges(&st.changes)) {
    if (st.changes.end_all) st.tracks.endAll(EndReason::Reset);
    for (unsigned id : st.changes.removed) st.tracks.end(id, EndReason::Removed);
    if (st.changes.targets_changed) st.tracks.follow(st.changes.targets);
  }
  readDetections(buf, s.roi_from, st.size, st.detections);
  st.now = s.stream;
  const bool detector_ran = st.pace.next(!st.detections.empty(), st.now.detection_interval);
  st.round = s.roi_from && detector_ran;
  st.rules = st.now.rules.resolved(st.pace.interval());
  st.draw = s.draw;
}

// Object lock held. Builds or reconfigures each track's core tracker. A track whose tracker
// cannot be built ends (Failed); false, with `error` set, if one did.
bool buildTrackers(GstSwarmtrackBase* self, std::string* error) {
  auto* klass = GST_SWARMTRACK_BASE_GET_CLASS(self);
  Settings& s = priv(self)->settings;
  State& st = priv(self)->state;
  st.unbuilt.clear();
  for (Track& t : st.tracks.tracks()) {
    try {
      // New settings: a running core takes them in place if it can; otherwise, and for a
      // core not started yet, it is rebuilt (from where the target is now).
      if (t.target.built() && s.params_dirty &&
          (t.need_init || !klass->configure_tracker(self, &t.target))) {
        t.target.discard();  // it starts again where it is: a flush before is over
        t.need_init = true;
        t.lost_at_flush = false;
      }
      if (!t.target.built()) {
        injectFault(Entry::BuildTracker);
        klass->create_tracker(self, &t.target);
      }
      t.target.setThresholds(s.stream.lost_threshold, s.found_threshold);
    } catch (const std::exception& ex) {
      *error = ex.what();
      st.unbuilt.push_back(t.id);
    }
  }
  for (unsigned id : st.unbuilt) st.tracks.end(id, EndReason::Failed);
  // After the rebuilds: a track restarted from where it is now (at the frame's edge, its box
  // may be thinner than a pixel) starts from a clipped box too, or ends.
  st.tracks.clipStarting(st.size);
  s.params_dirty = false;
  return st.unbuilt.empty();
}

// What a look reads to answer at `box`: the box and a few coarse pixels of play around it.
cv::Rect lookArea(const cv::Rect2d& box) {
  const double pad = std::max(box.width, box.height) / 2 + 2;
  return cv::Rect(cv::Rect2d(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad));
}

// How well track `t`'s own look answers at detection box `d` (TargetTracker::likeness, 0..1);
// -1 before it has a look. A track at full resolution reads the shared picture, where
// associateDetections converted around every detection once; a track on a working scale
// converts around `d` into its own picture.
double likenessAt(State& st, Track& t, const GstVideoFrame* frame, const cv::Rect2d& d) {
  if (!t.started || t.need_init || !t.target.hasLook()) return -1.0;
  if (!t.work.active()) return t.target.likeness(st.bgr, d);
  const cv::Rect2d box = t.work.in(d);
  cv::Mat& picture = st.working[size_t(t.work.step())];
  picture.create(t.work.picture(st.size), CV_8UC3);
  frameRegionToScaledBgr(frame, lookArea(box), t.work.scale(), picture, st.scratch);
  return t.target.likeness(picture, box);
}

// A detection round: the detections assigned to the tracks, on overlap and on how each
// detection looks like each track (read from the frame, mapped for reading); how many
// births max-targets refused.
size_t associateDetections(GstSwarmtrackBase* self, GstBuffer* buf) {
  State& st = priv(self)->state;
  auto new_id = [self] {
    ObjectLock lock(self);
    return priv(self)->settings.requests.newId();
  };
  GstVideoFilter* filter = GST_VIDEO_FILTER(self);
  std::optional<MappedFrame> frame;
  if (filter->negotiated && !st.tracks.empty() && !st.detections.empty())
    frame.emplace(&filter->in_info, buf, false);
  TrackSet::Likeness likeness;
  if (frame && frame->mapped()) {
    // Around every detection once, for the tracks at full resolution (likenessAt's shared
    // picture); the scaled ones convert into their own.
    const bool full = std::any_of(st.tracks.tracks().begin(), st.tracks.tracks().end(),
                                  [](const Track& t) { return !t.work.active(); });
    if (full) {
      st.bgr.create(st.size, CV_8UC3);
      for (const Detection& d : st.detections)
        frameRegionToBgr(frame->get(), lookArea(d.box), st.bgr, st.scratch);
    }
    likeness = [&](Track& t, const cv::Rect2d& d) { return likenessAt(st, t, frame->get(), d); };
  }
  return st.tracks.associate(st.detections, st.now.correction, st.now.max_targets, st.rules, new_id,
                             likeness);
}

// Reports every track that ended since the last call: a warning where the user has to act,
// and an <element>-ended message with the reason.
void reportEndings(GstSwarmtrackBase* self, GstBuffer* buf) {
  State& st = priv(self)->state;
  for (const EndedTrack& e : st.tracks.ended()) {
    const Track& t = e.track;
    if (!t.confirmed) continue;  // never reported: nothing to end for the application
    const std::string box = boxToString(t.box);
    if (e.reason == EndReason::OutsideFrame && (t.box.width < 1 || t.box.height < 1))
      GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS,
          ("The target box %s is smaller than a pixel in the %dx%d frame: not tracking it. "
           "Set a box at least 1 pixel wide and high.", box.c_str(), st.size.width,
           st.size.height), (NULL));
    else if (e.reason == EndReason::OutsideFrame)
      GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS,
          ("The target box %s lies outside the %dx%d frame (less than a pixel of it is "
           "inside): not tracking it. Set a box inside the frame.", box.c_str(),
           st.size.width, st.size.height), (NULL));
    else if (e.reason == EndReason::Failed && !t.failure.empty())  // else the ERROR says it
      GST_ELEMENT_WARNING(self, LIBRARY, FAILED,
          ("Tracking failed on this frame; target %u is dropped and buffers keep flowing.",
           t.id), ("OpenCV: %s", t.failure.c_str()));
    GST_INFO_OBJECT(self, "track %u ended: %s", t.id, endReasonName(e.reason));
    postTrack(GST_BASE_TRANSFORM(self), buf, elementName(self), t, "ended",
              endReasonName(e.reason));
    st.ended_ids.push_back(t.id);
  }
  st.tracks.clearEnded();
}

// Tells the user's side which tracks live and which ended (they leave the targets).
void publishTracks(GstSwarmtrackBase* self) {
  State& st = priv(self)->state;
  st.live.clear();
  for (const Track& t : st.tracks.tracks())
    if (t.confirmed) st.live.push_back({t.id, t.box, t.lost});
  report_tracks(self);
}

// Where a track that is not stepped on this frame reports its box: lost, with no confidence
// (`lost`), or as it was given.
void holdBox(Track& t, bool lost) {
  t.estimate = Estimate();
  t.estimate.box = t.box;
  t.estimate.centre = centreOf(t.box);
  t.estimate.confidence = lost ? 0.0 : 1.0;
  t.estimate.lost = lost;
}

// One track's step on this frame (on `shared`, or on its own working picture); an OpenCV
// error is this track's failure, anything else is the element's (`fatal`).
void stepTrack(Track& t, const cv::Mat& shared, bool reacquire, std::string* fatal) {
  t.failure.clear();
  const cv::Mat& bgr = t.work.active() ? t.working : shared;
  try {
    if (t.need_init) {
      // A waiting track (see prepareFrame) reports its box as lost, with no confidence, and
      // tries again on the next frame rather than drift; one lost for want of detections
      // (restarted by new settings or a new picture size) stays lost.
      holdBox(t, t.waiting || t.lostForWantOfDetections());
      if (t.waiting) return;
      t.target.start(bgr, t.work.in(t.box), t.corrected);
      t.corrected = false;
      t.need_init = false;
      t.started = true;
      return;
    }
    const bool resuming = t.target.resuming();
    const std::optional<Estimate> e =
        t.target.step(bgr, t.work.in(t.box), reacquire, t.lostForWantOfDetections());
    if (!e) {  // after a flush, the target not confirmed yet
      holdBox(t, true);
      return;
    }
    if (resuming) t.lost_at_flush = false;  // confirmed where it was
    t.estimate = *e;
    t.work.out(t.estimate);
  } catch (const cv::Exception& ex) {
    t.failure = ex.what();
  } catch (const std::exception& ex) {
    *fatal = ex.what();
  } catch (...) {
    *fatal = "an unknown exception";
  }
}

// One conversion for every track: the union of what they will read. A track about to start
// from a box it was given looks at that box first: with nothing to follow there (a black or
// fading-in picture) it waits, and the rest of the frame is not converted for it. The tiles
// lost tracks search are converted on their own (they may lie anywhere in the frame).
// A track on a working picture converts what it reads straight into it, scaled: the whole
// picture as it starts (its first look learns on all of it), then its tracker's region and
// its search tile.
void prepareWorking(State& st, Track& t, const GstVideoFrame* frame) {
  const double s = t.work.scale();
  const cv::Size size = t.work.picture(st.size);
  cv::Mat& picture = st.working[size_t(t.work.step())];
  picture.create(size, CV_8UC3);
  t.working = picture;  // the same pixels
  if (t.need_init) {
    frameRegionToScaledBgr(frame, cv::Rect(cv::Point(), size), s, t.working, st.scratch);
    if (!t.started) t.waiting = isFeatureless(t.working, t.work.in(t.box));
    return;
  }
  const cv::Rect own = t.target.readRegion(size);
  frameRegionToScaledBgr(frame, own, s, t.working, st.scratch);
  const cv::Rect tile = t.target.planSearch(size, own, t.work.in(t.box), st.now.reacquire);
  if ((tile & own) != tile) frameRegionToScaledBgr(frame, tile, s, t.working, st.scratch);
}

void prepareFrame(State& st, const GstVideoFrame* frame) {
  cv::Rect region;
  st.search_tiles.clear();
  for (Track& t : st.tracks.tracks()) {
    t.waiting = false;
    if (t.need_init) t.work = WorkingScale::forBox(t.box);  // each start chooses its scale
    if (t.work.active()) {
      prepareWorking(st, t, frame);
      continue;
    }
    st.bgr.create(st.size, CV_8UC3);  // made when a track works at full resolution
    if (t.need_init && !t.started) {
      frameRegionToBgr(frame, cv::Rect(t.box), st.bgr, st.scratch);
      t.waiting = isFeatureless(st.bgr, t.box);
    }
    if (t.waiting) continue;
    const cv::Rect own = t.target.readRegion(st.size);
    region |= own;
    if (!t.need_init) {
      const cv::Rect tile = t.target.planSearch(st.size, own, t.box, st.now.reacquire);
      if (!tile.empty()) st.search_tiles.push_back(tile);
    }
  }
  frameRegionToBgr(frame, region, st.bgr, st.scratch);
  for (const cv::Rect& tile : st.search_tiles)
    if ((tile & region) != tile) frameRegionToBgr(frame, tile, st.bgr, st.scratch);
}

// Steps every track on the converted frame; what went fatally wrong, or "". The tracks are
// independent (each only reads the shared picture): in parallel when there are several. A
// single one runs on this thread, so that its own parallel work is not made serial as nested
// in OpenCV's parallel_for_.
std::string stepTracks(State& st) {
  std::vector<Track>& tracks = st.tracks.tracks();
  std::string fatal;
  if (tracks.size() == 1) {
    stepTrack(tracks[0], st.bgr, st.now.reacquire, &fatal);
    return fatal;
  }
  st.fatals.resize(tracks.size());
  cv::parallel_for_(cv::Range(0, int(tracks.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i)
      stepTrack(tracks[size_t(i)], st.bgr, st.now.reacquire, &st.fatals[size_t(i)]);
  });
  for (std::string& f : st.fatals)
    if (!f.empty()) fatal.swap(f);
  return fatal;
}

// Each track that stepped takes its estimate and leaves its meta on the buffer, and is drawn
// on `frame` (mapped writable) unless that is null.
void publishFrame(GstSwarmtrackBase* self, GstBuffer* buf, GstVideoFrame* frame) {
  State& st = priv(self)->state;
  const char* name = elementName(self);
  st.overlay.clear();
  for (Track& t : st.tracks.tracks()) {
    if (!t.failure.empty()) continue;
    t.record(t.estimate);
    t.target.tracker().particles(t.particles);
    t.target.tracker().links(t.links);
    t.work.out(t.particles);
    t.work.out(t.links);
    if (!t.confirmed) continue;  // tentative: followed, not reported
    attachTrackMeta(buf, name, t, st.size);
    if (frame) drawTrack(st.overlay, t, st.draw, st.size, st.now.trail_length);
  }
  if (frame) st.overlay.render(frame);
}

// The per-frame messages (post-messages), lost and found, and a warning for a box with
// nothing to track; with no lock held.
void postMessages(GstSwarmtrackBase* self, GstBuffer* buf) {
  State& st = priv(self)->state;
  const char* name = elementName(self);
  for (Track& t : st.tracks.tracks()) {
    if (!t.failure.empty() || !t.confirmed) continue;
    if (t.waiting && !t.warned_waiting) {
      t.warned_waiting = true;
      GST_ELEMENT_WARNING(self, STREAM, FAILED,
          ("There is nothing to track in the target box %s: it is flat (black or uniform). "
           "Track %u waits, reported lost, until the picture there has some texture.",
           boxToString(t.box).c_str(), t.id), (NULL));
    }
    if (t.target.relocated())
      GST_INFO_OBJECT(self, "track %u: its search found the target elsewhere; the tracker "
                      "goes on from there", t.id);
    if (st.now.post_messages) postTrack(GST_BASE_TRANSFORM(self), buf, name, t, nullptr);
    if (t.lost_changed) {
      GST_INFO_OBJECT(self, "track %u %s", t.id, t.lost ? "lost" : "found again");
      postTrack(GST_BASE_TRANSFORM(self), buf, name, t, t.lost ? "lost" : "found",
                !t.lost ? nullptr : t.lost_at_flush ? "flush"
                                  : t.lostForWantOfDetections() ? "no-detections"
                                  : t.waiting ? "flat" : nullptr);
      t.lost_at_flush = false;
    }
  }
}

// Takes the settings and syncs the tracks; false, with the ERROR posted, if a tracker could
// not be built (its track ended, with an -ended message, and left the targets).
bool prepareTracks(GstSwarmtrackBase* self, GstBuffer* buf) {
  State& st = priv(self)->state;
  std::string error, crossed;
  bool ok;
  {
    ObjectLock lock(self);
    crossed = refuseCrossedThresholds(self);
    syncTracks(self, buf);
  }
  for (Track& t : st.tracks.tracks()) t.parent_id = -1;  // only a match this frame names one
  st.refused_births = st.round ? associateDetections(self, buf) : 0;
  {
    ObjectLock lock(self);
    ok = buildTrackers(self, &error);
  }
  if (st.refused_births && !st.warned_max) {
    st.warned_max = true;
    GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS,
        ("max-targets tracks already run: a detection was left untracked. Raise max-targets "
         "(up to %u) for crowds.", kMaxTargets), (NULL));
  }
  if (!crossed.empty()) {
    gst_swarmtrack_base_warn(self, crossed.c_str());
    g_object_notify(G_OBJECT(self), "lost-threshold");
    g_object_notify(G_OBJECT(self), "found-threshold");
  }
  reportEndings(self, buf);
  if (!ok) {
    GST_ELEMENT_ERROR(self, LIBRARY, INIT,
        ("Could not set up the tracker: %s.", error.c_str()), (NULL));
    publishTracks(self);
  }
  return ok;
}

GstFlowReturn trackFrame(GstSwarmtrackBase* self, GstBuffer* buf) {
  GstVideoFilter* filter = GST_VIDEO_FILTER(self);
  State& st = priv(self)->state;
  const bool drawing = st.draw != 0;
  {
    MappedFrame frame(&filter->in_info, buf, drawing);
    if (!frame.mapped()) {
      GST_ELEMENT_WARNING(self, STREAM, FAILED,
          ("Could not map a video frame: it was passed on without tracking."), (NULL));
      return GST_FLOW_OK;
    }
    prepareFrame(st, frame.get());
    const std::string fatal = stepTracks(st);
    if (!fatal.empty()) {
      GST_ELEMENT_ERROR(self, LIBRARY, FAILED, ("The tracker failed: %s.", fatal.c_str()),
          ("an exception other than an OpenCV error came out of the core tracker"));
      return GST_FLOW_ERROR;
    }
    publishFrame(self, buf, drawing ? frame.get() : nullptr);
  }
  postMessages(self, buf);
  st.tracks.endFailedAndTimedOut(st.now.lost_timeout);
  reportEndings(self, buf);
  publishTracks(self);
  return GST_FLOW_OK;
}

}  // namespace

void report_tracks(GstSwarmtrackBase* self) {
  State& st = priv(self)->state;
  ReportChanges changed;
  {
    ObjectLock lock(self);
    Settings& s = priv(self)->settings;
    changed = s.requests.report(st.live, st.ended_ids);
    read_only_changes(s, st.read_only_changed);
  }
  st.ended_ids.clear();
  if (changed.roi) notify(self, PROP_ROI);
  if (changed.tracks) notify(self, PROP_TRACKS);
  for (guint id : st.read_only_changed) notify(self, id);
}

void beforeTransform(GstBaseTransform* trans, GstBuffer* buf) {
  GstSwarmtrackBase* self = GST_SWARMTRACK_BASE(trans);
  State& st = priv(self)->state;
  bool ok = false;
  st.failed = !guarded(self, Entry::Buffer, [&] { ok = prepareTracks(self, buf); }) || !ok;
  // A gap has no picture to track; without tracks there is nothing to do: either way the
  // buffer passes as it is (not even made writable). A failure goes to transformIp, which
  // returns the error.
  const bool idle =
      !st.failed && (st.tracks.empty() || GST_BUFFER_FLAG_IS_SET(buf, GST_BUFFER_FLAG_GAP));
  if (idle) guarded(self, Entry::Buffer, [&] { publishTracks(self); });
  gst_base_transform_set_passthrough(trans, idle);
}

GstFlowReturn transformIp(GstBaseTransform* trans, GstBuffer* buf) {
  GstSwarmtrackBase* self = GST_SWARMTRACK_BASE(trans);
  State& st = priv(self)->state;
  if (!GST_VIDEO_FILTER(trans)->negotiated) return GST_FLOW_NOT_NEGOTIATED;
  if (st.failed) return GST_FLOW_ERROR;
  if (st.tracks.empty()) return GST_FLOW_OK;
  GstFlowReturn ret = GST_FLOW_ERROR;
  guarded(self, Entry::Buffer, [&] { ret = trackFrame(self, buf); });
  return ret;
}

}  // namespace swarmtrack::base
