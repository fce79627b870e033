/* GstSwarmtrackBase's events and state changes: caps, start and stop, the warnings held
 * until the element has a bus, navigation (the mouse), flushes and new streams. The GObject's
 * vfuncs (gstswarmtrackbase.cpp) call these and chain up. */
#include "base_private.h"
#include "entry_guard.h"
#include "roi_parse.h"

#define GST_CAT_DEFAULT (GST_SWARMTRACK_BASE_GET_CLASS (self)->debug_category)

namespace swarmtrack::base {

gboolean
set_info (GstVideoFilter * filter, GstCaps *, GstVideoInfo *, GstCaps *,
    GstVideoInfo * out_info)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (filter);
  State & st = priv (self)->state;
  const cv::Size size (GST_VIDEO_INFO_WIDTH (out_info), GST_VIDEO_INFO_HEIGHT (out_info));
  return guarded (self, Entry::Caps,[&] {
        if (st.size == size)
          return;
        if (st.size.area () > 0) {
          st.tracks.rescale (st.size, size);    // the same place in the picture
          GST_INFO_OBJECT (self, "resolution %dx%d -> %dx%d: tracking again from the scaled "
              "boxes", st.size.width, st.size.height, size.width, size.height);
        } else {
          st.tracks.rearm (false);
        }
        st.size = size;
        st.bgr.release ();      // made at this size for the first track at full resolution
        for (cv::Mat & picture:st.working)
          picture.release ();
      });
}

gboolean
start (GstBaseTransform * trans)
{
  priv (GST_SWARMTRACK_BASE (trans))->state.size = cv::Size ();
  return TRUE;
}

gboolean
stop (GstBaseTransform * trans)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (trans);
  State & st = priv (self)->state;
  return guarded (self, Entry::StateChange,[&] {
        st.tracks.rearm (true); // back to READY: the next run starts from the first boxes
        st.tracks.resetRounds ();
        st.pace.restart ();
        st.warned_max = false;
        st.bgr.release ();
        for (cv::Mat & picture:st.working)
          picture.release ();
        st.scratch = ConvertScratch ();
        st.size = cv::Size ();
        // No track lives in READY: tracks and live-tracks say so (the targets asked for stay).
        st.live.clear ();
        st.ended_ids.clear ();
        report_tracks (self);
      });
}

bool
post_pending_warnings (GstSwarmtrackBase * self)
{
  return guarded (self, Entry::StateChange,[&] {
          std::vector < PendingWarning > pending;
          {
            ObjectLock lock (self);
            const std::string crossed = refuseCrossedThresholds (self);
            pending.swap (priv (self)->settings.pending_warnings);
            if (!crossed.empty ())
              pending.push_back ({crossed, true});
          }
          for (const PendingWarning & w:pending)
            post_setting_warning (self, w);
        });
}

/* Navigation from a display sink: a drag with the first button draws the new target (the
 * sink and videoscale translate pointer positions to stream pixels). */
void
select_with_mouse (GstSwarmtrackBase * self, GstEvent * event)
{
  guarded (self, Entry::Event,[&] {
        gint button = 0;
        gdouble x = 0, y = 0;
        if (GST_EVENT_TYPE (event) != GST_EVENT_NAVIGATION)
          return;
        // Moves, keys and scrolls pass untouched: only the buttons select (parsing any other
        // navigation event as a button is a GStreamer CRITICAL).
        const GstNavigationEventType type = gst_navigation_event_get_type (event);
        const bool press = type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS;
        if ((!press && type != GST_NAVIGATION_EVENT_MOUSE_BUTTON_RELEASE) ||
            !gst_navigation_event_parse_mouse_button_event (event, &button, &x, &y) ||
            button != 1)
          return;
        bool selected = false;
        {
          ObjectLock lock (self);
          Settings & s = priv (self)->settings;
          if (s.mouse_select && press) {
            s.mouse.press (cv::Point2d (x, y));
          } else if (s.mouse_select) {
            if (auto box = s.mouse.release (cv::Point2d (x, y))) {
              GST_INFO_OBJECT (self, "target selected with the mouse: %s",
                  boxToString (*box).c_str ());
              s.requests.set ({*box}, s.stream.max_targets);
              selected = true;
            }
          }
        }
        if (selected)
          notify_targets (self);
      });
}

void
follow_stream (GstSwarmtrackBase * self, GstEvent * event)
{
  State & st = priv (self)->state;
  guarded (self, Entry::Event,[&] {
        if (GST_EVENT_TYPE (event) == GST_EVENT_FLUSH_STOP) {
          GST_DEBUG_OBJECT (self, "flush: every started track is lost until its look "
              "confirms the target");
          st.tracks.flush ();
          st.tracks.resetRounds ();
          st.pace.restart ();
        } else if (GST_EVENT_TYPE (event) == GST_EVENT_STREAM_START) {
          GST_DEBUG_OBJECT (self, "new stream: the user's targets start again");
          st.new_stream = true;
        }
      });
}

}  // namespace swarmtrack::base
