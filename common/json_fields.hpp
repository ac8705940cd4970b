#pragma once
/// @file
/// Reading the typed results' JSON (campaign/results.hpp, run/budgeted_adversary.hpp)
/// with errors that name the key: a missing key or a value of the wrong type throws
/// std::invalid_argument("DOC: \"PATH.KEY\" is missing" / "... should be a number, not ...").

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace auvform {

/// One JSON object of document `doc` at `path` ("" at the top, "counts", "vary[0]").
class JsonFields {
 public:
  JsonFields(const nlohmann::json& j, std::string doc, std::string path = "")
      : j_(j), doc_(std::move(doc)), path_(std::move(path)) {
    if (!j_.is_object()) Fail(path_.empty() ? std::string("the document") : "\"" + path_ + "\"", "an object");
  }

  bool Has(const char* key) const { return j_.contains(key); }

  /// The value under `key` (present, any type).
  const nlohmann::json& At(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) throw std::invalid_argument(doc_ + ": \"" + Name(key) + "\" is missing");
    return *it;
  }

  /// The value under `key` as T (bool, an integer type, double or std::string).
  template <class T>
  T Get(const char* key) const {
    const nlohmann::json& v = At(key);
    if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) Fail(key, "true or false", v);
    } else if constexpr (std::is_integral_v<T>) {
      if (!v.is_number_integer() || (std::is_unsigned_v<T> && v.is_number_integer() && !v.is_number_unsigned() &&
                                     v.get<long long>() < 0)) {
        Fail(key, std::is_unsigned_v<T> ? "an integer >= 0" : "an integer", v);
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!v.is_number()) Fail(key, "a number", v);
    } else {
      static_assert(std::is_same_v<T, std::string>, "JsonFields::Get: bool, integer, double or std::string");
      if (!v.is_string()) Fail(key, "a string", v);
    }
    return v.get<T>();
  }

  /// A number that JSON writes as null when it is not finite: null reads as `if_null`.
  double NumberOrNull(const char* key, double if_null) const {
    const nlohmann::json& v = At(key);
    if (v.is_null()) return if_null;
    if (!v.is_number()) Fail(key, "a number or null", v);
    return v.get<double>();
  }

  /// The object under `key`.
  JsonFields Object(const char* key) const { return JsonFields(At(key), doc_, Name(key)); }

  /// The array under `key`.
  const nlohmann::json& Array(const char* key) const {
    const nlohmann::json& v = At(key);
    if (!v.is_array()) Fail(key, "an array", v);
    return v;
  }

  /// Element i of the array under `key` as an object.
  JsonFields Element(const char* key, std::size_t i) const {
    return JsonFields(Array(key).at(i), doc_, Name(key) + "[" + std::to_string(i) + "]");
  }

  /// Throws the message for `key` holding `v` where `expected` was wanted.
  [[noreturn]] void Fail(const std::string& key, const std::string& expected, const nlohmann::json& v) const {
    std::string got = v.dump();
    if (got.size() > 60) got = got.substr(0, 57) + "...";
    throw std::invalid_argument(doc_ + ": \"" + Name(key) + "\" should be " + expected + ", not " + got);
  }

  std::string Name(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& doc() const { return doc_; }

 private:
  [[noreturn]] void Fail(const std::string& what, const std::string& expected) const {
    throw std::invalid_argument(doc_ + ": " + what + " should be " + expected + ", not " + j_.type_name());
  }

  const nlohmann::json& j_;
  std::string doc_;
  std::string path_;
};

}  // namespace auvform
