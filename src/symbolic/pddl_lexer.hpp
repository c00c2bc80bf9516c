#pragma once
/// \file pddl_lexer.hpp
/// (internal) What the PDDL readers and the writer share: the ASCII character rules of names,
/// the cost rule, and the s-expression reader (tokenizer, tree, "SOURCE:LINE: ..." errors) that
/// the problem reader (pddl_problem_reader.cpp) and the domain reader (pddl_domain_reader.cpp)
/// are built on.

#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "tableclear/core/error.hpp"

namespace tableclear::symbolic::detail {

/// The name of tableclear's domain (writeDomain).
inline constexpr const char* kDomainName = "table-clearing";

inline std::string toLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

inline bool isAsciiLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
inline bool isAsciiDigit(char c) { return c >= '0' && c <= '9'; }

// Costs are plain decimal integers in 1 ... INT_MAX ("1.5", "+3", "-2", "0" are not).
std::optional<int> parsePositiveInt(const std::string& s);

struct Node {
  bool is_list = false;
  std::string atom;  ///< original spelling, for atoms
  std::vector<Node> items;
  int line = 0;      ///< line of the atom or of the '('
  int end_line = 0;  ///< line of the ')' for lists
};

struct Comment {
  std::string text;  ///< after the ';', up to the end of the line
  int line = 0;
};

// The tokenizer, the s-expression tree and the error helpers, shared by the problem and the
// domain reader so that both report "SOURCE:LINE: ..." the same way. `kind` ("problem" or
// "domain") only words the messages.
class SexpReader {
 public:
  SexpReader(const std::string& text, const std::string& source, const char* kind)
      : text_(text), source_(source), kind_(kind) {}

 protected:
  [[noreturn]] void malformed(int line, const std::string& what) const {
    throw InputError(ExitCode::kMalformedFile, source_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void invalid(int line, const std::string& what) const {
    throw InputError(ExitCode::kInvalidContent, source_ + ":" + std::to_string(line) + ": " + what);
  }

  // --- tokenizer + tree -------------------------------------------------------------------

  // The whole text as one tree; comments are collected into comments_ on the way.
  Node parseTree();

  static std::string describe(const Node& node) {
    return node.is_list ? std::string("'('") : "token '" + node.atom + "'";
  }

  static bool isAtom(const Node& node, const char* lower_text) {
    return !node.is_list && toLower(node.atom) == lower_text;
  }

  // The head keyword of a list, lower-cased; a list with no head or a list head is malformed.
  std::string head(const Node& list, const std::string& expected) const {
    if (list.items.empty()) malformed(list.line, "empty list, expected " + expected);
    if (list.items[0].is_list)
      malformed(list.items[0].line, "unexpected '(', expected " + expected);
    return toLower(list.items[0].atom);
  }

  const Node& atomAt(const Node& list, size_t k, const std::string& expected) const {
    if (k >= list.items.size()) malformed(list.end_line, "unexpected ')', expected " + expected);
    if (list.items[k].is_list)
      malformed(list.items[k].line, "unexpected '(', expected " + expected);
    return list.items[k];
  }

  const Node& listAt(const Node& list, size_t k, const std::string& expected) const {
    if (k >= list.items.size()) malformed(list.end_line, "unexpected ')', expected " + expected);
    if (!list.items[k].is_list) {
      malformed(list.items[k].line,
                "unexpected token '" + list.items[k].atom + "', expected " + expected);
    }
    return list.items[k];
  }

  void expectEnd(const Node& list, size_t k, const std::string& after) const {
    if (k < list.items.size()) {
      malformed(list.items[k].line, "unexpected " + describe(list.items[k]) + " after " + after);
    }
  }

  const std::string& text_;
  std::string source_;  // a copy: callers pass temporaries such as "<pddl>"
  const char* kind_;
  std::vector<Comment> comments_;
};

}  // namespace tableclear::symbolic::detail
