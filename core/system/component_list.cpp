#include "core/system/component_list.hpp"

#include <algorithm>

#include "core/base/error.hpp"

namespace hemo::system {

Stage stageFromName(const std::string& name) {
  if (name == "before_forces") return Stage::BeforeForces;
  if (name == "after_forces") return Stage::AfterForces;
  if (name == "end_of_step") return Stage::EndOfStep;
  fail("unknown stage '", name, "' (stages: before_forces, after_forces, end_of_step)");
}

const char* stageName(Stage s) {
  switch (s) {
    case Stage::BeforeForces:
      return "before_forces";
    case Stage::AfterForces:
      return "after_forces";
    default:
      return "end_of_step";
  }
}

Callback::Callback(std::string name, Stage stage, long every, int order, Function f)
    : name_(std::move(name)), stage_(stage), every_(every), order_(order), function_(std::move(f)) {
  if (every < 1) fail("every: the period must be a positive number of steps, got ", every);
}

int ComponentList::add(std::shared_ptr<Component> component) {
  if (!component) fail("add_component: no component");
  auto e = std::make_shared<Entry>();
  e->id = nextId_++;
  e->name = component->name();
  e->slots = component->slots();
  e->every = component->every();
  if (e->every < 1)
    fail(e->name, ": the period must be a positive number of steps, got ", e->every);
  e->component = std::move(component);
  entries_.push_back(std::move(e));
  sorted_ = false;
  return entries_.back()->id;
}

bool ComponentList::remove(int id) {
  for (auto& e : entries_)
    if (e->id == id && !e->removed) {
      e->removed = true;
      if (depth_ == 0) compact();
      return true;
    }
  return false;
}

void ComponentList::retire(const Entry& e) {
  for (int s = 0; s <= kStageCount; ++s)
    if (e.calls[s]) {
      auto& r = retired_[{e.name, s}];
      r.first += e.seconds[s];
      r.second += e.calls[s];
    }
}

void ComponentList::compact() {
  for (const auto& e : entries_)
    if (e->removed) retire(*e);
  entries_.erase(
      std::remove_if(entries_.begin(), entries_.end(), [](const auto& e) { return e->removed; }),
      entries_.end());
  for (auto& list : byStage_) list.clear();  // (a removed callback's function is released now)
  sorted_ = false;
}

// Counts a running pass; the last one to end compacts the list if something was removed.
struct ComponentList::PassGuard {
  ComponentList& list;
  explicit PassGuard(ComponentList& l) : list(l) { ++list.depth_; }
  ~PassGuard() {
    if (--list.depth_ == 0 && std::any_of(list.entries_.begin(), list.entries_.end(),
                                          [](const auto& e) { return e->removed; }))
      list.compact();
  }
};

void ComponentList::run(Stage stage, Simulation& sim, long step) {
  // the stage lists change only between passes: a component added during a pass waits for the
  // next outermost one, a removed one is skipped, and the lists stay put while a pass walks them
  if (!sorted_ && depth_ == 0) {
    for (int s = 0; s < kStageCount; ++s) {
      auto& list = byStage_[s];
      list.clear();
      for (const auto& e : entries_)
        for (const auto& slot : e->slots)
          if (static_cast<int>(slot.stage) == s) list.push_back(e);
      auto orderOf = [s](const Entry& e) {
        for (const auto& slot : e.slots)
          if (static_cast<int>(slot.stage) == s) return slot.order;
        return 0;
      };
      std::stable_sort(list.begin(), list.end(),
                       [&](const auto& a, const auto& b) { return orderOf(*a) < orderOf(*b); });
    }
    sorted_ = true;
  }
  const int s = static_cast<int>(stage);
  const std::vector<std::shared_ptr<Entry>>& pass = byStage_[s];
  if (pass.empty()) return;
  PassGuard depth(*this);
  for (size_t k = 0; k < pass.size(); ++k) {
    Entry* e = pass[k].get();
    if (e->removed || step % e->every != 0) continue;
    StopWatch watch;
    struct Account {  // counted however the component's act ends
      Entry& e;
      int s;
      StopWatch& w;
      ~Account() {
        e.seconds[s] += w.lap();
        ++e.calls[s];
      }
    } account{*e, s, watch};
    e->component->act(stage, sim);
  }
}

void ComponentList::afterRebuild(Simulation& sim) {
  PassGuard depth(*this);            // a removal during the notices waits for the end
  const size_t n = entries_.size();  // one added now hears of the next rebuild
  for (size_t k = 0; k < n; ++k) {
    Entry& e = *entries_[k];
    if (e.removed) continue;
    StopWatch watch;
    e.component->afterRebuild(sim);
    e.seconds[kStageCount] += watch.lap();
    ++e.calls[kStageCount];
  }
}

void ComponentList::beginStep() {
  for (const auto& e : entries_)
    if (!e->removed) e->component->beginStep();
}

void ComponentList::undoStep(Simulation& sim, bool resorted) {
  for (const auto& e : entries_)
    if (!e->removed) e->component->undoStep(sim, resorted);
}

std::shared_ptr<Component> ComponentList::find(int id) const {
  for (const auto& e : entries_)
    if (e->id == id && !e->removed) return e->component;
  return nullptr;
}

std::vector<std::shared_ptr<Component>> ComponentList::all() const {
  std::vector<std::shared_ptr<Component>> out;
  for (const auto& e : entries_)
    if (!e->removed) out.push_back(e->component);
  return out;
}

std::vector<TimingRecord> ComponentList::timings() const {
  std::map<std::pair<std::string, int>, std::pair<double, long>> sum = retired_;
  for (const auto& e : entries_)
    for (int s = 0; s <= kStageCount; ++s)
      if (e->calls[s]) {
        auto& r = sum[{e->name, s}];
        r.first += e->seconds[s];
        r.second += e->calls[s];
      }
  std::vector<TimingRecord> out;
  for (const auto& [key, value] : sum)
    out.push_back({key.first, key.second == kStageCount ? "rebuild" : stageName(Stage(key.second)),
                   value.first, value.second});
  return out;
}

void ComponentList::resetTimings() {
  retired_.clear();
  for (auto& e : entries_)
    for (int s = 0; s <= kStageCount; ++s) {
      e->seconds[s] = 0;
      e->calls[s] = 0;
    }
}

}  // namespace hemo::system
