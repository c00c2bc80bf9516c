# tableclear_warnings: an INTERFACE target carrying the project's warning flags.
add_library(tableclear_warnings INTERFACE)
target_compile_options(tableclear_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference>)
if(TABLECLEAR_SANITIZE)
  target_compile_options(tableclear_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(tableclear_warnings INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS tableclear_warnings EXPORT tableclearTargets)
