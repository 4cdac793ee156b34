// Live updates while a stroke is being drawn: one background thread and a
// single latest-request slot. A front end posts the stroke so far at its own
// rate and never waits; a request that arrives before the worker got to the
// previous one replaces it (stale requests are dropped), so the face shown
// lags the pen by at most one computation.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "engine/session.h"

namespace s2f::engine {

struct LiveUpdater {
  std::thread worker;
  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  // The slot: a light copy of the session (state and settings, no history).
  bool pending = false;
  Session request;
  Stroke partial;
  uint64_t request_id = 0;
  // The newest finished face.
  bool fresh = false;
  SessionPreview result;
  uint64_t result_id = 0;
  std::string last_error;
  long posted = 0, computed = 0, dropped = 0, failed = 0;
  LiveUpdater() = default;
  LiveUpdater(const LiveUpdater&) = delete;
  LiveUpdater& operator=(const LiveUpdater&) = delete;
  ~LiveUpdater();
};

void live_start(LiveUpdater& l);
// Posts the stroke so far on top of s (copied); returns the request's id.
uint64_t live_post(LiveUpdater& l, const Session& s, const Stroke& partial);
// The newest face not taken yet (false: none since the last take).
bool live_take(LiveUpdater& l, SessionPreview& out, uint64_t& id);
// Waits until the worker is idle with nothing pending (tests, benches).
void live_drain(LiveUpdater& l);
void live_stop(LiveUpdater& l);

}  // namespace s2f::engine
