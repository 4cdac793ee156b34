#include "engine/session_live.h"

namespace s2f::engine {

namespace {

void run(LiveUpdater* l) {
  std::unique_lock<std::mutex> lock(l->mutex);
  for (;;) {
    l->wake.wait(lock, [&] { return l->stopping || l->pending; });
    if (l->stopping) return;
    Session s = std::move(l->request);
    Stroke p = std::move(l->partial);
    const uint64_t id = l->request_id;
    l->pending = false;
    lock.unlock();
    SessionPreview out;
    std::string error;
    const bool ok = session_preview(s, p, out, error);
    lock.lock();
    if (ok) {
      l->result = std::move(out), l->result_id = id, l->fresh = true, ++l->computed;
    } else {
      l->last_error = error, ++l->failed;
    }
    l->wake.notify_all();
  }
}

bool idle(LiveUpdater& l) { return !l.pending; }

}  // namespace

LiveUpdater::~LiveUpdater() { live_stop(*this); }

void live_start(LiveUpdater& l) {
  if (l.worker.joinable()) return;
  l.stopping = false;
  l.worker = std::thread(run, &l);
}

uint64_t live_post(LiveUpdater& l, const Session& s, const Stroke& partial) {
  Session light;
  light.engine = s.engine;
  light.state = s.state;
  light.snap_gap_px = s.snap_gap_px;
  light.fill_curve_px = s.fill_curve_px;
  std::lock_guard<std::mutex> lock(l.mutex);
  if (l.pending) ++l.dropped;
  l.request = std::move(light);
  l.partial = partial;
  l.pending = true;
  ++l.posted;
  l.wake.notify_all();
  return ++l.request_id;
}

bool live_take(LiveUpdater& l, SessionPreview& out, uint64_t& id) {
  std::lock_guard<std::mutex> lock(l.mutex);
  if (!l.fresh) return false;
  out = l.result;
  id = l.result_id;
  l.fresh = false;
  return true;
}

void live_drain(LiveUpdater& l) {
  std::unique_lock<std::mutex> lock(l.mutex);
  // The worker notifies after each computation; pending false and the last
  // id finished (or failed) means idle.
  l.wake.wait(lock, [&] { return idle(l) && l.computed + l.failed + l.dropped >= l.posted; });
}

void live_stop(LiveUpdater& l) {
  {
    std::lock_guard<std::mutex> lock(l.mutex);
    l.stopping = true;
  }
  l.wake.notify_all();
  if (l.worker.joinable()) l.worker.join();
}

}  // namespace s2f::engine
