// The PDDL tokenizer and s-expression tree (pddl_lexer.hpp), and the cost rule both readers
// apply.
#include "pddl_lexer.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace tableclear::symbolic::detail {
namespace {

// Real problems nest four deep; the cap keeps Node's recursive destructor far from the stack
// limit on hostile input such as a file of a million '('.
constexpr int kMaxDepth = 32;

}  // namespace

std::optional<int> parsePositiveInt(const std::string& s) {
  if (s.empty() || s.size() > 10 || !std::all_of(s.begin(), s.end(), isAsciiDigit)) {
    return std::nullopt;
  }
  const long long v = std::stoll(s);
  if (v < 1 || v > std::numeric_limits<int>::max()) return std::nullopt;
  return static_cast<int>(v);
}

Node SexpReader::parseTree() {
  std::vector<Node> stack;  // open lists; stack.back() receives new items
  std::optional<Node> root;
  int line = 1;
  int last_line = 1;  // of the last token or comment: where an unexpected end of file is
  size_t i = 0;
  const size_t n = text_.size();
  auto addItem = [&](Node node) {
    if (!stack.empty()) {
      stack.back().items.push_back(std::move(node));
    } else if (root) {
      malformed(node.line,
                "unexpected " + describe(node) + " after the end of the " + std::string(kind_));
    } else if (!node.is_list) {
      malformed(node.line, "unexpected token '" + node.atom + "', expected '(define'");
    } else {
      root = std::move(node);
    }
  };
  while (i < n) {
    const char c = text_[i];
    if (c != '\n' && !std::isspace(static_cast<unsigned char>(c))) last_line = line;
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ';') {
      const size_t end = text_.find('\n', i);
      const size_t stop = end == std::string::npos ? n : end;
      comments_.push_back({text_.substr(i + 1, stop - i - 1), line});
      i = stop;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '(') {
      if (root && stack.empty()) {
        malformed(line, "unexpected '(' after the end of the " + std::string(kind_));
      }
      if (static_cast<int>(stack.size()) >= kMaxDepth) {
        malformed(line, "lists nested deeper than " + std::to_string(kMaxDepth));
      }
      Node list;
      list.is_list = true;
      list.line = line;
      stack.push_back(std::move(list));
      ++i;
    } else if (c == ')') {
      if (stack.empty()) malformed(line, "unexpected ')' without a matching '('");
      Node list = std::move(stack.back());
      stack.pop_back();
      list.end_line = line;
      addItem(std::move(list));
      ++i;
    } else {
      size_t j = i;
      while (j < n && text_[j] != '(' && text_[j] != ')' && text_[j] != ';' &&
             !std::isspace(static_cast<unsigned char>(text_[j]))) {
        ++j;
      }
      Node atom;
      atom.atom = text_.substr(i, j - i);
      atom.line = line;
      addItem(std::move(atom));
      i = j;
    }
  }
  if (!stack.empty()) {
    malformed(last_line, "unexpected end of file: the '(' opened on line " +
                             std::to_string(stack.back().line) + " is not closed");
  }
  if (!root)
    malformed(last_line,
              "unexpected end of file: expected '(define (" + std::string(kind_) + " NAME) ...)'");
  return std::move(*root);
}

}  // namespace tableclear::symbolic::detail
