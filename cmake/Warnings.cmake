# tableclear_warnings: an INTERFACE target carrying the project's warning flags.
# No -Wnull-dereference: GCC 12 at -O2 reports false positives inside nlohmann-json's inlined
# accessors (json.hpp is_string() via value()), which would bury real warnings.
add_library(tableclear_warnings INTERFACE)
target_compile_options(tableclear_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual>)
if(TABLECLEAR_SANITIZE)
  # The compile flags are directory-wide (cmake/Sanitizers.cmake); this link flag travels with
  # the installed static libraries (as $<LINK_ONLY:tableclear::tableclear_warnings>), so that a
  # consumer of a sanitized install links the sanitizer runtimes.
  target_link_options(tableclear_warnings INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS tableclear_warnings EXPORT tableclear-warnings)
