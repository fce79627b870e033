// GST_OBJECT_LOCK / GST_OBJECT_UNLOCK, made visible to ThreadSanitizer: GLib's GMutex waits
// on futexes that TSan cannot see, so without these annotations a TSan build would report
// every setting handed to the streaming thread under the object lock as a race.
#pragma once

#include <gst/gst.h>

#if defined(__SANITIZE_THREAD__)
#define SWARMTRACK_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SWARMTRACK_TSAN 1
#endif
#endif

#ifdef SWARMTRACK_TSAN
#include <sanitizer/tsan_interface.h>
#define TRACKER_OBJECT_LOCK(obj) \
  G_STMT_START { GST_OBJECT_LOCK (obj); __tsan_acquire (GST_OBJECT_GET_LOCK (obj)); } G_STMT_END
#define TRACKER_OBJECT_UNLOCK(obj) \
  G_STMT_START { __tsan_release (GST_OBJECT_GET_LOCK (obj)); GST_OBJECT_UNLOCK (obj); } G_STMT_END
#else
#define TRACKER_OBJECT_LOCK(obj) GST_OBJECT_LOCK (obj)
#define TRACKER_OBJECT_UNLOCK(obj) GST_OBJECT_UNLOCK (obj)
#endif

namespace swarmtrack {

// The object lock for a scope: released however the scope is left, an exception included
// (posting the error that reports it takes the same lock).
class ObjectLock {
 public:
  explicit ObjectLock(gpointer object) : object_(GST_OBJECT(object)) {
    TRACKER_OBJECT_LOCK(object_);
  }
  ~ObjectLock() { TRACKER_OBJECT_UNLOCK(object_); }
  ObjectLock(const ObjectLock&) = delete;
  ObjectLock& operator=(const ObjectLock&) = delete;

 private:
  GstObject* object_;
};

}  // namespace swarmtrack
