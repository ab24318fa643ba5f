// Lua bindings of running a simulation: sim:run with its progress bar and Ctrl-C, callbacks
// (sim:every) as components, timings, checkpoints.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/io/checkpoint.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

using system::Simulation;

// A handle on a callback attached with sim:every.
struct HookRef {
  std::weak_ptr<Simulation> sim;
  int id;
  bool attached = true;
};
template <>
const char* typeName<HookRef>() {
  return "hemodpd.Callback";
}

namespace {

Simulation& self(lua_State* L) {
  return *check<Simulation>(L, 1);
}

// ---------------------------------------------------------------- callbacks

// A Lua function kept in the registry for as long as the hook that calls it.
class LuaCallback {
 public:
  LuaCallback(lua_State* L, int index) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_MAINTHREAD);
    main_ = lua_tothread(L, -1);
    lua_pop(L, 1);
    lua_pushvalue(L, index);
    ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
  }
  ~LuaCallback() { luaL_unref(main_, LUA_REGISTRYINDEX, ref_); }
  LuaCallback(const LuaCallback&) = delete;
  LuaCallback& operator=(const LuaCallback&) = delete;

  void call(const std::shared_ptr<Simulation>& sim) const {
    lua_State* L = activeState() ? activeState() : main_;
    luaL_checkstack(L, 4, "callback");
    lua_rawgeti(L, LUA_REGISTRYINDEX, ref_);
    push(L, sim);
    protectedCall(L, 1, 0, "callback failed");
  }

 private:
  lua_State* main_;
  int ref_;
};

int every(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  long long n = checkInteger(L, 2, "the period (argument #2)");
  if (n < 1) fail("the period must be a positive number of steps, got ", n);
  if (!lua_isfunction(L, 3)) fail("argument #3 must be a function, got ", luaL_typename(L, 3));
  system::Stage stage = system::Stage::EndOfStep;
  long long order = system::order::kCallbacks;
  std::string name = "callback";
  if (lua_istable(L, 4)) {
    // {stage = "end_of_step", order = 500, name = "callback"}
    Params p = toParams(L, 4, "every");
    stage = system::stageFromName(p.string("stage", "end_of_step"));
    order = p.integer("order", order);
    name = p.string("name", name);
    p.checkAllUsed();
    if (name.empty()) fail("every: name must not be empty");
  } else if (!lua_isnoneornil(L, 4)) {
    stage = system::stageFromName(checkString(L, 4, "the stage"));
  }
  auto callback = std::make_shared<LuaCallback>(L, 3);
  std::weak_ptr<Simulation> weak = sim;
  int id = sim->addHook(
      stage, n,
      [callback, weak](Simulation&) {
        if (auto s = weak.lock()) callback->call(s);
      },
      static_cast<int>(order), name);
  push(L, std::make_shared<HookRef>(HookRef{sim, id}));
  return 1;
}

int hookRemove(lua_State* L) {
  auto& h = check<HookRef>(L, 1);
  bool removed = false;
  if (auto sim = h->sim.lock()) removed = sim->removeHook(h->id);
  h->attached = false;
  lua_pushboolean(L, removed);
  return 1;
}

int hookToString(lua_State* L) {
  auto& h = check<HookRef>(L, 1);
  lua_pushfstring(L, "Callback %d (%s)", h->id, h->attached ? "attached" : "removed");
  return 1;
}

// ---------------------------------------------------------------- timings

std::vector<system::TimingRecord> sortedTimings(const Simulation& sim) {
  auto t = sim.timings();
  std::stable_sort(t.begin(), t.end(),
                   [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
  return t;
}

// sim:timings() -> { {name, stage, seconds, calls}, ... }, the most expensive first
int timings(lua_State* L) {
  const auto t = sortedTimings(self(L));
  lua_createtable(L, static_cast<int>(t.size()), 0);
  for (size_t k = 0; k < t.size(); ++k) {
    lua_createtable(L, 0, 4);
    lua_pushstring(L, t[k].name.c_str());
    lua_setfield(L, -2, "name");
    lua_pushstring(L, t[k].stage.c_str());
    lua_setfield(L, -2, "stage");
    lua_pushnumber(L, t[k].seconds);
    lua_setfield(L, -2, "seconds");
    lua_pushinteger(L, t[k].calls);
    lua_setfield(L, -2, "calls");
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 1;
}

int resetTimings(lua_State* L) {
  self(L).resetTimings();
  return 0;
}

// "dpd 61%, integrator 12%, wall 9%": the largest parts of the step time so far
std::string topTimings(const Simulation& sim, int count) {
  const auto t = sortedTimings(sim);
  double total = 0;
  for (const auto& r : t) total += r.seconds;
  std::string out;
  for (int k = 0; k < count && k < static_cast<int>(t.size()) && total > 0; ++k)
    out += message(k ? ", " : "", t[k].name, " ",
                   static_cast<int>(std::lround(100 * t[k].seconds / total)), "%");
  return out;
}

// ---------------------------------------------------------------- running

struct ActiveStateGuard {
  lua_State* previous;
  explicit ActiveStateGuard(lua_State* L) : previous(activeState()) { activeState() = L; }
  ~ActiveStateGuard() { activeState() = previous; }
};

int run(lua_State* L) {
  Simulation& sim = self(L);
  long long steps = checkInteger(L, 2, "the number of steps (argument #2)");
  if (steps < 0) fail("the number of steps must not be negative, got ", steps);
  bool progress = isatty(STDERR_FILENO) && steps >= 1000;
  if (!lua_isnoneornil(L, 3)) {
    Params p = toParams(L, 3, "run");
    progress = p.boolean("progress", progress);
    p.checkAllUsed();
  }
  Simulation::RunControl control;
  control.interrupt = &interruptFlag();
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  bool lineOpen = false;  // a progress line without its newline yet
  struct CloseLine {
    bool& open;
    ~CloseLine() {
      if (open) std::fprintf(stderr, "\n");
    }
  } closeLine{lineOpen};
  if (progress) {
    control.progressEvery = 1;
    control.progress = [&](long done, long total) {
      auto now = Clock::now();
      if (done != total && now - last < std::chrono::milliseconds(200)) return;
      last = now;
      double elapsed = std::chrono::duration<double>(now - start).count();
      double rate = elapsed > 0 ? done / elapsed : 0;
      int width = 30, filled = static_cast<int>(width * double(done) / total);
      std::fprintf(stderr, "\r[%-*s] %ld/%ld steps  %.0f steps/s  %.0f s left  %s ", width,
                   std::string(filled, '#').c_str(), done, total, rate,
                   rate > 0 ? (total - done) / rate : 0.0, topTimings(sim, 3).c_str());
      lineOpen = done != total;
      if (!lineOpen) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }
  ActiveStateGuard guard(L);
  try {
    sim.run(steps, control);
  } catch (const Interrupted&) {
    // the run stopped cleanly: drop the Ctrl-C hook so that the message stays ours
    lua_sethook(L, nullptr, 0, 0);
    throw;
  } catch (const BlowUp& e) {
    // the simulation is back at the last good step: keep it for a look, or to go on from
    const std::string& path = sim.blowUpCheckpoint();
    // (over several ranks a failed step is not undone: there is no good step to write)
    // (nor without the undo: the state is part of a step)
    if (path.empty() || sim.domain() || !sim.undoesSteps()) throw;
    try {
      io::writeCheckpoint(path, sim);
    } catch (const std::exception& w) {
      fail(e.what(), "; writing it to '", path, "' failed too: ", w.what());
    }
    fail(e.what(), ", written to '", path,
         "' (sim:restore(path) in the same set-up to look at it or go on)");
  }
  return 0;
}

int checkpoint(lua_State* L) {
  Simulation& sim = self(L);
  io::writeCheckpoint(checkString(L, 2, "the path (argument #2)"), sim);
  return 0;
}

int restore(lua_State* L) {
  Simulation& sim = self(L);
  io::readCheckpoint(checkString(L, 2, "the path (argument #2)"), sim);
  return 0;
}

// sim:checkpoint_every{ folder = "out/checkpoints", every = n, keep = 2 }: a checkpoint every n
// steps, the newest `keep` kept (a crash while writing one never leaves none valid)
int checkpointEvery(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  Params p = toParams(L, 2, "checkpoint_every");
  std::string folder = p.string("folder", "out/checkpoints");
  long long every = p.integer("every");
  long long keep = p.integer("keep", 2);
  p.checkAllUsed();
  if (every < 1) fail("every must be a positive number of steps, got ", every);
  if (keep < 1) fail("keep must be at least 1, got ", keep);
  auto written = std::make_shared<std::vector<std::string>>();
  int id = sim->addHook(
      system::Stage::EndOfStep, every,
      [folder, keep, written](Simulation& s) {
        char name[64];
        std::snprintf(name, sizeof name, "/checkpoint_%09ld.h5", s.step());
        const std::string path = folder + name;
        io::writeCheckpoint(path, s);
        written->push_back(path);
        while (static_cast<long long>(written->size()) > keep) {
          std::remove(written->front().c_str());
          written->erase(written->begin());
        }
      },
      system::order::kWriters, "checkpoint_every");
  push(L, std::make_shared<HookRef>(HookRef{sim, id}));
  return 1;
}

}  // namespace

const Function* runMethods() {
  static const Function methods[] = {{"every", wrap<every>},
                                     {"run", wrap<run>},
                                     {"timings", wrap<timings>},
                                     {"reset_timings", wrap<resetTimings>},
                                     {"checkpoint", wrap<checkpoint>},
                                     {"restore", wrap<restore>},
                                     {"checkpoint_every", wrap<checkpointEvery>},
                                     {nullptr, nullptr}};
  return methods;
}

void openRun(lua_State* L) {
  static const Function hookMethods[] = {{"remove", wrap<hookRemove>}, {nullptr, nullptr}};
  defineType<HookRef>(L, hookMethods, wrap<hookToString>, nullptr, "Callback:");
}

}  // namespace hemo::lua
