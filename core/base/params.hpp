#pragma once
// Keyword tables for every user-facing constructor: typed getters, defaults, and a final
// checkAllUsed() that turns a misspelt key into an error naming it and the accepted keys.
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace hemo {

class Params {
 public:
  using Value = std::variant<double, bool, std::string, std::vector<double>, std::vector<bool>>;

  explicit Params(std::string context = "") : context_(std::move(context)) {}

  void set(const std::string& key, Value v) { values_[key] = std::move(v); }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& context() const { return context_; }
  void setContext(std::string c) { context_ = std::move(c); }

  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  long long integer(const std::string& key);
  long long integer(const std::string& key, long long fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  std::vector<double> numbers(const std::string& key, size_t length);
  std::vector<double> numbers(const std::string& key, size_t length,
                              const std::vector<double>& fallback);
  std::vector<bool> booleans(const std::string& key, size_t length,
                             const std::vector<bool>& fallback);

  // Marks a key as accepted without reading it (for keys handled elsewhere).
  void accept(const std::string& key) { accepted_.insert(key); }
  // Throws if a key was given that no getter asked for.
  void checkAllUsed() const;

 private:
  const Value* find(const std::string& key, bool required);
  [[noreturn]] void typeError(const std::string& key, const char* expected) const;
  std::string prefix() const { return context_.empty() ? "" : context_ + ": "; }

  std::string context_;
  std::map<std::string, Value> values_;
  std::set<std::string> accepted_;
};

}  // namespace hemo
