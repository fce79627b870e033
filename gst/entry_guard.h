// The one exception boundary between GStreamer's C frames and the elements' C++: every entry
// GStreamer calls (buffers, caps, properties, events, action signals, state changes) runs its
// body through guarded(), so an exception becomes an element error or warning on the bus
// instead of unwinding through C (which terminates the process).
#pragma once

#include <exception>

#include "gstswarmtrackbase.h"

namespace swarmtrack::base {

// Which entry, for the message and for what follows: a buffer, caps or a state change that
// failed stops the stream (GST_ELEMENT_ERROR); a property, event or signal warns, and the
// stream goes on.
enum class Entry { Buffer, Caps, StateChange, Property, Event, Signal, BuildTracker };

// Test seam: a function called at the start of every guarded body and before each core
// tracker is built, so tests can throw there. Null (nothing called) unless a test sets it.
using FaultHook = void (*)(Entry);
void setFaultHook(FaultHook hook);
void injectFault(Entry entry);

// Posts what an exception out of `entry` said, as that entry's error or warning.
void reportException(GstSwarmtrackBase* self, Entry entry, const char* what);

// Runs `body`; false, with the exception reported, if one came out of it.
template <class Body>
bool guarded(GstSwarmtrackBase* self, Entry entry, Body&& body) noexcept {
  try {
    injectFault(entry);
    body();
    return true;
  } catch (const std::exception& ex) {
    reportException(self, entry, ex.what());
  } catch (...) {
    reportException(self, entry, "an unknown exception");
  }
  return false;
}

}  // namespace swarmtrack::base
