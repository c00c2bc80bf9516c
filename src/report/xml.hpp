#pragma once
/// \file xml.hpp
/// Text for hand-written SVG and HTML.

#include <string>

namespace tableclear::report {

/// `s` with &, <, >, " and ' replaced by XML entities: safe as element text and in attributes.
std::string xmlEscape(const std::string& s);

}  // namespace tableclear::report
