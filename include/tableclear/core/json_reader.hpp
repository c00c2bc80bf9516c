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

#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "tableclear/core/error.hpp"

namespace tableclear {

/// `text` parsed as JSON. \throws InputError kMalformedFile "SOURCE: not JSON: …" for a syntax
/// error, "SOURCE: number out of the range of a double …" for an overflowing number.
inline nlohmann::json parseJson(const std::string& text, const std::string& source) {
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
