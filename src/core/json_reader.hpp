#pragma once
/// \file json_reader.hpp
/// What every reader of a tableclear JSON document shares (objects/1, state/1, plan/1,
/// reach/1, render's documents): text that is not JSON is kMalformedFile, a key with a value of
/// the wrong kind is kInvalidContent, and both messages start with the source ("file: key:
/// expected …"). For the modules' .cpp files: it includes nlohmann/json.hpp.
///
/// Every reader parses through parseJson() so that all of nlohmann's exceptions map to the same
/// classes: parse_error (syntax) and out_of_range (a number such as 1e400 that overflows a double;
/// JSON cannot spell NaN or infinity, so this is the only way a non-finite number gets in) are
/// kMalformedFile, never an escaped exception (exit 40).

#include <cstddef>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "tableclear/core/error.hpp"
#include "tableclear/core/scene_io.hpp"

namespace tableclear {

/// Counts the elements of the root object's array `key` by a SAX pass that stops at element
/// `stop_at` (or at the array's end): no DOM is built. A syntax error also stops it (the DOM
/// parse that follows reports it).
class TopLevelArrayCounter : public nlohmann::json_sax<nlohmann::json> {
 public:
  TopLevelArrayCounter(std::string key, std::size_t stop_at)
      : key_(std::move(key)), stop_at_(stop_at) {}
  std::size_t count() const { return count_; }

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool key(string_t& k) override {
    if (depth_ == 1) at_key_ = k == key_;
    return true;
  }
  bool end_object() override { return close(); }
  bool end_array() override {
    const bool was_target = in_target_ && depth_ == 2;
    if (was_target) in_target_ = false;
    return close() && !was_target;  // the array is counted: the rest need not be read
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  bool element() { return !(in_target_ && depth_ == 2 && ++count_ >= stop_at_); }
  bool open(bool array) {
    const bool go_on = element();
    ++depth_;
    if (array && depth_ == 2 && at_key_) in_target_ = true;
    return go_on;
  }
  bool close() {
    --depth_;
    return true;
  }

  std::string key_;
  std::size_t stop_at_;
  std::size_t depth_ = 0;
  std::size_t count_ = 0;
  bool at_key_ = false;
  bool in_target_ = false;
};

/// Every tableclear document with an `objects` array (scene, objects/1, state/1) holds at most
/// kMaxSceneObjects; this refuses one with more *before* it is parsed into a DOM (a
/// million-object scene took 11 s and 0.9 GB to refuse after parsing, issue 20) — a SAX pass
/// that stops at the first object too many. \throws InputError kInvalidContent.
inline void requireObjectsAtMost(const std::string& text, const std::string& source,
                                 std::size_t max_objects) {
  TopLevelArrayCounter counter("objects", max_objects + 1);
  nlohmann::json::sax_parse(text, &counter);
  if (counter.count() > max_objects) {
    throw InputError(ExitCode::kInvalidContent,
                     source + ": objects: expected at most " + std::to_string(max_objects) +
                         " objects (the planner's limit), got an array of more");
  }
}

/// `text` parsed as JSON. \throws InputError kMalformedFile "SOURCE: not JSON: …" for a syntax
/// error, "SOURCE: number out of the range of a double …" for an overflowing number;
/// kInvalidContent for more than kMaxSceneObjects `objects` (requireObjectsAtMost).
inline nlohmann::json parseJson(const std::string& text, const std::string& source) {
  requireObjectsAtMost(text, source, kMaxSceneObjects);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {
    throw InputError(ExitCode::kMalformedFile,
                     source +
                         ": a number is out of the range of a double (every number must be "
                         "finite): " +
                         e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(ExitCode::kMalformedFile, source + ": not JSON: " + e.what());
  }
}

/// Base of the document readers: holds the source name for the messages.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  /// "SOURCE: KEY: expected EXPECTED", kInvalidContent (to throw).
  InputError bad(const std::string& key, const std::string& expected) const {
    return InputError(ExitCode::kInvalidContent, source_ + ": " + key + ": expected " + expected);
  }

  /// `text` parsed. \throws InputError kMalformedFile naming the source when it is not JSON.
  nlohmann::json parse(const std::string& text) const { return parseJson(text, source_); }

  const std::string& source() const { return source_; }

 protected:
  std::string source_;
};

}  // namespace tableclear
