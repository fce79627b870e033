#include "entry_guard.h"

#include <atomic>

#define GST_CAT_DEFAULT (GST_SWARMTRACK_BASE_GET_CLASS (self)->debug_category)

namespace swarmtrack::base {

namespace {

std::atomic<FaultHook> fault_hook{nullptr};

const char* doing(Entry entry) {
  switch (entry) {
    case Entry::Buffer: return "tracking a frame";
    case Entry::Caps: return "setting up for the new caps";
    case Entry::StateChange: return "changing state";
    case Entry::Property: return "setting or reading a property";
    case Entry::Event: return "handling an event";
    case Entry::Signal: return "handling an action signal";
    case Entry::BuildTracker: return "building a tracker";
  }
  return "running";
}

}  // namespace

void setFaultHook(FaultHook hook) { fault_hook = hook; }

void injectFault(Entry entry) {
  if (FaultHook hook = fault_hook.load(std::memory_order_relaxed)) hook(entry);
}

void reportException(GstSwarmtrackBase* self, Entry entry, const char* what) {
  if (entry == Entry::Property || entry == Entry::Event || entry == Entry::Signal)
    GST_ELEMENT_WARNING(self, LIBRARY, FAILED,
        ("The tracker failed while %s: %s. That request was not carried out; the stream "
         "goes on.", doing(entry), what), (NULL));
  else
    GST_ELEMENT_ERROR(self, LIBRARY, FAILED,
        ("The tracker failed while %s: %s.", doing(entry), what), (NULL));
}

}  // namespace swarmtrack::base
