#include "core/base/params.hpp"

#include <cmath>

#include "core/base/error.hpp"

namespace hemo {

const Params::Value* Params::find(const std::string& key, bool required) {
  accepted_.insert(key);
  auto it = values_.find(key);
  if (it == values_.end()) {
    if (required) {
      // a misspelt key is the likelier cause: name the keys nobody has asked for yet
      std::string unread;
      for (const auto& [k, v] : values_)
        if (!accepted_.count(k)) unread += (unread.empty() ? "" : ", ") + ("'" + k + "'");
      if (unread.empty()) fail(prefix(), "missing required key '", key, "'");
      fail(prefix(), "missing required key '", key, "' (unknown key ", unread, " given)");
    }
    return nullptr;
  }
  return &it->second;
}

void Params::typeError(const std::string& key, const char* expected) const {
  fail(prefix(), "key '", key, "' must be ", expected);
}

double Params::number(const std::string& key) {
  const Value* v = find(key, true);
  if (auto* d = std::get_if<double>(v)) return *d;
  typeError(key, "a number");
}

double Params::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : (find(key, false), fallback);
}

long long Params::integer(const std::string& key) {
  double d = number(key);
  if (!std::isfinite(d) || d != std::floor(d)) typeError(key, "an integer");
  return static_cast<long long>(d);
}

long long Params::integer(const std::string& key, long long fallback) {
  return has(key) ? integer(key) : (find(key, false), fallback);
}

bool Params::boolean(const std::string& key, bool fallback) {
  const Value* v = find(key, false);
  if (!v) return fallback;
  if (auto* b = std::get_if<bool>(v)) return *b;
  typeError(key, "a boolean");
}

std::string Params::string(const std::string& key) {
  const Value* v = find(key, true);
  if (auto* s = std::get_if<std::string>(v)) return *s;
  typeError(key, "a string");
}

std::string Params::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : (find(key, false), fallback);
}

std::vector<double> Params::numbers(const std::string& key, size_t length) {
  const Value* v = find(key, true);
  auto* d = std::get_if<std::vector<double>>(v);
  if (!d || d->size() != length) typeError(key, (message("a list of ", length, " numbers")).c_str());
  return *d;
}

std::vector<double> Params::numbers(const std::string& key, size_t length,
                                    const std::vector<double>& fallback) {
  return has(key) ? numbers(key, length) : (find(key, false), fallback);
}

std::vector<bool> Params::booleans(const std::string& key, size_t length,
                                   const std::vector<bool>& fallback) {
  const Value* v = find(key, false);
  if (!v) return fallback;
  auto* b = std::get_if<std::vector<bool>>(v);
  if (!b || b->size() != length) typeError(key, message("a list of ", length, " booleans").c_str());
  return *b;
}

void Params::checkAllUsed() const {
  std::string unknown;
  for (const auto& [key, value] : values_) {
    if (accepted_.count(key)) continue;
    if (!unknown.empty()) unknown += ", ";
    unknown += "'" + key + "'";
  }
  if (unknown.empty()) return;
  std::string accepted;
  for (const auto& key : accepted_) accepted += (accepted.empty() ? "" : ", ") + key;
  fail(prefix(), "unknown key ", unknown, " (accepted: ", accepted, ")");
}

}  // namespace hemo
