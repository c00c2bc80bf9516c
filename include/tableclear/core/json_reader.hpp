#pragma once
/// \file json_reader.hpp
/// What every reader of a tableclear JSON document shares (objects/1, state/1, plan/1,
/// reach/1, render's documents): text that is not JSON is kMalformedFile, a key with a value of
/// the wrong kind is kInvalidContent, and both messages start with the source ("file: key:
/// expected …"). For the modules' .cpp files: it includes nlohmann/json.hpp.

#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "tableclear/core/error.hpp"

namespace tableclear {

/// Base of the document readers: holds the source name for the messages.
class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  /// "SOURCE: KEY: expected EXPECTED", kInvalidContent (to throw).
  InputError bad(const std::string& key, const std::string& expected) const {
    return InputError(ExitCode::kInvalidContent, source_ + ": " + key + ": expected " + expected);
  }

  /// `text` parsed. \throws InputError kMalformedFile naming the source when it is not JSON.
  nlohmann::json parse(const std::string& text) const {
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(ExitCode::kMalformedFile, source_ + ": not JSON: " + e.what());
    }
  }

  const std::string& source() const { return source_; }

 protected:
  std::string source_;
};

}  // namespace tableclear
