// SPDX-License-Identifier: BSD-3-Clause
// The visitors a params struct's visit() is called with: one reads a params file section (typed,
// unknown keys rejected), the other prints the defaults (`gvdtg print-params`). So the struct
// initialisers stay the only place defaults are written, and visit() the only place keys and
// their docs are.
#pragma once

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "gvdtg/common/error.hpp"
#include "gvdtg/common/types.hpp"

namespace gvdtg::io {

/// Reads fields of one section (a YAML mapping) into a struct, remembering which keys it consumed.
class SectionReader {
 public:
  SectionReader(const YAML::Node& node, std::string file, std::string section)
      : node_(node), file_(std::move(file)), section_(std::move(section)) {
    if (node_ && !node_.IsMap()) fail("", "must be a mapping of keys");
  }

  template <typename T>
  void field(const char* key, T& value, const char* /*doc*/ = "") {
    used_.insert(key);
    if (!node_) return;
    const YAML::Node n = node_[key];
    if (!n) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (!n.IsScalar()) fail(key, "must be true or false");
      try {
        value = n.as<bool>();
      } catch (const YAML::Exception&) {
        fail(key, "must be true or false, got '" + n.Scalar() + "'");
      }
    } else if constexpr (std::is_integral_v<T>) {
      if (!n.IsScalar()) fail(key, "must be an integer");
      try {
        value = n.as<T>();
      } catch (const YAML::Exception&) {
        fail(key, "must be an integer, got '" + n.Scalar() + "'");
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!n.IsScalar()) fail(key, "must be a number");
      try {
        value = n.as<T>();
      } catch (const YAML::Exception&) {
        fail(key, "must be a number, got '" + n.Scalar() + "'");
      }
      if (!std::isfinite(value)) fail(key, "must be finite");
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!n.IsScalar()) fail(key, "must be a string");
      value = n.Scalar();
    } else if constexpr (std::is_same_v<T, std::vector<Point2>>) {
      if (!n.IsSequence()) fail(key, "must be a list of [x, y] pairs");
      value.clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        const YAML::Node v = n[i];
        const std::string which = "vertex " + std::to_string(i);
        if (!v.IsSequence() || v.size() != 2) fail(key, which + " must be a pair [x, y]");
        try {
          value.push_back({v[0].as<double>(), v[1].as<double>()});
        } catch (const YAML::Exception&) {
          fail(key, which + " must be two numbers");
        }
        if (!std::isfinite(value.back().x) || !std::isfinite(value.back().y)) fail(key, which + " must be finite");
      }
    }
  }

  /// An enum read from one of the given names.
  template <typename E>
  void choice(const char* key, E& value, std::initializer_list<std::pair<const char*, E>> names) {
    used_.insert(key);
    if (!node_ || !node_[key]) return;
    const YAML::Node n = node_[key];
    std::string allowed;
    for (const auto& [name, v] : names) allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    if (n.IsScalar()) {
      for (const auto& [name, v] : names) {
        if (n.Scalar() == name) {
          value = v;
          return;
        }
      }
    }
    fail(key, "must be one of " + allowed + (n.IsScalar() ? ", got '" + n.Scalar() + "'" : ""));
  }

  /// Throws if the section holds a key no field() consumed.
  void rejectUnknownKeys() const {
    if (!node_) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k)) {
        std::string known;
        for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
        fail(k, "is not a known key (known: " + known + ")");
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InvalidParamsError(file_ + ": " + section_ + (key.empty() ? "" : "." + key) + " " + what);
  }
  YAML::Node node_;
  std::string file_;
  std::string section_;
  std::set<std::string> used_;
};

/// Writes the fields of one section into a YAML emitter, with their doc strings as comments.
class SectionWriter {
 public:
  explicit SectionWriter(YAML::Emitter& out) : out_(out) {}
  template <typename T>
  void field(const char* key, T& value, const char* doc = "") {
    out_ << YAML::Key << key << YAML::Value;
    if constexpr (std::is_same_v<T, double>) {
      // Shortest text that reads back to the same double: a printed params file reproduces the
      // defaults bit for bit (a 15-digit 3π/2 did not, and changed every later decision).
      char buf[32];
      const auto res = std::to_chars(buf, buf + sizeof buf, value);
      out_ << std::string(buf, res.ptr);
    } else if constexpr (std::is_same_v<T, std::vector<Point2>>) {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (const Point2& p : value) out_ << YAML::Flow << YAML::BeginSeq << p.x << p.y << YAML::EndSeq;
      out_ << YAML::EndSeq;
    } else {
      out_ << value;
    }
    if (doc && *doc) out_ << YAML::Comment(doc);
  }
  template <typename E>
  void choice(const char* key, E& value, std::initializer_list<std::pair<const char*, E>> names) {
    std::string allowed;
    for (const auto& [name, v] : names) allowed += (allowed.empty() ? "one of " : ", ") + std::string(name);
    for (const auto& [name, v] : names) {
      if (v == value) out_ << YAML::Key << key << YAML::Value << name << YAML::Comment(allowed);
    }
  }

 private:
  YAML::Emitter& out_;
};

}  // namespace gvdtg::io
